//! Conditions as the command line and the Python package take them (thesis 3.1, 3.6;
//! `docs/conventions.md` names every reading).

use crate::info::model::{Convention, DecayExponent, DecayNormaliser, Model, Noise, Normalisation, Prior, Word};
use serde::{Deserialize, Serialize};

use super::ApiError;

/// Scene variance, noise, prior and normalisation, and the MI convention to report in.
///
/// Defaults are the command line's: `W = 1`, `J = 0`, per-pixel normalisation (`d_i = theta`),
/// IID prior unless `beta` is given (then `beta^(2k/n)` with `Z = 1`), log-det MI convention. The
/// choices are the `info::model` enums; their words (and defaults) are [`Word::ALL`], which the
/// command line's value lists and Python's accepted words also come from.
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
    pub normalisation: Normalisation,
    /// Exponential-decay prior parameter in `(0, 1)`; IID when absent.
    pub beta: Option<f64>,
    /// Exponent convention of the decay prior: `two-k-over-n` (`2k/n`) or `zero-to-one`.
    pub exponent: DecayExponent,
    /// Normaliser `Z` of the decay prior: `one` or `unit-mean`.
    pub z: DecayNormaliser,
    /// `log-det` (the thesis', `log2 det(I + A Q A^T / sigma^2)`) or `shannon` (half of it).
    pub convention: Convention,
}

impl Default for Conditions {
    fn default() -> Self {
        Conditions {
            theta: f64::NAN,
            w: 1.0,
            j: 0.0,
            normalisation: Normalisation::default_value(),
            beta: None,
            exponent: DecayExponent::default_value(),
            z: DecayNormaliser::default_value(),
            convention: Convention::default_value(),
        }
    }
}

/// The four modelling choices of [`Conditions`] in words, as Python passes them: each is read by
/// its enum's [`Word::parse`], so a bad word is refused naming its key and every accepted word.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConditionWords {
    /// Scene variance.
    pub theta: Option<f64>,
    /// Ambient noise power (default 1).
    pub w: Option<f64>,
    /// Scene intensity (default 0).
    pub j: Option<f64>,
    /// Decay prior parameter.
    pub beta: Option<f64>,
    /// A [`Normalisation`] word.
    pub normalisation: Option<String>,
    /// A [`DecayExponent`] word.
    pub exponent: Option<String>,
    /// A [`DecayNormaliser`] word.
    pub z: Option<String>,
    /// A [`Convention`] word.
    pub convention: Option<String>,
}

fn word<T: Word>(given: &Option<String>) -> Result<T, ApiError> {
    match given {
        None => Ok(T::default_value()),
        Some(w) => T::parse(w).map_err(|e| ApiError::value(T::KEY, e.to_string())),
    }
}

impl ConditionWords {
    /// The typed conditions these words name (every word and number checked by [`Conditions::model`]).
    pub fn parse(&self) -> Result<Conditions, ApiError> {
        let d = Conditions::default();
        let c = Conditions {
            theta: self.theta.unwrap_or(d.theta),
            w: self.w.unwrap_or(d.w),
            j: self.j.unwrap_or(d.j),
            beta: self.beta,
            normalisation: word(&self.normalisation)?,
            exponent: word(&self.exponent)?,
            z: word(&self.z)?,
            convention: word(&self.convention)?,
        };
        c.model()?;
        Ok(c)
    }
}

/// Every modelling word with its default and accepted spellings, keyed by option: what the
/// Python package's defaults are tested against.
pub fn condition_words() -> Vec<(&'static str, &'static str, Vec<&'static str>)> {
    fn one<T: Word>() -> (&'static str, &'static str, Vec<&'static str>) {
        (T::KEY, T::default_value().word(), T::accepted())
    }
    vec![
        one::<Normalisation>(),
        one::<DecayExponent>(),
        one::<DecayNormaliser>(),
        one::<Convention>(),
    ]
}

impl Conditions {
    /// Conditions at scene variance `theta`, the rest at their defaults.
    pub fn at(theta: f64) -> Conditions {
        Conditions {
            theta,
            ..Conditions::default()
        }
    }

    /// The factor from the log-det convention to the one asked for (1 or 1/2).
    pub fn mi_factor(&self) -> f64 {
        match self.convention {
            Convention::LogDet => 1.0,
            Convention::Shannon => 0.5,
        }
    }

    /// The convention in words, for every output that reports MI.
    pub fn convention_words(&self) -> &'static str {
        match self.convention {
            Convention::LogDet => "log-det convention (the thesis'; default)",
            Convention::Shannon => "Shannon convention (half the thesis' log-det)",
        }
    }

    /// The model these conditions describe; every number is checked.
    pub fn model(&self) -> Result<Model, ApiError> {
        let prior = match self.beta {
            None => Prior::Iid,
            Some(b) => Prior::exp_decay(b, self.exponent, self.z)?,
        };
        Ok(Model::new(
            self.theta,
            Noise::new(self.w, self.j)?,
            prior,
            self.normalisation,
        )?)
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
        let bad = ConditionWords {
            theta: Some(1.0),
            normalisation: Some("per pixel".into()),
            ..ConditionWords::default()
        };
        let e = bad.parse().unwrap_err();
        assert_eq!(e.key.as_deref(), Some("normalisation"));
        let e = e.to_string();
        assert!(e.contains("\"per-pixel\"") && e.contains("normalisation"), "{e}");
        assert!(Conditions::default().model().is_err(), "theta must be given");
        let old = ConditionWords {
            theta: Some(1.0),
            beta: Some(0.5),
            exponent: Some("2k/n".into()),
            ..ConditionWords::default()
        };
        assert_eq!(old.parse().unwrap().exponent, DecayExponent::TwoKOverN);
    }
}
