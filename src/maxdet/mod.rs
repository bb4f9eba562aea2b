//! Maximal determinants of binary circulants (thesis 3.2.2, 3.3): exhaustive
//! search over Lyndon words, greedy bit-flip search, random rows, and the
//! satellite statistics of the greedy landscape.
//!
//! For a 0/1 row `a` of weight `k` write `P(a) = prod_{j != 0} |a(w^j)|`. Then
//! `|det circ(a)| = k P`, `|det circ(1 - a)| = (n - k) P`, and the {+-1} circulant
//! `1 - 2a` has `|det| = |n - 2k| 2^(n-1) P`. One pass over the aperiodic necklaces
//! of weight `k <= n/2` therefore solves both the {0,1} and the {+-1} problem.

pub mod attainment;
pub mod checkpoint;
pub mod exhaustive;
pub mod gap;
pub mod greedy;
pub mod grey;
pub mod necklace;
pub mod result;
pub mod satellites;
pub mod screen;

pub use exhaustive::{search, Best, SearchOptions, SearchResult};

/// Errors of the search.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SearchError {
    /// `n` is outside the supported range.
    #[error("{0}")]
    BadN(String),
    /// A shard specification is malformed.
    #[error("{0}")]
    BadShard(String),
    /// A checkpoint is unreadable or belongs to another search.
    #[error("{0}")]
    Checkpoint(String),
    /// Shard outputs cannot be merged.
    #[error("{0}")]
    Merge(String),
    /// An output file could not be written.
    #[error("{0}")]
    Io(String),
    /// An exact determinant could not be computed (never counted as zero).
    #[error("{0}")]
    Det(String),
}
