//! Determinants of left-stochastic matrices (thesis 3.21): nonnegative, every column summing to
//! 1, the transfer matrices of apertures that redirect light without losing any.
//!
//! `|det A| <= 1`, with equality exactly at the permutation matrices: by Hadamard's inequality
//! `|det A| <= prod_j ||a_j||_2`, and `||a_j||_2 <= ||a_j||_1 = 1` for a nonnegative column
//! summing to 1, with equality only when the column has a single nonzero entry (then equal to
//! 1); a matrix of such columns is nonsingular only when the ones lie in distinct rows. The
//! exhaustive scan below checks this on a grid exactly, and reports how far below 1 the next
//! determinant is.

use super::det::{bareiss_in_place, DetError};
use rayon::prelude::*;

/// The exhaustive maximum of `|det A|` over the left-stochastic `n x n` matrices with entries
/// in `{0, 1/q, 2/q, ..., 1}`, in integers: `det(q A)` is an integer and `det A = det(q A) / q^n`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StochasticGrid {
    /// Order.
    pub n: usize,
    /// Grid denominator.
    pub q: u64,
    /// Matrices scanned: `C(q + n - 1, n - 1)^n`.
    pub matrices: u64,
    /// The largest `|det(q A)|` (`q^n` when the maximum is 1).
    pub max_scaled: i128,
    /// How many matrices attain it.
    pub at_max: u64,
    /// Whether every matrix attaining it is a permutation matrix.
    pub maxima_are_permutations: bool,
    /// The largest `|det(q A)|` below the maximum (`None` when none is nonzero).
    pub runner_up_scaled: Option<i128>,
}

/// Every nonnegative integer column of length `n` summing to `q`.
fn columns(n: usize, q: u64) -> Vec<Vec<i128>> {
    fn rec(n: usize, left: u64, cur: &mut Vec<i128>, out: &mut Vec<Vec<i128>>) {
        if cur.len() + 1 == n {
            cur.push(left as i128);
            out.push(cur.clone());
            cur.pop();
            return;
        }
        for v in 0..=left {
            cur.push(v as i128);
            rec(n, left - v, cur, out);
            cur.pop();
        }
    }
    let mut out = vec![];
    rec(n, q, &mut vec![], &mut out);
    out
}

/// The largest grid [`stochastic_grid`] scans, in matrices.
pub const MAX_GRID_MATRICES: u64 = 20_000_000;

/// Scan every left-stochastic `n x n` matrix (`2 <= n <= 6`) on the grid `1/q` (`q >= 1`).
pub fn stochastic_grid(n: usize, q: u64) -> Result<StochasticGrid, DetError> {
    if !(2..=6).contains(&n) || q == 0 {
        return Err(DetError::TooLarge(format!(
            "the stochastic grid takes 2 <= n <= 6 and q >= 1; got n = {n}, q = {q}"
        )));
    }
    let cols = columns(n, q);
    let c = cols.len() as u64;
    let matrices = c
        .checked_pow(n as u32)
        .filter(|&m| m <= MAX_GRID_MATRICES)
        .ok_or_else(|| {
            DetError::TooLarge(format!(
                "{c}^{n} matrices is more than the {MAX_GRID_MATRICES} the scan takes; lower n or q"
            ))
        })?;
    let unit = |col: &Vec<i128>| col.iter().filter(|&&v| v != 0).count() == 1;
    // (max, count at max, all maxima permutations, runner-up) per first column, then merged.
    type Acc = (i128, u64, bool, Option<i128>);
    let merge = |a: Acc, b: Acc| -> Acc {
        use std::cmp::Ordering::*;
        let second = |x: Option<i128>, y: Option<i128>| x.max(y);
        match a.0.cmp(&b.0) {
            Greater => (a.0, a.1, a.2, second(a.3, Some(b.0).filter(|&v| v > 0)).max(b.3)),
            Less => (b.0, b.1, b.2, second(b.3, Some(a.0).filter(|&v| v > 0)).max(a.3)),
            Equal => (a.0, a.1 + b.1, a.2 && b.2, a.3.max(b.3)),
        }
    };
    let result: Result<Acc, DetError> = (0..matrices)
        .into_par_iter()
        .map(|index| {
            let mut a = [[0i128; 6]; 6];
            let mut k = index;
            let mut perm = true;
            let mut rows_used = 0u32;
            for j in 0..n {
                let col = &cols[(k % c) as usize];
                k /= c;
                for (i, row) in a.iter_mut().enumerate().take(n) {
                    row[j] = col[i];
                }
                if unit(col) {
                    let r = col.iter().position(|&v| v != 0).unwrap_or(0) as u32;
                    perm &= rows_used & (1 << r) == 0;
                    rows_used |= 1 << r;
                } else {
                    perm = false;
                }
            }
            let d = bareiss_in_place(&mut a[..n])
                .ok_or_else(|| DetError::TooLarge(format!("i128 overflow in an order-{n} determinant")))?
                .abs();
            Ok((d, 1, perm, None))
        })
        .try_reduce(|| (0, 0, true, None), |x, y| Ok(merge(x, y)));
    let (max_scaled, at_max, maxima_are_permutations, runner_up_scaled) = result?;
    Ok(StochasticGrid {
        n,
        q,
        matrices,
        max_scaled,
        at_max,
        maxima_are_permutations,
        runner_up_scaled,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    // n = 2, q = 2: columns (2,0), (1,1), (0,2); det(qA) = a d - b c over the 9 matrices. The
    // maximum 4 = q^2 is attained by the 2 permutations; the runner-up is |2*1 - 0*1| = 2.
    #[test]
    fn the_smallest_grid_by_hand() {
        let g = stochastic_grid(2, 2).unwrap();
        assert_eq!(
            (g.matrices, g.max_scaled, g.at_max, g.maxima_are_permutations),
            (9, 4, 2, true)
        );
        assert_eq!(g.runner_up_scaled, Some(2));
        let g3 = stochastic_grid(3, 2).unwrap();
        assert_eq!((g3.matrices, g3.max_scaled, g3.at_max), (216, 8, 6));
        assert!(stochastic_grid(7, 2).is_err() && stochastic_grid(4, 0).is_err());
    }
}
