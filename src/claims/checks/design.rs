//! Claims of seed 3.10, 3.13 and 4.1.2 (issue 5, first part): `mse-mi-agree`,
//! `pinhole-optimal-size`, `edge-vs-pinhole`.

use crate::claims::params::Params;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::design::design_model;
use crate::design::edge::edge_mi;
use crate::design::menu::{balanced_stretches, effective_pixel_map, singer_menu, winning_scale};
use crate::design::pinhole::optimal_box;
use crate::info::apertures::box_aperture;
use crate::info::mi::{mi_circulant, mse_circulant};
use crate::info::model::{DecayExponent, DecayNormaliser, Model, Noise, Normalisation, Prior};
use crate::info::InfoError;

fn ce(e: InfoError) -> ClaimError {
    ClaimError::Check(e.to_string())
}

/// Ranks (average ranks for ties), 1-based.
fn ranks(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
            j += 1;
        }
        for &k in &idx[i..=j] {
            r[k] = (i + j) as f64 / 2.0 + 1.0;
        }
        i = j + 1;
    }
    r
}

/// Correlation of `x` and `y` with a 95% interval by Fisher's z, `se = factor / sqrt(n - 3)`.
fn correlation(x: &[f64], y: &[f64], factor: f64) -> (f64, (f64, f64)) {
    let m = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / m, y.iter().sum::<f64>() / m);
    let cov: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let vx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let vy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    let r = cov / (vx * vy).sqrt();
    let z = r.clamp(-0.999_999, 0.999_999).atanh();
    let se = factor / (m - 3.0).sqrt();
    (r, ((z - 1.96 * se).tanh(), (z + 1.96 * se).tanh()))
}

/// Spearman's rank correlation with a 95% interval (Fisher z, se = 1.06 / sqrt(n - 3)).
pub fn spearman(x: &[f64], y: &[f64]) -> (f64, (f64, f64)) {
    correlation(&ranks(x), &ranks(y), 1.06)
}

/// Pearson's correlation with a 95% interval (Fisher z, se = 1 / sqrt(n - 3)).
pub fn pearson(x: &[f64], y: &[f64]) -> (f64, (f64, f64)) {
    correlation(x, y, 1.0)
}

/// `mse-mi-agree` (3.10, Fig 3-17). "Very highly correlated" is read as the scatter plot's
/// linear (Pearson) correlation being at least 0.9, the usual rule of thumb, with the
/// whole 95% interval above it; Spearman's rank correlation is reported beside it.
pub fn mse_mi_agree(p: &Params) -> Result<Outcome, ClaimError> {
    let random = p.u64("random_masks")? as usize;
    let seed = p.u64_or("seed", 1)?;
    let model = Model::new(
        100.0,
        Noise::new(1.0, 0.0).map_err(ce)?,
        Prior::Iid,
        Normalisation::PerPixel,
    )
    .map_err(ce)?;
    let eval = |masks: &[Vec<f64>]| -> Result<(Vec<f64>, Vec<f64>), ClaimError> {
        let mut mi = Vec::new();
        let mut neg_mse = Vec::new();
        for a in masks {
            mi.push(mi_circulant(a, &model).map_err(ce)?.seed_bits);
            neg_mse.push(-mse_circulant(a, &model, 1.0).map_err(ce)?);
        }
        Ok((mi, neg_mse))
    };
    let all11: Vec<Vec<f64>> = (1u32..1 << 11)
        .map(|x| (0..11).map(|i| (x >> i & 1) as f64).collect())
        .collect();
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let rand100: Vec<Vec<f64>> = (0..random)
        .map(|_| crate::info::montecarlo::RandomMask::OnOff { p: 0.5 }.sample(100, &mut rng))
        .collect();
    let mut ev = vec![
        "t = 1, W = 1, J = 0, theta = 100, IID scene (d_i = theta); MSE = sum_k [1/d + t |a_hat_k|^2/(n(W + pJ))]^-1"
            .to_string(),
    ];
    let mut rhos = Vec::new();
    for (name, masks) in [
        ("all 2047 nonzero binary circulants, n = 11", &all11),
        ("random Bernoulli(1/2) masks, n = 100", &rand100),
    ] {
        let (mi, nm) = eval(masks)?;
        let (rho, (slo, shi)) = spearman(&mi, &nm);
        let (r, (lo, hi)) = pearson(&mi, &nm);
        // A disagreeing pair: the MI-best mask and the MSE-best mask, when they differ in ranking.
        let best_mi = (0..mi.len()).max_by(|&a, &b| mi[a].total_cmp(&mi[b])).unwrap_or(0);
        let best_mse = (0..nm.len()).max_by(|&a, &b| nm[a].total_cmp(&nm[b])).unwrap_or(0);
        let pair = if mi[best_mi] > mi[best_mse] && nm[best_mse] > nm[best_mi] {
            format!(
                "disagreeing pair: mask #{best_mi} has MI {:.3} bits, MSE {:.4}; mask #{best_mse} has MI {:.3} bits, MSE {:.4}",
                mi[best_mi], -nm[best_mi], mi[best_mse], -nm[best_mse]
            )
        } else {
            "the MI-best and MSE-best masks coincide".to_string()
        };
        ev.push(format!(
            "{name} ({} masks): Pearson r(MI, -MSE) = {r:.4}, 95% CI [{lo:.4}, {hi:.4}]; Spearman rho = {rho:.4} [{slo:.4}, {shi:.4}]; {pair}",
            masks.len()
        ));
        rhos.push(lo);
    }
    let bounds = rhos.iter().map(|x| format!("{x:.3}")).collect::<Vec<_>>();
    let o = if rhos.iter().all(|&lo| lo > 0.9) {
        Outcome::new(
            Verdict::Supported,
            format!("very high correlation: Pearson lower 95% bounds {bounds:?}"),
        )
    } else if rhos.iter().all(|&lo| lo > 0.7) {
        Outcome::new(Verdict::HoldsCorrected, format!("high but not very high correlation: Pearson lower 95% bounds {bounds:?}"))
            .with_correction("the two scores are highly correlated (Pearson r about 0.8-0.9), not very highly (>= 0.9); some pairs of masks are ranked differently")
    } else {
        Outcome::new(
            Verdict::Refuted,
            format!("weak correlation: Pearson lower 95% bounds {bounds:?}"),
        )
    };
    Ok(o.with_evidence(ev))
}

const SNRS: [f64; 6] = [0.1, 1.0, 10.0, 100.0, 1e3, 1e4];
const BETAS: [f64; 4] = [0.01, 0.1, 0.5, 0.9];

/// W = J = 1 (J/W = 0 dB, as in Figs 3-12/3-13): with J = 0 a box of width m and one of
/// width n - m have the same AC spectrum and the wider one more DC, so r* >= 1/2 trivially.
fn model_at(theta: f64, beta: f64) -> Result<Model, ClaimError> {
    let prior = Prior::exp_decay(beta, DecayExponent::TwoKOverN, DecayNormaliser::One).map_err(ce)?;
    Model::new(theta, Noise::new(1.0, 1.0).map_err(ce)?, prior, Normalisation::PerPixel).map_err(ce)
}

/// `pinhole-optimal-size` (3.13, Fig 3-28).
pub fn pinhole_optimal_size(p: &Params) -> Result<Outcome, ClaimError> {
    let ns = p.u64_list("n")?;
    let mut ev = vec![format!("exact FFT MI of every box width m = 1..n, per pixel, exponential-decay prior (u_k = 2k/n, Z = 1), W = J = 1; theta in {SNRS:?}, beta in {BETAS:?}")];
    let mut shares = Vec::new();
    let mut grids = Vec::new();
    for &n in &ns {
        let n = n as usize;
        let mut grid = vec![vec![0.0; BETAS.len()]; SNRS.len()];
        for (i, &t) in SNRS.iter().enumerate() {
            for (j, &b) in BETAS.iter().enumerate() {
                grid[i][j] = (optimal_box(n, &model_at(t, b)?).map_err(ce)?.0 as f64 / n as f64).ln();
            }
        }
        // Share of the variance of ln(r*) explained by SNR (row means) and by beta (column means).
        let all: Vec<f64> = grid.iter().flatten().copied().collect();
        let mean = all.iter().sum::<f64>() / all.len() as f64;
        let tot: f64 = all.iter().map(|x| (x - mean).powi(2)).sum();
        let row: f64 = grid
            .iter()
            .map(|r| (r.iter().sum::<f64>() / r.len() as f64 - mean).powi(2) * r.len() as f64)
            .sum();
        let col: f64 = (0..BETAS.len())
            .map(|j| (grid.iter().map(|r| r[j]).sum::<f64>() / SNRS.len() as f64 - mean).powi(2) * SNRS.len() as f64)
            .sum();
        let (s_snr, s_beta) = (row / tot, col / tot);
        shares.push((s_snr, s_beta));
        let table: Vec<String> = grid
            .iter()
            .zip(SNRS)
            .map(|(r, t)| {
                format!(
                    "theta {t}: {}",
                    r.iter()
                        .map(|x| format!("{:.4}", x.exp()))
                        .collect::<Vec<_>>()
                        .join(" ")
                )
            })
            .collect();
        ev.push(format!(
            "n = {n}: optimal r* = m/n (rows: theta; columns: beta {BETAS:?}): {}",
            table.join("; ")
        ));
        ev.push(format!(
            "n = {n}: variance of ln r* explained by SNR {:.1}%, by beta {:.1}%",
            100.0 * s_snr,
            100.0 * s_beta
        ));
        grids.push(grid);
    }
    if grids.len() >= 2 {
        let (a, b) = (&grids[0], &grids[grids.len() - 1]);
        let d = a
            .iter()
            .flatten()
            .zip(b.iter().flatten())
            .map(|(x, y)| (x.exp() - y.exp()).abs())
            .fold(0.0, f64::max);
        ev.push(format!(
            "convergence in n: largest change of r* between n = {} and n = {}: {d:.4}",
            ns[0],
            ns[ns.len() - 1]
        ));
    }
    let v = if shares.iter().all(|&(s, b)| s > 0.5 && s > 2.0 * b) {
        Verdict::Supported
    } else {
        Verdict::Refuted
    };
    Ok(Outcome::new(
        v,
        format!(
            "SNR explains {:.0}% of the variation of ln r*, beta {:.0}%",
            100.0 * shares[0].0,
            100.0 * shares[0].1
        ),
    )
    .with_evidence(ev))
}

/// `edge-vs-pinhole` (4.1.2, Fig 4-2).
pub fn edge_vs_pinhole(p: &Params) -> Result<Outcome, ClaimError> {
    let n = p.u64("n")? as usize;
    let fixed = [1.0 / 16.0, 1.0 / 8.0, 1.0 / 4.0, 1.0 / 2.0];
    let mut beaten = 0;
    let mut total = 0;
    let mut diffs = vec![Vec::new(); fixed.len()];
    let mut worst_margin = f64::INFINITY;
    for &t in &SNRS {
        for &b in &BETAS {
            let model = model_at(t, b)?;
            let e = edge_mi(n, &model).map_err(ce)?;
            let (_, opt) = optimal_box(n, &model).map_err(ce)?;
            total += 1;
            if opt > e {
                beaten += 1;
            }
            worst_margin = worst_margin.min((opt - e) / e);
            for (k, &pf) in fixed.iter().enumerate() {
                let m = ((pf * n as f64).round() as usize).max(1);
                let v = mi_circulant(&box_aperture(n, m).map_err(ce)?, &model)
                    .map_err(ce)?
                    .seed_bits;
                diffs[k].push(100.0 * (e - v) / v);
            }
        }
    }
    let mean_abs: Vec<f64> = diffs
        .iter()
        .map(|d| d.iter().map(|x| x.abs()).sum::<f64>() / d.len() as f64)
        .collect();
    let closest = (0..fixed.len())
        .min_by(|&a, &b| mean_abs[a].total_cmp(&mean_abs[b]))
        .unwrap_or(0);
    let mut ev = vec![format!("n = {n}; edge camera: A_ij = 1/n for j <= i (dense log det); pinholes: circulant boxes (FFT); theta in {SNRS:?}, beta in {BETAS:?}, W = J = 1")];
    ev.push(format!(
        "the optimally sized pinhole beats the edge camera at {beaten} of {total} conditions (smallest margin {:.1}%)",
        100.0 * worst_margin
    ));
    for (k, &pf) in fixed.iter().enumerate() {
        ev.push(format!(
            "edge against the p = {pf} pinhole: mean |difference| {:.1}% (range {:.1}% .. {:.1}%)",
            mean_abs[k],
            diffs[k].iter().copied().fold(f64::INFINITY, f64::min),
            diffs[k].iter().copied().fold(f64::NEG_INFINITY, f64::max)
        ));
    }
    ev.push(format!(
        "the fixed pinhole closest to the edge camera on average: p = {}",
        fixed[closest]
    ));
    // "Similar to a p = 1/4 pinhole": p = 1/4 is the closest fixed pinhole by a clear margin
    // (more than 5 points of mean |difference| ahead of every other fixed size).
    let quarter = 2;
    let clear = (0..fixed.len()).all(|k| k == quarter || mean_abs[k] > mean_abs[quarter] + 5.0);
    let o = if beaten < total {
        Outcome::new(
            Verdict::Refuted,
            format!(
                "the edge camera beats the optimal pinhole at {} of {total} conditions",
                total - beaten
            ),
        )
    } else if clear {
        Outcome::new(Verdict::Supported, format!("optimal pinhole beats the edge at {beaten}/{total} conditions; the edge is closest to the p = 1/4 pinhole"))
    } else {
        Outcome::new(Verdict::HoldsCorrected, format!("optimal pinhole beats the edge at {beaten}/{total} conditions; p = 1/4 is not clearly the closest fixed pinhole"))
            .with_correction(format!(
                "the edge camera is about as close to a p = 1/2 pinhole as to p = 1/4 (mean |difference| {:.1}% and {:.1}% at n = {n}; closest: p = {})",
                mean_abs[3], mean_abs[quarter], fixed[closest]
            ))
    };
    Ok(o.with_evidence(ev))
}

/// Per-pixel MI (bits) from a precomputed half spectrum `|a_hat_k|^2`, `k = 0..=n/2`.
fn mi_from_half(half: &[f64], n: usize, d: &[f64], noise: f64) -> f64 {
    let denom = n as f64 * noise;
    let mut s = 0.0;
    for (k, &pk) in half.iter().enumerate() {
        let mult = if k == 0 || 2 * k == n { 1.0 } else { 2.0 };
        s += mult * (d[k] * pk / denom).ln_1p();
    }
    s / std::f64::consts::LN_2 / n as f64
}

/// `points` values spaced evenly in `log10` from `10^lo` to `10^(lo + span)`: the end points
/// themselves (`ends = true`) or the midpoints of `points` equal cells (`ends = false`).
fn log_grid(lo: f64, span: f64, points: usize, ends: bool) -> Vec<f64> {
    (0..points)
        .map(|i| {
            if ends {
                10f64.powf(lo + span * i as f64 / (points - 1).max(1) as f64)
            } else {
                10f64.powf(lo + span * (i as f64 + 0.5) / points as f64)
            }
        })
        .collect()
}

/// `ura-menu-near-optimal` (3.5, Fig 3-7): at n = 2^K - 1, the best of the menu (the empty
/// occluder and Singer masks at every scale 2^k - 1, stretched to n) against the exhaustive optimum.
pub fn ura_menu(p: &Params) -> Result<Outcome, ClaimError> {
    let n = p.u64("n")? as usize;
    let snrs = p.u64("snr_points")? as usize;
    let betas_n = p.u64("beta_points")? as usize;
    if !(n + 1).is_power_of_two() || n > 20 {
        return Err(ClaimError::Param {
            key: "n".into(),
            message: "must be 2^K - 1 and at most 20 for the exhaustive search".into(),
        });
    }
    let menu: Vec<(String, Vec<f64>)> = singer_menu(n)
        .map_err(ClaimError::Check)?
        .into_iter()
        .map(|e| (e.scale, e.mask))
        .map(|(m, a)| {
            (
                if m == 1 {
                    "empty".to_string()
                } else {
                    format!("singer-{m}")
                },
                a,
            )
        })
        .collect();
    let half = |a: &[f64]| -> Vec<f64> { crate::info::mi::power_spectrum(a)[..=n / 2].to_vec() };
    // Every balanced stretching of every menu entry (the seed does not say which it uses).
    let mut variants: Vec<(f64, Vec<f64>)> = vec![];
    for e in singer_menu(n).map_err(ClaimError::Check)? {
        let seq: Vec<u8> = if e.scale == 1 {
            vec![1]
        } else {
            crate::families::Family::Singer
                .construct(e.scale as u64)
                .map_err(|x| ClaimError::Check(x.to_string()))?
                .seq
        };
        for a in balanced_stretches(&seq, n, 10_000) {
            variants.push((a.iter().sum::<f64>() / n as f64, half(&a)));
        }
    }
    let all: Vec<(f64, Vec<f64>)> = (1u32..1 << n)
        .map(|x| {
            let a: Vec<f64> = (0..n).map(|i| (x >> i & 1) as f64).collect();
            (a.iter().sum::<f64>() / n as f64, half(&a))
        })
        .collect();
    let menu_h: Vec<(f64, Vec<f64>)> = menu
        .iter()
        .map(|(_, a)| (a.iter().sum::<f64>() / n as f64, half(a)))
        .collect();
    let (thetas, betas) = (log_grid(-2.0, 7.0, snrs, true), log_grid(-3.0, 3.0, betas_n, false));
    use rayon::prelude::*;
    let rows: Vec<(f64, f64, f64, usize, bool, f64)> = thetas
        .par_iter()
        .flat_map(|&t| betas.par_iter().map(move |&b| (t, b)))
        .map(|(t, b)| {
            let model =
                design_model(t, b, 0.0).expect("grid conditions are valid: theta > 0, beta clamped into (0, 1)");
            let d = model.scene_spectrum(n).unwrap_or_default();
            let best_all = all
                .iter()
                .map(|(pp, h)| mi_from_half(h, n, &d, model.noise.power(*pp)))
                .fold(f64::NEG_INFINITY, f64::max);
            let (bi, best_menu) = menu_h
                .iter()
                .enumerate()
                .map(|(i, (pp, h))| (i, mi_from_half(h, n, &d, model.noise.power(*pp))))
                .fold((0, f64::NEG_INFINITY), |acc, x| if x.1 > acc.1 { x } else { acc });
            let best_var = variants
                .iter()
                .map(|(pp, h)| mi_from_half(h, n, &d, model.noise.power(*pp)))
                .fold(f64::NEG_INFINITY, f64::max);
            let gap = (best_all - best_menu) / best_all;
            let gap_var = (best_all - best_var) / best_all;
            (
                t,
                b,
                gap,
                bi,
                best_menu <= best_all * (1.0 + 1e-12) && best_var <= best_all * (1.0 + 1e-12),
                gap_var,
            )
        })
        .collect();
    let worst = rows
        .iter()
        .copied()
        .fold((0.0, 0.0, f64::NEG_INFINITY, 0, true, 0.0), |a, r| {
            if r.2 > a.2 {
                r
            } else {
                a
            }
        });
    let never_beats = rows.iter().all(|r| r.4);
    let mut counts = vec![0usize; menu.len()];
    for r in &rows {
        counts[r.3] += 1;
    }
    let ev = vec![
        format!("n = {n}, W = 1, J = 0, per pixel, exponential-decay prior (u_k = 2k/n, Z = 1); {snrs} SNRs theta in [1e-2, 1e5] x {betas_n} betas in [1e-3, 1]; exhaustive over all {} nonzero masks", all.len()),
        format!("menu: {:?}; chosen per condition: {:?}", menu.iter().map(|m| m.0.clone()).collect::<Vec<_>>(), counts),
        format!("worst relative gap of the best menu entry to the exhaustive optimum: {:.4}% at theta = {:.3e}, beta = {:.3e}", 100.0 * worst.2, worst.0, worst.1),
        format!("the menu never beats the exhaustive optimum: {never_beats}"),
        format!(
            "with the best of all {} balanced stretchings (each cell of a length-m mask covering floor(n/m) or ceil(n/m) pixels), the worst gap is {:.4}%",
            variants.len(),
            100.0 * rows.iter().map(|r| r.5).fold(0.0, f64::max)
        ),
    ];
    let worst_var = rows.iter().map(|r| r.5).fold(0.0, f64::max);
    let mut ev = ev;
    // Fig 3-8: at a larger n = 2^K - 1, the menu against greedy bit-flip search started from
    // the best menu entry and from random rows (greedy can only improve on its start).
    let gn = p.u64_or("greedy_n", 0)? as usize;
    if gn > 0 {
        let gm = singer_menu(gn).map_err(ClaimError::Check)?;
        let starts = p.u64_or("greedy_random_starts", 2)? as usize;
        let conds: Vec<(f64, f64)> = log_grid(-1.0, 5.0, 4, true)
            .into_iter()
            .flat_map(|t| [0.01, 0.3].into_iter().map(move |b| (t, b)))
            .collect();
        let res: Result<Vec<(f64, f64, f64, f64)>, ClaimError> = conds
            .par_iter()
            .map(|&(t, b)| {
                let model = design_model(t, b, 0.0).map_err(ce)?;
                let scale = winning_scale(&gm, &model).map_err(ce)?;
                let start = &gm
                    .iter()
                    .find(|e| e.scale == scale)
                    .expect("winner is in the menu")
                    .mask;
                let menu_mi = mi_circulant(start, &model).map_err(ce)?.seed_bits;
                let mut best = crate::design::greedy::greedy_mi(start, &model, 50).map_err(ce)?.1;
                for r in 0..starts {
                    use rand::{RngExt, SeedableRng};
                    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
                    rng.set_stream(r as u64 + 1);
                    let a: Vec<f64> = (0..gn).map(|_| (rng.random::<f64>() < 0.5) as u8 as f64).collect();
                    best = best.max(crate::design::greedy::greedy_mi(&a, &model, 50).map_err(ce)?.1);
                }
                Ok((t, b, menu_mi, best))
            })
            .collect();
        let res = res?;
        let worst_g = res.iter().map(|r| (r.3 - r.2) / r.3).fold(0.0, f64::max);
        for r in &res {
            ev.push(format!(
                "n = {gn}, theta = {:.1e}, beta = {}: best menu {:.4} bits, best greedy {:.4} bits (menu short by {:.3}%)",
                r.0,
                r.1,
                r.2,
                r.3,
                100.0 * (r.3 - r.2) / r.3
            ));
        }
        ev.push(format!(
            "n = {gn}: greedy search ({starts} random starts plus the menu winner) beats the menu by at most {:.3}%",
            100.0 * worst_g
        ));
    }
    let v = if !never_beats {
        Verdict::Refuted
    } else if worst.2 <= 0.002 {
        Verdict::Holds
    } else {
        Verdict::Refuted
    };
    let mut o = Outcome::new(
        v,
        format!(
            "worst gap of the menu to the optimum at n = {n}: {:.3}% over {} conditions",
            100.0 * worst.2,
            rows.len()
        ),
    );
    if v == Verdict::Refuted && never_beats {
        o = o.with_correction(format!(
            "with the menu stretched by a_j = s[floor(j m / n)], the gap reaches {:.3}% > 0.2% at theta = {:.3e}, beta = {:.3e}; with the best of every balanced stretching it is still {:.3}% (the seed does not say how it resamples its menu)",
            100.0 * worst.2, worst.0, worst.1, 100.0 * worst_var
        ));
    }
    Ok(o.with_evidence(ev))
}

/// `effective-pixels` (3.4, Fig 3-6): the winning menu scale over (SNR, beta).
pub fn effective_pixels(p: &Params) -> Result<Outcome, ClaimError> {
    let n = p.u64("n")? as usize;
    let snrs = p.u64("snr_points")? as usize;
    let betas_n = p.u64("beta_points")? as usize;
    if !(n + 1).is_power_of_two() {
        return Err(ClaimError::Param {
            key: "n".into(),
            message: "must be 2^K - 1".into(),
        });
    }
    let entries = singer_menu(n).map_err(ClaimError::Check)?;
    let (thetas, betas) = (log_grid(-2.0, 8.0, snrs, true), log_grid(-3.0, 3.0, betas_n, false));
    let winner = |t: f64, b: f64| -> Result<usize, ClaimError> {
        winning_scale(&entries, &design_model(t, b, 0.0).map_err(ce)?).map_err(ce)
    };
    let grid = effective_pixel_map(&entries, &thetas, &betas).map_err(ce)?;
    let up_snr = (0..betas.len()).all(|j| (1..thetas.len()).all(|i| grid[i][j] >= grid[i - 1][j]));
    let up_beta = (0..thetas.len()).all(|i| (1..betas.len()).all(|j| grid[i][j] >= grid[i][j - 1]));
    // "Low enough SNR gives few pixels" is an existence statement: search theta downward.
    let mut theta_low = None;
    for k in 2..=12 {
        let t = 10f64.powi(-k);
        let mut all_low = true;
        for &b in &betas {
            all_low &= winner(t, b)? <= 3;
        }
        if all_low {
            theta_low = Some(t);
            break;
        }
    }
    let low_snr_low = theta_low.is_some();
    let corr_high_snr = grid[thetas.len() - 1][0] >= 63;
    let mut ev = vec![format!(
        "n = {n}, menu scales {:?}, W = 1, J = 0, per pixel, exponential-decay prior (u_k = 2k/n, Z = 1); theta in [1e-2, 1e6] ({snrs} points), beta in [1e-3, 1] ({betas_n} points)",
        entries.iter().map(|m| m.scale).collect::<Vec<_>>()
    )];
    for (i, &t) in thetas.iter().enumerate() {
        ev.push(format!("theta = {t:.2e}: effective pixels over beta = {:?}", grid[i]));
    }
    ev.push(format!("non-decreasing in SNR at every beta: {up_snr}; non-decreasing in beta (less correlation) at every SNR: {up_beta}"));
    ev.push(format!(
        "an SNR low enough for at most 3 effective pixels at every beta: {}; the most correlated scene reaches >= 63 pixels at the highest SNR: {corr_high_snr}",
        theta_low.map_or("none down to theta = 1e-12".to_string(), |t| format!("theta = {t:.0e}"))
    ));
    let v = if up_snr && up_beta && low_snr_low && corr_high_snr {
        Verdict::Supported
    } else {
        Verdict::Refuted
    };
    Ok(Outcome::new(
        v,
        format!(
            "effective pixels rise with SNR ({up_snr}) and with beta ({up_beta}); {} grid points",
            thetas.len() * betas.len()
        ),
    )
    .with_evidence(ev))
}
