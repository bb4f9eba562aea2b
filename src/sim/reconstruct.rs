//! LMMSE reconstruction `x_hat = mu + Q A^T (A Q A^T + sigma^2 I)^{-1} (y - A mu)` (thesis 3.8,
//! 3.10), with the operator's MI `log2 det(I + A Q A^T / sigma^2)` and the expected
//! (posterior) error, each by the cheapest exact route the operator and prior allow:
//!
//! - circulant (1D or 2D) with a stationary prior: one Wiener gain per frequency (FFT);
//! - separable `U X V^T` with a separable prior: eigendecompositions of the two `n x n`
//!   factors `U Q_1 U^T`, `V Q_1 V^T` (O(n^3) instead of O(n^6));
//! - anything else with at most [`MAX_DIRECT`] observations: dense Cholesky;
//! - larger: conjugate gradients on `A Q A^T + sigma^2 I` (relative residual [`CG_TOL`]; MI and
//!   expected error not computed).

use super::operator::{Circulant, Circulant2D, Cost, Operator, Separable};
use super::prior::ScenePrior;
use super::scene::SceneError;
use crate::fft;
use nalgebra::{DMatrix, DVector, SymmetricEigen};

/// Largest observation count solved by dense Cholesky.
pub const MAX_DIRECT: usize = 3000;

/// What a reconstruction route produces.
#[derive(Debug, Clone)]
pub struct Solved {
    /// The estimate.
    pub x_hat: Vec<f64>,
    /// Which route was used.
    pub route: &'static str,
    /// How the conjugate-gradient route ended (`None` on the direct routes).
    pub cg: Option<CgStatus>,
}

/// The solver chosen for an operator, with its cost in flops.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SolverPlan {
    /// The route.
    pub route: &'static str,
    /// Why this route.
    pub reason: &'static str,
    /// Flops to prepare (factorisations), once per run.
    pub setup_flops: f64,
    /// Flops per solve (or per iteration: `solve_unit`).
    pub solve_flops: f64,
    /// `per solve` or `per iteration`.
    pub solve_unit: &'static str,
}

/// The reconstruction routes (thesis 3.8, 3.10, 3.18), cheapest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Route {
    /// One Wiener gain per frequency of a 1D circulant.
    Wiener,
    /// One Wiener gain per frequency of a square 2D circulant.
    Wiener2D,
    /// Eigendecompositions of the two factors of a separable operator.
    Kronecker,
    /// Dense Cholesky of `A Q A^T + sigma^2 I`.
    Cholesky,
    /// Matrix-free conjugate gradients.
    ConjugateGradients,
}

/// What the route decision reads of an operator (or of a recipe, before it is built).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    /// A 1D circulant.
    Circulant,
    /// A square 2D circulant.
    SquareCirculant2D,
    /// A separable operator whose two factors have the same shape.
    EqualSeparable,
    /// Anything else.
    Other,
}

impl Route {
    /// The cheapest exact route for an operator of this form and shape (`two_d`: the scene is
    /// an image, as the Kronecker route needs): transforms where the operator is diagonalised,
    /// then Cholesky up to [`MAX_DIRECT`] observations, then conjugate gradients.
    pub fn choose(form: Form, rows: usize, cols: usize, two_d: bool) -> Route {
        match form {
            Form::Circulant => Route::Wiener,
            Form::SquareCirculant2D => Route::Wiener2D,
            Form::EqualSeparable if two_d => Route::Kronecker,
            _ if rows <= MAX_DIRECT && cols <= 4 * MAX_DIRECT => Route::Cholesky,
            _ => Route::ConjugateGradients,
        }
    }

    /// The route's name.
    pub fn name(self) -> &'static str {
        match self {
            Route::Wiener => "per-frequency Wiener gains (FFT)",
            Route::Wiener2D => "per-frequency Wiener gains (2D FFT)",
            Route::Kronecker => "separable: Kronecker eigen-solve of two n x n factors",
            Route::Cholesky => "dense Cholesky",
            Route::ConjugateGradients => "conjugate gradients",
        }
    }
}

impl SolverPlan {
    /// The plan of `route` for a `rows x cols` operator whose product costs `product`
    /// (`factor_side`: the side of each Kronecker factor).
    pub fn new(route: Route, rows: usize, cols: usize, product: Cost, factor_side: usize) -> SolverPlan {
        let (m, c) = (rows as f64, cols as f64);
        let (reason, setup, solve, unit) = match route {
            Route::Wiener | Route::Wiener2D => (
                "the operator is diagonalised by the FFT: one gain per frequency",
                Cost::fft(cols, 1).flops,
                Cost::fft(cols, 2).flops,
                "per solve",
            ),
            Route::Kronecker => {
                let k = factor_side as f64;
                (
                    "a separable operator with an equal-sized pair of factors: two k x k eigendecompositions",
                    2.0 * 9.0 * k * k * k,
                    4.0 * 2.0 * k * k * k,
                    "per solve",
                )
            }
            Route::Cholesky => (
                "at most 3000 observations: A Q A^T + sigma^2 I factorised once",
                2.0 * m * c * c + 2.0 * m * m * c + m * m * m / 3.0,
                2.0 * m * m + 2.0 * m * c,
                "per solve",
            ),
            Route::ConjugateGradients => (
                "too large to factorise and not diagonalised by a transform: matrix-free iterations",
                0.0,
                2.0 * product.flops + 2.0 * Cost::fft(cols, 2).flops,
                "per iteration",
            ),
        };
        SolverPlan {
            route: route.name(),
            reason,
            setup_flops: setup,
            solve_flops: solve,
            solve_unit: unit,
        }
    }
}

/// How a conjugate-gradient solve ended: iterations, the true relative residual
/// `||b - S x|| / ||b||` (recomputed at the end, not the recursively updated one), the
/// tolerance asked for, and whether the residual met it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CgStatus {
    /// Iterations taken.
    pub iterations: usize,
    /// `||b - S x|| / ||b||` of the returned `x`.
    pub relative_residual: f64,
    /// The stopping tolerance.
    pub tolerance: f64,
    /// `relative_residual <= tolerance` (to a factor 10 allowing for the final recomputation).
    pub converged: bool,
}

/// The operator's thesis-convention MI (bits) and expected squared error (sum over scene
/// pixels), when the route gives them.
#[derive(Debug, Clone, Copy)]
pub struct Figures {
    /// `log2 det(I + A Q A^T / sigma^2)`.
    pub mi_bits: Option<f64>,
    /// `tr(Q) - tr(Q A^T S^{-1} A Q)`.
    pub expected_sse: Option<f64>,
}

/// A prepared reconstructor: factorisations computed once, applied to many observations.
pub enum Reconstructor<'a> {
    /// Per-frequency gains (1D or 2D): `x_hat_k = g_k y_k` after removing the mean.
    Wiener {
        /// The operator.
        op: &'a Operator,
        /// Complex gains.
        gains: Vec<rustfft::num_complex::Complex64>,
        /// Image side for 2D (`None` in 1D).
        side: Option<usize>,
        /// Figures.
        figures: Figures,
    },
    /// Separable Kronecker eigen-solve.
    Kron {
        /// The operator.
        op: &'a Operator,
        /// `theta Q_1 U^T E_1`.
        left: DMatrix<f64>,
        /// `Q_1 V^T E_2`.
        right: DMatrix<f64>,
        /// Eigenvectors of `U Q_1 U^T`, `V Q_1 V^T`.
        e1: DMatrix<f64>,
        /// Eigenvectors of the second factor.
        e2: DMatrix<f64>,
        /// `1 / (theta l1_i l2_j + sigma^2)`.
        inv: DMatrix<f64>,
        /// Figures.
        figures: Figures,
    },
    /// Dense Cholesky of `S = A Q A^T + sigma^2 I`.
    Direct {
        /// The operator.
        op: &'a Operator,
        /// `Q A^T` (scene x observations).
        qat: DMatrix<f64>,
        /// Cholesky factor of `S`.
        chol: nalgebra::Cholesky<f64, nalgebra::Dyn>,
        /// Figures.
        figures: Figures,
    },
    /// Conjugate gradients.
    Cg {
        /// The operator.
        op: &'a Operator,
        /// Prior.
        prior: ScenePrior,
        /// Noise variance.
        sigma2: f64,
        /// Relative residual at which to stop ([`CG_TOL`] by default).
        tol: f64,
        /// Image side for 2D (`None` in 1D).
        side: Option<usize>,
    },
}

/// The conjugate-gradient route's default stopping point (relative residual).
pub const CG_TOL: f64 = 1e-10;

fn plane_sizes(op: &Operator) -> Vec<usize> {
    match op {
        Operator::Stack(parts) => parts.iter().map(|p| p.cols()).collect(),
        o => vec![o.cols()],
    }
}

/// Apply the (block-diagonal, one block per plane) prior covariance; a plane of `side^2`
/// pixels in a 2D run (`side` given) takes the 2D covariance.
fn q_apply(prior: &ScenePrior, op: &Operator, v: &[f64], side: Option<usize>) -> Vec<f64> {
    let mut out = Vec::with_capacity(v.len());
    let mut off = 0;
    for len in plane_sizes(op) {
        let plane = &v[off..off + len];
        match image_side(len, side) {
            Some(s) => out.extend(prior.apply_2d(plane, s)),
            None => out.extend(prior.apply(plane)),
        }
        off += len;
    }
    out
}

/// The side of a plane of `len` pixels in a 2D run: the square root when it is a square.
fn image_side(len: usize, side: Option<usize>) -> Option<usize> {
    side?;
    let s = (len as f64).sqrt().round() as usize;
    (s * s == len).then_some(s)
}

/// The dense prior covariance of one plane of `n` pixels (1D), or of a `side x side` image in
/// a 2D run: the block-circulant matrix of the 2D spectrum.
fn q_dense(prior: &ScenePrior, n: usize, side: Option<usize>) -> DMatrix<f64> {
    let Some(s) = image_side(n, side) else {
        return crate::info::dense::circulant_from_spectrum(&prior.spectrum(n));
    };
    // Column 0 of Q is the inverse 2D DFT of the spectrum; Q[(i1, j1), (i2, j2)] depends on the
    // differences modulo the side.
    let mut c = fft::complex(&prior.spectrum_2d(s));
    fft::inverse_2d(&mut c, s, s);
    DMatrix::from_fn(n, n, |p, q| {
        let (i1, j1, i2, j2) = (p / s, p % s, q / s, q % s);
        c[((i1 + s - i2) % s) * s + (j1 + s - j2) % s].re
    })
}

impl<'a> Reconstructor<'a> {
    /// Prepare the cheapest exact route for `op` (2D when `side` is given).
    pub fn new(op: &'a Operator, prior: &ScenePrior, sigma2: f64, side: Option<usize>) -> Result<Self, SceneError> {
        let ln2 = std::f64::consts::LN_2;
        let form = match op {
            Operator::Circulant(Circulant { .. }) => Form::Circulant,
            Operator::Circulant2D(Circulant2D { rows, cols, .. }) if rows == cols => Form::SquareCirculant2D,
            Operator::Separable(Separable { u, v }) if u.cols() == v.cols() && u.rows() == v.rows() => {
                Form::EqualSeparable
            }
            _ => Form::Other,
        };
        match (Route::choose(form, op.rows(), op.cols(), side.is_some()), op) {
            (Route::Wiener, Operator::Circulant(Circulant { row })) => {
                let n = row.len();
                let d = prior.spectrum(n);
                let mut fa = fft::complex(row);
                fft::forward(&mut fa);
                // Exact zeros of an integer mask are exactly zero (info::mi::floor_exact_zeros):
                // FFT round-off there would otherwise be amplified by the gain dk / (dk p + s2).
                let mut half: Vec<f64> = fa[..=n / 2].iter().map(|c| c.norm_sqr()).collect();
                crate::info::mi::floor_exact_zeros(row, &mut half);
                for (k, f) in fa.iter_mut().enumerate() {
                    if half[k.min(n - k)] == 0.0 {
                        *f = rustfft::num_complex::Complex64::new(0.0, 0.0);
                    }
                }
                Ok(Self::wiener(op, &fa, &d, n as f64, sigma2, None))
            }
            (Route::Wiener2D, Operator::Circulant2D(Circulant2D { rows, mask, .. })) => {
                let n = *rows;
                let d = prior.spectrum_2d(n);
                let mut fa = fft::complex(mask);
                fft::forward_2d(&mut fa, n, n);
                // As in 1D: the exact zeros of an integer 2D mask are exactly zero
                // (info::mi::floor_exact_zeros_2d); undecided candidates are left as computed.
                let mut power: Vec<f64> = fa.iter().map(|c| c.norm_sqr()).collect();
                crate::info::mi::floor_exact_zeros_2d(mask, n, n, &mut power);
                for (f, p) in fa.iter_mut().zip(&power) {
                    if *p == 0.0 {
                        *f = rustfft::num_complex::Complex64::new(0.0, 0.0);
                    }
                }
                Ok(Self::wiener(op, &fa, &d, (n * n) as f64, sigma2, Some(n)))
            }
            (Route::Kronecker, Operator::Separable(Separable { u, v })) => {
                let (ud, vd) = (u.to_dense()?, v.to_dense()?);
                let q1 = q_dense(
                    &ScenePrior {
                        variance: 1.0,
                        ..prior.clone()
                    },
                    u.cols(),
                    None,
                );
                let theta = prior.variance;
                let s1 = SymmetricEigen::new(&ud * &q1 * ud.transpose());
                let s2 = SymmetricEigen::new(&vd * &q1 * vd.transpose());
                let (m1, m2) = (s1.eigenvalues.len(), s2.eigenvalues.len());
                let inv = DMatrix::from_fn(m1, m2, |i, j| {
                    1.0 / (theta * s1.eigenvalues[i].max(0.0) * s2.eigenvalues[j].max(0.0) + sigma2)
                });
                let mi = (0..m1)
                    .flat_map(|i| (0..m2).map(move |j| (i, j)))
                    .map(|(i, j)| {
                        crate::info::mi::ln1p_ratio(
                            theta,
                            s1.eigenvalues[i].max(0.0) * s2.eigenvalues[j].max(0.0),
                            sigma2,
                        )
                    })
                    .sum::<f64>()
                    / ln2;
                Ok(Self::Kron {
                    op,
                    left: &q1 * ud.transpose() * &s1.eigenvectors * theta,
                    right: &q1 * vd.transpose() * &s2.eigenvectors,
                    e1: s1.eigenvectors,
                    e2: s2.eigenvectors,
                    inv,
                    figures: Figures {
                        mi_bits: Some(mi),
                        expected_sse: None,
                    },
                })
            }
            (Route::Cholesky, _) => {
                let a = op.to_dense()?;
                let sizes = plane_sizes(op);
                let mut q = DMatrix::zeros(op.cols(), op.cols());
                let mut off = 0;
                for len in sizes {
                    q.view_mut((off, off), (len, len)).copy_from(&q_dense(prior, len, side));
                    off += len;
                }
                let qat = &q * a.transpose();
                let s = &a * &qat + DMatrix::identity(op.rows(), op.rows()) * sigma2;
                let chol = nalgebra::Cholesky::new(s).ok_or_else(|| {
                    SceneError::Infeasible("A Q A^T + sigma^2 I is not positive definite to working precision: the noise is negligible against the signal (noise.theta or noise.snr_db too large for noise.w) or the geometry degenerate (geometry.distance too small); reduce the SNR or enlarge the distance".into())
                })?;
                let logdet = 2.0 * chol.l().diagonal().iter().map(|x| x.ln()).sum::<f64>();
                let mi = (logdet - op.rows() as f64 * sigma2.ln()) / ln2;
                let sse = q.trace() - (qat.transpose().component_mul(&chol.solve(&qat.transpose()))).sum();
                Ok(Self::Direct {
                    op,
                    qat,
                    chol,
                    figures: Figures {
                        mi_bits: Some(mi),
                        expected_sse: Some(sse.max(0.0)),
                    },
                })
            }
            (Route::ConjugateGradients, _) => Ok(Self::Cg {
                op,
                prior: prior.clone(),
                sigma2,
                tol: CG_TOL,
                side,
            }),
            (route, _) => Err(SceneError::Internal(format!(
                "the {} route was chosen for a {} operator",
                route.name(),
                op.kind()
            ))),
        }
    }

    fn wiener(
        op: &'a Operator,
        fa: &[rustfft::num_complex::Complex64],
        d: &[f64],
        scale: f64,
        sigma2: f64,
        side: Option<usize>,
    ) -> Self {
        // Eigenvalues of A are conj(a_hat)/scale (A x = IFFT(conj(FFT a) FFT x)/scale).
        let mut mi = 0.0;
        let mut sse = 0.0;
        let gains = fa
            .iter()
            .zip(d)
            .map(|(a, &dk)| {
                let lam = a.conj() / scale;
                let p = lam.norm_sqr();
                // ln(1 + dk p / sigma^2) assembled from logarithms where the ratio would
                // overflow (a subnormal sigma^2): finite whenever the terms are.
                mi += crate::info::mi::ln1p_ratio(dk, p, sigma2);
                sse += 1.0 / (1.0 / dk + p / sigma2);
                lam.conj() * dk / (dk * p + sigma2)
            })
            .collect();
        Self::Wiener {
            op,
            gains,
            side,
            figures: Figures {
                mi_bits: Some(mi / std::f64::consts::LN_2),
                expected_sse: Some(sse),
            },
        }
    }

    /// The solver's place in the plan: its route, why, and its cost (setup once, then per
    /// solve; for conjugate gradients per iteration, as the count depends on the conditioning).
    pub fn solver_plan(&self) -> SolverPlan {
        let op = self.op();
        SolverPlan::new(self.kind(), op.rows(), op.cols(), op.cost(), self.factor_side())
    }

    /// The route.
    pub fn kind(&self) -> Route {
        match self {
            Self::Wiener { side: None, .. } => Route::Wiener,
            Self::Wiener { .. } => Route::Wiener2D,
            Self::Kron { .. } => Route::Kronecker,
            Self::Direct { .. } => Route::Cholesky,
            Self::Cg { .. } => Route::ConjugateGradients,
        }
    }

    /// The side of each factor of the Kronecker route (0 on the others).
    fn factor_side(&self) -> usize {
        match self {
            Self::Kron { e1, .. } => e1.nrows(),
            _ => 0,
        }
    }

    /// The route's name.
    pub fn route(&self) -> &'static str {
        self.kind().name()
    }

    /// MI and expected error.
    pub fn figures(&self) -> Figures {
        match self {
            Self::Wiener { figures, .. } | Self::Kron { figures, .. } | Self::Direct { figures, .. } => *figures,
            Self::Cg { .. } => Figures {
                mi_bits: None,
                expected_sse: None,
            },
        }
    }

    /// The LMMSE estimate from observation `y` with scene mean `mu`.
    pub fn solve(&self, y: &[f64], mu: f64) -> Solved {
        self.solve_observed(y, mu, &|_, _| {})
    }

    /// The same, calling `on_iteration(k, residual)` after each conjugate-gradient iteration
    /// with the recursively updated relative residual (the direct routes call it never).
    pub fn solve_observed(&self, y: &[f64], mu: f64, on_iteration: &dyn Fn(usize, f64)) -> Solved {
        let op = self.op();
        let mean = vec![mu; op.cols()];
        let am = op.apply(&mean);
        let r: Vec<f64> = y.iter().zip(&am).map(|(a, b)| a - b).collect();
        let mut cg = None;
        let x: Vec<f64> = match self {
            Self::Wiener { gains, side, .. } => {
                let mut b = fft::complex(&r);
                match side {
                    None => fft::forward(&mut b),
                    Some(n) => fft::forward_2d(&mut b, *n, *n),
                }
                b.iter_mut().zip(gains).for_each(|(z, g)| *z *= g);
                match side {
                    None => fft::inverse(&mut b),
                    Some(n) => fft::inverse_2d(&mut b, *n, *n),
                }
                b.iter().map(|z| z.re).collect()
            }
            Self::Kron {
                op,
                left,
                right,
                e1,
                e2,
                inv,
                ..
            } => {
                let (ur, vr) = match op {
                    Operator::Separable(Separable { u, v }) => (u.rows(), v.rows()),
                    _ => unreachable!("Kron is built for separable operators only"),
                };
                let rm = DMatrix::from_row_slice(ur, vr, &r);
                let z = (e1.transpose() * rm * e2).component_mul(inv);
                let xm = left * z * right.transpose();
                let mut out = Vec::with_capacity(xm.len());
                for i in 0..xm.nrows() {
                    out.extend(xm.row(i).iter());
                }
                out
            }
            Self::Direct { qat, chol, .. } => (qat * chol.solve(&DVector::from_vec(r))).as_slice().to_vec(),
            Self::Cg {
                op,
                prior,
                sigma2,
                tol,
                side,
            } => {
                let s = |v: &[f64]| -> Vec<f64> {
                    let t = q_apply(prior, op, &op.apply_t(v), *side);
                    op.apply(&t).iter().zip(v).map(|(a, b)| a + sigma2 * b).collect()
                };
                let (w, status) = conjugate_gradient(s, &r, *tol, 10 * op.rows().max(100), on_iteration);
                cg = Some(status);
                q_apply(prior, op, &op.apply_t(&w), *side)
            }
        };
        Solved {
            x_hat: x.iter().map(|v| v + mu).collect(),
            route: self.route(),
            cg,
        }
    }

    fn op(&self) -> &'a Operator {
        match self {
            Self::Wiener { op, .. } | Self::Kron { op, .. } | Self::Direct { op, .. } | Self::Cg { op, .. } => op,
        }
    }
}

/// Conjugate gradients for the SPD map `s`: stops at relative residual `tol` or `max_iter`,
/// and reports how it ended ([`CgStatus`], one extra product to recompute the residual).
pub fn conjugate_gradient(
    s: impl Fn(&[f64]) -> Vec<f64>,
    b: &[f64],
    tol: f64,
    max_iter: usize,
    on_iteration: &dyn Fn(usize, f64),
) -> (Vec<f64>, CgStatus) {
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let mut x = vec![0.0; b.len()];
    let mut r = b.to_vec();
    let mut p = r.clone();
    let mut rr = dot(&r, &r);
    let stop = tol * tol * dot(b, b);
    let mut iterations = 0;
    for _ in 0..max_iter {
        if rr <= stop {
            break;
        }
        iterations += 1;
        let sp = s(&p);
        let alpha = rr / dot(&p, &sp);
        for i in 0..x.len() {
            x[i] += alpha * p[i];
            r[i] -= alpha * sp[i];
        }
        let rr2 = dot(&r, &r);
        let beta = rr2 / rr;
        rr = rr2;
        // The recursively updated residual, relative: what the stopping rule reads.
        on_iteration(iterations, (rr / stop.max(f64::MIN_POSITIVE)).sqrt() * tol);
        for i in 0..p.len() {
            p[i] = r[i] + beta * p[i];
        }
    }
    let bb = dot(b, b);
    let relative_residual = if bb == 0.0 {
        0.0
    } else {
        let sx = s(&x);
        let res: Vec<f64> = b.iter().zip(&sx).map(|(a, c)| a - c).collect();
        (dot(&res, &res) / bb).sqrt()
    };
    (
        x,
        CgStatus {
            iterations,
            relative_residual,
            tolerance: tol,
            converged: relative_residual <= 10.0 * tol,
        },
    )
}
