//! Every binary circulant occluder of a length scored by MI and by LMMSE error (thesis 3.10: both
//! metrics "privilege spectrally-flat occluders over all alternatives in the limit of high SNR").

use crate::info::mi::{mi_circulant, mse_circulant};
use crate::info::model::Model;
use crate::info::InfoError;
use rayon::prelude::*;

/// The best masks at one SNR: the bits of the MI-maximising and of the MSE-minimising circulant
/// (first row: cell `k` is bit `k`; ties go to the lowest bits).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MetricBest {
    /// Scene variance.
    pub theta: f64,
    /// MI-maximising mask.
    pub mi_best: u64,
    /// MSE-minimising mask.
    pub mse_best: u64,
}

/// The largest length scanned: `2^n - 1` masks.
pub const MAX_N: usize = 24;

/// The cells of the mask `bits` of length `n`.
pub fn cells_of(bits: u64, n: usize) -> Vec<f64> {
    (0..n).map(|k| ((bits >> k) & 1) as f64).collect()
}

/// Whether the mask `bits` of length `n` is spectrally flat: a cyclic difference set, decided
/// exactly from its periodic autocorrelation (`exact::diffset`).
pub fn is_flat(bits: u64, n: usize) -> bool {
    let cells: Vec<u8> = (0..n).map(|k| ((bits >> k) & 1) as u8).collect();
    crate::exact::diffset::flatness_1d(&cells).difference_set.is_some()
}

/// Score every nonzero 0/1 circulant of length `n` under `model(theta)` at each `theta`
/// (exposure `t` for the MSE).
pub fn best_circulants(
    n: usize,
    thetas: &[f64],
    model: &(dyn Fn(f64) -> Result<Model, InfoError> + Sync),
    t: f64,
) -> Result<Vec<MetricBest>, InfoError> {
    if !(2..=MAX_N).contains(&n) {
        return Err(InfoError::Size(format!(
            "the exhaustive circulant scan takes 2 <= n <= {MAX_N}; got {n}"
        )));
    }
    thetas
        .iter()
        .map(|&theta| {
            let m = model(theta)?;
            let scores: Vec<(u64, f64, f64)> = (1..1u64 << n)
                .into_par_iter()
                .map(|b| {
                    let a = cells_of(b, n);
                    Ok((b, mi_circulant(&a, &m)?.mi_bits, mse_circulant(&a, &m, t)?))
                })
                .collect::<Result<_, InfoError>>()?;
            let mi_best = scores
                .iter()
                .fold((0u64, f64::NEG_INFINITY), |a, s| if s.1 > a.1 { (s.0, s.1) } else { a })
                .0;
            let mse_best = scores
                .iter()
                .fold((0u64, f64::INFINITY), |a, s| if s.2 < a.1 { (s.0, s.2) } else { a })
                .0;
            Ok(MetricBest {
                theta,
                mi_best,
                mse_best,
            })
        })
        .collect()
}

/// The SNR at which the Paley mask (with 0, weight `(n+1)/2`, spectrally flat) and the open mask
/// (every cell 1) have equal MI at the prime `n = 3 mod 4` under `model(theta)`, by bisection in
/// `log theta` on `[lo, hi]` (60 halvings). Below it the open mask, which passes only the scene's
/// total, has the larger MI (thesis 3.7.1: the flat pattern's optimality "without considering
/// the signal strength"). `None` when the difference keeps one sign on the bracket.
pub fn flat_open_crossover(
    n: usize,
    model: &dyn Fn(f64) -> Result<Model, InfoError>,
    lo: f64,
    hi: f64,
) -> Result<Option<f64>, InfoError> {
    if crate::families::residue::paley_condition(n as u64).is_none() {
        return Err(InfoError::Size(format!(
            "n = {n}: the Paley mask needs a prime n = 3 mod 4"
        )));
    }
    let flat: Vec<f64> = crate::families::residue::paley(n as u64, true)
        .iter()
        .map(|&b| b as f64)
        .collect();
    let open = vec![1.0; n];
    crate::stats::log_bisect(
        |theta: f64| {
            let m = model(theta)?;
            Ok(mi_circulant(&flat, &m)?.mi_bits - mi_circulant(&open, &m)?.mi_bits)
        },
        lo,
        hi,
        60,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::info::model::{Noise, Normalisation, Prior};

    // n = 3: the masks are 100 (and shifts), 110 (and shifts), 111. The open 111 has spectrum
    // (9, 0, 0) and loses two frequencies; 110 has |a_hat|^2 = (4, 1, 1): at high SNR its two
    // nonzero AC terms win (the DMBC of length 3, k = 2, lambda = 1), at low SNR the open mask's
    // light wins the MI.
    #[test]
    fn length_three_by_hand() {
        let model = |theta: f64| Model::new(theta, Noise::new(1.0, 0.0)?, Prior::Iid, Normalisation::PerPixel);
        let r = best_circulants(3, &[1e-3, 1e6], &model, 1.0).unwrap();
        assert_eq!(r[1].mi_best.count_ones(), 2, "{r:?}");
        assert_eq!(r[1].mse_best.count_ones(), 2, "{r:?}");
        assert_eq!(r[0].mi_best, 0b111, "{r:?}");
        assert!(best_circulants(25, &[1.0], &model, 1.0).is_err());
    }

    #[test]
    fn flat_and_open_cross_where_the_closed_forms_do() {
        // Total normalisation, J = 0, large n: flat ~ log2(1 + theta/4) + theta/(4 ln 2), open
        // = log2(1 + theta); they cross where those two are equal.
        let model = |theta: f64| Model::new(theta, Noise::new(1.0, 0.0)?, Prior::Iid, Normalisation::Total);
        let g = flat_open_crossover(10007, &model, 1e-3, 1e3).unwrap().unwrap();
        let h = |t: f64| (1.0 + t / 4.0).log2() + t / (4.0 * std::f64::consts::LN_2) - (1.0 + t).log2();
        let (mut a, mut c) = (0.01f64, 100.0f64);
        for _ in 0..100 {
            let m = (a * c).sqrt();
            if h(m) < 0.0 {
                a = m
            } else {
                c = m
            }
        }
        assert!((g - a).abs() < 2e-3 * a, "{g} against {a}");
        assert!(flat_open_crossover(12, &model, 1e-3, 1e3).is_err());
    }
}
