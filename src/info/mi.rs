//! Exact finite-n MI and MSE of circulant masks by FFT, `O(n log n)`.
//!
//! With `A = C(a)/n` and `sigma^2 = (W + pJ)/n`, the frequency-`k` SNR is
//! `s_k = d_k |a_hat_k|^2 / (n (W + p J))`, and
//! - MI (thesis convention, bits) `= sum_k log2(1 + s_k)` (Shannon: half);
//! - LMMSE error with exposure `t` (noise `sigma^2 / t`) `= sum_k [1/d_k + t |a_hat_k|^2 / (n (W + pJ))]^-1`.
//!
//! Terms use `ln_1p` and are added by compensated summation, so nothing overflows or
//! cancels at huge `n` or tiny SNR, and a term whose SNR leaves double precision is assembled
//! from logarithms ([`ln1p_ratio`]). Accuracy: each `|a_hat_k|^2` carries the FFT's absolute
//! error, about `1e-16 |a|_1 log2 n`; the sums add about `2e-16` relative whatever `n`. Measured
//! against a 320-bit reference (`docs/accuracy.md`): MI and MSE within `3e-15` relative for `n`
//! up to `2^22` and SNR from `1e-10` to `1e10`. A frequency with `a_hat_k = 0` contributes
//! exactly 0 bits (no NaN).

use super::model::{Convention, Model};
use super::spectrum::dft;
use super::InfoError;
use serde::Serialize;

/// The MI of one mask under one model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MiValue {
    /// Length `n`.
    pub n: usize,
    /// Transmissivity `p = mean(a)`.
    pub p: f64,
    /// The thesis' convention, `log2 det(I + A Q A^T / sigma^2)`, bits.
    pub mi_bits: f64,
    /// Shannon's MI, bits (half of `mi_bits`).
    pub shannon_bits: f64,
    /// `mi_bits / n`.
    pub mi_bits_per_pixel: f64,
}

impl MiValue {
    /// The value in a convention.
    pub fn bits(&self, c: Convention) -> f64 {
        match c {
            Convention::LogDet => self.mi_bits,
            Convention::Shannon => self.shannon_bits,
        }
    }
}

/// One branch-free pass over a mask: whether every cell lies in `[0, 1]` (NaN and infinities do
/// not), whether every cell is 0 or 1, and the sum (four lanes, so that the adds do not wait on
/// each other; exact for 0/1 masks in any order).
fn scan_mask(a: &[f64]) -> (bool, bool, f64) {
    let (mut ok, mut binary, mut lanes) = (true, true, [0.0f64; 4]);
    let chunks = a.chunks_exact(4);
    let rest = chunks.remainder();
    for c in chunks {
        for (acc, &x) in lanes.iter_mut().zip(c) {
            ok &= (0.0..=1.0).contains(&x);
            binary &= (x == 0.0) | (x == 1.0);
            *acc += x;
        }
    }
    for &x in rest {
        ok &= (0.0..=1.0).contains(&x);
        binary &= (x == 0.0) | (x == 1.0);
        lanes[0] += x;
    }
    (ok, binary, (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]))
}

/// Validate a grey mask: length >= 2, entries finite in `[0, 1]`, not all zero.
pub fn check_mask(a: &[f64]) -> Result<f64, InfoError> {
    check_mask_binary(a).map(|(p, _)| p)
}

/// [`check_mask`], also saying whether every cell is 0 or 1 (from the same pass).
fn check_mask_binary(a: &[f64]) -> Result<(f64, bool), InfoError> {
    if a.len() < 2 {
        return Err(InfoError::Size(format!(
            "mask of length {}: at least 2 cells are needed",
            a.len()
        )));
    }
    let (ok, binary, sum) = scan_mask(a);
    if !ok {
        if let Some((i, &x)) = a.iter().enumerate().find(|(_, x)| !(0.0..=1.0).contains(*x)) {
            return Err(InfoError::Size(format!(
                "mask cell {i} is {x}; cells must lie in [0, 1]"
            )));
        }
    }
    let p = sum / a.len() as f64;
    if p == 0.0 {
        return Err(InfoError::Size(
            "the mask is entirely closed (p = 0): no light reaches the sensor".into(),
        ));
    }
    Ok((p, binary))
}

thread_local! {
    /// One real-FFT planner per thread: plans are cached across calls.
    static PLANNER: std::cell::RefCell<realfft::RealFftPlanner<f64>> = std::cell::RefCell::new(realfft::RealFftPlanner::new());
}

fn plan(n: usize) -> std::sync::Arc<dyn realfft::RealToComplex<f64>> {
    PLANNER.with(|p| p.borrow_mut().plan_fft_forward(n))
}

/// `|a_hat_k|^2`, `k = 0..n-1`, from a real-input FFT (realfft; half the work of a
/// complex FFT), mirrored with `|a_hat_(n-k)| = |a_hat_k|`. Exact zeros of an integer mask
/// are exactly 0 ([`floor_exact_zeros`]).
pub fn power_spectrum(a: &[f64]) -> Vec<f64> {
    power_spectrum_counted(a).0
}

/// [`power_spectrum`] with the number of near-zero frequencies whose exact decision was beyond
/// the budget (left as computed; see [`floor_exact_zeros`]).
pub fn power_spectrum_counted(a: &[f64]) -> (Vec<f64>, usize) {
    let n = a.len();
    let (half, undecided) = half_power_spectrum_counted(a);
    ((0..n).map(|k| half[k.min(n - k)]).collect(), undecided)
}

/// The absolute error bound used to pick the frequencies whose exact value is decided:
/// `64 eps (log2 n + 1) sum |a_j|`, far above the FFT's rounding (about
/// `eps log2 n sum |a_j|`), so that every exact zero is among the candidates.
fn fft_zero_bound(a: &[f64]) -> f64 {
    fft_zero_bound_of(a.len(), a.iter().map(|x| x.abs()).sum::<f64>())
}

/// [`fft_zero_bound`] from the length and `sum |a_j|`.
fn fft_zero_bound_of(n: usize, abs_sum: f64) -> f64 {
    64.0 * f64::EPSILON * ((n.max(2) as f64).log2() + 1.0) * abs_sum
}

/// Set to exactly 0 the entries of a half power spectrum (`k = 0..=n/2`) of an integer mask
/// whose DFT vanishes exactly: the frequencies within [`fft_zero_bound`] of zero are decided
/// by cyclotomic divisibility ([`crate::exact::cyclotomic::dft_vanishes`], one decision per
/// order `d = n / gcd(n, k)`). Without this, FFT round-off (about `1e-31` in `|a_hat_k|^2`) in
/// a zero frequency is counted as signal once `theta` exceeds about `1e30`. Grey (non-integer)
/// masks are left as computed; so is a candidate whose exact decision is beyond the budget
/// (about `1e9` operations), which no 0/1 mask of `n <= 2^22` with the usual structure reaches;
/// the number of such candidates is returned.
pub fn floor_exact_zeros(a: &[f64], half: &mut [f64]) -> usize {
    let n = a.len();
    if n < 2 || !a.iter().all(|x| x.fract() == 0.0 && x.abs() < 9.0e15) {
        return 0;
    }
    let bound = fft_zero_bound(a);
    let bound2 = bound * bound;
    if !half.iter().any(|&s| s <= bound2) {
        return 0;
    }
    let ints: Vec<i64> = a.iter().map(|&x| x as i64).collect();
    let mut decided: Vec<(usize, Option<bool>)> = Vec::new();
    let mut undecided = 0;
    for (k, s) in half.iter_mut().enumerate() {
        if *s > bound2 {
            continue;
        }
        let d = n / num_integer::gcd(n, k);
        let zero = match decided.iter().find(|e| e.0 == d) {
            Some(e) => e.1,
            None => {
                let z = crate::exact::cyclotomic::dft_vanishes(&ints, k, 1_000_000_000).ok();
                decided.push((d, z));
                z
            }
        };
        match zero {
            Some(true) => *s = 0.0,
            Some(false) => {}
            None => undecided += 1,
        }
    }
    undecided
}

/// Per-frequency SNRs `s_k = d_k |a_hat_k|^2 / (n (W + p J))`.
pub fn frequency_snrs(a: &[f64], model: &Model) -> Result<Vec<f64>, InfoError> {
    let p = check_mask(a)?;
    let n = a.len();
    let d = model.scene_spectrum(n)?;
    let denom = n as f64 * noise_power(model, p)?;
    Ok(power_spectrum(a).iter().zip(&d).map(|(s, dk)| dk * s / denom).collect())
}

/// `|a_hat_k|^2` for `k = 0..=n/2` only (the rest mirror them), from a real-input FFT, with
/// the exact zeros of an integer mask exactly 0 ([`floor_exact_zeros`]).
pub fn half_power_spectrum(a: &[f64]) -> Vec<f64> {
    half_power_spectrum_counted(a).0
}

/// [`half_power_spectrum`] with the number of near-zero frequencies left undecided.
pub fn half_power_spectrum_counted(a: &[f64]) -> (Vec<f64>, usize) {
    let (mut input, mut out, mut scratch, mut half) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    raw_half_spectrum(a, &mut input, &mut out, &mut scratch, &mut half);
    let undecided = floor_exact_zeros(a, &mut half);
    (half, undecided)
}

type MiBuffers = (
    Vec<f64>,
    Vec<realfft::num_complex::Complex<f64>>,
    Vec<realfft::num_complex::Complex<f64>>,
    Vec<f64>,
);

thread_local! {
    /// Buffers [`mi_circulant`] reuses from call to call (FFT input, output and scratch, and the
    /// half power spectrum), so that a repeated evaluation allocates nothing.
    static MI_SCRATCH: std::cell::RefCell<MiBuffers> = const { std::cell::RefCell::new((Vec::new(), Vec::new(), Vec::new(), Vec::new())) };
}

/// `|a_hat_k|^2`, `k = 0..=n/2`, into `half`, without deciding exact zeros, through the
/// caller's buffers.
fn raw_half_spectrum(
    a: &[f64],
    input: &mut Vec<f64>,
    out: &mut Vec<realfft::num_complex::Complex<f64>>,
    scratch: &mut Vec<realfft::num_complex::Complex<f64>>,
    half: &mut Vec<f64>,
) {
    let n = a.len();
    let fft = plan(n);
    input.clear();
    input.extend_from_slice(a);
    out.resize(n / 2 + 1, Default::default());
    scratch.resize(fft.get_scratch_len(), Default::default());
    half.clear();
    if fft.process_with_scratch(input, out, scratch).is_err() {
        half.extend(dft(a)[..=n / 2].iter().map(|c| c.norm_sqr()));
    } else {
        half.extend(out.iter().map(|c| c.norm_sqr()));
    }
}

/// Exact MI of the circulant mask `a` (FFT).
///
/// Exact zeros: a frequency within the FFT's round-off of zero ([`fft_zero_bound`]) is decided
/// exactly ([`floor_exact_zeros`]) whenever such frequencies could add a quarter ulp of the
/// result or more; below that the decision cannot change the returned double by more than
/// that quarter ulp, and is skipped.
///
/// Both `|a_hat_k|` and the prior are symmetric under `k -> n - k`, so only `k <= n/2` is
/// evaluated, each term counted twice except `k = 0` and (even `n`) `k = n/2`.
pub fn mi_circulant(a: &[f64], model: &Model) -> Result<MiValue, InfoError> {
    let (p, binary) = check_mask_binary(a)?;
    let n = a.len();
    let d: Option<Vec<f64>> = match model.prior {
        super::model::Prior::Iid => None,
        _ => Some(model.scene_spectrum(n)?),
    };
    let d_iid = match model.normalisation {
        super::model::Normalisation::Total => model.theta / n as f64,
        super::model::Normalisation::PerPixel => model.theta,
    };
    let noise = noise_power(model, p)?;
    let dk = |k: usize| d.as_ref().map_or(d_iid, |d| d[k]);
    let mi_bits = MI_SCRATCH.with(|scratch| {
        let (input, out, fft_scratch, half) = &mut *scratch.borrow_mut();
        raw_half_spectrum(a, input, out, fft_scratch, half);
        let mi = mi_half(half, n, dk, noise);
        // Round-off at an exact zero can only matter if the candidates' terms together reach a
        // quarter ulp of the sum; only then are they decided exactly and the sum redone.
        // check_mask put every cell in [0, 1]: integer means 0 or 1, and sum |a| = n p.
        // Grey masks have no exact zeros to decide (floor_exact_zeros leaves them as computed).
        if !binary {
            return mi;
        }
        let b = fft_zero_bound_of(n, p * n as f64);
        let bound2 = b * b;
        let denom = n as f64 * noise;
        let share: f64 = (0..half.len())
            .filter(|&k| half[k] <= bound2 && half[k] > 0.0)
            .map(|k| 2.0 * ln1p_ratio(dk(k), half[k], denom) / std::f64::consts::LN_2)
            .sum();
        if share > f64::EPSILON / 4.0 * mi.abs() {
            floor_exact_zeros(a, half);
            mi_half(half, n, dk, noise)
        } else {
            mi
        }
    });
    Ok(MiValue {
        n,
        p,
        mi_bits,
        shannon_bits: mi_bits / 2.0,
        mi_bits_per_pixel: mi_bits / n as f64,
    })
}

/// The number of frequencies a circulant mask resolves above the noise: `#{k : s_k >= threshold}`
/// with `s_k = d_k |a_hat_k|^2 / (n (W + pJ))` (at `threshold = 1` each such frequency carries at
/// least one bit in the thesis' convention). One of the readings of "effective pixels"
/// (`docs/conventions.md`).
pub fn resolved_modes(a: &[f64], model: &Model, threshold: f64) -> Result<usize, InfoError> {
    Ok(frequency_snrs(a, model)?.iter().filter(|&&s| s >= threshold).count())
}

/// `ln(1 + a b / c)` for `a, b >= 0`, `c > 0`, without overflow or loss in subnormal
/// intermediates: the three factors are split into mantissas and binary exponents
/// (`a = m_a 2^e_a`, ...), so that `a b / c = m 2^e` with `m = m_a m_b / m_c` a normal number; the
/// result is `ln1p(m 2^e)` while that is a normal double, `ln m + e ln 2` beyond (a huge SNR),
/// and `m 2^e` below (where `ln(1 + x) = x` to rounding). Accuracy (measured,
/// `docs/accuracy.md`): within `1e-15` relative wherever the result is a normal number.
pub fn ln1p_ratio(a: f64, b: f64, c: f64) -> f64 {
    if a == 0.0 || b == 0.0 {
        return 0.0;
    }
    // Fast path: when `a b` and `a b / c` are normal numbers, the two roundings cost at most
    // 2 eps relative in the ratio, hence in `ln(1 + x)` (whose condition number is below 1).
    let ab = a * b;
    if ab.is_normal() {
        let x = ab / c;
        if x.is_normal() {
            return x.ln_1p();
        }
    }
    let ((ma, ea), (mb, eb), (mc, ec)) = (frexp(a), frexp(b), frexp(c));
    let m = ma * mb / mc;
    let e = ea + eb - ec;
    if e > 1000 {
        return m.ln() + e as f64 * std::f64::consts::LN_2;
    }
    if e < -1000 {
        // Far below every term that matters: ln(1 + x) = x, possibly 0 after underflow.
        return m * 2f64.powi(-1000) * 2f64.powi(e + 1000);
    }
    (m * 2f64.powi(e)).ln_1p()
}

/// `W + pJ` of `model` at transmissivity `p`, refused unless positive and finite (with `W = 0`
/// a tiny `J` times `p` can underflow to 0, which would make every SNR infinite).
fn noise_power(model: &Model, p: f64) -> Result<f64, InfoError> {
    let v = model.noise.power(p);
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(InfoError::Domain {
            name: "W + pJ",
            value: v,
            accepted: "positive and finite (with W = 0, p J underflowed: give W > 0 or a larger J)",
        })
    }
}

/// `x = m 2^e` with `m` in `[1/2, 1)` for finite `x > 0` (subnormal `x` included); `(x, 0)`
/// for zero, negative or non-finite `x`, which callers exclude.
fn frexp(x: f64) -> (f64, i32) {
    if !(x > 0.0 && x.is_finite()) {
        return (x, 0);
    }
    if x < f64::MIN_POSITIVE {
        let (m, e) = frexp(x * 2f64.powi(64));
        return (m, e - 64);
    }
    let bits = x.to_bits();
    let e = ((bits >> 52) & 0x7ff) as i32 - 1022;
    let m = f64::from_bits((bits & !(0x7ffu64 << 52)) | (1022u64 << 52));
    (m, e)
}

/// Thesis-convention MI in bits from a half power spectrum `|a_hat_k|^2`, `k = 0..=n/2`, of a
/// length-`n` mask: `sum_k log2(1 + d_k |a_hat_k|^2 / (n (W + pJ)))`, each `0 < k < n/2` counted
/// twice (the spectrum and the prior are symmetric). `noise_power` is `W + pJ`. Compensated sum.
/// Lets a search evaluate many conditions on spectra computed once.
pub fn mi_half(half: &[f64], n: usize, d: impl Fn(usize) -> f64 + Sync, noise_power: f64) -> f64 {
    let denom = n as f64 * noise_power;
    let term = |k: usize| {
        let mult = if k == 0 || 2 * k == n { 1.0 } else { 2.0 };
        mult * ln1p_ratio(d(k), half[k], denom)
    };
    let len = half.len();
    if len < PARALLEL_TERMS {
        return super::accurate_sum((0..len).map(term)) / std::f64::consts::LN_2;
    }
    // Two halves on two threads, merged compensated (same error bound as one sum).
    let mid = len / 2;
    let (lo, hi) = rayon::join(
        || super::accurate_sum_parts((0..mid).map(term)),
        || super::accurate_sum_parts((mid..len).map(term)),
    );
    super::merge_sums(&[lo, hi]) / std::f64::consts::LN_2
}

/// Below this many terms the MI sum runs on one thread (the hand-off would cost more).
const PARALLEL_TERMS: usize = 1 << 14;

/// LMMSE error (trace of the posterior covariance) with exposure time `t > 0`.
pub fn mse_circulant(a: &[f64], model: &Model, t: f64) -> Result<f64, InfoError> {
    super::positive("t", t)?;
    let p = check_mask(a)?;
    let n = a.len();
    let d = model.scene_spectrum(n)?;
    let denom = n as f64 * noise_power(model, p)?;
    // Compensated, like the MI: n terms of similar size lose log2(n) ulps in a plain sum.
    Ok(super::accurate_sum(
        power_spectrum(a)
            .iter()
            .zip(&d)
            .map(|(s, dk)| 1.0 / (1.0 / dk + t * s / denom)),
    ))
}

/// `ln |det C(a)|` of the circulant with first row `a` (`A = C(a)/n` has `ln|det A| = this - n ln n`).
///
/// For integer masks with `n <= 4096` a zero determinant is decided exactly (multimodular
/// integer determinant), so `-inf` is returned only for truly singular circulants and a
/// finite value otherwise, even when an eigenvalue is tiny. Beyond that, or for grey
/// masks, a frequency with `|a_hat_k| <= 1e-12 sqrt(sum a^2)` (below the FFT's rounding)
/// counts as an exact zero. Returns the value and whether singularity was decided exactly.
pub fn log_abs_det_circulant(a: &[f64]) -> Result<(f64, bool), InfoError> {
    check_mask(a)?;
    let n = a.len();
    let integer = a.iter().all(|&x| x == 0.0 || x == 1.0);
    if integer && n <= 4096 {
        use crate::exact::det::CirculantDet;
        let row: Vec<i64> = a.iter().map(|&x| x as i64).collect();
        let d = crate::exact::det::Multimodular
            .det(&row)
            .map_err(|e| InfoError::Accuracy(e.to_string()))?;
        if num_traits::Zero::is_zero(&d) {
            return Ok((f64::NEG_INFINITY, true));
        }
        return Ok((crate::exact::hadamard::ln_big(&num_traits::Signed::abs(&d)), true));
    }
    let scale = a.iter().map(|x| x * x).sum::<f64>().sqrt();
    let s = power_spectrum(a);
    if s.iter().any(|&p| p.sqrt() <= 1e-12 * scale) {
        return Ok((f64::NEG_INFINITY, false));
    }
    Ok((super::accurate_sum(s.iter().map(|p| 0.5 * p.ln())), false))
}

/// `|A_hat(k, l)|^2` of a `rows x cols` mask (row-major) by a 2D FFT, with the exact zeros of an
/// integer mask exactly 0 ([`floor_exact_zeros_2d`]). `undecided` counts the near-zero
/// frequencies whose exact decision was beyond the budget (left as computed, each below
/// `bound2`); the MI and MSE refuse a model under which such a frequency could matter.
pub fn power_spectrum_2d(a: &[f64], rows: usize, cols: usize) -> Spectrum2d {
    use rustfft::num_complex::Complex64;
    let mut buf: Vec<Complex64> = a.iter().map(|&x| Complex64::new(x, 0.0)).collect();
    crate::fft::forward_2d(&mut buf, rows, cols);
    let mut power: Vec<f64> = buf.iter().map(|z| z.norm_sqr()).collect();
    let (undecided, bound2) = floor_exact_zeros_2d(a, rows, cols, &mut power);
    Spectrum2d {
        power,
        undecided,
        bound2,
    }
}

/// A 2D power spectrum with the exact zeros decided ([`power_spectrum_2d`]).
#[derive(Debug, Clone)]
pub struct Spectrum2d {
    /// `|A_hat(k, l)|^2`, row-major like the mask.
    pub power: Vec<f64>,
    /// Near-zero frequencies left undecided (the exact decision was beyond the budget).
    pub undecided: usize,
    /// The round-off bound `b^2` under which a frequency was a candidate for an exact zero.
    pub bound2: f64,
}

impl Spectrum2d {
    /// Refuse when an undecided frequency, were it round-off, could add more than `1e-16` to the
    /// per-frequency SNR `gain |A_hat|^2` (so to the MI in nats or to the MSE relative to `1/d`).
    fn decided_for(&self, gain: f64) -> Result<&[f64], InfoError> {
        if self.undecided > 0 && gain * self.bound2 > 1e-16 {
            return Err(InfoError::Size(format!(
                "{} near-zero frequencies of this 2D integer mask could not be decided exactly within the budget \
                 of {EXACT_ZERO_BUDGET_2D} operations, and at this SNR their round-off (up to {:.1e} in |A_hat|^2) \
                 would count as signal; lower theta or use a smaller mask",
                self.undecided, self.bound2
            )));
        }
        Ok(&self.power)
    }
}

/// The operations [`floor_exact_zeros_2d`] may spend on exact decisions, over all orbits.
pub const EXACT_ZERO_BUDGET_2D: u128 = 2_000_000_000;

/// Set to exactly 0 the entries of a 2D power spectrum of an integer mask whose DFT vanishes
/// exactly: every frequency within the FFT round-off bound (`64 eps (log2 N + 1) sum |a|`,
/// `N = rows cols`, as in 1D) is decided by cyclotomic divisibility
/// ([`crate::exact::cyclotomic::ZeroOracle2d`]: tiles and rank-one tiles reduce to smaller or
/// 1D decisions, the rest take one decision per Galois orbit). Returns the number of candidates left undecided
/// because the total cost would pass [`EXACT_ZERO_BUDGET_2D`], and the squared bound.
/// Grey masks are left as computed (`undecided = 0`: no exact zero is claimed for them).
pub fn floor_exact_zeros_2d(a: &[f64], rows: usize, cols: usize, power: &mut [f64]) -> (usize, f64) {
    let n = a.len();
    if n < 2 || n != rows * cols || !a.iter().all(|x| x.fract() == 0.0 && x.abs() < 9.0e15) {
        return (0, 0.0);
    }
    let bound = fft_zero_bound(a);
    let bound2 = bound * bound;
    if !power.iter().any(|&s| s <= bound2) {
        return (0, bound2);
    }
    let ints: Vec<i64> = a.iter().map(|&x| x as i64).collect();
    let mut oracle = crate::exact::cyclotomic::ZeroOracle2d::new(&ints, rows, cols);
    let mut budget = EXACT_ZERO_BUDGET_2D;
    let mut undecided = 0;
    for (at, s) in power.iter_mut().enumerate() {
        if *s > bound2 {
            continue;
        }
        match oracle.vanishes(at / cols, at % cols, &mut budget) {
            Some(true) => *s = 0.0,
            Some(false) => {}
            None => undecided += 1,
        }
    }
    (undecided, bound2)
}

fn iid_variance(model: &Model, n: usize) -> Result<f64, InfoError> {
    match model.prior {
        super::model::Prior::Iid => Ok(match model.normalisation {
            super::model::Normalisation::Total => model.theta / n as f64,
            super::model::Normalisation::PerPixel => model.theta,
        }),
        _ => Err(InfoError::Size(
            "a 2D mask takes the IID prior: the exponential-decay prior orders 1D frequencies only".into(),
        )),
    }
}

/// Exact MI of a 2D mask's block-circulant transfer matrix (thesis 3.17; IID prior): the 1D
/// formula over the `N = rows cols` 2D frequencies, `sum_{k,l} log2(1 + d |A_hat(k,l)|^2 / (N (W + pJ)))`,
/// compensated sum. Accuracy as [`mi_circulant`] with `n = N`.
pub fn mi_circulant_2d(a: &[f64], rows: usize, cols: usize, model: &Model) -> Result<MiValue, InfoError> {
    let p = check_mask(a)?;
    let n = rows * cols;
    if a.len() != n {
        return Err(InfoError::Size(format!(
            "{} cells do not fill {rows} x {cols}",
            a.len()
        )));
    }
    let d = iid_variance(model, n)?;
    let denom = n as f64 * noise_power(model, p)?;
    let spectrum = power_spectrum_2d(a, rows, cols);
    let mi_bits = super::accurate_sum(
        spectrum
            .decided_for(d / denom)?
            .iter()
            .map(|&s| ln1p_ratio(d, s, denom)),
    ) / std::f64::consts::LN_2;
    Ok(MiValue {
        n,
        p,
        mi_bits,
        shannon_bits: mi_bits / 2.0,
        mi_bits_per_pixel: mi_bits / n as f64,
    })
}

/// LMMSE error (total over the `N` pixels) of a 2D mask, IID prior, exposure `t`:
/// `sum_{k,l} [1/d + t |A_hat(k,l)|^2 / (N (W + pJ))]^-1`.
pub fn mse_circulant_2d(a: &[f64], rows: usize, cols: usize, model: &Model, t: f64) -> Result<f64, InfoError> {
    super::positive("t", t)?;
    let p = check_mask(a)?;
    let n = rows * cols;
    let d = iid_variance(model, n)?;
    let denom = n as f64 * noise_power(model, p)?;
    let spectrum = power_spectrum_2d(a, rows, cols);
    Ok(super::accurate_sum(
        spectrum
            .decided_for(d * t / denom)?
            .iter()
            .map(|&s| 1.0 / (1.0 / d + t * s / denom)),
    ))
}

#[cfg(test)]
mod tests_2d {
    use super::*;
    use crate::info::model::{Noise, Normalisation, Prior};

    #[test]
    fn one_row_equals_the_1d_formula_and_a_product_spectrum_factors() {
        let m = Model::new(50.0, Noise::new(1.0, 0.5).unwrap(), Prior::Iid, Normalisation::PerPixel).unwrap();
        let row: Vec<f64> = [1.0, 1.0, 1.0, 0.0, 1.0, 0.0, 0.0].to_vec();
        let a = mi_circulant(&row, &m).unwrap().mi_bits;
        let b = mi_circulant_2d(&row, 1, 7, &m).unwrap().mi_bits;
        assert!((a - b).abs() <= 1e-13 * a, "{a} {b}");
        let e1 = mse_circulant(&row, &m, 2.0).unwrap();
        let e2 = mse_circulant_2d(&row, 1, 7, &m, 2.0).unwrap();
        assert!((e1 - e2).abs() <= 1e-13 * e1);
        // A 2D mask that is constant down its columns: |A_hat(k, l)|^2 = 0 for k != 0, so only
        // the cols frequencies with k = 0 carry information, each with |A_hat|^2 = rows^2 |a_hat_l|^2.
        let tall: Vec<f64> = (0..3).flat_map(|_| row.clone()).collect();
        let two = mi_circulant_2d(&tall, 3, 7, &m).unwrap().mi_bits;
        let denom = 21.0 * m.noise.power(4.0 / 7.0);
        let want: f64 = power_spectrum(&row)
            .iter()
            .map(|&s| (1.0 + 50.0 * 9.0 * s / denom).log2())
            .sum();
        assert!((two - want).abs() <= 1e-12 * want, "{two} {want}");
    }
}
