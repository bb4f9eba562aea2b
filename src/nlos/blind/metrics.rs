//! Recovery measured modulo what blind deconvolution cannot see (thesis 4.5.5): the occluder is
//! defined up to a shift and a positive scale, since `A(. - d) * X(. + d)` and `(c A) * (X / c)`
//! give the same observation as `A * X`; methods that use only spectral magnitudes (the phase
//! retrieval of 4.5.15) cannot tell `A` from its half-turn either, since `|rot(A)(w)| = |A(w)|`.
//! The measure allows all three, so that one measure serves every method.

use super::estimate::threshold_at_mean;
use super::model::Image;
use super::{bad, BlindError};
use serde::Serialize;

/// How well an estimate recovers the true occluder.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Recovery {
    /// The largest normalised (Pearson) correlation between the truth and an equal-size window
    /// of the estimate, over every placement and both orientations: 1 is perfect up to the
    /// ambiguities, 0 unrelated.
    pub correlation: f64,
    /// The window's corner in the estimate.
    pub at: (usize, usize),
    /// Whether the half-turned truth matched best.
    pub half_turn: bool,
    /// At that placement, the fraction of cells right after thresholding the window at its mean.
    pub fraction_right: f64,
}

fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        let (u, v) = (x - ma, y - mb);
        sab += u * v;
        saa += u * u;
        sbb += v * v;
    }
    if saa == 0.0 || sbb == 0.0 {
        0.0
    } else {
        sab / (saa * sbb).sqrt()
    }
}

/// [`Recovery`] of `truth` (`m_r x m_c`) by `estimate` (at least as large along both axes).
/// `O((H - m_r + 1)(W - m_c + 1) m_r m_c)`.
pub fn recovery(estimate: &Image, truth: &Image) -> Result<Recovery, BlindError> {
    if truth.rows > estimate.rows || truth.cols > estimate.cols {
        return Err(bad(
            "estimate",
            format!("{} x {}", estimate.rows, estimate.cols),
            format!(
                "an estimate at least as large as the {} x {} occluder",
                truth.rows, truth.cols
            ),
        ));
    }
    let turned = truth.half_turn();
    let mut best = Recovery {
        correlation: f64::NEG_INFINITY,
        at: (0, 0),
        half_turn: false,
        fraction_right: 0.0,
    };
    for r in 0..=estimate.rows - truth.rows {
        for c in 0..=estimate.cols - truth.cols {
            let w = estimate.window(r, c, truth.rows, truth.cols);
            for (t, half) in [(truth, false), (&turned, true)] {
                let p = pearson(&w.data, &t.data);
                if p > best.correlation {
                    best = Recovery {
                        correlation: p,
                        at: (r, c),
                        half_turn: half,
                        fraction_right: 0.0,
                    };
                }
            }
        }
    }
    let w = threshold_at_mean(&estimate.window(best.at.0, best.at.1, truth.rows, truth.cols));
    let t = if best.half_turn { &turned } else { truth };
    let right = w.data.iter().zip(&t.data).filter(|(a, b)| a == b).count();
    best.fraction_right = right as f64 / t.data.len() as f64;
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovery_ignores_shift_scale_and_half_turn() {
        let truth = Image::new(3, 3, vec![1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0]).unwrap();
        let mut e = Image::zeros(7, 8);
        let turned = truth.half_turn();
        for r in 0..3 {
            for c in 0..3 {
                e.data[(r + 2) * 8 + c + 4] = 5.0 * turned.at(r, c) + 0.5;
            }
        }
        let rec = recovery(&e, &truth).unwrap();
        assert!((rec.correlation - 1.0).abs() < 1e-12);
        assert_eq!((rec.at, rec.half_turn, rec.fraction_right), ((2, 4), true, 1.0));
        // A different pattern is not recovered.
        let other = Image::new(3, 3, vec![0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1.0]).unwrap();
        let mut f = Image::zeros(3, 3);
        f.data.copy_from_slice(&other.data);
        let r2 = recovery(&f, &truth).unwrap();
        assert!(r2.correlation < 0.9, "{}", r2.correlation);
    }
}
