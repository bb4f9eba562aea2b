//! Closed-form determinant of a difference-set circulant (thesis 3.2.2).
//!
//! If the ones of the 0/1 row `a` form a cyclic `(v, k, lambda)` difference set,
//! then `a(1) = k` and `|a(w^j)|^2 = k - lambda` for `j != 0`. For odd `v` the
//! nonreal eigenvalues pair with their conjugates, so `det = k (k - lambda)^((v-1)/2)`
//! exactly; for even `v` the real eigenvalue `a(-1) = sum (-1)^j a_j` appears once
//! and `det = k a(-1) (k - lambda)^((v-2)/2)`.

use super::{CirculantDet, DetError, Method};
use crate::exact::diffset::flatness_1d;
use num_bigint::BigInt;

/// The difference-set closed form; applies only to 0/1 rows that are difference sets.
#[derive(Debug, Clone, Copy, Default)]
pub struct ClosedForm;

/// `det circ(a)` from certified parameters `(v, k, lambda)` of the 0/1 row `a`.
pub fn det_from_parameters(a: &[i64], v: u64, k: u64, lambda: u64) -> BigInt {
    let level = BigInt::from(k - lambda);
    if v % 2 == 1 {
        BigInt::from(k) * num_traits::pow(level, ((v - 1) / 2) as usize)
    } else {
        let alt: i64 = a
            .iter()
            .enumerate()
            .map(|(j, &x)| if j % 2 == 0 { x } else { -x })
            .sum();
        BigInt::from(k) * BigInt::from(alt) * num_traits::pow(level, ((v - 2) / 2) as usize)
    }
}

impl CirculantDet for ClosedForm {
    fn method(&self) -> Method {
        Method::ClosedForm
    }

    fn det(&self, row: &[i64]) -> Result<BigInt, DetError> {
        if row.is_empty() {
            return Err(DetError::Empty);
        }
        if !row.iter().all(|&x| x == 0 || x == 1) {
            return Err(DetError::NotApplicable("the closed form needs a 0/1 row".into()));
        }
        let cells: Vec<u8> = row.iter().map(|&x| x as u8).collect();
        match flatness_1d(&cells).difference_set {
            Some((v, k, lambda)) => Ok(det_from_parameters(row, v, k, lambda)),
            None => Err(DetError::NotApplicable("the row is not a cyclic difference set".into())),
        }
    }
}
