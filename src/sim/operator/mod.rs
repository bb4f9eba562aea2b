//! Transfer operators, each the cheapest exact representation of one kind of geometry
//! (thesis 1.4, 3.11, 3.12, 3.16, 3.17, 3.18), one file per representation:
//!
//! | variant | file | product | cost of one product |
//! |---|---|---|---|
//! | `Circulant` | `circulant.rs` | 1D FFT | 3 FFTs of `n` |
//! | `Toeplitz` | `toeplitz.rs` | padded 1D FFT | 3 FFTs of the padded length |
//! | `Dense` | `dense.rs` | matrix-vector | `2 r c` flops |
//! | `Stack` | `stack.rs` | sum over depth planes | the planes' sum |
//! | `Separable` | `separable.rs` | `U X V^T` | rows through `V`, columns through `U` |
//! | `Circulant2D` | `circulant2d.rs` | 2D FFT | 3 2D FFTs |
//! | `Conv2D` | `conv2d.rs` | padded 2D FFT, occluder spectrum cached | 2 2D FFTs of the padded size |
//!
//! Every operator has forward and adjoint products, a dense expansion (which the property tests
//! compare with the fast products), its shape and [`Cost`]; the operators that are a
//! convolution with an occluder also give the product with respect to the occluder,
//! `m -> A(m) x`, and its adjoint ([`Operator::apply_occluder`], [`Operator::occluder_adjoint`]),
//! which blind estimation needs (the observation is bilinear in occluder and scene).
//!
//! Scenes and observations are flat vectors; 2D images are row-major `rows x cols`.

mod circulant;
mod circulant2d;
pub mod conv2d;
mod dense;
mod separable;
mod stack;
mod toeplitz;

pub use conv2d::{Conv2D, ConvOutput};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// The cost of one product (forward or adjoint): floating-point operations and the bytes of
/// working memory it touches. FFT flops are counted as `5 N log2 N` per complex transform.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cost {
    /// Floating-point operations.
    pub flops: f64,
    /// Bytes of working memory.
    pub bytes: f64,
}

impl Cost {
    /// `count` complex FFTs of length `n` plus the pointwise products; `16 n` bytes each.
    pub fn fft(n: usize, count: usize) -> Cost {
        let n = n.max(1) as f64;
        Cost {
            flops: count as f64 * 5.0 * n * n.log2().max(1.0) + 6.0 * n,
            bytes: count as f64 * 16.0 * n,
        }
    }
}

/// The short names of the representations ([`Operator::kind`]; a planner recipe names the
/// operator it will build by the same words).
pub mod kind {
    /// [`super::Operator::Circulant`].
    pub const CIRCULANT: &str = "circulant (FFT)";
    /// [`super::Operator::Toeplitz`].
    pub const TOEPLITZ: &str = "Toeplitz (FFT embedding)";
    /// [`super::Operator::Dense`].
    pub const DENSE: &str = "dense matrix";
    /// [`super::Operator::Stack`].
    pub const STACK: &str = "sum over depth planes";
    /// [`super::Operator::Separable`].
    pub const SEPARABLE: &str = "separable U X V^T";
    /// [`super::Operator::Circulant2D`].
    pub const CIRCULANT_2D: &str = "2D circulant (2D FFT)";
    /// [`super::Operator::Conv2D`], full output.
    pub const CONV_2D_FULL: &str = "2D linear convolution, full (padded 2D FFT)";
    /// [`super::Operator::Conv2D`], valid output.
    pub const CONV_2D_VALID: &str = "2D linear convolution, valid (padded 2D FFT)";
    /// [`super::Operator::Conv2D`], a window of the full output.
    pub const CONV_2D_WINDOW: &str = "2D linear convolution, windowed (padded 2D FFT)";
}

/// The cost of one product of each representation from its shape alone, so that the planner
/// can price a recipe before building it ([`Operator::cost`] calls the same functions).
pub mod costs {
    use super::Cost;

    /// A circulant of `n`: 3 FFTs of `n`.
    pub fn circulant(n: usize) -> Cost {
        super::circulant::cost(n)
    }

    /// A `rows x cols` Toeplitz matrix: 3 FFTs of the padded linear-correlation length.
    pub fn toeplitz(rows: usize, cols: usize) -> Cost {
        super::toeplitz::cost(rows, cols)
    }

    /// A dense `rows x cols` matrix: `2 r c` flops, `8 r c` bytes.
    pub fn dense(rows: usize, cols: usize) -> Cost {
        super::dense::cost(rows, cols)
    }

    /// A sum over depth planes: the planes' flops summed, the largest plane's bytes.
    pub fn stack(parts: impl Iterator<Item = Cost>) -> Cost {
        super::stack::cost(parts)
    }

    /// `U X V^T` for an `xr x yc` image: `xr` products by `V`, `yc` by `U`.
    pub fn separable(u: Cost, v: Cost, xr: usize, yc: usize) -> Cost {
        super::separable::cost(u, v, xr, yc)
    }

    /// A `rows x cols` 2D circulant: 3 2D FFTs.
    pub fn circulant_2d(rows: usize, cols: usize) -> Cost {
        super::circulant2d::cost(rows, cols)
    }

    /// A 2D convolution of a `scene` with an `occluder` read through `output`: 2 padded 2D FFTs.
    pub fn conv_2d(scene: (usize, usize), occluder: (usize, usize), output: super::ConvOutput) -> Cost {
        let pad = super::conv2d::padding(scene, occluder, output);
        Cost::fft(pad.0 * pad.1, 2)
    }
}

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
    /// A finite 2D occluder's shadow: 2D linear convolution, full or valid output.
    Conv2D(Conv2D),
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
            Self::Conv2D(c) => c.out_shape().0 * c.out_shape().1,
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
            Self::Conv2D(c) => c.scene.0 * c.scene.1,
        }
    }

    /// A short name of the representation.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Circulant { .. } => kind::CIRCULANT,
            Self::Toeplitz { .. } => kind::TOEPLITZ,
            Self::Dense(_) => kind::DENSE,
            Self::Stack(_) => kind::STACK,
            Self::Separable { .. } => kind::SEPARABLE,
            Self::Circulant2D { .. } => kind::CIRCULANT_2D,
            Self::Conv2D(c) => match c.output {
                ConvOutput::Full => kind::CONV_2D_FULL,
                ConvOutput::Valid => kind::CONV_2D_VALID,
                ConvOutput::Window { .. } => kind::CONV_2D_WINDOW,
            },
        }
    }

    /// The cost of one product (forward or adjoint).
    pub fn cost(&self) -> Cost {
        match self {
            Self::Circulant { row } => circulant::cost(row.len()),
            Self::Toeplitz { rows, cols, .. } => toeplitz::cost(*rows, *cols),
            Self::Dense(m) => dense::cost(m.nrows(), m.ncols()),
            Self::Stack(parts) => stack::cost(parts.iter().map(|p| p.cost())),
            Self::Separable { u, v } => separable::cost(u.cost(), v.cost(), u.cols(), v.rows()),
            Self::Circulant2D { rows, cols, .. } => circulant2d::cost(*rows, *cols),
            Self::Conv2D(c) => c.cost(),
        }
    }

    /// Length of the occluder the observation is linear in, for the operators that are a
    /// convolution with one (`None` otherwise).
    pub fn occluder_len(&self) -> Option<usize> {
        match self {
            Self::Circulant { row } => Some(row.len()),
            Self::Toeplitz { c, .. } => Some(c.len()),
            Self::Circulant2D { mask, .. } => Some(mask.len()),
            Self::Conv2D(c) => Some(c.mask.len()),
            _ => None,
        }
    }

    /// `A(m) x`: the same geometry with occluder `m` (length [`Operator::occluder_len`]) in place
    /// of this operator's own; `None` for operators that are not a convolution with an occluder.
    pub fn apply_occluder(&self, m: &[f64], x: &[f64]) -> Option<Vec<f64>> {
        assert_eq!(Some(m.len()), self.occluder_len(), "occluder length");
        assert_eq!(x.len(), self.cols(), "scene length");
        Some(match self {
            Self::Circulant { .. } => circulant::apply(m, x, false),
            Self::Toeplitz { rows, cols, scale, .. } => toeplitz::apply(*rows, *cols, m, *scale, x),
            Self::Circulant2D { rows, cols, .. } => circulant2d::apply(*rows, *cols, m, x, false),
            Self::Conv2D(c) => c.apply_occluder(m, x),
            _ => return None,
        })
    }

    /// The adjoint of `m -> A(m) x` applied to `y` (an occluder-shaped vector): with
    /// [`Operator::apply_t`] this is what alternating or gradient blind estimation needs.
    pub fn occluder_adjoint(&self, x: &[f64], y: &[f64]) -> Option<Vec<f64>> {
        assert_eq!(x.len(), self.cols(), "scene length");
        assert_eq!(y.len(), self.rows(), "observation length");
        Some(match self {
            Self::Circulant { .. } => circulant::occluder_adjoint(x, y),
            Self::Toeplitz { rows, cols, scale, .. } => toeplitz::occluder_adjoint(*rows, *cols, *scale, x, y),
            Self::Circulant2D { rows, cols, .. } => circulant2d::occluder_adjoint(*rows, *cols, x, y),
            Self::Conv2D(c) => c.occluder_adjoint(x, y),
            _ => return None,
        })
    }

    /// `A x`.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        assert_eq!(x.len(), self.cols(), "scene length");
        match self {
            Self::Circulant { row } => circulant::apply(row, x, false),
            Self::Toeplitz { rows, cols, c, scale } => toeplitz::apply(*rows, *cols, c, *scale, x),
            Self::Dense(m) => dense::apply(m, x, false),
            Self::Stack(parts) => stack::apply(parts, self.rows(), x),
            Self::Separable { u, v } => separable::apply(u, v, x, false),
            Self::Circulant2D { rows, cols, mask } => circulant2d::apply(*rows, *cols, mask, x, false),
            Self::Conv2D(c) => c.apply(x),
        }
    }

    /// `A^T y`.
    pub fn apply_t(&self, y: &[f64]) -> Vec<f64> {
        assert_eq!(y.len(), self.rows(), "observation length");
        match self {
            Self::Circulant { row } => circulant::apply(row, y, true),
            Self::Toeplitz { rows, cols, c, scale } => {
                // A^T is Toeplitz with the diagonals reversed.
                let rc: Vec<f64> = c.iter().rev().copied().collect();
                toeplitz::apply(*cols, *rows, &rc, *scale, y)
            }
            Self::Dense(m) => dense::apply(m, y, true),
            Self::Stack(parts) => stack::apply_t(parts, y),
            Self::Separable { u, v } => separable::apply(u, v, y, true),
            Self::Circulant2D { rows, cols, mask } => circulant2d::apply(*rows, *cols, mask, y, true),
            Self::Conv2D(c) => c.apply_t(y),
        }
    }

    /// The dense matrix, refused beyond [`MAX_DENSE_ENTRIES`] with the memory it would need.
    pub fn to_dense(&self) -> Result<DMatrix<f64>, OperatorError> {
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

/// What the operator layer refuses.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OperatorError {
    /// A dense matrix beyond [`MAX_DENSE_ENTRIES`].
    #[error("a dense {rows} x {cols} operator would need {gib:.1} GiB (limit {limit_gib} GiB); use a geometry with a fast representation or a smaller n")]
    TooLarge {
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
        /// Memory it would need.
        gib: f64,
        /// The limit.
        limit_gib: usize,
    },
    /// Shapes or values an operator cannot be built from.
    #[error("{0}")]
    Shape(String),
}

/// Refuse a dense `r x c` matrix that would not fit, naming the memory it needs.
pub fn check_dense(r: usize, c: usize) -> Result<(), OperatorError> {
    let entries = r.saturating_mul(c);
    if entries > MAX_DENSE_ENTRIES {
        return Err(OperatorError::TooLarge {
            rows: r,
            cols: c,
            gib: entries as f64 * 8.0 / (1u64 << 30) as f64,
            limit_gib: (MAX_DENSE_ENTRIES * 8) >> 30,
        });
    }
    Ok(())
}
