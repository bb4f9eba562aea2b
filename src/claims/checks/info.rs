//! Claims of seed 3.7 (Information group): pinhole and lens MI, lens against masks,
//! flat-mask limits (IID and correlated), random on-off and uniform limits, p*, and
//! the uniform-against-on-off comparison. Every number is computed here.

use crate::claims::params::Params;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::families::Family;
use crate::info::limits::*;
use crate::info::mi::mi_circulant;
use crate::info::model::{DecayExponent, DecayNormaliser, Model, Noise, Normalisation, Prior};
use crate::info::montecarlo::{mi_per_pixel, RandomMask};
use crate::info::quad::integrate;
use crate::info::InfoError;

fn ce(e: InfoError) -> ClaimError {
    ClaimError::Check(e.to_string())
}

fn iid(theta: f64, w: f64, j: f64, norm: Normalisation) -> Result<Model, ClaimError> {
    Model::new(theta, Noise::new(w, j).map_err(ce)?, Prior::Iid, norm).map_err(ce)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// Per-pixel MI averaged over the AC frequencies only (`k != 0`): the DC term's share
/// `log2(1 + s_0)/n` vanishes like `log(n)/n` and is reported separately.
fn ac_average(a: &[f64], model: &Model) -> Result<(f64, f64), ClaimError> {
    let s = crate::info::mi::frequency_snrs(a, model).map_err(ce)?;
    let n = s.len() as f64;
    let ac = s[1..].iter().map(|x| x.ln_1p()).sum::<f64>() / std::f64::consts::LN_2 / (n - 1.0);
    Ok((ac, s[0].ln_1p() / std::f64::consts::LN_2 / n))
}

/// Least-squares slope of `ln err` against `ln n` (errors below 1e-14 are left out).
fn rate(points: &[(f64, f64)]) -> f64 {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.1 > 1e-14)
        .map(|&(n, e)| (n.ln(), e.ln()))
        .collect();
    if pts.len() < 2 {
        return f64::NEG_INFINITY;
    }
    crate::stats::linear_fit(&pts).0
}

const CONDITIONS: [(f64, f64, f64); 4] = [(1.0, 1.0, 0.0), (100.0, 1.0, 1.0), (1e4, 1.0, 10.0), (1e-3, 1.0, 0.0)];

/// `pinhole-mi` (eq 3.10).
pub fn pinhole_mi(p: &Params) -> Result<Outcome, ClaimError> {
    let ns = p.u64_list("n")?;
    let mut worst = 0.0f64;
    for &n in &ns {
        let mut a = vec![0.0; n as usize];
        a[0] = 1.0;
        for (theta, w, j) in CONDITIONS {
            let exact = mi_circulant(&a, &iid(theta, w, j, Normalisation::Total)?)
                .map_err(ce)?
                .seed_bits;
            worst = worst.max(rel(exact, pinhole_total(n as usize, theta, w, j)));
        }
    }
    let v = if worst < 1e-10 {
        Verdict::Holds
    } else {
        Verdict::Refuted
    };
    Ok(Outcome::new(
        v,
        format!("(3.10) equals the exact pinhole MI (total normalisation) to {worst:.1e} relative"),
    )
    .with_evidence(vec![
        format!("exact FFT MI of the one-cell mask, d_i = theta/n, n in {ns:?}, (theta, W, J) in {CONDITIONS:?}"),
        "with d_i = theta (per pixel) the same mask gives n log2(1 + theta/(nW + J)) instead".into(),
    ]))
}

/// `lens-mi` (3.7.1): `I/n = log2(1 + theta/(W+J))` with `A = I`, `d_i = theta/n`.
pub fn lens_mi(p: &Params) -> Result<Outcome, ClaimError> {
    let ns = p.u64_list("n")?;
    let mut worst = 0.0f64;
    for &n in &ns {
        let n = n as usize;
        for (theta, w, j) in CONDITIONS {
            let m = iid(theta, w, j, Normalisation::Total)?;
            let q = crate::info::dense::scene_covariance(&m, n).map_err(ce)?;
            let dense = crate::info::dense::mi_dense_matrix(&nalgebra::DMatrix::identity(n, n), &q, (w + j) / n as f64)
                .map_err(ce)?;
            worst = worst.max(rel(dense / n as f64, lens_total_per_pixel(theta, w, j)));
        }
    }
    let v = if worst < 1e-10 {
        Verdict::Holds
    } else {
        Verdict::Refuted
    };
    Ok(Outcome::new(
        v,
        format!("dense log det with A = I matches log2(1 + theta/(W+J)) per pixel to {worst:.1e}"),
    )
    .with_evidence(vec![format!(
        "Cholesky log det, n in {ns:?}, (theta, W, J) in {CONDITIONS:?}; the lens passes all light (p = 1)"
    )]))
}

/// `lens-beats-masks`: no absorbing mask beats the lens.
pub fn lens_beats_masks(p: &Params) -> Result<Outcome, ClaimError> {
    let ns = p.u64_list("n")?;
    let samples = p.u64("samples")? as usize;
    let mut worst = 0.0f64;
    let mut count = 0;
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(p.u64_or("seed", 1)?);
    for &n in &ns {
        let n = n as usize;
        let mut masks: Vec<Vec<f64>> = Vec::new();
        for _ in 0..samples {
            masks.push(RandomMask::OnOff { p: 0.5 }.sample(n, &mut rng));
            masks.push(RandomMask::OnOff { p: 0.1 }.sample(n, &mut rng));
            masks.push(RandomMask::Uniform.sample(n, &mut rng));
        }
        let mut pin = vec![0.0; n];
        pin[0] = 1.0;
        masks.push(pin);
        masks.push(vec![1.0; n]);
        for (theta, w, j) in CONDITIONS {
            let m = iid(theta, w, j, Normalisation::Total)?;
            let lens = n as f64 * lens_total_per_pixel(theta, w, j);
            for a in &masks {
                worst = worst.max(mi_circulant(a, &m).map_err(ce)?.seed_bits / lens);
                count += 1;
            }
        }
    }
    let v = if worst <= 1.0 { Verdict::Holds } else { Verdict::Refuted };
    Ok(Outcome::new(v, format!("{count} mask/condition pairs: largest MI(mask)/MI(lens) = {worst:.4}"))
        .with_evidence(vec![
            "proof: |a_hat_k| <= sum a = pn, so each frequency's SNR theta |a_hat_k|^2/(n^2 (W+pJ)) <= theta p^2/(W+pJ) <= theta/(W+J), the lens's".into(),
            format!("numerically: random on-off (p = 0.5, 0.1), uniform, pinhole and open masks, n in {ns:?}"),
        ]))
}

/// `sf-limit-iid` (Prop 3.7.1).
pub fn sf_limit_iid(p: &Params) -> Result<Outcome, ClaimError> {
    let ns = p.u64_list("n")?;
    let mut ev = Vec::new();
    let mut ok = true;
    for (theta, w, j) in CONDITIONS {
        let mut line = format!("(theta, W, J) = ({theta}, {w}, {j}):");
        let g = theta / (w + 0.5 * j);
        let (mut tot, mut per) = (Vec::new(), Vec::new());
        for &n in &ns {
            let c = Family::PaleyZero
                .construct(n)
                .map_err(|e| ClaimError::Check(e.to_string()))?;
            let a: Vec<f64> = c.seq.iter().map(|&x| x as f64).collect();
            let total = mi_circulant(&a, &iid(theta, w, j, Normalisation::Total)?)
                .map_err(ce)?
                .seed_bits;
            let (ac, dc) = ac_average(&a, &iid(theta, w, j, Normalisation::PerPixel)?)?;
            let (et, ep) = (rel(total, flat_total(0.5, g)), rel(ac, flat_per_pixel(0.5, g)));
            line.push_str(&format!(
                " n={n}: total err {et:.2e}, per-pixel (AC) err {ep:.2e}, DC share {dc:.1e};"
            ));
            tot.push((n as f64, et));
            per.push((n as f64, ep));
        }
        // The total-normalisation error is O(gamma/n): fit its rate where n >= gamma.
        let asym: Vec<(f64, f64)> = tot.iter().copied().filter(|p| p.0 >= g).collect();
        let (rt, rp) = (rate(&asym), rate(&per));
        line.push_str(&format!(
            " error ~ n^{rt:.2} (total, over n >= gamma), n^{rp:.2} (per pixel)"
        ));
        ok &=
            rt < -0.8 && rp < -0.8 && tot.last().map_or(1.0, |x| x.1) < 0.05 && per.last().map_or(1.0, |x| x.1) < 0.01;
        ev.push(line);
    }
    ev.push("the printed limit log2(1 + gamma/4) + gamma/(4 ln 2) is the total-normalisation limit (d_i = theta/n, as the seed's proof assumes): the DC term gives log2(1 + gamma/4), the n - 1 AC terms gamma/(4 ln 2)".into());
    ev.push(
        "per pixel (d_i = theta) the limit of I/n is log2(1 + gamma/4), the DC term vanishing like log(n)/n".into(),
    );
    let v = if ok { Verdict::Holds } else { Verdict::Refuted };
    Ok(Outcome::new(
        v,
        "exact finite-n MI of Paley masks converges to both forms (total and per pixel)",
    )
    .with_evidence(ev))
}

/// `sf-limit-correlated` (eq 3.20, Remark 4).
pub fn sf_limit_correlated(p: &Params) -> Result<Outcome, ClaimError> {
    let n = p.u64("n")?;
    let c = Family::PaleyZero
        .construct(n)
        .map_err(|e| ClaimError::Check(e.to_string()))?;
    let a: Vec<f64> = c.seq.iter().map(|&x| x as f64).collect();
    let mut ev = Vec::new();
    let (mut worst_q, mut worst_n, mut worst_beta1) = (0.0f64, 0.0f64, 0.0f64);
    for beta in [0.01, 0.1, 0.5, 0.9] {
        for gamma in [0.1, 10.0, 1e4] {
            let prior = Prior::exp_decay(beta, DecayExponent::TwoKOverN, DecayNormaliser::One).map_err(ce)?;
            let m = Model::new(gamma, Noise::new(1.0, 0.0).map_err(ce)?, prior, Normalisation::PerPixel).map_err(ce)?;
            let closed = flat_correlated_per_pixel(gamma / 4.0, beta);
            let q = integrate(
                |u| (gamma / 4.0 * beta.powf(u)).ln_1p() / std::f64::consts::LN_2,
                0.0,
                1.0,
                1e-13,
            )
            .map_err(ce)?;
            worst_q = worst_q.max((closed - q.value).abs());
            let (ac, _) = ac_average(&a, &m)?;
            worst_n = worst_n.max(rel(ac, closed));
        }
    }
    for gamma in [0.1f64, 10.0, 1e4] {
        let iidv = (gamma / 4.0).ln_1p() / std::f64::consts::LN_2;
        worst_beta1 = worst_beta1.max(rel(flat_correlated_per_pixel(gamma / 4.0, 1.0 - 1e-5), iidv));
    }
    ev.push(format!(
        "dilogarithm closed form against quadrature of int_0^1 log2(1 + c beta^u) du: max abs difference {worst_q:.1e}"
    ));
    ev.push(format!("exact finite-n MI of the Paley mask averaged over its AC frequencies, n = {n}, exponential prior (u_k = 2k/n, Z = 1): max relative difference from the limit {worst_n:.2e} (the DC share vanishes like log(n)/n)"));
    ev.push(format!("Remark 4, beta -> 1: at beta = 1 - 1e-5 the correlated limit is within {worst_beta1:.1e} (relative) of the IID value log2(1 + gamma/4)"));
    // The printed (3.20) is the total-normalisation limit:
    // log2(1 + gamma/4) + gamma (1 - beta) / (4 ln 2 ln(1/beta)).
    let mut worst_printed = 0.0f64;
    for beta in [0.1, 0.5, 0.9] {
        for gamma in [0.1, 10.0] {
            let prior = Prior::exp_decay(beta, DecayExponent::TwoKOverN, DecayNormaliser::One).map_err(ce)?;
            let m = Model::new(gamma, Noise::new(1.0, 0.0).map_err(ce)?, prior, Normalisation::Total).map_err(ce)?;
            let total = mi_circulant(&a, &m).map_err(ce)?.seed_bits;
            let ln2 = std::f64::consts::LN_2;
            let printed = (gamma / 4.0).ln_1p() / ln2 + gamma * (1.0 - beta) / (4.0 * ln2 * (1.0 / beta).ln());
            worst_printed = worst_printed.max(rel(total, printed));
        }
    }
    ev.push(format!(
        "printed (3.20), total normalisation (d_i = theta beta^(u_i) / n): exact finite-n MI at n = {n} within {worst_printed:.2e} relative of log2(1 + gamma/4) + gamma (1 - beta)/(4 ln 2 ln(1/beta))"
    ));
    let v = if worst_q < 1e-10 && worst_n < 2e-2 && worst_beta1 < 1e-4 && worst_printed < 1e-2 {
        Verdict::Holds
    } else {
        Verdict::Refuted
    };
    Ok(Outcome::new(v, format!("closed form = quadrature ({worst_q:.0e}); finite n = {n} within {worst_n:.1e}; beta -> 1 gives the IID limit")).with_evidence(ev))
}

/// Shared Monte Carlo comparison of a printed and a corrected per-pixel limit.
fn mc_compare(
    mask: RandomMask,
    p_open: f64,
    ns: &[u64],
    samples: usize,
    seed: u64,
    limits: &dyn Fn(f64) -> (f64, f64),
) -> Result<(bool, bool, Vec<String>), ClaimError> {
    let (mut corrected_ok, mut printed_ok) = (true, true);
    let mut ev = Vec::new();
    for (theta, w, j) in [(1.0, 1.0, 0.0), (10.0, 1.0, 1.0), (100.0, 1.0, 0.0)] {
        let model = iid(theta, w, j, Normalisation::PerPixel)?;
        let gamma = theta / (w + p_open * j);
        let (corr, printed) = limits(gamma);
        for &n in ns {
            let e = mi_per_pixel(mask, n as usize, &model, samples, seed).map_err(ce)?;
            // Finite-n prediction: (n-1)/n of the AC limit plus the DC term's share.
            let dc = (gamma * p_open * p_open * n as f64).ln_1p() / std::f64::consts::LN_2 / n as f64;
            let pred = corr * (n as f64 - 1.0) / n as f64 + dc;
            let pred_printed = printed * (n as f64 - 1.0) / n as f64 + dc;
            let tol = e.half_width + 0.02 * corr;
            if n == *ns.last().unwrap_or(&n) {
                corrected_ok &= (e.mean - pred).abs() <= tol;
                printed_ok &= (e.mean - pred_printed).abs() <= tol;
            }
            ev.push(format!(
                "(theta, W, J) = ({theta}, {w}, {j}), n = {n}: Monte Carlo {:.5} +- {:.5} ({samples} masks); corrected limit {pred:.5}; as printed {pred_printed:.5}",
                e.mean, e.half_width
            ));
        }
    }
    Ok((corrected_ok, printed_ok, ev))
}

/// `random-onoff-limit` (Prop 3.7.2).
pub fn random_onoff_limit(p: &Params) -> Result<Outcome, ClaimError> {
    let ns = p.u64_list("n")?;
    let samples = p.u64("samples")? as usize;
    let seed = p.u64_or("seed", 1)?;
    let mut ev = Vec::new();
    let (mut c_ok, mut p_ok) = (true, true);
    for po in [0.5, 0.2] {
        let (c, pr, e) = mc_compare(RandomMask::OnOff { p: po }, po, &ns, samples, seed, &|g| {
            (onoff_per_pixel(po, g), onoff_per_pixel_as_printed(po, g))
        })?;
        c_ok &= c;
        p_ok &= pr;
        ev.push(format!("p = {po}:"));
        ev.extend(e);
    }
    ev.push("closed form E log2(1 + cE) = e^(1/c) E1(1/c) / ln 2, c = p(1-p) gamma_p, E ~ Exp(1); the density |x| e^(-x^2) has X^2 ~ Exp(1), so the printed alpha_p = p(1-p)/2 halves c".into());
    Ok(verdict_from(
        c_ok,
        p_ok,
        "alpha_p = p(1-p), not p(1-p)/2: E log2(1 + p(1-p) gamma_p X^2) with X of density |x| e^(-x^2)",
        ev,
    ))
}

/// `random-uniform-limit` (Prop 3.7.3, eqs 3.16-3.18).
pub fn random_uniform_limit(p: &Params) -> Result<Outcome, ClaimError> {
    let ns = p.u64_list("n")?;
    let samples = p.u64("samples")? as usize;
    let seed = p.u64_or("seed", 1)?;
    let (c_ok, p_ok, mut ev) = mc_compare(RandomMask::Uniform, 0.5, &ns, samples, seed, &|g| {
        (uniform_per_pixel(g), uniform_per_pixel_as_printed(g))
    })?;
    // (3.17): total normalisation.
    let n = *ns.last().unwrap_or(&1024) as usize;
    let mut worst = 0.0f64;
    for (theta, w, j) in [(1.0, 1.0, 0.0), (10.0, 1.0, 1.0)] {
        let e = mi_per_pixel(
            RandomMask::Uniform,
            n,
            &iid(theta, w, j, Normalisation::Total)?,
            samples,
            seed,
        )
        .map_err(ce)?;
        let g = theta / (w + 0.5 * j);
        let total = e.mean * n as f64;
        worst = worst.max(rel(total, uniform_total(g)));
        ev.push(format!("(3.17), total normalisation, (theta, W, J) = ({theta}, {w}, {j}), n = {n}: Monte Carlo total MI {total:.5}; log2(1 + gamma/4) + gamma/(12 ln 2) = {:.5}", uniform_total(g)));
    }
    ev.push(format!(
        "(3.17) matches the Monte Carlo total MI to {worst:.1e} relative (it carries the correct 1/12)"
    ));
    Ok(verdict_from(c_ok && worst < 0.05, p_ok, "the factor in (3.16) is 1/12 (the variance of U[0,1]), not 1/24; (3.17)-(3.18) hold in the total normalisation", ev))
}

fn verdict_from(corrected_ok: bool, printed_ok: bool, correction: &str, ev: Vec<String>) -> Outcome {
    if printed_ok {
        Outcome::new(Verdict::Holds, "Monte Carlo matches the printed limit").with_evidence(ev)
    } else if corrected_ok {
        Outcome::new(
            Verdict::HoldsCorrected,
            "Monte Carlo matches the corrected limit and rules out the printed one",
        )
        .with_correction(correction)
        .with_evidence(ev)
    } else {
        Outcome::new(Verdict::Refuted, "Monte Carlo matches neither form").with_evidence(ev)
    }
}

/// `pstar` (Remark 1, eqs 3.14-3.15).
pub fn pstar_claim(_p: &Params) -> Result<Outcome, ClaimError> {
    // Reference values from conventions.md section 3 (the closed form evaluated by the spec authors).
    let fixtures = [
        ((1.0, 1.0), 0.414214),
        ((1.0, 10.0), 0.231662),
        ((0.001, 1.0), 0.030639),
        ((1.0, 0.1), 0.488088),
    ];
    let mut ev = Vec::new();
    let mut ok = true;
    for ((w, j), want) in fixtures {
        let got = pstar(w, j).map_err(ce)?;
        // Independent check: maximise the limit MI over p by golden-section search.
        let theta = 10.0;
        let f = |p: f64| onoff_per_pixel(p, theta / (w + p * j));
        let argmax = crate::stats::golden_max(|p| Ok::<f64, std::convert::Infallible>(f(p)), 1e-9, 1.0 - 1e-9, 200)
            .unwrap_or(f64::NAN);
        ok &= (got - want).abs() < 5e-7 && (argmax - got).abs() < 1e-6;
        ev.push(format!(
            "(W, J) = ({w}, {j}): p* = {got:.6} (reference {want}); numerical argmax of the limit MI {argmax:.6}"
        ));
    }
    ok &= pstar(1.0, 0.0).map_err(ce)? == 0.5 && pstar(0.0, 1.0).map_err(ce)? == 0.0;
    let (a1, _) = pstar_approximations(1.0, 1e-3);
    let (_, a2) = pstar_approximations(1e-6, 1.0);
    let e1 = (a1 - pstar(1.0, 1e-3).map_err(ce)?).abs();
    let e2 = rel(a2, pstar(1e-6, 1.0).map_err(ce)?);
    ok &= e1 < 1e-6 && e2 < 2e-3;
    ev.push(format!("J = 0 gives 1/2; W = 0 gives 0; W >> J: 1/2 - J/(8W) off by {e1:.1e} at J/W = 1e-3; J >> W: sqrt(W/J) off by {e2:.1e} relative at W/J = 1e-6"));
    ev.push(
        "p* = (W/J)(sqrt(1 + J/W) - 1) = 1/(1 + sqrt(1 + J/W)); the second form avoids cancellation as J/W -> 0".into(),
    );
    Ok(Outcome::new(
        if ok { Verdict::Holds } else { Verdict::Refuted },
        "closed form, both approximations and the numerical argmax agree",
    )
    .with_evidence(ev))
}

/// `uniform-vs-onoff` (eq 3.19 and the high-SNR gap).
pub fn uniform_vs_onoff(_p: &Params) -> Result<Outcome, ClaimError> {
    let mut ev = Vec::new();
    for jw in [0.0, 1.0, 10.0] {
        // On-off beats uniform iff p(1-p)/(1 + p J/W) > 1/(12 (1 + J/(2W))) (both limits increase with c).
        let better = |p: f64| p * (1.0 - p) / (1.0 + p * jw) > 1.0 / (12.0 * (1.0 + 0.5 * jw));
        let grid: Vec<f64> = (1..100_000).map(|i| i as f64 / 100_000.0).collect();
        let inside: Vec<f64> = grid.iter().copied().filter(|&p| better(p)).collect();
        let (lo, hi) = (
            inside.first().copied().unwrap_or(f64::NAN),
            inside.last().copied().unwrap_or(f64::NAN),
        );
        ev.push(format!(
            "J/W = {jw}: random on-off beats random uniform for p in ({lo:.4}, {hi:.4}) (per pixel, every theta)"
        ));
    }
    ev.push(format!(
        "J = 0: the interval is exactly 1/2 -+ 1/sqrt(6) = ({:.4}, {:.4}), from p(1-p) > 1/12",
        0.5 - 1.0 / 6f64.sqrt(),
        0.5 + 1.0 / 6f64.sqrt()
    ));
    // The asymptote is approached like log(c)/c, so go far out.
    let gamma = 1e12;
    let gap = onoff_per_pixel(0.5, gamma) - uniform_per_pixel(gamma);
    let gap2 = flat_per_pixel(0.5, gamma) - onoff_per_pixel(0.5, gamma);
    ev.push(format!(
        "high SNR (gamma = 1e12): on-off(1/2) - uniform = {gap:.6} bits; log2 3 = {:.6}, log2 6 = {:.6}",
        gap_onoff_uniform(),
        6f64.log2()
    ));
    ev.push(format!(
        "high SNR (gamma = 1e12): flat - on-off(1/2) = {gap2:.6} bits; gamma_E / ln 2 = {:.6}",
        gap_flat_onoff()
    ));
    let ok3 = (gap - gap_onoff_uniform()).abs() < 1e-6;
    let ok6 = (gap - 6f64.log2()).abs() < 1e-6;
    let o = if ok6 {
        Outcome::new(Verdict::Holds, "the gap is log 6 as printed")
    } else if ok3 {
        Outcome::new(Verdict::HoldsCorrected, "on-off beats uniform on an interval around 1/2; the high-SNR gap is log2 3, not log 6")
            .with_correction("the high-SNR gap between random on-off (p = 1/2) and random uniform masks is log2 3 = 1.585 bits per pixel, not log 6 (the ratio of AC powers is (1/4)/(1/12) = 3; the printed 1/8 and 1/24 give the same ratio)")
    } else {
        Outcome::new(Verdict::Refuted, "the gap is neither log 3 nor log 6")
    };
    Ok(o.with_evidence(ev))
}

fn decay(beta: f64) -> Result<Prior, ClaimError> {
    Prior::exp_decay(beta, DecayExponent::TwoKOverN, DecayNormaliser::One).map_err(ce)
}

/// `random-onoff-correlated` (Lemma 3.7.1, eqs 3.22-3.24, Prop 3.7.4, Figs 3-12/3-13).
pub fn random_onoff_correlated(p: &Params) -> Result<Outcome, ClaimError> {
    use crate::info::expectation::onoff_expected_per_pixel;
    let ns = p.u64_list("n")?;
    let masks = p.u64_list("masks")?;
    let seed = p.u64_or("seed", 1)?;
    // Figs 3-12/3-13: J/W = 0 dB, theta/W = 30 dB.
    let (w, j, theta) = (1.0, 1.0, 1000.0);
    let ps: Vec<f64> = (1..10).map(|i| i as f64 / 10.0).collect();
    let (mut agree, mut total, mut worst_lim) = (0usize, 0usize, 0.0f64);
    let mut ev = vec![
        "per pixel, exponential-decay prior (u_k = 2k/n, Z = 1), J/W = 0 dB, theta/W = 30 dB; p = 0.1..0.9".to_string(),
    ];
    for (&n, &m) in ns.iter().zip(&masks) {
        for beta in [0.1, 0.5, 0.9] {
            let model = Model::new(
                theta,
                Noise::new(w, j).map_err(ce)?,
                decay(beta)?,
                Normalisation::PerPixel,
            )
            .map_err(ce)?;
            let mut line = format!("n = {n}, {m} masks, beta = {beta}:");
            for &pp in &ps {
                let mc = mi_per_pixel(RandomMask::OnOff { p: pp }, n as usize, &model, m as usize, seed).map_err(ce)?;
                let formula = onoff_expected_per_pixel(n as usize, pp, &model).map_err(ce)?;
                let lim = onoff_correlated_per_pixel(pp * (1.0 - pp) * theta / (w + pp * j), beta)
                    .map_err(ce)?
                    .value;
                total += 1;
                if (mc.mean - formula).abs() <= 3.0 * mc.half_width + 2e-3 * formula {
                    agree += 1;
                }
                worst_lim = worst_lim.max(rel(mc.mean, lim));
                if (pp * 10.0).round() as i32 % 2 == 1 {
                    line.push_str(&format!(
                        " p={pp:.1}: MC {:.4}+-{:.4}, (3.23) {formula:.4}, limit {lim:.4};",
                        mc.mean, mc.half_width
                    ));
                }
            }
            ev.push(line);
        }
    }
    ev.push(format!("(3.23) (exact DC term, chi-squared AC law) within 3 CI half-widths (+0.2%) of the simulation at {agree} of {total} points"));
    ev.push(format!("largest relative gap between the simulation and the n -> infinity limit (3.24): {worst_lim:.3} (the DC term and the finite spectrum)"));
    let v = if agree * 10 >= total * 9 {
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

/// `beta-raises-pstar` (Remark 5).
pub fn beta_raises_pstar(p: &Params) -> Result<Outcome, ClaimError> {
    use crate::info::expectation::onoff_pstar_finite;
    let ns = p.u64_list("n")?;
    let (w, j, theta) = (1.0, 1.0, 1000.0);
    let betas = [0.01, 0.1, 0.5, 0.9, 0.99];
    let mut ev = Vec::new();
    let mut monotone_everywhere = true;
    let mut spreads = Vec::new();
    for &n in &ns {
        let mut ps = Vec::new();
        for &b in &betas {
            let model =
                Model::new(theta, Noise::new(w, j).map_err(ce)?, decay(b)?, Normalisation::PerPixel).map_err(ce)?;
            ps.push(onoff_pstar_finite(n as usize, &model).map_err(ce)?);
        }
        // p* is resolved to about sqrt(2 eps_f / |f''|) ~ 3e-8 on the flat maximum: smaller
        // differences are ties, not reversals.
        let tol = 1e-7;
        let monotone = ps.windows(2).all(|x| x[0] >= x[1] - tol);
        monotone_everywhere &= monotone;
        spreads.push(ps[0] - ps[ps.len() - 1]);
        ev.push(format!(
            "n = {n}: p*(beta) for beta = {betas:?}: {:?} ({})",
            ps.iter().map(|x| format!("{x:.4}")).collect::<Vec<_>>(),
            if monotone {
                "lower beta, higher p*"
            } else {
                "not monotone"
            }
        ));
    }
    let limit = pstar(w, j).map_err(ce)?;
    ev.push("prior convention u_k = 2k/n, Z = 1 (conventions.md 4), per pixel, J/W = 0 dB, theta/W = 30 dB; the size of the finite-n effect depends on how fast the prior decays".into());
    ev.push(format!("n -> infinity: every AC term of the limit increases with c = p(1-p) gamma_p, so p* = (3.15) = {limit:.4} for every beta"));
    ev.push(format!("the finite-n effect comes from the DC term, whose weight falls like log(n)/n: spread of p* over beta {:?} for n = {ns:?}", spreads.iter().map(|s| format!("{s:.4}")).collect::<Vec<_>>()));
    let shrinking = spreads.windows(2).all(|x| x[1] <= x[0] + 1e-7) && spreads[0] > 1e-7;
    let o = if monotone_everywhere && shrinking {
        Outcome::new(Verdict::HoldsCorrected, "lower beta raises p* at finite n; the effect vanishes as n grows")
            .with_correction(format!("true at finite n only: in the n -> infinity limit p* = (W/J)(sqrt(1 + J/W) - 1) = {limit:.4} for every beta"))
    } else if monotone_everywhere {
        Outcome::new(Verdict::Holds, "lower beta raises p* at every n checked")
    } else {
        Outcome::new(Verdict::Refuted, "p* is not monotone in beta").with_correction(ev.join("; "))
    };
    Ok(o.with_evidence(ev))
}
