//! Any matrix: the representation of last resort (near-field falloff, point-sampled planes).

use nalgebra::{DMatrix, DVector};

/// `M x`, or `M^T x`.
pub(super) fn apply(m: &DMatrix<f64>, x: &[f64], transpose: bool) -> Vec<f64> {
    let v = DVector::from_column_slice(x);
    if transpose {
        m.tr_mul(&v).as_slice().to_vec()
    } else {
        (m * v).as_slice().to_vec()
    }
}

/// Cost of one product: `2 r c` flops over the `8 r c` bytes of the matrix.
pub(super) fn cost(rows: usize, cols: usize) -> super::Cost {
    let e = rows as f64 * cols as f64;
    super::Cost {
        flops: 2.0 * e,
        bytes: 8.0 * e,
    }
}

/// Any matrix (near-field falloff, point-sampled off-halfway planes, glass): products by
/// matrix-vector multiplication.
impl super::Representation for DMatrix<f64> {
    fn rows(&self) -> usize {
        self.nrows()
    }
    fn cols(&self) -> usize {
        self.ncols()
    }
    fn kind(&self) -> &'static str {
        super::kind::DENSE
    }
    fn cost(&self) -> super::Cost {
        cost(self.nrows(), self.ncols())
    }
    fn apply(&self, x: &[f64]) -> Vec<f64> {
        apply(self, x, false)
    }
    fn apply_t(&self, y: &[f64]) -> Vec<f64> {
        apply(self, y, true)
    }
    fn closed_form_dense(&self) -> Option<DMatrix<f64>> {
        Some(self.clone())
    }
}
