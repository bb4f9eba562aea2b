//! Claims of seed 3.3: `maxdet-table`, `greedy-gap`, `satellites`.

use crate::claims::checks::attained::{decide, Decision};
use crate::claims::params::Params;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::exact::hadamard::{cmp_hadamard_01, ratio_to_hadamard_01};
use crate::maxdet::exhaustive::estimate_seconds;
use crate::maxdet::gap::{gap_rows, log_slope};
use crate::maxdet::greedy::exact_abs_det;
use crate::maxdet::satellites::{count_local_optima, fit_growth, sample_local_optima, wilson, SatelliteRow};
use crate::maxdet::{search, SearchOptions};
use num_bigint::BigInt;
use std::cmp::Ordering;
use std::time::Instant;

/// Checker for `maxdet-table`: exhaustive maxima for n = 2.. as far as `max_n` and
/// the time budget allow, each certified by an exact determinant of its row, and
/// attaining (3.8) exactly where the exact decision of `hadamard-attained-iff` says.
pub fn maxdet_table(p: &Params) -> Result<Outcome, ClaimError> {
    let max_n = p.u64("max_n")? as usize;
    let budget = p.f64("budget_seconds")?;
    let start = Instant::now();
    let mut ev = vec![
        "n | max det {0,1} | ratio to (3.8) | classes | weights | max det {+-1} | certifying {0,1} row".to_string(),
    ];
    let mut reached = 1;
    let mut stop_note = format!("stopped at max_n = {max_n}");
    for n in 2..=max_n {
        let left = budget - start.elapsed().as_secs_f64();
        if estimate_seconds(n) > left {
            stop_note = format!(
                "stopped before n = {n}: estimated {:.0} s exceeds the {left:.0} s left of the budget",
                estimate_seconds(n)
            );
            break;
        }
        let r = search(&SearchOptions::new(n), &|_, _| {}).map_err(|e| ClaimError::Check(e.to_string()))?;
        let b = r
            .best01
            .ok_or_else(|| ClaimError::Check(format!("no nonsingular circulant at n = {n}")))?;
        let v: BigInt = b.value.parse().map_err(|_| ClaimError::Check("bad value".into()))?;
        if exact_abs_det(&b.row) != v {
            return Ok(Outcome::new(
                Verdict::Refuted,
                format!("the certifying row at n = {n} does not reproduce the maximum"),
            ));
        }
        let attains = cmp_hadamard_01(&v, n as u64) == Ordering::Equal;
        let should = matches!(decide(n as u64, 20_000_000), Decision::Attained(_));
        if attains != should {
            return Ok(Outcome::new(
                Verdict::Refuted,
                format!("n = {n}: exhaustive maximum and the exact attainment decision disagree"),
            ));
        }
        ev.push(format!(
            "{n} | {} | {:.6} | {} | {:?} | {} | {}",
            b.value,
            ratio_to_hadamard_01(&v, n as u64),
            b.classes,
            b.weights,
            r.best_pm.map_or("0".into(), |x| x.value),
            b.row.iter().map(|x| x.to_string()).collect::<String>()
        ));
        reached = n;
    }
    ev.push(stop_note);
    Ok(Outcome::new(
        Verdict::Holds,
        format!("exact maxima for n = 2..{reached}, each certified by its row; (3.8) attained exactly where predicted"),
    )
    .with_evidence(ev))
}

/// Checker for `greedy-gap` (Fig 3-4).
pub fn greedy_gap(p: &Params) -> Result<Outcome, ClaimError> {
    let ex_max = p.u64("exhaustive_max_n")? as usize;
    let g_max = p.u64("greedy_max_n")? as usize;
    let restarts = p.u64("restarts")? as usize;
    let random = p.u64("random_samples")? as usize;
    let seed = p.u64_or("seed", 1)?;
    let ns: Vec<usize> = (4..=g_max).collect();
    let rows = gap_rows(&ns, ex_max, restarts, random, seed);
    let mut ev = vec![format!(
        "{restarts} greedy runs and {random} random rows per n (seed {seed}); ratios |det| / 2^-n (n+1)^((n+1)/2)"
    )];
    // The claim is asymptotic: compare with the optimum from n = 10 on (below it the
    // landscape is tiny and greedy often lands on the optimum); small n are reported too.
    let below = |r: &&&crate::maxdet::gap::GapRow| r.greedy_mean < r.optimum.unwrap_or(0.0) * (1.0 - 1e-9);
    let small: Vec<_> = rows.iter().filter(|r| r.optimum.is_some() && r.n < 10).collect();
    let with_opt: Vec<_> = rows.iter().filter(|r| r.optimum.is_some() && r.n >= 10).collect();
    let short_of_opt = with_opt.iter().filter(below).count();
    ev.push(format!(
        "n < 10: greedy mean below the optimum at {} of {} orders",
        small.iter().filter(below).count(),
        small.len()
    ));
    let random_below = rows
        .iter()
        .filter(|r| r.n >= 8)
        .filter(|r| r.random_mean < r.greedy_mean)
        .count();
    let tail: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.n > ex_max.min(g_max / 2))
        .map(|r| (r.n as f64, r.greedy_mean))
        .collect();
    let (slope, (lo, hi)) = log_slope(&tail);
    for r in rows
        .iter()
        .filter(|r| r.n % 4 == 0 || r.optimum.is_some() && r.n % 2 == 1)
    {
        ev.push(format!(
            "n = {}: optimum {}, greedy mean {:.4} (best {:.4}), random mean {:.4}",
            r.n,
            r.optimum.map_or("-".into(), |o| format!("{o:.4}")),
            r.greedy_mean,
            r.greedy_best,
            r.random_mean
        ));
    }
    ev.push(format!("single greedy runs fall short of the exact optimum on average at {short_of_opt} of {} orders 10 <= n <= {ex_max}", with_opt.len()));
    ev.push(format!(
        "random rows average below greedy at {random_below} of {} orders 8 <= n <= {g_max}",
        rows.iter().filter(|r| r.n >= 8).count()
    ));
    ev.push(format!("greedy ratio to the bound decays: ln(ratio) slope {slope:.4} per unit n, 95% CI [{lo:.4}, {hi:.4}], over n > {}", ex_max.min(g_max / 2)));
    // "Does not keep pace with the optimum": ln(greedy / optimum) must trend down in n.
    let rel: Vec<(f64, f64)> = with_opt
        .iter()
        .map(|r| (r.n as f64, r.greedy_mean / r.optimum.unwrap_or(1.0)))
        .collect();
    let (rs, (rlo, rhi)) = log_slope(&rel);
    ev.push(format!("greedy relative to the optimum decays: ln(greedy/optimum) slope {rs:.4} per unit n, 95% CI [{rlo:.4}, {rhi:.4}], over 10 <= n <= {ex_max}"));
    let n_rand = rows.iter().filter(|r| r.n >= 8).count();
    let random_ok = random_below * 10 >= n_rand * 9;
    let verdict = if rhi < 0.0 && hi < 0.0 && random_ok {
        Verdict::Supported
    } else if rlo > 0.0 || lo > 0.0 || random_below * 2 < n_rand {
        Verdict::Refuted
    } else {
        Verdict::Open
    };
    if verdict == Verdict::Open {
        ev.push("inconclusive at this tier: a decay interval includes 0; the full tier samples more".into());
    }
    Ok(Outcome::new(verdict, format!("greedy below optimum at {short_of_opt}/{} n; ratio to bound decays (slope {slope:.3}); random below greedy at {random_below}/{n_rand} n", with_opt.len()))
        .with_evidence(ev))
}

/// Checker for `satellites` (Fig 3-5).
pub fn satellites(p: &Params) -> Result<Outcome, ClaimError> {
    let lo_n = p.u64("exact_min_n")? as usize;
    let hi_n = p.u64("exact_max_n")? as usize;
    let sampled = p.u64_list("sampled_n")?;
    let samples = p.u64("samples")?;
    let seed = p.u64_or("seed", 1)?;
    let mut rows = Vec::new();
    for n in lo_n..=hi_n {
        let l = count_local_optima(n);
        let f = (1u64 << n) as f64 / l as f64;
        rows.push(SatelliteRow {
            n,
            satellites: f,
            interval: (f, f),
            exact: true,
        });
    }
    for &n in &sampled {
        let (h, m) = sample_local_optima(n as usize, samples, seed);
        let (a, b) = wilson(h, m);
        if h == 0 {
            continue;
        }
        rows.push(SatelliteRow {
            n: n as usize,
            satellites: m as f64 / h as f64,
            interval: (1.0 / b, 1.0 / a.max(1e-300)),
            exact: false,
        });
    }
    let (g, (glo, ghi)) = fit_growth(&rows);
    let mut ev: Vec<String> = rows
        .iter()
        .map(|r| {
            if r.exact {
                format!(
                    "n = {}: {:.2} satellites per local optimum (exact count over all 2^n rows)",
                    r.n, r.satellites
                )
            } else {
                format!(
                    "n = {}: {:.1} satellites per local optimum (sampled, 95% CI [{:.1}, {:.1}])",
                    r.n, r.satellites, r.interval.0, r.interval.1
                )
            }
        })
        .collect();
    ev.push(format!(
        "fit ln f(n) = a + n ln g: g = {g:.4}, 95% CI [{glo:.4}, {ghi:.4}]"
    ));
    ev.push(format!("implied restarted-greedy cost: (2/g)^n = {:.3}^n (CI [{:.3}, {:.3}]); the seed's own 1.22 would imply {:.3}^n, not 1.78^n", 2.0 / g, 2.0 / ghi, 2.0 / glo, 2.0 / 1.22));
    let rate_ok = (glo..=ghi).contains(&1.22);
    let cost_ok = (2.0 / ghi..=2.0 / glo).contains(&1.78);
    let outcome = if rate_ok && cost_ok {
        Outcome::new(
            Verdict::Supported,
            format!("g = {g:.3}: consistent with 1.22^n and 1.78^n"),
        )
    } else if g > 1.0 && glo > 1.0 {
        Outcome::new(Verdict::HoldsCorrected, format!("satellites grow exponentially, g = {g:.3} [{glo:.3}, {ghi:.3}]; restarted greedy costs about {:.2}^n", 2.0 / g))
            .with_correction(format!(
                "growth rate {g:.2}^n rather than 1.22^n{}; the implied cost is (2/g)^n = {:.2}^n, and even 1.22 would give 1.64^n, not 1.78^n",
                if rate_ok { " (1.22 within the interval)" } else { " (1.22 is outside the 95% interval)" },
                2.0 / g
            ))
    } else {
        Outcome::new(
            Verdict::Refuted,
            format!("no exponential growth: g = {g:.3} [{glo:.3}, {ghi:.3}]"),
        )
    };
    Ok(outcome.with_evidence(ev))
}
