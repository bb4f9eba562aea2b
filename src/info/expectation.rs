//! Finite-n expected MI of random on-off masks in the form of the thesis' Lemma 3.7.1 /
//! eq 3.23: the DC term exactly (its magnitude is the number of open cells,
//! `K ~ Binomial(n, p)`), plus, for each AC frequency, the expectation under the
//! Gaussian law `|a_hat_k|^2 = n p(1-p) E`, `E ~ Exp(1)` (chi-squared with two degrees of
//! freedom over 2). The AC law is exact for Gaussian entries and conjectured (the thesis'
//! universality conjecture) for Bernoulli ones; Monte Carlo tests it.
//!
//! Accuracy (measured against a 320-bit reference, `docs/accuracy.md`): within `3e-14` relative
//! for `n` up to 4001, limited by statrs' Binomial probabilities; both sums are compensated.

use super::limits::expected_ln1p_exp;
use super::model::Model;
use super::InfoError;
use statrs::distribution::{Binomial, Discrete};
use std::f64::consts::LN_2;

/// Expected thesis-convention MI per pixel (bits) of a Bernoulli(`p`) mask of length `n`.
pub fn onoff_expected_per_pixel(n: usize, p: f64, model: &Model) -> Result<f64, InfoError> {
    if !(p > 0.0 && p < 1.0) {
        return Err(InfoError::Domain {
            name: "p",
            value: p,
            accepted: "strictly between 0 and 1",
        });
    }
    let d = model.scene_spectrum(n)?;
    let noise = model.noise.power(p);
    let bin = Binomial::new(p, n as u64).map_err(|e| InfoError::Accuracy(e.to_string()))?;
    // Both sums compensated: n terms of similar size would lose log2(n) ulps.
    let dc = super::accurate_sum((0..=n as u64).map(|k| {
        let s = d[0] * (k * k) as f64 / (n as f64 * noise);
        bin.pmf(k) * s.ln_1p()
    })) / LN_2;
    let ac = super::accurate_sum(d[1..].iter().map(|dk| expected_ln1p_exp(dk * p * (1.0 - p) / noise))) / LN_2;
    Ok((dc + ac) / n as f64)
}

/// The `p` maximising [`onoff_expected_per_pixel`] (grid of 99 points, then golden section).
pub fn onoff_pstar_finite(n: usize, model: &Model) -> Result<f64, InfoError> {
    let f = |p: f64| onoff_expected_per_pixel(n, p, model);
    let mut best = (0.5, f64::NEG_INFINITY);
    for i in 1..100 {
        let p = i as f64 / 100.0;
        let v = f(p)?;
        if v > best.1 {
            best = (p, v);
        }
    }
    crate::stats::golden_max(f, (best.0 - 0.01).max(1e-6), (best.0 + 0.01).min(1.0 - 1e-6), 60)
}
