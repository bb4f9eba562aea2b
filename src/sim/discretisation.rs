//! One continuous scene and its noise on the planned pixel grids (thesis 3.7.5, 3.11;
//! `docs/conventions.md`, "Scene priors" and "Discretisation"): a scene pixel of a stretched
//! grid covers `(n_s / n)^dim` nominal pixels, so its variance is `theta (n_s / n)^dim`; the
//! noise on `N_o` observation values at nominal `N` values (`n` in 1D, `n^2` in 2D) is
//! `sigma^2 = (W + p J) N_o / N^2`; the exponential-decay exponent is referred to the nominal
//! grid, `u_j = 2j / n` on every grid. The simulator's run, the claims that simulate and the
//! Python package all take these numbers from here.

use super::operator::Operator;
use super::prior::ScenePrior;
use super::reconstruct::Reconstructor;
use super::scene::{PriorKind, SceneError};
use crate::info::model::Noise;
use serde::Serialize;

/// The pixel grids of a plan: nominal resolution and the scene and observation pixels per plane
/// (per side in 2D).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Grids {
    /// 1 (flatland) or 2.
    pub dimension: u8,
    /// Nominal resolution `n`.
    pub n: usize,
    /// Scene pixels `n_s`.
    pub n_scene: usize,
    /// Observation pixels `n_o`.
    pub n_obs: usize,
}

/// The scene prior as declared: its kind, `beta` for an exponential decay, and its mean.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PriorSetting {
    /// IID or exponential decay.
    pub kind: PriorKind,
    /// The decay's `beta` (0.5 when absent).
    pub beta: Option<f64>,
    /// Scene mean.
    pub mean: f64,
}

/// The numbers a reconstruction is set up with.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Discretisation {
    /// The grids.
    pub grids: Grids,
    /// `n_s / n`.
    pub stretch: f64,
    /// Scene variance `theta` per nominal pixel.
    pub theta: f64,
    /// Variance of one scene pixel, `theta (n_s / n)^dim`.
    pub pixel_variance: f64,
    /// Ambient noise `W` and scene intensity `J`.
    pub noise: Noise,
    /// Mean transmissivity `p` of the occluder (1 for glass).
    pub p: f64,
    /// The shot-noise term `p J`.
    pub shot_noise: f64,
    /// Noise variance per observation value, `(W + p J) N_o / N^2`.
    pub sigma2: f64,
    /// The prior.
    pub prior: PriorSetting,
}

impl Discretisation {
    /// The discretisation of a scene of variance `theta` under `noise`, with an occluder of
    /// mean transmissivity `p`, on `grids`.
    pub fn new(grids: Grids, theta: f64, noise: Noise, p: f64, prior: PriorSetting) -> Discretisation {
        let stretch = grids.n_scene as f64 / grids.n as f64;
        let two_d = grids.dimension == 2;
        let (n_obs, n_nom) = if two_d {
            (grids.n_obs * grids.n_obs, grids.n * grids.n)
        } else {
            (grids.n_obs, grids.n)
        };
        let shot_noise = p * noise.j;
        Discretisation {
            grids,
            stretch,
            theta,
            pixel_variance: theta * if two_d { stretch * stretch } else { stretch },
            noise,
            p,
            shot_noise,
            sigma2: (noise.w + shot_noise) * n_obs as f64 / (n_nom as f64 * n_nom as f64),
            prior,
        }
    }

    /// The scene prior on the scene grid, its exponent referred to the nominal grid.
    pub fn scene_prior(&self) -> Result<ScenePrior, SceneError> {
        Ok(
            ScenePrior::new(self.prior.kind, self.prior.beta, self.pixel_variance, self.prior.mean)?
                .with_reference(self.grids.n),
        )
    }

    /// The image side of a 2D scene plane (`None` in 1D), as the reconstruction needs it.
    pub fn side(&self) -> Option<usize> {
        (self.grids.dimension == 2).then_some(self.grids.n_scene)
    }
}

/// The scene and noise an operator is evaluated under, through the simulator's discretisation
/// ([`Discretisation`]): nominal resolution `n`, scene variance `theta`, an IID prior or an
/// exponential decay referred to the nominal grid (one continuous scene at every resolution),
/// and the noise `W`, `J`.
#[derive(Debug, Clone, Copy)]
pub struct Evaluation {
    /// Nominal resolution.
    pub n: usize,
    /// Scene variance.
    pub theta: f64,
    /// Exponential-decay parameter (`None`: IID).
    pub beta: Option<f64>,
    /// Ambient and shot noise.
    pub noise: Noise,
}

impl Evaluation {
    /// The discretisation of `op` (one plane of `op.cols()` scene and `op.rows()` observation
    /// pixels) for an occluder of mean transmissivity `p`.
    pub fn discretisation(&self, op: &Operator, p: f64) -> Discretisation {
        Discretisation::new(
            Grids {
                dimension: 1,
                n: self.n,
                n_scene: op.cols(),
                n_obs: op.rows(),
            },
            self.theta,
            self.noise,
            p,
            PriorSetting {
                kind: if self.beta.is_some() {
                    PriorKind::ExpDecay
                } else {
                    PriorKind::Iid
                },
                beta: self.beta,
                mean: 0.0,
            },
        )
    }

    /// Thesis-convention MI (bits) of `op` by the dense route.
    pub fn mi(&self, op: &Operator, p: f64) -> Result<f64, SceneError> {
        let d = self.discretisation(op, p);
        let dense = Operator::Dense(op.to_dense()?);
        Reconstructor::new(&dense, &d.scene_prior()?, d.sigma2, None)?
            .figures()
            .mi_bits
            .ok_or_else(|| SceneError::Internal("the dense route gave no MI".into()))
    }

    /// Modes of `op` resolved above the noise (eigenvalues of `A Q A^T / sigma^2 >= 1`).
    pub fn modes(&self, op: &Operator, p: f64) -> Result<usize, SceneError> {
        let d = self.discretisation(op, p);
        let a = op.to_dense()?;
        let prior = d.scene_prior()?;
        let q = crate::info::dense::circulant_from_spectrum(&prior.spectrum(op.cols()));
        Ok(crate::info::dense::resolved_modes_dense(&a, &q, d.sigma2, 1.0))
    }
}
