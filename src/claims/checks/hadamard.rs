//! Claim `hadamard-01-bound` (seed 3.2.1): `|det B| <= 2^-n (n+1)^((n+1)/2)` for
//! every {0,1} matrix of order `n`, and the doubling map multiplies `det` by `2^n`.

use crate::claims::params::Params;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::exact::det::{bareiss_det, bareiss_det_i128};
use crate::exact::hadamard::{cmp_hadamard_01, doubling_map, ratio_to_hadamard_01};
use num_bigint::BigInt;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::cmp::Ordering;

/// Exact determinant of a small 0/1 matrix given as row bit masks (`n <= 8`), by
/// in-place Bareiss on a stack array (every intermediate is a minor, far below `i128`'s range).
fn det_bits(rows: &[u32], n: usize) -> i64 {
    let mut a = [[0i128; 8]; 8];
    for (i, &r) in rows.iter().enumerate() {
        for (j, slot) in a[i].iter_mut().enumerate().take(n) {
            *slot = (r >> j & 1) as i128;
        }
    }
    // Rows longer than n are fine: the elimination only reads columns 0..n.
    crate::exact::det::bareiss_in_place(&mut a[..n]).map_or(0, |d| d as i64)
}

/// Maximum `|det|` over all {0,1} matrices of order `n <= 7`. Row order only
/// changes the sign and repeated rows give 0, so it suffices to scan sets of `n`
/// distinct rows: `C(2^n, n)` determinants instead of `2^(n^2)`.
pub fn max_det_01_exhaustive(n: usize) -> i64 {
    assert!((1..=7).contains(&n));
    let total = 1u32 << n;
    (0..total)
        .into_par_iter()
        .map(|first| {
            let mut rows = vec![first];
            let mut best = 0i64;
            scan(&mut rows, n, total, &mut best);
            best
        })
        .max()
        .unwrap_or(0)
}

fn scan(rows: &mut Vec<u32>, n: usize, total: u32, best: &mut i64) {
    if rows.len() == n {
        *best = (*best).max(det_bits(rows, n).abs());
        return;
    }
    let start = rows.last().map_or(0, |&r| r + 1);
    for r in start..total {
        rows.push(r);
        scan(rows, n, total, best);
        rows.pop();
    }
}

fn random_01(rng: &mut ChaCha8Rng, n: usize) -> Vec<Vec<u8>> {
    (0..n)
        .map(|_| (0..n).map(|_| rng.random_range(0..2u8)).collect())
        .collect()
}

fn det_exact(m: &[Vec<u8>]) -> BigInt {
    let as_i64: Vec<Vec<i64>> = m.iter().map(|r| r.iter().map(|&x| x as i64).collect()).collect();
    match bareiss_det_i128(&as_i64) {
        Some(d) => BigInt::from(d),
        None => {
            let big: Vec<Vec<BigInt>> = as_i64
                .iter()
                .map(|r| r.iter().map(|&x| BigInt::from(x)).collect())
                .collect();
            bareiss_det(&big).expect("square")
        }
    }
}

/// Checker for `hadamard-01-bound`.
pub fn bound_01(p: &Params) -> Result<Outcome, ClaimError> {
    let exhaustive_max = p.u64("exhaustive_max_n")? as usize;
    let random_max = p.u64("random_max_n")? as usize;
    let samples = p.u64("random_samples")? as usize;
    let doubling_samples = p.u64("doubling_samples")? as usize;
    let seed = p.u64_or("seed", 1)?;
    if exhaustive_max > 7 {
        return Err(ClaimError::Param {
            key: "exhaustive_max_n".into(),
            message: "at most 7".into(),
        });
    }
    let mut ev = Vec::new();
    let mut maxima = Vec::new();
    for n in 1..=exhaustive_max {
        let m = max_det_01_exhaustive(n);
        if cmp_hadamard_01(&BigInt::from(m), n as u64) == Ordering::Greater {
            return Ok(Outcome::new(
                Verdict::Refuted,
                format!("an order-{n} 0/1 matrix has |det| = {m} above the bound"),
            )
            .with_correction(format!("n = {n}, |det| = {m}")));
        }
        maxima.push(format!("n={n}: max |det| = {m} (bound {:.4})", bound(n)));
    }
    ev.push(format!(
        "exhaustive over all 0/1 matrices, n = 1..{exhaustive_max}: {}",
        maxima.join("; ")
    ));
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut worst = 0.0f64;
    for n in exhaustive_max + 1..=random_max {
        for _ in 0..samples {
            let m = random_01(&mut rng, n);
            let d = det_exact(&m);
            if cmp_hadamard_01(&d, n as u64) == Ordering::Greater {
                return Ok(
                    Outcome::new(Verdict::Refuted, format!("a random order-{n} matrix exceeds the bound"))
                        .with_correction(format!("{m:?} has det {d}")),
                );
            }
            worst = worst.max(ratio_to_hadamard_01(&d, n as u64));
        }
    }
    ev.push(format!(
        "{samples} random 0/1 matrices (seed {seed}) for each n = {}..{random_max}: none exceeds the bound; largest |det|/bound = {worst:.4}",
        exhaustive_max + 1
    ));
    for _ in 0..doubling_samples {
        let n = rng.random_range(1..=12usize);
        let b = random_01(&mut rng, n);
        let d = det_exact(&b);
        let dd = bareiss_det_i128(&doubling_map(&b))
            .map(BigInt::from)
            .expect("order <= 13 fits i128");
        if dd != d.clone() * BigInt::from(1u64 << n) {
            return Ok(
                Outcome::new(Verdict::Refuted, "the doubling map does not multiply det by 2^n")
                    .with_correction(format!("B = {b:?}: det B = {d}, det of doubled = {dd}")),
            );
        }
    }
    ev.push(format!(
        "doubling map: det(D(B)) = 2^n det(B) exactly on {doubling_samples} random B, n = 1..12"
    ));
    Ok(Outcome::new(
        Verdict::Holds,
        format!("proved exhaustively for n <= {exhaustive_max}; no violation in random samples up to n = {random_max}; doubling map exact"),
    )
    .with_evidence(ev))
}

fn bound(n: usize) -> f64 {
    ((n as f64 + 1.0) / 2.0 * ((n + 1) as f64).ln() - n as f64 * std::f64::consts::LN_2).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exhaustive_maxima_match_oeis_a003432() {
        // OEIS A003432 (maximal determinant of an n x n (0,1)-matrix): 1, 1, 2, 3, 5, 9.
        let got: Vec<i64> = (1..=5).map(max_det_01_exhaustive).collect();
        assert_eq!(got, vec![1, 1, 2, 3, 5]);
    }
}
