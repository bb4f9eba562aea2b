//! Typed checker parameters. A checker is a parameter struct (`#[serde(deny_unknown_fields)]`)
//! that implements [`Check`]: the catalogue deserialises the merged table of a claim file into
//! it, so a missing, misspelt or wrongly typed key is bad input, reported before anything runs.

use super::{ClaimError, Outcome};
use serde::de::DeserializeOwned;

/// A checker: its parameters, and the computation that turns them into an outcome.
pub trait Check: DeserializeOwned {
    /// Compute the outcome under the parameters of one reading and tier.
    fn run(&self) -> Result<Outcome, ClaimError>;

    /// Refuse parameters outside the ranges the checker can honour (sizes that would not
    /// finish or not fit, ranges that are empty): run with validation, before anything is
    /// computed. The default accepts everything the types accept.
    fn check_ranges(&self) -> Result<(), ClaimError> {
        Ok(())
    }
}

/// Rules every claim file's merged parameter table obeys, whatever its checker: no empty
/// array (an empty range would make a vacuous verdict), and no `min_x` above `max_x` or
/// `x_min` above `x_max`.
pub fn check_table(table: &toml::Table) -> Result<(), ClaimError> {
    for (k, v) in table {
        if v.as_array().is_some_and(|a| a.is_empty()) {
            return Err(out_of_range(
                k,
                "is an empty list: a claim over an empty range would hold vacuously; give at least one value",
            ));
        }
    }
    let num = |v: &toml::Value| v.as_integer().map(|i| i as f64).or_else(|| v.as_float());
    for (k, v) in table {
        let partner = k
            .strip_prefix("min_")
            .map(|rest| format!("max_{rest}"))
            .or_else(|| k.strip_suffix("_min").map(|rest| format!("{rest}_max")));
        if let (Some(pk), Some(lo)) = (partner, num(v)) {
            if let Some(hi) = table.get(&pk).and_then(num) {
                if lo > hi {
                    return Err(out_of_range(
                        k,
                        format!("is {lo}, above {pk} = {hi}: the range is empty; give {k} <= {pk}"),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// `Err` naming `key` unless `lo <= value <= hi`.
pub fn in_range(key: &str, value: u64, lo: u64, hi: u64) -> Result<(), ClaimError> {
    if (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(out_of_range(key, format!("is {value}; accepted: {lo} to {hi}")))
    }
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
