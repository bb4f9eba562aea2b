//! The phase-retrieval baseline of thesis 4.5.15: recover a binary occluder from the magnitudes
//! `|A(w)|` of its spectrum by alternating projections.
//!
//! Magnitudes come from the video as the thesis describes: with scene frames of known spectral
//! power `x(w)`, `mean_t |Y[t](w)|^2 / x(w) -> |A(w)|^2` (eq. 4.7 and the lines after it). Here
//! the scene frames are IID `N(0, 1)` pixels on `s = m + 1` cells a side, so the full
//! convolution has `L = s + m - 1 = 2m` cells a side (twice the occluder: the oversampling phase
//! retrieval needs), `x(w) = s^d` exactly, and the noise's share `L^d sigma^2` is subtracted.
//!
//! Alternating projections (error reduction): from a start `x`, repeat
//! `x <- P_S(F^-1(|A| F x / |F x|))`, `P_S` clipping to `[0, 1]` on the occluder's support and
//! zeroing outside it; round the result to 0/1. Each restart draws a uniform random start; the
//! restart kept is the one whose rounded result best matches the magnitudes (no knowledge of the
//! truth). Success is the truth up to a shift and a half-turn (the reversal in 1D), which have
//! the same magnitudes: both are compared without their all-zero border.

use super::model::Image;
use super::{bad, BlindError};
use crate::fft;
use rand::{RngExt, SeedableRng};
use rustfft::num_complex::Complex64;
use serde::Serialize;

/// The settings of a phase-retrieval trial.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PhaseSettings {
    /// Dimension, 1 or 2.
    pub dims: usize,
    /// Iterations per restart.
    pub iterations: usize,
    /// Restarts.
    pub restarts: usize,
    /// Frames the magnitudes are estimated from (ignored when noiseless).
    pub frames: usize,
    /// SNR of the frames in dB, on the raw frames (`None`: exact magnitudes).
    pub snr_db: Option<f64>,
}

/// One trial's outcome.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseTrial {
    /// The recovered occluder equals the truth or its half-turn.
    pub success: bool,
    /// The kept restart's relative magnitude misfit `|| |F x| - |A| || / || |A| ||`.
    pub misfit: f64,
}

fn transform(x: &[f64], l: usize, dims: usize, inverse: bool, buf: &mut Vec<Complex64>) {
    buf.clear();
    buf.extend(x.iter().map(|&v| Complex64::new(v, 0.0)));
    in_place(buf, l, dims, inverse);
}

fn in_place(buf: &mut [Complex64], l: usize, dims: usize, inverse: bool) {
    if dims == 1 {
        if inverse {
            fft::inverse(buf)
        } else {
            fft::forward(buf)
        }
    } else if inverse {
        fft::inverse_2d(buf, l, l)
    } else {
        fft::forward_2d(buf, l, l)
    }
}

/// The support mask of an `m` (or `m x m`) occluder in the `L = 2m` grid.
fn support(m: usize, dims: usize) -> Vec<bool> {
    let l = 2 * m;
    if dims == 1 {
        (0..l).map(|i| i < m).collect()
    } else {
        (0..l * l).map(|q| q / l < m && q % l < m).collect()
    }
}

/// The magnitudes `|A(w)|` on the `2m` grid, exact or estimated from a simulated video.
pub fn magnitudes(truth: &[f64], m: usize, s: &PhaseSettings, rng: &mut rand_chacha::ChaCha8Rng) -> Vec<f64> {
    let l = 2 * m;
    let size = if s.dims == 1 { l } else { l * l };
    let sup = support(m, s.dims);
    let mut a = vec![0.0; size];
    let mut k = 0;
    for (q, &inside) in sup.iter().enumerate() {
        if inside {
            a[q] = truth[k];
            k += 1;
        }
    }
    let mut buf = Vec::new();
    transform(&a, l, s.dims, false, &mut buf);
    let exact: Vec<f64> = buf.iter().map(|z| z.norm()).collect();
    let Some(db) = s.snr_db else { return exact };
    // Scene: IID N(0,1) on s = m + 1 cells a side at the grid's start; Y = A * X + noise on the
    // whole L grid (the full convolution, exactly circular on this grid).
    let cells = if s.dims == 1 { m + 1 } else { (m + 1) * (m + 1) };
    let open: f64 = truth.iter().sum();
    // Raw-frame signal power: E Y^2 summed = (sum of a^2) cells, spread over the L grid.
    let sigma2 = open * cells as f64 / size as f64 / 10f64.powf(db / 10.0);
    let mut acc = vec![0.0; size];
    let mut fa = Vec::new();
    transform(&a, l, s.dims, false, &mut fa);
    let sd = sigma2.sqrt();
    for _ in 0..s.frames.max(1) {
        let mut x = vec![0.0; size];
        for (q, v) in x.iter_mut().enumerate() {
            let inside = if s.dims == 1 { q <= m } else { q / l <= m && q % l <= m };
            if inside {
                *v = rng.sample::<f64, _>(rand_distr::StandardNormal);
            }
        }
        transform(&x, l, s.dims, false, &mut buf);
        // Pixel noise on every cell of the frame, transformed: Y(w) = A(w) X(w) + N(w).
        let noise: Vec<f64> = (0..size)
            .map(|_| sd * rng.sample::<f64, _>(rand_distr::StandardNormal))
            .collect();
        let mut nb = Vec::new();
        transform(&noise, l, s.dims, false, &mut nb);
        for (((acc, y), a), n) in acc.iter_mut().zip(&buf).zip(&fa).zip(&nb) {
            *acc += (a * y + n).norm_sqr();
        }
    }
    let t = s.frames.max(1) as f64;
    acc.iter()
        .map(|p| ((p / t - size as f64 * sigma2) / cells as f64).max(0.0).sqrt())
        .collect()
}

/// `x` without its all-zero border rows and columns (an empty image stays `0 x 0`).
pub fn trimmed(x: &Image) -> Image {
    let rows: Vec<usize> = (0..x.rows)
        .filter(|&r| (0..x.cols).any(|c| x.at(r, c) != 0.0))
        .collect();
    let cols: Vec<usize> = (0..x.cols)
        .filter(|&c| (0..x.rows).any(|r| x.at(r, c) != 0.0))
        .collect();
    match (rows.first(), rows.last(), cols.first(), cols.last()) {
        (Some(&r0), Some(&r1), Some(&c0), Some(&c1)) => x.window(r0, c0, r1 - r0 + 1, c1 - c0 + 1),
        _ => Image {
            rows: 0,
            cols: 0,
            data: vec![],
        },
    }
}

/// One trial on `truth` (`m` or `m x m` cells, 0/1).
pub fn trial(truth: &[f64], m: usize, s: &PhaseSettings, seed: u64) -> Result<PhaseTrial, BlindError> {
    if s.dims != 1 && s.dims != 2 {
        return Err(bad("dims", s.dims, "1 or 2"));
    }
    let cells = if s.dims == 1 { m } else { m * m };
    if m < 2 || truth.len() != cells {
        return Err(bad("occluder", truth.len(), format!("{cells} cells of 0/1, m >= 2")));
    }
    if s.iterations == 0 || s.restarts == 0 {
        return Err(bad(
            "iterations",
            s.iterations,
            "at least one iteration and one restart",
        ));
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mag = magnitudes(truth, m, s, &mut rng);
    let l = 2 * m;
    let sup = support(m, s.dims);
    let norm = mag.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut buf = Vec::new();
    let mut best: (f64, Vec<f64>) = (f64::INFINITY, vec![]);
    for _ in 0..s.restarts {
        let mut x: Vec<f64> = sup.iter().map(|&i| if i { rng.random::<f64>() } else { 0.0 }).collect();
        for _ in 0..s.iterations {
            transform(&x, l, s.dims, false, &mut buf);
            for (z, &a) in buf.iter_mut().zip(&mag) {
                let r = z.norm();
                *z = if r > 0.0 { *z * (a / r) } else { Complex64::new(a, 0.0) };
            }
            in_place(&mut buf, l, s.dims, true);
            for ((v, z), &inside) in x.iter_mut().zip(&buf).zip(&sup) {
                *v = if inside { z.re.clamp(0.0, 1.0) } else { 0.0 };
            }
        }
        let rounded: Vec<f64> = x.iter().map(|&v| if v >= 0.5 { 1.0 } else { 0.0 }).collect();
        transform(&rounded, l, s.dims, false, &mut buf);
        let misfit = buf
            .iter()
            .zip(&mag)
            .map(|(z, a)| (z.norm() - a).powi(2))
            .sum::<f64>()
            .sqrt()
            / norm;
        if misfit < best.0 {
            best = (misfit, rounded);
        }
    }
    let got: Vec<f64> = best.1.iter().zip(&sup).filter(|(_, &i)| i).map(|(v, _)| *v).collect();
    let (side, cols) = if s.dims == 1 { (1, m) } else { (m, m) };
    let trim = |v: &[f64]| {
        trimmed(&Image {
            rows: side,
            cols,
            data: v.to_vec(),
        })
    };
    let (g, t) = (trim(&got), trim(truth));
    Ok(PhaseTrial {
        success: g == t || g == t.half_turn(),
        misfit: best.0,
    })
}

/// Success rate over `trials` random binary occluders (cells open with probability 1/2, seeded)
/// of side `m`.
pub fn success_rate(m: usize, s: &PhaseSettings, trials: usize, seed: u64) -> Result<(usize, usize), BlindError> {
    use rayon::prelude::*;
    let cells = if s.dims == 1 { m } else { m * m };
    let wins: Result<Vec<bool>, BlindError> = (0..trials)
        .into_par_iter()
        .map(|t| {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ ((m as u64) << 32) ^ t as u64);
            let truth: Vec<f64> = (0..cells)
                .map(|_| if rng.random_bool(0.5) { 1.0 } else { 0.0 })
                .collect();
            trial(&truth, m, s, seed.wrapping_add(t as u64 * 7919)).map(|r| r.success)
        })
        .collect();
    Ok((wins?.iter().filter(|&&w| w).count(), trials))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_magnitudes_of_a_small_occluder_are_inverted() {
        let s = PhaseSettings {
            dims: 1,
            iterations: 300,
            restarts: 8,
            frames: 0,
            snr_db: None,
        };
        let truth = vec![1.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0];
        let r = trial(&truth, 7, &s, 1).unwrap();
        assert!(r.success && r.misfit < 1e-9, "{r:?}");
    }

    #[test]
    fn estimated_magnitudes_converge_to_the_exact_ones() {
        let truth = vec![1.0, 0.0, 1.0, 1.0, 0.0, 1.0];
        let mk = |frames, snr_db| PhaseSettings {
            dims: 1,
            iterations: 1,
            restarts: 1,
            frames,
            snr_db,
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let exact = magnitudes(&truth, 6, &mk(0, None), &mut rng);
        let est = magnitudes(&truth, 6, &mk(20000, Some(25.0)), &mut rng);
        let e = exact.iter().zip(&est).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(e < 0.1, "{e}");
    }
}
