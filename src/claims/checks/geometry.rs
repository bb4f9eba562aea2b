//! Claims of thesis 3.11, 3.12, 3.16 and 3.21 that need the simulator's geometry:
//! `stretched-vs-averaged`, `depth-robust`, `near-field-switch`, `nonplanar-occluder`,
//! `flat-glass`.

use crate::claims::params::{out_of_range, Check};
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::design::menu::singer_menu_to;
use crate::info::model::Noise;
use crate::sim::plan::{Occluder, Recipe};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Deserialize;

fn ce(e: impl std::fmt::Display) -> ClaimError {
    ClaimError::Check(e.to_string())
}

/// The declared noise `W`, `J` of a claim file (thesis 3.11, 3.12, 3.16 and 3.21 use one SNR,
/// `W = 1`, `J = 0` in their claim files), refused when it is not a noise.
fn declared_noise(w: f64, j: f64) -> Result<Noise, ClaimError> {
    Noise::new(w, j).map_err(|e| out_of_range("w, j", e.to_string()))
}

use crate::sim::discretisation::Evaluation as Setting;

/// Mean transmissivity of cells.
fn mean(cells: &[f64]) -> f64 {
    cells.iter().sum::<f64>() / cells.len() as f64
}

use crate::sim::averaged::stretched_operator as stretched;

pub use crate::sim::averaged::Averaging;

/// Checker for `stretched-vs-averaged` (Fig 3-22).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StretchedVsAveraged {
    n: u64,
    depth_step: u64,
    theta: f64,
    masks: u64,
    seed: u64,
    averaging: Averaging,
    w: f64,
    j: f64,
    halfway_tolerance: f64,
    /// Scene sub-pixels per pixel of the continuum reference.
    continuum_refinement: u64,
}

impl Check for StretchedVsAveraged {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let n = self.n as usize;
        let step = self.depth_step as usize;
        let ks: Vec<usize> = (1..2 * n).filter(|k| k % step == 0 || *k == n).collect();
        let mut ev = vec![format!(
            "n = {n}, {} random 0/1 masks of 2n - 1 = {} cells, IID scene, theta = {}, W = {}, J = {}; depths k/(2n) for k in steps of {step} plus halfway; averaging {}",
            self.masks,
            2 * n - 1,
            self.theta,
            self.w,
            self.j,
            self.averaging
        )];
        let noise = declared_noise(self.w, self.j)?;
        let r = self.continuum_refinement as usize;
        let at = Setting {
            n,
            theta: self.theta,
            beta: None,
            noise,
        };
        let cmp = crate::sim::averaged::compare_depths(n, &ks, self.masks, self.seed, self.averaging, &at, r)?;
        let (halfway_gap, refine_change) = (cmp.halfway_gap, cmp.refine_change);
        let worst: Vec<(usize, f64)> = cmp.depths.iter().map(|d| (d.k, d.lowest_ratio)).collect();
        let dist: Vec<[f64; 3]> = cmp.depths.iter().map(|d| d.distance).collect();
        if self.masks > 0 {
            ev.push(format!(
                "mask 1, MI in bits (stretched, {} average): {}",
                self.averaging,
                cmp.depths
                    .iter()
                    .map(|d| format!("k = {}: {:.2}, {:.2}", d.k, d.first_mask.0, d.first_mask.1))
                    .collect::<Vec<_>>()
                    .join("; ")
            ));
        }
        // Which discretisation is closest to the continuum at each depth.
        const NAMES: [&str; 3] = ["stretched", "observation-pixel average", "scene-pixel average"];
        let closest: Vec<usize> = dist
            .iter()
            .map(|d| (0..3).min_by(|&a, &b| d[a].total_cmp(&d[b])).unwrap_or(0))
            .collect();
        let tally: Vec<String> = (0..3)
            .map(|q| {
                let at: Vec<String> = ks
                    .iter()
                    .zip(&closest)
                    .filter(|(_, c)| **c == q)
                    .map(|(k, _)| format!("{:.3}", *k as f64 / (2 * n) as f64))
                    .collect();
                format!("{} at {} depths [{}]", NAMES[q], at.len(), at.join(", "))
            })
            .collect();
        ev.push(format!(
            "continuum reference: n observation pixels (averaged) of a scene sampled at {r} sub-pixels per pixel, same scene density and noise; its MI moves by at most {refine_change:.1e} (relative) from {r} to {} sub-pixels",
            2 * r
        ));
        ev.push(format!(
            "mean |MI - MI_continuum| in bits by depth (stretched, observation-pixel, scene-pixel): {}",
            ks.iter()
                .zip(&dist)
                .map(|(k, d)| format!(
                    "{:.3}: {:.3}, {:.3}, {:.3}",
                    *k as f64 / (2 * n) as f64,
                    d[0],
                    d[1],
                    d[2]
                ))
                .collect::<Vec<_>>()
                .join("; ")
        ));
        let closest_text = format!("closest to the continuum: {}", tally.join("; "));
        ev.push(closest_text.clone());
        // At k = 1 and 2n - 1 the stretched operator has a single scene (observation) pixel and
        // carries one mode at most: those depths are reported, not counted.
        let counted: Vec<&(usize, f64)> = worst
            .iter()
            .filter(|w| w.0 != n && w.0 > 1 && w.0 < 2 * n - 1)
            .collect();
        let over: Vec<usize> = counted.iter().filter(|w| w.1 >= 1.0).map(|w| w.0).collect();
        let lowest = counted.iter().map(|w| w.1).fold(f64::INFINITY, f64::min);
        let equal_half = halfway_gap <= self.halfway_tolerance;
        ev.push(format!(
            "averaged / stretched MI, lowest over masks, by depth: {}",
            worst
                .iter()
                .map(|w| format!("k = {}: {:.3}", w.0, w.1))
                .collect::<Vec<_>>()
                .join(", ")
        ));
        ev.push(format!(
            "equal at halfway to {halfway_gap:.1e} (tolerance {:.0e}): {equal_half}; not below the stretched MI at k = {over:?}",
            self.halfway_tolerance
        ));
        // The crossover: the depths (as fractions) between which the averaged matrix stays below.
        let under: Vec<f64> = counted
            .iter()
            .filter(|w| w.1 < 1.0)
            .map(|w| w.0 as f64 / (2 * n) as f64)
            .collect();
        let lowest_half = worst.iter().find(|w| w.0 == n).map_or(f64::NAN, |w| w.1);
        let (v, s) = if over.is_empty() && equal_half {
            (
                Verdict::Holds,
                format!(
                    "{} averaging gives less MI than the stretched operator at every counted depth off halfway (as little as {:.0}% of it) and equal MI at halfway; {closest_text}",
                    self.averaging,
                    100.0 * lowest
                ),
            )
        } else if over.is_empty() {
            (
                Verdict::HoldsCorrected,
                format!(
                    "{} averaging gives less MI at every counted depth (as little as {:.0}%), halfway included ({:.1}% of the stretched MI there); {closest_text}",
                    self.averaging,
                    100.0 * lowest,
                    100.0 * lowest_half
                ),
            )
        } else if !under.is_empty() {
            (
                Verdict::HoldsCorrected,
                format!(
                    "{} averaging underestimates only at some depths: at or above the stretched MI at {} of {} depths, k/(2n) for k from {} to {}; {closest_text}",
                    self.averaging,
                    over.len(),
                    counted.len(),
                    over.iter().min().copied().unwrap_or(0),
                    over.iter().max().copied().unwrap_or(0)
                ),
            )
        } else {
            (
                Verdict::Refuted,
                format!(
                    "{} averaging does not underestimate: over at k = {over:?}; halfway gap {halfway_gap:.1e}; {closest_text}",
                    self.averaging
                ),
            )
        };
        let mut o = Outcome::new(v, s).with_evidence(ev);
        if v == Verdict::HoldsCorrected && over.is_empty() {
            o = o.with_correction(format!(
                "the {} average does not agree with the stretched operator at halfway: it keeps {:.1}% of the MI there",
                self.averaging,
                100.0 * lowest_half
            ));
        } else if v == Verdict::HoldsCorrected {
            let span = |v: &[f64]| {
                let (a, b) = v
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |a, &x| (a.0.min(x), a.1.max(x)));
                format!("{a:.3}..{b:.3}")
            };
            let over_f: Vec<f64> = over.iter().map(|&k| k as f64 / (2 * n) as f64).collect();
            o = o.with_correction(format!(
                "with {} averaging the square matrix underestimates the MI at depths {} only; it reaches or exceeds the stretched MI at depths {}",
                self.averaging,
                span(&under),
                span(&over_f)
            ));
        }
        Ok(o)
    }
}

/// The largest `2^k - 1 <= n`.
fn top_scale(n: usize) -> usize {
    if (n + 1).is_power_of_two() {
        n
    } else {
        ((n + 1).next_power_of_two() / 2 - 1).max(3)
    }
}

/// Menu cells at nominal `n`: Singer masks of scale `m` stretched to `n`, repeated once
/// (`2n - 1` cells), and the open aperture.
fn menu_cells(n: usize) -> Result<Vec<(usize, Vec<f64>)>, ClaimError> {
    Ok(singer_menu_to(top_scale(n), n)?
        .into_iter()
        .map(|e| (e.scale, (0..2 * n - 1).map(|c| e.mask[c % n]).collect()))
        .collect())
}

/// How "effective pixels" is counted at a depth.
#[derive(Debug, Clone, Copy, Deserialize, serde::Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum DepthCount {
    /// The scale of the best menu mask (thesis 3.4).
    MenuScale,
    /// Modes of the best menu mask resolved above the noise.
    ResolvedModes,
}

/// Checker for `depth-robust` (Fig 3-23): per SNR, the depths at which the count first departs
/// from its halfway value on either side (the crossover depths), with SNRs whose halfway count
/// is saturated (the menu's top or bottom, where the count can move one way only) left out.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DepthRobust {
    n: u64,
    depth_step: u64,
    beta: f64,
    thetas: Vec<f64>,
    count: DepthCount,
    w: f64,
    j: f64,
    /// The thesis' "far from halfway" (10% or 90% of the way): the count should keep its
    /// halfway value over (ends, 1 - ends) and fall within `ends` of a plane.
    ends: f64,
    /// The fewest unsaturated SNRs the verdict needs.
    min_thetas: u64,
}

/// One SNR's depth scan.
struct DepthScan {
    theta: f64,
    halfway: usize,
    /// The innermost depth below and above halfway whose count differs from halfway's.
    departs: (Option<f64>, Option<f64>),
    falls: bool,
}

impl DepthScan {
    /// Whether the count keeps its halfway value over the open band `(lo, hi)` of depths.
    fn steady(&self, lo: f64, hi: f64) -> bool {
        self.departs.0.is_none_or(|f| f <= lo) && self.departs.1.is_none_or(|f| f >= hi)
    }
}

impl Check for DepthRobust {
    fn run(&self) -> Result<Outcome, ClaimError> {
        // Any W and J: the discretisation carries the shot noise p J with the mask's own p.
        let noise = Noise::new(self.w, self.j).map_err(|e| out_of_range("w, j", e.to_string()))?;
        let n = self.n as usize;
        let step = self.depth_step as usize;
        let menu = menu_cells(n)?;
        let ks: Vec<usize> = (1..2 * n).filter(|k| k % step == 0 || *k == n).collect();
        let frac = |k: usize| k as f64 / (2 * n) as f64;
        // The values the count can take at the extremes: a halfway count there can move one way only.
        let (lo, hi) = match self.count {
            DepthCount::MenuScale => (
                menu.iter().map(|m| m.0).min().unwrap_or(1),
                menu.iter().map(|m| m.0).max().unwrap_or(n),
            ),
            DepthCount::ResolvedModes => (0, n),
        };
        let mut ev = vec![format!(
            "n = {n}, menu scales {:?} (Singer masks stretched to n, repeated once), stretched operator at depths k/(2n) for k in {ks:?}, exponential-decay prior beta = {} referred to the nominal grid (the same continuous scene at every depth), W = {}, J = {}; count {}",
            menu.iter().map(|m| m.0).collect::<Vec<_>>(),
            self.beta,
            self.w,
            self.j,
            self.count
        )];
        let mut scans = vec![];
        let mut saturated = vec![];
        for &theta in &self.thetas {
            let at = Setting {
                n,
                theta,
                beta: Some(self.beta),
                noise,
            };
            let rows: Result<Vec<(usize, usize, usize)>, ClaimError> = ks
                .par_iter()
                .map(|&k| {
                    let mut best = (0usize, f64::NEG_INFINITY);
                    for (i, (_, cells)) in menu.iter().enumerate() {
                        let v = at.mi(&stretched(cells, n, k)?, mean(cells))?;
                        if v > best.1 {
                            best = (i, v);
                        }
                    }
                    let count = match self.count {
                        DepthCount::MenuScale => menu[best.0].0,
                        DepthCount::ResolvedModes => {
                            let cells = &menu[best.0].1;
                            at.modes(&stretched(cells, n, k)?, mean(cells))?
                        }
                    };
                    Ok((k, count, menu[best.0].0))
                })
                .collect();
            let rows = rows?;
            let halfway = rows.iter().find(|w| w.0 == n).map_or(1, |w| w.1);
            ev.push(format!(
                "theta = {theta:e}: (depth, count, best menu scale) {:?}; halfway {halfway}",
                rows.iter()
                    .map(|w| (format!("{:.3}", frac(w.0)), w.1, w.2))
                    .collect::<Vec<_>>()
            ));
            if halfway == lo || halfway == hi {
                saturated.push((theta, halfway));
                continue;
            }
            let below = rows
                .iter()
                .filter(|w| w.0 < n && w.1 != halfway)
                .map(|w| frac(w.0))
                .fold(None, |a: Option<f64>, f| Some(a.map_or(f, |x| x.max(f))));
            let above = rows
                .iter()
                .filter(|w| w.0 > n && w.1 != halfway)
                .map(|w| frac(w.0))
                .fold(None, |a: Option<f64>, f| Some(a.map_or(f, |x| x.min(f))));
            let falls = rows
                .iter()
                .filter(|w| frac(w.0) <= self.ends || frac(w.0) >= 1.0 - self.ends)
                .any(|w| w.1 < halfway);
            scans.push(DepthScan {
                theta,
                halfway,
                departs: (below, above),
                falls,
            });
        }
        let show = |f: Option<f64>| f.map_or("none".to_string(), |f| format!("{f:.3}"));
        let table = scans
            .iter()
            .map(|p| {
                format!(
                    "theta {:e}: halfway {}, first departs at {} and {}, lower near a plane {}",
                    p.theta,
                    p.halfway,
                    show(p.departs.0),
                    show(p.departs.1),
                    p.falls
                )
            })
            .collect::<Vec<_>>()
            .join("; ");
        ev.push(format!(
            "left out as saturated (the halfway count is the measure's {lo} or {hi}, so it can move one way only): {saturated:?} (theta, count)"
        ));
        if (scans.len() as u64) < self.min_thetas {
            return Ok(Outcome::new(
                Verdict::Open,
                format!(
                    "only {} of {} SNRs leave the halfway count unsaturated (need {}): choose SNRs where the count can move",
                    scans.len(),
                    self.thetas.len(),
                    self.min_thetas
                ),
            )
            .with_evidence(ev));
        }
        // The depths next to halfway on the scanned grid: a count that already differs there
        // is not steady near halfway at all.
        let near = (
            ks.iter().filter(|&&k| k < n).map(|&k| frac(k)).fold(0.0, f64::max),
            ks.iter().filter(|&&k| k > n).map(|&k| frac(k)).fold(1.0, f64::min),
        );
        let (lo, hi) = (self.ends, 1.0 - self.ends);
        let as_printed = scans.iter().all(|p| p.steady(lo, hi));
        let near_halfway = scans
            .iter()
            .all(|p| p.departs.0.is_none_or(|f| f < near.0 - 1e-12) && p.departs.1.is_none_or(|f| f > near.1 + 1e-12));
        let falls_all = scans.iter().all(|p| p.falls);
        let bands: Vec<String> = scans
            .iter()
            .map(|p| format!("theta {:e}: ({}, {})", p.theta, show(p.departs.0), show(p.departs.1)))
            .collect();
        let (v, s) = if as_printed && falls_all {
            (
                Verdict::Supported,
                format!(
                    "{}: the count keeps its halfway value over depths ({lo}, {hi}) and is lower within {} of a plane at every unsaturated SNR ({table})",
                    self.count, self.ends
                ),
            )
        } else if near_halfway {
            (
                Verdict::HoldsCorrected,
                format!(
                    "{}: the count keeps its halfway value near halfway but departs from it at depths (first departures) {} rather than only beyond {lo} and {hi} ({table})",
                    self.count,
                    bands.join(", ")
                ),
            )
        } else {
            (
                Verdict::Refuted,
                format!(
                    "{}: the count already departs from its halfway value at the depths next to halfway ({table})",
                    self.count
                ),
            )
        };
        let mut o = Outcome::new(v, s).with_evidence(ev);
        if v == Verdict::HoldsCorrected {
            o = o.with_correction(format!(
                "the effective pixel count is steady only over the depth bands between its first departures, {}, not until {lo} or {hi} of the way; lower within {} of a plane at every SNR: {falls_all}",
                bands.join(", "),
                self.ends
            ));
        }
        Ok(o)
    }
}

/// Checker for `near-field-switch` (Fig 3-26).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NearFieldSwitch {
    n: u64,
    distance_points: u64,
    beta: f64,
    thetas: Vec<f64>,
    w: f64,
    j: f64,
    log10_distance_min: f64,
    log10_distance_max: f64,
}

impl Check for NearFieldSwitch {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let n = self.n as usize;
        let points = self.distance_points as usize;
        // Halfway occluders: the pinhole and the Singer menu (its scale-1 entry is the open aperture).
        let mut cands: Vec<(String, Vec<f64>)> =
            vec![("pinhole".into(), (0..n).map(|c| (c == 0) as u8 as f64).collect())];
        let mut open = usize::MAX;
        for e in singer_menu_to(top_scale(n), n)? {
            if e.scale == 1 {
                open = cands.len();
            }
            cands.push((format!("{}-{}", e.source, e.scale), e.mask));
        }
        if open == usize::MAX {
            return Err(ce("the menu has no open aperture"));
        }
        let (lo, hi) = (self.log10_distance_min, self.log10_distance_max);
        if points < 2 || hi <= lo {
            return Err(out_of_range("distance_points", "need at least 2 points and max > min"));
        }
        let ds: Vec<f64> = (0..points)
            .map(|i| 10f64.powf(lo + (hi - lo) * i as f64 / (points - 1) as f64))
            .collect();
        let mut ev = vec![format!(
            "n = {n}, occluder halfway, point-sampled with falloff D^2/(D^2 + (s - x)^2), exponential-decay prior beta = {}, W = {}, J = {}; candidates {:?}; D from {:.3} to {:.1}",
            self.beta,
            self.w,
            self.j,
            cands.iter().map(|c| c.0.clone()).collect::<Vec<_>>(),
            ds[0],
            ds[ds.len() - 1]
        )];
        let noise = declared_noise(self.w, self.j)?;
        let mut all_single = true;
        let mut thresholds = vec![];
        for &theta in &self.thetas {
            let wins: Result<Vec<(f64, usize)>, ClaimError> = ds
                .par_iter()
                .map(|&d| {
                    let mut best = (0usize, f64::NEG_INFINITY);
                    let at = Setting {
                        n,
                        theta,
                        beta: Some(self.beta),
                        noise,
                    };
                    for (i, (_, cells)) in cands.iter().enumerate() {
                        let occ = Occluder::line(cells.clone(), n, true).map_err(ce)?;
                        let a = Recipe::PointSampled {
                            n,
                            depth: 0.5,
                            falloff_distance: Some(d),
                        }
                        .build(&occ)
                        .map_err(ce)?;
                        let v = at.mi(&a, mean(cells))?;
                        if v > best.1 {
                            best = (i, v);
                        }
                    }
                    Ok((d, best.0))
                })
                .collect();
            let wins = wins?;
            let is_open: Vec<bool> = wins.iter().map(|w| w.1 == open).collect();
            let switches = is_open.windows(2).filter(|w| w[0] != w[1]).count();
            let single = switches == 1 && is_open[0] && !is_open[is_open.len() - 1];
            all_single &= single;
            let d_star = wins
                .iter()
                .zip(&is_open)
                .filter(|(_, &o)| o)
                .map(|(w, _)| w.0)
                .fold(0.0, f64::max);
            thresholds.push((theta, d_star, switches));
            ev.push(format!(
                "theta = {theta:e}: winners by distance {:?}; one switch from open (near) to an occluder (far): {single}; open wins up to D = {d_star:.3}",
                wins.iter().map(|w| (format!("{:.3}", w.0), cands[w.1].0.clone())).collect::<Vec<_>>()
            ));
        }
        let v = if all_single {
            Verdict::Supported
        } else {
            Verdict::Refuted
        };
        Ok(Outcome::new(
            v,
            format!(
                "a single switch to the open aperture below a distance at every SNR: {all_single}; {}",
                thresholds
                    .iter()
                    .map(|t| format!("theta {:e}: D* = {:.3} ({} switches)", t.0, t.1, t.2))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )
        .with_evidence(ev))
    }
}

/// Thesis-convention MI of a layered occluder for an IID scene of per-pixel variance `theta`
/// over every plane, noise `sigma^2 = W/n` (`I = log2 det(I + theta/sigma^2 sum_l A_l A_l^T)`).
fn layered_mi(
    layers: &[crate::sim::layers::Layer],
    distances: &[f64],
    n: usize,
    theta: f64,
    w: f64,
) -> Result<f64, ClaimError> {
    let op = crate::sim::layers::layered_operator(layers, distances, n).map_err(ce)?;
    let a = op.to_dense().map_err(ce)?;
    let q = nalgebra::DMatrix::identity(a.ncols(), a.ncols()) * theta;
    Ok(crate::info::dense::mi_dense_matrix(&a, &q, w / n as f64)?)
}

/// Checker for `nonplanar-occluder` (Figs 3-32, 3-33).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NonplanarOccluder {
    n: u64,
    planes: u64,
    theta: f64,
    w: f64,
    j: f64,
    grid_layers: u64,
    grid_cells: u64,
    /// Layer height ranges `[lo, hi]` (fractions of the nearest plane's distance) searched
    /// exhaustively.
    spans: Vec<[f64; 2]>,
    greedy_layers: u64,
    greedy_cells: u64,
    greedy_n: u64,
    greedy_starts: u64,
    greedy_span: [f64; 2],
    seed: u64,
    /// A non-planar optimum counts when it beats the best planar occluder by this relative margin.
    tie: f64,
}

impl NonplanarOccluder {
    fn layers(&self, bits: u64, r: usize, c: usize, span: [f64; 2]) -> Vec<crate::sim::layers::Layer> {
        (0..r)
            .map(|li| crate::sim::layers::Layer {
                height: span[0] + (span[1] - span[0]) * li as f64 / (r - 1).max(1) as f64,
                cells: (0..c).map(|ci| ((bits >> (li * c + ci)) & 1) as f64).collect(),
                grid: crate::sim::layers::Grid::Even,
            })
            .collect()
    }
}

/// A configuration is planar when at most one layer has an opaque cell.
fn planar(bits: u64, r: usize, c: usize) -> bool {
    (0..r)
        .filter(|&li| (0..c).any(|ci| (bits >> (li * c + ci)) & 1 == 0))
        .count()
        <= 1
}

fn show(b: u64, r: usize, c: usize) -> String {
    (0..r)
        .map(|li| {
            (0..c)
                .map(|ci| if (b >> (li * c + ci)) & 1 == 1 { '.' } else { '#' })
                .collect::<String>()
        })
        .collect::<Vec<_>>()
        .join("/")
}

impl Check for NonplanarOccluder {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let (n, k) = (self.n as usize, self.planes as usize);
        let (rows, cols) = (self.grid_layers as usize, self.grid_cells as usize);
        let cells = rows * cols;
        if cells > 16 {
            return Err(out_of_range("grid_cells", "the exhaustive grid has at most 16 cells"));
        }
        // A layered occluder's light budget is not one transmissivity p, so the shot-noise
        // term p J has no single value: only J = 0 is computed.
        declared_noise(self.w, self.j)?;
        if self.j != 0.0 {
            return Err(out_of_range(
                "j",
                "the layered occluder has no single transmissivity for the shot-noise term p J: only j = 0 is computed",
            ));
        }
        // Scene planes from distance 1 to 2.
        let distances: Vec<f64> = (0..k).map(|l| 1.0 + l as f64 / (k - 1).max(1) as f64).collect();
        let mut ev = vec![format!(
            "IID scene of {k} planes at distances 1..2 (theta = {}, W = {}, J = {}), n = {n} pixels per plane; occluder cells on evenly spaced layers (heights as fractions of the nearest plane's distance); a ray is blocked by any opaque cell it crosses",
            self.theta, self.w, self.j
        )];
        let mut found = vec![];
        for &span in &self.spans {
            let all: Result<Vec<(u64, f64)>, ClaimError> = (0u64..1 << cells)
                .into_par_iter()
                .map(|b| {
                    Ok((
                        b,
                        layered_mi(&self.layers(b, rows, cols, span), &distances, n, self.theta, self.w)?,
                    ))
                })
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
            let margin = best.1 / best_planar.1 - 1.0;
            let nonplanar = !planar(best.0, rows, cols) && margin > self.tie;
            ev.push(format!(
                "exhaustive over all 2^{cells} {rows} x {cols} occluders, layers from {} to {}: best {:.3} bits, layers (near observation first, # opaque) {}; best planar {:.3} bits, {}; non-planar optimum: {nonplanar} (margin {:.2}%)",
                span[0],
                span[1],
                best.1,
                show(best.0, rows, cols),
                best_planar.1,
                show(best_planar.0, rows, cols),
                100.0 * margin
            ));
            found.push((span, nonplanar, margin));
        }
        // Greedy single-cell flips on a larger grid, from the open occluder and random starts.
        let (gr, gc, gn) = (
            self.greedy_layers as usize,
            self.greedy_cells as usize,
            self.greedy_n as usize,
        );
        let gcells = gr * gc;
        if gcells > 63 {
            return Err(out_of_range("greedy_cells", "the greedy grid has at most 63 cells"));
        }
        let mut gbest = (0u64, f64::NEG_INFINITY);
        for start in 0..self.greedy_starts {
            let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
            rng.set_stream(start);
            let full = (1u64 << gcells) - 1;
            let b0 = if start == 0 { full } else { rng.random::<u64>() & full };
            let r = crate::design::greedy::steepest_ascent(b0, gcells, self.tie, |b| {
                layered_mi(
                    &self.layers(b, gr, gc, self.greedy_span),
                    &distances,
                    gn,
                    self.theta,
                    self.w,
                )
            })?;
            if r.1 > gbest.1 {
                gbest = r;
            }
        }
        let greedy_nonplanar = !planar(gbest.0, gr, gc);
        ev.push(format!(
            "greedy (steepest single-cell flips, {} starts) over the {gr} x {gc} grid at n = {gn}, layers from {} to {}: {:.3} bits, layers {}; non-planar: {greedy_nonplanar}",
            self.greedy_starts,
            self.greedy_span[0],
            self.greedy_span[1],
            gbest.1,
            show(gbest.0, gr, gc)
        ));
        let yes: Vec<String> = found
            .iter()
            .filter(|f| f.1)
            .map(|f| format!("layers {}..{} (+{:.2}%)", f.0[0], f.0[1], 100.0 * f.2))
            .collect();
        let no: Vec<String> = found
            .iter()
            .filter(|f| !f.1)
            .map(|f| format!("{}..{}", f.0[0], f.0[1]))
            .collect();
        let (v, s) = if !yes.is_empty() || greedy_nonplanar {
            (
                Verdict::Supported,
                format!(
                    "optimal occluders need not be planar: the exhaustive optimum is non-planar for {} of {} layer spans ({}; planar for {}); greedy result non-planar: {greedy_nonplanar}",
                    yes.len(),
                    found.len(),
                    if yes.is_empty() { "none".to_string() } else { yes.join(", ") },
                    if no.is_empty() { "none".to_string() } else { no.join(", ") }
                ),
            )
        } else {
            (
                Verdict::Open,
                format!(
                    "every search returned a planar occluder ({} spans and greedy): no non-planar optimum in the geometries tried",
                    found.len()
                ),
            )
        };
        Ok(Outcome::new(v, s).with_evidence(ev))
    }
}

/// Checker for `flat-glass` (Fig 3-48).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlatGlass {
    n: u64,
    theta: f64,
    beta: f64,
    w: f64,
    j: f64,
    width: f64,
    distance: f64,
    indices: Vec<f64>,
    /// Thicknesses scanned (up to the distance: the thickest glass that fits).
    thicknesses: Vec<f64>,
    bisection_steps: u64,
}

impl FlatGlass {
    fn best_glass(&self, t: f64, ng: f64) -> Result<(u32, f64), ClaimError> {
        let n = self.n as usize;
        let m = 2 * n - 1;
        let at = self.setting()?;
        // The glass operator depends on lengths in units of the observation width only.
        let recipe = Recipe::Glass {
            n,
            distance: self.distance / self.width,
            thickness: t / self.width,
            index: ng,
        };
        let res: Result<Vec<(u32, f64)>, ClaimError> = (0u32..1 << m)
            .into_par_iter()
            .map(|b| {
                let cells: Vec<f64> = (0..m).map(|c| ((b >> c) & 1) as f64).collect();
                let a = recipe
                    .build(&Occluder::line(cells, n, false).map_err(ce)?)
                    .map_err(ce)?;
                // Glass blocks nothing: p = 1.
                Ok((b, at.mi(&a, 1.0)?))
            })
            .collect();
        Ok(res?
            .into_iter()
            .fold((0, f64::NEG_INFINITY), |a, x| if x.1 > a.1 { x } else { a }))
    }

    fn setting(&self) -> Result<Setting, ClaimError> {
        Ok(Setting {
            n: self.n as usize,
            theta: self.theta,
            beta: Some(self.beta),
            noise: declared_noise(self.w, self.j)?,
        })
    }
}

impl Check for FlatGlass {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let n = self.n as usize;
        let m = 2 * n - 1;
        // The best occluder under the same geometry: 0/1 cells halfway, point-sampled with the
        // same near-field falloff (the elementwise product of 3.12), exhaustive.
        let at = self.setting()?;
        let recipe = Recipe::PointSampled {
            n,
            depth: 0.5,
            falloff_distance: Some(self.distance / self.width),
        };
        let occl: Result<Vec<(u32, f64)>, ClaimError> = (1u32..1 << m)
            .into_par_iter()
            .map(|b| {
                let cells: Vec<f64> = (0..m).map(|c| ((b >> c) & 1) as f64).collect();
                let p = mean(&cells);
                let a = recipe
                    .build(&Occluder::line(cells, n, false).map_err(ce)?)
                    .map_err(ce)?;
                Ok((b, at.mi(&a, p)?))
            })
            .collect();
        let best_occ = occl?
            .into_iter()
            .fold((0, f64::NEG_INFINITY), |a, x| if x.1 > a.1 { x } else { a });
        let mut ev = vec![format!(
            "n = {n}, width = {}, distance y = {}, theta = {}, beta = {}, W = {}, J = {}; frames of 2n - 1 = {m} elements, exhaustive over all 2^{m} for each glass and for occluders; best occluder {:.3} bits ({:0m$b})",
            self.width, self.distance, self.theta, self.beta, self.w, self.j, best_occ.1, best_occ.0
        )];
        // Per index: the scan over thicknesses, then the crossover by bisection in the first
        // bracket where glass goes from losing to winning.
        let mut crossovers = vec![];
        for &ng in &self.indices {
            let mut scan = vec![];
            for &t in &self.thicknesses {
                scan.push((t, self.best_glass(t, ng)?.1));
            }
            ev.push(format!(
                "glass n_g = {ng}: best MI by thickness {}",
                scan.iter()
                    .map(|(t, v)| format!("t = {t}: {v:.3}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
            let bracket = scan.windows(2).find(|w| w[0].1 < best_occ.1 && w[1].1 >= best_occ.1);
            let t_star = match (bracket, scan.first()) {
                (_, Some(first)) if first.1 >= best_occ.1 => Some(first.0),
                (Some(w), _) => {
                    let (mut lo, mut hi) = (w[0].0, w[1].0);
                    for _ in 0..self.bisection_steps {
                        let mid = 0.5 * (lo + hi);
                        if self.best_glass(mid, ng)?.1 >= best_occ.1 {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                    Some(hi)
                }
                _ => None,
            };
            ev.push(format!(
                "n_g = {ng}: thinnest glass matching the best occluder: {}",
                t_star.map_or("none up to the distance".to_string(), |t| format!("t* = {t:.4}"))
            ));
            crossovers.push((ng, t_star));
        }
        let any_cross = crossovers.iter().any(|c| c.1.is_some());
        let thin_lose = crossovers.iter().all(|c| c.1.is_none_or(|t| t > self.thicknesses[0]));
        let table = crossovers
            .iter()
            .map(|(ng, t)| format!("n_g = {ng}: {}", t.map_or("never".into(), |t| format!("t* = {t:.3}"))))
            .collect::<Vec<_>>()
            .join(", ");
        let (v, s) = if any_cross && thin_lose {
            (
                Verdict::Supported,
                format!(
                    "best occluder {:.2} bits; glass loses when thin and matches it from a thickness t* ({table})",
                    best_occ.1
                ),
            )
        } else if thin_lose {
            (
                Verdict::HoldsCorrected,
                format!(
                    "best occluder {:.2} bits; flat glass never matches it up to t = {} ({table})",
                    best_occ.1, self.distance
                ),
            )
        } else {
            (
                Verdict::Refuted,
                format!("even the thinnest glass scanned matches the best occluder ({table})"),
            )
        };
        let mut o = Outcome::new(v, s).with_evidence(ev);
        if v == Verdict::HoldsCorrected {
            o = o.with_correction(format!(
                "flat glass loses to the best occluder at every thickness up to the distance y = {} (indices {:?})",
                self.distance, self.indices
            ));
        }
        Ok(o)
    }
}

super::display_by_name!(Averaging);

super::display_by_name!(DepthCount);

#[cfg(test)]
mod tests {
    use super::*;

    // The declared W reaches the MI: with J = 0 the MI depends on theta / W only, so theta at
    // W equals theta / W at W = 1 (and differs from theta at W = 1), for a single-plane setting
    // and for the layered occluder.
    #[test]
    fn the_declared_ambient_noise_scales_the_snr() {
        let n = 7;
        let cells: Vec<f64> = [1, 0, 1, 1, 0, 0, 1, 0, 1, 1, 1, 0, 1]
            .iter()
            .map(|&c| c as f64)
            .collect();
        let occ = Occluder::line(cells.clone(), n, false).unwrap();
        let op = Recipe::PointSampled {
            n,
            depth: 0.5,
            falloff_distance: Some(2.0),
        }
        .build(&occ)
        .unwrap();
        let at = |theta: f64, w: f64| Setting {
            n,
            theta,
            beta: Some(0.3),
            noise: declared_noise(w, 0.0).unwrap(),
        };
        let p = mean(&cells);
        let (a, b, c) = (
            at(50.0, 4.0).mi(&op, p).unwrap(),
            at(12.5, 1.0).mi(&op, p).unwrap(),
            at(50.0, 1.0).mi(&op, p).unwrap(),
        );
        assert!((a - b).abs() <= 1e-12 * b, "{a} against {b}");
        assert!(c > a + 0.1, "{c} against {a}");
        let layers = vec![crate::sim::layers::Layer {
            height: 0.3,
            cells: vec![1.0, 0.0, 1.0, 1.0, 0.0],
            grid: crate::sim::layers::Grid::Even,
        }];
        let l = |theta, w| layered_mi(&layers, &[1.0, 1.5], 5, theta, w).unwrap();
        assert!((l(50.0, 4.0) - l(12.5, 1.0)).abs() <= 1e-12 * l(12.5, 1.0));
        assert!(l(50.0, 1.0) > l(50.0, 4.0) + 0.1);
        assert!(declared_noise(0.0, 0.0).is_err());
    }
}

/// Whether "no better than either" compares with both single effects or with the better one.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Either {
    /// No better than each of the two: `MI(F o O) <= min(MI(F), MI(O))`.
    Both,
    /// No better than the better of the two: `MI(F o O) <= max(MI(F), MI(O))`.
    Better,
}

/// Checker for `near-field-product` (thesis 3.12, lines 3008-3013): occlusion and near-field
/// falloff together (their elementwise product) are no better than either alone.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NearFieldProduct {
    n: u64,
    distances: Vec<f64>,
    thetas: Vec<f64>,
    beta: f64,
    w: f64,
    j: f64,
    either: Either,
    /// MIs within this (relative) are equal.
    tie: f64,
}

impl Check for NearFieldProduct {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        crate::claims::params::in_range("n", self.n, 2, 7)
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let n = self.n as usize;
        let m = 2 * n - 1;
        let noise = declared_noise(self.w, self.j)?;
        let mi = |cells: &[f64], d: Option<f64>, theta: f64| -> Result<f64, ClaimError> {
            let occ = Occluder::line(cells.to_vec(), n, false).map_err(ce)?;
            let a = Recipe::PointSampled {
                n,
                depth: 0.5,
                falloff_distance: d,
            }
            .build(&occ)
            .map_err(ce)?;
            Ok(Setting {
                n,
                theta,
                beta: Some(self.beta),
                noise,
            }
            .mi(&a, mean(cells))?)
        };
        let open = vec![1.0; m];
        let (mut checked, mut better) = (0u64, vec![]);
        let mut ev = vec![];
        let mut per_distance = vec![];
        for &d in &self.distances {
            let mut largest = f64::NEG_INFINITY;
            for &theta in &self.thetas {
                let f_alone = mi(&open, Some(d), theta)?;
                // Every occluder with at least one opaque and one open cell (the open aperture is
                // the near field alone).
                let rows: Vec<(u64, f64, f64)> = (1u64..(1 << m) - 1)
                    .into_par_iter()
                    .map(|b| {
                        let cells: Vec<f64> = (0..m).map(|c| ((b >> c) & 1) as f64).collect();
                        Ok((b, mi(&cells, Some(d), theta)?, mi(&cells, None, theta)?))
                    })
                    .collect::<Result<_, ClaimError>>()?;
                let bound = |o: f64| match self.either {
                    Either::Both => f_alone.min(o),
                    Either::Better => f_alone.max(o),
                };
                let beats = |&(_, both, o): &(u64, f64, f64)| both > bound(o) * (1.0 + self.tie) + self.tie;
                let wins: Vec<&(u64, f64, f64)> = rows.iter().filter(|r| beats(r)).collect();
                checked += rows.len() as u64;
                ev.push(format!(
                    "D = {d}, theta = {theta:e}: open aperture with falloff {f_alone:.4} bits; {} of {} occluders do better with both effects than {}",
                    wins.len(),
                    rows.len(),
                    match self.either { Either::Both => "each effect alone", Either::Better => "the better effect alone" }
                ));
                largest = rows.iter().map(|r| r.1 - bound(r.2)).fold(largest, f64::max);
                if let Some(w) = wins
                    .iter()
                    .max_by(|a, b| (a.1 - bound(a.2)).total_cmp(&(b.1 - bound(b.2))))
                {
                    better.push((
                        w.1 - bound(w.2),
                        format!(
                            "D = {d}, theta = {theta:e}: occluder {:0m$b}: both {:.4} bits, {:.2e} bits above the bound (occlusion alone {:.4}, falloff alone {f_alone:.4})",
                            w.0,
                            w.1,
                            w.1 - bound(w.2),
                            w.2
                        ),
                    ));
                }
            }
            per_distance.push(format!("D = {d}: {largest:+.2e} bits"));
        }
        let o = if better.is_empty() {
            Outcome::new(Verdict::Holds, format!("over all {checked} (occluder, D, theta) cases at n = {n}, occlusion and falloff together never beat {}", match self.either { Either::Both => "either effect alone", Either::Better => "the better effect alone" }))
        } else {
            better.sort_by(|a, b| b.0.total_cmp(&a.0));
            Outcome::new(
                Verdict::Refuted,
                format!(
                    "together the two effects can do better, in {} of the {} (D, theta) settings; the largest MI above the bound per distance: {}; the largest cases: {}",
                    better.len(),
                    self.distances.len() * self.thetas.len(),
                    per_distance.join(", "),
                    better.iter().take(3).map(|b| b.1.clone()).collect::<Vec<_>>().join("; ")
                ),
            )
        };
        Ok(o.with_evidence(ev))
    }
}

/// Checker for `focal-points` (thesis 3.20): every shadow edge of a straight occluder edge passes
/// through one fixed point, where the edge meets the floor; parallel edges cast parallel shadows.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FocalPoints {
    /// Random edges (every fourth parallel to the floor) and lights per edge.
    edges: u64,
    lights: u64,
    /// Integer coordinates are drawn from `[-bound, bound]`, divided by `denominator`.
    bound: i64,
    denominator: i64,
    seed: u64,
    /// Height of the tilted edge and the slopes `1/d` of the approach to parallel.
    height: i64,
    slope_denominators: Vec<i64>,
}

impl Check for FocalPoints {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        crate::claims::params::in_range("edges", self.edges, 1, 100_000)?;
        crate::claims::params::in_range("lights", self.lights, 1, 1000)?;
        crate::claims::params::in_range("bound", self.bound as u64, 2, 1 << 30)?;
        crate::claims::params::in_range("denominator", self.denominator as u64, 1, 1 << 30)
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        use crate::exact::shadow::{edge_shadows, focal_point, Point3};
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let (b, d) = (self.bound, self.denominator);
        let mut totals = (0usize, 0usize, 0usize, 0usize); // (non-parallel lights, through, parallel lights, parallel ok)
        let mut parallel_edges = 0u64;
        for e in 0..self.edges {
            let z0 = rng.random_range(1..=b);
            let z1 = if e % 4 == 3 { z0 } else { rng.random_range(1..=b) };
            let p0 = Point3::from_ints(rng.random_range(-b..=b), rng.random_range(-b..=b), z0, d);
            let mut p1 = Point3::from_ints(rng.random_range(-b..=b), rng.random_range(-b..=b), z1, d);
            if p1 == p0 {
                p1.x += num_rational::BigRational::from_integer(1.into());
            }
            let lights: Vec<Point3> = (0..self.lights)
                .map(|_| {
                    Point3::from_ints(
                        rng.random_range(-b..=b),
                        rng.random_range(-b..=b),
                        rng.random_range(z0.max(z1) + 1..=2 * b + 1),
                        d,
                    )
                })
                .collect();
            let s = edge_shadows(&p0, &p1, &lights).map_err(|e| ClaimError::Check(e.to_string()))?;
            if s.parallel {
                parallel_edges += 1;
                totals.2 += s.lights;
                totals.3 += s.through_focal;
            } else {
                totals.0 += s.lights;
                totals.1 += s.through_focal;
            }
        }
        // The approach to parallel: an edge through (0, 0, h) rising 1 in d, for growing d.
        let mut distances = vec![];
        for &sd in &self.slope_denominators {
            let p0 = Point3::from_ints(0, 0, self.height, 1);
            let p1 = Point3::from_ints(sd, 0, self.height + 1, 1);
            let f = focal_point(&p0, &p1)
                .map_err(|e| ClaimError::Check(e.to_string()))?
                .ok_or_else(|| ClaimError::Check("a tilted edge has no focal point".into()))?;
            distances.push((sd, num_traits::Signed::abs(&f.0)));
        }
        let grows = distances.windows(2).all(|w| w[1].1 > w[0].1);
        let ev = distances
            .iter()
            .map(|(sd, x)| {
                format!(
                    "edge at height {} rising 1 in {sd}: focal point at distance {x}",
                    self.height
                )
            })
            .collect();
        let all = totals.1 == totals.0 && totals.3 == totals.2;
        let (v, s) = if all && grows {
            (
                Verdict::Holds,
                format!(
                    "exactly (rational arithmetic): all {} shadows of {} tilted edges pass through the edge's focal point, and all {} shadows of {} parallel edges run parallel to their edge; an edge rising 1 in d from height {} focuses at distance {} for d = {:?}, growing without bound",
                    totals.0,
                    self.edges - parallel_edges,
                    totals.2,
                    parallel_edges,
                    self.height,
                    distances.iter().map(|x| x.1.to_string()).collect::<Vec<_>>().join(", "),
                    self.slope_denominators
                ),
            )
        } else {
            (
                Verdict::Refuted,
                format!("{} of {} tilted-edge shadows miss the focal point; {} of {} parallel-edge shadows are not parallel; distances grow: {grows}", totals.0 - totals.1, totals.0, totals.2 - totals.3, totals.2),
            )
        };
        Ok(Outcome::new(v, s).with_evidence(ev))
    }
}

/// Checker for `glass-frame-count` (thesis 3.21): glass and occluding frames of the same number of
/// elements give the same number of possibilities.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GlassFrameCount {
    ns: Vec<u64>,
    thicknesses: Vec<f64>,
    indices: Vec<f64>,
    width: f64,
    distance: f64,
}

impl Check for GlassFrameCount {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        self.ns
            .iter()
            .try_for_each(|&n| crate::claims::params::in_range("ns", n, 2, 8))
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let mut rows = vec![];
        for &n in &self.ns {
            for &t in &self.thicknesses {
                for &ng in &self.indices {
                    let c =
                        crate::sim::glass::distinct_frames(n as usize, self.width, self.distance, t, ng).map_err(ce)?;
                    rows.push((n, t, ng, c));
                }
            }
        }
        let ev = rows
            .iter()
            .map(|(n, t, ng, c)| format!("n = {n} ({} elements), t = {t}, index {ng}: {} frames, {} distinct glass matrices, {} distinct occluder matrices; inert glass elements {:?}", 2 * n - 1, c.frames, c.glass, c.occluders, c.inert_glass))
            .collect();
        let short: Vec<_> = rows
            .iter()
            .filter(|r| r.3.glass != r.3.frames || r.3.occluders != r.3.frames)
            .collect();
        let (v, s) = if short.is_empty() {
            (
                Verdict::Holds,
                format!(
                    "at every n of {:?}, thickness of {:?} and index of {:?}, all 2^m frames of m = 2n - 1 elements give distinct transfer matrices, for glass and for occluders alike ({} frames at the largest n)",
                    self.ns,
                    self.thicknesses,
                    self.indices,
                    rows.iter().map(|r| r.3.frames).max().unwrap_or(0)
                ),
            )
        } else {
            // Does the shortfall of every setting come from inert elements, 2^(m - inert)?
            let explained = short
                .iter()
                .all(|r| r.3.occluders == r.3.frames && r.3.glass == r.3.frames >> r.3.inert_glass.len());
            let inert: Vec<String> = {
                let mut v: Vec<String> = short
                    .iter()
                    .map(|r| format!("{:?} of {}", r.3.inert_glass, 2 * r.0 - 1))
                    .collect();
                v.dedup();
                v
            };
            let ratio = short
                .iter()
                .map(|r| r.3.frames / r.3.glass.max(1))
                .collect::<std::collections::BTreeSet<_>>();
            let o = Outcome::new(
                if explained { Verdict::HoldsCorrected } else { Verdict::Refuted },
                format!(
                    "{} of {} settings give fewer distinct glass matrices than frames (occluders: all {} distinct): the glass frames give 1/{} as many, {}",
                    short.len(),
                    rows.len(),
                    if short.iter().all(|r| r.3.occluders == r.3.frames) { "frames" } else { "not" },
                    ratio.iter().map(|r| r.to_string()).collect::<Vec<_>>().join(" or 1/"),
                    if explained { format!("because toggling glass at elements {} (indexed from 0) changes no entry of the transfer matrix", inert.join(", ")) } else { "not all of it from inert elements".to_string() }
                ),
            );
            let o = if explained {
                o.with_correction(format!("a flat-glass frame of m elements has 2^(m - {}) distinct transfer matrices against 2^m for occluders, in the thesis' discretisation", short[0].3.inert_glass.len()))
            } else {
                o
            };
            return Ok(o.with_evidence(ev));
        };
        Ok(Outcome::new(v, s).with_evidence(ev))
    }
}

/// Which discretisation `skew-lowers-rank` reads.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum OffHalfway {
    /// The stretched rectangular Toeplitz operator the thesis uses (3.11).
    Stretched,
    /// The naive averaged square operator.
    Averaged,
}

/// Checker for `skew-lowers-rank` (thesis 3.11): moving a DMBC occluder off halfway skews the
/// diagonals of constancy and lowers the transfer matrix's rank.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SkewLowersRank {
    discretisation: OffHalfway,
    family: String,
    ns: Vec<u64>,
}

impl Check for SkewLowersRank {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        self.ns
            .iter()
            .try_for_each(|&n| crate::claims::params::in_range("ns", n, 3, 61))
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let fam = crate::families::Family::parse(&self.family)
            .ok_or_else(|| out_of_range("family", "not a sequence family (see `umbra families`)"))?;
        let mut ev = vec![];
        let mut lowered = 0usize;
        let mut depths = 0usize;
        let mut worst_ratio = (f64::INFINITY, 0u64, 0usize);
        for &n in &self.ns {
            let c = fam.construct(n).map_err(ce)?;
            // The mask repeated once into 2n - 1 cells, as halfway.
            let cells: Vec<f64> = (0..2 * n as usize - 1).map(|t| c.seq[t % n as usize] as f64).collect();
            let ks: Vec<usize> = (1..2 * n as usize).collect();
            let rows = crate::sim::averaged::skew_ranks(&cells, n as usize, &ks).map_err(ce)?;
            let half = rows.iter().find(|r| r.k == n as usize).map_or(0, |r| r.stretched);
            for r in rows.iter().filter(|r| r.k != n as usize) {
                depths += 1;
                let lower = match self.discretisation {
                    OffHalfway::Stretched => r.stretched < half,
                    OffHalfway::Averaged => r.averaged_singular,
                };
                lowered += lower as usize;
                if !r.averaged_singular && r.averaged_sigma_ratio < worst_ratio.0 {
                    worst_ratio = (r.averaged_sigma_ratio, n, r.k);
                }
            }
            ev.push(format!(
                "n = {n}: halfway rank {half}; stretched ranks by k = 1..{}: {:?} (shape bounds {:?}); averaged square singular (exact determinant 0) at k = {:?} of 1..{}, sigma_min/sigma_max from {:.2e} to {:.2e} elsewhere",
                2 * n - 1,
                rows.iter().map(|r| r.stretched).collect::<Vec<_>>(),
                rows.iter().map(|r| r.stretched_bound).collect::<Vec<_>>(),
                rows.iter().filter(|r| r.averaged_singular).map(|r| r.k).collect::<Vec<_>>(),
                rows.len(),
                rows.iter().filter(|r| !r.averaged_singular).map(|r| r.averaged_sigma_ratio).fold(f64::INFINITY, f64::min),
                rows.iter().map(|r| r.averaged_sigma_ratio).fold(0.0, f64::max)
            ));
        }
        let o = match self.discretisation {
            OffHalfway::Stretched if lowered == depths => Outcome::new(
                Verdict::Holds,
                format!("at every one of the {depths} off-halfway depths k/(2n) of the {} masks (n = {:?}) the stretched operator's exact rank is min(k, 2n - k), below the halfway rank n", self.family, self.ns),
            ),
            OffHalfway::Averaged => Outcome::new(
                if lowered == depths { Verdict::Holds } else { Verdict::Refuted },
                format!(
                    "the averaged square operator is singular (exact integer determinant 0) at only {lowered} of the {depths} off-halfway depths, n = {:?}; elsewhere it keeps full rank n and skewing lowers its conditioning instead, down to sigma_min/sigma_max = {:.2e} (n = {}, k = {})",
                    self.ns, worst_ratio.0, worst_ratio.1, worst_ratio.2
                ),
            ),
            _ => Outcome::new(
                Verdict::Refuted,
                format!("the stretched rank is lowered at only {lowered} of {depths} off-halfway depths"),
            ),
        };
        Ok(o.with_evidence(ev))
    }
}

/// Checker for `integration-gain` (thesis 3.17): integrating an `n x n` observation along one
/// dimension increases the signal strength by a factor of `n`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegrationGainCheck {
    ns: Vec<u64>,
    /// Noise `(W, J)` pairs.
    noises: Vec<[f64; 2]>,
    /// Columns of the signal and its seeded draw.
    columns: u64,
    trials: u64,
    seed: u64,
}

impl Check for IntegrationGainCheck {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        self.ns
            .iter()
            .try_for_each(|&n| crate::claims::params::in_range("ns", n, 1, 4096))?;
        crate::claims::params::in_range("trials", self.trials, 10, 1_000_000)?;
        crate::claims::params::in_range("columns", self.columns, 2, 4096)
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        use crate::sim::integration::integration_gain;
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let signal: Vec<f64> = (0..self.columns).map(|_| rng.random::<f64>()).collect();
        let mut ev = vec![];
        let mut outside = vec![];
        let mut rates = vec![];
        for (q, &[w, j]) in self.noises.iter().enumerate() {
            let mut pts = vec![];
            for (k, &n) in self.ns.iter().enumerate() {
                let g = integration_gain(
                    &signal,
                    n as usize,
                    w,
                    j,
                    self.trials as usize,
                    self.seed + 1 + (q * self.ns.len() + k) as u64,
                );
                if !(g.interval.0 <= n as f64 && n as f64 <= g.interval.1) {
                    outside.push(format!(
                        "W = {w}, J = {j}, n = {n}: {:.3} [{:.3}, {:.3}]",
                        g.gain, g.interval.0, g.interval.1
                    ));
                }
                ev.push(format!(
                    "W = {w}, J = {j}, n = {n}: SNR gain {:.3} (95% interval [{:.3}, {:.3}])",
                    g.gain, g.interval.0, g.interval.1
                ));
                pts.push((n as f64, g.gain));
            }
            let r = super::Rate::fit(&pts);
            ev.push(format!("W = {w}, J = {j}: gain ~ {}", r.describe()));
            rates.push(r);
        }
        // The per-point F intervals decide; the fitted exponent (whose residual-based interval
        // ignores the known sampling error of each point) is reported beside them.
        let (v, s) = if outside.is_empty() {
            (
                Verdict::Holds,
                format!(
                    "summing the n pixels of each column multiplies the SNR by n: every measured gain's 95% interval contains n (n = {:?}, noises (W, J) = {:?}, {} frames each); fitted exponents of gain against n: {}",
                    self.ns,
                    self.noises,
                    self.trials,
                    rates.iter().map(|r| r.describe()).collect::<Vec<_>>().join(", ")
                ),
            )
        } else {
            (
                Verdict::Refuted,
                format!(
                    "the gain departs from n: {}; exponents {}",
                    outside.join("; "),
                    rates.iter().map(|r| r.describe()).collect::<Vec<_>>().join(", ")
                ),
            )
        };
        Ok(Outcome::new(v, s).with_evidence(ev))
    }
}
