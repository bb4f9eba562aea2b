//! Hadamard's bound in exact integer arithmetic (seed 3.2.1, eqs 3.6-3.8), the
//! {0,1} -> {+-1} doubling map, and bordered Hadamard matrices with circulant core
//! (seed 3.2.2).

use num_bigint::BigInt;
use num_traits::{Signed, Zero};
use std::cmp::Ordering;

/// Compare `|det B|` for an `n x n` {0,1} matrix with Hadamard's bound (3.8)
/// `2^-n (n+1)^((n+1)/2)`, exactly: compares `det^2 4^n` with `(n+1)^(n+1)`.
pub fn cmp_hadamard_01(det: &BigInt, n: u64) -> Ordering {
    let lhs = det * det * num_traits::pow(BigInt::from(4), n as usize);
    let rhs = num_traits::pow(BigInt::from(n + 1), (n + 1) as usize);
    lhs.cmp(&rhs)
}

/// Compare `|det C|` for an `n x n` {+-1} (or unimodular) matrix with `n^(n/2)` (3.7):
/// compares `det^2` with `n^n`, exactly.
pub fn cmp_hadamard_pm1(det_squared_abs: &BigInt, n: u64) -> Ordering {
    det_squared_abs.cmp(&num_traits::pow(BigInt::from(n), n as usize))
}

/// `|det| / (2^-n (n+1)^((n+1)/2))` as a decimal summary (not used for decisions).
pub fn ratio_to_hadamard_01(det: &BigInt, n: u64) -> f64 {
    if det.is_zero() {
        return 0.0;
    }
    let ln_det = ln_big(&det.abs());
    let ln_bound = (n as f64 + 1.0) / 2.0 * ((n + 1) as f64).ln() - n as f64 * std::f64::consts::LN_2;
    (ln_det - ln_bound).exp()
}

/// Natural log of a positive big integer (about 1e-15 relative).
pub fn ln_big(x: &BigInt) -> f64 {
    crate::exact::det::multimodular::log2_big(x) * std::f64::consts::LN_2
}

/// Whether `(n+1)^(n+1) / 4^n` is the square of an integer: a necessary
/// condition for any integer determinant to attain (3.8). True exactly for
/// `n = 1` and `n = 3 mod 4`.
pub fn bound_01_is_integer_square(n: u64) -> bool {
    let rhs = num_traits::pow(BigInt::from(n + 1), (n + 1) as usize);
    let four_n = num_traits::pow(BigInt::from(4), n as usize);
    if (&rhs % &four_n) != BigInt::zero() {
        return false;
    }
    let q = rhs / four_n;
    let r = q.sqrt();
    &r * &r == q
}

/// The doubling map of seed 3.2.1: an `n x n` {0,1} matrix `B` becomes the
/// `(n+1) x (n+1)` {+-1} matrix with first row all `+1`, first column `-1` below
/// it, and `2B - 1` in the lower right block. Its determinant is `2^n det B`
/// (border `B` by `[1 0; 0 2B]`, then subtract the first row from the others).
pub fn doubling_map(b: &[Vec<u8>]) -> Vec<Vec<i64>> {
    let n = b.len();
    let mut out = vec![vec![1i64; n + 1]; n + 1];
    for i in 0..n {
        out[i + 1][0] = -1;
        for j in 0..n {
            out[i + 1][j + 1] = 2 * b[i][j] as i64 - 1;
        }
    }
    out
}

/// The bordered {+-1} matrix of order `n + 1` from a 0/1 circulant first row of
/// weight `(n+1)/2`: 0 -> -1 in the core `C[i][j] = a[(j-i) mod n]`, then a first row
/// and column of `-1` (seed 3.2.2).
pub fn bordered_hadamard(row: &[u8]) -> Vec<Vec<i8>> {
    let n = row.len();
    let mut h = vec![vec![-1i8; n + 1]; n + 1];
    for i in 0..n {
        for j in 0..n {
            h[i + 1][j + 1] = if row[(j + n - i) % n] == 1 { 1 } else { -1 };
        }
    }
    h
}

/// Whether `H H^T = m I` exactly for a square {+-1} matrix of order `m`. Uses
/// bit-packed rows: `<r_i, r_j> = m - 2 popcount(r_i xor r_j)`; `O(m^3 / 64)`.
pub fn is_hadamard(h: &[Vec<i8>]) -> bool {
    let m = h.len();
    if h.iter().any(|r| r.len() != m || r.iter().any(|&x| x != 1 && x != -1)) {
        return false;
    }
    let packed: Vec<crate::exact::bits::BitRow> = h
        .iter()
        .map(|r| crate::exact::bits::BitRow::from_cells(&r.iter().map(|&x| u8::from(x == 1)).collect::<Vec<_>>()))
        .collect();
    (0..m).all(|i| {
        (i + 1..m).all(|j| {
            let diff: u64 = packed[i]
                .words
                .iter()
                .zip(&packed[j].words)
                .map(|(a, b)| (a ^ b).count_ones() as u64)
                .sum();
            m as u64 == 2 * diff
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::det::bareiss_det_i128;

    #[test]
    fn doubling_multiplies_det_by_two_to_the_n() {
        let b = vec![vec![1u8, 0, 1], vec![1, 1, 0], vec![0, 1, 1]];
        let db = bareiss_det_i128(
            &b.iter()
                .map(|r| r.iter().map(|&x| x as i64).collect())
                .collect::<Vec<_>>(),
        )
        .unwrap();
        let dd = bareiss_det_i128(&doubling_map(&b)).unwrap();
        assert_eq!(db, 2);
        assert_eq!(dd, 8 * db);
    }

    #[test]
    fn bound_square_condition() {
        let ok: Vec<u64> = (1..40).filter(|&n| bound_01_is_integer_square(n)).collect();
        let expect: Vec<u64> = (1..40).filter(|&n| n == 1 || n % 4 == 3).collect();
        assert_eq!(ok, expect);
    }

    #[test]
    fn fano_borders_to_hadamard_8() {
        let row = [1u8, 1, 1, 0, 1, 0, 0]; // {0,1,2,4}: complement of the nonresidues {3,5,6}
        assert!(is_hadamard(&bordered_hadamard(&row)));
        let det = BigInt::from(4 * 2 * 2 * 2);
        assert_eq!(cmp_hadamard_01(&det, 7), Ordering::Equal);
    }
}
