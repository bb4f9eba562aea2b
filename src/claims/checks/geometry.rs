//! Claims of seed 3.11 and 3.12 that need the simulator's geometry: `stretched-vs-averaged`,
//! `depth-robust`, `near-field-switch`.

use crate::claims::params::Params;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::design::menu::singer_menu_to;
use crate::sim::averaged::{averaged_square, averaged_square_full};
use crate::sim::glass::glass_operator;
use crate::sim::operator::Operator;
use crate::sim::plan::point_sampled;
use crate::sim::prior::ScenePrior;
use crate::sim::reconstruct::Reconstructor;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

fn ce(e: impl std::fmt::Display) -> ClaimError {
    ClaimError::Check(e.to_string())
}

/// Seed-convention MI (bits) of an operator observing a scene of `n_s` pixels at nominal
/// resolution `n` (the simulator's scaling: pixel variance `theta n_s / n`, noise
/// `W n_o / n^2`), by the dense route.
fn mi(op: &Operator, n: usize, theta: f64, beta: Option<f64>) -> Result<f64, ClaimError> {
    let (ns, no) = (op.cols(), op.rows());
    let prior = ScenePrior::new(
        if beta.is_some() { "exp-decay" } else { "iid" },
        beta,
        theta * ns as f64 / n as f64,
        0.0,
    )
    .map_err(ce)?;
    let sigma2 = no as f64 / (n * n) as f64;
    let dense = Operator::Dense(op.to_dense().map_err(ce)?);
    Reconstructor::new(&dense, &prior, sigma2, None)
        .map_err(ce)?
        .figures()
        .mi_bits
        .ok_or_else(|| ce("no MI on this route"))
}

/// The stretched operator at depth `k / (2n)`: `2n - k` observation by `k` scene pixels.
fn stretched(cells: &[f64], n: usize, k: usize) -> Operator {
    Operator::Toeplitz {
        rows: 2 * n - k,
        cols: k,
        c: cells.to_vec(),
        scale: 1.0 / k as f64,
    }
}

/// Checker for `stretched-vs-averaged` (Fig 3-22).
pub fn stretched_vs_averaged(p: &Params) -> Result<Outcome, ClaimError> {
    let n = p.u64("n")? as usize;
    let step = p.u64("depth_step")? as usize;
    let theta = p.f64("theta")?;
    let masks = p.u64("masks")? as usize;
    let ks: Vec<usize> = (1..2 * n).filter(|k| k % step == 0 || *k == n).collect();
    let mut ev = vec![format!(
        "n = {n}, {masks} random 0/1 masks of 2n - 1 = {} cells, IID scene, theta = {theta}, W = 1, J = 0; depths k/(2n) for k in steps of {step} plus halfway",
        2 * n - 1
    )];
    let mut all_under = true;
    let mut full_under = true;
    let (mut over, mut full_over) = (vec![], vec![]);
    let mut equal_half = true;
    let mut worst_ratio = f64::INFINITY;
    let mut mean_ratio = vec![];
    for m in 0..masks {
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        rng.set_stream(m as u64);
        let cells: Vec<f64> = (0..2 * n - 1)
            .map(|_| (rng.random::<f64>() < 0.5) as u8 as f64)
            .collect();
        let rows: Result<Vec<(usize, f64, f64, f64)>, ClaimError> = ks
            .par_iter()
            .map(|&k| {
                let f = k as f64 / (2 * n) as f64;
                let s = mi(&stretched(&cells, n, k), n, theta, None)?;
                let a = mi(&Operator::Dense(averaged_square(&cells, n, false, f)), n, theta, None)?;
                let full = mi(
                    &Operator::Dense(averaged_square_full(&cells, n, false, f, 16)),
                    n,
                    theta,
                    None,
                )?;
                Ok((k, s, a, full))
            })
            .collect();
        let rows = rows?;
        let mut line = vec![];
        for &(k, s, a, full) in &rows {
            if k == n {
                equal_half &= (s - a).abs() <= 1e-9 * s;
            } else {
                all_under &= a < s;
                if a >= s {
                    over.push(k);
                }
                worst_ratio = worst_ratio.min(a / s);
            }
            // At k = 1 and 2n - 1 the stretched operator has a single scene (observation) pixel
            // and cannot carry more than one mode: reported, not counted.
            let single = k == 1 || k == 2 * n - 1;
            if !single {
                full_under &= full < s;
            }
            if full >= s {
                full_over.push(k);
            }
            mean_ratio.push(a / s);
            if m == 0 {
                line.push(format!(
                    "k = {k}: stretched {s:.2}, averaged over the observation pixel {a:.2}, over both pixels {full:.2}"
                ));
            }
        }
        if m == 0 {
            ev.push(format!("mask 1, MI in bits: {}", line.join("; ")));
        }
    }
    let avg = mean_ratio.iter().sum::<f64>() / mean_ratio.len() as f64;
    over.sort_unstable();
    over.dedup();
    full_over.sort_unstable();
    full_over.dedup();
    ev.push(format!(
        "observation-pixel averaging / stretched MI: lowest {worst_ratio:.3}, mean {avg:.3} over all depths and masks; equal at halfway: {equal_half}; not below the stretched MI at k = {over:?}"
    ));
    ev.push(format!(
        "averaging over both pixels (the full cell mean of the continuous transfer function, midpoint rule on 16 scene sub-points): below the stretched MI at every depth 2 <= k <= 2n - 2: {full_under} (not below at k = {full_over:?}; at k = 1 and 2n - 1 the stretched operator has a single scene or observation pixel, so those depths are not counted)"
    ));
    let (v, s) = if full_under && all_under && equal_half {
        (Verdict::Holds, format!("both averaged square matrices give less MI than the stretched one at every depth off halfway, as little as {:.0}% of it", 100.0 * worst_ratio))
    } else if full_under {
        (
            Verdict::HoldsCorrected,
            format!(
                "the full cell average gives less MI than the stretched operator at every depth with more than one pixel on each side; averaging over the observation pixel only (binary at halfway) does so only with the occluder nearer the observation: it exceeds the stretched MI at depths k/(2n), k in {over:?}"
            ),
        )
    } else {
        (Verdict::Refuted, format!("averaged matrices exceed the stretched MI at depths k = {over:?} (observation averaging) and {full_over:?} (full averaging)"))
    };
    let mut o = Outcome::new(v, s).with_evidence(ev);
    if v == Verdict::HoldsCorrected {
        o = o.with_correction("the underestimate holds for the full cell average of the continuous transfer function; for a square matrix that is binary at halfway (averaging over observation pixels, scene point-sampled) it holds only for occluders nearer the observation");
    }
    Ok(o)
}

/// The largest `2^k - 1 <= n`.
fn top_scale(n: usize) -> usize {
    if (n + 1).is_power_of_two() {
        n
    } else {
        ((n + 1).next_power_of_two() / 2 - 1).max(3)
    }
}

/// Modes the observation resolves: eigenvalues of `A Q A^T / sigma^2` at least 1 (each such
/// mode carries at least one bit in the seed convention), with the simulator's scaling.
fn modes_above_noise(op: &Operator, n: usize, theta: f64, beta: f64) -> Result<usize, ClaimError> {
    let (ns, no) = (op.cols(), op.rows());
    let prior = ScenePrior::new("exp-decay", Some(beta), theta * ns as f64 / n as f64, 0.0).map_err(ce)?;
    let sigma2 = no as f64 / (n * n) as f64;
    let a = op.to_dense().map_err(ce)?;
    let q = crate::info::dense::circulant_from_spectrum(&prior.spectrum(ns));
    let g = &a * q * a.transpose() / sigma2;
    Ok(nalgebra::SymmetricEigen::new(g)
        .eigenvalues
        .iter()
        .filter(|&&l| l >= 1.0)
        .count())
}

/// Menu cells at nominal `n`: Singer masks of scale `m` stretched to `n`, repeated once
/// (`2n - 1` cells), and the open aperture.
fn menu_cells(n: usize) -> Result<Vec<(usize, Vec<f64>)>, ClaimError> {
    Ok(singer_menu_to(top_scale(n), n)
        .map_err(ClaimError::Check)?
        .into_iter()
        .map(|e| (e.scale, (0..2 * n - 1).map(|c| e.mask[c % n]).collect()))
        .collect())
}

/// Checker for `depth-robust` (Fig 3-23).
pub fn depth_robust(p: &Params) -> Result<Outcome, ClaimError> {
    let n = p.u64("n")? as usize;
    let step = p.u64("depth_step")? as usize;
    let beta = p.f64("beta")?;
    let thetas = [10.0, 1e3, 1e5];
    let menu = menu_cells(n)?;
    let ks: Vec<usize> = (1..2 * n).filter(|k| k % step == 0 || *k == n).collect();
    let mut ev = vec![format!(
        "n = {n}, menu scales {:?} (Singer masks stretched to n, repeated once), stretched operator at depth k/(2n), exponential-decay prior beta = {beta}, W = 1, J = 0; effective pixels = modes of the best menu mask resolved above the noise (eigenvalues of A Q A^T / sigma^2 >= 1)",
        menu.iter().map(|m| m.0).collect::<Vec<_>>()
    )];
    let mut ok = true;
    let mut per_snr = vec![];
    for &theta in &thetas {
        let winners: Result<Vec<(usize, usize, usize)>, ClaimError> = ks
            .par_iter()
            .map(|&k| {
                let mut best = (0usize, f64::NEG_INFINITY);
                for (i, (_, cells)) in menu.iter().enumerate() {
                    let v = mi(&stretched(cells, n, k), n, theta, Some(beta))?;
                    if v > best.1 {
                        best = (i, v);
                    }
                }
                let modes = modes_above_noise(&stretched(&menu[best.0].1, n, k), n, theta, beta)?;
                Ok((k, modes, menu[best.0].0))
            })
            .collect();
        let winners = winners?;
        let at = |lo: f64, hi: f64| -> Vec<usize> {
            winners
                .iter()
                .filter(|(k, _, _)| {
                    let f = *k as f64 / (2 * n) as f64;
                    f >= lo && f <= hi
                })
                .map(|w| w.1)
                .collect()
        };
        let half = winners.iter().find(|w| w.0 == n).map_or(1, |w| w.1);
        let middle = at(0.2, 0.8);
        let ends: Vec<usize> = at(0.0, 0.1).into_iter().chain(at(0.9, 1.0)).collect();
        let steady = middle.iter().all(|&e| 2 * e >= half);
        let drops = ends.iter().any(|&e| e < half);
        ok &= steady && drops;
        per_snr.push((theta, steady && drops, half));
        ev.push(format!(
            "theta = {theta:e}: (depth, resolved modes, best menu scale) {:?}; halfway {half} modes; within a factor 2 of halfway for depths in [0.2, 0.8]: {steady}; lower somewhere within 0.1 of either plane: {drops}",
            winners.iter().map(|w| (format!("{:.3}", w.0 as f64 / (2 * n) as f64), w.1, w.2)).collect::<Vec<_>>()
        ));
    }
    ev.push(format!(
        "the stretched operator at depth f has 2n f scene and 2n (1 - f) observation pixels, so at most 2n min(f, 1 - f) = {} modes at f = 0.2: once the SNR resolves every mode at halfway, the count falls linearly away from it",
        (2.0 * n as f64 * 0.2).round()
    ));
    let holds_at: Vec<f64> = per_snr.iter().filter(|r| r.1).map(|r| r.0).collect();
    let fails_at: Vec<(f64, usize)> = per_snr.iter().filter(|r| !r.1).map(|r| (r.0, r.2)).collect();
    let (v, summary) = if ok {
        (Verdict::Supported, "resolved modes stay within a factor 2 of the halfway count for depths 0.2..0.8 and fall near the planes, at every SNR tried".to_string())
    } else if !holds_at.is_empty() {
        (
            Verdict::HoldsCorrected,
            format!(
                "robust to depth only while noise limits the resolution (theta = {holds_at:?}); at theta, halfway modes = {fails_at:?} the count falls linearly with the distance from halfway"
            ),
        )
    } else {
        (
            Verdict::Refuted,
            "the resolved mode count changes by more than a factor 2 within depths 0.2..0.8 at every SNR tried"
                .to_string(),
        )
    };
    let mut o = Outcome::new(v, summary).with_evidence(ev);
    if v == Verdict::HoldsCorrected {
        o = o.with_correction("the effective pixel count is insensitive to depth only at SNRs where it is well below n; when every mode is resolved at halfway, the count is 2n min(f, 1 - f)");
    }
    Ok(o)
}

/// Checker for `near-field-switch` (Fig 3-26).
pub fn near_field_switch(p: &Params) -> Result<Outcome, ClaimError> {
    let n = p.u64("n")? as usize;
    let points = p.u64("distance_points")? as usize;
    let beta = p.f64("beta")?;
    let thetas = [1.0, 100.0, 1e4];
    // Halfway occluders: the open aperture, the pinhole and the Singer menu (repeating).
    let mut cands: Vec<(String, Vec<f64>)> = vec![("pinhole".into(), (0..n).map(|c| (c == 0) as u8 as f64).collect())];
    for e in singer_menu_to(top_scale(n), n).map_err(ClaimError::Check)? {
        let name = if e.scale == 1 {
            "open".to_string()
        } else {
            format!("singer-{}", e.scale)
        };
        cands.push((name, e.mask));
    }
    let (lo, hi) = (p.f64("log10_distance_min")?, p.f64("log10_distance_max")?);
    let ds: Vec<f64> = (0..points)
        .map(|i| 10f64.powf(lo + (hi - lo) * i as f64 / (points - 1) as f64))
        .collect();
    let mut ev = vec![format!(
        "n = {n}, occluder halfway, point-sampled with falloff D^2/(D^2 + (s - x)^2), exponential-decay prior beta = {beta}, W = 1; candidates {:?}; D from {:.3} to {:.1}",
        cands.iter().map(|c| c.0.clone()).collect::<Vec<_>>(),
        ds[0],
        ds[ds.len() - 1]
    )];
    let mut ok = true;
    let mut thresholds = vec![];
    for &theta in &thetas {
        let wins: Result<Vec<(f64, String)>, ClaimError> = ds
            .par_iter()
            .map(|&d| {
                let mut best = (String::new(), f64::NEG_INFINITY);
                for (name, cells) in &cands {
                    let a = point_sampled(cells, n, true, 0.5, Some(d)).map_err(ce)?;
                    let v = mi(&Operator::Dense(a), n, theta, Some(beta))?;
                    if v > best.1 {
                        best = (name.clone(), v);
                    }
                }
                Ok((d, best.0))
            })
            .collect();
        let wins = wins?;
        let open: Vec<bool> = wins.iter().map(|w| w.1 == "open").collect();
        let switches = open.windows(2).filter(|w| w[0] != w[1]).count();
        let single = switches == 1 && open[0] && !open[open.len() - 1];
        ok &= single;
        let d_star = wins
            .iter()
            .zip(open.iter())
            .filter(|(_, &o)| o)
            .map(|(w, _)| w.0)
            .fold(0.0, f64::max);
        thresholds.push((theta, d_star));
        ev.push(format!(
            "theta = {theta:e}: winners by distance {:?}; one switch from open (near) to an occluder (far): {single}; open wins up to D = {d_star:.3}",
            wins.iter().map(|w| (format!("{:.3}", w.0), w.1.clone())).collect::<Vec<_>>()
        ));
    }
    let v = if ok { Verdict::Supported } else { Verdict::Refuted };
    Ok(Outcome::new(
        v,
        format!(
            "a single switch to the open aperture below a distance at every SNR: {ok}; thresholds {:?}",
            thresholds
                .iter()
                .map(|t| format!("theta {:e}: D* = {:.3}", t.0, t.1))
                .collect::<Vec<_>>()
        ),
    )
    .with_evidence(ev))
}

/// Seed-convention MI of a layered occluder for an IID scene of per-pixel variance `theta`
/// over every plane, noise `W/n` (`I = log2 det(I + theta/sigma^2 sum_l A_l A_l^T)`).
fn layered_mi(
    layers: &[crate::sim::layers::Layer],
    distances: &[f64],
    n: usize,
    theta: f64,
) -> Result<f64, ClaimError> {
    let op = crate::sim::layers::layered_operator(layers, distances, n).map_err(ce)?;
    let a = op.to_dense().map_err(ce)?;
    let q = nalgebra::DMatrix::identity(a.ncols(), a.ncols()) * theta;
    crate::info::dense::mi_dense_matrix(&a, &q, 1.0 / n as f64).map_err(ce)
}

/// Checker for `nonplanar-occluder` (Figs 3-32, 3-33).
pub fn nonplanar_occluder(p: &Params) -> Result<Outcome, ClaimError> {
    let n = p.u64("n")? as usize;
    let k = p.u64("planes")? as usize;
    let theta = p.f64("theta")?;
    let (rows, cols) = (p.u64("grid_layers")? as usize, p.u64("grid_cells")? as usize);
    let (g_rows, g_cols, g_n) = (
        p.u64("greedy_layers")? as usize,
        p.u64("greedy_cells")? as usize,
        p.u64("greedy_n")? as usize,
    );
    // Scene planes from distance 1 to 2; occluder layers evenly across a span of heights. The
    // seed gives no distances, so the exhaustive search is run for two spans.
    let distances: Vec<f64> = (0..k).map(|l| 1.0 + l as f64 / (k - 1).max(1) as f64).collect();
    let spans = [(0.2, 0.5), (0.35, 0.65)];
    let heights = |r: usize, (lo, hi): (f64, f64)| -> Vec<f64> {
        (0..r)
            .map(|i| lo + (hi - lo) * i as f64 / (r - 1).max(1) as f64)
            .collect()
    };
    let make = |bits: u64, r: usize, c: usize, span: (f64, f64)| -> Vec<crate::sim::layers::Layer> {
        heights(r, span)
            .into_iter()
            .enumerate()
            .map(|(li, h)| crate::sim::layers::Layer {
                height: h,
                cells: (0..c).map(|ci| ((bits >> (li * c + ci)) & 1) as f64).collect(),
                grid: crate::sim::layers::Grid::Even,
            })
            .collect()
    };
    // A configuration is planar when at most one layer has an opaque cell.
    let planar = |bits: u64, r: usize, c: usize| -> bool {
        (0..r)
            .filter(|&li| (0..c).any(|ci| (bits >> (li * c + ci)) & 1 == 0))
            .count()
            <= 1
    };
    let cells = rows * cols;
    if cells > 16 {
        return Err(ClaimError::Param {
            key: "grid_cells".into(),
            message: "the exhaustive grid has at most 16 cells".into(),
        });
    }
    let show = |b: u64, r: usize, c: usize| -> String {
        (0..r)
            .map(|li| {
                (0..c)
                    .map(|ci| if (b >> (li * c + ci)) & 1 == 1 { '.' } else { '#' })
                    .collect::<String>()
            })
            .collect::<Vec<_>>()
            .join("/")
    };
    let mut ev = vec![format!(
        "IID scene of {k} planes at distances 1..2 (theta = {theta}, W = 1, J = 0), n = {n} pixels per plane; occluder cells on evenly spaced layers (heights as fractions of the nearest plane's distance); a ray is blocked by any opaque cell it crosses"
    )];
    let mut exhaustive = vec![];
    for span in spans {
        let all: Result<Vec<(u64, f64)>, ClaimError> = (0u64..1 << cells)
            .into_par_iter()
            .map(|b| Ok((b, layered_mi(&make(b, rows, cols, span), &distances, n, theta)?)))
            .collect();
        let all = all?;
        let best = all
            .iter()
            .cloned()
            .fold((0, f64::NEG_INFINITY), |a, x| if x.1 > a.1 { x } else { a });
        let best_planar = all
            .iter()
            .filter(|x| planar(x.0, rows, cols))
            .cloned()
            .fold((0, f64::NEG_INFINITY), |a, x| if x.1 > a.1 { x } else { a });
        let nonplanar = !planar(best.0, rows, cols) && best.1 > best_planar.1 * (1.0 + 1e-9);
        ev.push(format!(
            "exhaustive over all 2^{cells} {rows} x {cols} occluders, layers at {:?}: best {:.3} bits, layers (near observation first, # opaque) {}; best planar {:.3} bits, {}; non-planar optimum: {nonplanar}",
            heights(rows, span),
            best.1,
            show(best.0, rows, cols),
            best_planar.1,
            show(best_planar.0, rows, cols)
        ));
        exhaustive.push((nonplanar, best.1 / best_planar.1 - 1.0));
    }
    let exhaustive_nonplanar = exhaustive.iter().all(|e| e.0);
    let exhaustive_planar = exhaustive.iter().all(|e| !e.0);
    // Greedy bit flips on a larger grid, from the open occluder and from random starts.
    let g_dist = distances.clone();
    let gcells = g_rows * g_cols;
    let mut gbest = (u64::MAX >> (64 - gcells), f64::NEG_INFINITY);
    for start in 0..3u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(31);
        rng.set_stream(start);
        let mut b: u64 = if start == 0 {
            (1u64 << gcells) - 1
        } else {
            rng.random::<u64>() & ((1u64 << gcells) - 1)
        };
        let mut cur = layered_mi(&make(b, g_rows, g_cols, spans[0]), &g_dist, g_n, theta)?;
        loop {
            let flips: Result<Vec<(usize, f64)>, ClaimError> = (0..gcells)
                .into_par_iter()
                .map(|i| {
                    Ok((
                        i,
                        layered_mi(&make(b ^ (1 << i), g_rows, g_cols, spans[0]), &g_dist, g_n, theta)?,
                    ))
                })
                .collect();
            let (i, v) = flips?
                .into_iter()
                .fold((0, f64::NEG_INFINITY), |a, x| if x.1 > a.1 { x } else { a });
            if v <= cur * (1.0 + 1e-12) {
                break;
            }
            b ^= 1 << i;
            cur = v;
        }
        if cur > gbest.1 {
            gbest = (b, cur);
        }
    }
    let greedy_nonplanar = !planar(gbest.0, g_rows, g_cols);
    ev.push(format!(
        "greedy (steepest single-cell flips, 3 starts) over the {g_rows} x {g_cols} grid at n = {g_n}, layers at {:?}: {:.3} bits, layers {}; non-planar: {greedy_nonplanar}",
        heights(g_rows, spans[0]),
        gbest.1,
        show(gbest.0, g_rows, g_cols)
    ));
    let (v, s) = if exhaustive_nonplanar && greedy_nonplanar {
        (
            Verdict::Supported,
            format!(
                "every search returns occluders with opaque cells on several layers; the exhaustive optima beat the best planar ones by {:?}%",
                exhaustive.iter().map(|e| format!("{:.2}", 100.0 * e.1)).collect::<Vec<_>>()
            ),
        )
    } else if exhaustive_planar && !greedy_nonplanar {
        (
            Verdict::Refuted,
            "every search returns a planar occluder: the evidence favours planar optima here".into(),
        )
    } else if exhaustive.iter().any(|e| e.0) {
        (
            Verdict::HoldsCorrected,
            format!(
                "optimal occluders need not be planar, but whether they are depends on the geometry (the seed gives no distances): exhaustive optimum non-planar for layer spans {:?}: {:?}; greedy result non-planar: {greedy_nonplanar}",
                spans,
                exhaustive.iter().map(|e| e.0).collect::<Vec<_>>()
            ),
        )
    } else {
        (
            Verdict::Open,
            format!("only the greedy search returns a non-planar occluder (non-planar: {greedy_nonplanar}); no exhaustive optimum is non-planar"),
        )
    };
    let mut o = Outcome::new(v, s).with_evidence(ev);
    if v == Verdict::HoldsCorrected {
        let cases: Vec<String> = spans
            .iter()
            .zip(&exhaustive)
            .map(|(sp, e)| {
                format!(
                    "{} with layers at {:?}",
                    if e.0 { "non-planar" } else { "planar" },
                    heights(rows, *sp)
                )
            })
            .collect();
        o = o.with_correction(format!(
            "read \"optimal occluders for scenes with depth need not be planar\": the best {rows} x {cols} occluder is {}",
            cases.join(" and ")
        ));
    }
    Ok(o)
}

/// Checker for `flat-glass` (Fig 3-48).
pub fn flat_glass(p: &Params) -> Result<Outcome, ClaimError> {
    let n = p.u64("n")? as usize;
    let theta = p.f64("theta")?;
    let beta = p.f64("beta")?;
    let (width, y) = (1.0, 1.0);
    let thicknesses = [0.05, 0.2, 1.0];
    let indices = [1.5, 2.42, 3.5];
    let m = 2 * n - 1;
    // The best occluder under the same geometry: 0/1 cells halfway, point-sampled with the
    // same near-field falloff (the elementwise product of 3.12), exhaustive.
    let occl: Result<Vec<(u32, f64)>, ClaimError> = (1u32..1 << m)
        .into_par_iter()
        .map(|b| {
            let cells: Vec<f64> = (0..m).map(|c| ((b >> c) & 1) as f64).collect();
            let a = point_sampled(&cells, n, false, 0.5, Some(y / width)).map_err(ce)?;
            Ok((b, mi(&Operator::Dense(a), n, theta, Some(beta))?))
        })
        .collect();
    let best_occ = occl?
        .into_iter()
        .fold((0, f64::NEG_INFINITY), |a, x| if x.1 > a.1 { x } else { a });
    let mut ev = vec![format!(
        "n = {n}, width = {width}, distance y = {y}, theta = {theta}, beta = {beta}, W = 1; frames of 2n - 1 = {m} elements, exhaustive over all 2^{m} for each glass and for occluders; best occluder {:.3} bits ({:0m$b})",
        best_occ.1, best_occ.0
    )];
    let mut table = vec![];
    for &t in &thicknesses {
        for &ng in &indices {
            let res: Result<Vec<(u32, f64)>, ClaimError> = (0u32..1 << m)
                .into_par_iter()
                .map(|b| {
                    let g: Vec<bool> = (0..m).map(|c| (b >> c) & 1 == 1).collect();
                    let a = glass_operator(&g, n, width, y, t, ng);
                    Ok((b, mi(&Operator::Dense(a), n, theta, Some(beta))?))
                })
                .collect();
            let best = res?
                .into_iter()
                .fold((0, f64::NEG_INFINITY), |a, x| if x.1 > a.1 { x } else { a });
            table.push((t, ng, best.1));
            ev.push(format!(
                "glass t = {t}, n_g = {ng}: best {:.3} bits (frame {:0m$b}); occluder {:.3}",
                best.1, best.0, best_occ.1
            ));
        }
    }
    let thin_lose = table.iter().filter(|r| r.0 < thicknesses[2]).all(|r| r.2 < best_occ.1);
    let thick_wins = table.iter().filter(|r| r.0 == thicknesses[2]).any(|r| r.2 > best_occ.1);
    let improves = thicknesses.iter().all(|&t| {
        let v: Vec<f64> = table.iter().filter(|r| r.0 == t).map(|r| r.2).collect();
        v.windows(2).all(|w| w[1] >= w[0] - 1e-9)
    });
    ev.push(format!(
        "thinner glass loses to the occluder at every index: {thin_lose}; the thickest glass beats it at some index: {thick_wins}; MI rises with the index at every thickness: {improves}"
    ));
    let v = if thin_lose && thick_wins {
        Verdict::Supported
    } else if thin_lose {
        Verdict::HoldsCorrected
    } else {
        Verdict::Refuted
    };
    let mut o = Outcome::new(
        v,
        format!(
            "best occluder {:.2} bits; best glass by thickness {:?}",
            best_occ.1,
            thicknesses
                .iter()
                .map(|&t| (
                    t,
                    table
                        .iter()
                        .filter(|r| r.0 == t)
                        .map(|r| r.2)
                        .fold(f64::NEG_INFINITY, f64::max)
                ))
                .map(|(t, b)| format!("t = {t}: {b:.2}"))
                .collect::<Vec<_>>()
        ),
    )
    .with_evidence(ev);
    if v == Verdict::HoldsCorrected {
        o = o.with_correction("flat glass loses to the best occluder at every thickness tried, the thickest (t = y, the largest that fits) included; the seed does not give its thicknesses");
    }
    Ok(o)
}
