//! The exact report of `umbra mask check`: weight, structure (degenerate, tiled, separable,
//! shifted MURA, hexagonal), periodic autocorrelation, difference-set parameters and exact
//! flatness, the extremes of `|A_hat|^2` and the condition number, the exact determinant of the
//! (block) circulant, Hadamard's bound compared in integers, and decoding sidelobes for the
//! built-in URA/MURA decoders and a user's decoder. Every decision is made in integers;
//! decimals are summaries.

use super::decoder::{check_decoder, Decoder, DecoderCheck};
use super::hex::HexReport;
use super::spectrum::{det_2d_multimodular, det_four_level, power_fft, power_from_levels, PowerSpectrum};
use super::structure::{base_of, degenerate, separable, tiling, Separable, Tiling};
use super::{Mask, MaskError};
use crate::exact::det::{closed_form::det_from_parameters, det_circulant, Method};
use crate::exact::diffset::{flatness_1d, spectrum_2d, Flatness1D, Spectrum2D};
use crate::exact::hadamard::{cmp_hadamard_01, ln_big, ratio_to_hadamard_01};
use num_bigint::BigInt;
use num_traits::{Signed, Zero};
use serde::Serialize;
use std::cmp::Ordering;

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

/// The full report.
#[derive(Debug, Clone, Serialize)]
pub struct MaskReport {
    /// `(rows, cols)`; a sequence has one row.
    pub shape: (usize, usize),
    /// Number of cells `n = rows * cols`.
    pub n: usize,
    /// Number of ones.
    pub weight: u64,
    /// Transmissivity `p = weight / n` as a decimal.
    pub p: f64,
    /// Transmissivity as an exact fraction `"weight/n"` in lowest terms.
    pub p_exact: String,
    /// What reading the file decided (value mapping, a column read as 1D), in words.
    pub reading: Vec<String>,
    /// A degenerate mask, named.
    pub degenerate: Option<&'static str>,
    /// A tiling or mosaic of a smaller base period. The base's checks ([`MaskReport::base`])
    /// describe a camera whose sensor spans one period; the other fields are the mask's own.
    pub tiling: Option<Tiling>,
    /// The report of the base period of a tiled mask.
    pub base: Option<Box<MaskReport>>,
    /// A separable (rank-1) mask with its factors.
    pub separable: Option<Separable>,
    /// Reports of the row and column factors of a separable mask.
    pub factors: Vec<MaskReport>,
    /// 1D: flatness from the autocorrelation.
    pub flatness: Option<Flatness1D>,
    /// 2D: four-level spectral structure.
    pub spectrum_2d: Option<Spectrum2D>,
    /// Extremes of `|A_hat|^2` and the condition number of the circulant.
    pub power: Option<PowerSpectrum>,
    /// Exact determinant of the (block) circulant.
    pub det: Option<DetSummary>,
    /// Why the determinant was not computed, when it was not.
    pub det_note: Option<String>,
    /// Hadamard's bound (3.8) for the `n x n` 0/1 circulant.
    pub hadamard: Option<HadamardSummary>,
    /// The built-in decoders: `ura` (`G = 2A - 1`) and `mura` (`G = 2A - 1`, `G(0, 0) = +1`).
    pub decoding: Vec<DecoderCheck>,
    /// When the MURA decoder is perfect with its flipped cell elsewhere than `(0, 0)` (a
    /// cyclically shifted MURA): that cell `(row, col)`.
    pub mura_flipped_cell: Option<(u64, u64)>,
    /// For a `p x p` or `1 x p` mask (`p` prime) whose MURA decoding is not perfect under any
    /// shift: how far it is from the MURA of that size (or its transpose).
    pub nearest_mura: Option<NearestMura>,
    /// The user's decoder (`--decoder`), checked against this mask.
    pub decoder: Option<DecoderCheck>,
    /// A hexagonal mask on its lattice.
    pub hexagonal: Option<HexReport>,
    /// Why no hexagonal labelling was found, when a hexagonal mask was asked for.
    pub hexagonal_note: Option<String>,
}

impl MaskReport {
    /// A report with the counts filled in and nothing checked yet.
    pub fn blank(shape: (usize, usize), n: usize, weight: u64) -> MaskReport {
        let g = num_integer::gcd(weight, n as u64).max(1);
        MaskReport {
            shape,
            n,
            weight,
            p: weight as f64 / n.max(1) as f64,
            p_exact: format!("{}/{}", weight / g, n as u64 / g),
            reading: Vec::new(),
            degenerate: None,
            tiling: None,
            base: None,
            separable: None,
            factors: Vec::new(),
            flatness: None,
            spectrum_2d: None,
            power: None,
            det: None,
            det_note: None,
            hadamard: None,
            decoding: Vec::new(),
            mura_flipped_cell: None,
            nearest_mura: None,
            decoder: None,
            hexagonal: None,
            hexagonal_note: None,
        }
    }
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

/// Distance from the MURA of the same size.
#[derive(Debug, Clone, Serialize, PartialEq, Eq)]
pub struct NearestMura {
    /// The prime side `p`.
    pub p: u64,
    /// Whether the comparison is with the transposed MURA (closer than the MURA itself).
    pub transposed: bool,
    /// Number of cells that differ.
    pub differing_cells: u64,
    /// Up to 10 differing cells `(row, col)`.
    pub first_differences: Vec<(u64, u64)>,
}

/// Compare a `p x p` or `1 x p` mask (`p` prime, `p >= 5`; `p = 1 mod 4` in 1D) with the MURA of
/// that size and its transpose, cell by cell.
pub fn nearest_mura(mask: &Mask) -> Option<NearestMura> {
    use crate::families::mura::{mura_1d, mura_2d};
    let (r, c) = (mask.rows, mask.cols);
    let p = c as u64;
    if p < 5 || !crate::numtheory::is_prime(p) || !(r == 1 || r == c) || (r == 1 && p % 4 != 1) {
        return None;
    }
    let reference = if r == 1 { mura_1d(p) } else { mura_2d(p) };
    let compare = |transposed: bool| {
        let diffs: Vec<(u64, u64)> = (0..r * c)
            .filter(|&k| {
                let (i, j) = (k / c, k % c);
                let want = if transposed { reference[j * c + i] } else { reference[k] };
                mask.cells[k] != want
            })
            .map(|k| ((k / c) as u64, (k % c) as u64))
            .collect();
        NearestMura {
            p,
            transposed,
            differing_cells: diffs.len() as u64,
            first_differences: diffs.into_iter().take(10).collect(),
        }
    };
    let plain = compare(false);
    if r == 1 {
        return Some(plain);
    }
    let t = compare(true);
    Some(if t.differing_cells < plain.differing_cells {
        t
    } else {
        plain
    })
}

/// Exact decoding sidelobes of `A` against the built-in `G = 2A - 1` (`mura = false`) or the MURA
/// decoder with `G(0, 0) = +1`.
pub fn decoding(mask: &Mask, mura: bool) -> DecoderCheck {
    let g = Decoder::balanced(mask, mura.then_some(0));
    check_decoder(mask, &g, if mura { "mura" } else { "ura" }, degenerate(mask).is_some())
        .expect("a built-in decoder has the mask's shape and values +-1")
}

/// Exact determinant of the mask's circulant (1D) or block circulant (2D), with the method, or
/// the reason it was not computed.
fn exact_det(mask: &Mask, flat: Option<&Flatness1D>, s2: Option<&Spectrum2D>) -> Result<(BigInt, Method), MaskError> {
    let cells = mask.cells.len();
    let ints: Vec<i64> = mask.cells.iter().map(|&x| x as i64).collect();
    if mask.is_1d() {
        return match flat.and_then(|f| f.difference_set) {
            Some((v, k, l)) => Ok((det_from_parameters(&ints, v, k, l), Method::ClosedForm)),
            None if cells <= DET_LIMIT => det_circulant(&ints)
                .map(|d| (d.value, d.method))
                .map_err(|e| MaskError::NotComputed(e.to_string())),
            None => Err(MaskError::NotComputed(format!(
                "not computed: n = {cells} exceeds {DET_LIMIT} and the row is not a difference set"
            ))),
        };
    }
    if let Some(d) = s2.and_then(|s| det_four_level(mask, s)) {
        return Ok((d, Method::FourLevel));
    }
    det_2d_multimodular(&ints, mask.rows, mask.cols)
        .map(|d| (d, Method::Multimodular))
        .map_err(|e| MaskError::NotComputed(format!("not computed: {e} (and the spectrum is not four-level)")))
}

/// Run every exact check on a mask.
pub fn check_mask(mask: &Mask, opts: CheckOptions) -> MaskReport {
    let cells = mask.cells.len();
    let weight = mask.cells.iter().map(|&x| x as u64).sum::<u64>();
    let deg = degenerate(mask);
    let mut report = MaskReport::blank((mask.rows, mask.cols), cells, weight);
    report.degenerate = deg;
    if deg.is_none() {
        if let Some(t) = tiling(mask) {
            let base = base_of(mask, &t);
            report.tiling = Some(t);
            if base.cells.len() >= 2 {
                report.base = Some(Box::new(check_mask(&base, opts)));
            }
            // The base's checks describe the camera that uses the tiling (a sensor of one period
            // behind a mosaic); the mask's own circulant is another operator, so its checks are
            // reported too rather than left out (a 1.83-period row can be invertible while its
            // base is singular, and the reverse).
        }
    }
    report.decoding = vec![decoding(mask, false), decoding(mask, true)];
    if !report.decoding[1].perfect && deg.is_none() {
        report.mura_flipped_cell = report.decoding[0]
            .repairs
            .iter()
            .find(|&&(_, from, to)| from == -1 && to == 1)
            .map(|&(cell, _, _)| cell);
    }
    if !report.decoding[1].perfect && report.mura_flipped_cell.is_none() && deg.is_none() {
        report.nearest_mura = nearest_mura(mask);
    }
    if !mask.is_1d() {
        if let Some(sep) = separable(mask) {
            for f in [&sep.x, &sep.y] {
                if let Ok(m) = Mask::new(1, f.len(), f.clone()) {
                    report.factors.push(check_mask(&m, opts));
                }
            }
            report.separable = Some(sep);
        }
    }
    let (flat, s2) = if mask.is_1d() {
        (Some(flatness_1d(&mask.cells)), None)
    } else {
        (None, Some(spectrum_2d(&mask.cells, mask.rows, mask.cols)))
    };
    let det = exact_det(mask, flat.as_ref(), s2.as_ref());
    let singular = det.as_ref().ok().map(|(d, _)| d.is_zero());
    report.power = Some(match (&flat, &s2) {
        (Some(f), _) if f.difference_set.is_some() && f.flat_level.is_some() => {
            power_from_levels(weight * weight, &[f.flat_level.unwrap_or(0) as i64])
        }
        (_, Some(s)) if s.four_level => {
            let mut levels = Vec::new();
            if mask.cols > 1 {
                levels.extend(s.dc_ac);
            }
            if mask.rows > 1 {
                levels.extend(s.ac_dc);
            }
            if mask.rows > 1 && mask.cols > 1 {
                levels.extend(s.ac_ac);
            }
            power_from_levels(s.dc_dc, &levels)
        }
        _ => power_fft(mask, singular),
    });
    match det {
        Ok((d, m)) => {
            report.hadamard = Some(hadamard_summary(&d, cells as u64));
            report.det = Some(summarise_det(&d, m, opts.full_det));
        }
        Err(e) => report.det_note = Some(e.to_string()),
    }
    report.flatness = flat;
    report.spectrum_2d = s2;
    report
}

/// The report of a hexagonal mask given as a NaN-padded array in axial coordinates: the
/// labelling is found ([`super::hex::find_labelling`]) and the mask checked on its lattice.
pub fn check_hexagonal(reading: &super::Reading) -> MaskReport {
    let support = reading
        .support
        .clone()
        .unwrap_or_else(|| vec![true; reading.mask.cells.len()]);
    let count = support.iter().filter(|&&b| b).count();
    let weight = (0..support.len())
        .filter(|&k| support[k] && reading.mask.cells[k] == 1)
        .count() as u64;
    let hex = super::hex::find_labelling(&reading.mask.cells, &support, reading.mask.rows, reading.mask.cols);
    let note = hex.is_none().then(|| {
        format!(
            "no labelling (i + r j) mod v with v prime <= {} and r^2 - r + 1 = 0 (mod v) fits these {count} cells: not a hexagonal uniformly redundant array in axial coordinates",
            (count as u64).min(super::hex::MAX_ORDER)
        )
    });
    let mut report = MaskReport::blank((reading.mask.rows, reading.mask.cols), count, weight);
    report.reading = reading.notes.clone();
    report.hexagonal = hex;
    report.hexagonal_note = note;
    report
}

/// [`check_mask`] on a mask read from a file, keeping what the reading decided, with an optional
/// decoder: checked against the mask, or against the base period of a tiled mask when it has the
/// base's shape.
pub fn check_reading(
    reading: &super::Reading,
    decoder: Option<&Decoder>,
    opts: CheckOptions,
) -> Result<MaskReport, super::decoder::DecoderError> {
    let mut report = check_mask(&reading.mask, opts);
    report.reading = reading.notes.clone();
    if let Some(g) = decoder {
        let deg = report.degenerate.is_some();
        let target = match (&report.tiling, (g.rows, g.cols)) {
            (Some(t), shape) if shape == t.base && shape != report.shape => {
                let base = base_of(&reading.mask, t);
                let check = check_decoder(&base, g, "file", deg)?;
                if let Some(b) = report.base.as_mut() {
                    b.decoder = Some(check);
                }
                return Ok(report);
            }
            _ => &reading.mask,
        };
        report.decoder = Some(check_decoder(target, g, "file", deg)?);
    }
    Ok(report)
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
