//! The spectrum of a mask's circulant, 1D or 2D: the eigenvalues `A_hat(k, l)` of the (block)
//! circulant `circ(A)` are the 2D DFT of the mask (thesis 3.2, 3.17), so
//!
//! `det circ(A) = prod_{k,l} A_hat(k, l)`, `cond circ(A) = max |A_hat| / min |A_hat|`.
//!
//! Exact determinants: from the four-level spectrum when the 2D autocorrelation has that form
//! ([`det_four_level`]), otherwise multimodularly ([`det_2d_multimodular`]): `A_hat(k, l)` modulo
//! word-size primes `p = 1 mod lcm(r, c)`, whose fields hold the `r`-th and `c`-th roots of unity,
//! combined by the Chinese remainder theorem against the integer bound
//! `det^2 <= s^2 ((N q - s^2) / (N - 1))^(N - 1)` (AM-GM with Parseval; `s = sum a`,
//! `q = sum a^2`, `N = rc`), the bound of the 1D multimodular method.
//!
//! The extreme squared magnitudes `min |A_hat|^2`, `max |A_hat|^2` are exact integers when the
//! spectrum is flat or four-level; otherwise they come from a double-precision FFT with the
//! stated bound [`PowerSpectrum::error_bound`].

use super::Mask;
use crate::exact::det::multimodular::crt_symmetric;
use crate::exact::det::DetError;
use crate::exact::diffset::Spectrum2D;
use crate::numtheory::{factorize, is_prime, modarith::pow_mod, Montgomery};
use num_bigint::BigInt;
use num_traits::{One, Zero};
use rayon::prelude::*;
use serde::Serialize;

/// Largest number of cells for which the 2D multimodular determinant is computed: about a
/// second on 2 cores at 64 x 64 (`O(N (r + c))` per prime, about `N log2 N / 120` primes).
pub const DET_2D_LIMIT: usize = 4096;

/// Extremes of `|A_hat(k, l)|^2` over every frequency and the condition number of `circ(A)`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct PowerSpectrum {
    /// `min |A_hat|^2` over all frequencies (the DC term `weight^2` included).
    pub min_power: f64,
    /// `max |A_hat|^2` over all frequencies.
    pub max_power: f64,
    /// `min |A_hat|^2` over the non-DC frequencies.
    pub min_power_ac: f64,
    /// `max |A_hat|^2` over the non-DC frequencies.
    pub max_power_ac: f64,
    /// `max |A_hat| / min |A_hat|`; `None` when the circulant is singular, when a near-zero
    /// frequency could not be decided exactly, or when `min |A_hat|` is not above the FFT's
    /// round-off (see `singular` and `condition_relative_error`).
    pub condition_number: Option<f64>,
    /// `Some(true)` when `det circ(A) = 0` (some `A_hat(k, l)` vanishes exactly), `Some(false)`
    /// when it is proven non-zero, `None` when a near-zero frequency was beyond the budget of
    /// the exact decision.
    pub singular: Option<bool>,
    /// Near-zero frequencies whose exact decision was beyond the budget (0 when exact).
    pub undecided: usize,
    /// Relative error bound of `condition_number`: `e / min |A_hat| + e / max |A_hat|` with the
    /// per-frequency FFT bound `e` below (0 when exact).
    pub condition_relative_error: f64,
    /// `exact` (integers from a flat or four-level spectrum) or `fft` (double precision).
    pub method: &'static str,
    /// Bound on the absolute error of each squared magnitude (0 when exact): with the standard
    /// FFT bound `|fl(A_hat) - A_hat| <= e = 5 log2(N) u sqrt(N) ||a||_2`, `u = 2^-53`,
    /// the squared magnitude is within `2 |A_hat| e + e^2`, taken at the largest `|A_hat|`.
    pub error_bound: f64,
}

/// The power spectrum from exact levels: `dc` is `weight^2`, `levels` the non-DC squared
/// magnitudes that occur.
pub fn power_from_levels(dc: u64, levels: &[i64]) -> PowerSpectrum {
    let lv: Vec<f64> = levels.iter().map(|&x| x as f64).collect();
    let min_ac = lv.iter().copied().fold(f64::INFINITY, f64::min);
    let max_ac = lv.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let dc = dc as f64;
    let (min, max) = (min_ac.min(dc), max_ac.max(dc));
    PowerSpectrum {
        min_power: min,
        max_power: max,
        min_power_ac: min_ac,
        max_power_ac: max_ac,
        condition_number: (min > 0.0).then(|| (max / min).sqrt()),
        singular: Some(min == 0.0),
        undecided: 0,
        condition_relative_error: 0.0,
        method: "exact",
        error_bound: 0.0,
    }
}

/// The power spectrum by a double-precision FFT (2D, or 1D for a single row or column).
///
/// Which frequencies vanish is decided exactly, never by a round-off threshold: every frequency
/// within the FFT's round-off of zero is decided by cyclotomic divisibility
/// ([`crate::info::mi::floor_exact_zeros`], [`crate::info::mi::floor_exact_zeros_2d`]), so a
/// tiny but non-zero `|A_hat|` (a 20001-cell row of ones with two adjacent zeros has
/// `|A_hat| = 2 sin(pi / 40002) = 1.6e-4`, under the squared bound `2 max |A_hat| e`) is not
/// reported singular. `singular` (from an exact determinant, when known) takes precedence.
/// With `e = 5 log2(N) u sqrt(N) ||a||_2` bounding each `|fl(A_hat) - A_hat|`, the condition
/// number is stated with relative error at most `e / min |A_hat| + e / max |A_hat|`, and not at
/// all when that reaches 1/2.
pub fn power_fft(mask: &Mask, singular: Option<bool>) -> PowerSpectrum {
    let a: Vec<f64> = mask.cells.iter().map(|&x| x as f64).collect();
    let n = a.len();
    let (power, undecided) = if mask.rows == 1 || mask.cols == 1 {
        crate::info::mi::power_spectrum_counted(&a)
    } else {
        let s = crate::info::mi::power_spectrum_2d(&a, mask.rows, mask.cols);
        (s.power, s.undecided)
    };
    let weight = a.iter().sum::<f64>();
    let e = 5.0 * (n as f64).log2().max(1.0) * f64::EPSILON / 2.0 * (n as f64 * weight).sqrt();
    let max = power.iter().copied().fold(0.0, f64::max);
    let bound = 2.0 * max.sqrt() * e + e * e;
    let ac = &power[1..];
    let min_ac = ac.iter().copied().fold(f64::INFINITY, f64::min);
    let max_ac = ac.iter().copied().fold(0.0, f64::max);
    let min = min_ac.min(power[0]);
    let floored = min == 0.0;
    let singular = match singular {
        Some(s) => Some(s),
        None if floored => Some(true),
        None if undecided > 0 => None,
        None => Some(false),
    };
    let rel = if min > 0.0 {
        e / min.sqrt() + e / max.sqrt()
    } else {
        f64::INFINITY
    };
    PowerSpectrum {
        min_power: if singular == Some(true) { 0.0 } else { min },
        max_power: max,
        min_power_ac: min_ac,
        max_power_ac: max_ac,
        condition_number: (singular == Some(false) && rel < 0.5).then(|| (max / min).sqrt()),
        singular,
        undecided,
        condition_relative_error: if singular == Some(false) { rel } else { 0.0 },
        method: "fft",
        error_bound: bound,
    }
}

/// `A_hat(k, l)` at a frequency with `2k = 0 mod r` and `2l = 0 mod c`: a real integer,
/// `sum a_ij (-1)^(i [k = r/2] + j [l = c/2])`.
fn real_eigenvalue(mask: &Mask, half_row: bool, half_col: bool) -> i64 {
    let mut s = 0i64;
    for i in 0..mask.rows {
        for j in 0..mask.cols {
            if mask.cells[i * mask.cols + j] == 1 {
                let odd = (half_row && i % 2 == 1) != (half_col && j % 2 == 1);
                s += if odd { -1 } else { 1 };
            }
        }
    }
    s
}

/// Exact `det circ(A)` of a 2D mask with a four-level spectrum (see [`Spectrum2D`]).
///
/// Frequencies pair with their conjugates `(-k, -l)`, each pair contributing `|A_hat|^2`; the
/// self-conjugate ones (`2k = 0 mod r`, `2l = 0 mod c`) are real integers computed directly. In
/// each class (DC-DC, DC-AC, AC-DC, AC-AC) with level `L`, `m` frequencies and `h`
/// self-conjugate ones, the contribution is `L^((m - h)/2)` times the `h` real values.
/// Returns `None` when the spectrum is not four-level, or a real value disagrees with its level
/// (which would mean the four-level form was misread).
pub fn det_four_level(mask: &Mask, s: &Spectrum2D) -> Option<BigInt> {
    if !s.four_level {
        return None;
    }
    let (r, c) = (mask.rows, mask.cols);
    let (er, ec) = (r % 2 == 0, c % 2 == 0);
    let mut det = BigInt::from(s.weight);
    // (level, class size, self-conjugate members as (half_row, half_col))
    type Class = (Option<i64>, usize, Vec<(bool, bool)>);
    let classes: [Class; 3] = [
        (s.dc_ac, c - 1, if ec { vec![(false, true)] } else { vec![] }),
        (s.ac_dc, r - 1, if er { vec![(true, false)] } else { vec![] }),
        (
            s.ac_ac,
            (r - 1) * (c - 1),
            if er && ec { vec![(true, true)] } else { vec![] },
        ),
    ];
    for (level, m, selfs) in classes {
        if m == 0 {
            continue;
        }
        let level = level?;
        for &(hr, hc) in &selfs {
            let x = real_eigenvalue(mask, hr, hc);
            if x * x != level {
                return None;
            }
            det *= x;
        }
        let pairs = (m - selfs.len()) / 2;
        det *= num_traits::pow(BigInt::from(level), pairs);
    }
    Some(det)
}

fn lcm(a: u64, b: u64) -> u64 {
    a / num_integer::gcd(a, b) * b
}

/// `det circ(A) mod p` for a prime `p = 1 mod m`, `m = lcm(r, c)`: a direct 2D DFT modulo `p`.
fn det_2d_mod_prime(cells: &[i64], rows: usize, cols: usize, p: u64, m: u64, primes_of_m: &[u64]) -> u64 {
    let mg = Montgomery::new(p);
    let x = (2u64..)
        .map(|h| pow_mod(h, (p - 1) / m, p))
        .find(|&x| primes_of_m.iter().all(|&q| pow_mod(x, m / q, p) != 1))
        .expect("an element of order m exists");
    let powers = |n: usize| -> Vec<u64> {
        let w = mg.to_mont(pow_mod(x, m / n as u64, p));
        let mut out = Vec::with_capacity(n);
        let mut cur = mg.to_mont(1);
        for _ in 0..n {
            out.push(cur);
            cur = mg.mul(cur, w);
        }
        out
    };
    let (wr, wc) = (powers(rows), powers(cols));
    let a: Vec<u64> = cells
        .iter()
        .map(|&v| mg.to_mont((v as i128).rem_euclid(p as i128) as u64))
        .collect();
    // Row transforms: b[i][l] = sum_j a[i][j] wc^(j l).
    let mut b = vec![0u64; rows * cols];
    for i in 0..rows {
        for l in 0..cols {
            let mut acc = 0u64;
            for j in 0..cols {
                acc = mg.add(acc, mg.mul(a[i * cols + j], wc[(j * l) % cols]));
            }
            b[i * cols + l] = acc;
        }
    }
    let mut det = mg.to_mont(1);
    for k in 0..rows {
        for l in 0..cols {
            let mut acc = 0u64;
            for i in 0..rows {
                acc = mg.add(acc, mg.mul(b[i * cols + l], wr[(i * k) % rows]));
            }
            det = mg.mul(det, acc);
        }
    }
    mg.from_mont(det)
}

/// Exact `det circ(A)` of an integer `rows x cols` array (row-major), multimodularly; see the
/// module documentation for the bound that proves the result complete. At most
/// [`DET_2D_LIMIT`] cells.
pub fn det_2d_multimodular(cells: &[i64], rows: usize, cols: usize) -> Result<BigInt, DetError> {
    let n = rows * cols;
    if n == 0 || cells.len() != n {
        return Err(DetError::Empty);
    }
    if n > DET_2D_LIMIT {
        return Err(DetError::TooLarge(format!(
            "{rows} x {cols} = {n} cells; the 2D multimodular determinant is computed up to {DET_2D_LIMIT} cells"
        )));
    }
    if n == 1 {
        return Ok(BigInt::from(cells[0]));
    }
    let s: BigInt = cells.iter().map(|&x| BigInt::from(x)).sum();
    let q: BigInt = cells.iter().map(|&x| BigInt::from(x) * BigInt::from(x)).sum();
    let spread = BigInt::from(n) * &q - &s * &s;
    if s.is_zero() || spread.is_zero() {
        return Ok(BigInt::zero());
    }
    let bound_rhs = BigInt::from(4) * &s * &s * num_traits::pow(spread.clone(), n - 1);
    let scale = num_traits::pow(BigInt::from(n - 1), n - 1);
    let m = lcm(rows as u64, cols as u64);
    let mut primes = Vec::new();
    let mut product = BigInt::one();
    let mut c = ((1u64 << 62) - 1) / m;
    while &product * &product * &scale <= bound_rhs {
        if c == 0 {
            return Err(DetError::TooLarge(format!("ran out of primes 1 mod {m} below 2^62")));
        }
        let p = c * m + 1;
        c -= 1;
        if is_prime(p) {
            primes.push(p);
            product *= p;
        }
    }
    let odd: Vec<u64> = factorize(m).into_iter().map(|(q, _)| q).collect();
    let residues: Vec<u64> = primes
        .par_iter()
        .map(|&p| det_2d_mod_prime(cells, rows, cols, p, m, &odd))
        .collect();
    Ok(crt_symmetric(&residues, &primes, &product))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::det::{bareiss_det, det_circulant};

    /// The dense block-circulant `M[(u,v),(i,j)] = a[(i - u) mod r][(j - v) mod c]`.
    fn dense(cells: &[i64], r: usize, c: usize) -> Vec<Vec<BigInt>> {
        (0..r * c)
            .map(|row| {
                let (u, v) = (row / c, row % c);
                (0..r * c)
                    .map(|col| {
                        let (i, j) = (col / c, col % c);
                        BigInt::from(cells[((i + r - u) % r) * c + (j + c - v) % c])
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn multimodular_2d_equals_bareiss_on_the_dense_matrix() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for (r, c) in [(2usize, 3usize), (3, 3), (4, 5), (5, 4), (6, 6), (2, 8)] {
            for _ in 0..3 {
                let cells: Vec<i64> = (0..r * c).map(|_| rng.random_range(0..2i64)).collect();
                let want = bareiss_det(&dense(&cells, r, c)).unwrap();
                assert_eq!(det_2d_multimodular(&cells, r, c).unwrap(), want, "{r}x{c} {cells:?}");
            }
        }
    }

    #[test]
    fn one_row_agrees_with_the_1d_determinant() {
        let row: Vec<i64> = crate::families::mura::mura_1d(29).iter().map(|&x| x as i64).collect();
        let want = det_circulant(&row).unwrap().value;
        assert_eq!(det_2d_multimodular(&row, 1, 29).unwrap(), want);
    }

    #[test]
    fn four_level_formula_matches_multimodular() {
        // A twin-prime URA (5 x 7) and an XOR product have four-level spectra; a 2 x 2 even
        // example exercises the self-conjugate real eigenvalues.
        let cases: Vec<(usize, usize, Vec<u8>)> = vec![
            (5, 7, crate::families::twin_prime::build_2d(5, false)),
            (
                3,
                7,
                crate::families::xor2d::xor_outer(&[0, 1, 1], &[0, 1, 1, 0, 1, 0, 0]),
            ),
            (2, 4, vec![1, 1, 0, 1, 0, 0, 1, 0]),
        ];
        for (r, c, cells) in cases {
            let mask = Mask::new(r, c, cells.clone()).unwrap();
            let s = crate::exact::diffset::spectrum_2d(&cells, r, c);
            let cells_i: Vec<i64> = cells.iter().map(|&x| x as i64).collect();
            let mm = det_2d_multimodular(&cells_i, r, c).unwrap();
            if let Some(d) = det_four_level(&mask, &s) {
                assert_eq!(d, mm, "{r}x{c}");
            } else {
                assert!(!s.four_level, "{r}x{c}: four-level but no formula");
            }
        }
    }
}
