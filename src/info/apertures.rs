//! Standard apertures as masks of length `n` (thesis 3.7, 3.13, 4.1.2).

use super::InfoError;

/// Pinhole: one open cell, `p = 1/n`; `|a_hat_k|^2 = 1` for every `k`.
pub fn pinhole(n: usize) -> Result<Vec<f64>, InfoError> {
    box_aperture(n, 1)
}

/// Circulant box ("circulant pinhole") of `m` open cells, `p = m/n`, thesis 3.13:
/// `|a_hat_k|^2 = sin^2(pi k m / n) / sin^2(pi k / n)` exactly for `k != 0`, `m^2` at `k = 0`.
pub fn box_aperture(n: usize, m: usize) -> Result<Vec<f64>, InfoError> {
    if n < 2 || m == 0 || m > n {
        return Err(InfoError::Size(format!(
            "box of {m} open cells in {n}: need n >= 2 and 1 <= m <= n"
        )));
    }
    Ok((0..n).map(|i| f64::from(u8::from(i < m))).collect())
}

/// The squared magnitudes of the box's spectrum, from the closed form.
pub fn box_power_spectrum(n: usize, m: usize) -> Vec<f64> {
    (0..n)
        .map(|k| {
            if k == 0 {
                (m * m) as f64
            } else {
                let x = std::f64::consts::PI * k as f64 / n as f64;
                ((m as f64 * x).sin() / x.sin()).powi(2)
            }
        })
        .collect()
}

/// Edge occluder (half-open), thesis 4.1.2: the first `ceil(n/2)` cells open.
pub fn edge(n: usize) -> Result<Vec<f64>, InfoError> {
    box_aperture(n, n.div_ceil(2))
}

/// Open aperture: every cell open, `p = 1` (all AC frequencies vanish).
pub fn open(n: usize) -> Result<Vec<f64>, InfoError> {
    box_aperture(n, n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_spectrum_closed_form() {
        for (n, m) in [(16usize, 1usize), (31, 7), (100, 50), (257, 200)] {
            let a = box_aperture(n, m).unwrap();
            let fft = crate::info::mi::power_spectrum(&a);
            for (k, (x, y)) in fft.iter().zip(box_power_spectrum(n, m)).enumerate() {
                assert!((x - y).abs() < 1e-9 * (1.0 + y), "n={n} m={m} k={k}: {x} vs {y}");
            }
        }
        assert!(box_aperture(5, 0).is_err() && box_aperture(5, 6).is_err() && box_aperture(1, 1).is_err());
    }
}
