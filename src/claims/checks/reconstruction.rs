//! Claim `sf-vs-random-reconstruction` (seed 3.7.5, Figs 3-14/3-15): end-to-end LMMSE
//! reconstructions through a spectrally flat mask, random on-off masks and pinholes, by the
//! simulator, averaged over seeds.

use crate::claims::params::Params;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::sim::compare::compare;

fn ce(e: impl std::fmt::Display) -> ClaimError {
    ClaimError::Check(e.to_string())
}

/// Checker for `sf-vs-random-reconstruction`.
pub fn sf_vs_random(p: &Params) -> Result<Outcome, ClaimError> {
    let n = p.u64("n")? as usize;
    let seeds = p.u64("seeds")? as usize;
    let samples = p.u64("samples")? as usize;
    let (snr, beta) = (p.f64("snr_db")?, p.f64("beta")?);
    let flat_family = p.str("family")?;
    let model = crate::design::design_model(10f64.powf(snr / 10.0), beta, 0.0).map_err(ce)?;
    let (m_opt, _) = crate::design::pinhole::optimal_box(n, &model).map_err(ce)?;
    let cands = candidates(flat_family, m_opt);
    let res: Vec<(String, f64, f64, Option<f64>)> = compare("", &cands, n, snr, beta, seeds, samples)
        .map_err(ce)?
        .into_iter()
        .map(|c| (c.name, c.mse, c.half_width, Some(c.mi_bits)))
        .collect();
    let mut ev = vec![format!(
        "n = {n}, {snr} dB (theta = W 10^(dB/10), W = 1, J = 0), exponential-decay scene beta = {beta}, occluder halfway and repeating; {seeds} seeds x {samples} scenes each (a new random mask per seed); MSE per pixel with 95% intervals over seeds"
    )];
    for r in &res {
        ev.push(format!(
            "{}: MSE {:.4} +- {:.4}, mean MI {:.1} bits",
            r.0,
            r.1,
            r.2,
            r.3.unwrap_or(f64::NAN)
        ));
    }
    let flat = &res[0];
    let beats = |o: &(String, f64, f64, Option<f64>)| flat.1 + flat.2 < o.1 - o.2;
    let vs_random = beats(&res[1]);
    let vs_pin = beats(&res[2]);
    let vs_opt = beats(&res[3]);
    ev.push(format!(
        "flat better than random (intervals apart): {vs_random}; than the 1-cell pinhole: {vs_pin}; than the optimal pinhole: {vs_opt}"
    ));
    let v = if vs_random && vs_pin {
        Verdict::Holds
    } else {
        Verdict::Refuted
    };
    Ok(Outcome::new(
        v,
        format!(
            "MSE per pixel: flat {:.3}, random {:.3}, pinhole {:.3}, optimal pinhole {:.3} (95% intervals {:.3}, {:.3}, {:.3}, {:.3})",
            res[0].1, res[1].1, res[2].1, res[3].1, res[0].2, res[1].2, res[2].2, res[3].2
        ),
    )
    .with_evidence(ev))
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
