//! The front ends' layer: one function per command result, used by the command line (`--json`
//! prints exactly these values) and by the Python package (which returns them as dicts), so the
//! two cannot drift apart. Each function validates its inputs and returns an [`ApiError`] naming
//! what is wrong and what would be accepted.
//!
//! - [`conditions`]: scene and noise conditions in words (`theta`, `W`, `J`, prior, normalisation,
//!   MI convention) and the [`crate::info::model::Model`] they describe.
//! - [`info`]: `mi`, `limit`, `pstar` results (thesis 3.6-3.8, 3.13).
//! - [`mask`]: masks from numeric arrays of any value convention, the exact report, `det`.
//! - [`claims`]: the catalogue, selected and validated before anything runs.
//! - [`design`]: ranked candidates for a resolution or the user's mask, 1D or 2D.
//! - [`figures`]: Figs 3-6, 3-12, 3-13, 3-14 and 3-15 as files.
//! - [`maxdet`]: the max-det table and its figures (thesis 3.3).
//! - [`nlos`]: the corner camera's video and reconstruction, corner errors, doorway depth (4.1-4.2).
//! - [`sim`]: a scene's plan without running it, and a whole run (thesis 1.3, 3.7.5).

pub mod accuracy;
pub mod blind;
pub mod claims;
pub mod conditions;
pub mod design;
pub mod figures;
pub mod info;
pub mod mask;
pub mod maxdet;
pub mod nlos;
pub mod sim;

pub use conditions::{condition_words, ConditionWords, Conditions};

/// What kind of failure an [`ApiError`] is: the front ends map it to their own (the CLI exits
/// with status 2 for bad input; Python raises `ValueError`, `TypeError` or `OSError`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ErrorKind {
    /// A value outside what is accepted.
    Value,
    /// An argument of the wrong type or shape.
    Type,
    /// A file that cannot be read or written.
    Io,
    /// A failure of umbra itself (a computation that cannot be completed), not of the input.
    Internal,
}

/// A refusal or failure as the front ends see it: its kind, the key (argument, option or
/// scene-file key) it is about when there is one, the message naming what is wrong and what
/// would be accepted, and the library error it came from.
#[derive(Debug, thiserror::Error)]
#[error("{message}")]
pub struct ApiError {
    /// What kind of failure.
    pub kind: ErrorKind,
    /// The argument or key it is about.
    pub key: Option<String>,
    /// The message.
    pub message: String,
    /// The library error behind it.
    #[source]
    pub source: Option<Box<dyn std::error::Error + Send + Sync + 'static>>,
}

impl ApiError {
    /// A bad value, with no particular key.
    pub fn new(msg: impl Into<String>) -> ApiError {
        ApiError {
            kind: ErrorKind::Value,
            key: None,
            message: msg.into(),
            source: None,
        }
    }

    /// A bad value of `key`.
    pub fn value(key: &str, msg: impl Into<String>) -> ApiError {
        ApiError {
            key: Some(key.into()),
            ..ApiError::new(msg)
        }
    }

    /// An argument of the wrong type or shape.
    pub fn wrong_type(key: &str, msg: impl Into<String>) -> ApiError {
        ApiError {
            kind: ErrorKind::Type,
            ..ApiError::value(key, msg)
        }
    }

    /// The same error about `key` (kept when it already names one).
    pub fn at(mut self, key: &str) -> ApiError {
        self.key.get_or_insert_with(|| key.into());
        self
    }

    /// A library error with its message, kept as the source.
    fn from_source<E: std::error::Error + Send + Sync + 'static>(kind: ErrorKind, e: E) -> ApiError {
        ApiError {
            kind,
            key: None,
            message: e.to_string(),
            source: Some(Box::new(e)),
        }
    }
}

macro_rules! from_error {
    ($($t:ty => $kind:expr),* $(,)?) => {$(
        impl From<$t> for ApiError {
            fn from(e: $t) -> ApiError {
                ApiError::from_source($kind, e)
            }
        }
    )*};
}
from_error!(
    crate::info::InfoError => ErrorKind::Value,
    crate::mask::MaskError => ErrorKind::Value,
    crate::claims::ClaimError => ErrorKind::Value,
    crate::exact::det::DetError => ErrorKind::Value,
    crate::families::FamilyError => ErrorKind::Value,
    crate::families::ConditionError => ErrorKind::Value,
    crate::plot::PlotError => ErrorKind::Internal,
    serde_json::Error => ErrorKind::Internal,
);

impl From<crate::sim::scene::SceneError> for ApiError {
    fn from(e: crate::sim::scene::SceneError) -> ApiError {
        use crate::sim::scene::SceneError as S;
        let kind = match e {
            S::Internal(_) | S::Serialise(_) => ErrorKind::Internal,
            S::File { .. } => ErrorKind::Io,
            _ => ErrorKind::Value,
        };
        let key = e.key_name().map(str::to_string);
        ApiError {
            key,
            ..ApiError::from_source(kind, e)
        }
    }
}

impl From<crate::maxdet::SearchError> for ApiError {
    fn from(e: crate::maxdet::SearchError) -> ApiError {
        let key = e.key().map(str::to_string);
        ApiError {
            key,
            ..ApiError::from_source(ErrorKind::Value, e)
        }
    }
}

/// The serde value of `v` (what `--json` prints).
pub fn to_json<T: serde::Serialize>(v: &T) -> Result<serde_json::Value, ApiError> {
    serde_json::to_value(v).map_err(|e| ApiError {
        message: format!("cannot serialise the result: {e}"),
        ..ApiError::from_source(ErrorKind::Internal, e)
    })
}
