//! Claim `hadamard-01-bound` (thesis 3.2.1): `|det B| <= 2^-n (n+1)^((n+1)/2)` for every {0,1}
//! matrix of order `n`, and the doubling map multiplies `det` by `2^n`.

use crate::claims::params::Check;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::exact::hadamard::{cmp_hadamard_01, det_exact, doubling_map, max_det_01_exhaustive, ratio_to_hadamard_01};
use num_bigint::BigInt;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;
use std::cmp::Ordering;

/// Checker for `hadamard-01-bound`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bound01 {
    exhaustive_max_n: u64,
    random_max_n: u64,
    random_samples: u64,
    doubling_samples: u64,
    doubling_max_n: u64,
    seed: u64,
}

fn random_01(rng: &mut ChaCha8Rng, n: usize) -> Vec<Vec<u8>> {
    (0..n)
        .map(|_| (0..n).map(|_| rng.random_range(0..2u8)).collect())
        .collect()
}

fn as_i64(m: &[Vec<u8>]) -> Vec<Vec<i64>> {
    m.iter().map(|r| r.iter().map(|&x| x as i64).collect()).collect()
}

impl Check for Bound01 {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        use crate::claims::params::in_range;
        // 2^(n^2) matrices: n = 6 is 6.9e10 determinants; beyond, no run ends.
        in_range("exhaustive_max_n", self.exhaustive_max_n, 1, 6)?;
        in_range("random_max_n", self.random_max_n, 1, 200)?;
        in_range("random_samples", self.random_samples, 1, 10_000_000)?;
        in_range("doubling_samples", self.doubling_samples, 1, 10_000_000)?;
        in_range("doubling_max_n", self.doubling_max_n, 1, 60)
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let mut ev = Vec::new();
        let mut maxima = Vec::new();
        for n in 1..=self.exhaustive_max_n as usize {
            let m = max_det_01_exhaustive(n)?;
            if cmp_hadamard_01(&BigInt::from(m), n as u64) == Ordering::Greater {
                return Ok(Outcome::new(
                    Verdict::Refuted,
                    format!("an order-{n} 0/1 matrix has |det| = {m} above the bound"),
                )
                .with_correction(format!("n = {n}, |det| = {m}")));
            }
            maxima.push(format!(
                "n={n}: max |det| = {m} (ratio to the bound {:.4})",
                ratio_to_hadamard_01(&BigInt::from(m), n as u64)
            ));
        }
        ev.push(format!(
            "exhaustive over all 0/1 matrices, n = 1..{}: {}",
            self.exhaustive_max_n,
            maxima.join("; ")
        ));
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let mut worst = 0.0f64;
        for n in self.exhaustive_max_n as usize + 1..=self.random_max_n as usize {
            for _ in 0..self.random_samples {
                let m = random_01(&mut rng, n);
                let d = det_exact(&as_i64(&m))?;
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
            "{} random 0/1 matrices (seed {}) for each n = {}..{}: none exceeds the bound; largest |det|/bound = {worst:.4}",
            self.random_samples,
            self.seed,
            self.exhaustive_max_n + 1,
            self.random_max_n
        ));
        for _ in 0..self.doubling_samples {
            let n = rng.random_range(1..=self.doubling_max_n as usize);
            let b = random_01(&mut rng, n);
            let d = det_exact(&as_i64(&b))?;
            let dd = det_exact(&doubling_map(&b))?;
            if dd != d.clone() * (BigInt::from(1) << n) {
                return Ok(Outcome::new(
                    Verdict::Refuted,
                    format!("the doubling map gives det {dd}, not 2^{n} x {d}"),
                )
                .with_correction(format!("B = {b:?}: det B = {d}, det of doubled = {dd}")));
            }
        }
        ev.push(format!(
            "doubling map: det(D(B)) = 2^n det(B) exactly on {} random B, n = 1..{}",
            self.doubling_samples, self.doubling_max_n
        ));
        Ok(Outcome::new(
            Verdict::Holds,
            format!(
                "no 0/1 matrix exceeds the bound: exhaustively for n <= {}, in {} random samples per n up to {}; doubling map exact in {} samples",
                self.exhaustive_max_n, self.random_samples, self.random_max_n, self.doubling_samples
            ),
        )
        .with_evidence(ev))
    }
}
