//! Claim `phase-array-flat` (thesis 3.22): the complex quadratic ("chirp") sequence has a flat
//! spectrum, so its unimodular circulant attains `|det| = n^(n/2)`. Decided exactly in
//! `Z[zeta_2n]` for each reading of the printed branch condition.

use crate::claims::params::Check;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::exact::phase::{phase_flatness, PhaseFlatness};
use crate::families::chirp::{chirp_exponents, ChirpRule};
use rayon::prelude::*;
use serde::Deserialize;

/// Which parity selects the printed formula's branch.
#[derive(Debug, Clone, Copy, Deserialize, serde::Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Branch {
    /// The parity of the index `k`, as printed.
    Index,
    /// The parity of the length `n` (the Zadoff-Chu rule).
    Length,
}

/// Checker for `phase-array-flat`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseArrayFlat {
    max_n: u64,
    branch: Branch,
}

impl Check for PhaseArrayFlat {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let rule = match self.branch {
            Branch::Index => ChirpRule::ByIndexParity,
            Branch::Length => ChirpRule::ByLengthParity,
        };
        let res: Vec<(u64, PhaseFlatness)> = (2..=self.max_n)
            .into_par_iter()
            .map(|n| (n, phase_flatness(&chirp_exponents(n, rule), 2 * n)))
            .collect();
        let fails: Vec<u64> = res
            .iter()
            .filter(|(_, f)| *f != PhaseFlatness::Flat)
            .map(|(n, _)| *n)
            .collect();
        let ev = vec![
            format!(
                "exact test in Z[zeta_2n] (remainder modulo the cyclotomic polynomial) for n = 2..{}, branch by the parity of the {}",
                self.max_n, self.branch
            ),
            format!(
                "not flat at {} of {} lengths{}",
                fails.len(),
                res.len(),
                if fails.is_empty() {
                    String::new()
                } else {
                    format!(", first {:?}", fails.iter().take(8).collect::<Vec<_>>())
                }
            ),
        ];
        let o = if fails.is_empty() {
            Outcome::new(
                Verdict::Holds,
                format!(
                    "flat (|d_hat_j|^2 = n for every j, so |det| = n^(n/2)) for every n <= {} with the branch by the parity of the {}",
                    self.max_n, self.branch
                ),
            )
        } else {
            Outcome::new(
                Verdict::Refuted,
                format!(
                    "with the branch by the parity of the {}, not flat at {} of {} lengths",
                    self.branch,
                    fails.len(),
                    res.len()
                ),
            )
            .with_correction(format!(
                "not flat at n = {:?}",
                fails.iter().take(8).collect::<Vec<_>>()
            ))
        };
        Ok(o.with_evidence(ev))
    }
}

super::display_by_name!(Branch);
