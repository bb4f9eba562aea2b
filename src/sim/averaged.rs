//! The naive square discretisation of an off-halfway occluder (thesis 3.11, Fig 3-21 middle):
//! `n x n`, each entry the fraction of the observation pixel from which the scene pixel's
//! centre is visible, so entries are non-binary wherever a mask edge falls inside the pixel's
//! footprint on the occluder. At depth 1/2 every footprint is exactly one mask cell and this
//! is the binary halfway operator; the exact alternative is the stretched rectangular
//! Toeplitz operator ([`super::plan`]).

use super::geometry::{obs_pos, scene_pos};
use nalgebra::DMatrix;

/// `A_ij = (1/n) (fraction open of u in [u(s_j, x_lo), u(s_j, x_hi)])` over the observation
/// pixel `i`, for the `2n - 1` cells of width `1/(2n)` (or `n` cells repeating), occluder at
/// fraction `f`. Exact (interval lengths, no sampling).
pub fn averaged_square(cells: &[f64], n: usize, repeat: bool, f: f64) -> DMatrix<f64> {
    averaged_square_sub(cells, n, repeat, f, 1)
}

/// The entries of an averaged transfer matrix (of `n` observation pixels, open entries `1/n`)
/// that are neither 0 nor `1/n`: thesis 3.11's "nonbinary elements", which exist only because
/// scene and observation are cut into pixels. An entry counts when `1e-12 < n A_ij < 1 - 1e-12`
/// (the interval lengths are exact to rounding).
pub fn nonbinary_entries(m: &DMatrix<f64>, n: usize) -> usize {
    m.iter()
        .filter(|&&x| {
            let v = x * n as f64;
            v > 1e-12 && v < 1.0 - 1e-12
        })
        .count()
}

/// The `2n - 1` cells of a fixed occluder at resolution `n`: the pattern of `pattern.len()`
/// equal segments sampled at each cell's centre, so its number of edges stays that of the
/// pattern however fine `n` is.
pub fn fixed_pattern_cells(pattern: &[f64], n: usize) -> Vec<f64> {
    let m = 2 * n - 1;
    (0..m)
        .map(|k| pattern[((2 * k + 1) * pattern.len()) / (2 * m)])
        .collect()
}

/// The same averaged also over the scene pixel, by the midpoint rule on `sub` points of it
/// (the t-averaged fraction is piecewise linear in `s`, so the rule's error is
/// `O(1/sub^2)` near the kinks): the full cell average of the continuous transfer function
/// (Fig 3-21). Not binary even at depth 1/2.
pub fn averaged_square_full(cells: &[f64], n: usize, repeat: bool, f: f64, sub: usize) -> DMatrix<f64> {
    averaged_square_sub(cells, n, repeat, f, sub.max(1))
}

/// The same with the roles swapped: each entry averages the mask over the scene pixel, the
/// observation point-sampled at its pixel centre: `A_ij = (1/n) (fraction open of
/// u in [u(s_j - h, x_i), u(s_j + h, x_i)])`, `h = 1/(2n)`. Exact (interval lengths); binary at
/// depth 1/2, like [`averaged_square`], and its mirror image in the roles of the two planes.
pub fn averaged_square_scene(cells: &[f64], n: usize, repeat: bool, f: f64) -> DMatrix<f64> {
    let half = 0.5 / n as f64;
    DMatrix::from_fn(n, n, |i, j| {
        let (x, s) = (obs_pos(i, n), scene_pos(j, n));
        let (a, b) = ((1.0 - f) * x + f * (s - half), (1.0 - f) * x + f * (s + half));
        open_fraction(cells, n, repeat, a, b) / n as f64
    })
}

/// A finely sampled continuum: the `n` observation pixels (each averaged over its width) of a
/// scene point-sampled on `n r` sub-pixels, entries `(1/(n r))` times the open fraction, an
/// `n x (n r)` matrix. With the scene's pixel variance scaled by `n_s / n = r` (white noise of
/// the same density), its MI converges to that of the continuous scene as `r` grows; the
/// square discretisations and the stretched operator are compared against it (3.11).
pub fn continuum_operator(cells: &[f64], n: usize, repeat: bool, f: f64, r: usize) -> DMatrix<f64> {
    let ns = n * r.max(1);
    let half = 0.5 / n as f64;
    DMatrix::from_fn(n, ns, |i, j| {
        let (x, s) = (obs_pos(i, n), scene_pos(j, ns));
        let (a, b) = ((1.0 - f) * (x - half) + f * s, (1.0 - f) * (x + half) + f * s);
        open_fraction(cells, n, repeat, a, b) / ns as f64
    })
}

/// [`averaged_square`] at depth `f = k / (2n)` (non-repeating `2n - 1` cells of 0/1) in exact
/// integers: every interval end and cell boundary is a multiple of `1/(4n^2)`, so
/// `M_ij = (open length of the interval, in units of 1/(4n^2))` is an integer and
/// `A = M / (2 n (2n - k))`. Observation pixel `i` spans `[(2n-k) 2i', (2n-k)(2i'+2)]` plus the
/// scene term `k (2j + 1)`, `i' = n - 1 - i` (observation pixels run right to left, as in
/// [`averaged_square`]); cell `c` spans `[(2c+1) n, (2c+3) n]`, the end cells extended.
pub fn averaged_square_integer(cells: &[u8], n: usize, k: usize) -> Vec<Vec<i64>> {
    let (n_, k_) = (n as i64, k as i64);
    let lo = |c: usize| if c == 0 { i64::MIN / 4 } else { (2 * c as i64 + 1) * n_ };
    let hi = |c: usize| {
        if c == 2 * n - 2 {
            i64::MAX / 4
        } else {
            (2 * c as i64 + 3) * n_
        }
    };
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let shift = k_ * (2 * j as i64 + 1);
                    // Observation pixels are labelled right to left (`geometry::obs_pos`).
                    let ii = (n - 1 - i) as i64;
                    let (a, b) = ((2 * n_ - k_) * 2 * ii + shift, (2 * n_ - k_) * (2 * ii + 2) + shift);
                    (0..2 * n - 1)
                        .map(|c| cells[c] as i64 * (b.min(hi(c)) - a.max(lo(c))).max(0))
                        .sum()
                })
                .collect()
        })
        .collect()
}

/// The simulator's stretched operator at depth `k / (2n)` for `2n - 1` cells: `2n - k`
/// observation by `k` scene pixels (its recipe, built as a scene at that depth would build it:
/// thesis 3.11, the exact alternative to [`averaged_square`]).
pub fn stretched_operator(
    cells: &[f64],
    n: usize,
    k: usize,
) -> Result<super::operator::Operator, super::scene::SceneError> {
    let occ = super::occluder::Occluder::line(cells.to_vec(), n, false)?;
    super::plan::Recipe::StretchedToeplitz { ns: k, no: 2 * n - k }.build(&occ)
}

/// How the square matrix averages the continuous transfer function (thesis 3.11, Fig 3-21).
#[derive(Debug, Clone, Copy, serde::Deserialize, serde::Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Averaging {
    /// Over each observation pixel, the scene point-sampled (binary at halfway).
    ObservationPixel,
    /// Over each scene pixel, the observation point-sampled (binary at halfway).
    ScenePixel,
}

/// `len` seeded 0/1 cells (each open with probability 1/2), stream `stream` of the ChaCha
/// generator seeded by `seed`.
pub fn random_cells(len: usize, seed: u64, stream: u64) -> Vec<f64> {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    (0..len)
        .map(|_| f64::from(u8::from(rng.random::<f64>() < 0.5)))
        .collect()
}

/// One depth `k / (2n)` of [`compare_depths`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DepthStats {
    /// Depth index.
    pub k: usize,
    /// The smallest ratio (averaged MI) / (stretched MI) over the masks.
    pub lowest_ratio: f64,
    /// Mean `|MI - MI_continuum|` (bits) of the stretched operator and of the observation- and
    /// scene-pixel averages.
    pub distance: [f64; 3],
    /// The first mask's stretched and averaged MI (bits).
    pub first_mask: (f64, f64),
}

/// The stretched operator and the square averages against a finely sampled continuum
/// ([`continuum_operator`] with `r` sub-pixels) at each depth of `ks`, over `masks` seeded
/// random masks, each evaluated by `at` (thesis 3.11, Fig 3-22).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DepthComparison {
    /// Per depth, in the order of `ks`.
    pub depths: Vec<DepthStats>,
    /// `max |stretched - averaged| / stretched` at halfway over the masks.
    pub halfway_gap: f64,
    /// The continuum's own relative change from `r` to `2r` sub-pixels (first mask).
    pub refine_change: f64,
}

/// Compute [`DepthComparison`] (parallel over depths).
pub fn compare_depths(
    n: usize,
    ks: &[usize],
    masks: u64,
    seed: u64,
    averaging: Averaging,
    at: &super::discretisation::Evaluation,
    r: usize,
) -> Result<DepthComparison, super::scene::SceneError> {
    use super::operator::Operator;
    use rayon::prelude::*;
    let mut depths: Vec<DepthStats> = ks
        .iter()
        .map(|&k| DepthStats {
            k,
            lowest_ratio: f64::INFINITY,
            distance: [0.0; 3],
            first_mask: (0.0, 0.0),
        })
        .collect();
    let (mut halfway_gap, mut refine_change) = (0.0f64, 0.0f64);
    for m in 0..masks {
        let cells = random_cells(2 * n - 1, seed, m);
        let p = cells.iter().sum::<f64>() / cells.len() as f64;
        let rows = ks
            .par_iter()
            .map(|&k| {
                let f = k as f64 / (2 * n) as f64;
                let s = at.mi(&stretched_operator(&cells, n, k)?, p)?;
                let obs = at.mi(&Operator::Dense(averaged_square(&cells, n, false, f)), p)?;
                let scn = at.mi(&Operator::Dense(averaged_square_scene(&cells, n, false, f)), p)?;
                let a = match averaging {
                    Averaging::ObservationPixel => obs,
                    Averaging::ScenePixel => scn,
                };
                let cont = at.mi(&Operator::Dense(continuum_operator(&cells, n, false, f, r)), p)?;
                // The continuum's own convergence, on the first mask: r against 2r.
                let change = if m == 0 {
                    let c2 = at.mi(&Operator::Dense(continuum_operator(&cells, n, false, f, 2 * r)), p)?;
                    (c2 - cont).abs() / c2
                } else {
                    0.0
                };
                Ok((s, a, [(s - cont).abs(), (obs - cont).abs(), (scn - cont).abs()], change))
            })
            .collect::<Result<Vec<_>, super::scene::SceneError>>()?;
        for (d, &(s, a, dist, change)) in depths.iter_mut().zip(&rows) {
            if d.k == n {
                halfway_gap = halfway_gap.max((s - a).abs() / s);
            }
            d.lowest_ratio = d.lowest_ratio.min(a / s);
            for (acc, x) in d.distance.iter_mut().zip(dist) {
                *acc += x / masks as f64;
            }
            refine_change = refine_change.max(change);
            if m == 0 {
                d.first_mask = (s, a);
            }
        }
    }
    Ok(DepthComparison {
        depths,
        halfway_gap,
        refine_change,
    })
}

/// The rank of an off-halfway occluder's transfer matrix at depth `f = k / (2n)` (thesis 3.11,
/// lines 2931-2935: "skewing those diagonals decreases the rank"), in both discretisations.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SkewRank {
    /// Depth index: the occluder is `k / (2n)` of the way from the observation to the scene.
    pub k: usize,
    /// Exact rank of the stretched binary Toeplitz operator (`k` scene x `2n - k` observation
    /// pixels), by fraction-free elimination in integers.
    pub stretched: usize,
    /// Its shape's bound `min(k, 2n - k)`.
    pub stretched_bound: usize,
    /// Whether the averaged square operator ([`averaged_square`]) is singular, decided
    /// exactly: its determinant in integers ([`averaged_square_integer`]) is zero.
    pub averaged_singular: bool,
    /// `sigma_min / sigma_max` of the averaged square operator.
    pub averaged_sigma_ratio: f64,
}

/// [`SkewRank`] at every depth index `k` of `ks` for the `2n - 1` cells `cells` (0/1).
pub fn skew_ranks(cells: &[f64], n: usize, ks: &[usize]) -> Result<Vec<SkewRank>, super::scene::SceneError> {
    use super::plan::Recipe;
    let occ = super::occluder::Occluder::line(cells.to_vec(), n, false)?;
    ks.iter()
        .map(|&k| {
            if k == 0 || k >= 2 * n {
                return Err(super::scene::SceneError::Key {
                    key: "k".into(),
                    message: format!("depth index {k}: accepted 1..{} (depth k/(2n) strictly inside)", 2 * n),
                });
            }
            let st = Recipe::StretchedToeplitz { ns: k, no: 2 * n - k }
                .build(&occ)?
                .to_dense()?;
            // Entries are 0 or 1/k: scale to integers and insist they are exactly that.
            let ints: Vec<i128> = st.transpose().iter().map(|&x| (x * k as f64).round() as i128).collect();
            if st.iter().any(|&x| (x * k as f64 - (x * k as f64).round()).abs() > 1e-9) {
                return Err(super::scene::SceneError::Internal(
                    "the stretched operator is not binary".into(),
                ));
            }
            let stretched = crate::exact::rank::rank_i128(&ints, st.nrows(), st.ncols())
                .ok_or_else(|| super::scene::SceneError::Internal("exact rank overflowed i128".into()))?;
            let av = averaged_square(cells, n, false, k as f64 / (2 * n) as f64);
            let sv = av.svd(false, false).singular_values;
            let bits: Vec<u8> = cells.iter().map(|&x| x as u8).collect();
            let det = crate::exact::hadamard::det_exact(&averaged_square_integer(&bits, n, k))
                .map_err(|e| super::scene::SceneError::Internal(e.to_string()))?;
            Ok(SkewRank {
                k,
                stretched,
                stretched_bound: k.min(2 * n - k),
                averaged_singular: num_traits::Zero::is_zero(&det),
                averaged_sigma_ratio: sv.min() / sv.max(),
            })
        })
        .collect()
}

/// The open fraction of the occluder interval `[a, b]` (`a < b`) for the `2n - 1` cells of
/// width `1/(2n)` (or `n` cells repeating); the end cells extend to 0 and 1.
fn open_fraction(cells: &[f64], n: usize, repeat: bool, a: f64, b: f64) -> f64 {
    let w = 1.0 / (2 * n) as f64;
    let o = |c: usize| if repeat { cells[c % n] } else { cells[c] };
    let lo = |c: usize| {
        if c == 0 {
            f64::NEG_INFINITY
        } else {
            (c as f64 + 0.5) * w
        }
    };
    let hi = |c: usize| {
        if c == 2 * n - 2 {
            f64::INFINITY
        } else {
            (c as f64 + 1.5) * w
        }
    };
    let open: f64 = (0..2 * n - 1)
        .map(|c| o(c) * (b.min(hi(c)) - a.max(lo(c))).max(0.0))
        .sum();
    open / (b - a)
}

fn averaged_square_sub(cells: &[f64], n: usize, repeat: bool, f: f64, sub: usize) -> DMatrix<f64> {
    let half = 0.5 / n as f64;
    DMatrix::from_fn(n, n, |i, j| {
        let x = obs_pos(i, n);
        let mut total = 0.0;
        for q in 0..sub {
            let s = if sub == 1 {
                scene_pos(j, n)
            } else {
                scene_pos(j, n) - half + (q as f64 + 0.5) / (sub * n) as f64
            };
            let (a, b) = ((1.0 - f) * (x - half) + f * s, (1.0 - f) * (x + half) + f * s);
            total += open_fraction(cells, n, repeat, a, b);
        }
        total / sub as f64 / n as f64
    })
}

#[cfg(test)]
mod tests {
    // Halfway every footprint is one cell: no nonbinary entry; a matrix written out by hand
    // has the ones counted by hand; a fixed pattern keeps its segments.
    #[test]
    fn nonbinary_entries_are_counted_and_patterns_keep_their_edges() {
        let cells: Vec<f64> = [1, 0, 1, 1, 0, 0, 1, 0, 1, 1, 0].iter().map(|&c| c as f64).collect();
        assert_eq!(nonbinary_entries(&averaged_square(&cells, 6, false, 0.5), 6), 0);
        let m = DMatrix::from_row_slice(2, 2, &[0.5, 0.25, 0.0, 0.5 - 1e-14]);
        assert_eq!(
            nonbinary_entries(&m, 2),
            1,
            "only 0.25 * 2 = 0.5 is strictly between 0 and 1"
        );
        assert_eq!(fixed_pattern_cells(&[1.0, 0.0], 2), vec![1.0, 0.0, 0.0]);
        let fine = fixed_pattern_cells(&[1.0, 0.0, 1.0], 50);
        let edges = fine.windows(2).filter(|w| w[0] != w[1]).count();
        assert_eq!((fine.len(), edges), (99, 2));
    }

    use super::*;

    #[test]
    fn halfway_average_is_the_binary_operator() {
        let n = 11;
        let cells: Vec<f64> = (0..2 * n - 1).map(|c| ((c * 5) % 3 == 0) as u8 as f64).collect();
        let avg = averaged_square(&cells, n, false, 0.5);
        let exact =
            super::super::plan::halfway_1d(&super::super::plan::Occluder::line(cells.clone(), n, false).unwrap())
                .to_dense()
                .unwrap();
        assert!((avg - exact).abs().max() < 1e-12);
        let off = averaged_square(&cells, n, false, 5.0 / 11.0);
        let nonbinary = off
            .iter()
            .filter(|&&v| v * n as f64 > 1e-9 && v * (n as f64) < 1.0 - 1e-9)
            .count();
        assert!(
            nonbinary > n,
            "off halfway the average has non-binary entries ({nonbinary})"
        );
    }

    #[test]
    fn scene_average_is_binary_at_halfway_and_mirrors_the_observation_average() {
        let n = 9;
        let cells: Vec<f64> = (0..2 * n - 1).map(|c| ((c * 7) % 4 < 2) as u8 as f64).collect();
        let obs = averaged_square(&cells, n, false, 0.5);
        let scene = averaged_square_scene(&cells, n, false, 0.5);
        assert!(
            (&obs - &scene).abs().max() < 1e-12,
            "both are the binary operator at halfway"
        );
        // With one scene sub-pixel per pixel the continuum operator is the observation average.
        let f = 3.0 / 9.0;
        let c = continuum_operator(&cells, n, false, f, 1);
        assert!((c - averaged_square(&cells, n, false, f)).abs().max() < 1e-15);
        // Off halfway the scene average differs from the observation average.
        let d = (averaged_square_scene(&cells, n, false, f) - averaged_square(&cells, n, false, f))
            .abs()
            .max();
        assert!(d > 1e-3, "{d}");
    }

    #[test]
    fn continuum_rows_converge_as_the_scene_grid_is_refined() {
        let n = 7;
        let cells: Vec<f64> = (0..2 * n - 1).map(|c| (c % 3 == 0) as u8 as f64).collect();
        let f = 0.3;
        let c1 = continuum_operator(&cells, n, false, f, 16);
        let c2 = continuum_operator(&cells, n, false, f, 32);
        for i in 0..n {
            let (a, b) = (c1.row(i).sum(), c2.row(i).sum());
            assert!((a - b).abs() < 1e-2 / n as f64, "row {i}: {a} vs {b}");
        }
    }

    #[test]
    fn the_integer_average_is_the_float_average_scaled() {
        let n = 7;
        let cells: Vec<u8> = (0..2 * n - 1).map(|c| ((c * 5 + 1) % 3 == 0) as u8).collect();
        let f: Vec<f64> = cells.iter().map(|&x| x as f64).collect();
        for k in [1usize, 5, 7, 9, 13] {
            let m = averaged_square_integer(&cells, n, k);
            let a = averaged_square(&f, n, false, k as f64 / (2 * n) as f64);
            let scale = (2 * n * (2 * n - k)) as f64;
            for i in 0..n {
                for j in 0..n {
                    assert!(
                        (m[i][j] as f64 - a[(i, j)] * scale).abs() < 1e-9,
                        "k = {k} ({i}, {j}): {} vs {}",
                        m[i][j],
                        a[(i, j)] * scale
                    );
                }
            }
        }
    }

    /// Rank of an integer matrix modulo the prime `p` (Gaussian elimination in `Z_p`).
    fn rank_mod(m: &[Vec<i64>], p: i64) -> usize {
        let mut a: Vec<Vec<i64>> = m.iter().map(|r| r.iter().map(|x| x.rem_euclid(p)).collect()).collect();
        let (rows, cols) = (a.len(), a[0].len());
        let pow = |mut b: i64, mut e: i64| {
            let mut r = 1i64;
            while e > 0 {
                if e & 1 == 1 {
                    r = r * b % p;
                }
                b = b * b % p;
                e >>= 1;
            }
            r
        };
        let mut rank = 0;
        for c in 0..cols {
            let Some(piv) = (rank..rows).find(|&r| a[r][c] != 0) else {
                continue;
            };
            a.swap(piv, rank);
            let inv = pow(a[rank][c], p - 2);
            for r in 0..rows {
                if r != rank && a[r][c] != 0 {
                    let f = a[r][c] * inv % p;
                    let pivot_row = a[rank].clone();
                    for (x, y) in a[r].iter_mut().zip(&pivot_row) {
                        *x = (*x - f * y).rem_euclid(p);
                    }
                }
            }
            rank += 1;
        }
        rank
    }

    #[test]
    fn exact_singularity_matches_a_modular_rank_and_the_stretched_shape() {
        let n = 7;
        let paley = crate::families::residue::paley(7, true);
        let cells: Vec<f64> = (0..2 * n - 1).map(|t| paley[t % n] as f64).collect();
        let bits: Vec<u8> = cells.iter().map(|&x| x as u8).collect();
        let ks: Vec<usize> = (1..2 * n).collect();
        for r in skew_ranks(&cells, n, &ks).unwrap() {
            // Full rank mod a prime proves nonsingular; a zero determinant forces a lower rank.
            let full = rank_mod(&averaged_square_integer(&bits, n, r.k), 1_000_000_007) == n;
            assert_eq!(r.averaged_singular, !full, "k = {}", r.k);
            assert_eq!(r.stretched, r.k.min(2 * n - r.k));
        }
        assert!(skew_ranks(&cells, n, &[0]).is_err());
    }
}
