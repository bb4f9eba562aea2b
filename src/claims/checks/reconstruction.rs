//! Claim `sf-vs-random-reconstruction` (thesis 3.7.5, Figs 3-14/3-15): end-to-end LMMSE
//! reconstructions through a spectrally flat mask, random on-off masks and pinholes, by the
//! simulator, averaged over seeds.

use crate::claims::params::Check;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::sim::compare::{candidates, compare};
use serde::Deserialize;

/// Checker for `sf-vs-random-reconstruction`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SfVsRandom {
    n: u64,
    family: String,
    snr_db: f64,
    beta: f64,
    seeds: u64,
    samples: u64,
    /// Exposure `t` of the MSE formula whose minimiser is the MSE-optimal pinhole.
    mse_exposure: f64,
    /// The simulator's conditions, declared: noise `(W, J)` and the prior's conventions, used
    /// to size the optimal pinholes.
    w: f64,
    j: f64,
    normalisation: crate::info::model::Normalisation,
    exponent: crate::info::model::DecayExponent,
    z: crate::info::model::DecayNormaliser,
}

impl Check for SfVsRandom {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let n = self.n as usize;
        use crate::info::model::{DecayExponent, DecayNormaliser, Model, Noise, Normalisation, Prior};
        // The simulator's scenes (sim::compare) are per pixel with u_k = 2k/n, Z = 1, W = 1,
        // J = 0: the optimal pinholes are sized under the same conditions or not at all.
        let simulator = (
            1.0,
            0.0,
            Normalisation::PerPixel,
            DecayExponent::TwoKOverN,
            DecayNormaliser::One,
        );
        if (self.w, self.j, self.normalisation, self.exponent, self.z) != simulator {
            return Err(crate::claims::params::out_of_range(
                "w, j, normalisation, exponent, z",
                "the simulator compares occluders at W = 1, J = 0, per pixel, u_k = 2k/n, Z = 1: declare these",
            ));
        }
        let prior = Prior::exp_decay(self.beta, self.exponent, self.z)?;
        let theta = self.w * 10f64.powf(self.snr_db / 10.0);
        let model = Model::new(theta, Noise::new(self.w, self.j)?, prior, self.normalisation)?;
        let (m_mi, _) = crate::design::pinhole::optimal_box(n, &model)?;
        let (m_mse, _) = crate::design::pinhole::mse_optimal_box(n, &model, self.mse_exposure)?;
        // The flat mask, random masks, the one-cell pinhole, then the MI-optimal and the
        // MSE-optimal boxes (one entry when they coincide).
        let mut cands = candidates(&self.family, m_mi);
        let last = cands.len() - 1;
        if m_mse == m_mi {
            cands[last].0 = format!("MI- and MSE-optimal pinhole ({m_mi} cells)");
        } else {
            cands[last].0 = format!("MI-optimal pinhole ({m_mi} cells)");
            cands.push((
                format!("MSE-optimal pinhole ({m_mse} cells)"),
                crate::sim::scene::OccluderSpec::open_box(m_mse),
            ));
        }
        let res = compare(
            1,
            &cands,
            n,
            self.snr_db,
            self.beta,
            self.seeds as usize,
            self.samples as usize,
        )
        .map_err(|e| ClaimError::Check(e.to_string()))?;
        let mut ev = vec![format!(
            "n = {n}, {} dB (theta = W 10^(dB/10), W = 1, J = 0), exponential-decay scene beta = {}, occluder halfway and repeating; {} seeds x {} scenes each (a new random mask per seed); MSE per pixel with 95% intervals over seeds",
            self.snr_db, self.beta, self.seeds, self.samples
        )];
        for r in &res {
            ev.push(format!(
                "{}: MSE {:.4} +- {:.4}, mean MI {:.1} bits",
                r.name, r.mse, r.half_width, r.mi_bits
            ));
        }
        // "Better" means the 95% intervals are apart.
        let flat = &res[0];
        let beats: Vec<bool> = res[1..]
            .iter()
            .map(|o| flat.mse + flat.half_width < o.mse - o.half_width)
            .collect();
        ev.push(format!(
            "flat better than (intervals apart): {}",
            res[1..]
                .iter()
                .zip(&beats)
                .map(|(o, b)| format!("{}: {b}", o.name))
                .collect::<Vec<_>>()
                .join(", ")
        ));
        // The claim compares the flat mask with random masks and the one-cell pinhole.
        let v = if beats[0] && beats[1] {
            Verdict::Holds
        } else {
            Verdict::Refuted
        };
        Ok(Outcome::new(
            v,
            format!(
                "MSE per pixel: {}",
                res.iter()
                    .map(|r| format!("{} {:.3} +- {:.3}", r.name, r.mse, r.half_width))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )
        .with_evidence(ev))
    }
}
