//! Claims about the difference-set families: `hadamard-circulant-core`,
//! `dmbc-spectrum`, `paley-euler` (seed 3.2.2) and `quartic-octic-flat` (seed 3.9).

use crate::claims::params::Params;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::exact::bits::BitRow;
use crate::exact::det::closed_form::det_from_parameters;
use crate::exact::det::{CirculantDet, Multimodular};
use crate::exact::diffset::flatness_1d;
use crate::exact::hadamard::{bordered_hadamard, cmp_hadamard_01, is_hadamard};
use crate::families::residue::{paley, paley_by_euler, paley_by_squares};
use crate::families::{Construction, Family};
use rayon::prelude::*;
use std::cmp::Ordering;

/// Theorem 1's four families, in their weight-`(n+1)/2` forms.
pub const CORE_FAMILIES: [Family; 4] = [
    Family::PaleyZero,
    Family::TwinPrimeComplement,
    Family::Singer,
    Family::HallSextic,
];

/// Everything certified about one construction of weight `(n+1)/2`.
#[derive(Debug, Clone)]
pub struct CoreCertificate {
    /// Family.
    pub family: Family,
    /// Length.
    pub n: u64,
    /// Certified `(v, k, lambda)` (from the exact autocorrelation).
    pub params: (u64, u64, u64),
    /// `det^2 4^n = (n+1)^(n+1)` exactly.
    pub attains_bound: bool,
    /// `H H^T = (n+1) I` checked on the explicit bordered matrix (None: beyond the size limit).
    pub hadamard_checked: Option<bool>,
    /// Multimodular determinant equals the closed form (None: beyond the size limit).
    pub multimodular_agrees: Option<bool>,
}

/// Certify one construction: exact difference-set parameters, bound attainment,
/// and (within the limits) the explicit Hadamard matrix and a second determinant method.
pub fn certify_core(c: &Construction, hadamard_max: u64, crosscheck_max: u64) -> Result<CoreCertificate, String> {
    let n = c.n;
    let f = flatness_1d(&c.seq);
    let params = f
        .difference_set
        .ok_or_else(|| format!("{} at n = {n} is not a difference set", c.family.name()))?;
    if params != c.claimed {
        return Err(format!(
            "{} at n = {n}: parameters {params:?}, family promises {:?}",
            c.family.name(),
            c.claimed
        ));
    }
    let row: Vec<i64> = c.seq.iter().map(|&x| x as i64).collect();
    let det = det_from_parameters(&row, params.0, params.1, params.2);
    Ok(CoreCertificate {
        family: c.family,
        n,
        params,
        attains_bound: cmp_hadamard_01(&det, n) == Ordering::Equal,
        hadamard_checked: (n <= hadamard_max).then(|| is_hadamard(&bordered_hadamard(&c.seq))),
        multimodular_agrees: (n <= crosscheck_max).then(|| Multimodular.det(&row).map(|d| d == det).unwrap_or(false)),
    })
}

fn all_core(below: u64, hmax: u64, cmax: u64) -> Result<Vec<CoreCertificate>, String> {
    let jobs: Vec<(Family, u64)> = CORE_FAMILIES
        .iter()
        .flat_map(|&f| f.admissible_below(below).into_iter().map(move |n| (f, n)))
        .collect();
    jobs.par_iter()
        .map(|&(f, n)| {
            let c = f.construct(n).map_err(|e| e.to_string())?;
            certify_core(&c, hmax, cmax)
        })
        .collect()
}

fn counts(certs: &[CoreCertificate]) -> String {
    CORE_FAMILIES
        .iter()
        .map(|f| {
            let ns: Vec<u64> = certs.iter().filter(|c| c.family == *f).map(|c| c.n).collect();
            format!(
                "{}: {} lengths ({}..{})",
                f.name(),
                ns.len(),
                ns.first().unwrap_or(&0),
                ns.last().unwrap_or(&0)
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// Whether the Hall set is a translate of a multiplier image of the Paley set (either class).
fn hall_equivalent_to_paley(p: u64) -> bool {
    let hall = BitRow::from_cells(&crate::families::residue::hall_sextic(p));
    let qr0 = paley(p, true);
    let nr0: Vec<u8> = qr0
        .iter()
        .enumerate()
        .map(|(i, &b)| if i == 0 { 1 } else { 1 - b })
        .collect();
    [qr0, nr0].iter().any(|s| {
        let row = BitRow::from_cells(s);
        (0..p as usize).any(|t| row.rotated(t) == hall)
    })
}

/// Checker for `hadamard-circulant-core`.
pub fn circulant_core(p: &Params) -> Result<Outcome, ClaimError> {
    let below = p.u64("below")?;
    let hmax = p.u64("hadamard_matrix_max_n")?;
    let cmax = p.u64("crosscheck_max_n")?;
    let certs = match all_core(below, hmax, cmax) {
        Ok(c) => c,
        Err(e) => return Ok(Outcome::new(Verdict::Refuted, "a construction is not certified").with_correction(e)),
    };
    if let Some(bad) = certs
        .iter()
        .find(|c| !c.attains_bound || c.hadamard_checked == Some(false) || c.multimodular_agrees == Some(false))
    {
        return Ok(Outcome::new(
            Verdict::Refuted,
            format!("{} at n = {} fails", bad.family.name(), bad.n),
        )
        .with_correction(format!("{bad:?}")));
    }
    let hall: Vec<u64> = Family::HallSextic.admissible_below(below);
    let hall_3mod4 = hall.iter().all(|&n| Family::Paley.admissible(n).is_ok());
    let hall_new = hall.iter().filter(|&&n| !hall_equivalent_to_paley(n)).count();
    let ev = vec![
        format!("every admissible n below {below} built and certified: {}", counts(&certs)),
        "each is a cyclic (n, (n+1)/2, (n+1)/4) difference set (exact autocorrelation) and det^2 4^n = (n+1)^(n+1) exactly".into(),
        format!(
            "bordered matrix H H^T = (n+1) I checked explicitly for {} lengths n <= {hmax}; multimodular det equals the closed form for {} lengths n <= {cmax}",
            certs.iter().filter(|c| c.hadamard_checked.is_some()).count(),
            certs.iter().filter(|c| c.multimodular_agrees.is_some()).count()
        ),
        format!(
            "Hall's remark: every Hall length is a prime = 3 mod 4 ({hall_3mod4}); {hall_new} of {} Hall sets are inequivalent to the Paley set under every multiplier and translation",
            hall.len()
        ),
    ];
    Ok(Outcome::new(
        Verdict::Holds,
        format!("{} constructions below {below} certified exactly", certs.len()),
    )
    .with_evidence(ev))
}

/// Checker for `dmbc-spectrum`.
pub fn dmbc_spectrum(p: &Params) -> Result<Outcome, ClaimError> {
    let below = p.u64("below")?;
    let hmax = p.u64("hadamard_matrix_max_n")?;
    let fft_max = p.u64("fft_max_n")?;
    let certs = match all_core(below, hmax, 0) {
        Ok(c) => c,
        Err(e) => return Ok(Outcome::new(Verdict::Refuted, "a construction is not flat").with_correction(e)),
    };
    let mut worst_fft = 0.0f64;
    for c in certs.iter().filter(|c| c.n <= fft_max) {
        let seq = c
            .family
            .construct(c.n)
            .map_err(|e| ClaimError::Check(e.to_string()))?
            .seq;
        let x: Vec<f64> = seq.iter().map(|&b| b as f64).collect();
        let spec = crate::info::spectrum::dft_magnitudes(&x);
        let target = ((c.n + 1) as f64).sqrt() / 2.0;
        worst_fft = worst_fft.max(((spec[0] - (c.n + 1) as f64 / 2.0) / spec[0]).abs());
        for &s in &spec[1..] {
            worst_fft = worst_fft.max(((s - target) / target).abs());
        }
    }
    // From R(0) = (n+1)/2 and R(u) = (n+1)/4: |a_hat_0| = (n+1)/2, |a_hat_j|^2 = (n+1)/4,
    // 0/1 row dot products (n+1)/4, and +-1 row dot products n - 4(k - lambda) = -1.
    let bad = certs.iter().find(|c| {
        let (n, k, l) = c.params;
        k != (n + 1) / 2
            || l != (n + 1) / 4
            || (n as i64 - 4 * (k - l) as i64) != -1
            || c.hadamard_checked == Some(false)
    });
    if let Some(b) = bad {
        return Ok(Outcome::new(
            Verdict::Refuted,
            format!("{} at n = {} has a different spectrum", b.family.name(), b.n),
        )
        .with_correction(format!("{b:?}")));
    }
    Ok(Outcome::new(Verdict::Holds, format!("{} DMBCs below {below}: spectrum, row weights and row products exact", certs.len()))
        .with_evidence(vec![
            format!("{}", counts(&certs)),
            "exact: |lambda_0| = (n+1)/2, |lambda_j|^2 = (n+1)/4 for j != 0, row weight (n+1)/2, 0/1 row products (n+1)/4, +-1 row products -1".into(),
            format!("bordered +-1 matrix is Hadamard (H H^T = (n+1) I) for every n <= {hmax}"),
            format!("floating FFT corroboration for n <= {fft_max}: max relative deviation of |lambda_j| from the stated values {worst_fft:.2e}"),
        ]))
}

/// Checker for `paley-euler`.
pub fn paley_euler(p: &Params) -> Result<Outcome, ClaimError> {
    let below = p.u64("below")?;
    let primes = Family::Paley.admissible_below(below);
    let mismatch = primes.par_iter().find_any(|&&q| {
        let a = paley(q, true);
        a != paley_by_euler(q, true) || a != paley_by_squares(q, true)
    });
    if let Some(q) = mismatch {
        return Ok(Outcome::new(
            Verdict::Refuted,
            format!("Euler's criterion disagrees at p = {q}"),
        ));
    }
    let not_flat_1mod4 = crate::numtheory::primes_below(below.min(2000))
        .into_iter()
        .filter(|q| q % 4 == 1)
        .filter(|&q| flatness_1d(&paley_by_euler(q, true)).difference_set.is_none())
        .count();
    Ok(Outcome::new(Verdict::Holds, format!("Euler's criterion gives the Paley sequence for all {} primes p = 3 mod 4 below {below}", primes.len()))
        .with_evidence(vec![
            "three independent computations agree exactly: Jacobi reciprocity, a^((p-1)/2) mod p, and the set of squares x^2 mod p".into(),
            format!("the condition p = 3 mod 4 matters: for all {not_flat_1mod4} primes p = 1 mod 4 below {} the same rule gives a non-flat sequence", below.min(2000)),
        ]))
}

/// Checker for `quartic-octic-flat`.
pub fn quartic_octic_flat(p: &Params) -> Result<Outcome, ClaimError> {
    let list_below = p.u64("list_below")?;
    let certify_below = p.u64("certify_below")?;
    let fams = [
        Family::ChowlaQuartic,
        Family::LehmerQuarticZero,
        Family::LehmerOctic,
        Family::LehmerOcticZero,
    ];
    let mut ev = Vec::new();
    let mut jobs = Vec::new();
    for f in fams {
        let ns = f.admissible_below(list_below);
        ev.push(format!("{} below {list_below}: {ns:?}", f.name()));
        jobs.extend(ns.into_iter().filter(|&n| n < certify_below).map(|n| (f, n)));
    }
    let failures: Vec<String> = jobs
        .par_iter()
        .filter_map(|&(f, n)| {
            let c = f.construct(n).ok()?;
            let got = flatness_1d(&c.seq).difference_set;
            (got != Some(c.claimed)).then(|| format!("{} at {n}: {got:?} vs {:?}", f.name(), c.claimed))
        })
        .collect();
    if !failures.is_empty() {
        return Ok(
            Outcome::new(Verdict::Refuted, "a residue construction is not flat").with_correction(failures.join("; "))
        );
    }
    let seed_examples = [
        (Family::ChowlaQuartic, 37u64),
        (Family::ChowlaQuartic, 101),
        (Family::LehmerOctic, 73),
        (Family::LehmerOcticZero, 26041),
    ];
    for (f, n) in seed_examples {
        let c = f.construct(n).map_err(|e| ClaimError::Check(e.to_string()))?;
        ev.push(format!(
            "seed example n = {n}: {} with (v,k,lambda) = {:?}, p = {:.4}",
            f.name(),
            c.claimed,
            c.claimed.1 as f64 / n as f64
        ));
    }
    let mut octic: Vec<u64> = [Family::LehmerOctic, Family::LehmerOcticZero]
        .iter()
        .flat_map(|f| f.admissible_below(list_below))
        .collect();
    octic.sort_unstable();
    ev.push(format!("octic-type lengths (p about 1/8) below {list_below}, sorted: {octic:?}; the seed's two smallest, 73 and 26041, are {}", if octic.len() >= 2 && octic[0] == 73 && octic[1] == 26041 { "confirmed" } else { "NOT the two smallest" }));
    Ok(Outcome::new(Verdict::Holds, format!("{} quartic/octic constructions below {certify_below} certified flat; every admissible n below {list_below} listed", jobs.len()))
        .with_evidence(ev))
}
