//! Conditions in words, as the command line and the Python package take them (thesis 3.1, 3.6;
//! `docs/conventions.md` names every reading).

use crate::info::model::{Convention, DecayExponent, DecayNormaliser, Model, Noise, Normalisation, Prior};
use serde::{Deserialize, Serialize};

use super::ApiError;

/// Scene variance, noise, prior and normalisation in words, and the MI convention to report in.
///
/// Defaults are the command line's: `W = 1`, `J = 0`, per-pixel normalisation (`d_i = theta`),
/// IID prior unless `beta` is given (then `beta^(2k/n)` with `Z = 1`), log-det MI convention.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Conditions {
    /// Scene variance `theta > 0`.
    pub theta: f64,
    /// Ambient noise power `W >= 0`.
    pub w: f64,
    /// Scene intensity `J >= 0` driving shot noise.
    pub j: f64,
    /// `total` (`d_i = theta / n`) or `per-pixel` (`d_i = theta`).
    pub normalisation: String,
    /// Exponential-decay prior parameter in `(0, 1)`; IID when absent.
    pub beta: Option<f64>,
    /// Exponent convention of the decay prior: `2k/n` or `zero-to-one`.
    pub exponent: String,
    /// Normaliser `Z` of the decay prior: `one` or `unit-mean`.
    pub z: String,
    /// `log-det` (the thesis', `log2 det(I + A Q A^T / sigma^2)`) or `shannon` (half of it).
    pub convention: String,
}

impl Default for Conditions {
    fn default() -> Self {
        Conditions {
            theta: f64::NAN,
            w: 1.0,
            j: 0.0,
            normalisation: "per-pixel".into(),
            beta: None,
            exponent: "2k/n".into(),
            z: "one".into(),
            convention: "log-det".into(),
        }
    }
}

fn word<'a>(key: &str, value: &str, accepted: &[&'a str]) -> Result<&'a str, ApiError> {
    accepted.iter().copied().find(|a| *a == value).ok_or_else(|| {
        ApiError::value(
            key,
            format!(
                "{key} = {value:?} is not accepted: one of {}",
                accepted.iter().map(|a| format!("{a:?}")).collect::<Vec<_>>().join(", ")
            ),
        )
    })
}

impl Conditions {
    /// Conditions at scene variance `theta`, the rest at their defaults.
    pub fn at(theta: f64) -> Conditions {
        Conditions {
            theta,
            ..Conditions::default()
        }
    }

    /// The MI convention asked for (an unknown word is refused by [`Conditions::model`]).
    pub fn convention(&self) -> Convention {
        if self.convention == "shannon" {
            Convention::Shannon
        } else {
            Convention::LogDet
        }
    }

    /// The factor from the log-det convention to the one asked for (1 or 1/2).
    pub fn mi_factor(&self) -> f64 {
        match self.convention() {
            Convention::LogDet => 1.0,
            Convention::Shannon => 0.5,
        }
    }

    /// The convention in words, for every output that reports MI.
    pub fn convention_words(&self) -> &'static str {
        match self.convention() {
            Convention::LogDet => "log-det convention (the thesis'; default)",
            Convention::Shannon => "Shannon convention (half the thesis' log-det)",
        }
    }

    /// The model these conditions describe; every word and number is checked.
    pub fn model(&self) -> Result<Model, ApiError> {
        word("convention", &self.convention, &["log-det", "shannon"])?;
        let norm = match word("normalisation", &self.normalisation, &["total", "per-pixel"])? {
            "total" => Normalisation::Total,
            _ => Normalisation::PerPixel,
        };
        let exponent = match word("exponent", &self.exponent, &["2k/n", "zero-to-one"])? {
            "2k/n" => DecayExponent::TwoKOverN,
            _ => DecayExponent::ZeroToOne,
        };
        let z = match word("z", &self.z, &["one", "unit-mean"])? {
            "one" => DecayNormaliser::One,
            _ => DecayNormaliser::UnitMean,
        };
        let prior = match self.beta {
            None => Prior::Iid,
            Some(b) => Prior::exp_decay(b, exponent, z)?,
        };
        Ok(Model::new(self.theta, Noise::new(self.w, self.j)?, prior, norm)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_are_checked_and_defaults_are_the_command_lines() {
        let m = Conditions::at(10.0).model().unwrap();
        assert_eq!(
            (m.noise.w, m.noise.j, m.normalisation),
            (1.0, 0.0, Normalisation::PerPixel)
        );
        let bad = Conditions {
            normalisation: "per pixel".into(),
            ..Conditions::at(1.0)
        };
        let e = bad.model().unwrap_err();
        assert_eq!(e.key.as_deref(), Some("normalisation"));
        let e = e.to_string();
        assert!(e.contains("\"per-pixel\"") && e.contains("normalisation"), "{e}");
        assert!(Conditions::default().model().is_err(), "theta must be given");
    }
}
