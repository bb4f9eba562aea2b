//! Claim `szego-parter` (seed 3.14): Avram-Parter for Toeplitz transfer matrices, checked for
//! fixed symbols against closed forms and quadrature, then tested on the seed's {0, 1/n} mask
//! families, whose coefficients change with n.

use crate::claims::params::Params;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::info::toeplitz::{parter_limit, parter_trapezoid, singular_values, szego_mean, toeplitz_from_symbol};
use crate::info::InfoError;
use crate::stats::linear_fit;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn ce(e: InfoError) -> ClaimError {
    ClaimError::Check(e.to_string())
}

/// `(|error|, n)` pairs to a log-log slope (the convergence rate exponent).
fn rate(errs: &[(usize, f64)]) -> f64 {
    let pts: Vec<(f64, f64)> = errs
        .iter()
        .filter(|e| e.1 > 0.0)
        .map(|&(n, e)| ((n as f64).ln(), e.ln()))
        .collect();
    if pts.len() < 2 {
        return f64::NEG_INFINITY;
    }
    linear_fit(&pts).0
}

/// The seed's mask families at resolution `n`, as Toeplitz coefficients `(k, t_k)` with 0/1
/// entries (`A = T / n`, so the model's entries are 0 or 1/n).
fn family(name: &str, n: usize, seed: u64) -> Vec<(i64, f64)> {
    match name {
        // A non-repeating box (wide pinhole) of n/4 open cells.
        "box" => (0..(n / 4).max(1) as i64).map(|k| (k, 1.0)).collect(),
        // A non-repeating random on-off mask of length 2n - 1.
        _ => {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(n as u64);
            (-(n as i64) + 1..n as i64)
                .filter(|_| rng.random::<f64>() < 0.5)
                .map(|k| (k, 1.0))
                .collect()
        }
    }
}

/// Checker for `szego-parter`.
pub fn szego_parter(p: &Params) -> Result<Outcome, ClaimError> {
    let ns: Vec<usize> = p.u64_list("n")?.into_iter().map(|x| x as usize).collect();
    let gamma = p.f64("gamma")?;
    let mut ev = vec![];
    // Fixed symbols: (1) 1 - rho e^{if} with a closed form, (2) a fixed 0/1 window 1110100.
    let rho = 0.7;
    let f = |s: f64| (gamma * s * s).ln_1p();
    let co1 = [(0i64, 1.0), (1, -rho)];
    let (a, b) = (1.0 + gamma * (1.0 + rho * rho), 2.0 * gamma * rho);
    let closed = ((a + (a * a - b * b).sqrt()) / 2.0).ln();
    let q1 = parter_limit(&co1, f, 1e-12).map_err(ce)?;
    let co2: Vec<(i64, f64)> = [1.0, 1.0, 1.0, 0.0, 1.0, 0.0, 0.0]
        .iter()
        .enumerate()
        .map(|(k, &c)| (k as i64, c))
        .collect();
    let q2 = parter_limit(&co2, f, 1e-12).map_err(ce)?;
    let q2t = parter_trapezoid(&co2, f, 1 << 14);
    ev.push(format!(
        "fixed symbol 1 - {rho} e^(if), F(s) = ln(1 + {gamma} s^2): closed form {closed:.12}, quadrature {:.12} (two-rule error {:.1e})",
        q1.value, q1.error
    ));
    ev.push(format!(
        "fixed 0/1 symbol 1110100: quadrature {:.12} (error {:.1e}), trapezoid on 2^14 points {q2t:.12}",
        q2.value, q2.error
    ));
    let (mut e1, mut e2) = (vec![], vec![]);
    for &n in &ns {
        let s1 = szego_mean(&singular_values(&toeplitz_from_symbol(&co1, n).map_err(ce)?), f);
        let s2 = szego_mean(&singular_values(&toeplitz_from_symbol(&co2, n).map_err(ce)?), f);
        e1.push((n, (s1 - closed).abs()));
        e2.push((n, (s2 - q2.value).abs()));
        ev.push(format!(
            "n = {n}: |(1/n) sum F(s_j) - limit| = {:.3e} (symbol 1), {:.3e} (symbol 2)",
            (s1 - closed).abs(),
            (s2 - q2.value).abs()
        ));
    }
    let (r1, r2) = (rate(&e1), rate(&e2));
    ev.push(format!(
        "fixed symbols converge at rate n^{r1:.2} and n^{r2:.2} (log-log slope of the error)"
    ));
    let fixed_ok = (q1.value - closed).abs() < 1e-9
        && (q2.value - q2t).abs() < 1e-9
        && r1 < -0.5
        && r2 < -0.5
        && e1.last().is_some_and(|e| e.1 < 0.05)
        && e2.last().is_some_and(|e| e.1 < 0.05);
    // The seed's families: entries 0 or 1/n, so the coefficients t_k = 1/n change with n and
    // the literal limit symbol lim sum t_k e^{ikf} is 0 away from f = 0.
    let g = |n: usize| move |s: f64| (gamma * s * s / n as f64).ln_1p();
    let mut gaps: Vec<(String, Vec<(usize, f64)>)> = vec![];
    for name in ["box", "random"] {
        let mut rows = vec![];
        for &n in &ns {
            let co = family(name, n, 7);
            let t = toeplitz_from_symbol(&co, n).map_err(ce)?;
            let lhs = szego_mean(&singular_values(&t), g(n));
            // Predicted by the n-dependent symbol b_n(f) = sum t_k e^{ikf} (degree < 2n):
            // trapezoid on 16n and 32n points bounds its own error.
            let (r16, r32) = (parter_trapezoid(&co, g(n), 16 * n), parter_trapezoid(&co, g(n), 32 * n));
            let sup_far = (0..=64)
                .map(|i| std::f64::consts::PI * (0.25 + 0.75 * i as f64 / 64.0))
                .map(|x| crate::info::toeplitz::symbol_abs(&co, x) / n as f64)
                .fold(0.0, f64::max);
            let gap = (lhs - r32).abs() / r32.abs().max(1e-300);
            ev.push(format!(
                "{name}, n = {n}: (1/n) sum F_n(s_j) = {lhs:.6}, n-dependent symbol integral {r32:.6} (rule error {:.1e}), relative gap {:.2}%; sup over f in [pi/4, pi] of |sum (t_k/n) e^(ikf)| = {sup_far:.2e}",
                (r16 - r32).abs(),
                100.0 * gap
            ));
            rows.push((n, gap));
        }
        gaps.push((name.to_string(), rows));
    }
    let mut worst_last = 0.0f64;
    let mut summary_parts = vec![];
    for (name, rows) in &gaps {
        let last = rows.last().map_or(f64::NAN, |r| r.1);
        worst_last = worst_last.max(last);
        summary_parts.push(format!(
            "{name} {:.2}% at n = {} (rate n^{:.2})",
            100.0 * last,
            ns[ns.len() - 1],
            rate(rows)
        ));
    }
    let families_converge = gaps.iter().all(|(_, rows)| rate(rows) < -0.3) && worst_last < 0.05;
    ev.push(
        "the theorem needs coefficients t_k fixed as n grows; the seed's families have t_k = 1/n on supports growing with n, so their literal limit symbol is 0 for every f != 0 (last column above) and the theorem's right side would be F(0) = 0: the condition sum |t_k| <= 2 the seed cites is not the theorem's hypothesis".into(),
    );
    let (v, summary) = if !fixed_ok {
        (
            Verdict::Refuted,
            format!("fixed symbols do not converge as stated (rates {r1:.2}, {r2:.2})"),
        )
    } else if families_converge {
        (
            Verdict::HoldsCorrected,
            format!(
                "holds for fixed symbols (rates n^{r1:.2}, n^{r2:.2}); the seed's families break the hypothesis, yet the n-dependent symbol predicts the MI per pixel: gaps {}",
                summary_parts.join(", ")
            ),
        )
    } else {
        (
            Verdict::Refuted,
            format!(
                "holds for fixed symbols (rates n^{r1:.2}, n^{r2:.2}); for the seed's {{0, 1/n}} families the hypothesis fails and so does the conclusion: MI per pixel misses the integral of their own symbol by {} and the gap does not shrink",
                summary_parts.join(", ")
            ),
        )
    };
    let mut o = Outcome::new(v, summary).with_evidence(ev);
    if v == Verdict::HoldsCorrected {
        o = o.with_correction(
            "the theorem applies to fixed symbols only; for {0, 1/n} families use the n-dependent symbol b_n(f) = sum_k t_k e^(ikf) of the 0/1 mask with F_n(s) = log(1 + gamma s^2 / n), which matches to the gaps shown (an empirical statement, not the theorem)",
        );
    }
    Ok(o)
}
