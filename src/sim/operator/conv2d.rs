//! 2D linear (non-periodic) convolution of a scene with an occluder: the shadow of a finite 2D
//! occluder on a finite sensor (thesis 3.17 without the periodic extension; chapter 4's
//! cameras). `Y = scale (M * X)` with output `Full` (`(sr + mr - 1) x (sc + mc - 1)`, every
//! pixel the shadow touches) or `Valid` (`(sr - mr + 1) x (sc - mc + 1)`, the pixels that see
//! the whole occluder). Products by zero-padded 2D FFT with the occluder's spectrum cached:
//! exact to rounding (about `1e-15` of the largest output, relative).

use super::OperatorError;
use rustfft::num_complex::Complex64;
use serde::Serialize;

use crate::fft;

/// Which part of the full convolution is observed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ConvOutput {
    /// Every pixel the shadow reaches: `(sr + mr - 1) x (sc + mc - 1)`.
    Full,
    /// Only pixels that see the whole occluder: `(sr - mr + 1) x (sc - mc + 1)`.
    Valid,
    /// A `rows x cols` window of the full output starting at `(row, col)` (the halfway and
    /// stretched operators of a finite 2D mask are such windows).
    Window {
        /// First row in the full output.
        row: usize,
        /// First column.
        col: usize,
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
    },
}

/// The convolution with its cached padded spectrum.
#[derive(Debug, Clone)]
pub struct Conv2D {
    /// Scene shape `(sr, sc)`.
    pub scene: (usize, usize),
    /// Occluder shape `(mr, mc)`.
    pub occluder: (usize, usize),
    /// Occluder, row-major.
    pub mask: Vec<f64>,
    /// Output part.
    pub output: ConvOutput,
    /// Overall factor.
    pub scale: f64,
    pad: (usize, usize),
    spectrum: std::sync::Arc<Vec<Complex64>>,
}

impl Conv2D {
    /// The convolution of an `sr x sc` scene with the `mr x mc` occluder `mask`; `Valid` needs
    /// the scene at least as large as the occluder along both axes.
    pub fn new(
        scene: (usize, usize),
        occluder: (usize, usize),
        mask: Vec<f64>,
        output: ConvOutput,
        scale: f64,
    ) -> Result<Conv2D, OperatorError> {
        let ((sr, sc), (mr, mc)) = (scene, occluder);
        if sr == 0 || sc == 0 || mr == 0 || mc == 0 {
            return Err(OperatorError::Shape(format!(
                "a 2D convolution needs non-empty shapes, got scene {sr} x {sc} and occluder {mr} x {mc}"
            )));
        }
        if mask.len() != mr * mc {
            return Err(OperatorError::Shape(format!(
                "{} occluder cells do not fill {mr} x {mc}",
                mask.len()
            )));
        }
        if output == ConvOutput::Valid && (sr < mr || sc < mc) {
            return Err(OperatorError::Shape(format!(
                "a valid convolution needs the scene ({sr} x {sc}) at least as large as the occluder ({mr} x {mc}); use the full output"
            )));
        }
        if let ConvOutput::Window { row, col, rows, cols } = output {
            if rows == 0 || cols == 0 || row + rows > sr + mr - 1 || col + cols > sc + mc - 1 {
                return Err(OperatorError::Shape(format!(
                    "a {rows} x {cols} window at ({row}, {col}) does not fit the full {} x {} output",
                    sr + mr - 1,
                    sc + mc - 1
                )));
            }
        }
        if !scale.is_finite() {
            return Err(OperatorError::Shape(format!(
                "scale = {scale}: a finite number is needed"
            )));
        }
        let pad = padding(scene, occluder, output);
        let spectrum = std::sync::Arc::new(padded_spectrum(&mask, occluder, pad));
        Ok(Conv2D {
            scene,
            occluder,
            mask,
            output,
            scale,
            pad,
            spectrum,
        })
    }

    /// Output shape.
    pub fn out_shape(&self) -> (usize, usize) {
        let ((sr, sc), (mr, mc)) = (self.scene, self.occluder);
        match self.output {
            ConvOutput::Full => (sr + mr - 1, sc + mc - 1),
            ConvOutput::Valid => (sr - mr + 1, sc - mc + 1),
            ConvOutput::Window { rows, cols, .. } => (rows, cols),
        }
    }

    /// Where the output starts in the full convolution.
    fn offset(&self) -> (usize, usize) {
        match self.output {
            ConvOutput::Full => (0, 0),
            ConvOutput::Valid => (self.occluder.0 - 1, self.occluder.1 - 1),
            ConvOutput::Window { row, col, .. } => (row, col),
        }
    }

    /// `A x`.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        // The scene fills the first rows of the frame, and only the output rows are read back:
        // the other rows' transforms are skipped (exact). Real-input transforms.
        let (p0, p1) = self.pad;
        let frame = embed(x, self.scene, (0, 0), self.pad);
        let mut f = fft::forward_2d_real(&frame, p0, p1, 0..self.scene.0);
        for (z, m) in f.iter_mut().zip(self.spectrum.iter()) {
            *z *= m;
        }
        let (r0, rows) = (self.offset().0, self.out_shape().0);
        let y = fft::inverse_2d_real(&mut f, p0, p1, r0..r0 + rows);
        extract(&y, p1, (0, self.offset().1), self.out_shape(), self.scale)
    }

    /// `A^T y`: the correlation of `y` (placed in the full frame) with the occluder.
    pub fn apply_t(&self, y: &[f64]) -> Vec<f64> {
        // `y` fills rows offset..offset + out rows; only the scene's rows are read back.
        let (p0, p1) = self.pad;
        let (r0, rows) = (self.offset().0, self.out_shape().0);
        let frame = embed(y, self.out_shape(), self.offset(), self.pad);
        let mut f = fft::forward_2d_real(&frame, p0, p1, r0..r0 + rows);
        for (z, m) in f.iter_mut().zip(self.spectrum.iter()) {
            *z *= m.conj();
        }
        let x = fft::inverse_2d_real(&mut f, p0, p1, 0..self.scene.0);
        extract(&x, p1, (0, 0), self.scene, self.scale)
    }

    /// `A(m) x` for another occluder `m` of the same shape (the observation is linear in `m`).
    pub fn apply_occluder(&self, m: &[f64], x: &[f64]) -> Vec<f64> {
        let other = Conv2D::new(self.scene, self.occluder, m.to_vec(), self.output, self.scale)
            .expect("same shapes as a valid operator");
        other.apply(x)
    }

    /// The adjoint of `m -> A(m) x` applied to `y`: `G[a, b] = scale sum_ij Y[i, j] X[i - a, j - b]`
    /// (the full-frame `Y`), an `mr x mc` array.
    pub fn occluder_adjoint(&self, x: &[f64], y: &[f64]) -> Vec<f64> {
        let (p0, p1) = self.pad;
        let (r0, rows) = (self.offset().0, self.out_shape().0);
        let mut fy = fft::forward_2d_real(
            &embed(y, self.out_shape(), self.offset(), self.pad),
            p0,
            p1,
            r0..r0 + rows,
        );
        let fx = fft::forward_2d_real(&embed(x, self.scene, (0, 0), self.pad), p0, p1, 0..self.scene.0);
        for (a, b) in fy.iter_mut().zip(&fx) {
            *a *= b.conj();
        }
        let g = fft::inverse_2d_real(&mut fy, p0, p1, 0..self.occluder.0);
        extract(&g, p1, (0, 0), self.occluder, self.scale)
    }

    /// Cost of one product: two 2D FFTs of the padded size (the occluder's is cached).
    pub fn cost(&self) -> super::Cost {
        super::Cost::fft(self.pad.0 * self.pad.1, 2)
    }
}

/// The padded FFT size of a convolution: the smallest period with no wrap-around into the
/// observed window (forward), into the scene (adjoint) or into the occluder (occluder adjoint).
/// With the window `[w0, w1]` of the full output of length `F`, `P >= max(F - w0, w1 + 1)`, and
/// it must hold the scene and the occluder. Full output: `P >= F`; a window like the stretched
/// operator's: `P >= 2n - 1`.
pub(super) fn padding(scene: (usize, usize), occluder: (usize, usize), output: ConvOutput) -> (usize, usize) {
    let ((sr, sc), (mr, mc)) = (scene, occluder);
    let (r0, c0, rr, cc) = match output {
        ConvOutput::Full => (0, 0, sr + mr - 1, sc + mc - 1),
        ConvOutput::Valid => (mr - 1, mc - 1, sr - mr + 1, sc - mc + 1),
        ConvOutput::Window { row, col, rows, cols } => (row, col, rows, cols),
    };
    let period = |s: usize, m: usize, w0: usize, len: usize| (s + m - 1 - w0).max(w0 + len).max(s).max(m);
    (
        fft::good_size(period(sr, mr, r0, rr)),
        fft::good_size(period(sc, mc, c0, cc)),
    )
}

fn padded_spectrum(mask: &[f64], shape: (usize, usize), pad: (usize, usize)) -> Vec<Complex64> {
    fft::forward_2d_real(&embed(mask, shape, (0, 0), pad), pad.0, pad.1, 0..shape.0)
}

/// `a` (row-major `shape`) at `offset` in a zero `pad` frame.
fn embed(a: &[f64], shape: (usize, usize), offset: (usize, usize), pad: (usize, usize)) -> Vec<f64> {
    let mut buf = vec![0.0; pad.0 * pad.1];
    for r in 0..shape.0 {
        let base = (r + offset.0) * pad.1 + offset.1;
        buf[base..base + shape.1].copy_from_slice(&a[r * shape.1..(r + 1) * shape.1]);
    }
    buf
}

/// The `shape` block at column offset `offset.1` of the rows of `buf` (row length `width`),
/// starting at row `offset.0`, times `scale`.
fn extract(buf: &[f64], width: usize, offset: (usize, usize), shape: (usize, usize), scale: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(shape.0 * shape.1);
    for r in 0..shape.0 {
        let base = (r + offset.0) * width + offset.1;
        out.extend(buf[base..base + shape.1].iter().map(|v| v * scale));
    }
    out
}

/// A finite 2D occluder's shadow (thesis 3.17): the 2D linear convolution, full, valid or a
/// window of the full output.
impl super::Representation for Conv2D {
    fn rows(&self) -> usize {
        let (r, c) = self.out_shape();
        r * c
    }
    fn cols(&self) -> usize {
        self.scene.0 * self.scene.1
    }
    fn kind(&self) -> &'static str {
        match self.output {
            ConvOutput::Full => super::kind::CONV_2D_FULL,
            ConvOutput::Valid => super::kind::CONV_2D_VALID,
            ConvOutput::Window { .. } => super::kind::CONV_2D_WINDOW,
        }
    }
    fn cost(&self) -> super::Cost {
        Conv2D::cost(self)
    }
    fn apply(&self, x: &[f64]) -> Vec<f64> {
        Conv2D::apply(self, x)
    }
    fn apply_t(&self, y: &[f64]) -> Vec<f64> {
        Conv2D::apply_t(self, y)
    }
    fn occluder_len(&self) -> Option<usize> {
        Some(self.mask.len())
    }
    fn apply_occluder(&self, m: &[f64], x: &[f64]) -> Option<Vec<f64>> {
        Some(Conv2D::apply_occluder(self, m, x))
    }
    fn occluder_adjoint(&self, x: &[f64], y: &[f64]) -> Option<Vec<f64>> {
        Some(Conv2D::occluder_adjoint(self, x, y))
    }
}
