//! A 2D rank-1 occluder, `Y = U X V^T` (thesis 3.18): two 1D operators, one along each axis.

use super::Operator;

/// `U X V^T` (or `U^T Y V` for the transpose) on row-major images.
pub(super) fn apply(u: &Operator, v: &Operator, x: &[f64], transpose: bool) -> Vec<f64> {
    let (xr, xc) = if transpose {
        (u.rows(), v.rows())
    } else {
        (u.cols(), v.cols())
    };
    let (yr, yc) = if transpose {
        (u.cols(), v.cols())
    } else {
        (u.rows(), v.rows())
    };
    let fwd = |op: &Operator, z: &[f64]| if transpose { op.apply_t(z) } else { op.apply(z) };
    // Rows: each row of X (length xc) through V.
    let mut t = vec![0.0; xr * yc];
    for r in 0..xr {
        let out = fwd(v, &x[r * xc..(r + 1) * xc]);
        t[r * yc..(r + 1) * yc].copy_from_slice(&out);
    }
    // Columns: each column (length xr) through U.
    let mut y = vec![0.0; yr * yc];
    let mut col = vec![0.0; xr];
    for c in 0..yc {
        for r in 0..xr {
            col[r] = t[r * yc + c];
        }
        let out = fwd(u, &col);
        for r in 0..yr {
            y[r * yc + c] = out[r];
        }
    }
    y
}

/// Cost of one product: every row through `V`, every column through `U`.
pub(super) fn cost(cu: super::Cost, cv: super::Cost, xr: usize, yc: usize) -> super::Cost {
    super::Cost {
        flops: xr as f64 * cv.flops + yc as f64 * cu.flops,
        bytes: cu.bytes.max(cv.bytes) + 8.0 * (xr * yc) as f64,
    }
}

/// A 2D rank-1 occluder (thesis 3.18): `Y = U X V^T` for `X` of shape `U.cols() x V.cols()`.
#[derive(Debug, Clone)]
pub struct Separable {
    /// Acts on columns (the row index of the image).
    pub u: Box<Operator>,
    /// Acts on rows.
    pub v: Box<Operator>,
}

impl super::Representation for Separable {
    fn rows(&self) -> usize {
        self.u.rows() * self.v.rows()
    }
    fn cols(&self) -> usize {
        self.u.cols() * self.v.cols()
    }
    fn kind(&self) -> &'static str {
        super::kind::SEPARABLE
    }
    fn cost(&self) -> super::Cost {
        cost(self.u.cost(), self.v.cost(), self.u.cols(), self.v.rows())
    }
    fn apply(&self, x: &[f64]) -> Vec<f64> {
        apply(&self.u, &self.v, x, false)
    }
    fn apply_t(&self, y: &[f64]) -> Vec<f64> {
        apply(&self.u, &self.v, y, true)
    }
}
