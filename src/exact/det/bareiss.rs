//! Fraction-free Bareiss elimination: every intermediate entry is a minor of
//! the input, so divisions are exact and the result is the exact determinant.

use super::{circulant_matrix, CirculantDet, DetError, Method};
use num_bigint::BigInt;
use num_traits::{One, Zero};

/// Exact determinant of a square integer matrix by Bareiss elimination over
/// `BigInt`, `O(n^3)` big-integer operations, with row pivoting.
pub fn bareiss_det(m: &[Vec<BigInt>]) -> Result<BigInt, DetError> {
    let n = m.len();
    if n == 0 {
        return Err(DetError::Empty);
    }
    if let Some(r) = m.iter().find(|r| r.len() != n) {
        return Err(DetError::NotSquare { rows: n, cols: r.len() });
    }
    let mut a: Vec<Vec<BigInt>> = m.to_vec();
    let mut sign = 1i32;
    let mut prev = BigInt::one();
    for k in 0..n - 1 {
        if a[k][k].is_zero() {
            match (k + 1..n).find(|&i| !a[i][k].is_zero()) {
                Some(i) => {
                    a.swap(k, i);
                    sign = -sign;
                }
                None => return Ok(BigInt::zero()),
            }
        }
        let (top, bottom) = a.split_at_mut(k + 1);
        let pivot_row = &top[k];
        for row in bottom.iter_mut() {
            for j in k + 1..n {
                let v = &row[j] * &pivot_row[k] - &row[k] * &pivot_row[j];
                row[j] = v / &prev;
            }
            row[k] = BigInt::zero();
        }
        prev = a[k][k].clone();
    }
    let d = a[n - 1][n - 1].clone();
    Ok(if sign < 0 { -d } else { d })
}

/// Bareiss on `i128` with checked arithmetic: the exact determinant, or `None`
/// if an intermediate value would overflow (then use [`bareiss_det`]).
pub fn bareiss_det_i128(m: &[Vec<i64>]) -> Option<i128> {
    if m.is_empty() {
        return None;
    }
    let mut a: Vec<Vec<i128>> = m.iter().map(|r| r.iter().map(|&x| x as i128).collect()).collect();
    bareiss_in_place(&mut a)
}

/// Fraction-free elimination in place on the `n = a.len()` rows of a square `i128` matrix
/// (any row type, e.g. fixed-size arrays for hot loops; only columns `0..n` are read, so
/// rows may be longer); `None` on overflow. Destroys `a`.
pub fn bareiss_in_place<R: AsMut<[i128]>>(a: &mut [R]) -> Option<i128> {
    let n = a.len();
    if n == 0 {
        return None;
    }
    let mut sign = 1i128;
    let mut prev = 1i128;
    for k in 0..n - 1 {
        if a[k].as_mut()[k] == 0 {
            match (k + 1..n).find(|&i| a[i].as_mut()[k] != 0) {
                Some(i) => {
                    a.swap(k, i);
                    sign = -sign;
                }
                None => return Some(0),
            }
        }
        let (top, bottom) = a.split_at_mut(k + 1);
        let pivot = top[k].as_mut();
        for row in bottom.iter_mut() {
            let row = row.as_mut();
            for j in k + 1..n {
                let v = row[j]
                    .checked_mul(pivot[k])?
                    .checked_sub(row[k].checked_mul(pivot[j])?)?;
                row[j] = v / prev;
            }
            row[k] = 0;
        }
        prev = pivot[k];
    }
    Some(sign * a[n - 1].as_mut()[n - 1])
}

/// Bareiss applied to the dense circulant.
#[derive(Debug, Clone, Copy, Default)]
pub struct Bareiss;

impl CirculantDet for Bareiss {
    fn method(&self) -> Method {
        Method::Bareiss
    }

    fn det(&self, row: &[i64]) -> Result<BigInt, DetError> {
        if row.is_empty() {
            return Err(DetError::Empty);
        }
        let m: Vec<Vec<BigInt>> = circulant_matrix(row)
            .into_iter()
            .map(|r| r.into_iter().map(BigInt::from).collect())
            .collect();
        bareiss_det(&m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_known_determinants() {
        let m = vec![vec![2, 0, 1], vec![1, 3, 2], vec![1, 1, 1]];
        // 2(3-2) - 0 + 1(1-3) = 0
        assert_eq!(bareiss_det_i128(&m), Some(0));
        let m = vec![vec![0, 1], vec![1, 0]];
        assert_eq!(bareiss_det_i128(&m), Some(-1));
        let big: Vec<Vec<BigInt>> = m.iter().map(|r| r.iter().map(|&x| BigInt::from(x)).collect()).collect();
        assert_eq!(bareiss_det(&big).unwrap(), BigInt::from(-1));
    }
}
