//! Decoding arrays checked against a mask, exactly.
//!
//! Correlation decoding (thesis 3.2; Fenimore and Cannon 1978) reconstructs with the periodic
//! cross-correlation `C(u) = sum_i A(i) G(i + u)` (2D indices modulo the shape). A decoder is
//! *perfect* when every sidelobe `C(u)`, `u != 0`, takes one value below the peak `C(0)`: the
//! system response is a delta on a flat floor.
//!
//! Values are integers, or decimals that are exact fractions with a small common denominator
//! (a float decoder such as `A - p/(1 - p) (1 - A)`); the denominator is cleared and every
//! correlation is computed in integers.
//!
//! When a decoder is not perfect, [`single_cell_repairs`] finds every cell whose change alone
//! would make it perfect: with `G' = G + d e_s`, `C'(u) = C(u) + d A(s - u)`, so the sidelobes
//! must take two values `{L, L - d}` and the shifts at `L - d` must be exactly
//! `{u != 0 : A(s - u) = 1}`, tested for every `s` at once by one exact convolution.

use super::raw::RawArray;
use super::Mask;
use crate::exact::correlation::cross_correlation;
use serde::Serialize;
use std::collections::BTreeMap;

/// Largest common denominator accepted for a non-integer decoder.
pub const MAX_DENOMINATOR: i64 = 1 << 20;

/// Largest `N * max |G|` for which the exact correlation runs (residues modulo the NTT prime
/// are lifted to `(-p/2, p/2)`, so `|C| < p/2` suffices).
pub const MAX_CORRELATION_MAGNITUDE: u128 = 1 << 61;

/// An integer decoding array (a decoder with fractional values is stored times its
/// denominator).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Decoder {
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// `denominator * G`, row-major.
    pub values: Vec<i64>,
    /// The common denominator of the values as read (1 for an integer decoder).
    pub denominator: i64,
}

/// Why a decoder cannot be checked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DecoderError {
    /// A non-finite value.
    #[error("decoder cell (row {row}, column {col}) is not finite: a decoder holds finite numbers")]
    NonFinite {
        /// Row (0-based).
        row: usize,
        /// Column (0-based).
        col: usize,
    },
    /// A value that is not a fraction with a small denominator.
    #[error("decoder cell (row {row}, column {col}) is {value}, not a fraction with denominator at most {MAX_DENOMINATOR}: scale the decoder to integers (a constant factor does not change perfection)")]
    NotRational {
        /// Row (0-based).
        row: usize,
        /// Column (0-based).
        col: usize,
        /// The value.
        value: f64,
    },
    /// Values too large for the exact correlation.
    #[error("decoder values too large for the exact correlation: {0}")]
    TooLarge(String),
    /// The decoder's shape differs from the mask's.
    #[error("decoder shape: {0}")]
    Shape(String),
}

/// The fraction `p/q` (`q <= max_den`) nearest `x` within a few units in the last place, by
/// continued fractions, or `None`.
fn as_fraction(x: f64, max_den: i64) -> Option<(i64, i64)> {
    if x == x.trunc() && x.abs() < 9.0e15 {
        return Some((x as i64, 1));
    }
    let tol = 4.0 * f64::EPSILON * x.abs().max(1e-300);
    let (mut h0, mut h1) = (0i128, 1i128);
    let (mut k0, mut k1) = (1i128, 0i128);
    let mut y = x;
    for _ in 0..64 {
        let a = y.floor();
        if a.abs() > 9.0e15 {
            return None;
        }
        let a_i = a as i128;
        let (h2, k2) = (a_i * h1 + h0, a_i * k1 + k0);
        if k2 > max_den as i128 {
            return None;
        }
        if ((h2 as f64) / (k2 as f64) - x).abs() <= tol {
            return Some((h2 as i64, k2 as i64));
        }
        (h0, h1, k0, k1) = (h1, h2, k1, k2);
        let frac = y - a;
        if frac == 0.0 {
            return None;
        }
        y = 1.0 / frac;
    }
    None
}

impl Decoder {
    /// Read a decoder from raw values: every value an integer, or every value a fraction whose
    /// common denominator is at most [`MAX_DENOMINATOR`].
    pub fn from_raw(raw: &RawArray) -> Result<Decoder, DecoderError> {
        let mut fracs = Vec::with_capacity(raw.values.len());
        let mut den: i64 = 1;
        for (idx, &x) in raw.values.iter().enumerate() {
            let (row, col) = raw.position(idx);
            if !x.is_finite() {
                return Err(DecoderError::NonFinite { row, col });
            }
            let (p, q) = as_fraction(x, MAX_DENOMINATOR).ok_or(DecoderError::NotRational { row, col, value: x })?;
            den = num_integer::lcm(den, q);
            if den > MAX_DENOMINATOR {
                return Err(DecoderError::NotRational { row, col, value: x });
            }
            fracs.push((p, q));
        }
        let mut values = Vec::with_capacity(fracs.len());
        for (p, q) in fracs {
            let v = (p as i128) * (den / q) as i128;
            if v.abs() > (1i128 << 40) {
                return Err(DecoderError::TooLarge(format!("{p}/{q} times the denominator {den}")));
            }
            values.push(v as i64);
        }
        let (rows, cols) = if raw.cols == 1 && raw.rows > 1 {
            (1, raw.rows)
        } else {
            (raw.rows, raw.cols)
        };
        Ok(Decoder {
            rows,
            cols,
            values,
            denominator: den,
        })
    }

    /// The built-in decoders of a mask: `2A - 1`, with cell `flip` (if any) set to `+1` (the
    /// MURA decoder has `flip = (0, 0)`).
    pub fn balanced(mask: &Mask, flip: Option<usize>) -> Decoder {
        let mut values: Vec<i64> = mask.cells.iter().map(|&a| 2 * a as i64 - 1).collect();
        if let Some(s) = flip {
            values[s] = 1;
        }
        Decoder {
            rows: mask.rows,
            cols: mask.cols,
            values,
            denominator: 1,
        }
    }

    /// The decoder reflected through the origin, `G(-i)`: the same array used as a convolution
    /// kernel instead of a correlation kernel.
    pub fn reflected(&self) -> Decoder {
        let (r, c) = (self.rows, self.cols);
        let mut values = vec![0i64; r * c];
        for i in 0..r {
            for j in 0..c {
                values[((r - i) % r) * c + (c - j) % c] = self.values[i * c + j];
            }
        }
        Decoder { values, ..self.clone() }
    }
}

/// Exact periodic cross-correlation `C(u) = sum_i A(i) G(i + u)` of a 0/1 mask with an integer
/// array of the same shape, row-major. Direct for small arrays; otherwise one exact
/// number-theoretic transform per sign of `G` (`G = G+ - G-`), each a nonnegative correlation
/// below the NTT prime.
pub fn correlate(mask: &Mask, g: &Decoder) -> Result<Vec<i64>, DecoderError> {
    let (r, c) = (mask.rows, mask.cols);
    if (g.rows, g.cols) != (r, c) {
        return Err(DecoderError::Shape(format!(
            "the decoder is {} x {} but the mask is {r} x {c}",
            g.rows, g.cols
        )));
    }
    let n = r * c;
    let max = g.values.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0) as u128;
    if n as u128 * max >= MAX_CORRELATION_MAGNITUDE {
        return Err(DecoderError::TooLarge(format!(
            "{n} cells times max |G| = {max} reaches 2^61"
        )));
    }
    if n <= 4096 {
        let ones: Vec<(usize, usize)> = (0..n).filter(|&i| mask.cells[i] == 1).map(|i| (i / c, i % c)).collect();
        let mut out = vec![0i64; n];
        for (u, slot) in out.iter_mut().enumerate() {
            let (du, dv) = (u / c, u % c);
            *slot = ones
                .iter()
                .map(|&(i, j)| g.values[((i + du) % r) * c + (j + dv) % c])
                .sum();
        }
        return Ok(out);
    }
    // Split G into bit planes of |G+| and |G-| so that each correlation is of 0/1 arrays
    // (exact by the 0/1 NTT correlation), weighted by powers of two.
    let bits = (128 - max.leading_zeros()) as usize;
    let mut out = vec![0i64; n];
    for sign in [1i64, -1] {
        for b in 0..bits.max(1) {
            let plane: Vec<u8> = g
                .values
                .iter()
                .map(|&v| u8::from(v.signum() == sign && (v.unsigned_abs() >> b) & 1 == 1))
                .collect();
            if plane.iter().all(|&x| x == 0) {
                continue;
            }
            let corr = cross_correlation(&mask.cells, &plane, r, c);
            for (o, &x) in out.iter_mut().zip(&corr) {
                *o += sign * ((x as i64) << b);
            }
        }
    }
    Ok(out)
}

/// Sidelobes of a decoding.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct DecoderCheck {
    /// Which decoder (`ura`, `mura`, `file`, ...).
    pub decoder: String,
    /// Common denominator the values were multiplied by (1 for integer decoders); `peak` and
    /// `sidelobes` are of the scaled decoder.
    pub denominator: i64,
    /// `C(0)`.
    pub peak: i64,
    /// Distinct sidelobe values `C(u)`, `u != 0`, with counts.
    pub sidelobes: BTreeMap<i64, u64>,
    /// Every sidelobe equal and below the peak, on a mask that is not degenerate.
    pub perfect: bool,
    /// Up to 10 shifts `((row, col), C)` whose sidelobe differs from the most common one.
    pub offending: Vec<((u64, u64), i64)>,
    /// `peak - max |sidelobe - mean sidelobe|` over the mean sidelobe's distance from the peak:
    /// 1 for a perfect decoder.
    pub peak_to_spread: f64,
    /// Cells whose change alone makes the decoder perfect: `((row, col), from, to)` in the
    /// decoder's units (at most 10).
    pub repairs: Vec<((u64, u64), i64, i64)>,
    /// Whether the reflected decoder `G(-i)` (the array used for convolution instead of
    /// correlation) would be perfect, when this one is not.
    pub perfect_if_reflected: bool,
}

/// Check a decoder against a mask exactly.
pub fn check_decoder(mask: &Mask, g: &Decoder, name: &str, degenerate: bool) -> Result<DecoderCheck, DecoderError> {
    let corr = correlate(mask, g)?;
    let mut sidelobes = BTreeMap::new();
    for &v in &corr[1..] {
        *sidelobes.entry(v).or_insert(0u64) += 1;
    }
    let peak = corr[0];
    let perfect = is_perfect(peak, &sidelobes, degenerate);
    let modal = sidelobes.iter().max_by_key(|(_, &c)| c).map(|(&v, _)| v);
    let c = mask.cols;
    let offending = match modal {
        Some(m) if sidelobes.len() > 1 => corr
            .iter()
            .enumerate()
            .skip(1)
            .filter(|(_, &v)| v != m)
            .take(10)
            .map(|(i, &v)| (((i / c) as u64, (i % c) as u64), v))
            .collect(),
        _ => Vec::new(),
    };
    let lo = corr[1..].iter().copied().min().unwrap_or(peak) as f64;
    let hi = corr[1..].iter().copied().max().unwrap_or(peak) as f64;
    let mean = corr[1..].iter().map(|&x| x as f64).sum::<f64>() / (corr.len().max(2) - 1) as f64;
    let dist = peak as f64 - mean;
    let spread = (hi - mean).abs().max((mean - lo).abs());
    let peak_to_spread = if dist != 0.0 { (dist - spread) / dist } else { f64::NAN };
    let (repairs, perfect_if_reflected) = if perfect || degenerate {
        (Vec::new(), false)
    } else {
        let reps = single_cell_repairs(mask, &corr)
            .into_iter()
            .take(10)
            .map(|(s, d)| {
                let from = g.values[s];
                (((s / c) as u64, (s % c) as u64), from, from + d)
            })
            .collect();
        let refl = correlate(mask, &g.reflected())?;
        let mut h = BTreeMap::new();
        for &v in &refl[1..] {
            *h.entry(v).or_insert(0u64) += 1;
        }
        (reps, is_perfect(refl[0], &h, degenerate))
    };
    Ok(DecoderCheck {
        decoder: name.to_string(),
        denominator: g.denominator,
        peak,
        sidelobes,
        perfect,
        offending,
        peak_to_spread: if peak_to_spread.is_finite() {
            peak_to_spread
        } else {
            0.0
        },
        repairs,
        perfect_if_reflected,
    })
}

fn is_perfect(peak: i64, sidelobes: &BTreeMap<i64, u64>, degenerate: bool) -> bool {
    let level = sidelobes.keys().next().copied();
    !degenerate && sidelobes.len() <= 1 && level.is_none_or(|l| peak > l)
}

/// Every `(cell s, change d)` such that `G + d e_s` decodes perfectly (see the module
/// documentation), given `corr = C` for `G`. Cost: two exact 0/1 correlations.
pub fn single_cell_repairs(mask: &Mask, corr: &[i64]) -> Vec<(usize, i64)> {
    let (r, c) = (mask.rows, mask.cols);
    let n = r * c;
    let vals: std::collections::BTreeSet<i64> = corr[1..].iter().copied().collect();
    if vals.len() != 2 {
        return Vec::new();
    }
    let (v1, v2) = (*vals.iter().next().unwrap(), *vals.iter().next_back().unwrap());
    let weight = mask.cells.iter().filter(|&&x| x == 1).count() as u64;
    let mut out = Vec::new();
    // d > 0: level v2, the shifts at v1 are {u != 0 : A(s - u) = 1}; d < 0: level v1, shifts at v2.
    for (level, low, d) in [(v2, v1, v2 - v1), (v1, v2, v1 - v2)] {
        // Reflected indicator of U: x(i) = 1_U(-i); then M(s) = sum_i x(i) A(s + i) = #{u in U: A(s - u) = 1}.
        let mut x = vec![0u8; n];
        let mut size = 0u64;
        for (u, _) in corr.iter().enumerate().skip(1).filter(|&(_, &v)| v == low) {
            {
                let (a, b) = (u / c, u % c);
                x[((r - a) % r) * c + (c - b) % c] = 1;
                size += 1;
            }
        }
        let m = cross_correlation(&x, &mask.cells, r, c);
        for (s, (&ms, &cell)) in m.iter().zip(&mask.cells).enumerate() {
            let a_s = cell as u64;
            if ms == size && weight - a_s == size && corr[0] + d * a_s as i64 > level {
                out.push((s, d));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::families::mura::mura_2d;

    #[test]
    fn fractions_are_recognised() {
        assert_eq!(as_fraction(-1.0, 100), Some((-1, 1)));
        assert_eq!(as_fraction(0.5, 100), Some((1, 2)));
        assert_eq!(as_fraction(-12.0 / 13.0, 100), Some((-12, 13)));
        assert_eq!(as_fraction(std::f64::consts::PI, 1000), None);
    }

    #[test]
    fn direct_and_transform_correlations_agree() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let (r, c) = (70usize, 61usize); // 4270 cells: above the direct limit
        let mask = Mask::new(r, c, (0..r * c).map(|_| rng.random_range(0..2u8)).collect()).unwrap();
        let g = Decoder {
            rows: r,
            cols: c,
            values: (0..r * c).map(|_| rng.random_range(-5..6i64)).collect(),
            denominator: 1,
        };
        let fast = correlate(&mask, &g).unwrap();
        // Direct sum at a few shifts.
        for u in [0usize, 1, 61, 4000, r * c - 1] {
            let (du, dv) = (u / c, u % c);
            let mut want = 0i64;
            for i in 0..r {
                for j in 0..c {
                    want += mask.cells[i * c + j] as i64 * g.values[((i + du) % r) * c + (j + dv) % c];
                }
            }
            assert_eq!(fast[u], want, "shift {u}");
        }
    }

    #[test]
    fn the_mura_flipped_cell_is_found_under_any_roll() {
        let p = 13usize;
        let base = mura_2d(p as u64);
        for (dr, dc) in [(0usize, 0usize), (4, 9), (12, 1)] {
            let mut cells = vec![0u8; p * p];
            for i in 0..p {
                for j in 0..p {
                    cells[((i + dr) % p) * p + (j + dc) % p] = base[i * p + j];
                }
            }
            let mask = Mask::new(p, p, cells).unwrap();
            let g = Decoder::balanced(&mask, None);
            let check = check_decoder(&mask, &g, "ura", false).unwrap();
            assert!(!check.perfect);
            assert_eq!(
                check.repairs,
                vec![((dr as u64, dc as u64), -1, 1)],
                "roll ({dr}, {dc})"
            );
        }
    }
}
