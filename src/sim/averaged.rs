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
}
