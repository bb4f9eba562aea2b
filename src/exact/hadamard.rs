//! Hadamard's bound in exact integer arithmetic (thesis 3.2.1, eqs 3.6-3.8), the
//! {0,1} -> {+-1} doubling map, and bordered Hadamard matrices with circulant core
//! (thesis 3.2.2).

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

/// The doubling map of thesis 3.2.1: an `n x n` {0,1} matrix `B` becomes the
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
/// and column of `-1` (thesis 3.2.2).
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

/// The exact determinant of an integer matrix: Bareiss in checked `i128`, and over `BigInt`
/// when an intermediate would overflow.
pub fn det_exact(m: &[Vec<i64>]) -> Result<BigInt, crate::exact::det::DetError> {
    use crate::exact::det::{bareiss_det, bareiss_det_i128};
    match bareiss_det_i128(m) {
        Some(d) => Ok(BigInt::from(d)),
        None => {
            let big: Vec<Vec<BigInt>> = m.iter().map(|r| r.iter().map(|&x| BigInt::from(x)).collect()).collect();
            bareiss_det(&big)
        }
    }
}

/// Largest order [`max_det_01_exhaustive`] accepts: `C(2^7, 7)` is about `6e10` sets of rows.
pub const MAX_EXHAUSTIVE_01_N: usize = 7;

/// Maximum `|det|` over all {0,1} matrices of order `1 <= n <= 7` (OEIS A003432). Row order
/// only changes the sign and a repeated row gives 0, so it suffices to scan the `C(2^n, n)` sets
/// of `n` distinct rows. Exact: Bareiss on a stack array of `i128`; an overflow (impossible
/// below the bound, whose value at `n = 7` is 32) is an error, never a zero.
pub fn max_det_01_exhaustive(n: usize) -> Result<i64, crate::exact::det::DetError> {
    use crate::exact::det::DetError;
    use rayon::prelude::*;
    if !(1..=MAX_EXHAUSTIVE_01_N).contains(&n) {
        return Err(DetError::TooLarge(format!(
            "the exhaustive 0/1 maximum takes 1 <= n <= {MAX_EXHAUSTIVE_01_N}; got {n}"
        )));
    }
    let total = 1u32 << n;
    fn det_bits(rows: &[u32], n: usize) -> Option<i64> {
        let mut a = [[0i128; 8]; 8];
        for (i, &r) in rows.iter().enumerate() {
            for (j, slot) in a[i].iter_mut().enumerate().take(n) {
                *slot = (r >> j & 1) as i128;
            }
        }
        crate::exact::det::bareiss_in_place(&mut a[..n]).map(|d| d as i64)
    }
    fn scan(rows: &mut Vec<u32>, n: usize, total: u32, best: &mut i64) -> Option<()> {
        if rows.len() == n {
            *best = (*best).max(det_bits(rows, n)?.abs());
            return Some(());
        }
        let start = rows.last().map_or(0, |&r| r + 1);
        for r in start..total {
            rows.push(r);
            scan(rows, n, total, best)?;
            rows.pop();
        }
        Some(())
    }
    let maxima: Option<Vec<i64>> = (0..total)
        .into_par_iter()
        .map(|first| {
            let mut rows = vec![first];
            let mut best = 0i64;
            scan(&mut rows, n, total, &mut best).map(|_| best)
        })
        .collect();
    maxima
        .map(|m| m.into_iter().max().unwrap_or(0))
        .ok_or_else(|| DetError::TooLarge(format!("i128 overflow in an order-{n} 0/1 determinant")))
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
    fn exhaustive_maxima_match_oeis_a003432() {
        // OEIS A003432 (maximal determinant of an n x n (0,1)-matrix): 1, 1, 2, 3, 5, 9.
        let got: Vec<i64> = (1..=5).map(|n| max_det_01_exhaustive(n).unwrap()).collect();
        assert_eq!(got, vec![1, 1, 2, 3, 5]);
        assert!(max_det_01_exhaustive(8).is_err() && max_det_01_exhaustive(0).is_err());
    }

    #[test]
    fn det_exact_falls_back_to_bigint() {
        // diag(2^40, 2^40, 2^40): the product 2^120 fits i128 but the Bareiss products overflow.
        let big = 1i64 << 40;
        let m = vec![
            vec![big, 0, 0, 0],
            vec![0, big, 0, 0],
            vec![0, 0, big, 0],
            vec![0, 0, 0, big],
        ];
        assert_eq!(det_exact(&m).unwrap(), BigInt::from(2).pow(160));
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
