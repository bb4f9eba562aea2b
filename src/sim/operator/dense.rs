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

/// Whether a square matrix is circulant, exactly: `M[i][j] = M[(i + 1) mod n][(j + 1) mod n]` for
/// every entry (bitwise equality of the values; a non-square matrix is not circulant).
pub fn is_circulant(m: &DMatrix<f64>) -> bool {
    let n = m.nrows();
    m.ncols() == n && (0..n).all(|i| (0..n).all(|j| m[(i, j)].to_bits() == m[((i + 1) % n, (j + 1) % n)].to_bits()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circulants_are_recognised_exactly() {
        let c = DMatrix::from_fn(4, 4, |i, j| [1.0, 2.0, 0.5, 0.0][(j + 4 - i) % 4]);
        assert!(is_circulant(&c));
        // Toeplitz but not circulant: the wrap-around differs.
        let t = DMatrix::from_fn(4, 4, |i, j| (j as f64) - (i as f64));
        assert!(!is_circulant(&t));
        let mut almost = c.clone();
        almost[(3, 0)] = f64::from_bits(almost[(3, 0)].to_bits() + 1);
        assert!(!is_circulant(&almost), "one entry off by an ulp is not circulant");
        assert!(!is_circulant(&DMatrix::<f64>::zeros(2, 3)));
    }
}
