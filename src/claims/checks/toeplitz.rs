//! Claim `szego-parter` (thesis 3.14): Avram-Parter for Toeplitz transfer matrices, checked for
//! fixed symbols against closed forms and quadrature, then tested on the thesis' {0, 1/n} mask
//! families, whose coefficients change with n.

use super::Rate;
use crate::claims::params::Check;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::info::toeplitz::*;
use serde::Deserialize;

/// How the gap between the MI per pixel and the symbol integral is measured.
#[derive(Debug, Clone, Copy, Deserialize, serde::Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Gap {
    /// `|mean - integral| / |integral|`.
    Relative,
    /// `|mean - integral|`.
    Absolute,
}

/// Checker for `szego-parter`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SzegoParter {
    n: Vec<u64>,
    gamma: f64,
    rho: f64,
    window: Vec<f64>,
    box_fraction: f64,
    random_p: f64,
    seed: u64,
    gap: Gap,
    rule_tolerance: f64,
    /// A gap "shrinks" when the upper end of its rate's 95% interval is below this exponent.
    shrink_rate: f64,
    /// Window (number of consecutive n) of the rates reported over sub-ranges.
    window_points: u64,
}

impl Check for SzegoParter {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let ns: Vec<usize> = self.n.iter().map(|&x| x as usize).collect();
        let gamma = self.gamma;
        let mut ev = vec![];
        // Fixed symbols: 1 - rho e^{if} (closed form) and a fixed 0/1 window.
        let f = |s: f64| (gamma * s * s).ln_1p();
        let rho = self.rho;
        let co1 = [(0i64, 1.0), (1, -rho)];
        let (a, b) = (1.0 + gamma * (1.0 + rho * rho), 2.0 * gamma * rho);
        let closed = ((a + (a * a - b * b).sqrt()) / 2.0).ln();
        let q1 = parter_limit(&co1, f, 1e-12)?;
        let co2: Vec<(i64, f64)> = self.window.iter().enumerate().map(|(k, &c)| (k as i64, c)).collect();
        let q2 = parter_limit(&co2, f, 1e-12)?;
        let q2t = parter_trapezoid(&co2, f, 1 << 14);
        ev.push(format!(
            "fixed symbol 1 - {rho} e^(if), F(s) = ln(1 + {gamma} s^2): closed form {closed:.12}, quadrature {:.12} (two-rule error {:.1e})",
            q1.value, q1.error
        ));
        ev.push(format!(
            "fixed 0/1 symbol {:?}: quadrature {:.12} (error {:.1e}), trapezoid on 2^14 points {q2t:.12}",
            self.window, q2.value, q2.error
        ));
        let (mut e1, mut e2) = (vec![], vec![]);
        for &n in &ns {
            let s1 = szego_mean(&singular_values(&toeplitz_from_symbol(&co1, n)?), f);
            let s2 = szego_mean(&singular_values(&toeplitz_from_symbol(&co2, n)?), f);
            e1.push((n as f64, (s1 - closed).abs()));
            e2.push((n as f64, (s2 - q2.value).abs()));
        }
        let (r1, r2) = (Rate::fit(&e1), Rate::fit(&e2));
        ev.push(format!(
            "fixed symbols: |(1/n) sum F(s_j) - limit| at n = {ns:?}: {:?} and {:?}; rates {} and {}",
            e1.iter().map(|e| format!("{:.2e}", e.1)).collect::<Vec<_>>(),
            e2.iter().map(|e| format!("{:.2e}", e.1)).collect::<Vec<_>>(),
            r1.describe(),
            r2.describe()
        ));
        let rules_agree =
            (q1.value - closed).abs() <= self.rule_tolerance && (q2.value - q2t).abs() <= self.rule_tolerance;
        let fixed_ok = rules_agree && r1.interval.1 < self.shrink_rate && r2.interval.1 < self.shrink_rate;
        // The thesis' families: entries 0 or 1/n, so t_k = 1/n changes with n and the literal
        // limit symbol is 0 away from f = 0.
        let g = |n: usize| move |s: f64| (gamma * s * s / n as f64).ln_1p();
        let mut fams = vec![];
        for name in ["box", "random"] {
            let mut rows = vec![];
            for &n in &ns {
                let co = match name {
                    "box" => box_coefficients((self.box_fraction * n as f64) as usize),
                    _ => random_coefficients(n, self.random_p, self.seed),
                };
                let t = toeplitz_from_symbol(&co, n)?;
                let lhs = szego_mean(&singular_values(&t), g(n));
                // The n-dependent symbol b_n(f) = sum t_k e^{ikf} has degree < 2n: the trapezoid
                // rule on 16n and 32n points bounds its own error.
                let (r16, r32) = (parter_trapezoid(&co, g(n), 16 * n), parter_trapezoid(&co, g(n), 32 * n));
                let sup_far = (0..=64)
                    .map(|i| std::f64::consts::PI * (0.25 + 0.75 * i as f64 / 64.0))
                    .map(|x| symbol_abs(&co, x) / n as f64)
                    .fold(0.0, f64::max);
                let abs_gap = (lhs - r32).abs();
                let gap = match self.gap {
                    Gap::Absolute => abs_gap,
                    Gap::Relative => abs_gap / r32.abs().max(f64::MIN_POSITIVE),
                };
                ev.push(format!(
                    "{name}, n = {n}: (1/n) sum F_n(s_j) = {lhs:.6}, n-dependent symbol integral {r32:.6} (rule error {:.1e}), absolute gap {abs_gap:.4e}, relative gap {:.2}%; sup over f in [pi/4, pi] of |sum (t_k/n) e^(ikf)| = {sup_far:.2e}",
                    (r16 - r32).abs(),
                    100.0 * abs_gap / r32.abs().max(f64::MIN_POSITIVE)
                ));
                rows.push((n as f64, gap));
            }
            fams.push((name, rows));
        }
        let w = (self.window_points as usize).clamp(2, ns.len().max(2));
        let mut summary = vec![];
        let mut failing = vec![];
        let mut all_shrink = true;
        for (name, rows) in &fams {
            let r = Rate::fit(rows);
            let windows: Vec<String> = rows
                .windows(w)
                .map(|win| format!("n {}..{}: {}", win[0].0, win[w - 1].0, Rate::fit(win).describe()))
                .collect();
            let shrinks = r.interval.1 < self.shrink_rate;
            all_shrink &= shrinks;
            ev.push(format!(
                "{name}: {} gap rate over all n {}; over windows of {w}: {}; shrinks (upper 95% bound below n^{}): {shrinks}",
                self.gap,
                r.describe(),
                windows.join("; "),
                self.shrink_rate
            ));
            let last = rows.last().map_or(f64::NAN, |x| x.1);
            let line = format!(
                "{name} {} at n = {} (rate {}, shrinks: {shrinks})",
                match self.gap {
                    Gap::Relative => format!("{:.2}%", 100.0 * last),
                    Gap::Absolute => format!("{last:.2e}"),
                },
                ns[ns.len() - 1],
                r.describe()
            );
            if !shrinks {
                failing.push(line.clone());
            }
            summary.push(line);
        }
        let (v, s) = if !fixed_ok {
            (
                Verdict::Refuted,
                format!(
                    "fixed symbols do not converge as stated (rates {}, {})",
                    r1.describe(),
                    r2.describe()
                ),
            )
        } else if all_shrink {
            (
                Verdict::HoldsCorrected,
                format!(
                    "holds for fixed symbols (rates {}, {}); the thesis' families break the hypothesis, yet their {} gap to the n-dependent symbol integral shrinks: {}",
                    r1.describe(),
                    r2.describe(),
                    self.gap,
                    summary.join(", ")
                ),
            )
        } else {
            (
                Verdict::Refuted,
                format!(
                    "holds for fixed symbols (rates {}, {}); for the thesis' {{0, 1/n}} families the {} gap between the MI per pixel and the integral of their own symbol does not shrink for every family: {}",
                    r1.describe(),
                    r2.describe(),
                    self.gap,
                    summary.join(", ")
                ),
            )
        };
        let mut o = Outcome::new(v, s).with_evidence(ev);
        if v == Verdict::HoldsCorrected {
            o = o.with_correction(format!(
                "the theorem applies to fixed symbols only; for the {{0, 1/n}} families the integral of the n-dependent symbol b_n(f) = sum_k t_k e^(ikf) with F_n(s) = log(1 + gamma s^2/n) matches in the {} sense: {}",
                self.gap,
                summary.join(", ")
            ));
        } else if v == Verdict::Refuted && fixed_ok {
            o = o.with_correction(format!(
                "the {{0, 1/n}} families are outside the theorem (their coefficients change with n) and the integral does not predict their MI: {}",
                failing.join(", ")
            ));
        }
        Ok(o)
    }
}

super::display_by_name!(Gap);
