//! The flatland light-field transfer of thesis 4.3-4.4 (Inferring Light Fields from Shadows,
//! Figs 4-16, 4-17): a light field parametrised at the scene line, its rays carried to an
//! observation line, with or without an occluder between.
//!
//! **Geometry.** The scene line `z = 0` holds `nx` positions `x_i` (cell centres of `[0, 1]`);
//! each position emits along `nu` slopes `u_j` (evenly spaced in `[-u_max, u_max]`): the light
//! field `L(x_i, u_j)`, `nx nu` unknowns. The ray `(i, j)` reaches the observation line `z = D`
//! at `x_i + D u_j` and lands in one of `np` pixels of equal width covering
//! `[-u_max D, 1 + u_max D]` (every ray lands). An occluder at `z = d` (`0 < d < D`), a 0/1
//! pattern of cells over the same span, blocks the ray when the cell at `x_i + d u_j` is opaque.
//!
//! **The transfer matrix** `A` (`np x nx nu`) has `A[k, (i, j)] = 1` when ray `(i, j)` lands in
//! pixel `k` unblocked: at most one nonzero per column, so `A` is sparse, and its rank is exactly
//! the number of pixels some ray reaches, at most `np`: row-deficient whenever `np < nx nu`.
//!
//! **A diffuse scene** emits alike in every direction, `L(x_i, u_j) = s_i`: its observation is
//! `y = B s` with `B = A P`, `P` the `nx nu x nx` replication over slopes. Without an occluder
//! `B` is a box blur (each pixel sums the positions within `D u_max` of it); an occluder codes it.

use nalgebra::DMatrix;

/// A flatland light-field setting (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct LightFieldSetting {
    /// Scene positions.
    pub nx: usize,
    /// Slopes per position.
    pub nu: usize,
    /// Largest slope.
    pub u_max: f64,
    /// Observation pixels.
    pub np: usize,
    /// Distance of the observation line.
    pub depth: f64,
    /// The occluder's distance from the scene and its cells (1 open), when there is one.
    pub occluder: Option<(f64, Vec<u8>)>,
}

impl LightFieldSetting {
    /// Pixel of the observation line that the ray `(i, j)` reaches, and whether it is blocked.
    fn ray(&self, i: usize, j: usize) -> (usize, bool) {
        let x = (i as f64 + 0.5) / self.nx as f64;
        let u = if self.nu == 1 {
            0.0
        } else {
            -self.u_max + 2.0 * self.u_max * j as f64 / (self.nu - 1) as f64
        };
        let lo = -self.u_max * self.depth;
        let span = 1.0 + 2.0 * self.u_max * self.depth;
        let cell =
            |pos: f64, cells: usize| (((pos - lo) / span * cells as f64).floor().max(0.0) as usize).min(cells - 1);
        let k = cell(x + self.depth * u, self.np);
        let blocked = match &self.occluder {
            Some((d, cells)) => cells[cell(x + d * u, cells.len())] == 0,
            None => false,
        };
        (k, blocked)
    }

    /// The transfer matrix `A` (`np x nx nu`, column `i nu + j` for ray `(i, j)`).
    pub fn transfer(&self) -> DMatrix<f64> {
        let mut a = DMatrix::zeros(self.np, self.nx * self.nu);
        for i in 0..self.nx {
            for j in 0..self.nu {
                let (k, blocked) = self.ray(i, j);
                if !blocked {
                    a[(k, i * self.nu + j)] = 1.0;
                }
            }
        }
        a
    }

    /// The exact rank of `A`: the number of pixels some unblocked ray reaches (its columns are
    /// zero or unit vectors).
    pub fn rank(&self) -> usize {
        let mut hit = vec![false; self.np];
        for i in 0..self.nx {
            for j in 0..self.nu {
                let (k, blocked) = self.ray(i, j);
                hit[k] |= !blocked;
            }
        }
        hit.iter().filter(|&&h| h).count()
    }

    /// The diffuse-scene operator `B = A P` (`np x nx`): pixel `k`'s count of unblocked rays
    /// from position `i`.
    pub fn diffuse(&self) -> DMatrix<f64> {
        let mut b = DMatrix::zeros(self.np, self.nx);
        for i in 0..self.nx {
            for j in 0..self.nu {
                let (k, blocked) = self.ray(i, j);
                if !blocked {
                    b[(k, i)] += 1.0;
                }
            }
        }
        b
    }
}

/// Singular values, largest first.
pub fn singular_values(m: &DMatrix<f64>) -> Vec<f64> {
    let mut s: Vec<f64> = m.clone().svd(false, false).singular_values.iter().copied().collect();
    s.sort_by(|a, b| b.total_cmp(a));
    s
}

/// `log2 det(I + g B^T B)` over the singular values of `B`: the MI of an IID scene of variance
/// `g` (relative to the noise) seen through `B` (the thesis' convention, 1.4).
pub fn mi_bits(singular: &[f64], g: f64) -> f64 {
    singular.iter().map(|s| (g * s * s).ln_1p()).sum::<f64>() / std::f64::consts::LN_2
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setting(occluder: Option<(f64, Vec<u8>)>) -> LightFieldSetting {
        LightFieldSetting {
            nx: 12,
            nu: 9,
            u_max: 0.5,
            np: 20,
            depth: 1.0,
            occluder,
        }
    }

    #[test]
    fn rank_is_the_pixels_reached_and_matches_the_svd() {
        for occ in [
            None,
            Some((0.5, (0..16).map(|c| ((c * 5 + 1) % 3 != 0) as u8).collect())),
        ] {
            let s = setting(occ);
            let a = s.transfer();
            // Every column has at most one 1.
            for c in 0..a.ncols() {
                assert!(a.column(c).iter().filter(|&&v| v != 0.0).count() <= 1);
            }
            let numeric = singular_values(&a).iter().filter(|&&v| v > 1e-9).count();
            assert_eq!(s.rank(), numeric);
            assert!(s.rank() <= s.np && s.np < s.nx * s.nu);
            // B = A P: the row sums of A over each position's slopes.
            let b = s.diffuse();
            for k in 0..s.np {
                for i in 0..s.nx {
                    let sum: f64 = (0..s.nu).map(|j| a[(k, i * s.nu + j)]).sum();
                    assert_eq!(b[(k, i)], sum);
                }
            }
        }
    }

    #[test]
    fn without_an_occluder_a_ray_lands_where_the_line_says() {
        // Position 0 (x = 1/24) along slope u_max = 0.5 at D = 1 lands at x = 13/24, in pixel
        // floor((13/24 + 0.5) / 2 * 20) = 10.
        let s = setting(None);
        assert_eq!(s.ray(0, 8), (10, false));
        // An all-opaque occluder blocks every ray.
        let s = setting(Some((0.5, vec![0; 8])));
        assert_eq!(s.rank(), 0);
    }
}
