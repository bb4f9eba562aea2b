//! Claim `hadamard-attained-iff` (seed 3.2.2): for `n < 52` a {0,1} circulant of
//! order `n` attains (3.8) iff `n <= 4` or `n` is in families (1)-(3).
//!
//! What is decided here, exactly, for each `n`:
//! 1. `det` is an integer, so attainment needs `(n+1)^(n+1) / 4^n` to be a perfect
//!    square; that holds only for `n = 1` and `n = 3 mod 4`.
//! 2. For a circulant of weight `k`, AM-GM with Parseval gives
//!    `det^2 <= k^2 (k(n-k)/(n-1))^(n-1)`, maximised over real `k` at `k = (n+1)/2`
//!    where it equals the bound; equality needs a flat spectrum. So for `n > 1`,
//!    attainment is equivalent to a cyclic `(n, (n+1)/2, (n+1)/4)` difference set.
//! 3. Existence is then settled by a certified construction, or refuted by coset
//!    projection, exhaustive subsets, or CRT lifting (`exact::dsearch`).

use crate::claims::params::Params;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::exact::det::closed_form::det_from_parameters;
use crate::exact::diffset::flatness_1d;
use crate::exact::dsearch::{exhaustive_subsets, lift_search, projections};
use crate::exact::hadamard::{bound_01_is_integer_square, cmp_hadamard_01};
use crate::families::Family;
use std::cmp::Ordering;

/// The exact decision for one `n`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Decision {
    /// Attained, with the witness.
    Attained(String),
    /// Not attainable, with the reason.
    NotAttained(String),
    /// The search limits were too small.
    Undecided(String),
}

fn binom(n: u64, k: u64) -> u128 {
    (0..k).fold(1u128, |acc, i| acc * (n - i) as u128 / (i + 1) as u128)
}

/// Decide whether some 0/1 circulant of order `n` attains (3.8).
pub fn decide(n: u64, subset_limit: u128) -> Decision {
    if n == 1 {
        return Decision::Attained("circ(1): det 1 = bound 1".into());
    }
    if !bound_01_is_integer_square(n) {
        return Decision::NotAttained("(n+1)^(n+1)/4^n is not a perfect square, but det^2 is".into());
    }
    let (k, lambda) = ((n + 1) / 2, (n + 1) / 4);
    for f in [Family::PaleyZero, Family::TwinPrimeComplement, Family::Singer] {
        if let Ok(c) = f.construct(n) {
            let row: Vec<i64> = c.seq.iter().map(|&x| x as i64).collect();
            if flatness_1d(&c.seq).difference_set == Some((n, k, lambda))
                && cmp_hadamard_01(&det_from_parameters(&row, n, k, lambda), n) == Ordering::Equal
            {
                return Decision::Attained(format!("{} construction, certified", f.name()));
            }
        }
    }
    for m in (2..n).filter(|m| n % m == 0) {
        if projections(n, k, lambda, m).is_empty() {
            return Decision::NotAttained(format!(
                "no count vector on the {m} cosets of {m}Z has the autocorrelation a ({n}, {k}, {lambda}) set forces"
            ));
        }
    }
    if n <= 63 && binom(n - 1, k - 1) <= subset_limit {
        return match exhaustive_subsets(n as u32, k as u32, lambda as u32) {
            Some(d) => Decision::Attained(format!("found by exhaustive search: {d:?}")),
            None => Decision::NotAttained(format!(
                "exhaustive search over all C({}, {}) sets containing 0",
                n - 1,
                k - 1
            )),
        };
    }
    let coprime_split = (2..=3u64).find(|r| n % r == 0 && num_integer::gcd(*r, n / r) == 1);
    if let (true, Some(r)) = (n <= 63, coprime_split) {
        let (found, tried) = lift_search(n as u32, k as u32, lambda as u32, r as u32, (n / r) as u32);
        return match found {
            Some(d) => Decision::Attained(format!("found by CRT lifting: {d:?}")),
            None => Decision::NotAttained(format!(
                "CRT lifting over Z_{r} x Z_{}: {tried} projections, none lifts",
                n / r
            )),
        };
    }
    Decision::Undecided(format!("C({}, {}) subsets exceed the search limit", n - 1, k - 1))
}

/// Whether `n` is in Theorem 1's families (1)-(3).
fn in_families_1_to_3(n: u64) -> bool {
    [Family::PaleyZero, Family::TwinPrimeComplement, Family::Singer]
        .iter()
        .any(|f| f.admissible(n).is_ok())
}

/// Checker for `hadamard-attained-iff`.
pub fn attained_iff(p: &Params) -> Result<Outcome, ClaimError> {
    let below = p.u64("below")?;
    let subset_limit = p.u64("subset_limit")? as u128;
    let mut ev = Vec::new();
    let (mut attained, mut undecided, mut seed_wrong, mut other_wrong) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for n in 1..below {
        let d = decide(n, subset_limit);
        let seed_says = n <= 4 || in_families_1_to_3(n);
        let truth = match &d {
            Decision::Attained(_) => Some(true),
            Decision::NotAttained(_) => Some(false),
            Decision::Undecided(_) => None,
        };
        if n % 4 == 3 || n == 1 || truth != Some(seed_says) {
            ev.push(format!("n = {n}: {d:?}"));
        }
        match truth {
            Some(true) => attained.push(n),
            None => undecided.push(n),
            Some(t) if t != seed_says && n <= 4 => seed_wrong.push(n),
            Some(t) if t != seed_says => other_wrong.push(n),
            _ => {}
        }
        if truth == Some(true) && !seed_says {
            other_wrong.push(n);
        }
    }
    ev.insert(0, format!("n < {below} attaining (3.8): {attained:?}"));
    let summary = format!("attained exactly for n in {attained:?} (n < {below})");
    let outcome = if !other_wrong.is_empty() {
        Outcome::new(Verdict::Refuted, summary).with_correction(format!("the statement fails at n = {other_wrong:?}"))
    } else if !undecided.is_empty() {
        Outcome::new(
            Verdict::Open,
            format!("undecided at n = {undecided:?} within the search limits"),
        )
    } else if !seed_wrong.is_empty() {
        Outcome::new(Verdict::HoldsCorrected, summary).with_correction(format!(
            "\"n <= 4\" must read \"n = 1\" (n = 3 is already in family (1)): n = {seed_wrong:?} cannot attain (3.8) because (n+1)^(n+1)/4^n is not a square integer"
        ))
    } else {
        Outcome::new(Verdict::Holds, summary)
    };
    Ok(outcome.with_evidence(ev))
}
