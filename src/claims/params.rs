//! Typed checker parameters. A checker is a parameter struct (`#[serde(deny_unknown_fields)]`)
//! that implements [`Check`]: the catalogue deserialises the merged table of a claim file into
//! it, so a missing, misspelt or wrongly typed key is bad input, reported before anything runs.

use super::{ClaimError, Outcome};
use serde::de::DeserializeOwned;

/// A checker: its parameters, and the computation that turns them into an outcome.
pub trait Check: DeserializeOwned {
    /// Compute the outcome under the parameters of one reading and tier.
    fn run(&self) -> Result<Outcome, ClaimError>;
}

/// Deserialise a merged parameter table into `T`, naming the offending key.
pub fn parse<T: DeserializeOwned>(table: &toml::Table) -> Result<T, ClaimError> {
    toml::Value::Table(table.clone())
        .try_into::<T>()
        .map_err(|e| ClaimError::Param {
            key: "(claim file)".into(),
            message: e.to_string().trim().to_string(),
        })
}

/// A parameter out of its accepted range, found by a checker.
pub fn out_of_range(key: &str, message: impl Into<String>) -> ClaimError {
    ClaimError::Param {
        key: key.into(),
        message: message.into(),
    }
}
