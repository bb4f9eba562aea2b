//! How near every resolution is an admissible length of a family (thesis 3.2.2: "no matter
//! what level of resolution you need, there will be a reasonably suitable mask at a nearby
//! resolution level, thanks to the first construction").
//!
//! For each `n` in a range, `d(n) = min_m |n - m|` over the family's admissible lengths `m`;
//! the range's worst relative distance is `max_n d(n) / n`. Between consecutive admissible
//! lengths `a < b` the worst `n` is the midpoint, `d = floor((b - a) / 2)`, so one pass over the
//! admissible lengths gives every range exactly (integers; the ratio is one correctly rounded
//! division).

use super::Family;
use serde::Serialize;

/// The worst coverage of one range `[from, to)`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoverageRow {
    /// First `n` of the range.
    pub from: u64,
    /// One past the last.
    pub to: u64,
    /// Admissible lengths in the range.
    pub admissible: usize,
    /// The `n` farthest (relatively) from an admissible length.
    pub worst_n: u64,
    /// Its nearest admissible length.
    pub nearest: u64,
    /// `|worst_n - nearest| / worst_n`.
    pub relative: f64,
    /// The widest gap between consecutive admissible lengths that meets the range.
    pub widest_gap: (u64, u64),
}

/// The distance from `n` to the nearest of the sorted lengths `lens` and that length (the lower
/// one on a tie; `(n, 0)` when there are none), with the neighbours below and above.
fn nearest(lens: &[u64], n: u64) -> (u64, u64, Option<u64>, Option<u64>) {
    let i = lens.partition_point(|&m| m < n);
    let below = i.checked_sub(1).map(|k| lens[k]);
    let above = lens.get(i).copied();
    let (d, m) = match (below, above) {
        (Some(a), Some(b)) if n - a <= b - n => (n - a, a),
        (_, Some(b)) => (b - n, b),
        (Some(a), None) => (n - a, a),
        (None, None) => (n, 0),
    };
    (d, m, below, above)
}

/// The coverage of each range by `family`'s admissible lengths (ranges within `[1, 10^8)`).
pub fn coverage(family: Family, ranges: &[(u64, u64)]) -> Vec<CoverageRow> {
    let top = ranges.iter().map(|r| r.1).max().unwrap_or(1);
    // One admissible length past the top, so the last gap is closed.
    let mut lens = family.admissible_below(top.saturating_mul(2).max(16));
    lens.dedup();
    ranges
        .iter()
        .map(|&(from, to)| {
            let mut worst: Option<(u64, u64, u64)> = None;
            let mut widest = (0, 0);
            for n in from.max(1)..to {
                let (d, m, below, above) = nearest(&lens, n);
                // d / n > wd / wn, in integers.
                if worst.is_none_or(|(wn, wd, _)| (d as u128) * (wn as u128) > (wd as u128) * (n as u128)) {
                    worst = Some((n, d, m));
                }
                if let (Some(a), Some(b)) = (below, above) {
                    if b - a > widest.1 - widest.0 {
                        widest = (a, b);
                    }
                }
            }
            let (worst_n, d, nearest) = worst.unwrap_or((from, 0, from));
            CoverageRow {
                from,
                to,
                admissible: lens.iter().filter(|&&m| m >= from && m < to).count(),
                worst_n,
                nearest,
                relative: d as f64 / worst_n.max(1) as f64,
                widest_gap: widest,
            }
        })
        .collect()
}

/// The smallest `N` such that every `n` in `[N, top)` is within `tolerance` (relative) of one of
/// `family`'s admissible lengths, and the last `n` below it that is not (`None` when every `n`
/// from 1 is within).
pub fn within_from(family: Family, tolerance: f64, top: u64) -> (u64, Option<u64>) {
    let lens = family.admissible_below(top.saturating_mul(2).max(16));
    let mut last_far = None;
    for n in 1..top {
        let d = nearest(&lens, n).0;
        if d as f64 > tolerance * n as f64 {
            last_far = Some(n);
        }
    }
    (last_far.map_or(1, |n| n + 1), last_far)
}

#[cfg(test)]
mod tests {
    use super::*;

    // Paley lengths (primes = 3 mod 4) below 40: 3, 7, 11, 19, 23, 31, 43 next. In [12, 24) the
    // worst n is 15 (4 from 11 and from 19): 4/15; the widest gap meeting it is 11..19.
    #[test]
    fn a_small_range_by_hand() {
        let r = &coverage(Family::Paley, &[(12, 24)])[0];
        assert_eq!(
            (r.worst_n, r.relative, r.widest_gap, r.admissible),
            (15, 4.0 / 15.0, (11, 19), 2)
        );
        assert!([11, 19].contains(&r.nearest));
        // An admissible length is at distance 0.
        let exact = &coverage(Family::Paley, &[(7, 8)])[0];
        assert_eq!((exact.relative, exact.nearest), (0.0, 7));
        // Within 30% from n = 16 below 40 (15 is 4/15 = 26.7% away, 5 is 2/5 = 40%): by hand,
        // 1 (2 from 3), 2 (1 from 3) and 5 (2 from 3 and 7) are farther than 30%.
        assert_eq!(within_from(Family::Paley, 0.3, 40), (6, Some(5)));
    }
}
