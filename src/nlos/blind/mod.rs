//! Blind occluder estimation from video (thesis 4.5): recover an unknown binary occluder, and
//! then the hidden moving scene, from a video of the observation plane alone.
//!
//! The model is (4.1): every frame is the full 2D convolution of the scene with the occluder,
//! `Y[t] = A * X[t]`, plus IID Gaussian noise, per colour channel. The occluder's cells are at
//! the observation's pixel pitch, so an `s x s` scene and an `m x m` occluder give
//! `(s + m - 1) x (s + m - 1)` frames (docs/conventions.md section 8d).
//!
//! - [`model`]: images, simulated videos (a seeded random binary occluder, moving blobs or
//!   switching lights, the SNR and where it is measured) and the derived videos `Y_mu`, `Y_D`.
//! - [`estimate`]: Algorithm 1 with every ambiguity of its pseudocode a declared reading.
//! - [`metrics`]: recovery modulo the shift, scale and half-turn the problem cannot see.
//! - [`reconstruct`]: the regularised inversion (4.3) with a given occluder.
//! - [`phase`]: the phase-retrieval baseline of 4.5.15 (alternating projections).
//! - [`joint`]: the joint gradient-descent baseline of 4.5.15.
//! - [`picture`]: montages and frames as PNG.
//! - [`online`]: the online variant of 4.5.16, its scoring function and replacement rule.
//! - [`study`]: measured properties (recovery against iterations, the best regulariser, the
//!   assumed scene size, reconstruction with the recovered occluder) for claims and figures.

pub mod estimate;
pub mod joint;
pub mod metrics;
pub mod model;
pub mod online;
pub mod phase;
pub mod picture;
pub mod reconstruct;
pub mod study;

pub use model::Image;

/// Why a blind-deconvolution input was refused: the parameter (or frame) at fault, what it was
/// and what is accepted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BlindError {
    /// A parameter out of its domain.
    #[error("{name} = {got}: {accepted}")]
    Parameter {
        /// The parameter's name as the user spells it.
        name: &'static str,
        /// What was given.
        got: String,
        /// What is accepted.
        accepted: String,
    },
    /// A video that cannot be used.
    #[error("{0}")]
    Video(String),
}

pub(crate) fn bad(name: &'static str, got: impl ToString, accepted: impl ToString) -> BlindError {
    BlindError::Parameter {
        name,
        got: got.to_string(),
        accepted: accepted.to_string(),
    }
}
