//! Integrating the observation plane along one dimension (thesis 3.17, lines 3508-3512): summing
//! the `n` pixels of each column of an `n x n` observation multiplies the signal by `n` and the
//! variance of independent noise by `n`, so the SNR (signal variance over noise variance) grows
//! by the factor `n`.
//!
//! Model: column `c` carries the signal `s_c` (constant along the column: the direction of
//! constancy), every pixel adds independent Gaussian noise of variance `W + J s_c` (ambient and
//! shot noise, the Gaussian limit of 1.4.3). The SNR of a pixel is `var_c(s) / mean_c(W + J s_c)`;
//! that of a summed column is `var_c(n s) / v_sum`, `v_sum` the measured noise variance of the sum.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use statrs::distribution::{ContinuousCDF, FisherSnedecor};

/// A measured SNR gain with its 95% interval.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct IntegrationGain {
    /// Side of the observation.
    pub n: usize,
    /// Measured gain `SNR(summed) / SNR(pixel)`.
    pub gain: f64,
    /// Its 95% interval: the ratio of two independent sample variances follows Fisher's F.
    pub interval: (f64, f64),
}

/// Measure the SNR gain of summing `n x n` observations along columns over `trials` seeded
/// frames: the noise variance of single pixels and of column sums, each estimated from
/// `trials * n` independent values (the signal is known, so the noise is the residual).
pub fn integration_gain(signal: &[f64], n: usize, w: f64, j: f64, trials: usize, seed: u64) -> IntegrationGain {
    use rand::RngExt;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let cols = signal.len();
    let (mut pixel_ss, mut sum_ss) = (0.0f64, 0.0f64);
    let (mut pixel_count, mut sum_count) = (0usize, 0usize);
    for _ in 0..trials {
        for &s in signal {
            let sd = (w + j * s).sqrt();
            let mut total = 0.0;
            for r in 0..n {
                let e = sd * rng.sample::<f64, _>(rand_distr::StandardNormal);
                total += e;
                // Single pixels from the first row only, so the two estimates are independent
                // of each other except through that row (a 1/n share).
                if r == 0 {
                    pixel_ss += e * e;
                    pixel_count += 1;
                }
            }
            sum_ss += total * total;
            sum_count += 1;
        }
    }
    let (v_pixel, v_sum) = (pixel_ss / pixel_count as f64, sum_ss / sum_count as f64);
    let mean = signal.iter().sum::<f64>() / cols as f64;
    let var_s = signal.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / cols as f64;
    let snr_pixel = var_s / v_pixel;
    let snr_sum = (n * n) as f64 * var_s / v_sum;
    let gain = snr_sum / snr_pixel;
    // gain = n^2 v_pixel / v_sum; v_pixel / v_sum scaled by the true ratio is F(d1, d2).
    let f = FisherSnedecor::new(pixel_count as f64, sum_count as f64).expect("positive degrees of freedom");
    let (lo, hi) = (f.inverse_cdf(0.025), f.inverse_cdf(0.975));
    IntegrationGain {
        n,
        gain,
        interval: (gain / hi, gain / lo),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gain_is_n_within_its_interval_and_one_without_integration() {
        let signal: Vec<f64> = (0..32).map(|c| 1.0 + (c as f64 * 0.7).sin()).collect();
        let g = integration_gain(&signal, 16, 1.0, 0.5, 400, 3);
        assert!(g.interval.0 < 16.0 && 16.0 < g.interval.1, "{g:?}");
        assert!((g.gain - 16.0).abs() < 1.5, "{g:?}");
        let one = integration_gain(&signal, 1, 1.0, 0.0, 400, 4);
        assert!(one.interval.0 < 1.0 && 1.0 < one.interval.1, "{one:?}");
    }
}
