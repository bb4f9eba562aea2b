//! Claim `circulant-once` (thesis 3.2): a mask repeated once makes the halfway transfer matrix
//! circulant, checked on the simulator's own operators.

use crate::claims::params::{in_range, Check};
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::sim::builders::{halfway_1d, repeated_once};
use crate::sim::occluder::Occluder;
use crate::sim::operator::is_circulant;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

/// Checker for `circulant-once`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CirculantOnce {
    /// Every 0/1 period up to this `n`.
    exhaustive_max_n: u64,
    /// Every 0/1 mask of `2n - 1` cells up to this `n` (the converse).
    converse_max_n: u64,
    /// Random periods at these `n`.
    random_n: Vec<u64>,
    seed: u64,
}

/// The dense halfway operator of the finite mask `cells` (`2n - 1` cells) at resolution `n`.
fn halfway(cells: Vec<f64>, n: usize) -> Result<nalgebra::DMatrix<f64>, ClaimError> {
    Ok(halfway_1d(&Occluder::line(cells, n, false)?).to_dense()?)
}

impl Check for CirculantOnce {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        in_range("exhaustive_max_n", self.exhaustive_max_n, 2, 14)?;
        in_range("converse_max_n", self.converse_max_n, 2, 8)?;
        self.random_n.iter().try_for_each(|&n| in_range("random_n", n, 2, 2000))
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let bits = |b: u64, len: usize| (0..len).map(|k| ((b >> k) & 1) as f64).collect::<Vec<f64>>();
        let mut periods: Vec<Vec<f64>> = (2..=self.exhaustive_max_n as usize)
            .flat_map(|n| (0..1u64 << n).map(move |b| bits(b, n)))
            .collect();
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        periods.extend(
            self.random_n
                .iter()
                .map(|&n| (0..n).map(|_| rng.random_range(0..2u8) as f64).collect()),
        );
        let mut unequal = vec![];
        for s in &periods {
            let n = s.len();
            let t = halfway(repeated_once(s), n)?;
            let c = halfway_1d(&Occluder::line(s.clone(), n, true)?).to_dense()?;
            if !is_circulant(&t) || t != c {
                unequal.push(s.iter().map(|&x| x as u8).collect::<Vec<_>>());
            }
        }
        // The converse: a finite mask of 2n - 1 cells gives a circulant exactly when it repeats.
        let mut converse_wrong = vec![];
        let mut circulant_masks = 0u64;
        for n in 2..=self.converse_max_n as usize {
            for b in 0..1u64 << (2 * n - 1) {
                let cells = bits(b, 2 * n - 1);
                let periodic = (0..n - 1).all(|k| cells[k] == cells[k + n]);
                let circ = is_circulant(&halfway(cells, n)?);
                circulant_masks += circ as u64;
                if circ != periodic {
                    converse_wrong.push((n, b));
                }
            }
        }
        let (v, s) = if unequal.is_empty() && converse_wrong.is_empty() {
            (
                Verdict::Holds,
                format!(
                    "for all {} periods checked (every 0/1 period up to n = {}, random ones at n = {:?}) the halfway operator of the mask repeated once (2n - 1 cells) is circulant and equals the repeating mask's circulant entry for entry; conversely, of every 0/1 mask of 2n - 1 cells up to n = {}, exactly the {} that repeat give a circulant",
                    periods.len(),
                    self.exhaustive_max_n,
                    self.random_n,
                    self.converse_max_n,
                    circulant_masks
                ),
            )
        } else {
            (
                Verdict::Refuted,
                format!("not circulant for periods {unequal:?}; converse fails at (n, mask bits) {converse_wrong:?}"),
            )
        };
        Ok(Outcome::new(v, s))
    }
}
