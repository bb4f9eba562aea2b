//! Claim `grey-entries-conjecture` (seed 3.7.3): a max-det circulant with entries in [0, 1]
//! needs only O(1) non-binary entries per row.

use crate::claims::params::Params;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::maxdet::grey::grey_optimum;
use rayon::prelude::*;

/// Checker for `grey-entries-conjecture`.
pub fn grey_entries(p: &Params) -> Result<Outcome, ClaimError> {
    let (lo, hi) = (p.u64("n_min")? as usize, p.u64("n_max")? as usize);
    let restarts = p.u64("restarts")? as usize;
    let rows: Result<Vec<_>, String> = (lo..=hi)
        .into_par_iter()
        .map(|n| grey_optimum(n, restarts, 1).map(|g| (n, g)))
        .collect();
    let rows = rows.map_err(ClaimError::Check)?;
    let mut ev = vec![format!(
        "coordinate ascent over [0,1]^n from the best binary row and {restarts} random rows; binary maximum exhaustive over 2^n rows (floating point, an empirical search)"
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
        if gain > 1.0 + 1e-9 {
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
    let bounded = max_nb <= 2 && late <= early.max(1);
    let (v, s) = if bounded {
        (
            Verdict::Supported,
            format!(
                "n = {lo}..{hi}: optima need at most {max_nb} non-binary entries; grey beats binary at {} of {} lengths",
                gains.len(),
                rows.len()
            ),
        )
    } else {
        (
            Verdict::Open,
            format!("n = {lo}..{hi}: the non-binary count grows ({early} then {late}): evidence against O(1), not a disproof of an asymptotic claim"),
        )
    };
    Ok(Outcome::new(v, s).with_evidence(ev))
}
