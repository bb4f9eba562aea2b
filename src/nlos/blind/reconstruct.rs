//! Scene reconstruction with a given occluder (thesis 4.5.7, eq. 4.3):
//! `X_mu = (A^T A + lambda I)^(-1) A^T Y_mu`, one solve per frame and colour channel.
//!
//! `A` is the full 2D convolution of an assumed `s' x s'` scene with the occluder `O`
//! (`m_r x m_c`), `F = s' + m - 1` pixels a side, centred on the `H x W` observation: when
//! `F >= H` the observation is the centred `H x W` window of the full output; when `F < H` only
//! the centred `F x F` part of the observation is used (pixels no scene point reaches add a
//! constant to the data term and do not change the solution).
//!
//! Normalisation (docs/conventions.md section 8d): with the occluder's cells 0 (closed) and 1
//! (open), as 4.5.4 states, and the frames in the scene's units (eq. 4.1 has no factor), (4.3) is
//! the posterior mean of a scene with IID pixels of variance `sigma_x^2` under noise of
//! variance `sigma^2` when `lambda = sigma^2 / sigma_x^2`: this is what makes `lambda`
//! dimensionless. Scaling the occluder by `c` scales the best `lambda` by `c^2`.
//!
//! The normal matrix `A^T A` is formed exactly (one column per scene pixel, by FFT) and factored
//! by Cholesky per `lambda`; the assumed scene may hold at most [`MAX_SCENE_PIXELS`] pixels.

use super::model::Image;
use super::{bad, BlindError};
use crate::sim::operator::{Conv2D, ConvOutput};
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use serde::Serialize;

/// The largest assumed scene (pixels) the dense normal matrix is formed for (64 x 64: a
/// 4096-square matrix, 128 MiB, a Cholesky factorisation of about 2e10 operations).
pub const MAX_SCENE_PIXELS: usize = 4096;

/// The most work forming `A^T A` may take: scene pixels times the padded FFT grid (about ten
/// seconds on this kind of machine).
pub const MAX_NORMAL_WORK: f64 = 5e8;

/// The operator of an assumed scene side with an occluder, and how the observation is cut.
pub struct Inversion {
    conv: Conv2D,
    /// The occluder was divided by this (its largest magnitude) before forming `A^T A`.
    scale: f64,
    side: usize,
    /// The observation's window: first row and column, rows, columns.
    obs: (usize, usize, usize, usize),
    normal: DMatrix<f64>,
}

/// A reconstruction and its accuracy.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reconstruction {
    /// One `s' x s'` frame per input frame.
    #[serde(skip)]
    pub frames: Vec<Image>,
    /// The largest relative residual `||(A^T A + lambda I) x - A^T y|| / ||A^T y||` of the solves.
    pub residual: f64,
}

impl Inversion {
    /// The operator for an `h x w` observation, an assumed `side x side` scene and `occluder`.
    pub fn new(occluder: &Image, side: usize, h: usize, w: usize) -> Result<Inversion, BlindError> {
        if side == 0 || side * side > MAX_SCENE_PIXELS {
            return Err(bad(
                "scene size",
                side,
                format!(
                    "an assumed scene side of 1 to {} pixels (at most {MAX_SCENE_PIXELS} pixels)",
                    (MAX_SCENE_PIXELS as f64).sqrt() as usize
                ),
            ));
        }
        if let Some(v) = occluder.data.iter().find(|v| !v.is_finite()) {
            return Err(bad("occluder", v, "finite cell values"));
        }
        if occluder.data.iter().all(|&v| v == 0.0) {
            return Err(bad(
                "occluder",
                "all cells zero",
                "an occluder that lets some light through",
            ));
        }
        let (fr, fc) = (side + occluder.rows - 1, side + occluder.cols - 1);
        let (rows, cols) = (fr.min(h), fc.min(w));
        let pad = (crate::fft::good_size(fr), crate::fft::good_size(fc));
        let work = (side * side) as f64 * (pad.0 * pad.1) as f64;
        if work > MAX_NORMAL_WORK {
            return Err(bad(
                "scene size",
                side,
                format!(
                    "a smaller assumed scene or occluder: forming A^T A for a {side} x {side} scene and a {} x {} occluder costs {work:.1e} grid points, above the {MAX_NORMAL_WORK:.0e} accepted",
                    occluder.rows, occluder.cols
                ),
            ));
        }
        // Work with the occluder scaled to a largest magnitude of 1 (solve() rescales): A^T A
        // of an occluder near 1e300 or 1e-170 then stays in range.
        let scale = occluder.data.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let unit: Vec<f64> = occluder.data.iter().map(|v| v / scale).collect();
        let window = ConvOutput::Window {
            row: (fr - rows) / 2,
            col: (fc - cols) / 2,
            rows,
            cols,
        };
        let conv = Conv2D::new((side, side), (occluder.rows, occluder.cols), unit, window, 1.0).map_err(|e| {
            bad(
                "occluder",
                format!("{} x {}", occluder.rows, occluder.cols),
                e.to_string(),
            )
        })?;
        let n = side * side;
        let cols_of: Vec<Vec<f64>> = (0..n)
            .into_par_iter()
            .map(|j| {
                let mut e = vec![0.0; n];
                e[j] = 1.0;
                conv.apply_t(&conv.apply(&e))
            })
            .collect();
        let normal = DMatrix::from_fn(n, n, |i, j| 0.5 * (cols_of[j][i] + cols_of[i][j]));
        Ok(Inversion {
            conv,
            scale,
            side,
            obs: ((h - rows) / 2, (w - cols) / 2, rows, cols),
            normal,
        })
    }

    /// The normal matrix `A^T A` (of the occluder as given).
    pub fn normal(&self) -> DMatrix<f64> {
        &self.normal * (self.scale * self.scale)
    }

    /// `A x` on the observation's window (for tests and residuals).
    pub fn forward(&self, x: &Image) -> Vec<f64> {
        self.conv.apply(&x.data).iter().map(|v| v * self.scale).collect()
    }

    /// The observation's window of a frame.
    pub fn cut(&self, y: &Image) -> Vec<f64> {
        let (r0, c0, rows, cols) = self.obs;
        y.window(r0, c0, rows, cols).data
    }

    /// Reconstruct every frame with regulariser `lambda > 0` (eq. 4.3).
    pub fn solve(&self, frames: &[Image], lambda: f64) -> Result<Reconstruction, BlindError> {
        if lambda.is_nan() || lambda <= 0.0 || lambda.is_infinite() {
            return Err(bad("lambda", lambda, "a finite regulariser > 0"));
        }
        // With A = s U (U the unit-scaled occluder's operator) and frames divided by t:
        // (A^T A + lambda I) x = A^T y  <=>  (U^T U + lambda / s^2) x' = U^T (y / t), x = t x' / s.
        let n = self.side * self.side;
        let s2 = self.scale * self.scale;
        if !s2.is_finite() || s2 == 0.0 {
            return Err(bad(
                "occluder",
                format!("cells up to {}", crate::display::num(self.scale)),
                "an occluder whose largest cell squared is a finite nonzero number: rescale it (and lambda by the square of the factor)",
            ));
        }
        let lam = lambda / s2;
        if !lam.is_finite() || lam <= 0.0 {
            return Err(bad(
                "lambda",
                crate::display::num(lambda),
                format!(
                    "a regulariser whose ratio to the occluder's largest cell squared ({}) is a positive finite number",
                    crate::display::num(self.scale * self.scale)
                ),
            ));
        }
        let mut m = self.normal.clone();
        for i in 0..n {
            m[(i, i)] += lam;
        }
        let chol = m.clone().cholesky().ok_or_else(|| {
            bad(
                "lambda",
                lambda,
                "a regulariser large enough for A^T A + lambda I to be numerically positive definite",
            )
        })?;
        let mut out = Vec::with_capacity(frames.len());
        let mut residual: f64 = 0.0;
        for f in frames {
            let cut = self.cut(f);
            let t = cut.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let t = if t > 0.0 { t } else { 1.0 };
            let rhs = DVector::from_vec(self.conv.apply_t(&cut.iter().map(|v| v / t).collect::<Vec<_>>()));
            let x = chol.solve(&rhs);
            let rn = rhs.norm();
            if rn > 0.0 {
                residual = residual.max((&m * &x - &rhs).norm() / rn);
            }
            let k = t / self.scale;
            let data: Vec<f64> = x.iter().map(|v| v * k).collect();
            if data.iter().any(|v| !v.is_finite()) {
                return Err(bad(
                    "lambda",
                    crate::display::num(lambda),
                    "a reconstruction inside the floating-point range: the frames' and the occluder's scales put it beyond 1e308; rescale the video",
                ));
            }
            out.push(Image {
                rows: self.side,
                cols: self.side,
                data,
            });
        }
        Ok(Reconstruction { frames: out, residual })
    }
}

/// Relative error of a reconstructed video against the truth, modulo a common shift and a
/// positive scale: `min_{d, c} ||c R(. - d) - X||^2 / ||X||^2` over shifts `|d| <= max_shift`
/// (zero fill), both `s x s` (the reconstruction may be larger; the truth sits in its centre at
/// `d = 0`). Returns the error and the shift.
pub fn video_error(recon: &[Image], truth: &[Image], max_shift: usize) -> Result<(f64, (isize, isize)), BlindError> {
    if recon.len() != truth.len() || recon.is_empty() {
        return Err(bad(
            "frames",
            recon.len(),
            format!("{} reconstructed frames, one per true frame", truth.len()),
        ));
    }
    let (rs, ts) = (recon[0].rows, truth[0].rows);
    let off = (rs as isize - ts as isize) / 2;
    let norm: f64 = truth.iter().flat_map(|t| t.data.iter()).map(|v| v * v).sum();
    if norm == 0.0 {
        return Err(bad("truth", "all zero", "a true video with some signal"));
    }
    let m = max_shift as isize;
    let mut best = (f64::INFINITY, (0, 0));
    for dr in -m..=m {
        for dc in -m..=m {
            // <R_d, X> and ||R_d||^2 over the truth's frame.
            let (mut rx, mut rr) = (0.0, 0.0);
            for (r, t) in recon.iter().zip(truth) {
                for i in 0..ts {
                    for j in 0..ts {
                        let (u, v) = (i as isize + off - dr, j as isize + off - dc);
                        let val = if u >= 0 && v >= 0 && (u as usize) < rs && (v as usize) < rs {
                            r.at(u as usize, v as usize)
                        } else {
                            0.0
                        };
                        rx += val * t.at(i, j);
                        rr += val * val;
                    }
                }
            }
            let c = if rr > 0.0 { (rx / rr).max(0.0) } else { 0.0 };
            let err = (norm - 2.0 * c * rx + c * c * rr) / norm;
            if err < best.0 {
                best = (err, (dr, dc));
            }
        }
    }
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nlos::blind::model::convolve_full;

    #[test]
    fn the_normal_matrix_is_that_of_the_dense_convolution() {
        let occ = Image::new(3, 3, vec![1.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0, 1.0, 1.0]).unwrap();
        let inv = Inversion::new(&occ, 4, 6, 6).unwrap();
        // Dense A: column j is the full convolution of the impulse at j, all 6 x 6 observed.
        let mut a = DMatrix::zeros(36, 16);
        for j in 0..16 {
            let mut x = Image::zeros(4, 4);
            x.data[j] = 1.0;
            let y = convolve_full(&occ, &x);
            for i in 0..36 {
                a[(i, j)] = y.data[i];
            }
        }
        let ata = a.transpose() * &a;
        assert!((inv.normal() - ata).amax() < 1e-12);
    }

    #[test]
    fn a_noiseless_frame_is_recovered_at_small_lambda() {
        let occ = Image::new(3, 3, vec![1.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0, 1.0, 1.0]).unwrap();
        let x = Image::new(4, 4, (0..16).map(|k| ((k * 5) % 7) as f64).collect()).unwrap();
        let y = convolve_full(&occ, &x);
        let inv = Inversion::new(&occ, 4, 6, 6).unwrap();
        let rec = inv.solve(&[y], 1e-9).unwrap();
        let e: f64 = rec.frames[0]
            .data
            .iter()
            .zip(&x.data)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(e < 1e-6, "{e}");
        let (err, d) = video_error(&rec.frames, &[x], 1).unwrap();
        assert!(err < 1e-12 && d == (0, 0));
    }
}
