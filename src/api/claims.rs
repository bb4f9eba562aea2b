//! The claims catalogue as the front ends run it (`umbra verify`, `umbra.verify`): one
//! selection rule and one order of checks, so the two cannot drift apart.

use super::ApiError;
use crate::claims::catalog::Claim;
use crate::claims::runner::{self, ClaimResult, Progress};
use crate::claims::ClaimError;

/// Keep the claims named in `only` (all of them when `only` is empty; an id not in the
/// catalogue is refused, naming it), validate every selected claim file for `tier` before
/// anything runs, then run them.
pub fn verify(
    mut claims: Vec<Claim>,
    only: &[String],
    tier: &str,
    progress: Progress,
) -> Result<Vec<ClaimResult>, ApiError> {
    select(&mut claims, only)?;
    runner::validate(&claims, tier)?;
    Ok(runner::run_claims(&claims, tier, progress)?)
}

/// Keep the claims named in `only` (all when empty), refusing an unknown id.
pub fn select(claims: &mut Vec<Claim>, only: &[String]) -> Result<(), ApiError> {
    if only.is_empty() {
        return Ok(());
    }
    if let Some(bad) = only.iter().find(|id| !claims.iter().any(|c| &c.id == *id)) {
        return Err(ApiError::from(ClaimError::UnknownClaim(bad.clone())).at("only"));
    }
    claims.retain(|c| only.contains(&c.id));
    Ok(())
}
