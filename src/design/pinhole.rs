//! The optimal circulant pinhole (seed 3.13, Fig 3-28).

use crate::info::apertures::box_aperture;
use crate::info::mi::mi_circulant;
use crate::info::model::Model;
use crate::info::InfoError;

/// The width `m` (open cells, `1 <= m <= n`) of the circulant box of length `n` with the
/// largest seed-convention MI, and that MI in bits. Exact finite-n search over every width:
/// `n` FFTs of length `n`. Ties keep the narrower box.
pub fn optimal_box(n: usize, model: &Model) -> Result<(usize, f64), InfoError> {
    let mut best = (1, f64::NEG_INFINITY);
    for m in 1..=n {
        let v = mi_circulant(&box_aperture(n, m)?, model)?.seed_bits;
        if v > best.1 {
            best = (m, v);
        }
    }
    Ok(best)
}

/// The best of all `2^n - 1` nonzero binary circulants of length `2 <= n <= 24` by MI
/// (exhaustive, one FFT each), with its MI in bits.
pub fn best_circulant(n: usize, model: &Model) -> Result<(Vec<f64>, f64), InfoError> {
    if !(2..=24).contains(&n) {
        return Err(InfoError::Size(format!(
            "exhaustive search over 2^n masks needs 2 <= n <= 24; got {n}"
        )));
    }
    let mut best = (vec![], f64::NEG_INFINITY);
    for x in 1u32..1 << n {
        let a: Vec<f64> = (0..n).map(|i| (x >> i & 1) as f64).collect();
        let v = mi_circulant(&a, model)?.seed_bits;
        if v > best.1 {
            best = (a, v);
        }
    }
    Ok(best)
}
