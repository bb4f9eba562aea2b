//! Transfer operators, each the cheapest exact representation of one kind of geometry
//! (thesis 1.4, 3.11, 3.12, 3.16, 3.18). Every operator can also be expanded to its dense
//! matrix, and the property tests check that the fast product equals the dense one.
//!
//! Scenes and observations are flat vectors; 2D images are row-major `rows x cols`.

use crate::fft;
use nalgebra::{DMatrix, DVector};
use rustfft::num_complex::Complex64;

/// Largest number of entries of a dense operator the simulator builds (2^27 = 1 GiB).
pub const MAX_DENSE_ENTRIES: usize = 1 << 27;

/// A linear map from the scene (`cols()` values) to the observation (`rows()` values).
#[derive(Debug, Clone)]
pub enum Operator {
    /// `A = C(a)/n`, `C_ij = a[(j - i) mod n]` (a repeating mask halfway, paraxial). FFT.
    Circulant {
        /// First row `a`.
        row: Vec<f64>,
    },
    /// Rectangular Toeplitz `A_ij = scale * c[j - i + rows - 1]`, `c` of length
    /// `rows + cols - 1` (a non-repeating mask; off halfway, the stretched operator of 3.11).
    /// FFT of the linear correlation.
    Toeplitz {
        /// Observation pixels.
        rows: usize,
        /// Scene pixels.
        cols: usize,
        /// Diagonal values.
        c: Vec<f64>,
        /// Overall factor (`1/n_s`).
        scale: f64,
    },
    /// Any matrix (near-field falloff, point-sampled off-halfway planes).
    Dense(DMatrix<f64>),
    /// Several scene planes seen at once: `y = sum_l A_l x_l`, `x = [x_1; x_2; ...]` (3.16).
    Stack(Vec<Operator>),
    /// A 2D rank-1 occluder: `Y = U X V^T` for `X` of shape `U.cols() x V.cols()` (3.18).
    Separable {
        /// Acts on columns (the row index of the image).
        u: Box<Operator>,
        /// Acts on rows.
        v: Box<Operator>,
    },
    /// A repeating 2D mask halfway: `Y = (1/(r c)) sum_kl M[k-i, l-j] X[k, l]` (indices mod
    /// the shape), i.e. the 2D circulant with first "row" `M`. 2D FFT.
    Circulant2D {
        /// Rows of the image.
        rows: usize,
        /// Columns of the image.
        cols: usize,
        /// Row-major mask, `rows x cols`.
        mask: Vec<f64>,
    },
}

impl Operator {
    /// Observation length.
    pub fn rows(&self) -> usize {
        match self {
            Self::Circulant { row } => row.len(),
            Self::Toeplitz { rows, .. } => *rows,
            Self::Dense(m) => m.nrows(),
            Self::Stack(parts) => parts.first().map_or(0, |p| p.rows()),
            Self::Separable { u, v } => u.rows() * v.rows(),
            Self::Circulant2D { rows, cols, .. } => rows * cols,
        }
    }

    /// Scene length.
    pub fn cols(&self) -> usize {
        match self {
            Self::Circulant { row } => row.len(),
            Self::Toeplitz { cols, .. } => *cols,
            Self::Dense(m) => m.ncols(),
            Self::Stack(parts) => parts.iter().map(|p| p.cols()).sum(),
            Self::Separable { u, v } => u.cols() * v.cols(),
            Self::Circulant2D { rows, cols, .. } => rows * cols,
        }
    }

    /// A short name of the representation.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Circulant { .. } => "circulant (FFT)",
            Self::Toeplitz { .. } => "Toeplitz (FFT embedding)",
            Self::Dense(_) => "dense matrix",
            Self::Stack(_) => "sum over depth planes",
            Self::Separable { .. } => "separable U X V^T",
            Self::Circulant2D { .. } => "2D circulant (2D FFT)",
        }
    }

    /// `A x`.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        assert_eq!(x.len(), self.cols(), "scene length");
        match self {
            Self::Circulant { row } => circulant_apply(row, x, false),
            Self::Toeplitz { rows, cols, c, scale } => toeplitz_apply(*rows, *cols, c, *scale, x),
            Self::Dense(m) => (m * DVector::from_column_slice(x)).as_slice().to_vec(),
            Self::Stack(parts) => {
                let mut y = vec![0.0; self.rows()];
                let mut off = 0;
                for p in parts {
                    let part = p.apply(&x[off..off + p.cols()]);
                    y.iter_mut().zip(part).for_each(|(a, b)| *a += b);
                    off += p.cols();
                }
                y
            }
            Self::Separable { u, v } => separable_apply(u, v, x, false),
            Self::Circulant2D { rows, cols, mask } => circulant2d_apply(*rows, *cols, mask, x, false),
        }
    }

    /// `A^T y`.
    pub fn apply_t(&self, y: &[f64]) -> Vec<f64> {
        assert_eq!(y.len(), self.rows(), "observation length");
        match self {
            Self::Circulant { row } => circulant_apply(row, y, true),
            Self::Toeplitz { rows, cols, c, scale } => {
                // A^T is Toeplitz with the diagonals reversed.
                let rc: Vec<f64> = c.iter().rev().copied().collect();
                toeplitz_apply(*cols, *rows, &rc, *scale, y)
            }
            Self::Dense(m) => (m.transpose() * DVector::from_column_slice(y)).as_slice().to_vec(),
            Self::Stack(parts) => parts.iter().flat_map(|p| p.apply_t(y)).collect(),
            Self::Separable { u, v } => separable_apply(u, v, y, true),
            Self::Circulant2D { rows, cols, mask } => circulant2d_apply(*rows, *cols, mask, y, true),
        }
    }

    /// The dense matrix, refused beyond [`MAX_DENSE_ENTRIES`] with the memory it would need.
    pub fn to_dense(&self) -> Result<DMatrix<f64>, String> {
        let (r, c) = (self.rows(), self.cols());
        check_dense(r, c)?;
        Ok(match self {
            Self::Dense(m) => m.clone(),
            Self::Circulant { row } => {
                let n = row.len();
                DMatrix::from_fn(n, n, |i, j| row[(j + n - i) % n] / n as f64)
            }
            Self::Toeplitz { rows, c, scale, .. } => {
                DMatrix::from_fn(r, self.cols(), |i, j| scale * c[j + rows - 1 - i])
            }
            _ => {
                let mut m = DMatrix::zeros(r, c);
                let mut e = vec![0.0; c];
                for j in 0..c {
                    e[j] = 1.0;
                    m.set_column(j, &DVector::from_vec(self.apply(&e)));
                    e[j] = 0.0;
                }
                m
            }
        })
    }
}

/// Refuse a dense `r x c` matrix that would not fit, naming the memory it needs.
pub fn check_dense(r: usize, c: usize) -> Result<(), String> {
    let entries = r.saturating_mul(c);
    if entries > MAX_DENSE_ENTRIES {
        return Err(format!(
            "a dense {r} x {c} operator would need {:.1} GiB (limit {} GiB); use a geometry with a fast representation or a smaller n",
            entries as f64 * 8.0 / (1u64 << 30) as f64,
            (MAX_DENSE_ENTRIES * 8) >> 30
        ));
    }
    Ok(())
}

/// `(1/n) C(a) x` or its transpose. `C(a) x` is the circular correlation
/// `sum_j a[j - i] x_j`, i.e. `IFFT(conj(FFT a) FFT x)`; the transpose uses `FFT a`.
fn circulant_apply(row: &[f64], x: &[f64], transpose: bool) -> Vec<f64> {
    let n = row.len();
    let mut fa = fft::complex(row);
    let mut fx = fft::complex(x);
    fft::forward(&mut fa);
    fft::forward(&mut fx);
    for (z, a) in fx.iter_mut().zip(&fa) {
        *z *= if transpose { *a } else { a.conj() };
    }
    fft::inverse(&mut fx);
    fx.iter().map(|z| z.re / n as f64).collect()
}

/// `y_i = scale * sum_j c[j - i + rows - 1] x_j` by one zero-padded FFT convolution:
/// `y_i = (c * reverse(x))[rows + cols - 2 - i]`.
fn toeplitz_apply(rows: usize, cols: usize, c: &[f64], scale: f64, x: &[f64]) -> Vec<f64> {
    let len = (c.len() + cols - 1).next_power_of_two();
    let mut fc = vec![Complex64::new(0.0, 0.0); len];
    let mut fx = vec![Complex64::new(0.0, 0.0); len];
    for (k, &v) in c.iter().enumerate() {
        fc[k].re = v;
    }
    for (j, &v) in x.iter().enumerate() {
        fx[cols - 1 - j].re = v;
    }
    fft::forward(&mut fc);
    fft::forward(&mut fx);
    for (a, b) in fx.iter_mut().zip(&fc) {
        *a *= b;
    }
    fft::inverse(&mut fx);
    (0..rows).map(|i| scale * fx[rows + cols - 2 - i].re).collect()
}

/// `U X V^T` (or `U^T Y V` for the transpose) on row-major images.
fn separable_apply(u: &Operator, v: &Operator, x: &[f64], transpose: bool) -> Vec<f64> {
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

fn circulant2d_apply(rows: usize, cols: usize, mask: &[f64], x: &[f64], transpose: bool) -> Vec<f64> {
    let mut fm = fft::complex(mask);
    let mut fx = fft::complex(x);
    fft::forward_2d(&mut fm, rows, cols);
    fft::forward_2d(&mut fx, rows, cols);
    for (z, a) in fx.iter_mut().zip(&fm) {
        *z *= if transpose { *a } else { a.conj() };
    }
    fft::inverse_2d(&mut fx, rows, cols);
    let s = 1.0 / (rows * cols) as f64;
    fx.iter().map(|z| z.re * s).collect()
}
