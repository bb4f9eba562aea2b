//! Claim `xor-2d-flat` (seed 3.17.2): the XOR outer product of two flat sequences
//! of lengths `n`, `m` (weights `(n+1)/2`, `(m+1)/2`) is 2D spectrally flat with
//! `|C_00| = (mn+1)` as printed, `|C_0j| = sqrt(m+1)/2`, `|C_i0| = sqrt(n+1)/2` and
//! `|C_ij| = sqrt((m+1)(n+1))/2`. Checked on squared magnitudes, exactly.

use crate::claims::params::Params;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::exact::diffset::spectrum_2d;
use crate::families::xor2d::xor_outer;
use crate::families::Family;
use rayon::prelude::*;

/// Checker for `xor-2d-flat`.
pub fn xor_2d_flat(p: &Params) -> Result<Outcome, ClaimError> {
    let max_len = p.u64("max_len")?;
    let mut seqs: Vec<(u64, Vec<u8>)> = Vec::new();
    for f in [Family::PaleyZero, Family::Singer, Family::TwinPrimeComplement] {
        for n in f.admissible_below(max_len + 1) {
            if !seqs.iter().any(|(m, _)| *m == n) {
                seqs.push((n, f.construct(n).map_err(|e| ClaimError::Check(e.to_string()))?.seq));
            }
        }
    }
    let pairs: Vec<(usize, usize)> = (0..seqs.len())
        .flat_map(|i| (i..seqs.len()).map(move |j| (i, j)))
        .collect();
    let results: Vec<(u64, u64, bool, bool)> = pairs
        .par_iter()
        .map(|&(i, j)| {
            let (n, a) = (&seqs[i].0, &seqs[i].1);
            let (m, b) = (&seqs[j].0, &seqs[j].1);
            let s = spectrum_2d(&xor_outer(a, b), *n as usize, *m as usize);
            // Squared magnitudes times 4, to stay in integers.
            let ac_ok = s.four_level
                && s.ac_ac.map(|v| 4 * v) == Some(((n + 1) * (m + 1)) as i64)
                && s.dc_ac.map(|v| 4 * v) == Some((m + 1) as i64)
                && s.ac_dc.map(|v| 4 * v) == Some((n + 1) as i64);
            let dc_true = s.weight * 2 == n * m - 1;
            (*n, *m, ac_ok, dc_true && s.weight != n * m + 1)
        })
        .collect();
    let lengths: Vec<u64> = seqs.iter().map(|(n, _)| *n).collect();
    let ac_fail: Vec<(u64, u64)> = results.iter().filter(|r| !r.2).map(|r| (r.0, r.1)).collect();
    let dc_as_computed = results.iter().all(|r| r.3);
    let ev = vec![
        format!(
            "all {} pairs of flat sequences with lengths in {lengths:?}",
            results.len()
        ),
        format!(
            "AC-AC, DC-AC and AC-DC squared magnitudes equal (n+1)(m+1)/4, (m+1)/4, (n+1)/4 exactly: {}",
            if ac_fail.is_empty() {
                "every pair".to_string()
            } else {
                format!("fails for {ac_fail:?}")
            }
        ),
        format!("DC term |C_00| = weight = (nm - 1)/2 for every pair: {dc_as_computed}"),
    ];
    let outcome = if !ac_fail.is_empty() {
        Outcome::new(Verdict::Refuted, "a stated AC magnitude is wrong").with_correction(format!("pairs {ac_fail:?}"))
    } else if dc_as_computed {
        Outcome::new(
            Verdict::HoldsCorrected,
            "AC magnitudes exact as stated; the DC magnitude is (mn - 1)/2",
        )
        .with_correction(
            "the DC-DC term is |C_00| = (mn - 1)/2 (the number of ones), not (mn + 1) as printed".to_string(),
        )
    } else {
        Outcome::new(Verdict::Holds, "every stated magnitude exact")
    };
    Ok(outcome.with_evidence(ev))
}
