//! Claim `nonbinary-entries` (thesis 3.11): the averaged square transfer matrix off halfway has
//! entries between 0 and 1/n that come from the pixel grid alone.

use super::Rate;
use crate::claims::params::{in_range, Check};
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::sim::averaged::{averaged_square, fixed_pattern_cells, nonbinary_entries};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

/// Checker for `nonbinary-entries`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NonbinaryEntries {
    ns: Vec<u64>,
    depths: Vec<f64>,
    /// A fixed occluder: equal segments, open (1) or not (0).
    pattern: Vec<f64>,
    seed: u64,
    /// Random masks averaged at each n.
    random_masks: u64,
    /// How far from 0 the fitted exponent of the random masks' fraction may be and still be
    /// "not shrinking".
    steady_tolerance: f64,
}

impl Check for NonbinaryEntries {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        self.ns.iter().try_for_each(|&n| in_range("ns", n, 3, 2048))
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let mut ev = vec![];
        let mut wrong = vec![];
        let mut levels = vec![];
        for &f in &self.depths {
            // (n, count, fraction) for the fixed occluder and for a fresh random mask at each n.
            // Mean count over `copies` occluders `cells(n, copy)`.
            let rows = |copies: u64, cells: &dyn Fn(usize, u64) -> Vec<f64>| -> Vec<(f64, f64, f64)> {
                self.ns
                    .iter()
                    .map(|&n| {
                        let n = n as usize;
                        let c = (0..copies)
                            .map(|r| nonbinary_entries(&averaged_square(&cells(n, r), n, false, f), n) as f64)
                            .sum::<f64>()
                            / copies as f64;
                        (n as f64, c, c / (n * n) as f64)
                    })
                    .collect()
            };
            let fixed = rows(1, &|n, _| fixed_pattern_cells(&self.pattern, n));
            let random = rows(self.random_masks.max(1), &|n, r| {
                let mut rng = ChaCha8Rng::seed_from_u64(self.seed ^ (n as u64) << 16 ^ r);
                (0..2 * n - 1).map(|_| rng.random_range(0..2u8) as f64).collect()
            });
            let fit = |r: &[(f64, f64, f64)], pick: fn(&(f64, f64, f64)) -> f64| {
                Rate::fit(&r.iter().map(|x| (x.0, pick(x))).collect::<Vec<_>>())
            };
            let (count, frac) = (fit(&fixed, |x| x.1), fit(&fixed, |x| x.2));
            let rfrac = fit(&random, |x| x.2);
            ev.push(format!(
                "depth {f:.4}: fixed occluder: nonbinary entries {:?} at n = {:?}, count grows as {}, fraction as {}; random masks (mean of {}): fraction {:?}, as {}",
                fixed.iter().map(|x| x.1 as u64).collect::<Vec<_>>(),
                self.ns,
                count.describe(),
                frac.describe(),
                self.random_masks,
                random.iter().map(|x| format!("{:.3}", x.2)).collect::<Vec<_>>(),
                rfrac.describe()
            ));
            levels.push(format!("{:.1}% at depth {f:.4}", 100.0 * random[0].2));
            if !(count.interval.0 > 0.0 && frac.interval.1 < 0.0 && (rfrac.slope).abs() <= self.steady_tolerance) {
                wrong.push(format!("{f:.4}"));
            }
        }
        let o = if wrong.is_empty() {
            Outcome::new(Verdict::Holds, format!("at every depth {:?}: for a fixed occluder the number of nonbinary entries grows with n and their fraction shrinks; for occluders that grow more complex with n (fresh random masks) the fraction stays (exponent within {} of 0); the random masks' nonbinary fraction at n = {}: {}", self.depths, self.steady_tolerance, self.ns[0], levels.join(", ")))
        } else {
            Outcome::new(
                Verdict::Refuted,
                format!("the stated growth or shrinkage fails at depths {wrong:?}"),
            )
        };
        Ok(o.with_evidence(ev))
    }
}
