//! The flatland light field of a voxelised scene (thesis 3.15, lines 3355-3416, Figs 3-30/3-31):
//! the observation line `z = 0` sees the scene through rays `x(z) = x_o + t z`, one per
//! observation position `x_o` and slope `t`; the scene is a grid of `nx x nz` voxels over
//! `x in [0, 1]`, `z in [z_near, z_far]`.
//!
//! - Linear (tomography) model: a ray's value is the sum of the emissions of the voxels it
//!   passes, one per voxel row (the ray is sampled at each row's central depth): `L = M e`.
//! - Occluding model: voxels are opaque; a ray's value is the emission of the first occupied
//!   voxel it meets from the observation side (0 if none). Nonlinear in the scene.
//!
//! The least-squares non-self-occluding scene of a light field `L` is
//! `e_hat = (M^T M + lambda I)^{-1} M^T L` (thesis line 3402).

use nalgebra::{DMatrix, DVector};

/// The geometry of a flatland light field.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LightFieldGeometry {
    /// Voxel columns over `x in [0, 1]`.
    pub nx: usize,
    /// Voxel rows over `z in [z_near, z_far]`.
    pub nz: usize,
    /// Depth range of the scene.
    pub z_near: f64,
    /// Depth range of the scene.
    pub z_far: f64,
    /// Observation positions over `[0, 1]` (pixel centres).
    pub positions: usize,
    /// Ray slopes over `[-max_slope, max_slope]` (evenly spaced, ends included).
    pub slopes: usize,
    /// The largest slope `|dx/dz|`.
    pub max_slope: f64,
}

impl LightFieldGeometry {
    /// Depth of voxel row `r` (its centre).
    fn row_depth(&self, r: usize) -> f64 {
        self.z_near + (r as f64 + 0.5) / self.nz as f64 * (self.z_far - self.z_near)
    }

    /// The voxel column the ray `(p, s)` crosses at row `r`, if it is inside the scene.
    fn column(&self, p: usize, s: usize, r: usize) -> Option<usize> {
        let xo = (p as f64 + 0.5) / self.positions as f64;
        let t = if self.slopes == 1 {
            0.0
        } else {
            -self.max_slope + 2.0 * self.max_slope * s as f64 / (self.slopes - 1) as f64
        };
        let x = xo + t * self.row_depth(r);
        (0.0..1.0).contains(&x).then_some((x * self.nx as f64) as usize)
    }

    /// Number of rays (rows of [`linear_operator`]).
    pub fn rays(&self) -> usize {
        self.positions * self.slopes
    }

    /// Number of voxels (columns of [`linear_operator`]).
    pub fn voxels(&self) -> usize {
        self.nx * self.nz
    }
}

/// The linear light-field operator `M` (rays x voxels; ray `p * slopes + s`, voxel
/// `r * nx + c`): 1 where the ray passes the voxel.
pub fn linear_operator(g: &LightFieldGeometry) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(g.rays(), g.voxels());
    for p in 0..g.positions {
        for s in 0..g.slopes {
            for r in 0..g.nz {
                if let Some(c) = g.column(p, s, r) {
                    m[(p * g.slopes + s, r * g.nx + c)] = 1.0;
                }
            }
        }
    }
    m
}

/// The occluding light field of opaque voxels `emission` (0 = empty): each ray takes the
/// emission of the first non-empty voxel from the observation side.
pub fn occluding_field(g: &LightFieldGeometry, emission: &[f64]) -> Vec<f64> {
    let mut l = vec![0.0; g.rays()];
    for p in 0..g.positions {
        for s in 0..g.slopes {
            l[p * g.slopes + s] = (0..g.nz)
                .filter_map(|r| g.column(p, s, r).map(|c| emission[r * g.nx + c]))
                .find(|&e| e != 0.0)
                .unwrap_or(0.0);
        }
    }
    l
}

/// What a least-squares non-self-occluding fit of an occluding light field achieves.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FitQuality {
    /// `||M e_hat - L|| / ||L||`: how close the fitted scene's light field is to the true one.
    pub field_residual: f64,
    /// `||e_hat - e|| / ||e||`: how far the fitted scene is from the true voxels.
    pub scene_error: f64,
    /// `||M e - L|| / ||L||`: the true voxels' own light field with occlusion ignored.
    pub ignoring_occlusion: f64,
    /// Rays and voxels.
    pub rays: usize,
    /// Rays and voxels.
    pub voxels: usize,
}

/// Fit `e_hat = (M^T M + lambda I)^{-1} M^T L` to the occluding light field of `emission` and
/// measure it ([`FitQuality`]).
pub fn least_squares_fit(g: &LightFieldGeometry, emission: &[f64], lambda: f64) -> Option<(Vec<f64>, FitQuality)> {
    let m = linear_operator(g);
    let l = DVector::from_vec(occluding_field(g, emission));
    let e = DVector::from_column_slice(emission);
    let normal = m.transpose() * &m + DMatrix::identity(g.voxels(), g.voxels()) * lambda;
    let e_hat = normal.cholesky()?.solve(&(m.transpose() * &l));
    let ln = l.norm().max(f64::MIN_POSITIVE);
    let q = FitQuality {
        field_residual: (&m * &e_hat - &l).norm() / ln,
        scene_error: (&e_hat - &e).norm() / e.norm().max(f64::MIN_POSITIVE),
        ignoring_occlusion: (&m * &e - &l).norm() / ln,
        rays: g.rays(),
        voxels: g.voxels(),
    };
    Some((e_hat.iter().copied().collect(), q))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geometry() -> LightFieldGeometry {
        LightFieldGeometry {
            nx: 8,
            nz: 4,
            z_near: 1.0,
            z_far: 2.0,
            positions: 8,
            slopes: 5,
            max_slope: 0.3,
        }
    }

    #[test]
    fn one_voxel_is_seen_by_the_rays_through_it_and_alone_it_is_linear() {
        let g = geometry();
        let mut e = vec![0.0; g.voxels()];
        e[2 * g.nx + 3] = 2.0;
        let m = linear_operator(&g);
        let lin = &m * DVector::from_column_slice(&e);
        // A single voxel cannot occlude anything: both models agree.
        assert_eq!(lin.as_slice(), occluding_field(&g, &e).as_slice());
        // The straight-up ray from position 3 passes column 3 at every row.
        assert_eq!(m[(3 * g.slopes + 2, 2 * g.nx + 3)], 1.0);
        assert!(lin.iter().filter(|&&v| v > 0.0).count() >= 1);
    }

    #[test]
    fn a_near_voxel_hides_a_far_one_on_the_shared_rays() {
        let g = geometry();
        let mut e = vec![0.0; g.voxels()];
        e[3] = 1.0; // nearest row, column 3
        e[3 * g.nx + 3] = 0.5; // farthest row, column 3
        let occ = occluding_field(&g, &e);
        // The vertical ray from position 3 sees only the near voxel.
        assert_eq!(occ[3 * g.slopes + 2], 1.0);
        let lin = linear_operator(&g) * DVector::from_column_slice(&e);
        assert_eq!(lin[3 * g.slopes + 2], 1.5);
    }
}
