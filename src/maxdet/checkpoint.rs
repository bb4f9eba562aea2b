//! Checkpoints of a long exhaustive search, written atomically, and the
//! fingerprint that ties a checkpoint or shard output to one search.

use super::exhaustive::{Best, SearchResult};
use super::SearchError;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Format tag of checkpoints and shard outputs.
pub const FORMAT: &str = "umbra-maxdet/1";

/// The saved state of a (sharded) search.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Checkpoint {
    /// Always [`FORMAT`].
    pub format: String,
    /// Fingerprint of the search (n, depth, seed, weight classes, chunk count).
    pub fingerprint: String,
    /// Order.
    pub n: usize,
    /// This shard, `(K, N)` with `1 <= K <= N`.
    pub shard: (usize, usize),
    /// Indices of finished chunks (global numbering).
    pub done: Vec<usize>,
    /// Partial result over the finished chunks.
    pub partial: SearchResult,
}

/// FNV-1a hash of a string, hex.
pub fn fingerprint(s: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in s.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// Load a checkpoint, if the file exists, and check that it belongs to this search.
pub fn load(path: &Path, fp: &str, n: usize, shard: (usize, usize)) -> Result<Option<Checkpoint>, SearchError> {
    if !path.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(path)
        .map_err(|e| SearchError::Checkpoint(format!("cannot read {}: {e}", path.display())))?;
    let c: Checkpoint = serde_json::from_str(&text)
        .map_err(|e| SearchError::Checkpoint(format!("{} is not an umbra maxdet checkpoint: {e}", path.display())))?;
    if c.format != FORMAT || c.fingerprint != fp || c.n != n || c.shard != shard {
        return Err(SearchError::Checkpoint(format!(
            "{} belongs to another search (n = {}, shard {}/{}, fingerprint {}); this one is n = {n}, shard {}/{}, fingerprint {fp}. Delete it or choose another --checkpoint path",
            path.display(),
            c.n,
            c.shard.0,
            c.shard.1,
            c.fingerprint,
            shard.0,
            shard.1
        )));
    }
    Ok(Some(c))
}

/// Save atomically.
pub fn save(path: &Path, c: &Checkpoint) -> Result<(), SearchError> {
    let text = serde_json::to_string(c).map_err(|e| SearchError::Io(e.to_string()))?;
    crate::io::atomic_write(path, text.as_bytes())
        .map_err(|e| SearchError::Io(format!("cannot write {}: {e}", path.display())))
}

/// Merge shard outputs of one search: they must share a fingerprint, cover every
/// shard `1..=N` exactly once and each be complete.
pub fn merge(parts: &[SearchResult]) -> Result<SearchResult, SearchError> {
    let first = parts
        .first()
        .ok_or_else(|| SearchError::Merge("no shard outputs given".into()))?;
    let total = first.shard.1;
    let mut seen = vec![false; total + 1];
    for p in parts {
        if p.fingerprint != first.fingerprint || p.n != first.n || p.shard.1 != total {
            return Err(SearchError::Merge(format!(
                "shard {}/{} (n = {}, fingerprint {}) is from a different search than shard {}/{} (n = {}, fingerprint {})",
                p.shard.0, p.shard.1, p.n, p.fingerprint, first.shard.0, first.shard.1, first.n, first.fingerprint
            )));
        }
        if !p.complete {
            return Err(SearchError::Merge(format!(
                "shard {}/{} is incomplete ({} of {} chunks)",
                p.shard.0, total, p.chunks_done, p.chunks
            )));
        }
        if seen[p.shard.0] {
            return Err(SearchError::Merge(format!(
                "shard {}/{} appears twice",
                p.shard.0, total
            )));
        }
        seen[p.shard.0] = true;
    }
    let missing: Vec<usize> = (1..=total).filter(|&k| !seen[k]).collect();
    if !missing.is_empty() {
        return Err(SearchError::Merge(format!("missing shards {missing:?} of {total}")));
    }
    let mut out = first.clone();
    out.shard = (1, 1);
    out.best01 = None;
    out.best_pm = None;
    out.words = 0;
    out.exact_checks = 0;
    out.chunks = 0;
    out.chunks_done = 0;
    out.seconds = 0.0;
    for p in parts {
        out.best01 = Best::combine(out.best01.take(), p.best01.clone());
        out.best_pm = Best::combine(out.best_pm.take(), p.best_pm.clone());
        out.words += p.words;
        out.exact_checks += p.exact_checks;
        out.chunks += p.chunks;
        out.chunks_done += p.chunks_done;
        out.seconds += p.seconds;
    }
    Ok(out)
}
