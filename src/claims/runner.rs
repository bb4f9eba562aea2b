//! Running the catalog: every selected claim's checker on the chosen tier,
//! in parallel across claims (rayon), with an optional progress callback.

use super::params::Params;
use super::{registry, Claim, ClaimError, Outcome, Verdict};
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;

/// The result of one claim.
#[derive(Debug, Clone, Serialize)]
pub struct ClaimResult {
    /// Claim id.
    pub id: String,
    /// Seed section.
    pub section: String,
    /// Title.
    pub title: String,
    /// How it is checked.
    pub kind: super::Kind,
    /// What the checker found.
    pub outcome: Outcome,
    /// The expected verdict, if the claim file records one.
    pub expected: Option<Verdict>,
    /// Whether the computed verdict differs from the expected one.
    pub regression: bool,
    /// Wall time of the checker, seconds.
    pub seconds: f64,
}

/// Run the checkers of `claims` on `tier`. `progress` is called once per finished claim.
pub fn run_claims(
    claims: &[Claim],
    tier: &str,
    progress: &(dyn Fn(&ClaimResult) + Sync),
) -> Result<Vec<ClaimResult>, ClaimError> {
    for c in claims {
        if !c.tiers.contains_key(tier) {
            return Err(ClaimError::UnknownTier {
                claim: c.id.clone(),
                tier: tier.into(),
            });
        }
    }
    let mut results: Vec<ClaimResult> = claims
        .par_iter()
        .map(|c| {
            let start = Instant::now();
            let outcome = match registry::lookup(&c.checker) {
                Some(f) => f(&Params(&c.tiers[tier]))
                    .unwrap_or_else(|e| Outcome::new(Verdict::Open, format!("the checker could not run: {e}"))),
                None => Outcome::new(
                    Verdict::Open,
                    format!("no checker is registered under {:?} yet", c.checker),
                ),
            };
            let r = ClaimResult {
                id: c.id.clone(),
                section: c.section.clone(),
                title: c.title.clone(),
                kind: c.kind,
                regression: c.expected.is_some_and(|e| e != outcome.verdict),
                expected: c.expected,
                outcome,
                seconds: start.elapsed().as_secs_f64(),
            };
            progress(&r);
            r
        })
        .collect();
    results.sort_by(|a, b| a.id.cmp(&b.id));
    Ok(results)
}
