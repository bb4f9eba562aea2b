//! Occluder design (thesis 3.4, 3.5, 3.13, 4.1.2): the candidate apertures a camera designer
//! chooses between, and their ranking by MI under given conditions.
//!
//! - [`menu`]: flat masks at every available scale, resampled to the resolution (the thesis'
//!   "menus" of 3.4-3.5), and the flat family nearest a requested transmissivity.
//! - [`pinhole`]: the optimal circulant box ("pinhole") width by exhaustive 1D search (3.13).
//! - [`edge`]: the edge camera, a non-repeating half-plane occluder (4.1.2), by the dense path.
//! - [`local`]: first-improvement local search (flips and swaps, incremental spectrum) from a start.
//! - [`rank`]: every candidate evaluated and ranked; what `umbra design` prints.
//! - [`rank2d`]: the same for a 2D sensor (3.17): 2D families, separable products, boxes.

pub mod edge;
pub mod exhaustive;
pub mod greedy;
pub mod local;
pub mod menu;
pub mod pinhole;
pub mod rank;
pub mod rank2d;
pub mod toeplitz;

use crate::info::model::{DecayExponent, DecayNormaliser, Model, Noise, Normalisation, Prior};
use crate::info::InfoError;

/// The conditions of the thesis' design figures (3-6, 3-7): `W = 1`, shot noise `J`, per-pixel
/// normalisation, exponential-decay prior with `u_k = 2k/n` and `Z = 1`. `beta` is clamped to
/// `[1e-12, 1 - 1e-12]` so that grid end points stay valid.
pub fn design_model(theta: f64, beta: f64, j: f64) -> Result<Model, InfoError> {
    let prior = Prior::exp_decay(
        beta.clamp(1e-12, 1.0 - 1e-12),
        DecayExponent::TwoKOverN,
        DecayNormaliser::One,
    )?;
    Model::new(theta, Noise::new(1.0, j)?, prior, Normalisation::PerPixel)
}
