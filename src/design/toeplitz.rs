//! Every finite 0/1 occluder halfway (thesis 3.2): a mask of `2n - 1` cells whose transfer
//! matrix is the Toeplitz `T_ij = c[j - i + n - 1]` (the `1/n` and the geometric constant
//! dropped), scored exactly by `|det T|` (the high-SNR criterion of 3.2) and by the MI
//! `log2 det(I + g (theta/n) T T^T)` at finite SNR, where `g` is the square of the constant kept
//! in front of `T/n` (`g = 1` once it is dropped, `g = 1/(2 pi d)^2` with flatland's constant of
//! eq 3.4); IID scene of variance `theta` per pixel, noise `W = 1` per unit observation,
//! `sigma^2 = 1/n`.

use crate::exact::det::{bareiss_in_place, DetError};
use crate::info::InfoError;
use nalgebra::DMatrix;
use rayon::prelude::*;

/// The largest `n` scanned: `2^(2n - 1)` masks.
pub const MAX_N: usize = 12;

/// The Toeplitz matrix of the mask whose cells are the bits of `bits` (cell `k` is bit `k`).
pub fn toeplitz_of_bits(bits: u64, n: usize) -> DMatrix<f64> {
    DMatrix::from_fn(n, n, |i, j| ((bits >> (j + n - 1 - i)) & 1) as f64)
}

/// The bits of the mask `period` repeated once (`s[k mod n]`, `k < 2n - 1`).
pub fn repeated_once_bits(period: &[u8]) -> u64 {
    let n = period.len();
    (0..2 * n - 1).fold(0u64, |b, k| b | ((period[k % n] as u64 & 1) << k))
}

/// Exact `det T` of the mask `bits`.
pub fn det_of_bits(bits: u64, n: usize) -> Result<i128, DetError> {
    let mut a = [[0i128; MAX_N]; MAX_N];
    for (i, row) in a.iter_mut().enumerate().take(n) {
        for (j, slot) in row.iter_mut().enumerate().take(n) {
            *slot = ((bits >> (j + n - 1 - i)) & 1) as i128;
        }
    }
    bareiss_in_place(&mut a[..n]).ok_or_else(|| DetError::TooLarge(format!("i128 overflow at order {n}")))
}

/// `log2 det(I + s T T^T)` for the mask `bits` (`s = g theta / n`).
pub fn mi_of_bits(bits: u64, n: usize, s: f64) -> Result<f64, InfoError> {
    let t = toeplitz_of_bits(bits, n);
    let m = DMatrix::identity(n, n) + (&t * t.transpose()) * s;
    let chol = nalgebra::Cholesky::new(m)
        .ok_or_else(|| InfoError::Accuracy("I + s T T^T is not positive definite to working precision".into()))?;
    Ok(2.0 * chol.l().diagonal().iter().map(|x| x.ln()).sum::<f64>() / std::f64::consts::LN_2)
}

/// The high-SNR MI `log2 det(s T T^T)` (the identity term dropped, thesis 3.2 assumption 2), by
/// Cholesky of `s T T^T`; `None` for a singular mask (where it is minus infinity).
pub fn high_snr_mi_of_bits(bits: u64, n: usize, s: f64) -> Option<f64> {
    let t = toeplitz_of_bits(bits, n);
    let chol = nalgebra::Cholesky::new((&t * t.transpose()) * s)?;
    let l = chol.l();
    let diag: Vec<f64> = l.diagonal().iter().copied().collect();
    // A pivot at rounding level is a singular mask, not a tiny determinant.
    if diag.iter().any(|&x| x.is_nan() || x <= 1e-6 * s.sqrt()) {
        return None;
    }
    Some(2.0 * diag.iter().map(|x| x.ln()).sum::<f64>() / std::f64::consts::LN_2)
}

/// The largest `|det T|` over every mask of `2n - 1` cells, and how many masks attain it.
pub fn max_det(n: usize) -> Result<(i128, u64), DetError> {
    check_n(n).map_err(|m| DetError::TooLarge(m.to_string()))?;
    (0..1u64 << (2 * n - 1))
        .into_par_iter()
        .map(|b| det_of_bits(b, n).map(|d| (d.abs(), 1u64)))
        .try_reduce(
            || (0, 0),
            |a, b| {
                Ok(match a.0.cmp(&b.0) {
                    std::cmp::Ordering::Greater => a,
                    std::cmp::Ordering::Less => b,
                    std::cmp::Ordering::Equal => (a.0, a.1 + b.1),
                })
            },
        )
}

fn check_n(n: usize) -> Result<(), &'static str> {
    if (2..=MAX_N).contains(&n) {
        Ok(())
    } else {
        Err("the exhaustive Toeplitz scan takes 2 <= n <= 12")
    }
}

/// The MI of every mask at `s` (index = the mask's bits).
pub fn all_mi(n: usize, s: f64) -> Result<Vec<f64>, InfoError> {
    check_n(n).map_err(|m| InfoError::Size(m.into()))?;
    (0..1u64 << (2 * n - 1))
        .into_par_iter()
        .map(|b| mi_of_bits(b, n, s))
        .collect()
}

/// The best MI over every mask at `s`, and one mask attaining it (the lowest bits).
pub fn best_mi(n: usize, s: f64) -> Result<(f64, u64), InfoError> {
    let all = all_mi(n, s)?;
    Ok(all.iter().enumerate().fold(
        (f64::NEG_INFINITY, 0u64),
        |a, (b, &v)| if v > a.0 { (v, b as u64) } else { a },
    ))
}

/// Pairs of masks whose MI order differs between two score vectors, each order strict beyond
/// `tol` (relative): a Kendall distance that ignores ties. `O(N^2)` over the `N` masks.
pub fn discordant_pairs(a: &[f64], b: &[f64], tol: f64) -> u64 {
    let sign = |x: f64, y: f64| {
        let d = x - y;
        if d.abs() <= tol * x.abs().max(y.abs()) {
            0i8
        } else if d > 0.0 {
            1
        } else {
            -1
        }
    };
    (0..a.len())
        .into_par_iter()
        .map(|i| {
            (i + 1..a.len())
                .filter(|&j| sign(a[i], a[j]) * sign(b[i], b[j]) < 0)
                .count() as u64
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    // n = 2: masks of 3 cells, T = [[c1, c2], [c0, c1]], det = c1^2 - c0 c2: the largest |det| is
    // 1, at 1-1-0 patterns: c1 = 1, c0 c2 = 0 (3 masks) and c1 = 0, c0 = c2 = 1 (1 mask).
    #[test]
    fn the_smallest_scan_by_hand() {
        assert_eq!(max_det(2).unwrap(), (1, 4));
        // The Paley mask of 7 repeated once has |det| = k (k - lambda)^3 = 4 * 2^3 = 32, the
        // Hadamard bound 2^-7 8^4; it is the maximum over all 2^13 finite masks.
        let paley7 = [1u8, 1, 1, 0, 1, 0, 0];
        assert_eq!(det_of_bits(repeated_once_bits(&paley7), 7).unwrap().abs(), 32);
        assert_eq!(max_det(7).unwrap().0, 32);
        assert!(max_det(13).is_err());
        // MI of the all-open mask at n = 2: T = [[1, 1], [1, 1]], T T^T = [[2, 2], [2, 2]],
        // det(I + s T T^T) = 1 + 4 s.
        let s = 0.3;
        assert!((mi_of_bits(0b111, 2, s).unwrap() - (1.0 + 4.0 * s).log2()).abs() < 1e-14);
        assert_eq!(discordant_pairs(&[1.0, 2.0, 3.0], &[3.0, 2.0, 1.0], 1e-12), 3);
        assert_eq!(discordant_pairs(&[1.0, 2.0, 3.0], &[1.0, 2.0, 3.0], 1e-12), 0);
    }
}
