//! The front ends' layer: one function per command result, used by the command line (`--json`
//! prints exactly these values) and by the Python package (which returns them as dicts), so the
//! two cannot drift apart. Each function validates its inputs and returns an [`ApiError`] naming
//! what is wrong and what would be accepted.
//!
//! - [`conditions`]: scene and noise conditions in words (`theta`, `W`, `J`, prior, normalisation,
//!   MI convention) and the [`crate::info::model::Model`] they describe.
//! - [`info`]: `mi`, `limit`, `pstar` results (thesis 3.6-3.8, 3.13).
//! - [`mask`]: masks from numeric arrays of any value convention, the exact report, `det`.

pub mod conditions;
pub mod info;
pub mod mask;

pub use conditions::Conditions;

/// An input the front ends refuse, with the reason in words.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct ApiError(pub String);

impl ApiError {
    /// An error with this message.
    pub fn new(msg: impl Into<String>) -> ApiError {
        ApiError(msg.into())
    }
}

macro_rules! from_error {
    ($($t:ty),*) => {$(
        impl From<$t> for ApiError {
            fn from(e: $t) -> ApiError {
                ApiError(e.to_string())
            }
        }
    )*};
}
from_error!(
    crate::info::InfoError,
    crate::mask::MaskError,
    crate::sim::scene::SceneError,
    crate::claims::ClaimError,
    crate::exact::det::DetError,
    crate::families::FamilyError,
    crate::maxdet::SearchError,
    crate::plot::PlotError,
    serde_json::Error
);

impl From<String> for ApiError {
    fn from(e: String) -> ApiError {
        ApiError(e)
    }
}

/// The serde value of `v` (what `--json` prints).
pub fn to_json<T: serde::Serialize>(v: &T) -> Result<serde_json::Value, ApiError> {
    serde_json::to_value(v).map_err(|e| ApiError(format!("cannot serialise the result: {e}")))
}
