//! Exact determinants of circulant matrices, three ways behind one trait
//! ([`CirculantDet`]) and one chooser ([`det_circulant`]), in the manner of an
//! FFT planner: the caller describes the row, the chooser picks the cheapest
//! exact method.
//!
//! - [`Bareiss`]: fraction-free Gaussian elimination over `BigInt` on the full
//!   matrix, `O(n^3)` big-integer operations. The reference.
//! - [`Multimodular`]: `det circ(a) = prod_j a(w^j)` evaluated modulo word-size
//!   primes `p = 1 mod lcm(2n, L)` by a Bluestein number-theoretic transform, then
//!   combined by the Chinese remainder theorem against a bound checked in integers.
//! - [`ClosedForm`]: `det = k (k - lambda)^((v-1)/2)` from an exact difference-set
//!   certificate (thesis 3.2.2).
//!
//! Convention: `circ(a)` has first row `a` and row `i` equal to `a` rotated right
//! by `i`, i.e. `C[i][j] = a[(j - i) mod n]`.

pub mod bareiss;
pub mod closed_form;
pub mod multimodular;
pub mod ntt;

pub use bareiss::{bareiss_det, bareiss_det_i128, bareiss_in_place, Bareiss};
pub use closed_form::ClosedForm;
pub use multimodular::Multimodular;

use num_bigint::BigInt;
use serde::Serialize;

/// Why an exact determinant could not be produced.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DetError {
    /// The row was empty.
    #[error("empty row: a circulant needs at least one entry")]
    Empty,
    /// The matrix was not square.
    #[error("matrix is {rows} x {cols}; a square matrix is required")]
    NotSquare {
        /// Rows.
        rows: usize,
        /// Columns (of the first short or long row).
        cols: usize,
    },
    /// The method does not apply to this row (e.g. no difference-set certificate).
    #[error("method not applicable: {0}")]
    NotApplicable(String),
    /// The size is beyond what the method supports.
    #[error("too large: {0}")]
    TooLarge(String),
}

/// Which exact method produced a determinant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Hash, PartialOrd, Ord)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Fraction-free Bareiss elimination.
    Bareiss,
    /// Multimodular evaluation with CRT.
    Multimodular,
    /// Difference-set closed form.
    ClosedForm,
    /// Closed form from a four-level 2D spectrum (levels and the real eigenvalues).
    FourLevel,
}

impl Method {
    /// Stable lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Method::Bareiss => "bareiss",
            Method::Multimodular => "multimodular",
            Method::ClosedForm => "closed-form",
            Method::FourLevel => "four-level",
        }
    }
}

/// An exact method for `det circ(a)` with integer `a`.
pub trait CirculantDet: Sync {
    /// Which method this is.
    fn method(&self) -> Method;
    /// The exact determinant of `circ(row)`.
    fn det(&self, row: &[i64]) -> Result<BigInt, DetError>;
}

/// An exact determinant with the method that produced it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExactDet {
    /// The determinant.
    pub value: BigInt,
    /// The method used.
    pub method: Method,
}

/// Largest `n` for which the chooser uses Bareiss (beyond it, multimodular is faster;
/// measured in `benches/determinants.rs`).
pub const BAREISS_MAX_N: usize = 24;

/// Exact `det circ(row)` by the cheapest applicable method: the closed form when the
/// row is 0/1 and a difference set, Bareiss for tiny `n`, otherwise multimodular.
pub fn det_circulant(row: &[i64]) -> Result<ExactDet, DetError> {
    if row.is_empty() {
        return Err(DetError::Empty);
    }
    if row.iter().all(|&x| x == 0 || x == 1) {
        if let Ok(value) = ClosedForm.det(row) {
            return Ok(ExactDet {
                value,
                method: Method::ClosedForm,
            });
        }
    }
    let method: &dyn CirculantDet = if row.len() <= BAREISS_MAX_N {
        &Bareiss
    } else {
        &Multimodular
    };
    Ok(ExactDet {
        value: method.det(row)?,
        method: method.method(),
    })
}

/// The dense circulant `C[i][j] = row[(j - i) mod n]`.
pub fn circulant_matrix(row: &[i64]) -> Vec<Vec<i64>> {
    let n = row.len();
    (0..n).map(|i| (0..n).map(|j| row[(j + n - i) % n]).collect()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_methods_agree_on_paley_19() {
        let p = 19u64;
        let row: Vec<i64> = (0..p)
            .map(|i| i64::from(i == 0 || crate::numtheory::legendre(i, p).unwrap() == 1))
            .collect();
        let a = Bareiss.det(&row).unwrap();
        let b = Multimodular.det(&row).unwrap();
        let c = ClosedForm.det(&row).unwrap();
        assert_eq!(a, b);
        assert_eq!(a, c);
        assert_eq!(det_circulant(&row).unwrap().method, Method::ClosedForm);
    }
}
