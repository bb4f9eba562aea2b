//! Satellites of the greedy landscape (thesis 3.3, Fig 3-5).
//!
//! A local optimum of greedy search is a row none of whose `n` one-bit neighbours
//! has a strictly larger `|det|` (greedy stops at exactly these rows). If `L(n)` of
//! the `2^n` rows are local optima, each optimum has on average `f(n) = 2^n / L(n)`
//! satellites (starting rows that lead to it), and restarted greedy search needs on
//! the order of `L(n) = (2 / g)^n` restarts when `f(n) ~ g^n`.
//!
//! `L(n)` is counted exactly for small `n` (every row's determinant, from a
//! floating FFT rounded to the nearest integer, which is exact while the rounding
//! residue stays below 1/4; rows where it does not are recomputed in integers) and
//! estimated by sampling beyond (Wilson 95% interval on the fraction `L / 2^n`).

use super::greedy::exact_abs_det;
use crate::exact::det::DetError;
use num_traits::ToPrimitive;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use rustfft::{num_complex::Complex64, FftPlanner};
use serde::Serialize;

/// `|det circ(row)|` as an integer, by FFT with a rounding check (exact below 2^50).
fn det_u64(row: &[u8], fft: &dyn rustfft::Fft<f64>, buf: &mut Vec<Complex64>) -> Result<u64, DetError> {
    buf.clear();
    buf.extend(row.iter().map(|&b| Complex64::new(b as f64, 0.0)));
    fft.process(buf);
    let p = buf.iter().fold(Complex64::new(1.0, 0.0), |acc, z| acc * z);
    let r = p.re.abs().round();
    if (p.re.abs() - r).abs() < 0.25 && p.im.abs() < 0.25 && r < 2f64.powi(50) {
        Ok(r as u64)
    } else {
        Ok(exact_abs_det(row)?.to_u64().unwrap_or(u64::MAX))
    }
}

/// Exact number of local optima among all `2^n` rows (`n <= 26`).
pub fn count_local_optima(n: usize) -> Result<u64, DetError> {
    assert!((2..=26).contains(&n));
    let total = 1usize << n;
    let fft = FftPlanner::new().plan_fft_forward(n);
    let dets: Vec<u64> = (0..total)
        .into_par_iter()
        .map_init(
            || (Vec::with_capacity(n), vec![0u8; n]),
            |(buf, row), x| {
                for (i, r) in row.iter_mut().enumerate() {
                    *r = (x >> i & 1) as u8;
                }
                det_u64(row, fft.as_ref(), buf)
            },
        )
        .collect::<Result<_, _>>()?;
    Ok((0..total)
        .into_par_iter()
        .filter(|&x| (0..n).all(|i| dets[x ^ (1 << i)] <= dets[x]))
        .count() as u64)
}

/// Estimate of `L(n) / 2^n` from `samples` uniform rows: (hits, samples).
pub fn sample_local_optima(n: usize, samples: u64, seed: u64) -> Result<(u64, u64), DetError> {
    let hits: u64 = (0..samples)
        .into_par_iter()
        .map(|s| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ s.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ n as u64);
            let row: Vec<u8> = (0..n).map(|_| rng.random_range(0..2u8)).collect();
            let d = exact_abs_det(&row)?;
            for i in 0..n {
                let mut r = row.clone();
                r[i] ^= 1;
                if exact_abs_det(&r)? > d {
                    return Ok(0);
                }
            }
            Ok(1)
        })
        .sum::<Result<u64, DetError>>()?;
    Ok((hits, samples))
}

/// Wilson 95% interval for a binomial fraction.
pub fn wilson(hits: u64, n: u64) -> (f64, f64) {
    let z = 1.959_963_984_540_054f64;
    let (h, m) = (hits as f64, n as f64);
    let p = h / m;
    let d = 1.0 + z * z / m;
    let c = (p + z * z / (2.0 * m)) / d;
    let w = z * (p * (1.0 - p) / m + z * z / (4.0 * m * m)).sqrt() / d;
    ((c - w).max(0.0), (c + w).min(1.0))
}

/// One row of the satellite table.
#[derive(Debug, Clone, Serialize)]
pub struct SatelliteRow {
    /// Order.
    pub n: usize,
    /// Satellites per local optimum `2^n / L(n)`.
    pub satellites: f64,
    /// 95% interval (equal to the value when counted exactly).
    pub interval: (f64, f64),
    /// Whether `L(n)` was counted exactly.
    pub exact: bool,
}

/// Least-squares fit of `ln f(n) = a + n ln g`: returns `(g, 95% interval of g)`.
pub fn fit_growth(rows: &[SatelliteRow]) -> (f64, (f64, f64)) {
    let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.n as f64, r.satellites)).collect();
    let (b, (lo, hi)) = super::gap::log_slope(&pts);
    (b.exp(), (lo.exp(), hi.exp()))
}

/// Restarted greedy search, measured: for each of `trials` independent runs (ChaCha8 streams of
/// `seed`), the number of greedy runs from uniformly random rows until one ends at a row whose
/// exact `|det|` equals `optimum` (the exhaustive maximum). `cap` bounds the runs per trial; a
/// trial that hits the cap is reported as `None`, never as a success.
pub fn restarts_to_optimum(
    n: usize,
    optimum: &num_bigint::BigInt,
    trials: u64,
    seed: u64,
    cap: u64,
) -> Result<Vec<Option<u64>>, DetError> {
    (0..trials)
        .into_par_iter()
        .map(|t| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (n as u64) << 32);
            rng.set_stream(t + 1);
            for k in 1..=cap {
                let row = super::greedy::greedy(n, &mut rng);
                if exact_abs_det(&row)? == *optimum {
                    return Ok(Some(k));
                }
            }
            Ok(None)
        })
        .collect()
}
