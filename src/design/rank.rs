//! Every candidate aperture evaluated under one set of conditions and ranked by MI
//! (thesis 3.4-3.7, 3.13, 4.1.2). This is what `umbra design` prints.

use super::edge::{edge_mi, edge_mse, MAX_EDGE_N};
use super::local::{local_search_menu, SWAP_MAX_N};
use super::menu::{best_entry, flat_near, half_menu, singer_menu};
use super::pinhole::optimal_box;
use crate::info::apertures::{box_aperture, open};
use crate::info::expectation::{onoff_expected_per_pixel, onoff_pstar_finite};
use crate::info::mi::{frequency_snrs, mi_circulant, mse_circulant};
use crate::info::model::Model;
use crate::info::montecarlo::RandomMask;
use crate::info::InfoError;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// Largest `n` at which [`rank`] runs the local search from the menu's winner (one pass over
/// the flips scores `n` moves of `O(n)` each).
pub const LOCAL_SEARCH_MAX_N: usize = 4095;

/// Accepted moves allowed per cell in each run of that search.
pub const LOCAL_SEARCH_MOVES_PER_CELL: usize = 4;

/// Kicks of the iterated local search: `LOCAL_SEARCH_BUDGET` over the cost of one pass
/// (`n^2`, plus `n^3 / 2` where pair moves are tried), at most [`LOCAL_SEARCH_MAX_KICKS`].
pub const LOCAL_SEARCH_BUDGET: u64 = 1 << 22;

/// Upper limit on the kicks (300 reach the exhaustive optimum within 0.5% at n <= 15 in
/// `tests/design.rs`).
pub const LOCAL_SEARCH_MAX_KICKS: usize = 300;

/// What kind of aperture a candidate is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// The best entry of the menu of stretched flat masks (3.4).
    Menu,
    /// A flat mask at a fixed transmissivity (1/2, 1/4, 1/8 or requested).
    Flat,
    /// The optimal circulant box (3.13).
    Pinhole,
    /// Random on-off cells at the finite-n optimal transmissivity (3.7.2).
    Random,
    /// The edge camera (4.1.2).
    Edge,
    /// No occluder.
    Open,
    /// The menu improved by local search (flips, pair moves and kicks from every entry, `design::local`).
    Local,
    /// The user's own mask (`umbra design --mask`).
    User,
    /// A known 2D family at the sensor's shape (2D MURA, twin-prime URA).
    Family,
    /// A lens, `A = I` (reference only: not an occluder).
    Lens,
}

/// One evaluated candidate.
#[derive(Debug, Clone, Serialize)]
pub struct Candidate {
    /// Human-readable name.
    pub name: String,
    /// Its kind.
    pub kind: Kind,
    /// Transmissivity.
    pub p: f64,
    /// MI in bits in [`Ranking::convention`] (the thesis' `log2 det(I + A Q A^T / sigma^2)` by
    /// default, half of it in Shannon's).
    pub mi_bits: f64,
    /// `mi_bits / n`.
    pub mi_bits_per_pixel: f64,
    /// LMMSE error, total over the `n` pixels (trace of the posterior covariance), at the
    /// requested exposure.
    #[serde(rename = "mse_total")]
    pub mse: f64,
    /// Frequencies whose SNR `d_k |a_hat_k|^2 / (n (W + pJ))` is at least 1 (circulant
    /// candidates; `None` for the edge camera).
    pub frequencies_above_noise: Option<usize>,
    /// How the value was obtained and anything substituted.
    pub note: String,
    /// The mask of length `n` (not serialised; written by `--out`).
    #[serde(skip)]
    pub mask: Option<Vec<f64>>,
}

/// The ranking.
#[derive(Debug, Clone, Serialize)]
pub struct Ranking {
    /// Resolution (pixels in all).
    pub n: usize,
    /// `[rows, cols]` of the sensor (`[1, n]` for a 1D design).
    pub shape: [usize; 2],
    /// Candidates, best MI first.
    pub candidates: Vec<Candidate>,
    /// Index into `candidates` of the best occluder (the lens excluded).
    pub recommended: usize,
    /// The effective pixel count (3.4): the scale of the best menu entry.
    pub effective_pixels: usize,
    /// Substitutions and fallbacks, in words.
    pub notes: Vec<String>,
    /// The MI convention of every `mi_bits`.
    pub convention: crate::info::model::Convention,
}

impl Ranking {
    /// Express every MI in convention `c` (the ranking is computed in the log-det convention;
    /// Shannon's is half, so the order is unchanged).
    pub fn in_convention(mut self, c: crate::info::model::Convention) -> Ranking {
        use crate::info::model::Convention;
        let f = match (self.convention, c) {
            (Convention::LogDet, Convention::Shannon) => 0.5,
            (Convention::Shannon, Convention::LogDet) => 2.0,
            _ => 1.0,
        };
        for cand in &mut self.candidates {
            cand.mi_bits *= f;
            cand.mi_bits_per_pixel *= f;
        }
        self.convention = c;
        self
    }
}

/// Options of [`rank`].
#[derive(Debug, Clone)]
pub struct Options {
    /// Exposure time for the MSE (noise variance `(W + pJ)/(n t)`).
    pub t: f64,
    /// Extra requested transmissivities for flat masks (besides 1/2, 1/4, 1/8).
    pub p_requests: Vec<f64>,
    /// Seed of the random on-off masks.
    pub seed: u64,
    /// Random masks averaged for the random candidate's MSE.
    pub random_samples: usize,
    /// The user's own mask, ranked with the candidates: a name and `n` (1D) or `rows cols`
    /// (2D, row-major) values in `[0, 1]`.
    pub user_mask: Option<(String, Vec<f64>)>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            t: 1.0,
            p_requests: vec![],
            seed: 1,
            random_samples: 16,
            user_mask: None,
        }
    }
}

fn circulant(
    name: String,
    kind: Kind,
    a: Vec<f64>,
    model: &Model,
    t: f64,
    note: String,
) -> Result<Candidate, InfoError> {
    let mi = mi_circulant(&a, model)?;
    let above = frequency_snrs(&a, model)?.iter().filter(|s| **s >= 1.0).count();
    Ok(Candidate {
        name,
        kind,
        p: mi.p,
        mi_bits: mi.mi_bits,
        mi_bits_per_pixel: mi.mi_bits_per_pixel,
        mse: mse_circulant(&a, model, t)?,
        frequencies_above_noise: Some(above),
        note,
        mask: Some(a),
    })
}

/// Evaluate and rank every candidate aperture of resolution `n >= 2` under `model`.
///
/// All values are exact finite-n evaluations (FFT, within `3e-15` relative: `docs/accuracy.md`) except: the
/// random candidate's MI is the finite-n expectation of eq 3.23 and its MSE a mean over
/// `random_samples` seeded masks; the edge camera is evaluated on the dense path (only for
/// `n <= 4096`).
pub fn rank(n: usize, model: &Model, opt: &Options) -> Result<Ranking, InfoError> {
    if n < 2 {
        return Err(InfoError::Size(format!(
            "n = {n}: a design needs at least 2 pixels (with n = 1 every aperture is the same)"
        )));
    }
    if n > 1 << 16 {
        return Err(InfoError::Size(format!(
            "n = {n}: the optimal-pinhole search is O(n^2 log n); at most n = 65536"
        )));
    }
    let t = crate::info::positive("t", opt.t)?;
    let mut notes = vec![];
    let mut out = vec![];
    if let Some((name, a)) = opt.user_mask.clone() {
        if a.len() != n {
            return Err(InfoError::Size(format!(
                "the mask has {} cells; a design at n = {n} needs {n}",
                a.len()
            )));
        }
        out.push(circulant(
            format!("your mask: {name}"),
            Kind::User,
            a,
            model,
            t,
            "as given".into(),
        )?);
    }
    // The menu (3.4): Singer masks at n = 2^K - 1 as in the thesis, flat ~1/2 families otherwise.
    let menu = if (n + 1).is_power_of_two() && n >= 3 {
        singer_menu(n).map_err(|e| InfoError::Size(e.to_string()))?
    } else {
        half_menu(n)
    };
    let winner = &menu[best_entry(&menu, model)?.0];
    out.push(circulant(
        format!("menu: {} at scale {} stretched to {n}", winner.source, winner.scale),
        Kind::Menu,
        winner.mask.clone(),
        model,
        t,
        format!(
            "best of {} menu entries (scales 1..{})",
            menu.len(),
            menu.last().map_or(1, |e| e.scale)
        ),
    )?);
    // Local search from the menu's winner under these conditions.
    if n <= LOCAL_SEARCH_MAX_N {
        // One run's pass costs n flips of O(n), plus n^2 / 2 pair moves of O(n) where they are tried.
        let pass = (n * n) as u64 + if n <= SWAP_MAX_N { (n * n * n / 2) as u64 } else { 0 };
        let kicks = (LOCAL_SEARCH_BUDGET / pass).min(LOCAL_SEARCH_MAX_KICKS as u64) as usize;
        let r = local_search_menu(&menu, model, LOCAL_SEARCH_MOVES_PER_CELL * n, kicks, opt.seed)?;
        if r.cells_changed > 0 {
            let gain = 100.0 * (r.mi_bits - r.start_mi_bits) / r.start_mi_bits.abs();
            out.push(circulant(
                "menu + local search".to_string(),
                Kind::Local,
                r.mask,
                model,
                t,
                format!(
                    "from every menu entry, then {kicks} kicks: {} flips, {} pair moves, {} cells changed from the menu's best, MI +{gain:.3}% ({} moves scored)",
                    r.flips, r.swaps, r.cells_changed, r.evaluated
                ),
            )?);
        } else {
            notes.push(format!(
                "local search from every menu entry ({kicks} kicks) found nothing better than the menu's best: no improving flip{} ({} moves scored)",
                if n <= SWAP_MAX_N { " or pair move" } else { "" },
                r.evaluated
            ));
        }
    } else {
        notes.push(format!(
            "no local search above n = {LOCAL_SEARCH_MAX_N} (each pass over the flips costs O(n^2))"
        ));
    }
    // Flat masks at fixed transmissivities.
    let mut ps = vec![0.5, 0.25, 0.125];
    ps.extend(&opt.p_requests);
    for p in ps {
        if !(p > 0.0 && p < 1.0) {
            return Err(InfoError::Domain {
                name: "p",
                value: p,
                accepted: "strictly between 0 and 1",
            });
        }
        match flat_near(p, n) {
            Some((e, sub)) => {
                if let Some(s) = &sub {
                    notes.push(s.clone());
                }
                let note = if e.scale == n {
                    format!("exact length {n}")
                } else {
                    format!("length {} stretched to {n}", e.scale)
                };
                let name = format!("flat p~{p:.3}: {} ({})", e.source, e.scale);
                if !out.iter().any(|c: &Candidate| c.mask.as_ref() == Some(&e.mask)) {
                    out.push(circulant(name, Kind::Flat, e.mask, model, t, note)?);
                }
            }
            None => notes.push(format!(
                "no flat family exists at length <= {n}; no flat mask near p = {p}"
            )),
        }
    }
    // The optimal circulant pinhole.
    let (m, _) = optimal_box(n, model)?;
    out.push(circulant(
        format!("optimal pinhole: box of {m}/{n} cells"),
        Kind::Pinhole,
        box_aperture(n, m)?,
        model,
        t,
        "exhaustive over all widths".into(),
    )?);
    // Random on-off at the finite-n optimal p.
    let ps = onoff_pstar_finite(n, model)?;
    let expected = onoff_expected_per_pixel(n, ps, model)?;
    let mut mses = vec![];
    let mut first = None;
    for s in 0..opt.random_samples.max(1) {
        let mut rng = ChaCha8Rng::seed_from_u64(opt.seed);
        rng.set_stream(s as u64 + 1);
        let a = RandomMask::OnOff { p: ps }.sample(n, &mut rng);
        mses.push(mse_circulant(&a, model, t)?);
        first.get_or_insert(a);
    }
    let first = first.expect("at least one sample");
    let mut rc = circulant(
        format!("random on-off at p* = {ps:.3}"),
        Kind::Random,
        first,
        model,
        t,
        format!(
            "MI: expectation over masks (eq 3.23); MSE: mean of {} seeded masks; mask written: sample 1 (seed {})",
            mses.len(),
            opt.seed
        ),
    )?;
    rc.mi_bits_per_pixel = expected;
    rc.mi_bits = expected * n as f64;
    rc.p = ps;
    rc.mse = mses.iter().sum::<f64>() / mses.len() as f64;
    out.push(rc);
    // The edge camera.
    if n <= MAX_EDGE_N {
        let mi = edge_mi(n, model)?;
        out.push(Candidate {
            name: "edge camera".into(),
            kind: Kind::Edge,
            p: 0.5,
            mi_bits: mi,
            mi_bits_per_pixel: mi / n as f64,
            mse: edge_mse(n, model, t)?,
            frequencies_above_noise: None,
            note: "non-repeating half-plane, dense path".into(),
            // What the simulator reads for a non-repeating occluder: 2n - 1 cells, the first n open
            // (A_ij = cells[j + n - 1 - i] / n is 1/n exactly for j <= i).
            mask: Some((0..2 * n - 1).map(|j| if j < n { 1.0 } else { 0.0 }).collect()),
        });
    } else {
        notes.push(format!("edge camera skipped: dense path only for n <= {MAX_EDGE_N}"));
    }
    out.push(circulant(
        "open aperture".into(),
        Kind::Open,
        open(n)?,
        model,
        t,
        "no occluder".into(),
    )?);
    out.push(lens(n, model, t)?);
    out.sort_by(|a, b| b.mi_bits.total_cmp(&a.mi_bits));
    let recommended = out
        .iter()
        .position(|c| c.kind != Kind::Lens)
        .expect("occluders present");
    Ok(Ranking {
        n,
        shape: [1, n],
        candidates: out,
        recommended,
        effective_pixels: winner.scale,
        notes,
        convention: crate::info::model::Convention::LogDet,
    })
}

/// A lens, `A = I`, with all the light (`p = 1`): per-frequency SNR `d_k n / (W + J)`.
fn lens(n: usize, model: &Model, t: f64) -> Result<Candidate, InfoError> {
    let d = model.scene_spectrum(n)?;
    let noise = model.noise.power(1.0);
    let snr = |dk: f64| dk * n as f64 / noise;
    let mi = crate::info::accurate_sum(d.iter().map(|&dk| snr(dk).ln_1p())) / std::f64::consts::LN_2;
    Ok(Candidate {
        name: "lens (reference)".into(),
        kind: Kind::Lens,
        p: 1.0,
        mi_bits: mi,
        mi_bits_per_pixel: mi / n as f64,
        mse: d.iter().map(|&dk| 1.0 / (1.0 / dk + t * snr(1.0))).sum(),
        frequencies_above_noise: Some(d.iter().filter(|&&dk| snr(dk) >= 1.0).count()),
        note: "A = I: not an occluder, shown for reference".into(),
        mask: None,
    })
}
