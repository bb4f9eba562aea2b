//! The data of Fig 3-4: for each `n`, the exact optimum (where the exhaustive
//! search reaches), greedy search and random rows, each as a ratio to Hadamard's
//! bound (3.8). Ratios are decimal summaries of exact determinants.

use super::exhaustive::{search, SearchOptions};
use super::greedy::{exact_abs_det, greedy, random_row};
use crate::exact::hadamard::ratio_to_hadamard_01;
use num_bigint::BigInt;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

/// One `n` of Fig 3-4.
#[derive(Debug, Clone, Serialize)]
pub struct GapRow {
    /// Order.
    pub n: usize,
    /// Exact optimum over all {0,1} circulants, as a ratio to the bound (None beyond the exhaustive range).
    pub optimum: Option<f64>,
    /// The exact optimum itself (decimal).
    #[serde(with = "crate::io::decimal::option")]
    pub optimum_value: Option<BigInt>,
    /// Mean ratio of single greedy runs.
    pub greedy_mean: f64,
    /// Best ratio among the greedy runs.
    pub greedy_best: f64,
    /// Mean ratio of uniformly random rows.
    pub random_mean: f64,
    /// Number of greedy runs and random rows.
    pub samples: (usize, usize),
}

/// Compute the rows for `n` in `ns`; the exhaustive optimum only for `n <= exhaustive_max`.
/// A failed exhaustive search is an error, never a missing optimum.
pub fn gap_rows(
    ns: &[usize],
    exhaustive_max: usize,
    restarts: usize,
    random: usize,
    seed: u64,
) -> Result<Vec<GapRow>, super::SearchError> {
    ns.par_iter()
        .map(|&n| {
            let (optimum, optimum_value) = if n <= exhaustive_max {
                let r = search(&SearchOptions::new(n), &|_, _| {})?;
                match r.best01 {
                    Some(b) => (Some(ratio_to_hadamard_01(&b.value, n as u64)), Some(b.value)),
                    None => (None, None),
                }
            } else {
                (None, None)
            };
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (n as u64) << 20);
            let det = |row: Vec<u8>| match exact_abs_det(&row) {
                Ok(d) => Ok(ratio_to_hadamard_01(&d, n as u64)),
                Err(source) => Err(super::SearchError::Det { row, source }),
            };
            let g: Vec<f64> = (0..restarts)
                .map(|_| det(greedy(n, &mut rng)))
                .collect::<Result<_, _>>()?;
            let r: Vec<f64> = (0..random)
                .map(|_| det(random_row(n, &mut rng)))
                .collect::<Result<_, _>>()?;
            Ok(GapRow {
                n,
                optimum,
                optimum_value,
                greedy_mean: g.iter().sum::<f64>() / g.len().max(1) as f64,
                greedy_best: g.iter().copied().fold(0.0, f64::max),
                random_mean: r.iter().sum::<f64>() / r.len().max(1) as f64,
                samples: (restarts, random),
            })
        })
        .collect()
}

/// Least-squares slope of `ln y` against `n`, with its 95% interval.
pub fn log_slope(points: &[(f64, f64)]) -> (f64, (f64, f64)) {
    let logs: Vec<(f64, f64)> = points.iter().map(|&(x, y)| (x, y.ln())).collect();
    let (b, _, ci) = crate::stats::linear_fit(&logs);
    (b, ci)
}
