//! Typed access to a tier's parameter table.

use super::ClaimError;

/// A tier's parameters, with typed getters that name the missing key.
pub struct Params<'a>(pub &'a toml::Table);

impl Params<'_> {
    /// A non-negative integer parameter.
    pub fn u64(&self, key: &str) -> Result<u64, ClaimError> {
        match self.0.get(key) {
            Some(toml::Value::Integer(i)) if *i >= 0 => Ok(*i as u64),
            Some(v) => Err(ClaimError::Param {
                key: key.into(),
                message: format!("expected a non-negative integer, found {v}"),
            }),
            None => Err(ClaimError::Param {
                key: key.into(),
                message: "missing from the tier table".into(),
            }),
        }
    }

    /// An integer parameter with a default.
    pub fn u64_or(&self, key: &str, default: u64) -> Result<u64, ClaimError> {
        if self.0.contains_key(key) {
            self.u64(key)
        } else {
            Ok(default)
        }
    }

    /// A list of non-negative integers.
    pub fn u64_list(&self, key: &str) -> Result<Vec<u64>, ClaimError> {
        match self.0.get(key) {
            Some(toml::Value::Array(a)) => a
                .iter()
                .map(|v| match v {
                    toml::Value::Integer(i) if *i >= 0 => Ok(*i as u64),
                    _ => Err(ClaimError::Param {
                        key: key.into(),
                        message: format!("list entry {v} is not a non-negative integer"),
                    }),
                })
                .collect(),
            Some(v) => Err(ClaimError::Param {
                key: key.into(),
                message: format!("expected a list, found {v}"),
            }),
            None => Err(ClaimError::Param {
                key: key.into(),
                message: "missing from the tier table".into(),
            }),
        }
    }

    /// A float parameter.
    pub fn f64(&self, key: &str) -> Result<f64, ClaimError> {
        match self.0.get(key) {
            Some(toml::Value::Float(x)) => Ok(*x),
            Some(toml::Value::Integer(i)) => Ok(*i as f64),
            Some(v) => Err(ClaimError::Param {
                key: key.into(),
                message: format!("expected a number, found {v}"),
            }),
            None => Err(ClaimError::Param {
                key: key.into(),
                message: "missing from the tier table".into(),
            }),
        }
    }

    /// A string parameter.
    pub fn str(&self, key: &str) -> Result<&str, ClaimError> {
        match self.0.get(key) {
            Some(toml::Value::String(s)) => Ok(s),
            Some(v) => Err(ClaimError::Param {
                key: key.into(),
                message: format!("expected a string, found {v}"),
            }),
            None => Err(ClaimError::Param {
                key: key.into(),
                message: "missing from the tier table".into(),
            }),
        }
    }
}
