//! The exact report of `umbra mask check`: weight, periodic autocorrelation,
//! difference-set parameters and exact flatness, the exact determinant of the
//! circulant, Hadamard's bound compared in integers, and URA/MURA decoding
//! sidelobes. Every decision is made in integers; decimals are summaries.

use super::Mask;
use crate::exact::correlation::cross_correlation;
use crate::exact::det::{closed_form::det_from_parameters, det_circulant, Method};
use crate::exact::diffset::{flatness_1d, spectrum_2d, Flatness1D, Spectrum2D};
use crate::exact::hadamard::{cmp_hadamard_01, ln_big, ratio_to_hadamard_01};
use num_bigint::BigInt;
use num_traits::{Signed, Zero};
use serde::Serialize;
use std::cmp::Ordering;
use std::collections::BTreeMap;

/// Largest 1D length for which a non-flat row's determinant is computed
/// (multimodular, about 4 s at n = 10^4 on 2 cores).
pub const DET_LIMIT: usize = 20_000;

/// Summary of an exact determinant.
#[derive(Debug, Clone, Serialize)]
pub struct DetSummary {
    /// Method that produced it.
    pub method: Method,
    /// Sign: -1, 0 or 1.
    pub sign: i8,
    /// Number of decimal digits of `|det|`.
    pub digits: usize,
    /// The leading (up to 20) decimal digits.
    pub leading_digits: String,
    /// `log10 |det|` (summary only).
    pub log10_abs: f64,
    /// The full decimal value when it has at most 200 digits, or when asked for.
    pub value: Option<String>,
}

/// Hadamard's bound (3.8) against the determinant, decided in integers.
#[derive(Debug, Clone, Serialize)]
pub struct HadamardSummary {
    /// `below`, `attained`, or `exceeds` (the last would refute the bound).
    pub comparison: String,
    /// `|det| / (2^-n (n+1)^((n+1)/2))`, a decimal summary.
    pub ratio: f64,
}

/// Decoding sidelobes for one decoding array `G`.
#[derive(Debug, Clone, Serialize)]
pub struct Decoding {
    /// Which decoder: `ura` (`G = 2A - 1`) or `mura` (`G = 2A - 1`, `G[0][0] = +1`).
    pub decoder: String,
    /// `(A * G)(0, 0)`.
    pub peak: i64,
    /// Distinct sidelobe values `(A * G)(u, v)`, `(u, v) != 0`, with counts.
    pub sidelobes: BTreeMap<i64, u64>,
    /// Whether every sidelobe is equal (a perfect, delta-like decoding).
    pub perfect: bool,
    /// Up to 10 shifts whose sidelobe differs from the most common one: `((u, v), value)`.
    pub offending: Vec<((u64, u64), i64)>,
}

/// The full report.
#[derive(Debug, Clone, Serialize)]
pub struct MaskReport {
    /// `(rows, cols)`; a sequence has one row.
    pub shape: (usize, usize),
    /// Number of ones.
    pub weight: u64,
    /// Transmissivity `p = weight / cells` as an exact fraction.
    pub transmissivity: String,
    /// Transmissivity as a decimal.
    pub transmissivity_decimal: f64,
    /// 1D: flatness from the autocorrelation.
    pub flatness: Option<Flatness1D>,
    /// 2D: four-level spectral structure.
    pub spectrum_2d: Option<Spectrum2D>,
    /// 1D: exact determinant of the circulant.
    pub determinant: Option<DetSummary>,
    /// Why the determinant was not computed, when it was not.
    pub determinant_note: Option<String>,
    /// 1D: Hadamard's bound (3.8).
    pub hadamard: Option<HadamardSummary>,
    /// URA and MURA decoding.
    pub decoding: Vec<Decoding>,
}

/// Options for [`check_mask`].
#[derive(Debug, Clone, Copy, Default)]
pub struct CheckOptions {
    /// Always include the full decimal determinant.
    pub full_det: bool,
}

/// Summarise an exact determinant.
pub fn summarise_det(det: &BigInt, method: Method, full: bool) -> DetSummary {
    let s = det.abs().to_string();
    let sign = if det.is_zero() {
        0
    } else if det.is_negative() {
        -1
    } else {
        1
    };
    DetSummary {
        method,
        sign,
        digits: s.len(),
        leading_digits: s.chars().take(20).collect(),
        log10_abs: if det.is_zero() {
            f64::NEG_INFINITY
        } else {
            ln_big(&det.abs()) / std::f64::consts::LN_10
        },
        value: (full || s.len() <= 200).then(|| det.to_string()),
    }
}

/// Compare with Hadamard's bound (3.8) in integers.
pub fn hadamard_summary(det: &BigInt, n: u64) -> HadamardSummary {
    let comparison = match cmp_hadamard_01(det, n) {
        Ordering::Less => "below",
        Ordering::Equal => "attained",
        Ordering::Greater => "exceeds",
    };
    HadamardSummary {
        comparison: comparison.into(),
        ratio: ratio_to_hadamard_01(det, n),
    }
}

/// Exact decoding sidelobes of `A` against `G = 2B - 1`, where `B` is `A`
/// (URA) or `A` with `B[0][0] = 1` (MURA).
pub fn decoding(mask: &Mask, mura: bool) -> Decoding {
    let mut b = mask.cells.clone();
    if mura {
        b[0] = 1;
    }
    let corr = cross_correlation(&mask.cells, &b, mask.rows, mask.cols);
    let k = mask.cells.iter().map(|&x| x as i64).sum::<i64>();
    let vals: Vec<i64> = corr.iter().map(|&c| 2 * c as i64 - k).collect();
    let mut sidelobes = BTreeMap::new();
    for &v in &vals[1..] {
        *sidelobes.entry(v).or_insert(0u64) += 1;
    }
    let modal = sidelobes.iter().max_by_key(|(_, &c)| c).map(|(&v, _)| v);
    let offending = match modal {
        Some(m) if sidelobes.len() > 1 => vals
            .iter()
            .enumerate()
            .skip(1)
            .filter(|(_, &v)| v != m)
            .take(10)
            .map(|(i, &v)| (((i / mask.cols) as u64, (i % mask.cols) as u64), v))
            .collect(),
        _ => Vec::new(),
    };
    // Perfect: every sidelobe equal and the peak standing above them (a delta-like response).
    // A degenerate mask (all closed, all open) has no peak and is never perfect.
    let peak = vals[0];
    let level = sidelobes.keys().next().copied().unwrap_or(0);
    let degenerate = k == 0 || k == mask.cells.len() as i64;
    Decoding {
        decoder: if mura { "mura".into() } else { "ura".into() },
        peak,
        perfect: sidelobes.len() <= 1 && peak > level && !degenerate,
        sidelobes,
        offending,
    }
}

/// Run every exact check on a mask.
pub fn check_mask(mask: &Mask, opts: CheckOptions) -> MaskReport {
    let cells = mask.cells.len();
    let weight = mask.cells.iter().map(|&x| x as u64).sum::<u64>();
    let g = num_integer::gcd(weight, cells as u64).max(1);
    let mut report = MaskReport {
        shape: (mask.rows, mask.cols),
        weight,
        transmissivity: format!("{}/{}", weight / g, cells as u64 / g),
        transmissivity_decimal: weight as f64 / cells as f64,
        flatness: None,
        spectrum_2d: None,
        determinant: None,
        determinant_note: None,
        hadamard: None,
        decoding: vec![decoding(mask, false), decoding(mask, true)],
    };
    if mask.is_1d() {
        let f = flatness_1d(&mask.cells);
        let row: Vec<i64> = mask.cells.iter().map(|&x| x as i64).collect();
        let det = match f.difference_set {
            Some((v, k, l)) => Some((det_from_parameters(&row, v, k, l), Method::ClosedForm)),
            None if cells <= DET_LIMIT => det_circulant(&row).ok().map(|d| (d.value, d.method)),
            None => {
                report.determinant_note = Some(format!(
                    "not computed: n = {cells} exceeds {DET_LIMIT} and the row is not a difference set"
                ));
                None
            }
        };
        if let Some((d, m)) = det {
            report.hadamard = Some(hadamard_summary(&d, cells as u64));
            report.determinant = Some(summarise_det(&d, m, opts.full_det));
        }
        report.flatness = Some(f);
    } else {
        report.spectrum_2d = Some(spectrum_2d(&mask.cells, mask.rows, mask.cols));
    }
    report
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::families::mura::{mura_1d, mura_2d};

    #[test]
    fn true_mura_decodes_perfectly() {
        let m = Mask::new(1, 13, mura_1d(13)).unwrap();
        let r = check_mask(&m, CheckOptions::default());
        assert!(r.decoding[1].perfect, "{:?}", r.decoding[1]);
        let m2 = Mask::new(7, 7, mura_2d(7)).unwrap();
        assert!(decoding(&m2, true).perfect);
    }

    #[test]
    fn mura_with_zero_included_is_not_perfect() {
        let mut cells = mura_1d(13);
        cells[0] = 1; // the common mistake: 0 counted as a residue
        let d = decoding(&Mask::new(1, 13, cells).unwrap(), true);
        assert!(!d.perfect);
        assert!(!d.offending.is_empty());
    }
}
