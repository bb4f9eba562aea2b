//! Masks compared end to end (thesis 3.7.5, Figs 3-14/3-15): for each candidate occluder, run
//! the simulator over many seeds and report the mean reconstruction error with a 95% interval.

use super::run::{run, Traces};
use super::scene::{OccluderKind, OccluderSpec, SceneError, SceneFile};
use rayon::prelude::*;
use serde::Serialize;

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

/// Run every `(name, occluder)` over seeds `1..=seeds` (`samples` scenes each; a random
/// occluder draws a new mask per seed) at `n` pixels per side in `dimension` 1 or 2, halfway,
/// with an exponential-decay scene (`beta`) at `snr_db` (`W = 1`, `J = 0`). Seed `s` gives the
/// same scenes to every candidate.
#[allow(clippy::too_many_arguments)]
pub fn compare(
    dimension: u8,
    cands: &[(String, OccluderSpec)],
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
                    let f = SceneFile::builder(occ.clone(), n)
                        .dimension(dimension)
                        .exp_decay(beta)
                        .snr_db(snr_db)
                        .samples(samples)
                        .seed(s)
                        .build()?;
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
pub fn candidates(flat_family: &str, m_opt: usize) -> Vec<(String, OccluderSpec)> {
    vec![
        ("spectrally flat".into(), OccluderSpec::family(flat_family)),
        ("random on-off p = 1/2".into(), OccluderSpec::random(0.5)),
        ("pinhole (1 cell)".into(), OccluderSpec::of_kind(OccluderKind::Pinhole)),
        (
            format!("optimal pinhole ({m_opt} cells)"),
            OccluderSpec::open_box(m_opt),
        ),
    ]
}
