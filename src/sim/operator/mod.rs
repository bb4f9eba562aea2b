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

pub use circulant::Circulant;
pub use circulant2d::Circulant2D;
pub use conv2d::{Conv2D, ConvOutput};
pub use dense::is_circulant;
use nalgebra::{DMatrix, DVector};
pub use separable::Separable;
use serde::Serialize;
pub use toeplitz::Toeplitz;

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

/// What every representation provides: its shape, name and [`Cost`], the forward and adjoint
/// products, and, for the operators that are a convolution with an occluder, the products with
/// respect to the occluder. Each representation is a type in its own file implementing this;
/// [`Operator`] is the closed set of them, and its one `match` ([`Operator::representation`])
/// is the only place a new representation is listed.
pub trait Representation: std::fmt::Debug + Send + Sync {
    /// Observation values.
    fn rows(&self) -> usize;
    /// Scene values.
    fn cols(&self) -> usize;
    /// Short name (one of [`kind`]).
    fn kind(&self) -> &'static str;
    /// Cost of one product (forward or adjoint).
    fn cost(&self) -> Cost;
    /// `A x`.
    fn apply(&self, x: &[f64]) -> Vec<f64>;
    /// `A^T y`.
    fn apply_t(&self, y: &[f64]) -> Vec<f64>;
    /// Cells of the occluder the operator convolves with, when it is such a convolution.
    fn occluder_len(&self) -> Option<usize> {
        None
    }
    /// `A(m) x`: the same geometry with occluder `m`, when it is a convolution.
    fn apply_occluder(&self, _m: &[f64], _x: &[f64]) -> Option<Vec<f64>> {
        None
    }
    /// The adjoint of `m -> A(m) x` applied to `y`, when it is a convolution.
    fn occluder_adjoint(&self, _x: &[f64], _y: &[f64]) -> Option<Vec<f64>> {
        None
    }
    /// The dense matrix written down directly, where that is cheaper than one product per
    /// column (the default, in [`Operator::to_dense`]).
    fn closed_form_dense(&self) -> Option<DMatrix<f64>> {
        None
    }
}

/// A linear map from the scene (`cols()` values) to the observation (`rows()` values): one of
/// the representations, each a type in its own file (the table in the module doc).
#[derive(Debug, Clone)]
pub enum Operator {
    /// A repeating mask halfway (`circulant.rs`).
    Circulant(Circulant),
    /// A non-repeating mask, and the stretched operator off halfway (`toeplitz.rs`).
    Toeplitz(Toeplitz),
    /// Any matrix (`dense.rs`).
    Dense(DMatrix<f64>),
    /// Several scene planes seen at once: `y = sum_l A_l x_l`, `x = [x_1; x_2; ...]` (`stack.rs`).
    Stack(Vec<Operator>),
    /// A 2D rank-1 occluder, `Y = U X V^T` (`separable.rs`).
    Separable(Separable),
    /// A finite 2D occluder's shadow (`conv2d.rs`).
    Conv2D(Conv2D),
    /// A repeating 2D mask halfway (`circulant2d.rs`).
    Circulant2D(Circulant2D),
}

impl Operator {
    /// The representation behind the operator: the one place every variant is listed.
    pub fn representation(&self) -> &dyn Representation {
        match self {
            Self::Circulant(o) => o,
            Self::Toeplitz(o) => o,
            Self::Dense(o) => o,
            Self::Stack(o) => o,
            Self::Separable(o) => o,
            Self::Conv2D(o) => o,
            Self::Circulant2D(o) => o,
        }
    }

    /// Observation values.
    pub fn rows(&self) -> usize {
        self.representation().rows()
    }

    /// Scene values.
    pub fn cols(&self) -> usize {
        self.representation().cols()
    }

    /// Short name of the representation (one of [`kind`]).
    pub fn kind(&self) -> &'static str {
        self.representation().kind()
    }

    /// Cost of one product (forward or adjoint).
    pub fn cost(&self) -> Cost {
        self.representation().cost()
    }

    /// Cells of the occluder this operator convolves with, when it is such a convolution
    /// (circulant, Toeplitz, 2D circulant, 2D convolution).
    pub fn occluder_len(&self) -> Option<usize> {
        self.representation().occluder_len()
    }

    /// `A(m) x`: the same geometry with occluder `m` in place of the built one, applied to the
    /// scene `x` (`None` for representations that are not a convolution with an occluder).
    pub fn apply_occluder(&self, m: &[f64], x: &[f64]) -> Option<Vec<f64>> {
        assert_eq!(Some(m.len()), self.occluder_len(), "occluder length");
        assert_eq!(x.len(), self.cols(), "scene length");
        self.representation().apply_occluder(m, x)
    }

    /// The adjoint of `m -> A(m) x` applied to `y` (an occluder-shaped vector): with
    /// [`Operator::apply_t`] this is what alternating or gradient blind estimation needs.
    pub fn occluder_adjoint(&self, x: &[f64], y: &[f64]) -> Option<Vec<f64>> {
        assert_eq!(x.len(), self.cols(), "scene length");
        assert_eq!(y.len(), self.rows(), "observation length");
        self.representation().occluder_adjoint(x, y)
    }

    /// `A x`.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        assert_eq!(x.len(), self.cols(), "scene length");
        self.representation().apply(x)
    }

    /// `A^T y`.
    pub fn apply_t(&self, y: &[f64]) -> Vec<f64> {
        assert_eq!(y.len(), self.rows(), "observation length");
        self.representation().apply_t(y)
    }

    /// The dense matrix, refused beyond [`MAX_DENSE_ENTRIES`] with the memory it would need.
    pub fn to_dense(&self) -> Result<DMatrix<f64>, OperatorError> {
        let (r, c) = (self.rows(), self.cols());
        check_dense(r, c)?;
        if let Some(m) = self.representation().closed_form_dense() {
            return Ok(m);
        }
        let mut m = DMatrix::zeros(r, c);
        let mut e = vec![0.0; c];
        for j in 0..c {
            e[j] = 1.0;
            m.set_column(j, &DVector::from_vec(self.apply(&e)));
            e[j] = 0.0;
        }
        Ok(m)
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
