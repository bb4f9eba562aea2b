//! Closed-form `n -> infinity` limits (thesis 3.7; docs/conventions.md 3-5). All in bits,
//! thesis convention (no factor 1/2). "Per pixel" means `lim I/n` with `d_i = theta`;
//! "total" means `lim I` with `d_i = theta / n`.
//!
//! Accuracy, measured against a 320-bit reference over grids that include the hard ends
//! (`umbra accuracy`, `docs/accuracy.md`; the property tests in `tests/accuracy.rs` sample the
//! same domains at random): the closed forms are within `2e-15` relative (a few ulps) for `p` in
//! `[1e-6, 1 - 1e-6]` and SNR terms from `1e-12` to `1e12`; [`pstar`] within `1e-15` for every
//! ratio `J/W`; [`flat_correlated_per_pixel`] within `2e-15`; the quadrature-based
//! [`onoff_correlated_per_pixel`] (composite Gauss-Legendre) within `1e-15`, with an error
//! estimate.

use super::quad::Integral;
use super::special::{exp_e1, li2};
use super::InfoError;
use std::f64::consts::LN_2;

/// Euler's constant.
pub const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;

/// `E[ln(1 + c E)]` for `E ~ Exp(1)`: `e^(1/c) E1(1/c)` (0 at `c = 0`).
pub fn expected_ln1p_exp(c: f64) -> f64 {
    if c <= 0.0 {
        0.0
    } else {
        exp_e1(1.0 / c)
    }
}

/// Flat mask of transmissivity `p`, IID scene, per pixel: `log2(1 + p(1-p) gamma_p)`.
pub fn flat_per_pixel(p: f64, gamma_p: f64) -> f64 {
    (p * (1.0 - p) * gamma_p).ln_1p() / LN_2
}

/// Flat mask (or any mask whose AC power obeys Parseval), IID scene, total normalisation:
/// `log2(1 + p^2 gamma_p) + p(1-p) gamma_p / ln 2`. At `p = 1/2`: `log2(1 + gamma/4) + gamma/(4 ln 2)`.
pub fn flat_total(p: f64, gamma_p: f64) -> f64 {
    (p * p * gamma_p).ln_1p() / LN_2 + p * (1.0 - p) * gamma_p / LN_2
}

/// Thesis (3.25), reconstructed (the OCR of line 2497 keeps only `n/4`, `log`, `2 sum log` and
/// `W + J/2`): the large-`n` MI of a spectrally flat mask of odd length `n` under a stationary
/// prior of spectrum `d_k` (for the thesis' exponential decay `d_k = beta^(2k/n) / Z`; the
/// exponent convention and `Z` are the prior's, declared by the caller), with
/// `gamma = theta / (W + J/2)`:
///
/// - total normalisation (`d_i = theta d_k / n`):
///   `log2(1 + gamma d_0/4) + 2 sum_{k=1}^{(n-1)/2} log2(1 + gamma d_k / (4n))`;
/// - per pixel (`d_i = theta d_k`):
///   `log2(1 + gamma d_0 n/4) + 2 sum_{k=1}^{(n-1)/2} log2(1 + gamma d_k / 4)`.
///
/// Each is the exact flat-mask MI with the spectrum `|lambda_0|^2 = ((n+1)/2n)^2`,
/// `|lambda_k|^2 = (n+1)/(4n^2)` and the open fraction `(n+1)/2n` replaced by their large-`n`
/// forms, so its relative error is `O(1/n)`; summing over `k` recovers (3.20) as `n -> infinity`
/// in the total normalisation. An even `n` is refused: no 0/1 mask of even length is flat in
/// this sense (the pairing `k <-> n - k` leaves `k = n/2` unpaired).
pub fn flat_correlated_large_n(
    n: usize,
    gamma: f64,
    prior: &super::model::Prior,
    normalisation: super::model::Normalisation,
) -> Result<f64, super::InfoError> {
    if n < 3 || n % 2 == 0 {
        return Err(super::InfoError::Size(format!(
            "n = {n}: the large-n flat form (3.25) is for an odd n >= 3 (a spectrally flat 0/1 mask)"
        )));
    }
    super::positive("gamma", gamma)?;
    let d = prior.spectrum(n)?;
    let nf = n as f64;
    let (dc, ac) = match normalisation {
        super::model::Normalisation::Total => (gamma / 4.0, gamma / (4.0 * nf)),
        super::model::Normalisation::PerPixel => (gamma * nf / 4.0, gamma / 4.0),
    };
    let sum: f64 = (1..=(n - 1) / 2).map(|k| (ac * d[k]).ln_1p()).sum();
    Ok(((dc * d[0]).ln_1p() + 2.0 * sum) / LN_2)
}

/// Random on-off mask, Bernoulli(`p`), IID scene, per pixel: `E log2(1 + c E)`,
/// `c = p(1-p) gamma_p`, `E ~ Exp(1)` (the limit law of `|a_hat_k|^2 / (n p(1-p))`).
pub fn onoff_per_pixel(p: f64, gamma_p: f64) -> f64 {
    onoff_per_pixel_c(p * (1.0 - p) * gamma_p)
}

/// [`onoff_per_pixel`] from `c` itself (see [`onoff_c`]).
pub fn onoff_per_pixel_c(c: f64) -> f64 {
    expected_ln1p_exp(c) / LN_2
}

/// The thesis' printed Prop 3.7.2: `E log2(1 + alpha_p gamma_p X^2)` with
/// `alpha_p = p(1-p)/2` and `X` of density `|x| e^(-x^2)`, so `X^2 ~ Exp(1)`.
pub fn onoff_per_pixel_as_printed(p: f64, gamma_p: f64) -> f64 {
    expected_ln1p_exp(p * (1.0 - p) / 2.0 * gamma_p) / LN_2
}

/// Random uniform mask, entries `U[0,1]`, IID scene, per pixel: `E log2(1 + gamma_(1/2) E / 12)`.
pub fn uniform_per_pixel(gamma_half: f64) -> f64 {
    expected_ln1p_exp(gamma_half / 12.0) / LN_2
}

/// The thesis' printed (3.16): `1/24` in place of `1/12`.
pub fn uniform_per_pixel_as_printed(gamma_half: f64) -> f64 {
    expected_ln1p_exp(gamma_half / 24.0) / LN_2
}

/// Random uniform mask, total normalisation (3.17): `log2(1 + gamma/4) + gamma/(12 ln 2)`.
pub fn uniform_total(gamma_half: f64) -> f64 {
    (gamma_half / 4.0).ln_1p() / LN_2 + gamma_half / (12.0 * LN_2)
}

/// Pinhole (one open cell), IID, total normalisation, exact at every `n` (3.10):
/// `n log2(1 + theta / (n (n W + J)))`.
pub fn pinhole_total(n: usize, theta: f64, w: f64, j: f64) -> f64 {
    let nf = n as f64;
    nf * (theta / (nf * (nf * w + j))).ln_1p() / LN_2
}

/// The `n -> infinity` limit of the MI of a circulant box (pinhole) of open fraction `r`, IID
/// scene, total normalisation (thesis 3.13, lines 3144-3165), with `gamma = theta / (W + rJ)`:
/// the frequency-`j` term `log2(1 + gamma sin^2(pi j r) / (n^2 sin^2(pi j / n)))` tends to
/// `log2(1 + gamma sin^2(pi j r) / (pi j)^2)` at each fixed `j` (and to `log2(1 + gamma r^2)`
/// at `j = 0`), while the terms at `j ~ xn` vanish like `1/n^2`. So the limit is the series
///
/// `S = log2(1 + gamma r^2) + 2 sum_{j >= 1} log2(1 + gamma sin^2(pi j r) / (pi j)^2)`,
///
/// summed here to `terms` terms. Returns `(S_terms, tail)`: the omitted tail is positive and at
/// most `2 gamma / (pi^2 ln 2 terms)` (from `log2(1 + x) <= x / ln 2` and `sum_{j > J} 1/j^2 < 1/J`).
pub fn pinhole_box_series(r: f64, gamma: f64, terms: usize) -> (f64, f64) {
    use std::f64::consts::PI;
    let mut sum = 0.0f64;
    let mut comp = 0.0f64; // Kahan compensation over millions of small terms
    for j in 1..=terms {
        let x = PI * j as f64;
        let t = (gamma * (x * r).sin().powi(2) / (x * x)).ln_1p() - comp;
        let next = sum + t;
        comp = (next - sum) - t;
        sum = next;
    }
    let value = ((gamma * r * r).ln_1p() + 2.0 * sum) / LN_2;
    (value, 2.0 * gamma / (PI * PI * LN_2 * terms as f64))
}

/// Lens (`A = I`, `p = 1`), IID, total normalisation, per pixel: `log2(1 + theta / (W + J))`.
pub fn lens_total_per_pixel(theta: f64, w: f64, j: f64) -> f64 {
    (theta / (w + j)).ln_1p() / LN_2
}

/// Optimal transmissivity of random on-off masks (Remark 1): the maximiser of
/// `p(1-p)/(W + pJ)`, `p* = (W/J)(sqrt(1 + J/W) - 1) = 1 / (1 + sqrt(1 + J/W))`
/// (the second form has no cancellation). `p* = 1/2` at `J = 0`, `p* -> 0` as `W -> 0`.
pub fn pstar(w: f64, j: f64) -> Result<f64, InfoError> {
    let (w, j) = (super::nonneg("W", w)?, super::nonneg("J", j)?);
    if w == 0.0 {
        return if j > 0.0 {
            Ok(0.0)
        } else {
            Err(InfoError::Domain {
                name: "W + J",
                value: 0.0,
                accepted: "positive",
            })
        };
    }
    if j == 0.0 {
        return Ok(0.5);
    }
    // 1/(1 + sqrt(1 + J/W)) with s = sqrt(W/J): s/(s + sqrt(s^2 + 1)) for s <= 1 and
    // 1/(1 + sqrt(1 + 1/s^2)) above, so that neither overflows nor cancels for any ratio.
    let s = w.sqrt() / j.sqrt();
    Ok(if s <= 1.0 {
        s / (s + s.hypot(1.0))
    } else {
        1.0 / (1.0 + (1.0 / s).hypot(1.0))
    })
}

/// The two approximations of (3.15): `1/2 - J/(8W)` (W >> J) and `sqrt(W/J)` (J >> W). Each
/// is accurate only at its end: the first to `O((J/W)^2)`, the second to `O(W/J)` relative.
pub fn pstar_approximations(w: f64, j: f64) -> (f64, f64) {
    // sqrt(W)/sqrt(J), not sqrt(W/J): the ratio underflows (W = 1e-300, J = 1e300) where the
    // quotient of the roots does not.
    (0.5 - (j / 8.0) / w, w.sqrt() / j.sqrt())
}

/// `c = p(1-p) gamma_p = p(1-p) theta / (W + pJ)`, the effective SNR of a random on-off mask,
/// written `(1-p) theta / (W/p + J)` so that it stays finite as `p -> 0` with `W = 0` (its
/// limit there is `theta / J`, the supremum of the MI when shot noise is the only noise).
pub fn onoff_c(p: f64, theta: f64, noise: &super::model::Noise) -> f64 {
    if p == 0.0 {
        return if noise.w == 0.0 { theta / noise.j } else { 0.0 };
    }
    (1.0 - p) * theta / (noise.w / p + noise.j)
}

/// Correlated scene, flat mask, per pixel: `int_0^1 log2(1 + c beta^u) du
/// = [Li2(-c beta) - Li2(-c)] / (ln(1/beta) ln 2)`, with `c = p(1-p) gamma_p / Z`.
///
/// Evaluated without cancellation or overflow for every `c > 0`, `0 < beta < 1`, with
/// `l = ln(1/beta)`:
/// - `l < 1`: the integral itself by 24-point Gauss-Legendre (the integrand is analytic within
///   `|Im u| < pi/l` of `[0, 1]`, so the rule is exact to rounding); the difference quotient of
///   dilogarithms would lose `1e-16 / l`;
/// - `l >= 1`, `c beta >= 1` (the integrand's argument stays above 1): the inversion
///   `Li2(-x) = -pi^2/6 - ln^2(x)/2 - Li2(-1/x)` turns the quotient into
///   `ln c - l/2 - [Li2(-1/(c beta)) - Li2(-1/c)] / l`, free of the `ln^2 c` cancellation;
/// - `l >= 1`, `c > 1 > c beta` (the argument crosses 1): the integral split at the crossing,
///   `[pi^2/6 + ln^2(c)/2 + Li2(-c beta) + Li2(-1/c)] / l`, every term of moderate size (the
///   inversion form would cancel `l/2` against the quotient here: 3.7e-14 at c = 1.75,
///   beta = 1e-9);
/// - `l >= 1`, `c <= 1`: the quotient as written.
///
/// As `beta -> 1` this is the IID value `log2(1 + c)`. Accuracy (measured, `docs/accuracy.md`):
/// within `2e-15` relative over `c` in `[1e-12, 1e300]`, `beta` in `[1e-9, 1 - 1e-9]`.
pub fn flat_correlated_per_pixel(c: f64, beta: f64) -> f64 {
    let l = -beta.ln();
    if l < 1.0 {
        return super::quad::gauss_legendre(|u| (c * (-l * u).exp()).ln_1p(), 0.0, 1.0, 1) / LN_2;
    }
    if c > 1.0 && c * beta >= 1.0 {
        let q = (li2(-1.0 / (c * beta)) - li2(-1.0 / c)) / l;
        return (c.ln() - 0.5 * l - q) / LN_2;
    }
    if c > 1.0 {
        let lc = c.ln();
        let head = std::f64::consts::PI * std::f64::consts::PI / 6.0 + 0.5 * lc * lc;
        return (head + li2(-1.0 / c) + li2(-c * beta)) / (l * LN_2);
    }
    (li2(-c * beta) - li2(-c)) / (l * LN_2)
}

/// Correlated scene, random on-off mask, per pixel: `int_0^1 E log2(1 + c beta^u E) du`,
/// `c = p(1-p) gamma_p / Z`, with an error estimate. The integrand `g(c e^(-l u))`,
/// `l = ln(1/beta)`, is analytic within `pi/l` of the real `u` axis (its branch cut lies where
/// `c e^(-l u)` is negative), so composite 24-point Gauss-Legendre with pieces of half-length at
/// most `pi/(2l)` converges beyond double precision; the estimate is the difference between that
/// and twice as many pieces. Accuracy (measured, `docs/accuracy.md`): within `1e-15` relative over
/// `c` in `[1e-12, 1e12]`, `beta` in `[1e-9, 0.999]`.
pub fn onoff_correlated_per_pixel(c: f64, beta: f64) -> Result<Integral, InfoError> {
    if !(c.is_finite() && c >= 0.0 && beta > 0.0 && beta < 1.0) {
        return Err(InfoError::Domain {
            name: "c or beta",
            value: if c.is_finite() && c >= 0.0 { beta } else { c },
            accepted: "c finite and >= 0, beta strictly between 0 and 1",
        });
    }
    let l = -beta.ln();
    let pieces = (l / std::f64::consts::PI).ceil().max(1.0) as usize;
    let f = |u: f64| expected_ln1p_exp(c * (-l * u).exp()) / LN_2;
    let coarse = super::quad::gauss_legendre(f, 0.0, 1.0, pieces);
    let fine = super::quad::gauss_legendre(f, 0.0, 1.0, 2 * pieces);
    Ok(Integral {
        value: fine,
        error: (fine - coarse).abs(),
        evaluations: (3 * 24 * pieces) as u32,
    })
}

/// High-SNR gap between random on-off (p = 1/2) and random uniform masks, per pixel:
/// `log2 3` (the ratio of the AC powers, `(1/4) / (1/12)`).
pub fn gap_onoff_uniform() -> f64 {
    3f64.log2()
}

/// High-SNR gap between flat and random on-off masks at the same `p`: `gamma_E / ln 2`.
pub fn gap_flat_onoff() -> f64 {
    EULER_GAMMA / LN_2
}

/// The limit of the AC mean `(1/n) sum_(k != 0) d_k / theta` of a prior's spectrum:
/// `int_0^1 beta^u / Z du = (1 - beta) / (Z ln(1/beta))` for exponential decay, 1 for IID.
pub fn prior_ac_mean(prior: &super::model::Prior) -> f64 {
    match *prior {
        super::model::Prior::Iid => 1.0,
        super::model::Prior::ExpDecay { beta, .. } => (1.0 - beta) / (prior.z() * -beta.ln()),
    }
}

/// Total normalisation (`d_i = theta beta^(u_i) / (Z n)`), any mask of transmissivity `p`
/// whose AC power obeys Parseval (flat masks exactly, random masks in expectation),
/// `n -> infinity`: `log2(1 + p^2 gamma_p) + p(1-p) gamma_p m / ln 2` with `m` the prior's AC
/// mean ([`prior_ac_mean`]). Every AC term is small, so only the mean of the spectrum counts;
/// the DC term keeps its full value. At `p = 1/2`, IID: (3.11); exponential decay, `Z = 1`:
/// (3.20).
///
/// Written as `p^2 gamma_p = p theta / (W/p + J)` and `p(1-p) gamma_p = `[`onoff_c`] so that it
/// stays finite as `p -> 0` with `W = 0` (where it tends to `theta m / (J ln 2)`).
pub fn parseval_total(p: f64, theta: f64, noise: &super::model::Noise, prior: &super::model::Prior) -> f64 {
    let dc = if p == 0.0 {
        0.0
    } else {
        p * theta / (noise.w / p + noise.j)
    };
    dc.ln_1p() / LN_2 + onoff_c(p, theta, noise) * prior_ac_mean(prior) / LN_2
}

/// Finite-`n` prediction of the per-pixel MI from an AC limit: `(n-1)/n` of the AC limit
/// `ac` plus the DC term's share `log2(1 + n p^2 gamma_p) / n` (the DC magnitude is `p n`).
pub fn finite_n_per_pixel(n: usize, p: f64, gamma_p: f64, ac: f64) -> f64 {
    let nf = n as f64;
    ac * (nf - 1.0) / nf + (gamma_p * p * p * nf).ln_1p() / LN_2 / nf
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::info::model::Normalisation;

    #[test]
    fn the_pinhole_series_is_the_large_n_box_mi() {
        use crate::info::model::{Model, Noise, Prior};
        // r = 1/4, gamma = 100: the finite-n MI of the box of n/4 cells approaches the series.
        let (s, tail) = pinhole_box_series(0.25, 100.0, 1_000_000);
        assert!(tail < 1e-4);
        let m = Model::new(100.0, Noise::new(1.0, 0.0).unwrap(), Prior::Iid, Normalisation::Total).unwrap();
        let a = crate::info::apertures::box_aperture(40_000, 10_000).unwrap();
        let v = crate::info::mi::mi_circulant(&a, &m).unwrap().mi_bits;
        assert!((v - s).abs() < 1e-3 * s, "{v} against {s}");
        // A half-open box kills every even frequency: only the odd terms remain.
        let (h, _) = pinhole_box_series(0.5, 1.0, 2001);
        let odd: f64 = (0..=1000)
            .map(|k| {
                let x = std::f64::consts::PI * (2 * k + 1) as f64;
                (1.0 + 1.0 / (x * x)).log2()
            })
            .sum();
        assert!((h - ((1.25f64).log2() + 2.0 * odd)).abs() < 1e-12);
    }

    #[test]
    fn eq_3_25_tends_to_eq_3_20_and_its_ac_sum_is_the_integral() {
        // Total normalisation: 2 sum_k log2(1 + gamma beta^(2k/n) / 4n) -> gamma (1 - beta) /
        // (4 ln 2 ln(1/beta)), the AC part of (3.20).
        let (gamma, beta) = (10.0, 0.1);
        let limit = (gamma / 4.0f64).ln_1p() / LN_2 + gamma * (1.0 - beta) / (4.0 * LN_2 * -beta.ln());
        let prior = crate::info::model::Prior::exp_decay(
            beta,
            crate::info::model::DecayExponent::TwoKOverN,
            crate::info::model::DecayNormaliser::One,
        )
        .unwrap();
        let v = flat_correlated_large_n(200_001, gamma, &prior, Normalisation::Total).unwrap();
        assert!((v - limit).abs() < 1e-4 * limit, "{v} against {limit}");
        // Per pixel the DC term carries gamma n / 4.
        let pp = flat_correlated_large_n(3, gamma, &prior, Normalisation::PerPixel).unwrap();
        let by_hand = ((1.0 + gamma * 3.0 / 4.0).log2()) + 2.0 * (1.0 + gamma * beta.powf(2.0 / 3.0) / 4.0).log2();
        assert!((pp - by_hand).abs() < 1e-12);
        // Even lengths have no flat 0/1 mask: refused, naming n.
        let e = flat_correlated_large_n(4, gamma, &prior, Normalisation::PerPixel).unwrap_err();
        assert!(e.to_string().contains("n = 4"), "{e}");
    }
}
