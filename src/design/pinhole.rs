//! The optimal circulant pinhole (thesis 3.13, Fig 3-28).

use crate::info::apertures::box_aperture;
use crate::info::mi::mi_circulant;
use crate::info::model::Model;
use crate::info::InfoError;

/// The width `m` (open cells, `1 <= m <= n`) of the circulant box of length `n` with the
/// largest thesis-convention MI, and that MI in bits. Exact finite-n search over every width:
/// `n` FFTs of length `n`. Ties keep the narrower box.
pub fn optimal_box(n: usize, model: &Model) -> Result<(usize, f64), InfoError> {
    let mut best = (1, f64::NEG_INFINITY);
    for m in 1..=n {
        let v = mi_circulant(&box_aperture(n, m)?, model)?.mi_bits;
        if v > best.1 {
            best = (m, v);
        }
    }
    Ok(best)
}

/// The width `m` of the circulant box of length `n` with the smallest LMMSE error
/// `sum_k [1/d_k + t |a_hat_k|^2 / (n (W + pJ))]^-1` (thesis 3.8, exposure `t`), and that error.
/// Exact finite-n search over every width; ties keep the narrower box. The MSE-optimal and
/// the MI-optimal ([`optimal_box`]) widths differ in general.
pub fn mse_optimal_box(n: usize, model: &Model, t: f64) -> Result<(usize, f64), InfoError> {
    let mut best = (1, f64::INFINITY);
    for m in 1..=n {
        let v = crate::info::mi::mse_circulant(&box_aperture(n, m)?, model, t)?;
        if v < best.1 {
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
        let v = mi_circulant(&a, model)?.mi_bits;
        if v > best.1 {
            best = (a, v);
        }
    }
    Ok(best)
}

/// The half power spectra of all `2^n - 1` nonzero binary circulants of length `n` (2..=20;
/// memory grows like `2^n n`), computed once, so that the exhaustive optimum under many conditions costs one pass of
/// [`crate::info::mi::mi_half`] per mask and condition instead of one FFT.
pub struct CirculantTable {
    n: usize,
    /// `(p, |a_hat_k|^2 for k <= n/2)` per mask; mask `x` is row `x - 1` (bit `i` = cell `i`).
    rows: Vec<(f64, Vec<f64>)>,
}

impl CirculantTable {
    /// Every nonzero binary circulant of length `n`.
    pub fn new(n: usize) -> Result<Self, InfoError> {
        if !(2..=20).contains(&n) {
            return Err(InfoError::Size(format!(
                "a table of all 2^n masks needs 2 <= n <= 20; got {n}"
            )));
        }
        let rows = (1u32..1 << n)
            .map(|x| {
                let a: Vec<f64> = (0..n).map(|i| (x >> i & 1) as f64).collect();
                (
                    a.iter().sum::<f64>() / n as f64,
                    crate::info::mi::half_power_spectrum(&a),
                )
            })
            .collect();
        Ok(CirculantTable { n, rows })
    }

    /// Number of masks.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether the table is empty (never, for a valid `n`).
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The mask of row `i`.
    pub fn mask(&self, i: usize) -> Vec<f64> {
        let x = i as u32 + 1;
        (0..self.n).map(|c| (x >> c & 1) as f64).collect()
    }

    /// The row with the largest thesis-convention MI (bits) under `model`, and that MI; ties keep
    /// the first row.
    pub fn best(&self, model: &Model) -> Result<(usize, f64), InfoError> {
        let d = model.scene_spectrum(self.n)?;
        let mut best = (0, f64::NEG_INFINITY);
        for (i, (p, h)) in self.rows.iter().enumerate() {
            let v = crate::info::mi::mi_half(h, self.n, |k| d[k], model.noise.power(*p));
            if v > best.1 {
                best = (i, v);
            }
        }
        Ok(best)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::info::model::{DecayExponent, DecayNormaliser, Noise, Normalisation, Prior};

    #[test]
    fn table_optimum_equals_the_fft_enumeration() {
        // The table's precomputed half spectra must give the same optimum as one FFT per mask.
        for (n, beta, j) in [(7usize, 0.3, 0.0), (10, 0.05, 1.0), (11, 0.9, 0.5)] {
            let prior = Prior::exp_decay(beta, DecayExponent::TwoKOverN, DecayNormaliser::One).unwrap();
            let m = Model::new(50.0, Noise::new(1.0, j).unwrap(), prior, Normalisation::PerPixel).unwrap();
            let t = CirculantTable::new(n).unwrap();
            let (i, v) = t.best(&m).unwrap();
            let (a, w) = best_circulant(n, &m).unwrap();
            assert!((v - w).abs() <= 1e-12 * w, "n = {n}: {v} vs {w}");
            assert_eq!(
                mi_circulant(&t.mask(i), &m).unwrap().mi_bits,
                mi_circulant(&a, &m).unwrap().mi_bits
            );
        }
        assert!(CirculantTable::new(21).is_err());
    }
}
