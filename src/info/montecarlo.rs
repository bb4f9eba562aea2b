//! Monte Carlo expectations over random masks: seeded ChaCha streams, one per
//! sample (`seed`, sample index), summed by rayon, so the result is the same for
//! every thread count. Returns the mean with a 95% normal confidence interval.

use super::mi::mi_circulant;
use super::model::Model;
use super::InfoError;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

/// Random mask families.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum RandomMask {
    /// IID Bernoulli(`p`) cells.
    OnOff {
        /// Open probability.
        p: f64,
    },
    /// IID uniform cells on `[0, 1]`.
    Uniform,
}

impl RandomMask {
    /// One sample of length `n`.
    pub fn sample(&self, n: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
        loop {
            let a: Vec<f64> = match *self {
                RandomMask::OnOff { p } => (0..n).map(|_| f64::from(u8::from(rng.random::<f64>() < p))).collect(),
                RandomMask::Uniform => (0..n).map(|_| rng.random::<f64>()).collect(),
            };
            if a.iter().any(|&x| x > 0.0) {
                return a; // an all-closed mask is redrawn (probability (1-p)^n)
            }
        }
    }
}

/// A Monte Carlo mean with its 95% interval half-width.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate {
    /// Sample mean.
    pub mean: f64,
    /// 1.96 standard errors.
    pub half_width: f64,
    /// Samples.
    pub samples: usize,
}

/// Mean per-pixel thesis-convention MI over `samples` random masks of length `n`.
pub fn mi_per_pixel(
    mask: RandomMask,
    n: usize,
    model: &Model,
    samples: usize,
    seed: u64,
) -> Result<Estimate, InfoError> {
    if samples < 2 {
        return Err(InfoError::Size("at least 2 Monte Carlo samples are needed".into()));
    }
    let vals: Result<Vec<f64>, InfoError> = (0..samples)
        .into_par_iter()
        .map(|s| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(s as u64 + 1);
            let a = mask.sample(n, &mut rng);
            mi_circulant(&a, model).map(|m| m.mi_bits_per_pixel)
        })
        .collect();
    let v = vals?;
    let m = v.iter().sum::<f64>() / v.len() as f64;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64;
    Ok(Estimate {
        mean: m,
        half_width: 1.96 * (var / v.len() as f64).sqrt(),
        samples,
    })
}
