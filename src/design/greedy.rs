//! Greedy bit-flip search for the MI-best binary circulant (seed 3.5, Fig 3-8).

use crate::info::mi::mi_circulant;
use crate::info::model::Model;
use crate::info::InfoError;

/// Hill-climb from `start` by single-cell flips: sweep the cells in order, keep a flip when it
/// raises the seed-convention MI, stop after a sweep with no improvement (or `max_sweeps`).
/// Returns the local optimum and its MI in bits. Each step is one exact FFT evaluation.
pub fn greedy_mi(start: &[f64], model: &Model, max_sweeps: usize) -> Result<(Vec<f64>, f64), InfoError> {
    let mut a = start.to_vec();
    let mut cur = mi_circulant(&a, model)?.seed_bits;
    for _ in 0..max_sweeps {
        let mut improved = false;
        for j in 0..a.len() {
            a[j] = 1.0 - a[j];
            if a.iter().all(|&x| x == 0.0) {
                a[j] = 1.0 - a[j];
                continue;
            }
            let v = mi_circulant(&a, model)?.seed_bits;
            if v > cur * (1.0 + 1e-14) {
                cur = v;
                improved = true;
            } else {
                a[j] = 1.0 - a[j];
            }
        }
        if !improved {
            break;
        }
    }
    Ok((a, cur))
}
