//! Claim `grey-entries-conjecture` (thesis 3.7.3): a max-det circulant with entries in [0, 1]
//! needs only O(1) non-binary entries per row.

use crate::claims::params::Check;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::maxdet::grey::grey_optimum;
use rayon::prelude::*;
use serde::Deserialize;

/// Checker for `grey-entries-conjecture`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GreyEntries {
    n_min: u64,
    n_max: u64,
    restarts: u64,
    seed: u64,
    /// "O(1)": at most this many non-binary entries anywhere in the range.
    max_non_binary: u64,
    /// A grey row "beats" the binary optimum when its det is larger by this factor.
    gain_tie: f64,
}

impl Check for GreyEntries {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let rows: Result<Vec<_>, crate::maxdet::SearchError> = (self.n_min as usize..=self.n_max as usize)
            .into_par_iter()
            .map(|n| grey_optimum(n, self.restarts as usize, self.seed).map(|g| (n, g)))
            .collect();
        let rows = rows?;
        let mut ev = vec![format!(
            "coordinate ascent over [0,1]^n from the best binary row and {} random rows; binary maximum exhaustive over 2^n rows (floating point: an empirical search, not a proof)",
            self.restarts
        )];
        let mut gains = vec![];
        for (n, g) in &rows {
            let gain = (g.ln_det - g.binary_ln_det).exp();
            let row: Vec<String> = g.row.iter().map(|x| format!("{x:.4}")).collect();
            ev.push(format!(
                "n = {n}: binary max |det| = {:.6e}, grey max {:.6e} (x {gain:.6}), non-binary entries {}; row [{}]",
                g.binary_ln_det.exp(),
                g.ln_det.exp(),
                g.non_binary,
                row.join(", ")
            ));
            if gain > 1.0 + self.gain_tie {
                gains.push(*n);
            }
        }
        let max_nb = rows.iter().map(|r| r.1.non_binary).max().unwrap_or(0);
        let half = rows.len() / 2;
        let early = rows[..half].iter().map(|r| r.1.non_binary).max().unwrap_or(0);
        let late = rows[half..].iter().map(|r| r.1.non_binary).max().unwrap_or(0);
        ev.push(format!(
            "grey rows beat every binary row at n = {gains:?}; most non-binary entries needed: {max_nb} (first half of the range {early}, second half {late})"
        ));
        let bounded = max_nb as u64 <= self.max_non_binary && late <= early.max(1);
        let (v, s) = if bounded {
            (
                Verdict::Supported,
                format!(
                    "n = {}..{}: optima need at most {max_nb} non-binary entries (not growing: {early} then {late}); grey beats binary at {} of {} lengths",
                    self.n_min,
                    self.n_max,
                    gains.len(),
                    rows.len()
                ),
            )
        } else {
            (
                Verdict::Open,
                format!(
                    "n = {}..{}: up to {max_nb} non-binary entries ({early} then {late}): evidence against O(1), not a disproof of an asymptotic claim",
                    self.n_min, self.n_max
                ),
            )
        };
        Ok(Outcome::new(v, s).with_evidence(ev))
    }
}
