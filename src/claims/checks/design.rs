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
    /// The normalisation of the MI score.
    mi_normalisation: Normalisation,
    /// The normalisation of the MSE score (thesis 3.10 prints the two formulas side by side).
    mse_normalisation: Normalisation,
    measure: Association,
    very_high: f64,
    high: f64,
}

impl Check for MseMiAgree {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let [t, w, j, theta] = self.condition;
        let mi_model = Model::new(theta, Noise::new(w, j)?, Prior::Iid, self.mi_normalisation)?;
        let mse_model = Model::new(theta, Noise::new(w, j)?, Prior::Iid, self.mse_normalisation)?;
        let eval = |masks: &[Vec<f64>]| -> Result<(Vec<f64>, Vec<f64>), ClaimError> {
            let mut mi = Vec::new();
            let mut neg_mse = Vec::new();
            for a in masks {
                mi.push(mi_circulant(a, &mi_model)?.mi_bits);
                neg_mse.push(-mse_circulant(a, &mse_model, t)?);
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
            "t = {t}, W = {w}, J = {j}, theta = {theta}, IID scene; MI {}, MSE {}; score pairs (MI, -MSE) with MSE = sum_k [1/d_k + t |a_hat_k|^2/(n(W + pJ))]^-1; measure {}",
            super::info::norm_name(self.mi_normalisation),
            super::info::norm_name(self.mse_normalisation),
            self.measure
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

/// The model conventions a design claim declares in its file: the scene normalisation, the
/// exponent convention `u_k` and the normaliser `Z` of the exponential-decay prior.
#[derive(Debug, Clone, Copy)]
struct Conventions {
    normalisation: Normalisation,
    exponent: DecayExponent,
    z: DecayNormaliser,
}

impl Conventions {
    /// The exponential-decay model at `(theta, beta)` with noise `(W, J)`.
    fn model(&self, theta: f64, beta: f64, w: f64, j: f64) -> Result<Model, crate::info::InfoError> {
        let prior = Prior::exp_decay(beta, self.exponent, self.z)?;
        Model::new(theta, Noise::new(w, j)?, prior, self.normalisation)
    }

    /// `total (d_i = theta/n), exponential-decay prior (two-k-over-n, one)`.
    fn describe(&self) -> String {
        format!(
            "{}, exponential-decay prior (u_k {}, Z {})",
            super::info::norm_name(self.normalisation),
            self.exponent,
            self.z
        )
    }
}

/// The declared conventions of a checker struct with `normalisation`, `exponent`, `z` fields.
macro_rules! conventions {
    ($s:expr) => {
        Conventions {
            normalisation: $s.normalisation,
            exponent: $s.exponent,
            z: $s.z,
        }
    };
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
    normalisation: Normalisation,
    exponent: DecayExponent,
    z: DecayNormaliser,
}

impl Check for PinholeOptimalSize {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let mut ev = vec![format!(
            "exact FFT MI of every box width m = 1..n, {}, W = {}, J = {}; theta in {:?}, beta in {:?}",
            conventions!(self).describe(),
            self.w,
            self.j,
            self.snrs,
            self.betas
        )];
        let mut shares = Vec::new();
        let mut grids = Vec::new();
        for &n in &self.n {
            let n = n as usize;
            let mut grid = vec![vec![0.0; self.betas.len()]; self.snrs.len()];
            for (i, &t) in self.snrs.iter().enumerate() {
                for (k, &b) in self.betas.iter().enumerate() {
                    grid[i][k] = optimal_box(n, &conventions!(self).model(t, b, self.w, self.j)?)?.0 as f64 / n as f64;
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

/// Of which camera's MI a percent difference is taken.
#[derive(Debug, Clone, Copy, Deserialize, serde::Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum PercentOf {
    /// `100 (MI_edge - MI_box) / MI_edge`.
    Edge,
    /// `100 (MI_edge - MI_box) / MI_box`.
    Pinhole,
}

/// The fraction `a/b` with `1 <= b <= max_den` nearest to `x` in `[0, 1]` (ties: the smaller
/// denominator), as `(a, b)`.
fn nearest_fraction(x: f64, max_den: u64) -> (u64, u64) {
    let mut best = (0, 1, f64::INFINITY);
    for b in 1..=max_den.max(1) {
        for a in 0..=b {
            let d = (x - a as f64 / b as f64).abs();
            if d < best.2 - 1e-15 {
                best = (a, b, d);
            }
        }
    }
    let g = num_integer::gcd(best.0, best.1).max(1);
    (best.0 / g, best.1 / g)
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
    /// Fixed transmissivities shown as evidence beside the thesis' `thesis_p`.
    fixed_p: Vec<f64>,
    thesis_p: f64,
    /// The thesis' `p` is a fraction of this denominator at most: the best width agrees with
    /// it when it is nearer to it than to any other such fraction.
    fraction_denominator: u64,
    /// The percentage's reference: `edge` (100 (MI_edge - MI_box) / MI_edge) or `pinhole`.
    percent_of: PercentOf,
    normalisation: Normalisation,
    exponent: DecayExponent,
    z: DecayNormaliser,
}

impl Check for EdgeVsPinhole {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let n = self.n as usize;
        if !self.fixed_p.contains(&self.thesis_p) {
            return Err(out_of_range("fixed_p", "must contain thesis_p"));
        }
        if !(1..=64).contains(&self.fraction_denominator) {
            return Err(out_of_range("fraction_denominator", "1..=64"));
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
                let m = conventions!(self).model(t, b, self.w, self.j)?;
                let e = edge_mi(n, &m)?;
                let (_, opt) = optimal_box(n, &m)?;
                let pct = |b: f64| match self.percent_of {
                    PercentOf::Edge => 100.0 * (e - b) / e,
                    PercentOf::Pinhole => 100.0 * (e - b) / b,
                };
                let diffs: Result<Vec<f64>, ClaimError> = (1..=n)
                    .map(|w| Ok(pct(mi_circulant(&box_aperture(n, w)?, &m)?.mi_bits)))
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
        let p_best = best_w as f64 / n as f64;
        let (fa, fb) = nearest_fraction(p_best, self.fraction_denominator);
        let (ta, tb) = nearest_fraction(self.thesis_p, self.fraction_denominator);
        ev.push(format!(
            "the best width's p = {p_best:.4} is nearest to {fa}/{fb} among fractions of denominator at most {}; the thesis' p = {} is {ta}/{tb}; percentages of the {} camera's MI",
            self.fraction_denominator, self.thesis_p, self.percent_of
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
        } else if (fa, fb) == (ta, tb) {
            Outcome::new(
                Verdict::Holds,
                format!(
                    "optimal pinhole beats the edge at {beaten}/{} conditions (smallest margin {margin:.1}%); over every width the edge camera is closest on average to p = {p_best:.3} (mean |difference| {best_d:.1}%), nearest to the thesis' {fa}/{fb} (mean |difference| {thesis_d:.1}% there)",
                    rows.len()
                ),
            )
        } else {
            Outcome::new(
                Verdict::HoldsCorrected,
                format!(
                    "optimal pinhole beats the edge at {beaten}/{} conditions (smallest margin {margin:.1}%); over every width the edge camera is closest on average to p = {p_best:.3} ({fa}/{fb}, mean |difference| {best_d:.1}%), not {ta}/{tb} ({thesis_d:.1}%)",
                    rows.len()
                ),
            )
            .with_correction(format!(
                "the edge camera performs most like a pinhole of p = {p_best:.3}, about {fa}/{fb} (mean |difference| {best_d:.1}% against {thesis_d:.1}% for p = {}); of the fixed sizes {:?} the closest is p = {}",
                self.thesis_p,
                self.fixed_p,
                closest_fixed.0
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
    normalisation: Normalisation,
    exponent: DecayExponent,
    z: DecayNormaliser,
    w: f64,
    /// Local refinement stops when the worst gap moves by less than this (absolute).
    refine_tolerance: f64,
    max_refinements: u64,
    /// Kicks of the iterated local search from the menu (evidence only).
    local_kicks: u64,
    /// Seed of those kicks.
    local_seed: u64,
    /// Relative gap under which local search counts as having reached the optimum.
    reached_tolerance: f64,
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
        // The worst relative gap of the best menu entry to the exhaustive optimum at a condition:
        // (theta, beta, gap, scale of the best menu entry).
        let gap_at = |t: f64, b: f64| -> Result<(f64, f64, f64, usize), ClaimError> {
            let m = conventions!(self).model(t, b, self.w, self.j)?;
            let (_, best_all) = table.best(&m)?;
            let (bi, best_menu) = best_entry(&menu, &m)?;
            Ok((t, b, (best_all - best_menu) / best_all, menu[bi].scale))
        };
        // The gap left after local search from the menu's best entry (design::local), at a
        // condition: (theta, beta, gap, cells changed).
        let local_gap_at = |t: f64, b: f64| -> Result<(f64, f64, f64, usize), ClaimError> {
            let m = conventions!(self).model(t, b, self.w, self.j)?;
            let (_, best_all) = table.best(&m)?;
            let r = crate::design::local::local_search_menu(
                &menu,
                &m,
                crate::design::rank::LOCAL_SEARCH_MOVES_PER_CELL * n,
                self.local_kicks as usize,
                self.local_seed,
            )?;
            Ok((t, b, (best_all - r.mi_bits) / best_all, r.cells_changed))
        };
        let conditions = |thetas: &[f64], betas: &[f64]| -> Vec<(f64, f64)> {
            thetas
                .iter()
                .flat_map(|&t| betas.iter().map(move |&b| (t, b)))
                .collect()
        };
        let over = |thetas: &[f64], betas: &[f64]| -> Result<Vec<(f64, f64, f64, usize)>, ClaimError> {
            conditions(thetas, betas)
                .par_iter()
                .map(|&(t, b)| gap_at(t, b))
                .collect()
        };
        let worst_of = |rows: &[(f64, f64, f64, usize)], start| {
            rows.iter()
                .copied()
                .fold(start, |a: (f64, f64, f64, usize), r| if r.2 > a.2 { r } else { a })
        };
        let rows = over(&thetas, &betas)?;
        let grid_worst = worst_of(&rows, (0.0, 0.0, f64::NEG_INFINITY, 0));
        let local_rows: Vec<(f64, f64, f64, usize)> = conditions(&thetas, &betas)
            .par_iter()
            .map(|&(t, b)| local_gap_at(t, b))
            .collect::<Result<_, _>>()?;
        let local_worst = worst_of(&local_rows, (0.0, 0.0, f64::NEG_INFINITY, 0));
        let local_optimal = local_rows.iter().filter(|r| r.2 <= self.reached_tolerance).count();
        // The same over a grid twice as fine, so that a worst region between the coarse
        // points is not missed; the worse of the two seeds the local refinement.
        let fine = over(
            &log_grid(
                self.snr_range[0],
                self.snr_range[1],
                2 * self.snr_points as usize - 1,
                true,
            ),
            &log_grid(
                self.beta_range[0],
                self.beta_range[1],
                2 * self.beta_points as usize,
                false,
            ),
        )?;
        let fine_worst = worst_of(&fine, grid_worst);
        // Refine around the worst grid point: its 8 neighbours at +-1 step (in log10 theta and
        // log10 beta), moving to the worst and halving the step, max_refinements times; the
        // figure has settled when the last two halvings move it by less than refine_tolerance
        // (the figure's printed precision).
        let (mut hs, mut hb) = (
            self.snr_range[1] / (2 * self.snr_points.max(2) - 2) as f64,
            self.beta_range[1] / (2 * self.beta_points.max(1)) as f64,
        );
        let mut worst = fine_worst;
        let mut moves: Vec<f64> = Vec::new();
        for _ in 0..self.max_refinements {
            let (lt, lb) = (worst.0.log10(), worst.1.log10());
            let pts: Vec<(f64, f64)> = (0..9)
                .filter(|q| *q != 4)
                .map(|q| {
                    let (i, k) = ((q / 3) as f64 - 1.0, (q % 3) as f64 - 1.0);
                    let t = (lt + hs * i).clamp(self.snr_range[0], self.snr_range[0] + self.snr_range[1]);
                    let b = (lb + hb * k).min(0.0);
                    (10f64.powf(t), 10f64.powf(b).min(1.0 - 1e-12))
                })
                .collect();
            let local: Result<Vec<_>, ClaimError> = pts.par_iter().map(|&(t, b)| gap_at(t, b)).collect();
            let next = worst_of(&local?, worst);
            moves.push(next.2 - worst.2);
            worst = next;
            (hs, hb) = (hs / 2.0, hb / 2.0);
        }
        let refined = moves.len() >= 2 && moves[moves.len() - 2..].iter().all(|&d| d < self.refine_tolerance);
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
                "n = {n}, W = {}, J = {}, {}; {} SNRs theta in [{:.0e}, {:.0e}] x {} betas; exhaustive over all {} nonzero masks; menu resampling {} ({} masks)",
                self.w,
                self.j,
                conventions!(self).describe(),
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
                "menu + local search (flips and pair moves from every menu entry, then {} kicks, seed {}: design::local): worst relative gap to the exhaustive optimum {:.2e} at theta = {:.3e}, beta = {:.3e} over the {} grid conditions; the optimum reached (to {:e}, reached_tolerance) at {} of them",
                self.local_kicks,
                self.local_seed,
                local_worst.2,
                local_worst.0,
                local_worst.1,
                local_rows.len(),
                self.reached_tolerance,
                local_optimal
            ),
            format!(
                "worst relative gap of the best menu entry to the exhaustive optimum: {:.4}% at theta = {:.3e}, beta = {:.3e}",
                100.0 * worst.2,
                worst.0,
                worst.1
            ),
            format!(
                "grid maximum {:.4}% at theta = {:.3e}, beta = {:.3e}; on the grid twice as fine ({} conditions) {:.4}% at theta = {:.3e}, beta = {:.3e}; local refinement ({} steps, moves {}) reaches {:.4}%, settled to {} over two halvings (refine_tolerance): {refined}",
                100.0 * grid_worst.2,
                grid_worst.0,
                grid_worst.1,
                fine.len(),
                100.0 * fine_worst.2,
                fine_worst.0,
                fine_worst.1,
                moves.len(),
                moves.iter().map(|d| format!("{:.2e}", d)).collect::<Vec<_>>().join(", "),
                100.0 * worst.2,
                self.refine_tolerance
            ),
            format!(
                "menu: {}",
                menu.iter()
                    .map(|e| {
                        let bits: String = e.mask.iter().map(|&c| if c > 0.5 { '1' } else { '0' }).collect();
                        format!("{} (scale {}, p = {:.3}, stretched mask {bits})", e.source, e.scale, e.p)
                    })
                    .collect::<Vec<_>>()
                    .join("; ")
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
                    let m = conventions!(self).model(t, b, self.w, self.j)?;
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
                "worst gap of the menu ({} resampling) to the optimum at n = {n}: {:.3}% (grid of {} conditions, then {} local halvings{}; the thesis: within {}%)",
                self.resampling,
                100.0 * worst.2,
                rows.len(),
                moves.len(),
                if refined { ", settled" } else { ", not settled" },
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
    normalisation: Normalisation,
    exponent: DecayExponent,
    z: DecayNormaliser,
    w: f64,
    j: f64,
}

impl EffectivePixels {
    fn pixels(&self, menu: &[MenuEntry], t: f64, b: f64) -> Result<usize, ClaimError> {
        let m = conventions!(self).model(t, b, self.w, self.j)?;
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
            PixelCount::MenuScale => effective_pixel_map(&menu, &thetas, &betas, &|t, b| {
                conventions!(self).model(t, b, self.w, self.j)
            })?,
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
            "n = {n}, menu scales {:?}, W = {}, J = {}, {}; count {}; theta in [{:.0e}, {:.0e}] ({} points), beta in [{:.1e}, {:.1e}] ({} points)",
            menu.iter().map(|m| m.scale).collect::<Vec<_>>(),
            self.w,
            self.j,
            conventions!(self).describe(),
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

super::display_by_name!(PercentOf);

super::display_by_name!(Resampling);

super::display_by_name!(PixelCount);

/// Checker for `high-snr-flat` (thesis 3.10, lines 2665-2666): MI and LMMSE both pick spectrally
/// flat occluders at high SNR.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HighSnrFlat {
    ns: Vec<u64>,
    thetas: Vec<f64>,
    w: f64,
    j: f64,
    t: f64,
    normalisation: Normalisation,
}

impl Check for HighSnrFlat {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        self.ns
            .iter()
            .try_for_each(|&n| crate::claims::params::in_range("ns", n, 3, 22))
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        use crate::design::exhaustive::best_circulants;
        let model = |theta: f64| Model::new(theta, Noise::new(self.w, self.j)?, Prior::Iid, self.normalisation);
        let flat = crate::design::exhaustive::is_flat;
        let mut ev = vec![];
        let mut failures = vec![];
        let mut from = vec![];
        for &n in &self.ns {
            let n = n as usize;
            let rows = best_circulants(n, &self.thetas, &model, self.t)?;
            // The smallest theta of the grid from which each metric's best mask is flat.
            let crossover = |pick: &dyn Fn(&crate::design::exhaustive::MetricBest) -> u64| {
                let last_not = rows.iter().rposition(|r| !flat(pick(r), n));
                match last_not {
                    None => Some(rows[0].theta),
                    Some(i) if i + 1 < rows.len() => Some(rows[i + 1].theta),
                    Some(_) => None,
                }
            };
            let (mi_from, mse_from) = (crossover(&|r| r.mi_best), crossover(&|r| r.mse_best));
            for r in &rows {
                ev.push(format!(
                    "n = {n}, theta = {:e}: best by MI {:0n$b} (flat: {}), by MSE {:0n$b} (flat: {})",
                    r.theta,
                    r.mi_best,
                    flat(r.mi_best, n),
                    r.mse_best,
                    flat(r.mse_best, n)
                ));
            }
            match (mi_from, mse_from) {
                (Some(a), Some(b)) => from.push(format!("n = {n}: MI from theta = {a:e}, MSE from theta = {b:e}")),
                _ => failures.push(n),
            }
        }
        let top = self.thetas[self.thetas.len() - 1];
        let o = if failures.is_empty() {
            Outcome::new(Verdict::Holds, format!("over every binary circulant, both metrics' best occluder is spectrally flat (a difference set) at every SNR above a crossover: {}; checked to theta = {top:e}", from.join("; ")))
        } else {
            Outcome::new(Verdict::Refuted, format!("at n = {failures:?} a metric's best occluder is not spectrally flat at the highest SNR theta = {top:e}"))
        };
        Ok(o.with_evidence(ev))
    }
}

/// Checker for `pinhole-shrinks` (thesis 3.13, lines 3058-3060): a higher SNR makes the optimal
/// pinhole smaller, a lower one larger.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PinholeShrinks {
    n: u64,
    snrs: Vec<f64>,
    betas: Vec<f64>,
    w: f64,
    j: f64,
    normalisation: Normalisation,
    exponent: DecayExponent,
    z: DecayNormaliser,
}

impl Check for PinholeShrinks {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        crate::claims::params::in_range("n", self.n, 4, 4096)
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let n = self.n as usize;
        let mut ev = vec![];
        let mut rising = vec![];
        let mut ends = vec![];
        for &beta in &self.betas {
            let r: Vec<f64> = self
                .snrs
                .iter()
                .map(|&theta| {
                    let m = Model::new(
                        theta,
                        Noise::new(self.w, self.j)?,
                        Prior::exp_decay(beta, self.exponent, self.z)?,
                        self.normalisation,
                    )?;
                    Ok(optimal_box(n, &m)?.0 as f64 / n as f64)
                })
                .collect::<Result<_, ClaimError>>()?;
            let ups: Vec<f64> = self
                .snrs
                .windows(2)
                .zip(r.windows(2))
                .filter(|(_, w)| w[1] > w[0])
                .map(|(t, _)| t[1])
                .collect();
            ev.push(format!(
                "beta = {beta}: optimal width r* = m/n over theta {:?}: {}",
                self.snrs,
                fmt_vals(&r, 4)
            ));
            let narrowest = r.iter().cloned().fold(f64::INFINITY, f64::min);
            ends.push(format!(
                "beta = {beta}: r* {:.3} at theta = {:e}, narrowest {narrowest:.3}, {:.3} at theta = {:e} (the opaque part 1 - r*: {:.3} at the top)",
                r[0],
                self.snrs[0],
                r[r.len() - 1],
                self.snrs[self.snrs.len() - 1],
                1.0 - r[r.len() - 1]
            ));
            if !ups.is_empty() || r[r.len() - 1] >= r[0] {
                rising.push(format!("beta = {beta} (rises at theta = {ups:?})"));
            }
        }
        let o = if rising.is_empty() {
            Outcome::new(
                Verdict::Holds,
                format!(
                    "at every beta the optimal pinhole narrows as the SNR grows, never widening along the grid: {}",
                    ends.join("; ")
                ),
            )
        } else {
            Outcome::new(
                Verdict::Refuted,
                format!(
                    "the optimal pinhole does not narrow steadily with SNR at {}; {}",
                    rising.join(", "),
                    ends.join("; ")
                ),
            )
        };
        Ok(o.with_evidence(ev))
    }
}

/// Checker for `box-spectrum` (thesis 3.13, lines 3129-3161): the spectrum of the circulant
/// pinhole, `|lambda_j|^2 = sin^2(pi j r) / sin^2(pi j / n)` with `r = m/n` its open fraction.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSpectrum {
    max_n: u64,
    /// Agreement asked, relative to the DC term `m^2`.
    tolerance: f64,
}

impl Check for BoxSpectrum {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        crate::claims::params::in_range("max_n", self.max_n, 2, 1024)
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        use crate::info::apertures::box_power_spectrum;
        use crate::info::mi::power_spectrum;
        let (mut worst, mut at, mut cases) = (0.0f64, (0, 0), 0u64);
        for n in 2..=self.max_n as usize {
            for m in 1..=n {
                let fft = power_spectrum(&box_aperture(n, m)?);
                let formula = box_power_spectrum(n, m);
                let e = fft.iter().zip(&formula).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / (m * m) as f64;
                cases += 1;
                if e > worst {
                    (worst, at) = (e, (n, m));
                }
            }
        }
        let s = format!(
            "the FFT of every circulant box (n = 2..{}, every width m, {cases} boxes) matches sin^2(pi j m/n) / sin^2(pi j/n) (and m^2 at j = 0) to {worst:.1e} of m^2 (worst at n = {}, m = {})",
            self.max_n, at.0, at.1
        );
        Ok(Outcome::new(
            if worst <= self.tolerance {
                Verdict::Holds
            } else {
                Verdict::Refuted
            },
            s,
        ))
    }
}

/// Checker for `sf-optimal-any-snr` (thesis 3.7.1, lines 2119-2125): with ambient noise dominant
/// (W > J) spectrally flat patterns maximise the MI of an IID scene "without considering the
/// strength of the signal".
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SfOptimalAnySnr {
    ns: Vec<u64>,
    thetas: Vec<f64>,
    w: f64,
    /// Shot-noise levels, each below `w`.
    js: Vec<f64>,
    normalisation: Normalisation,
    /// Length at which the flat/open crossover stands for the large-n limit.
    large_n: u64,
    bracket: [f64; 2],
}

impl Check for SfOptimalAnySnr {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        self.ns
            .iter()
            .try_for_each(|&n| crate::claims::params::in_range("ns", n, 3, 22))?;
        if self.js.iter().any(|&j| !(0.0..self.w).contains(&j)) {
            return Err(out_of_range(
                "js",
                format!("each J must satisfy 0 <= J < W = {} (the claim is about W > J)", self.w),
            ));
        }
        crate::claims::params::in_range("large_n", self.large_n, 3, 1_000_003)
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        use crate::design::exhaustive::{best_circulants, flat_open_crossover};
        let flat = crate::design::exhaustive::is_flat;
        let mut ev = vec![];
        let mut lost = vec![];
        let mut crossovers = vec![];
        // Whether every non-flat MI-best mask lets in more light than the flat weight (n+1)/2.
        let mut all_heavier = true;
        for &j in &self.js {
            let model = |theta: f64| Model::new(theta, Noise::new(self.w, j)?, Prior::Iid, self.normalisation);
            for &n in &self.ns {
                let n = n as usize;
                let rows = best_circulants(n, &self.thetas, &model, 1.0)?;
                let not_flat: Vec<_> = rows.iter().filter(|r| !flat(r.mi_best, n)).collect();
                all_heavier &= not_flat.iter().all(|r| 2 * r.mi_best.count_ones() as usize > n + 1);
                if let Some(last) = not_flat.last() {
                    lost.push(format!(
                        "n = {n}, J = {j}: the MI-best circulant is not flat at theta up to {:e} (at theta = {:e} it has weight {} of {n})",
                        last.theta,
                        not_flat[0].theta,
                        rows.iter().find(|r| r.theta == not_flat[0].theta).map_or(0, |r| r.mi_best.count_ones())
                    ));
                }
                ev.extend(rows.iter().map(|r| {
                    format!(
                        "n = {n}, J = {j}, theta = {:e}: MI-best {:0n$b} (weight {}, flat: {})",
                        r.theta,
                        r.mi_best,
                        r.mi_best.count_ones(),
                        flat(r.mi_best, n)
                    )
                }));
            }
            let c = flat_open_crossover(self.large_n as usize, &model, self.bracket[0], self.bracket[1])?;
            ev.push(format!(
                "n = {}, J = {j}: Paley and open masks {}",
                self.large_n,
                c.map_or("do not cross on the bracket".to_string(), |c| format!(
                    "have equal MI at theta = {c:.4}"
                ))
            ));
            if let Some(c) = c {
                crossovers.push((j, c));
            }
        }
        let large = crossovers
            .iter()
            .map(|(j, c)| format!("J = {j}: theta = {c:.4}"))
            .collect::<Vec<_>>()
            .join(", ");
        let o = if lost.is_empty() && crossovers.is_empty() {
            Outcome::new(Verdict::Holds, format!("at every n of {:?}, J of {:?} and theta of the grid the MI-best binary circulant is spectrally flat, and at n = {} the open mask never beats the flat one", self.ns, self.js, self.large_n))
        } else {
            Outcome::new(
                Verdict::Refuted,
                format!("the signal strength matters: {}; at n = {} the open mask (all light, no pattern) beats the flat Paley mask below {}", lost.join("; "), self.large_n, if large.is_empty() { "no theta of the bracket".to_string() } else { large.clone() }),
            )
            .with_correction(format!(
                "with W > J flat patterns maximise the MI only above a threshold SNR ({}){}",
                if large.is_empty() { lost.join("; ") } else { format!("at large n, {large}") },
                if all_heavier { "; below it every MI-best mask found has more open cells than the flat weight (n+1)/2" } else { "" }
            ))
        };
        Ok(o.with_evidence(ev))
    }
}
