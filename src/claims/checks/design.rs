//! Claims of thesis 3.4, 3.5, 3.10, 3.13 and 4.1.2 (design): `mse-mi-agree`,
//! `pinhole-optimal-size`, `edge-vs-pinhole`, `ura-menu-near-optimal`, `effective-pixels`.

use super::fmt_vals;
use crate::claims::params::{out_of_range, Check};
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::design::edge::edge_mi;
use crate::design::menu::{balanced_stretches, best_entry, effective_pixel_map, singer_menu, MenuEntry};
use crate::design::pinhole::{optimal_box, CirculantTable};
use crate::info::apertures::box_aperture;
use crate::info::mi::{mi_circulant, mse_circulant, resolved_modes};
use crate::info::model::{DecayExponent, DecayNormaliser, Model, Noise, Normalisation, Prior};
use crate::stats::{log_grid, pearson, spearman, Correlation};
use rayon::prelude::*;
use serde::Deserialize;

/// Which association measure a "correlated" reads as.
#[derive(Debug, Clone, Copy, Deserialize, serde::Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Association {
    /// Pearson's linear correlation of the two scores.
    Pearson,
    /// Spearman's rank correlation.
    Spearman,
}

/// `mse-mi-agree` (3.10, Fig 3-17).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MseMiAgree {
    random_masks: u64,
    random_n: u64,
    exhaustive_n: u64,
    seed: u64,
    /// `[t, W, J, theta]`.
    condition: [f64; 4],
    normalisation: Normalisation,
    measure: Association,
    very_high: f64,
    high: f64,
}

impl Check for MseMiAgree {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let [t, w, j, theta] = self.condition;
        let model = Model::new(theta, Noise::new(w, j)?, Prior::Iid, self.normalisation)?;
        let eval = |masks: &[Vec<f64>]| -> Result<(Vec<f64>, Vec<f64>), ClaimError> {
            let mut mi = Vec::new();
            let mut neg_mse = Vec::new();
            for a in masks {
                mi.push(mi_circulant(a, &model)?.mi_bits);
                neg_mse.push(-mse_circulant(a, &model, t)?);
            }
            Ok((mi, neg_mse))
        };
        let ne = self.exhaustive_n as usize;
        let table = CirculantTable::new(ne)?;
        let all: Vec<Vec<f64>> = (0..table.len()).map(|i| table.mask(i)).collect();
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(self.seed);
        let random: Vec<Vec<f64>> = (0..self.random_masks)
            .map(|_| crate::info::montecarlo::RandomMask::OnOff { p: 0.5 }.sample(self.random_n as usize, &mut rng))
            .collect();
        let mut ev = vec![format!(
            "t = {t}, W = {w}, J = {j}, theta = {theta}, IID scene, {} normalisation; score pairs (MI, -MSE) with MSE = sum_k [1/d_k + t |a_hat_k|^2/(n(W + pJ))]^-1; measure {}",
            self.normalisation, self.measure
        )];
        let mut lows: Vec<f64> = Vec::new();
        let mut values: Vec<Correlation> = Vec::new();
        for (name, masks) in [
            (format!("all {} nonzero binary circulants, n = {ne}", all.len()), &all),
            (
                format!("{} random Bernoulli(1/2) masks, n = {}", random.len(), self.random_n),
                &random,
            ),
        ] {
            let (mi, nm) = eval(masks)?;
            let (p, s) = (pearson(&mi, &nm), spearman(&mi, &nm));
            let c = match self.measure {
                Association::Pearson => p,
                Association::Spearman => s,
            };
            let best_mi = (0..mi.len()).max_by(|&a, &b| mi[a].total_cmp(&mi[b])).unwrap_or(0);
            let best_mse = (0..nm.len()).max_by(|&a, &b| nm[a].total_cmp(&nm[b])).unwrap_or(0);
            let pair = if best_mi != best_mse {
                format!(
                    "the MI-best mask #{best_mi} (MI {:.3}, MSE {:.4}) and the MSE-best #{best_mse} (MI {:.3}, MSE {:.4}) differ",
                    mi[best_mi], -nm[best_mi], mi[best_mse], -nm[best_mse]
                )
            } else {
                format!("mask #{best_mi} is best by both scores")
            };
            ev.push(format!(
                "{name}: Pearson r = {:.4} [{:.4}, {:.4}]; Spearman rho = {:.4} [{:.4}, {:.4}]; {pair}",
                p.r, p.interval.0, p.interval.1, s.r, s.interval.0, s.interval.1
            ));
            lows.push(c.interval.0);
            values.push(c);
        }
        let shown = values
            .iter()
            .map(|c| format!("{:.3} [{:.3}, {:.3}]", c.r, c.interval.0, c.interval.1))
            .collect::<Vec<_>>()
            .join(" and ");
        let o = if lows.iter().all(|&lo| lo >= self.very_high) {
            Outcome::new(
                Verdict::Supported,
                format!(
                    "very high correlation ({}, whole 95% interval at least {}): {shown}",
                    self.measure, self.very_high
                ),
            )
        } else if lows.iter().all(|&lo| lo >= self.high) {
            let (lo, hi) = values
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |a, c| (a.0.min(c.r), a.1.max(c.r)));
            Outcome::new(
                Verdict::HoldsCorrected,
                format!("high but not very high correlation ({}): {shown}", self.measure),
            )
            .with_correction(format!(
                "the two scores are highly correlated ({} {lo:.2} to {hi:.2}, lower 95% bounds {}), below the {} that 'very highly' needs",
                self.measure,
                fmt_vals(&lows, 3),
                self.very_high
            ))
        } else {
            Outcome::new(
                Verdict::Refuted,
                format!("weak correlation ({}): {shown}", self.measure),
            )
        };
        Ok(o.with_evidence(ev))
    }
}

/// The design figures' prior: exponential decay with the thesis' grid conventions.
fn decay_model(theta: f64, beta: f64, w: f64, j: f64) -> Result<Model, ClaimError> {
    let prior = Prior::exp_decay(beta, DecayExponent::TwoKOverN, DecayNormaliser::One)?;
    Ok(Model::new(theta, Noise::new(w, j)?, prior, Normalisation::PerPixel)?)
}

/// `pinhole-optimal-size` (3.13, Fig 3-28).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PinholeOptimalSize {
    n: Vec<u64>,
    snrs: Vec<f64>,
    betas: Vec<f64>,
    w: f64,
    j: f64,
    primary_share: f64,
    dominance: f64,
}

impl Check for PinholeOptimalSize {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let mut ev = vec![format!(
            "exact FFT MI of every box width m = 1..n, per pixel, exponential-decay prior (u_k = 2k/n, Z = 1), W = {}, J = {}; theta in {:?}, beta in {:?}",
            self.w, self.j, self.snrs, self.betas
        )];
        let mut shares = Vec::new();
        let mut grids = Vec::new();
        for &n in &self.n {
            let n = n as usize;
            let mut grid = vec![vec![0.0; self.betas.len()]; self.snrs.len()];
            for (i, &t) in self.snrs.iter().enumerate() {
                for (k, &b) in self.betas.iter().enumerate() {
                    grid[i][k] = optimal_box(n, &decay_model(t, b, self.w, self.j)?)?.0 as f64 / n as f64;
                }
            }
            let logs: Vec<Vec<f64>> = grid.iter().map(|r| r.iter().map(|x| x.ln()).collect()).collect();
            let (s_snr, s_beta) = crate::stats::two_way_shares(&logs);
            shares.push((s_snr, s_beta));
            let rows: Vec<String> = grid
                .iter()
                .zip(&self.snrs)
                .map(|(r, t)| format!("theta {t}: {}", fmt_vals(r, 4)))
                .collect();
            let min_r = grid.iter().flatten().copied().fold(f64::INFINITY, f64::min);
            ev.push(format!(
                "n = {n}: optimal r* = m/n (columns beta {:?}): {}; smallest r* {min_r:.4}",
                self.betas,
                rows.join("; ")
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
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            ev.push(format!(
                "convergence in n: largest change of r* between n = {} and n = {}: {d:.4}",
                self.n[0],
                self.n[self.n.len() - 1]
            ));
        }
        let ok = |&(s, b): &(f64, f64)| s >= self.primary_share && s >= self.dominance * b;
        let v = if shares.iter().all(ok) {
            Verdict::Supported
        } else {
            Verdict::Refuted
        };
        let parts: Vec<String> = self
            .n
            .iter()
            .zip(&shares)
            .zip(&grids)
            .map(|((n, s), g)| {
                let (lo, hi) = g
                    .iter()
                    .flatten()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |a, &x| (a.0.min(x), a.1.max(x)));
                format!(
                    "n = {n}: r* from {lo:.3} to {hi:.3}, SNR explains {:.0}%, beta {:.0}%",
                    100.0 * s.0,
                    100.0 * s.1
                )
            })
            .collect();
        Ok(Outcome::new(v, format!("variance of ln r*: {}", parts.join("; "))).with_evidence(ev))
    }
}

/// `edge-vs-pinhole` (4.1.2, Fig 4-2).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EdgeVsPinhole {
    n: u64,
    snrs: Vec<f64>,
    betas: Vec<f64>,
    w: f64,
    j: f64,
    /// The fixed transmissivities compared; the thesis names `thesis_p`.
    fixed_p: Vec<f64>,
    thesis_p: f64,
}

impl Check for EdgeVsPinhole {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let n = self.n as usize;
        if !self.fixed_p.contains(&self.thesis_p) {
            return Err(out_of_range("fixed_p", "must contain thesis_p"));
        }
        // Percent difference of the edge camera against every box width, per condition.
        let conds: Vec<(f64, f64)> = self
            .snrs
            .iter()
            .flat_map(|&t| self.betas.iter().map(move |&b| (t, b)))
            .collect();
        // Per condition: the optimal pinhole's margin over the edge (%) and the edge's percent
        // difference against every width.
        let rows: Result<Vec<(f64, Vec<f64>)>, ClaimError> = conds
            .par_iter()
            .map(|&(t, b)| {
                let m = decay_model(t, b, self.w, self.j)?;
                let e = edge_mi(n, &m)?;
                let (_, opt) = optimal_box(n, &m)?;
                let diffs: Result<Vec<f64>, ClaimError> = (1..=n)
                    .map(|w| Ok(100.0 * (e - mi_circulant(&box_aperture(n, w)?, &m)?.mi_bits) / e))
                    .collect();
                Ok((100.0 * (opt - e) / e, diffs?))
            })
            .collect();
        let rows = rows?;
        let beaten = rows.iter().filter(|r| r.0 > 0.0).count();
        let margin = rows.iter().map(|r| r.0).fold(f64::INFINITY, f64::min);
        // Mean |percent difference| against each width m.
        let mean_abs: Vec<f64> = (0..n)
            .map(|w| rows.iter().map(|r| r.1[w].abs()).sum::<f64>() / rows.len() as f64)
            .collect();
        let width = |p: f64| ((p * n as f64).round() as usize).clamp(1, n);
        let fixed: Vec<(f64, f64)> = self.fixed_p.iter().map(|&p| (p, mean_abs[width(p) - 1])).collect();
        let closest_fixed = fixed
            .iter()
            .copied()
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((f64::NAN, f64::NAN));
        let (best_w, best_d) = mean_abs
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .map(|(i, d)| (i + 1, *d))
            .unwrap_or((0, f64::NAN));
        let thesis_d = mean_abs[width(self.thesis_p) - 1];
        let mut ev = vec![format!(
            "n = {n}; edge camera A_ij = 1/n for j <= i (dense log det); pinholes: circulant boxes of every width (FFT); theta in {:?}, beta in {:?}, W = {}, J = {}",
            self.snrs, self.betas, self.w, self.j
        )];
        ev.push(format!(
            "the optimally sized pinhole beats the edge camera at {beaten} of {} conditions (smallest margin {margin:.1}%)",
            rows.len()
        ));
        for (p, d) in &fixed {
            let w = width(*p);
            let col: Vec<f64> = rows.iter().map(|r| r.1[w - 1]).collect();
            ev.push(format!(
                "edge against the p = {p} pinhole ({w} cells): mean |difference| {d:.1}% (range {:.1}% .. {:.1}%)",
                col.iter().copied().fold(f64::INFINITY, f64::min),
                col.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            ));
        }
        ev.push(format!(
            "over every width, the pinhole closest to the edge camera on average has p = {:.4} ({best_w} cells, mean |difference| {best_d:.1}%)",
            best_w as f64 / n as f64
        ));
        let o = if beaten < rows.len() {
            Outcome::new(
                Verdict::Refuted,
                format!(
                    "the edge camera beats the optimal pinhole at {} of {} conditions",
                    rows.len() - beaten,
                    rows.len()
                ),
            )
        } else if closest_fixed.0 == self.thesis_p {
            Outcome::new(
                Verdict::Holds,
                format!(
                    "optimal pinhole beats the edge at {beaten}/{} conditions; of p in {:?} the edge is closest to p = {} (mean |difference| {thesis_d:.1}%; best width p = {:.3})",
                    rows.len(),
                    self.fixed_p,
                    self.thesis_p,
                    best_w as f64 / n as f64
                ),
            )
        } else {
            Outcome::new(
                Verdict::HoldsCorrected,
                format!(
                    "optimal pinhole beats the edge at {beaten}/{} conditions; of p in {:?} the edge is closest to p = {}, not {}",
                    rows.len(),
                    self.fixed_p,
                    closest_fixed.0,
                    self.thesis_p
                ),
            )
            .with_correction(format!(
                "the edge camera performs most like a p = {} pinhole (mean |difference| {:.1}% against {thesis_d:.1}% for p = {}); over every width the closest is p = {:.3}",
                closest_fixed.0,
                closest_fixed.1,
                self.thesis_p,
                best_w as f64 / n as f64
            ))
        };
        Ok(o.with_evidence(ev))
    }
}

/// How a menu mask of length `m` is resampled to `n` pixels.
#[derive(Debug, Clone, Copy, Deserialize, serde::Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Resampling {
    /// `a_j = s[floor(j m / n)]`.
    Floor,
    /// The best of every balanced stretching (each cell covering `floor(n/m)` or `ceil(n/m)`).
    BestBalanced,
}

/// `ura-menu-near-optimal` (3.5, Figs 3-7, 3-8).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UraMenu {
    n: u64,
    snr_points: u64,
    beta_points: u64,
    /// `[log10 lo, span]` of the SNR grid (end points included).
    snr_range: [f64; 2],
    /// `[log10 lo, span]` of the beta grid (cell midpoints).
    beta_range: [f64; 2],
    j: f64,
    resampling: Resampling,
    stretch_limit: u64,
    printed_gap: f64,
    greedy_n: u64,
    greedy_random_starts: u64,
    greedy_sweeps: u64,
    greedy_betas: Vec<f64>,
    greedy_snrs: Vec<f64>,
}

impl UraMenu {
    fn menu(&self) -> Result<Vec<MenuEntry>, ClaimError> {
        let n = self.n as usize;
        let base = singer_menu(n)?;
        Ok(match self.resampling {
            Resampling::Floor => base,
            Resampling::BestBalanced => {
                let mut out = Vec::new();
                for e in base {
                    let seq: Vec<u8> = if e.scale == 1 {
                        vec![1]
                    } else {
                        crate::families::Family::Singer.construct(e.scale as u64)?.seq
                    };
                    for a in balanced_stretches(&seq, n, self.stretch_limit as usize) {
                        out.push(MenuEntry { mask: a, ..e.clone() });
                    }
                }
                out
            }
        })
    }
}

impl Check for UraMenu {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let n = self.n as usize;
        if !(n + 1).is_power_of_two() {
            return Err(out_of_range("n", "must be 2^K - 1"));
        }
        let menu = self.menu()?;
        let table = CirculantTable::new(n)?;
        let thetas = log_grid(self.snr_range[0], self.snr_range[1], self.snr_points as usize, true);
        let betas = log_grid(self.beta_range[0], self.beta_range[1], self.beta_points as usize, false);
        let conds: Vec<(f64, f64)> = thetas
            .iter()
            .flat_map(|&t| betas.iter().map(move |&b| (t, b)))
            .collect();
        let rows: Result<Vec<(f64, f64, f64, usize)>, ClaimError> = conds
            .par_iter()
            .map(|&(t, b)| {
                let m = decay_model(t, b, 1.0, self.j)?;
                let (_, best_all) = table.best(&m)?;
                let (bi, best_menu) = best_entry(&menu, &m)?;
                Ok((t, b, (best_all - best_menu) / best_all, menu[bi].scale))
            })
            .collect();
        let rows = rows?;
        let worst = rows
            .iter()
            .copied()
            .fold((0.0, 0.0, f64::NEG_INFINITY, 0), |a, r| if r.2 > a.2 { r } else { a });
        let never_beats = rows.iter().all(|r| r.2 >= 0.0);
        let scales: Vec<usize> = {
            let mut s: Vec<usize> = menu.iter().map(|e| e.scale).collect();
            s.dedup();
            s
        };
        let counts: Vec<usize> = scales
            .iter()
            .map(|s| rows.iter().filter(|r| r.3 == *s).count())
            .collect();
        let mut ev = vec![
            format!(
                "n = {n}, W = 1, J = {}, per pixel, exponential-decay prior (u_k = 2k/n, Z = 1); {} SNRs theta in [{:.0e}, {:.0e}] x {} betas; exhaustive over all {} nonzero masks; menu resampling {} ({} masks)",
                self.j,
                thetas.len(),
                thetas[0],
                thetas[thetas.len() - 1],
                betas.len(),
                table.len(),
                self.resampling,
                menu.len()
            ),
            format!("menu scales {scales:?} chosen at {counts:?} conditions"),
            format!(
                "worst relative gap of the best menu entry to the exhaustive optimum: {:.4}% at theta = {:.3e}, beta = {:.3e}",
                100.0 * worst.2,
                worst.0,
                worst.1
            ),
            format!("the menu never beats the exhaustive optimum: {never_beats}"),
        ];
        // Fig 3-8: at a larger n = 2^K - 1, the menu against greedy bit-flip search started from
        // the best menu entry and from random rows.
        let gn = self.greedy_n as usize;
        if gn > 0 {
            let gm = singer_menu(gn)?;
            let gconds: Vec<(f64, f64)> = self
                .greedy_snrs
                .iter()
                .flat_map(|&t| self.greedy_betas.iter().map(move |&b| (t, b)))
                .collect();
            let res: Result<Vec<(f64, f64, f64, f64)>, ClaimError> = gconds
                .par_iter()
                .map(|&(t, b)| {
                    let m = decay_model(t, b, 1.0, self.j)?;
                    let (wi, menu_mi) = best_entry(&gm, &m)?;
                    let sweeps = self.greedy_sweeps as usize;
                    let mut best = crate::design::greedy::greedy_mi(&gm[wi].mask, &m, sweeps)?.1;
                    for r in 0..self.greedy_random_starts {
                        use rand::{RngExt, SeedableRng};
                        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
                        rng.set_stream(r + 1);
                        let a: Vec<f64> = (0..gn).map(|_| (rng.random::<f64>() < 0.5) as u8 as f64).collect();
                        best = best.max(crate::design::greedy::greedy_mi(&a, &m, sweeps)?.1);
                    }
                    Ok((t, b, menu_mi, best))
                })
                .collect();
            let res = res?;
            for r in &res {
                ev.push(format!(
                    "n = {gn}, theta = {:.1e}, beta = {}: best menu {:.4} bits, best greedy {:.4} bits (menu ahead by {:.3}%)",
                    r.0,
                    r.1,
                    r.2,
                    r.3,
                    100.0 * (r.2 - r.3) / r.2
                ));
            }
            let worst_g = res.iter().map(|r| (r.3 - r.2) / r.2).fold(f64::NEG_INFINITY, f64::max);
            ev.push(format!(
                "n = {gn}: greedy search ({} random starts plus the menu winner) beats the menu by at most {:.3}% (negative: the menu is ahead everywhere)",
                self.greedy_random_starts,
                100.0 * worst_g
            ));
        }
        let v = if !never_beats || worst.2 > self.printed_gap {
            Verdict::Refuted
        } else {
            Verdict::Holds
        };
        let mut o = Outcome::new(
            v,
            format!(
                "worst gap of the menu ({} resampling) to the optimum at n = {n}: {:.3}% over {} conditions (the thesis: within {}%)",
                self.resampling,
                100.0 * worst.2,
                rows.len(),
                100.0 * self.printed_gap
            ),
        );
        if v == Verdict::Refuted {
            o = o.with_correction(format!(
                "the gap reaches {:.3}% > {}% at theta = {:.3e}, beta = {:.3e}",
                100.0 * worst.2,
                100.0 * self.printed_gap,
                worst.0,
                worst.1
            ));
        }
        Ok(o.with_evidence(ev))
    }
}

/// How "effective pixels" is counted.
#[derive(Debug, Clone, Copy, Deserialize, serde::Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum PixelCount {
    /// The scale of the best menu entry (thesis 3.4).
    MenuScale,
    /// Frequencies of the best menu entry resolved above the noise (SNR at least 1).
    ResolvedModes,
}

/// `effective-pixels` (3.4, Fig 3-6).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EffectivePixels {
    n: u64,
    snr_points: u64,
    beta_points: u64,
    snr_range: [f64; 2],
    beta_range: [f64; 2],
    count: PixelCount,
    low_snr_search: [i32; 2],
    low_snr_pixels: u64,
    high_snr_min_pixels: u64,
}

impl EffectivePixels {
    fn pixels(&self, menu: &[MenuEntry], t: f64, b: f64) -> Result<usize, ClaimError> {
        let m = crate::design::design_model(t, b, 0.0)?;
        let (i, _) = best_entry(menu, &m)?;
        Ok(match self.count {
            PixelCount::MenuScale => menu[i].scale,
            PixelCount::ResolvedModes => resolved_modes(&menu[i].mask, &m, 1.0)?,
        })
    }
}

impl Check for EffectivePixels {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let n = self.n as usize;
        if !(n + 1).is_power_of_two() {
            return Err(out_of_range("n", "must be 2^K - 1"));
        }
        let menu = singer_menu(n)?;
        let thetas = log_grid(self.snr_range[0], self.snr_range[1], self.snr_points as usize, true);
        let betas = log_grid(self.beta_range[0], self.beta_range[1], self.beta_points as usize, false);
        let grid: Vec<Vec<usize>> = match self.count {
            PixelCount::MenuScale => effective_pixel_map(&menu, &thetas, &betas)?,
            PixelCount::ResolvedModes => {
                let mut g = Vec::new();
                for &t in &thetas {
                    g.push(
                        betas
                            .iter()
                            .map(|&b| self.pixels(&menu, t, b))
                            .collect::<Result<Vec<_>, _>>()?,
                    );
                }
                g
            }
        };
        let up_snr = (0..betas.len()).all(|j| (1..thetas.len()).all(|i| grid[i][j] >= grid[i - 1][j]));
        let up_beta = (0..thetas.len()).all(|i| (1..betas.len()).all(|j| grid[i][j] >= grid[i][j - 1]));
        // "Low enough SNR gives few pixels" is an existence statement: search theta downward.
        let mut theta_low = None;
        for k in self.low_snr_search[0]..=self.low_snr_search[1] {
            let t = 10f64.powi(-k);
            let mut all_low = true;
            for &b in &betas {
                all_low &= self.pixels(&menu, t, b)? as u64 <= self.low_snr_pixels;
            }
            if all_low {
                theta_low = Some(t);
                break;
            }
        }
        let top = grid[thetas.len() - 1][0];
        let corr_high = top as u64 >= self.high_snr_min_pixels;
        let mut ev = vec![format!(
            "n = {n}, menu scales {:?}, W = 1, J = 0, per pixel, exponential-decay prior (u_k = 2k/n, Z = 1); count {}; theta in [{:.0e}, {:.0e}] ({} points), beta in [{:.1e}, {:.1e}] ({} points)",
            menu.iter().map(|m| m.scale).collect::<Vec<_>>(),
            self.count,
            thetas[0],
            thetas[thetas.len() - 1],
            thetas.len(),
            betas[0],
            betas[betas.len() - 1],
            betas.len()
        )];
        for (i, &t) in thetas.iter().enumerate() {
            ev.push(format!("theta = {t:.2e}: effective pixels over beta = {:?}", grid[i]));
        }
        ev.push(format!(
            "non-decreasing in SNR at every beta: {up_snr}; non-decreasing in beta (less correlation) at every SNR: {up_beta}"
        ));
        ev.push(format!(
            "the lowest SNR with at most {} pixels at every beta: {}; the most correlated scene at the highest SNR: {top} pixels (at least {}: {corr_high})",
            self.low_snr_pixels,
            theta_low.map_or("none in the search".to_string(), |t| format!("theta = {t:.0e}")),
            self.high_snr_min_pixels
        ));
        let v = if up_snr && up_beta && theta_low.is_some() && corr_high {
            Verdict::Supported
        } else {
            Verdict::Refuted
        };
        Ok(Outcome::new(
            v,
            format!(
                "{}: rises with SNR ({up_snr}) and with beta ({up_beta}); few pixels at low SNR ({}); the most correlated scene reaches {top} ({corr_high}); {} grid points",
                self.count,
                theta_low.is_some(),
                thetas.len() * betas.len()
            ),
        )
        .with_evidence(ev))
    }
}

super::display_by_name!(Association);

super::display_by_name!(Resampling);

super::display_by_name!(PixelCount);
