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

/// The same averaged also over the scene pixel, by the midpoint rule on `sub` points of it
/// (the t-averaged fraction is piecewise linear in `s`, so the rule's error is
/// `O(1/sub^2)` near the kinks): the full cell average of the continuous transfer function
/// (Fig 3-21). Not binary even at depth 1/2.
pub fn averaged_square_full(cells: &[f64], n: usize, repeat: bool, f: f64, sub: usize) -> DMatrix<f64> {
    averaged_square_sub(cells, n, repeat, f, sub.max(1))
}

fn averaged_square_sub(cells: &[f64], n: usize, repeat: bool, f: f64, sub: usize) -> DMatrix<f64> {
    let w = 1.0 / (2 * n) as f64;
    let o = |c: usize| if repeat { cells[c % n] } else { cells[c] };
    // Cell c covers [(c + 1/2) w, (c + 3/2) w); the end cells extend to 0 and 1 (as `cell`).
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
            let open: f64 = (0..2 * n - 1)
                .map(|c| o(c) * (b.min(hi(c)) - a.max(lo(c))).max(0.0))
                .sum();
            total += open / (b - a);
        }
        total / sub as f64 / n as f64
    })
}

#[cfg(test)]
mod tests {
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
}
