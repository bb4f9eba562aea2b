//! Claims on light fields (thesis 3.15): what a least-squares non-self-occluding scene fitted to
//! an occluding scene's light field reproduces.

use crate::claims::params::Check;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::sim::lightfield::{least_squares_fit, LightFieldGeometry};
use serde::Deserialize;

/// Checker for `lightfield-fit` (thesis 3.15, Figs 3-30/3-31).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightFieldFit {
    n: u64,
    nz: u64,
    z_range: [f64; 2],
    max_slope: f64,
    /// `(row, first column, end column, emission)` of each frame, nearest first.
    frames: Vec<(u64, u64, u64, f64)>,
    lambda: f64,
    /// The fitted light field counts as "very close" below this relative residual.
    close: f64,
    /// The contrast the claim draws: the scene's relative error must exceed the light field's
    /// relative residual by at least this factor.
    contrast: f64,
}

impl Check for LightFieldFit {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        crate::claims::params::in_range("n", self.n, 4, 96)?;
        crate::claims::params::in_range("nz", self.nz, 2, 48)?;
        for &(r, a, b, _) in &self.frames {
            if r >= self.nz || a >= b || b > self.n {
                return Err(crate::claims::params::out_of_range(
                    "frames",
                    format!(
                        "({r}, {a}, {b}): need row < nz = {} and first < end <= n = {}",
                        self.nz, self.n
                    ),
                ));
            }
        }
        Ok(())
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let n = self.n as usize;
        let g = LightFieldGeometry {
            nx: n,
            nz: self.nz as usize,
            z_near: self.z_range[0],
            z_far: self.z_range[1],
            positions: n,
            slopes: n,
            max_slope: self.max_slope,
        };
        let mut e = vec![0.0; g.voxels()];
        for &(r, a, b, v) in &self.frames {
            for c in a..b {
                e[r as usize * n + c as usize] = v;
            }
        }
        let (_, q) = least_squares_fit(&g, &e, self.lambda)
            .ok_or_else(|| ClaimError::Check("M^T M + lambda I is not positive definite".into()))?;
        let nf = n as f64;
        let summary = format!(
            "the least-squares non-self-occluding scene (lambda = {}) reproduces the occluding scene's light field to {:.1}% (relative residual) while missing the scene itself by {:.0}%, {:.1} times worse; the true voxels with occlusion ignored are {:.1}% off the same light field. Storage: {} rays for {} voxels here (n positions x n slopes against n x {} voxels: equal when the depth grid is n, the footnote's flatland case); in 3D at n = {n}, n^4 = {:.0} light-field entries against n^3 = {:.0} voxels",
            self.lambda,
            100.0 * q.field_residual,
            100.0 * q.scene_error,
            q.scene_error / q.field_residual,
            100.0 * q.ignoring_occlusion,
            q.rays,
            q.voxels,
            self.nz,
            nf.powi(4),
            nf.powi(3)
        );
        let v = if q.field_residual <= self.close && q.scene_error >= self.contrast * q.field_residual {
            Verdict::Supported
        } else {
            Verdict::Refuted
        };
        Ok(Outcome::new(v, summary).with_evidence(vec![format!(
            "field residual {:.4e}, scene error {:.4e} ({:.1} times the residual), light field of the true voxels without occlusion {:.4e}; thresholds close = {}, contrast = {}",
            q.field_residual,
            q.scene_error,
            q.scene_error / q.field_residual,
            q.ignoring_occlusion,
            self.close,
            self.contrast
        )]))
    }
}
