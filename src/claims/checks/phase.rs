//! Claim `phase-array-flat` (seed 3.22): the complex quadratic ("chirp") sequence
//! has a flat spectrum, so its unimodular circulant attains `|det| = n^(n/2)`.

use crate::claims::params::Params;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::exact::phase::{phase_flatness, PhaseFlatness};
use crate::families::chirp::{chirp_exponents, ChirpRule};
use rayon::prelude::*;

/// Checker for `phase-array-flat`: decides both readings of the seed's formula exactly.
pub fn phase_array_flat(p: &Params) -> Result<Outcome, ClaimError> {
    let max_n = p.u64("max_n")?;
    let run = |rule: ChirpRule| -> Vec<(u64, PhaseFlatness)> {
        (2..=max_n)
            .into_par_iter()
            .map(|n| (n, phase_flatness(&chirp_exponents(n, rule), 2 * n)))
            .collect()
    };
    let by_n = run(ChirpRule::ByLengthParity);
    let by_k = run(ChirpRule::ByIndexParity);
    let fails = |v: &[(u64, PhaseFlatness)]| {
        v.iter()
            .filter(|(_, f)| *f != PhaseFlatness::Flat)
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
    };
    let (fn_, fk) = (fails(&by_n), fails(&by_k));
    let ev = vec![
        format!("exact test in Z[zeta_2n] (remainder modulo the cyclotomic polynomial) for n = 2..{max_n}"),
        format!("branch chosen by parity of n (Zadoff-Chu): not flat at {fn_:?}"),
        format!("branch chosen by parity of k (literal OCR reading): not flat at {} of {} lengths, first {:?}", fk.len(), max_n - 1, fk.iter().take(8).collect::<Vec<_>>()),
        "flat means |d_hat_j|^2 = n for every j, hence |det circ(d)|^2 = n^n exactly: the bound for entries of modulus <= 1".into(),
    ];
    let outcome = if fk.is_empty() {
        Outcome::new(
            Verdict::Holds,
            format!("the printed formula is flat for every n <= {max_n}"),
        )
    } else if fn_.is_empty() {
        Outcome::new(Verdict::HoldsCorrected, format!("flat for every n <= {max_n} once the branch follows the parity of n"))
            .with_correction(format!(
                "choose exp(2 pi i (k^2 - k)/(2n)) for odd n and exp(2 pi i (k-1)^2/(2n)) for even n; taking the branch by the parity of k fails, e.g. at n = {}",
                fk[0]
            ))
    } else {
        Outcome::new(Verdict::Refuted, "neither reading is flat for every n")
            .with_correction(format!("parity-of-n reading fails at {fn_:?}"))
    };
    Ok(outcome.with_evidence(ev))
}
