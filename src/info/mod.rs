//! Numerical information theory of masks (thesis 3.1, 3.6-3.10; docs/conventions.md 1-6).
//!
//! Conventions, named everywhere: the transfer matrix is `A = C(a) / n`; eigenvalues of
//! `A` are `a_hat_k / n` with `a_hat` the unnormalised DFT of the mask; noise variance
//! `sigma^2 = (W + p J) / n`; MI in bits, by default the thesis' `log2 det(I + A Q A^T / sigma^2)`
//! (no factor 1/2), with Shannon's value (half of it) beside it. Scene normalisation is
//! explicit: [`model::Normalisation::Total`] (`d_i = theta / n`) or
//! [`model::Normalisation::PerPixel`] (`d_i = theta`).

pub mod apertures;
pub mod dense;
pub mod estimator;
pub mod expectation;
pub mod figures;
pub mod limits;
pub mod mi;
pub mod model;
pub mod montecarlo;
pub mod quad;
pub mod redirect;
pub mod special;
pub mod spectrum;
pub mod toeplitz;

/// Errors of the information engine: each names the bad parameter and what is accepted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InfoError {
    /// A parameter outside its domain.
    #[error("{name} = {} is not accepted: {name} must be {accepted}", crate::display::num(*.value))]
    Domain {
        /// The parameter.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What would be accepted.
        accepted: &'static str,
    },
    /// A word that names no value of a modelling choice.
    #[error("{key} = {value:?} is not accepted: one of {accepted}")]
    Word {
        /// The option.
        key: &'static str,
        /// The word given.
        value: String,
        /// Every accepted word, quoted.
        accepted: String,
    },
    /// A mask or prior of the wrong size.
    #[error("{0}")]
    Size(String),
    /// A numerical procedure did not reach its tolerance.
    #[error("{0}")]
    Accuracy(String),
}

/// Check `x` is finite and `>= 0`.
pub fn nonneg(name: &'static str, x: f64) -> Result<f64, InfoError> {
    if x.is_finite() && x >= 0.0 {
        Ok(x)
    } else {
        Err(InfoError::Domain {
            name,
            value: x,
            accepted: "a finite number >= 0",
        })
    }
}

/// Check `x` is finite and `> 0`.
pub fn positive(name: &'static str, x: f64) -> Result<f64, InfoError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(InfoError::Domain {
            name,
            value: x,
            accepted: "a finite number > 0",
        })
    }
}

/// Compensated (Neumaier) summation: the error is about `2 eps |sum of |x_i||`,
/// independent of the number of terms (a naive sum of `10^7` terms can lose 1e-9).
pub fn accurate_sum(values: impl Iterator<Item = f64>) -> f64 {
    let (s, c) = accurate_sum_parts(values);
    s + c
}

/// [`accurate_sum`] before its last rounding: the running sum and its compensation, so that
/// partial sums from several threads merge ([`merge_sums`]) with the same error bound.
pub fn accurate_sum_parts(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut s, mut c) = (0.0f64, 0.0f64);
    for x in values {
        let t = s + x;
        if s.abs() >= x.abs() {
            c += (s - t) + x;
        } else {
            c += (x - t) + s;
        }
        s = t;
    }
    (s, c)
}

/// Merge compensated partial sums `(s_i, c_i)` ([`accurate_sum_parts`]): the `s_i` are added
/// compensated too, so the result is as accurate as one sum over all the terms.
pub fn merge_sums(parts: &[(f64, f64)]) -> f64 {
    let (s, c) = accurate_sum_parts(parts.iter().map(|p| p.0));
    s + (c + parts.iter().map(|p| p.1).sum::<f64>())
}
