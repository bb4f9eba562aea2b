//! Claims of thesis 3.7 (information): pinhole and lens MI, lens against masks, flat-mask
//! limits (IID and correlated), random on-off and uniform limits, p*, uniform against on-off,
//! the correlated random on-off formula and Remark 5. Every number is computed here from the
//! library; every threshold comes from the claim file.

use super::{fmt_list, fmt_vals, rel, Rate};
use crate::claims::params::Check;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::families::Family;
use crate::info::expectation::{onoff_expected_per_pixel, onoff_pstar_finite};
use crate::info::limits::*;
use crate::info::mi::{frequency_snrs, mi_circulant};
use crate::info::model::{DecayExponent, DecayNormaliser, Model, Noise, Normalisation, Prior};
use crate::info::montecarlo::{mi_per_pixel, RandomMask};
use crate::info::quad::integrate;
use serde::Deserialize;
use std::f64::consts::LN_2;

fn model(theta: f64, w: f64, j: f64, prior: Prior, norm: Normalisation) -> Result<Model, ClaimError> {
    Ok(Model::new(theta, Noise::new(w, j)?, prior, norm)?)
}

/// The thesis' MI of a circulant mask in a normalisation: `I` (total) or `I/n` (per pixel),
/// the quantity each normalisation's formulas describe.
fn reported_mi(a: &[f64], m: &Model) -> Result<f64, ClaimError> {
    let v = mi_circulant(a, m)?;
    Ok(match m.normalisation {
        Normalisation::Total => v.mi_bits,
        Normalisation::PerPixel => v.mi_bits_per_pixel,
    })
}

pub(super) fn norm_name(n: Normalisation) -> &'static str {
    match n {
        Normalisation::Total => "total (d_i = theta/n, I)",
        Normalisation::PerPixel => "per pixel (d_i = theta, I/n)",
    }
}

/// A printed closed form checked against exact finite-n values: holds within `tolerance`, or
/// holds with a correction when the same formula matches after `theta -> n theta` (the other
/// normalisation), or is refuted.
fn printed_vs_exact(
    label: &str,
    worst_printed: (f64, String),
    worst_rescaled: (f64, String),
    tolerance: f64,
    norm: Normalisation,
    evidence: Vec<String>,
) -> Outcome {
    let (e, at) = worst_printed;
    let (er, at_r) = worst_rescaled;
    if e <= tolerance {
        Outcome::new(
            Verdict::Holds,
            format!(
                "{label} equals the exact MI, {}, to {e:.1e} relative (tolerance {tolerance:.0e})",
                norm_name(norm)
            ),
        )
        .with_evidence(evidence)
    } else if er <= tolerance {
        Outcome::new(
            Verdict::HoldsCorrected,
            format!("{label} is off by up to {:.3e} relative {}; after theta -> n theta it matches to {er:.1e}", e, norm_name(norm)),
        )
        .with_correction(format!(
            "{label} is the MI with d_i = theta/n; with {} it holds only after theta -> n theta (worst error as printed {e:.3e} at {at}; rescaled {er:.1e} at {at_r})",
            norm_name(norm)
        ))
        .with_evidence(evidence)
    } else {
        Outcome::new(
            Verdict::Refuted,
            format!("{label} misses the exact MI by {e:.3e} relative at {at}"),
        )
        .with_correction(format!(
            "worst relative error {e:.3e} at {at}; rescaled {er:.3e} at {at_r}"
        ))
        .with_evidence(evidence)
    }
}

/// The worst relative error, with where it occurs, of `printed(n, theta, W, J)` against the
/// exact value `exact(n, model)` over every `n` and condition, and of the same formula after
/// `theta -> n theta` (the other normalisation).
type Worst = (f64, String);
fn scan_printed(
    ns: &[u64],
    conditions: &[[f64; 3]],
    norm: Normalisation,
    exact: &dyn Fn(usize, &Model) -> Result<f64, ClaimError>,
    printed: &dyn Fn(usize, f64, f64, f64) -> f64,
) -> Result<(Worst, Worst), ClaimError> {
    let (mut worst, mut worst_r) = ((0.0f64, String::new()), (0.0f64, String::new()));
    for &n in ns {
        let n = n as usize;
        for &[theta, w, j] in conditions {
            let v = exact(n, &model(theta, w, j, Prior::Iid, norm)?)?;
            let at = format!("n = {n}, (theta, W, J) = ({theta}, {w}, {j})");
            let e = rel(v, printed(n, theta, w, j));
            let er = rel(v, printed(n, theta * n as f64, w, j));
            if e >= worst.0 {
                worst = (e, at.clone());
            }
            if er >= worst_r.0 {
                worst_r = (er, at);
            }
        }
    }
    Ok((worst, worst_r))
}

/// `pinhole-mi` (eq 3.10).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PinholeMi {
    n: Vec<u64>,
    conditions: Vec<[f64; 3]>,
    normalisation: Normalisation,
    tolerance: f64,
}

impl Check for PinholeMi {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let (worst, worst_r) = scan_printed(
            &self.n,
            &self.conditions,
            self.normalisation,
            &|n, m| {
                let mut a = vec![0.0; n];
                a[0] = 1.0;
                Ok(mi_circulant(&a, m)?.mi_bits)
            },
            &|n, theta, w, j| pinhole_total(n, theta, w, j),
        )?;
        let ev = vec![format!(
            "exact FFT MI of the one-cell mask, {}, n in {:?}, (theta, W, J) in {:?}: worst relative error of (3.10) {:.2e} at {}",
            norm_name(self.normalisation),
            self.n,
            self.conditions,
            worst.0,
            worst.1
        )];
        Ok(printed_vs_exact(
            "(3.10)",
            worst,
            worst_r,
            self.tolerance,
            self.normalisation,
            ev,
        ))
    }
}

/// `lens-mi` (3.7.1): `I/n = log2(1 + theta/(W+J))` with `A = I`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LensMi {
    n: Vec<u64>,
    conditions: Vec<[f64; 3]>,
    normalisation: Normalisation,
    tolerance: f64,
}

impl Check for LensMi {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let (worst, worst_r) = scan_printed(
            &self.n,
            &self.conditions,
            self.normalisation,
            &|n, m| {
                let q = crate::info::dense::scene_covariance(m, n)?;
                let eye = nalgebra::DMatrix::identity(n, n);
                Ok(crate::info::dense::mi_dense_matrix(&eye, &q, m.noise.power(1.0) / n as f64)? / n as f64)
            },
            &|_, theta, w, j| lens_total_per_pixel(theta, w, j),
        )?;
        let ev = vec![format!(
            "Cholesky log det with A = I (p = 1), {}, n in {:?}, (theta, W, J) in {:?}",
            norm_name(self.normalisation),
            self.n,
            self.conditions
        )];
        Ok(printed_vs_exact(
            "log2(1 + theta/(W+J)) per pixel",
            worst,
            worst_r,
            self.tolerance,
            self.normalisation,
            ev,
        ))
    }
}

/// `lens-beats-masks`: no absorbing mask beats the lens.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LensBeatsMasks {
    n: Vec<u64>,
    samples: u64,
    seed: u64,
    conditions: Vec<[f64; 3]>,
    random_p: Vec<f64>,
    normalisation: Normalisation,
}

impl Check for LensBeatsMasks {
    fn run(&self) -> Result<Outcome, ClaimError> {
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(self.seed);
        let (mut worst, mut count) = ((0.0f64, String::new()), 0usize);
        for &n in &self.n {
            let n = n as usize;
            let mut masks: Vec<(String, Vec<f64>)> = Vec::new();
            for s in 0..self.samples {
                for &p in &self.random_p {
                    masks.push((
                        format!("on-off p = {p} #{s}"),
                        RandomMask::OnOff { p }.sample(n, &mut rng),
                    ));
                }
                masks.push((format!("uniform #{s}"), RandomMask::Uniform.sample(n, &mut rng)));
            }
            masks.push(("pinhole".into(), crate::info::apertures::pinhole(n)?));
            masks.push(("open".into(), vec![1.0; n]));
            for &[theta, w, j] in &self.conditions {
                let m = model(theta, w, j, Prior::Iid, self.normalisation)?;
                // The lens: A = I, every eigenvalue 1, sigma^2 = (W + J)/n (p = 1).
                let lens: f64 = m
                    .scene_spectrum(n)?
                    .iter()
                    .map(|d| (d * n as f64 / (w + j)).ln_1p())
                    .sum::<f64>()
                    / LN_2;
                for (name, a) in &masks {
                    let r = mi_circulant(a, &m)?.mi_bits / lens;
                    if r > worst.0 {
                        worst = (r, format!("{name}, n = {n}, (theta, W, J) = ({theta}, {w}, {j})"));
                    }
                    count += 1;
                }
            }
        }
        let v = if worst.0 <= 1.0 {
            Verdict::Holds
        } else {
            Verdict::Refuted
        };
        Ok(
            Outcome::new(v, format!("{count} mask/condition pairs: largest MI(mask)/MI(lens) = {:.4} ({})", worst.0, worst.1))
                .with_evidence(vec![format!(
                    "{}: random on-off (p in {:?}), uniform, pinhole and open masks, n in {:?}, {} samples each; the lens (A = I) from its eigenvalues",
                    norm_name(self.normalisation),
                    self.random_p,
                    self.n,
                    self.samples
                )]),
        )
    }
}

/// Exact per-pixel MI of a mask averaged over its AC frequencies only (`k != 0`), and the DC
/// term's share `log2(1 + s_0)/n`.
fn ac_average(a: &[f64], m: &Model) -> Result<(f64, f64), ClaimError> {
    let s = frequency_snrs(a, m)?;
    let n = s.len() as f64;
    let ac = s[1..].iter().map(|x| x.ln_1p()).sum::<f64>() / LN_2 / (n - 1.0);
    Ok((ac, s[0].ln_1p() / LN_2 / n))
}

fn paley(n: u64) -> Result<Vec<f64>, ClaimError> {
    Ok(Family::PaleyZero.construct(n)?.seq.iter().map(|&x| x as f64).collect())
}

/// `sf-limit-iid` (Prop 3.7.1, eq 3.11).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SfLimitIid {
    n: Vec<u64>,
    conditions: Vec<[f64; 3]>,
    normalisation: Normalisation,
    rate_max: f64,
    final_tolerance: f64,
}

impl Check for SfLimitIid {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let mut ev = Vec::new();
        let (mut printed_ok, mut corrected_ok) = (true, true);
        let mut rates = Vec::new();
        for &[theta, w, j] in &self.conditions {
            let g = theta / (w + 0.5 * j);
            let m = model(theta, w, j, Prior::Iid, self.normalisation)?;
            // The printed limit is (3.11); the limit of the reading's own quantity is the
            // library's closed form for this normalisation.
            let printed = flat_total(0.5, g);
            let own = match self.normalisation {
                Normalisation::Total => flat_total(0.5, g),
                Normalisation::PerPixel => flat_per_pixel(0.5, g),
            };
            let (mut ep, mut eo) = (Vec::new(), Vec::new());
            let mut line = format!("(theta, W, J) = ({theta}, {w}, {j}), gamma = {g}:");
            for &n in &self.n {
                let a = paley(n)?;
                let v = match self.normalisation {
                    Normalisation::Total => reported_mi(&a, &m)?,
                    Normalisation::PerPixel => ac_average(&a, &m)?.0,
                };
                let (e1, e2) = (rel(v, printed), rel(v, own));
                line.push_str(&format!(
                    " n={n}: {v:.6} (err vs (3.11) {e1:.2e}, vs own limit {e2:.2e});"
                ));
                ep.push((n as f64, e1));
                eo.push((n as f64, e2));
            }
            // Errors are O(gamma/n): fit the rate where n >= gamma.
            let asym: Vec<(f64, f64)> = eo.iter().copied().filter(|p| p.0 >= g).collect();
            let r = Rate::fit(&asym);
            line.push_str(&format!(" error of the own limit ~ {}", r.describe()));
            let last = |v: &[(f64, f64)]| v.last().map_or(f64::INFINITY, |x| x.1);
            printed_ok &= last(&ep) <= self.final_tolerance && r.slope <= self.rate_max;
            corrected_ok &= last(&eo) <= self.final_tolerance && r.slope <= self.rate_max;
            rates.push(r.slope);
            ev.push(line);
        }
        let scope = norm_name(self.normalisation);
        let (v, s) = if printed_ok {
            (
                Verdict::Holds,
                format!(
                    "exact finite-n MI of Paley masks, {scope}, converges to (3.11) at rates n^{} ",
                    fmt_vals(&rates, 2)
                ),
            )
        } else if corrected_ok {
            (
                Verdict::HoldsCorrected,
                format!(
                    "{scope}: the exact MI converges to the library's own limit (rates n^{}), not to (3.11)",
                    fmt_vals(&rates, 2)
                ),
            )
        } else {
            (
                Verdict::Refuted,
                format!("{scope}: the exact MI converges to neither form"),
            )
        };
        let mut o = Outcome::new(v, s).with_evidence(ev);
        if v == Verdict::HoldsCorrected {
            let g = self.conditions[0][0] / (self.conditions[0][1] + 0.5 * self.conditions[0][2]);
            o = o.with_correction(format!(
                "{scope} the limit is log2(1 + gamma/4) (the DC term's share vanishes like log(n)/n): at gamma = {g} that is {:.6} bits, while (3.11) gives {:.6}",
                flat_per_pixel(0.5, g),
                flat_total(0.5, g)
            ));
        }
        Ok(o)
    }
}

/// `sf-limit-correlated` (eq 3.20, Remark 4).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SfLimitCorrelated {
    n: Vec<u64>,
    betas: Vec<f64>,
    gammas: Vec<f64>,
    normalisation: Normalisation,
    exponent: DecayExponent,
    z: DecayNormaliser,
    quadrature_tolerance: f64,
    finite_n_tolerance: f64,
    beta_to_one: f64,
    beta_to_one_tolerance: f64,
    /// Ambient and shot noise; each gamma is `theta / (W + J/2)`.
    w: f64,
    j: f64,
}

impl Check for SfLimitCorrelated {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let noise = Noise::new(self.w, self.j)?;
        let mut worst_q = 0.0f64;
        // The quadrature's own two-rule error estimate, reported beside the difference.
        let mut worst_q_estimate = 0.0f64;
        // Per n: the worst relative error against the own limit and against (3.20).
        let mut own_err: Vec<(f64, f64)> = Vec::new();
        let mut printed_err: Vec<(f64, f64, String)> = Vec::new();
        for &n in &self.n {
            let a = paley(n)?;
            let (mut wo, mut wp) = (0.0f64, (0.0f64, String::new()));
            for &beta in &self.betas {
                let prior = Prior::exp_decay(beta, self.exponent, self.z)?;
                for &gamma in &self.gammas {
                    // gamma_{1/2} = theta / (W + J/2) at the flat mask's p = 1/2 (to within its DC cell).
                    let m = Model::new(gamma * noise.power(0.5), noise, prior, self.normalisation)?;
                    let own = match self.normalisation {
                        Normalisation::PerPixel => {
                            let c = gamma / 4.0 / prior.z();
                            let closed = flat_correlated_per_pixel(c, beta);
                            let q = integrate(|u| (c * beta.powf(u)).ln_1p() / LN_2, 0.0, 1.0, 1e-13)?;
                            worst_q = worst_q.max((closed - q.value).abs());
                            worst_q_estimate = worst_q_estimate.max(q.error);
                            closed
                        }
                        Normalisation::Total => parseval_total(0.5, gamma, &noise, &prior),
                    };
                    let v = match self.normalisation {
                        Normalisation::Total => reported_mi(&a, &m)?,
                        Normalisation::PerPixel => ac_average(&a, &m)?.0,
                    };
                    wo = wo.max(rel(v, own));
                    // The printed (3.20): log2(1 + gamma/4) + gamma (1 - beta) / (4 ln 2 ln(1/beta)).
                    let printed = (gamma / 4.0).ln_1p() / LN_2 + gamma * (1.0 - beta) / (4.0 * LN_2 * -beta.ln());
                    let e = rel(v, printed);
                    if e > wp.0 {
                        wp = (e, format!("beta = {beta}, gamma = {gamma}"));
                    }
                }
            }
            own_err.push((n as f64, wo));
            printed_err.push((n as f64, wp.0, wp.1));
        }
        let mut worst_b1 = 0.0f64;
        for &gamma in &self.gammas {
            let iid = (gamma / 4.0).ln_1p() / LN_2;
            worst_b1 = worst_b1.max(rel(flat_correlated_per_pixel(gamma / 4.0, self.beta_to_one), iid));
        }
        let scope = norm_name(self.normalisation);
        let last_own = own_err.last().map_or(f64::INFINITY, |e| e.1);
        let last_printed = printed_err
            .last()
            .map_or((f64::INFINITY, String::new()), |e| (e.1, e.2.clone()));
        let rate = Rate::fit(&own_err);
        let ev = vec![
            format!(
                "Paley masks n = {:?}, exponential-decay prior ({}, Z {}), {scope}, beta in {:?}, gamma in {:?}",
                self.n, self.exponent, self.z, self.betas, self.gammas
            ),
            format!(
                "exact finite-n MI against the reading's own limit: max relative difference {} at n = {:?} (rate {})",
                fmt_vals(&own_err.iter().map(|e| e.1).collect::<Vec<_>>(), 6),
                self.n,
                rate.describe()
            ),
            format!(
                "printed (3.20) against the exact MI: max relative difference {} at n = {:?} (worst at {})",
                fmt_vals(&printed_err.iter().map(|e| e.1).collect::<Vec<_>>(), 6),
                self.n,
                last_printed.1
            ),
            format!("dilogarithm closed form against quadrature (per pixel only): max abs difference {worst_q:.1e} (quadrature error estimate at most {worst_q_estimate:.1e})"),
            format!(
                "Remark 4: at beta = {} the correlated per-pixel limit is within {worst_b1:.1e} (relative) of the IID value",
                self.beta_to_one
            ),
        ];
        let own_ok = last_own <= self.finite_n_tolerance && worst_q <= self.quadrature_tolerance;
        let remark4 = worst_b1 <= self.beta_to_one_tolerance;
        let printed_ok = last_printed.0 <= self.finite_n_tolerance;
        let n_max = self.n.last().copied().unwrap_or(0);
        let (v, s) = match (printed_ok, own_ok && remark4) {
            (true, true) => (
                Verdict::Holds,
                format!("{scope}: exact MI at n = {n_max} within {:.1e} of (3.20); Remark 4 to {worst_b1:.0e}", last_printed.0),
            ),
            (false, true) => (
                Verdict::HoldsCorrected,
                format!(
                    "{scope}: (3.20) misses the exact MI by {:.2e} at n = {n_max}; the reading's own limit matches to {last_own:.1e}",
                    last_printed.0
                ),
            ),
            _ => (
                Verdict::Refuted,
                format!(
                    "{scope}: neither (3.20) nor the own limit matches at n = {n_max} (errors {:.2e}, {last_own:.2e})",
                    last_printed.0
                ),
            ),
        };
        let mut o = Outcome::new(v, s).with_evidence(ev);
        if v == Verdict::HoldsCorrected {
            o = o.with_correction(match self.normalisation {
                Normalisation::PerPixel => format!(
                    "per pixel the limit is [Li2(-c beta) - Li2(-c)] / (ln(1/beta) ln 2) with c = gamma/(4Z) (matches to {last_own:.1e}); (3.20) is off by up to {:.1}% ({})",
                    100.0 * last_printed.0,
                    last_printed.1
                ),
                Normalisation::Total => format!(
                    "with Z {} the AC term of (3.20) carries the prior's AC mean (1 - beta)/(Z ln(1/beta)); as printed it is off by up to {:.1}% ({})",
                    self.z,
                    100.0 * last_printed.0,
                    last_printed.1
                ),
            });
        }
        Ok(o)
    }
}

/// Monte Carlo comparison of a printed and a corrected per-pixel limit, at the largest `n`.
struct McComparison {
    corrected_ok: bool,
    printed_ok: bool,
    evidence: Vec<String>,
}

fn mc_compare(
    mask: RandomMask,
    p_open: f64,
    c: &McCommon,
    limits: &dyn Fn(f64) -> (f64, f64),
) -> Result<McComparison, ClaimError> {
    let (mut corrected_ok, mut printed_ok) = (true, true);
    let mut evidence = Vec::new();
    for &[theta, w, j] in &c.conditions {
        let m = model(theta, w, j, Prior::Iid, c.normalisation)?;
        let gamma = theta / (w + p_open * j);
        let (corr, printed) = limits(gamma);
        for (i, &n) in c.n.iter().enumerate() {
            let e = mi_per_pixel(mask, n as usize, &m, c.samples as usize, c.seed)?;
            let pred = finite_n_per_pixel(n as usize, p_open, gamma, corr);
            let pred_printed = finite_n_per_pixel(n as usize, p_open, gamma, printed);
            let tol = e.half_width + c.relative_margin * corr;
            if i + 1 == c.n.len() {
                corrected_ok &= (e.mean - pred).abs() <= tol;
                printed_ok &= (e.mean - pred_printed).abs() <= tol;
            }
            evidence.push(format!(
                "(theta, W, J) = ({theta}, {w}, {j}), n = {n}: Monte Carlo {:.5} +- {:.5} ({} masks); corrected limit {pred:.5}; as printed {pred_printed:.5}",
                e.mean, e.half_width, c.samples
            ));
        }
    }
    Ok(McComparison {
        corrected_ok,
        printed_ok,
        evidence,
    })
}

/// Parameters shared by the Monte Carlo limit checks.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct McCommon {
    n: Vec<u64>,
    samples: u64,
    seed: u64,
    conditions: Vec<[f64; 3]>,
    relative_margin: f64,
    /// The normalisation of the limits compared (Props 3.7.2, 3.7.3 are per pixel).
    normalisation: Normalisation,
}

fn verdict_from(cmp: McComparison, what: &str, correction: String) -> Outcome {
    let o = if cmp.printed_ok {
        Outcome::new(Verdict::Holds, format!("Monte Carlo matches the printed {what}"))
    } else if cmp.corrected_ok {
        Outcome::new(
            Verdict::HoldsCorrected,
            format!("Monte Carlo matches the corrected {what} and rules out the printed one"),
        )
        .with_correction(correction)
    } else {
        Outcome::new(
            Verdict::Refuted,
            format!("Monte Carlo matches neither form of the {what}"),
        )
    };
    o.with_evidence(cmp.evidence)
}

/// `random-onoff-limit` (Prop 3.7.2).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomOnoffLimit {
    #[serde(flatten)]
    common: McCommon,
    p: Vec<f64>,
}

impl Check for RandomOnoffLimit {
    fn run(&self) -> Result<Outcome, ClaimError> {
        if self.common.normalisation != Normalisation::PerPixel {
            return Err(crate::claims::params::out_of_range(
                "normalisation",
                "the random on-off limit is a per-pixel statement",
            ));
        }
        let (mut c_ok, mut p_ok, mut ev) = (true, true, Vec::new());
        for &po in &self.p {
            let cmp = mc_compare(RandomMask::OnOff { p: po }, po, &self.common, &|g| {
                (onoff_per_pixel(po, g), onoff_per_pixel_as_printed(po, g))
            })?;
            c_ok &= cmp.corrected_ok;
            p_ok &= cmp.printed_ok;
            ev.push(format!("p = {po}:"));
            ev.extend(cmp.evidence);
        }
        let ratio = onoff_per_pixel(0.5, 1.0) / onoff_per_pixel_as_printed(0.5, 2.0);
        let cmp = McComparison {
            corrected_ok: c_ok,
            printed_ok: p_ok,
            evidence: ev,
        };
        Ok(verdict_from(
            cmp,
            "limit",
            format!(
                "the Monte Carlo mean follows E log2(1 + c X^2) with c = p(1-p) gamma_p, X of density |x| e^(-x^2): the printed alpha_p = p(1-p)/2 halves c (the printed form at 2 gamma equals the corrected one at gamma: ratio {ratio:.15})"
            ),
        ))
    }
}

/// `random-uniform-limit` (Prop 3.7.3, eqs 3.16-3.18).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomUniformLimit {
    #[serde(flatten)]
    common: McCommon,
    total_conditions: Vec<[f64; 3]>,
    total_tolerance: f64,
    /// The normalisation of the printed total form (3.17).
    total_form_normalisation: Normalisation,
}

impl Check for RandomUniformLimit {
    fn run(&self) -> Result<Outcome, ClaimError> {
        if self.common.normalisation != Normalisation::PerPixel || self.total_form_normalisation != Normalisation::Total
        {
            return Err(crate::claims::params::out_of_range(
                "normalisation, total_form_normalisation",
                "(3.16) is a per-pixel limit and (3.17) its total form: per-pixel and total",
            ));
        }
        let mut cmp = mc_compare(RandomMask::Uniform, 0.5, &self.common, &|g| {
            (uniform_per_pixel(g), uniform_per_pixel_as_printed(g))
        })?;
        // (3.17): total normalisation, at the largest n.
        let n = *self.common.n.last().unwrap_or(&1024) as usize;
        let mut worst = 0.0f64;
        for &[theta, w, j] in &self.total_conditions {
            let e = mi_per_pixel(
                RandomMask::Uniform,
                n,
                &model(theta, w, j, Prior::Iid, self.total_form_normalisation)?,
                self.common.samples as usize,
                self.common.seed,
            )?;
            let g = theta / (w + 0.5 * j);
            let total = e.mean * n as f64;
            worst = worst.max(rel(total, uniform_total(g)));
            cmp.evidence.push(format!(
                "(3.17), total normalisation, (theta, W, J) = ({theta}, {w}, {j}), n = {n}: Monte Carlo total MI {total:.5}; log2(1 + gamma/4) + gamma/(12 ln 2) = {:.5}",
                uniform_total(g)
            ));
        }
        cmp.evidence.push(format!(
            "(3.17) matches the Monte Carlo total MI to {worst:.1e} relative (tolerance {})",
            self.total_tolerance
        ));
        cmp.corrected_ok &= worst <= self.total_tolerance;
        let var = 1.0 / 12.0;
        Ok(verdict_from(
            cmp,
            "limit",
            format!(
                "the factor in (3.16) is the variance of U[0,1], {var:.6} = 1/{:.0}, not 1/24; (3.17)-(3.18) hold in the total normalisation (to {worst:.1e})",
                1.0 / var
            ),
        ))
    }
}

/// `pstar` (Remark 1, eqs 3.14-3.15).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pstar {
    /// `[W, J, p*]` reference values.
    fixtures: Vec<[f64; 3]>,
    fixture_tolerance: f64,
    argmax_tolerance: f64,
    argmax_theta: f64,
    approx_large_w: [f64; 3],
    approx_large_j: [f64; 3],
}

impl Check for Pstar {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let mut ev = Vec::new();
        let mut ok = true;
        let mut bad = Vec::new();
        for &[w, j, want] in &self.fixtures {
            let got = pstar(w, j)?;
            let theta = self.argmax_theta;
            let f = |p: f64| Ok::<f64, std::convert::Infallible>(onoff_per_pixel(p, theta / (w + p * j)));
            let argmax = crate::stats::golden_max(f, 1e-9, 1.0 - 1e-9, 200).unwrap_or(f64::NAN);
            let good = (got - want).abs() <= self.fixture_tolerance && (argmax - got).abs() <= self.argmax_tolerance;
            ok &= good;
            if !good {
                bad.push(format!(
                    "(W, J) = ({w}, {j}): p* = {got:.7}, reference {want}, argmax {argmax:.7}"
                ));
            }
            ev.push(format!(
                "(W, J) = ({w}, {j}): p* = {got:.6} (reference {want}); numerical argmax of the limit MI at theta = {theta}: {argmax:.6}"
            ));
        }
        let (j0, w0) = (pstar(1.0, 0.0)?, pstar(0.0, 1.0)?);
        let [w1, j1, tol1] = self.approx_large_w;
        let [w2, j2, tol2] = self.approx_large_j;
        let e1 = (pstar_approximations(w1, j1).0 - pstar(w1, j1)?).abs();
        let e2 = rel(pstar_approximations(w2, j2).1, pstar(w2, j2)?);
        ok &= e1 <= tol1 && e2 <= tol2;
        if e1 > tol1 || e2 > tol2 {
            bad.push(format!(
                "approximation errors {e1:.1e} and {e2:.1e} against tolerances {tol1:.0e} and {tol2:.0e}"
            ));
        }
        ev.push(format!(
            "J = 0 gives {j0}; W = 0 gives {w0}; 1/2 - J/(8W) off by {e1:.1e} at J/W = {:.0e} (tolerance {tol1:.0e}); sqrt(W/J) off by {e2:.1e} relative at W/J = {:.0e} (tolerance {tol2:.0e})",
            j1 / w1,
            w2 / j2
        ));
        let (v, s) = if ok {
            (
                Verdict::Holds,
                format!(
                    "closed form within {:.0e} of {} references and of the numerical argmax; both approximations within their tolerances",
                    self.fixture_tolerance,
                    self.fixtures.len()
                ),
            )
        } else {
            (
                Verdict::Refuted,
                format!("beyond the declared tolerances: {}", bad.join("; ")),
            )
        };
        Ok(Outcome::new(v, s).with_evidence(ev))
    }
}

/// `uniform-vs-onoff` (eq 3.19 and the high-SNR gap).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UniformVsOnoff {
    j_over_w: Vec<f64>,
    grid_points: u64,
    high_gamma: f64,
    printed_gap_ratio: f64,
    gap_tolerance: f64,
}

impl Check for UniformVsOnoff {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let mut ev = Vec::new();
        let mut intervals = Vec::new();
        for &jw in &self.j_over_w {
            // Per pixel both limits increase with their c, so on-off beats uniform exactly when
            // p(1-p)/(1 + p J/W) > (1/12)/(1 + J/(2W)).
            let better = |p: f64| onoff_per_pixel(p, 1.0 / (1.0 + p * jw)) > uniform_per_pixel(1.0 / (1.0 + 0.5 * jw));
            let g = self.grid_points;
            let inside: Vec<f64> = (1..g).map(|i| i as f64 / g as f64).filter(|&p| better(p)).collect();
            let (lo, hi) = (
                inside.first().copied().unwrap_or(f64::NAN),
                inside.last().copied().unwrap_or(f64::NAN),
            );
            let contiguous = inside.len() as f64 >= ((hi - lo) * g as f64).round() - 0.5;
            intervals.push((jw, lo, hi, contiguous));
            ev.push(format!(
                "J/W = {jw}: random on-off beats random uniform for p in ({lo:.4}, {hi:.4}) on a grid of {g} (one interval: {contiguous}); checked at gamma = 1"
            ));
        }
        let gamma = self.high_gamma;
        let gap = onoff_per_pixel(0.5, gamma) - uniform_per_pixel(gamma);
        let gap2 = flat_per_pixel(0.5, gamma) - onoff_per_pixel(0.5, gamma);
        let ratio = 2f64.powf(gap);
        ev.push(format!(
            "high SNR (gamma = {gamma:e}): on-off(1/2) - uniform = {gap:.6} bits, i.e. log2 of {ratio:.6}; the thesis prints log {}",
            self.printed_gap_ratio
        ));
        ev.push(format!(
            "high SNR (gamma = {gamma:e}): flat - on-off(1/2) = {gap2:.6} bits (gamma_E / ln 2 = {:.6})",
            gap_flat_onoff()
        ));
        let printed_ok = (gap - self.printed_gap_ratio.log2()).abs() <= self.gap_tolerance;
        let ac_ratio = (0.25f64 / (1.0 / 12.0)).log2();
        let corrected_ok = (gap - ac_ratio).abs() <= self.gap_tolerance;
        let inter = intervals
            .iter()
            .map(|(jw, lo, hi, _)| format!("J/W = {jw}: ({lo:.4}, {hi:.4})"))
            .collect::<Vec<_>>()
            .join(", ");
        let one_interval = intervals.iter().all(|i| i.3);
        let o = if printed_ok && one_interval {
            Outcome::new(
                Verdict::Holds,
                format!(
                    "on-off beats uniform for p in {inter}; the high-SNR gap is log {:.0} as printed",
                    self.printed_gap_ratio
                ),
            )
        } else if corrected_ok && one_interval {
            Outcome::new(
                Verdict::HoldsCorrected,
                format!("on-off beats uniform for p in {inter}; the high-SNR gap is {gap:.4} bits = log2 {ratio:.3}, not log {}", self.printed_gap_ratio),
            )
            .with_correction(format!(
                "the high-SNR gap between random on-off (p = 1/2) and random uniform masks is log2 {ratio:.4} = {gap:.4} bits per pixel, the log of the ratio of their AC powers (1/4)/(1/12), not log {}",
                self.printed_gap_ratio
            ))
        } else {
            Outcome::new(
                Verdict::Refuted,
                format!(
                    "the gap {gap:.4} bits is neither log {} nor the AC power ratio",
                    self.printed_gap_ratio
                ),
            )
        };
        Ok(o.with_evidence(ev))
    }
}

/// `random-onoff-correlated` (Lemma 3.7.1, eqs 3.22-3.24, Prop 3.7.4, Figs 3-12/3-13).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomOnoffCorrelated {
    n: Vec<u64>,
    masks: Vec<u64>,
    seed: u64,
    betas: Vec<f64>,
    p: Vec<f64>,
    /// `[W, J, theta]`.
    condition: [f64; 3],
    exponent: DecayExponent,
    z: DecayNormaliser,
    normalisation: Normalisation,
    half_widths: f64,
    relative_margin: f64,
    agreement_share: f64,
}

impl Check for RandomOnoffCorrelated {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let [w, j, theta] = self.condition;
        if self.normalisation != Normalisation::PerPixel {
            return Err(crate::claims::params::out_of_range(
                "normalisation",
                "the Monte Carlo, (3.23) and the limit (3.24) are compared per pixel: per-pixel",
            ));
        }
        let (mut agree, mut total, mut worst_lim) = (0usize, 0usize, 0.0f64);
        let mut ev = vec![format!(
            "per pixel, exponential-decay prior ({}, {}), W = {w}, J = {j}, theta = {theta}; p in {:?}",
            self.exponent, self.z, self.p
        )];
        for (&n, &m) in self.n.iter().zip(&self.masks) {
            for &beta in &self.betas {
                let prior = Prior::exp_decay(beta, self.exponent, self.z)?;
                let model = Model::new(theta, Noise::new(w, j)?, prior, self.normalisation)?;
                let mut line = format!("n = {n}, {m} masks, beta = {beta}:");
                for &pp in &self.p {
                    let mc = mi_per_pixel(RandomMask::OnOff { p: pp }, n as usize, &model, m as usize, self.seed)?;
                    let formula = onoff_expected_per_pixel(n as usize, pp, &model)?;
                    let c = pp * (1.0 - pp) * theta / (w + pp * j) / prior.z();
                    let lim = onoff_correlated_per_pixel(c, beta)?.value;
                    total += 1;
                    if (mc.mean - formula).abs() <= self.half_widths * mc.half_width + self.relative_margin * formula {
                        agree += 1;
                    }
                    worst_lim = worst_lim.max(rel(mc.mean, lim));
                    line.push_str(&format!(
                        " p={pp}: MC {:.4}+-{:.4}, (3.23) {formula:.4}, limit {lim:.4};",
                        mc.mean, mc.half_width
                    ));
                }
                ev.push(line);
            }
        }
        ev.push(format!(
            "(3.23) (exact DC term, chi-squared AC law) within {} CI half-widths (+{}%) of the simulation at {agree} of {total} points",
            self.half_widths,
            100.0 * self.relative_margin
        ));
        ev.push(format!(
            "largest relative gap between the simulation and the n -> infinity limit (3.24): {worst_lim:.3}"
        ));
        let v = if agree as f64 >= self.agreement_share * total as f64 {
            Verdict::Supported
        } else {
            Verdict::Refuted
        };
        Ok(Outcome::new(
            v,
            format!("simulation matches (3.23) at {agree}/{total} (n, beta, p) points"),
        )
        .with_evidence(ev))
    }
}

/// `beta-raises-pstar` (Remark 5).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BetaRaisesPstar {
    n: Vec<u64>,
    betas: Vec<f64>,
    /// `[W, J, theta]`.
    condition: [f64; 3],
    normalisation: Normalisation,
    exponent: DecayExponent,
    z: DecayNormaliser,
    tie: f64,
}

impl BetaRaisesPstar {
    /// The `n -> infinity` optimum under this reading: argmax over p of the reading's limit.
    fn limit_pstar(&self, prior: &Prior) -> Result<f64, ClaimError> {
        let [w, j, theta] = self.condition;
        let noise = Noise::new(w, j)?;
        let f = |p: f64| -> Result<f64, ClaimError> {
            Ok(match self.normalisation {
                Normalisation::Total => parseval_total(p, theta, &noise, prior),
                Normalisation::PerPixel => {
                    let beta = match *prior {
                        Prior::ExpDecay { beta, .. } => beta,
                        Prior::Iid => 1.0 - 1e-12,
                    };
                    onoff_correlated_per_pixel(p * (1.0 - p) * noise.gamma(theta, p) / prior.z(), beta)?.value
                }
            })
        };
        crate::stats::golden_max(f, 1e-6, 1.0 - 1e-6, 80)
    }
}

impl Check for BetaRaisesPstar {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let [w, j, theta] = self.condition;
        let mut ev = vec![format!(
            "{}, prior ({}, {}), W = {w}, J = {j}, theta = {theta}; finite-n p* maximises (3.23) (exact DC term); p* differences below {:.0e} are ties",
            norm_name(self.normalisation),
            self.exponent,
            self.z,
            self.tie
        )];
        let monotone = |ps: &[f64]| ps.windows(2).all(|x| x[0] >= x[1] - self.tie);
        let mut monotone_finite = true;
        let mut spreads = Vec::new();
        for &n in &self.n {
            let mut ps = Vec::new();
            for &b in &self.betas {
                let prior = Prior::exp_decay(b, self.exponent, self.z)?;
                let m = Model::new(theta, Noise::new(w, j)?, prior, self.normalisation)?;
                ps.push(onoff_pstar_finite(n as usize, &m)?);
            }
            let mono = monotone(&ps);
            monotone_finite &= mono;
            spreads.push(ps[0] - ps[ps.len() - 1]);
            ev.push(format!(
                "n = {n}: p* for beta = {:?}: {} (non-increasing in beta: {mono})",
                self.betas,
                fmt_vals(&ps, 4)
            ));
        }
        let mut lim = Vec::new();
        for &b in &self.betas {
            lim.push(self.limit_pstar(&Prior::exp_decay(b, self.exponent, self.z)?)?);
        }
        let lim_spread = lim[0] - lim[lim.len() - 1];
        let lim_mono = monotone(&lim);
        ev.push(format!(
            "n -> infinity: p* for beta = {:?}: {} (spread {lim_spread:.2e}; the finite-n spreads are {} for n = {:?})",
            self.betas,
            fmt_vals(&lim, 4),
            fmt_vals(&spreads, 4),
            self.n
        ));
        let limit_flat = lim_spread.abs() <= self.tie;
        let o = if monotone_finite && lim_mono && !limit_flat {
            Outcome::new(
                Verdict::Holds,
                format!(
                    "lower beta raises p* at every n and in the limit: p* from {:.4} (beta = {}) to {:.4} (beta = {})",
                    lim[0],
                    self.betas[0],
                    lim[lim.len() - 1],
                    self.betas[self.betas.len() - 1]
                ),
            )
        } else if monotone_finite && limit_flat {
            Outcome::new(
                Verdict::HoldsCorrected,
                format!(
                    "lower beta raises p* at finite n (spread {} for n = {:?}); in the limit p* = {:.4} for every beta",
                    fmt_vals(&spreads, 4),
                    self.n,
                    lim[0]
                ),
            )
            .with_correction(format!(
                "true at finite n only: in the n -> infinity limit p* = {:.4} for every beta checked (spread {lim_spread:.1e})",
                lim[0]
            ))
        } else {
            Outcome::new(
                Verdict::Refuted,
                format!("p* is not non-increasing in beta (finite n: {monotone_finite}; limit: {lim_mono})"),
            )
            .with_correction(fmt_list(&ev))
        };
        Ok(o.with_evidence(ev))
    }
}

/// Checker for `log-sin-integral` (thesis 3.13): the integral the pinhole limit "resembles",
/// `int log(sin^2 x + 1)`, said to have no closed form.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LogSinIntegral {
    /// The integral the text names: `a = 1` in `int_0^pi log(1 + a sin^2 x) dx`.
    named_a: f64,
    /// Further `a` at which the closed form is checked.
    a_values: Vec<f64>,
    /// Agreement asked of the closed form and the quadrature (relative).
    tolerance: f64,
}

impl Check for LogSinIntegral {
    fn run(&self) -> Result<Outcome, ClaimError> {
        use crate::info::special::log1p_sin2_period;
        let pi = std::f64::consts::PI;
        let mut rows = vec![];
        for &a in std::iter::once(&self.named_a).chain(&self.a_values) {
            if !(a > -1.0 && a.is_finite()) {
                return Err(crate::claims::params::out_of_range(
                    "a_values",
                    "every a must be finite and > -1",
                ));
            }
            let q = integrate(|x| (a * x.sin().powi(2)).ln_1p(), 0.0, pi, 1e-14)?;
            let c = log1p_sin2_period(a);
            rows.push((a, q.value, q.error, c, rel(c, q.value)));
        }
        let worst = rows.iter().map(|r| r.4.max(r.2 / r.1.abs())).fold(0.0, f64::max);
        if worst > self.tolerance {
            return Err(ClaimError::Check(format!(
                "the closed form and the quadrature differ by {worst:.1e} (relative), above {}",
                self.tolerance
            )));
        }
        let ev = rows
            .iter()
            .map(|r| {
                format!(
                    "a = {}: quadrature {:.15} (error estimate {:.1e}), closed form {:.15}, relative difference {:.1e}",
                    r.0, r.1, r.2, r.3, r.4
                )
            })
            .collect();
        let named = rows[0];
        Ok(Outcome::new(
            Verdict::Refuted,
            format!(
                "the integral has a closed form: int_0^pi log(1 + sin^2 x) dx = 2 pi log((1 + sqrt 2)/2) = {:.15}, equal to adaptive quadrature ({:.15}) to {:.1e}, and the same form holds at every a checked (worst {worst:.1e})",
                named.3, named.1, named.4
            ),
        )
        .with_correction(format!(
            "int_0^pi log(1 + a sin^2 x) dx = 2 pi log((1 + sqrt(1 + a))/2) for every a >= -1 (checked at a = {:?})",
            rows.iter().map(|r| r.0).collect::<Vec<_>>()
        ))
        .with_evidence(ev))
    }
}

/// Checker for `prior-resolution` (thesis 1.4.2): the exponential-decay prior describes one
/// continuous scene at every resolution.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PriorResolution {
    /// `(N, n)`: the fine grid and the coarse grid it is averaged to.
    grids: Vec<[u64; 2]>,
    betas: Vec<f64>,
    exponent: DecayExponent,
    /// The largest `|ln|` of the ratio of the coarse-grained to the coarse prior's spectrum
    /// (each relative to its DC term) still called the same scene.
    tolerance: f64,
}

impl Check for PriorResolution {
    fn run(&self) -> Result<Outcome, ClaimError> {
        use crate::info::spectrum::coarse_grained;
        let shape = |d: &[f64], k: usize| (d[k] / d[0]).ln();
        let (mut worst_own, mut worst_ref) = ((0.0f64, 0.0, 0, 0), 0.0f64);
        let mut ev = vec![];
        for &[big, n] in &self.grids {
            let (big, n) = (big as usize, n as usize);
            if n < 2 || big % n != 0 {
                return Err(crate::claims::params::out_of_range("grids", "n must divide N, n >= 2"));
            }
            for &beta in &self.betas {
                let prior = Prior::exp_decay(beta, self.exponent, DecayNormaliser::One)?;
                let coarse = coarse_grained(&prior.spectrum(big)?, big / n)?;
                let (own, referred) = (prior.spectrum(n)?, prior.spectrum_on_grid(n, big)?);
                let dev = |d: &[f64]| {
                    (1..=n / 2)
                        .map(|k| (shape(&coarse, k) - shape(d, k)).abs())
                        .fold(0.0, f64::max)
                };
                let (d_own, d_ref) = (dev(&own), dev(&referred));
                let nyq = n / 2;
                ev.push(format!(
                    "beta = {beta}, N = {big} averaged to n = {n}: at k = {nyq} the coarse-grained spectrum is {:.4} of its DC, the prior at n says {:.4} (largest |ln ratio| {d_own:.3}); with the exponent referred to the fine grid {:.4} ({d_ref:.3})",
                    shape(&coarse, nyq).exp(),
                    shape(&own, nyq).exp(),
                    shape(&referred, nyq).exp()
                ));
                if d_own > worst_own.0 {
                    worst_own = (d_own, beta, big, n);
                }
                worst_ref = worst_ref.max(d_ref);
            }
        }
        let (d, beta, big, n) = worst_own;
        let o = if d <= self.tolerance {
            Outcome::new(Verdict::Holds, format!("the coarse-grained fine prior matches the prior at the coarse n to |ln ratio| {d:.3} (tolerance {})", self.tolerance))
        } else {
            Outcome::new(
                Verdict::Refuted,
                format!(
                    "with the same beta at every n the prior is not one continuous scene: averaging the N = {big} prior (beta = {beta}) to n = {n} gives a spectrum up to e^{d:.2} = {:.1} times the n-pixel prior's (tolerance |ln ratio| {})",
                    d.exp(),
                    self.tolerance
                ),
            )
            .with_correction(format!(
                "one continuous scene needs the exponent referred to one grid, d_k = beta^(2k/N) at every n (umbra's scene prior does this); the coarse-grained spectrum then stays within |ln ratio| {worst_ref:.3} of it"
            ))
        };
        Ok(o.with_evidence(ev))
    }
}

/// Checker for `pstar-low-snr` (thesis 3.7.2, Remark 1, lines 2259-2263): at very low SNR, with
/// the noise not from the scene, letting in more light is better, through the scene's total
/// intensity (the DC term, which the limit (3.15) drops).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PstarLowSnr {
    ns: Vec<u64>,
    thetas: Vec<f64>,
    w: f64,
    js: Vec<f64>,
    normalisation: Normalisation,
    /// How far above the limit's p* counts as letting in more light.
    margin: f64,
}

impl Check for PstarLowSnr {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        self.ns
            .iter()
            .try_for_each(|&n| crate::claims::params::in_range("ns", n, 4, 1 << 16))
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let mut ev = vec![];
        let mut rows = vec![];
        for &j in &self.js {
            let limit = pstar(self.w, j)?;
            for &n in &self.ns {
                let ps: Vec<f64> = self
                    .thetas
                    .iter()
                    .map(|&theta| {
                        onoff_pstar_finite(
                            n as usize,
                            &Model::new(theta, Noise::new(self.w, j)?, Prior::Iid, self.normalisation)?,
                        )
                    })
                    .collect::<Result<_, crate::info::InfoError>>()?;
                // The largest theta of the grid at which p* is still above the limit's by the margin.
                let above = self
                    .thetas
                    .iter()
                    .zip(&ps)
                    .filter(|(_, &p)| p > limit + self.margin)
                    .map(|(&t, _)| t)
                    .fold(f64::NAN, f64::max);
                ev.push(format!(
                    "J = {j}, n = {n}: (3.15) gives p* = {limit:.4}; finite-n p* over theta {:?}: {}",
                    self.thetas,
                    fmt_vals(&ps, 4)
                ));
                rows.push((j, n, limit, ps[0], *ps.last().unwrap_or(&f64::NAN), above));
            }
        }
        let more_light = rows.iter().all(|r| r.3 > r.2 + self.margin);
        let settles = rows.iter().all(|r| (r.4 - r.2).abs() <= self.margin);
        let s = rows
            .iter()
            .map(|r| format!("J = {}, n = {}: p* = {:.3} at theta = {:e} against (3.15)'s {:.3}, above it up to theta = {:e}, {:.3} at theta = {:e}", r.0, r.1, r.3, self.thetas[0], r.2, r.5, r.4, self.thetas[self.thetas.len() - 1]))
            .collect::<Vec<_>>()
            .join("; ");
        let v = if more_light && settles {
            Verdict::Holds
        } else {
            Verdict::Refuted
        };
        Ok(Outcome::new(v, s).with_evidence(ev))
    }
}

/// Which redirecting apertures `lens-optimal-redirecting` ranges over.
#[derive(Deserialize, Clone, Copy, PartialEq, Eq, Debug)]
#[serde(rename_all = "kebab-case")]
pub enum Redirections {
    /// Circulant left-stochastic transfer matrices (the circulant framework of 3.7).
    Circulant,
    /// Every left-stochastic transfer matrix (3.21's framing), searched over binning lenses.
    General,
}

/// Checker for `lens-optimal-redirecting` (thesis 3.7.5, 3.21).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LensRedirect {
    transfer: Redirections,
    n: u64,
    /// Exponential-decay priors (convention `exponent`, normaliser `z`); the IID prior is always
    /// included.
    betas: Vec<f64>,
    exponent: DecayExponent,
    z: DecayNormaliser,
    /// `gamma = theta / W` values for the circulant search.
    gammas: Vec<f64>,
    samples: u64,
    seed: u64,
    /// Bin sizes `2..=max_bin` for the general search.
    max_bin: u64,
    /// The bisection bracket for the crossover SNR.
    bracket: [f64; 2],
    /// An MI gain over the lens below this (bits) is round-off.
    tol_bits: f64,
}

impl Check for LensRedirect {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        crate::claims::params::in_range("n", self.n, 2, 512)?;
        crate::claims::params::in_range("max_bin", self.max_bin, 2, self.n)
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        use crate::info::redirect::{circulant_margin, merge_crossover};
        let n = self.n as usize;
        let mut priors = vec![("IID".to_string(), nalgebra::DMatrix::identity(n, n))];
        for &b in &self.betas {
            let p = Prior::exp_decay(b, self.exponent, self.z)?;
            priors.push((
                format!("beta = {b}"),
                crate::info::dense::circulant_from_spectrum(&p.spectrum(n)?),
            ));
        }
        match self.transfer {
            Redirections::Circulant => {
                let mut worst = f64::NEG_INFINITY;
                let mut ev = vec![];
                for (name, q) in &priors {
                    for &g in &self.gammas {
                        let (m, lens) = circulant_margin(q, g, self.samples as usize, self.seed)?;
                        worst = worst.max(m);
                        ev.push(format!("{name}, theta/W = {g}: lens {lens:.4} bits; best of {} random circulant redirections {m:.4} bits relative to it", self.samples));
                    }
                }
                let cases = priors.len() * self.gammas.len();
                let (v, s) = if worst <= self.tol_bits {
                    (Verdict::Holds, format!("no circulant redirecting aperture beats the lens: over {} random circulant left-stochastic matrices at each of {cases} (prior, SNR) pairs, n = {n}, the best comes {:.3e} bits short of it", self.samples, -worst))
                } else {
                    (
                        Verdict::Refuted,
                        format!("a circulant redirecting aperture beats the lens by {worst:.3e} bits"),
                    )
                };
                Ok(Outcome::new(v, s).with_evidence(ev))
            }
            Redirections::General => {
                let mut found = vec![];
                let mut ev = vec![];
                for (name, q) in &priors {
                    for b in 2..=self.max_bin as usize {
                        let g = merge_crossover(q, b, self.bracket[0], self.bracket[1])?;
                        ev.push(format!(
                            "{name}, bins of {b}: {}",
                            g.map_or("the lens wins on the whole bracket".into(), |g| format!(
                                "binning beats the lens below theta/W = {g:.4}"
                            ))
                        ));
                        match (g, name == "IID") {
                            (Some(g), true) => {
                                return Err(ClaimError::Check(format!(
                                "binning beats the lens for an IID scene below {g}: contradicts Jensen's inequality"
                            )))
                            }
                            (Some(g), false) => found.push((name.clone(), b, g)),
                            _ => {}
                        }
                    }
                }
                let (v, s) = if found.is_empty() {
                    (
                        Verdict::Holds,
                        format!(
                            "no binning lens of 2..={} pixels beats the lens at any theta/W in {:?}, n = {n}",
                            self.max_bin, self.bracket
                        ),
                    )
                } else {
                    let (name, b, g) = found
                        .iter()
                        .max_by(|x, y| x.2.total_cmp(&y.2))
                        .ok_or_else(|| ClaimError::Check("no crossover".into()))?;
                    (
                        Verdict::Refuted,
                        format!("with a correlated scene a left-stochastic (non-circulant) aperture that merges adjacent pixels beats the lens at low SNR: {} of {} (prior, bin) pairs cross over, the latest for {name} with bins of {b} at theta/W = {g:.4}; for the IID scene the lens wins at every SNR", found.len(), (priors.len() - 1) * (self.max_bin as usize - 1)),
                    )
                };
                let out = Outcome::new(v, s).with_evidence(ev);
                Ok(if found.is_empty() {
                    out
                } else {
                    let g_min = found.iter().map(|f| f.2).fold(f64::INFINITY, f64::min);
                    out.with_correction(format!("the lens is MI-optimal among circulant redirecting apertures, and among all left-stochastic ones for an IID scene; with correlated scenes only above the crossover SNR (theta/W from {g_min:.4} to {:.4} here)", found.iter().map(|f| f.2).fold(0.0, f64::max)))
                })
            }
        }
    }
}

/// Checker for `flat-correlated-finite` (thesis 3.7.4, eq 3.25): the large-n MI of flat masks
/// under the exponential-decay prior against the exact finite-n MI of Paley masks.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlatCorrelatedFinite {
    n: Vec<u64>,
    betas: Vec<f64>,
    /// The exponential-decay prior's exponent convention and normaliser.
    exponent: DecayExponent,
    z: DecayNormaliser,
    gammas: Vec<f64>,
    normalisation: Normalisation,
    w: f64,
    j: f64,
    /// The largest relative error allowed at the largest n.
    tolerance: f64,
}

impl Check for FlatCorrelatedFinite {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        self.n
            .iter()
            .try_for_each(|&n| crate::claims::params::in_range("n", n, 3, 2_000_003))
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let noise = Noise::new(self.w, self.j)?;
        let mut per_n: Vec<(f64, f64, String)> = vec![];
        for &n in &self.n {
            let a = paley(n)?;
            let mut worst = (0.0f64, String::new());
            for &beta in &self.betas {
                let prior = Prior::exp_decay(beta, self.exponent, self.z)?;
                for &gamma in &self.gammas {
                    let m = Model::new(gamma * noise.power(0.5), noise, prior, self.normalisation)?;
                    let exact = mi_circulant(&a, &m)?.mi_bits;
                    let e = rel(
                        flat_correlated_large_n(n as usize, gamma, &prior, self.normalisation)?,
                        exact,
                    );
                    if e > worst.0 {
                        worst = (e, format!("beta = {beta}, gamma = {gamma}"));
                    }
                }
            }
            per_n.push((n as f64, worst.0, worst.1));
        }
        let rate = Rate::fit(&per_n.iter().map(|p| (p.0, p.1)).collect::<Vec<_>>());
        let last = per_n
            .last()
            .ok_or_else(|| ClaimError::Check("n: give at least one length".into()))?;
        let ev = per_n
            .iter()
            .map(|(n, e, at)| format!("n = {n}: worst relative error {e:.3e} (at {at})"))
            .collect();
        let shrinks = rate.interval.1 < 0.0;
        let (v, s) = if last.1 <= self.tolerance && shrinks {
            (
                Verdict::Holds,
                format!(
                    "(3.25) as reconstructed matches the exact MI of Paley masks to {:.2e} (relative) at n = {}, over beta in {:?} and gamma in {:?}; the error falls as {}",
                    last.1, last.0, self.betas, self.gammas, rate.describe()
                ),
            )
        } else {
            (
                Verdict::Refuted,
                format!(
                    "(3.25) as reconstructed is off by {:.2e} (relative, at {}) at n = {}; the error goes as {}",
                    last.1,
                    last.2,
                    last.0,
                    rate.describe()
                ),
            )
        };
        Ok(Outcome::new(v, s).with_evidence(ev))
    }
}

/// Checker for `pinhole-limit-series` (thesis 3.13, lines 3163-3165): the `n -> infinity` limit of
/// the circulant pinhole's MI.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PinholeLimitSeries {
    /// Open fractions as `[numerator, denominator]`.
    rs: Vec<[u64; 2]>,
    gammas: Vec<f64>,
    w: f64,
    j: f64,
    /// Lengths (each a multiple of every denominator).
    ns: Vec<u64>,
    terms: u64,
    /// Largest relative distance from the series allowed at the largest n.
    tolerance: f64,
    /// The formula's normalisation; the series is the limit of the total one only.
    normalisation: Normalisation,
}

impl Check for PinholeLimitSeries {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        if self.normalisation != Normalisation::Total {
            return Err(crate::claims::params::out_of_range("normalisation", "the series is the n -> infinity limit of the total normalisation (d_j carries theta/n); per pixel the MI grows without bound: accepted \"total\""));
        }
        crate::claims::params::in_range("terms", self.terms, 10, 100_000_000)?;
        for &n in &self.ns {
            crate::claims::params::in_range("ns", n, 2, 10_000_000)?;
            if let Some(r) = self
                .rs
                .iter()
                .find(|r| r[1] == 0 || r[0] == 0 || r[0] > r[1] || n % r[1] != 0)
            {
                return Err(crate::claims::params::out_of_range(
                    "ns",
                    format!(
                        "n = {n} must be a multiple of the denominator of r = {}/{} (0 < r <= 1)",
                        r[0], r[1]
                    ),
                ));
            }
        }
        Ok(())
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        use crate::info::apertures::box_aperture;
        let noise = Noise::new(self.w, self.j)?;
        let mut per_n = vec![];
        let mut ev = vec![];
        let mut worst_tail = 0.0f64;
        // The series depends on (r, gamma) only: once each.
        let mut series = std::collections::HashMap::new();
        for &[a, b] in &self.rs {
            for (g, &gamma) in self.gammas.iter().enumerate() {
                series.insert(
                    (a, b, g),
                    pinhole_box_series(a as f64 / b as f64, gamma, self.terms as usize),
                );
            }
        }
        for &n in &self.ns {
            let mut worst = (0.0f64, String::new());
            for &[a, b] in &self.rs {
                let r = a as f64 / b as f64;
                let mask = box_aperture(n as usize, (n * a / b) as usize)?;
                for (g, &gamma) in self.gammas.iter().enumerate() {
                    let m = Model::new(gamma * noise.power(r), noise, Prior::Iid, self.normalisation)?;
                    let (s, tail) = series[&(a, b, g)];
                    worst_tail = worst_tail.max(tail / s);
                    let e = rel(mi_circulant(&mask, &m)?.mi_bits, s);
                    if e > worst.0 {
                        worst = (e, format!("r = {a}/{b}, gamma = {gamma}"));
                    }
                    if n == self.ns[self.ns.len() - 1] {
                        ev.push(format!(
                            "r = {a}/{b}, gamma = {gamma}: series {s:.6} bits (tail below {tail:.1e}); n = {n}: {:.6}",
                            mi_circulant(&mask, &m)?.mi_bits
                        ));
                    }
                }
            }
            ev.push(format!(
                "n = {n}: worst relative distance from the series {:.3e} (at {})",
                worst.0, worst.1
            ));
            per_n.push((n as f64, worst.0));
        }
        let rate = Rate::fit(&per_n);
        let last = per_n[per_n.len() - 1];
        let o = if last.1 <= self.tolerance && rate.interval.1 < 0.0 {
            Outcome::new(
                Verdict::HoldsCorrected,
                format!(
                    "the pinhole's MI has a finite n -> infinity limit, but it is a series over the integer frequencies, not an integral over a period: the exact finite-n MI of boxes of open fraction {:?} approaches S = log2(1 + gamma r^2) + 2 sum_j log2(1 + gamma sin^2(pi j r)/(pi j)^2) to {:.2e} (relative) at n = {}, the distance falling as {}",
                    self.rs.iter().map(|r| format!("{}/{}", r[0], r[1])).collect::<Vec<_>>(),
                    last.1,
                    last.0,
                    rate.describe()
                ),
            )
            .with_correction(format!("lim I = S (truncated at {} terms, tail below {:.1e} of S)", self.terms, worst_tail))
        } else {
            Outcome::new(
                Verdict::Refuted,
                format!(
                    "the finite-n MI does not approach the series: {:.2e} at n = {}, rate {}",
                    last.1,
                    last.0,
                    rate.describe()
                ),
            )
        };
        Ok(o.with_evidence(ev))
    }
}
