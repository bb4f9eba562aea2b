//! The data of Figs 3-12 and 3-13: MI of random on-off masks against `p` for a correlated
//! scene (J/W = 0 dB, theta/W = 30 dB), simulated and from (3.23), with the limit (3.24).

use super::expectation::onoff_expected_per_pixel;
use super::limits::onoff_correlated_per_pixel;
use super::model::{DecayExponent, DecayNormaliser, Model, Noise, Normalisation, Prior};
use super::montecarlo::{mi_per_pixel, RandomMask};
use super::InfoError;
use serde::Serialize;

/// One `(beta, p)` point.
#[derive(Debug, Clone, Serialize)]
pub struct FigPoint {
    /// Correlation parameter.
    pub beta: f64,
    /// Transmissivity.
    pub p: f64,
    /// Simulated mean MI per pixel (bits) and its 95% half-width.
    pub simulated: (f64, f64),
    /// Eq 3.23 at this `n`.
    pub formula: f64,
    /// The `n -> infinity` limit (3.24).
    pub limit: f64,
}

/// Compute the figure for length `n` with `masks` random masks per point.
pub fn onoff_correlated_figure(
    n: usize,
    masks: usize,
    betas: &[f64],
    ps: &[f64],
    seed: u64,
) -> Result<Vec<FigPoint>, InfoError> {
    let (w, j, theta) = (1.0, 1.0, 1000.0);
    let mut out = Vec::new();
    for &beta in betas {
        let prior = Prior::exp_decay(beta, DecayExponent::TwoKOverN, DecayNormaliser::One)?;
        let model = Model::new(theta, Noise::new(w, j)?, prior, Normalisation::PerPixel)?;
        for &p in ps {
            let e = mi_per_pixel(RandomMask::OnOff { p }, n, &model, masks, seed)?;
            out.push(FigPoint {
                beta,
                p,
                simulated: (e.mean, e.half_width),
                formula: onoff_expected_per_pixel(n, p, &model)?,
                limit: onoff_correlated_per_pixel(p * (1.0 - p) * theta / (w + p * j), beta)?.value,
            });
        }
    }
    Ok(out)
}
