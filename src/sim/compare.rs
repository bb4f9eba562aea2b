//! Masks compared end to end (thesis 3.7.5, Figs 3-14/3-15): for each candidate occluder, run
//! the simulator over many seeds and report the mean reconstruction error with a 95% interval.

use super::run::{run, Traces};
use super::scene::{SceneError, SceneFile};
use rayon::prelude::*;
use serde::Serialize;
use std::path::Path;

/// One candidate's result.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// Name.
    pub name: String,
    /// Mean per-pixel MSE over seeds.
    pub mse: f64,
    /// 95% half-width over seeds.
    pub half_width: f64,
    /// Mean MI of the operator (bits).
    pub mi_bits: f64,
    /// Seed 1's scene, observation and reconstruction.
    #[serde(skip)]
    pub first: Traces,
}

/// The scene file of one occluder (`[occluder]` body) at `n`, halfway, exponential-decay
/// scene, with a `[geometry]` body (empty, or e.g. `dimension = 2`).
pub fn scene_text(
    geometry: &str,
    occluder: &str,
    n: usize,
    snr_db: f64,
    beta: f64,
    samples: usize,
    seed: u64,
) -> String {
    format!(
        "[geometry]\n{geometry}\n[occluder]\n{occluder}\n[scene]\nprior = \"exp-decay\"\nbeta = {beta}\n[noise]\nw = 1.0\nsnr_db = {snr_db}\n[run]\nn = {n}\nsamples = {samples}\nseed = {seed}\n"
    )
}

/// Run every `(name, occluder body)` over seeds `1..=seeds` (`samples` scenes each; a random
/// occluder draws a new mask per seed) under the `[geometry]` body `geometry`. Seed `s` gives
/// the same scenes to every candidate.
pub fn compare(
    geometry: &str,
    cands: &[(String, String)],
    n: usize,
    snr_db: f64,
    beta: f64,
    seeds: usize,
    samples: usize,
) -> Result<Vec<Comparison>, SceneError> {
    cands
        .iter()
        .map(|(name, occ)| {
            let rows: Result<Vec<(f64, f64, Traces)>, SceneError> = (1..=seeds as u64)
                .into_par_iter()
                .map(|s| {
                    let f = SceneFile::parse(&scene_text(geometry, occ, n, snr_db, beta, samples, s), Path::new("."))?;
                    let o = run(&f)?;
                    Ok((o.report.mse_per_pixel.0, o.report.mi_bits.unwrap_or(f64::NAN), o.traces))
                })
                .collect();
            let rows = rows?;
            let k = rows.len() as f64;
            let m = rows.iter().map(|r| r.0).sum::<f64>() / k;
            let sd = (rows.iter().map(|r| (r.0 - m).powi(2)).sum::<f64>() / (k - 1.0).max(1.0)).sqrt();
            Ok(Comparison {
                name: name.clone(),
                mse: m,
                half_width: 1.96 * sd / k.sqrt(),
                mi_bits: rows.iter().map(|r| r.1).sum::<f64>() / k,
                first: rows.into_iter().next().map(|r| r.2).expect("at least one seed"),
            })
        })
        .collect()
}

/// The occluders of Figs 3-14/3-15: a flat family, random on-off p = 1/2, a 1-cell pinhole and
/// the optimal-width pinhole of `m_opt` cells.
pub fn candidates(flat_family: &str, m_opt: usize) -> Vec<(String, String)> {
    vec![
        (
            "spectrally flat".into(),
            format!("kind = \"family\"\nfamily = \"{flat_family}\""),
        ),
        ("random on-off p = 1/2".into(), "kind = \"random\"\np = 0.5".into()),
        ("pinhole (1 cell)".into(), "kind = \"pinhole\"".into()),
        (
            format!("optimal pinhole ({m_opt} cells)"),
            format!("kind = \"box\"\nopen_cells = {m_opt}"),
        ),
    ]
}
