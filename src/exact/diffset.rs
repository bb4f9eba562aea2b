//! Difference sets and exact spectral flatness (thesis 3.2.2, 3.9, 3.17.2).
//!
//! A 0/1 row `a` of length `v` and weight `k` is the indicator of a cyclic
//! `(v, k, lambda)` difference set iff its periodic autocorrelation is two-level:
//! `R(0) = k` and `R(u) = lambda` for every `u != 0`. Since `|a_hat_j|^2` is the DFT
//! of `R`, this holds iff `|a_hat_j|^2 = k - lambda` for every `j != 0`: the
//! spectrum is flat, decided here in integers.

use super::correlation::{cross_correlation, periodic_autocorrelation};
use serde::Serialize;
use std::collections::BTreeMap;

/// Exact flatness report of a 1D 0/1 row.
#[derive(Debug, Clone, Serialize, PartialEq, Eq)]
pub struct Flatness1D {
    /// Length `v`.
    pub n: u64,
    /// Weight `k` (number of ones); `|a_hat_0|^2 = k^2`.
    pub weight: u64,
    /// `Some((v, k, lambda))` when the ones form a cyclic difference set.
    pub difference_set: Option<(u64, u64, u64)>,
    /// `Some(k - lambda)`: the exact common value of `|a_hat_j|^2`, `j != 0`.
    pub flat_level: Option<u64>,
    /// Off-peak autocorrelation values `R(u)`, `u != 0`, with their counts.
    pub sidelobe_values: BTreeMap<u64, u64>,
    /// Up to 10 shifts `u` whose `R(u)` differs from the most common off-peak value.
    pub offending_shifts: Vec<(u64, u64)>,
    /// A degenerate row, named: all closed (no light), all open (every AC frequency is zero, the
    /// circulant is singular), one open cell (a pinhole: trivially flat) or one closed cell.
    /// All-closed and all-open rows are never reported as difference sets.
    pub degenerate: Option<&'static str>,
}

/// Decide exactly whether a 0/1 row is a cyclic difference set (equivalently,
/// spectrally flat), and with which parameters. Cost `O(n^2 / 64)`.
pub fn flatness_1d(a: &[u8]) -> Flatness1D {
    let r = periodic_autocorrelation(a);
    let n = a.len() as u64;
    let weight = r.first().copied().unwrap_or(0);
    let sidelobes = histogram(r.iter().skip(1).copied());
    let (difference_set, flat_level) = match sidelobes.len() {
        0 => (Some((n, weight, weight)), Some(0)),
        1 => {
            let lambda = *sidelobes.keys().next().unwrap();
            (Some((n, weight, lambda)), Some(weight - lambda))
        }
        _ => (None, None),
    };
    let offending_shifts = offenders(&r[1.min(r.len())..], &sidelobes, 1);
    let degenerate = match weight {
        0 => Some("all cells closed: no light reaches the sensor"),
        w if w == n => Some("all cells open: every AC frequency is zero and the circulant is singular"),
        1 => Some("a single open cell: a pinhole, trivially flat (|a_hat_j|^2 = 1)"),
        w if w + 1 == n => Some("a single closed cell: trivially flat (|a_hat_j|^2 = 1), almost no modulation"),
        _ => None,
    };
    let (difference_set, flat_level) = if weight == 0 || weight == n {
        (None, None)
    } else {
        (difference_set, flat_level)
    };
    Flatness1D {
        n,
        weight,
        difference_set,
        flat_level,
        sidelobe_values: sidelobes,
        offending_shifts,
        degenerate,
    }
}

/// Whether the row is a `(v, k, lambda)` difference set with exactly these parameters.
pub fn is_difference_set_with(a: &[u8], params: (u64, u64, u64)) -> bool {
    flatness_1d(a).difference_set == Some(params)
}

fn histogram(values: impl Iterator<Item = u64>) -> BTreeMap<u64, u64> {
    let mut h = BTreeMap::new();
    for v in values {
        *h.entry(v).or_insert(0) += 1;
    }
    h
}

fn modal(h: &BTreeMap<u64, u64>) -> Option<u64> {
    h.iter().max_by_key(|(_, &c)| c).map(|(&v, _)| v)
}

fn offenders(vals: &[u64], h: &BTreeMap<u64, u64>, index_offset: u64) -> Vec<(u64, u64)> {
    match modal(h) {
        Some(m) if h.len() > 1 => vals
            .iter()
            .enumerate()
            .filter(|(_, &v)| v != m)
            .take(10)
            .map(|(i, &v)| (i as u64 + index_offset, v))
            .collect(),
        _ => Vec::new(),
    }
}

/// Exact spectral structure of a 2D 0/1 array of shape `rows x cols`.
///
/// If the periodic autocorrelation depends only on whether each shift
/// component is zero, `R(u, v) = A + B [u=0] + C [v=0] + D [u=0][v=0]`, then
/// `|C_hat(i, j)|^2 = A rc [i=0][j=0] + B c [j=0] + C r [i=0] + D` exactly: four
/// levels (DC-DC, DC-AC, AC-DC, AC-AC). This is the structure of the XOR
/// outer product of two flat sequences (thesis 3.17.2).
#[derive(Debug, Clone, Serialize, PartialEq, Eq)]
pub struct Spectrum2D {
    /// Rows `r` and columns `c`.
    pub shape: (u64, u64),
    /// Number of ones.
    pub weight: u64,
    /// `|C_hat(0,0)|^2 = weight^2`.
    pub dc_dc: u64,
    /// `|C_hat(0, j)|^2`, `j != 0`, when the four-level form holds.
    pub dc_ac: Option<i64>,
    /// `|C_hat(i, 0)|^2`, `i != 0`, when the four-level form holds.
    pub ac_dc: Option<i64>,
    /// `|C_hat(i, j)|^2`, `i, j != 0`, when the four-level form holds.
    pub ac_ac: Option<i64>,
    /// Whether every non-DC squared magnitude is equal (autocorrelation two-level).
    pub fully_flat: bool,
    /// Whether the four-level separable-shift form holds.
    pub four_level: bool,
}

/// Exact 2D spectral structure from the periodic autocorrelation.
pub fn spectrum_2d(a: &[u8], rows: usize, cols: usize) -> Spectrum2D {
    let r = cross_correlation(a, a, rows, cols);
    let at = |u: usize, v: usize| r[u * cols + v] as i64;
    let weight = at(0, 0) as u64;
    let pick = |pred: &dyn Fn(usize, usize) -> bool| {
        let vals: std::collections::BTreeSet<i64> = (0..rows)
            .flat_map(|u| (0..cols).map(move |v| (u, v)))
            .filter(|&(u, v)| pred(u, v))
            .map(|(u, v)| at(u, v))
            .collect();
        vals
    };
    let both = pick(&|u, v| u != 0 && v != 0);
    let u0 = pick(&|u, v| u == 0 && v != 0);
    let v0 = pick(&|u, v| u != 0 && v == 0);
    let single = |s: &std::collections::BTreeSet<i64>| {
        if s.len() <= 1 {
            Some(s.iter().next().copied())
        } else {
            None
        }
    };
    let (mut dc_ac, mut ac_dc, mut ac_ac, mut four_level) = (None, None, None, false);
    if let (Some(a_lvl), Some(b_lvl), Some(c_lvl)) = (single(&both), single(&u0), single(&v0)) {
        four_level = true;
        // Missing classes (a dimension of length 1) default to the level they would share.
        let a_ = a_lvl.or(b_lvl).or(c_lvl).unwrap_or(0);
        let b_ = b_lvl.unwrap_or(a_) - a_; // B = R(0, v!=0) - A
        let c_ = c_lvl.unwrap_or(a_) - a_; // C = R(u!=0, 0) - A
        let d_ = at(0, 0) - a_ - b_ - c_;
        let (rr, cc) = (rows as i64, cols as i64);
        ac_ac = Some(d_);
        dc_ac = Some(c_ * rr + d_);
        ac_dc = Some(b_ * cc + d_);
    }
    let all_off: std::collections::BTreeSet<i64> = both.union(&u0).chain(v0.iter()).copied().collect();
    Spectrum2D {
        shape: (rows as u64, cols as u64),
        weight,
        dc_dc: weight * weight,
        dc_ac,
        ac_dc,
        ac_ac,
        fully_flat: all_off.len() <= 1,
        four_level,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fano_plane_is_a_difference_set() {
        // {1, 2, 4} mod 7: the quadratic residues, a (7, 3, 1) difference set.
        let a = [0u8, 1, 1, 0, 1, 0, 0];
        let f = flatness_1d(&a);
        assert_eq!(f.difference_set, Some((7, 3, 1)));
        assert_eq!(f.flat_level, Some(2));
    }

    #[test]
    fn non_flat_row_reports_offenders() {
        let a = [1u8, 1, 0, 0, 0, 0, 0];
        let f = flatness_1d(&a);
        assert_eq!(f.difference_set, None);
        assert!(!f.offending_shifts.is_empty());
    }

    #[test]
    fn four_level_spectrum_matches_direct_dft() {
        // XOR of two (7,4,2)-type rows; compare the four levels against a floating DFT.
        let x = [1u8, 1, 1, 0, 1, 0, 0];
        let y = [1u8, 1, 0];
        let (r, c) = (x.len(), y.len());
        let arr: Vec<u8> = (0..r).flat_map(|i| (0..c).map(move |j| x[i] ^ y[j])).collect();
        let s = spectrum_2d(&arr, r, c);
        assert!(s.four_level);
        let dft = |i: usize, j: usize| {
            let (mut re, mut im) = (0.0f64, 0.0f64);
            for u in 0..r {
                for v in 0..c {
                    let ph = -2.0 * std::f64::consts::PI * ((i * u) as f64 / r as f64 + (j * v) as f64 / c as f64);
                    re += arr[u * c + v] as f64 * ph.cos();
                    im += arr[u * c + v] as f64 * ph.sin();
                }
            }
            re * re + im * im
        };
        assert!((dft(1, 1) - s.ac_ac.unwrap() as f64).abs() < 1e-9);
        assert!((dft(0, 1) - s.dc_ac.unwrap() as f64).abs() < 1e-9);
        assert!((dft(1, 0) - s.ac_dc.unwrap() as f64).abs() < 1e-9);
        assert!((dft(0, 0) - s.dc_dc as f64).abs() < 1e-9);
    }
}
