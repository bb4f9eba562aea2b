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

/// Checker for `lmmse-printed` (thesis 3.6): the printed estimator against the posterior mean,
/// with a Monte Carlo regression that uses neither formula as the referee.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LmmsePrinted {
    form: crate::info::estimator::PrintedLmmse,
    n: u64,
    beta: f64,
    /// The stationary prior's exponent convention and normaliser.
    exponent: crate::info::model::DecayExponent,
    z: crate::info::model::DecayNormaliser,
    rho: f64,
    sigmas: Vec<f64>,
    samples: u64,
    seed: u64,
    /// The printed gain agrees with the posterior when their relative distance is below this.
    exact_tol: f64,
    /// The regression's relative excess MSE over the posterior gain must stay below this (its
    /// sampling error).
    mc_tol: f64,
    /// The regression "resolves" a printed form's excess when that excess is this many times
    /// the regression's own.
    resolve_factor: f64,
}

impl Check for LmmsePrinted {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        crate::claims::params::in_range("n", self.n, 3, 200)?;
        crate::claims::params::in_range("samples", self.samples, 100, 10_000_000)
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let rows = crate::info::estimator::printed_against_posterior(
            self.form,
            self.n as usize,
            (self.beta, self.exponent, self.z),
            self.rho,
            &self.sigmas,
            self.samples as usize,
            self.seed,
        )?;
        let worst_mc = rows.iter().map(|r| r.regression_excess).fold(0.0, f64::max);
        if worst_mc > self.mc_tol {
            return Err(ClaimError::Check(format!(
                "the Monte Carlo regression's MSE is {worst_mc:.3e} (relative) above the posterior mean's, above mc_tol = {}: raise samples",
                self.mc_tol
            )));
        }
        let case = |r: &crate::info::estimator::GainComparison| format!("{} A with {} prior", r.transfer, r.prior);
        let cases = |right: bool| {
            let mut v: Vec<String> = vec![];
            for r in rows.iter().filter(|r| (r.printed < self.exact_tol) == right) {
                if !v.contains(&case(r)) {
                    v.push(case(r));
                }
            }
            v
        };
        let (right, wrong) = (cases(true), cases(false));
        let evidence = rows
            .iter()
            .map(|r| {
                format!(
                    "{}, sigma = {}: printed gain {:.2e} from the posterior gain, its MSE {:.3e} above the optimum (relative); the regression's MSE {:.1e} above; ||A^T Q A - A^T A Q|| / ||A^T A Q|| = {:.1e}",
                    case(r),
                    r.sigma,
                    r.printed,
                    r.printed_excess,
                    r.regression_excess,
                    r.commutation
                )
            })
            .collect();
        let agree = format!(
            "the printed estimator equals the posterior mean Q A^T (A Q A^T + I/sigma)^-1 y (to {:.1e}) for {}",
            rows.iter()
                .filter(|r| r.printed < self.exact_tol)
                .map(|r| r.printed)
                .fold(0.0, f64::max),
            if right.is_empty() {
                "no case".to_string()
            } else {
                right.join(", ")
            }
        );
        let bad: Vec<_> = rows.iter().filter(|r| r.printed >= self.exact_tol).collect();
        let outcome = if bad.is_empty() {
            Outcome::new(Verdict::Holds, format!("{agree}, at every sigma of {:?}; a regression of x on y over {} draws comes within {worst_mc:.1e} (relative MSE) of it", self.sigmas, self.samples))
        } else {
            let (lo, hi) = bad.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), r| {
                (lo.min(r.printed_excess), hi.max(r.printed_excess))
            });
            let resolved = bad
                .iter()
                .filter(|r| r.printed_excess > self.resolve_factor * r.regression_excess)
                .count();
            // Agreement exactly where A^T Q A = A^T A Q: then the printed form is right for
            // commuting A and Q and wrong otherwise.
            let commuting = rows
                .iter()
                .all(|r| (r.commutation < self.exact_tol) == (r.printed < self.exact_tol));
            let verdict = if commuting {
                Verdict::HoldsCorrected
            } else {
                Verdict::Refuted
            };
            Outcome::new(
                verdict,
                format!(
                    "{agree}{}; for {} its reconstructions' mean squared error exceeds the posterior mean's by a relative {lo:.1e} to {hi:.2}; a regression of x on y over {} draws (using neither formula) comes within {worst_mc:.1e} of the posterior mean and resolves the excess in {resolved} of these {} cases",
                    if commuting { ", exactly the cases where A and Q commute (||A^T Q A - A^T A Q|| = 0)" } else { "" },
                    wrong.join(", "),
                    self.samples,
                    bad.len()
                ),
            )
            .with_correction(format!(
                "x_hat = sigma (sigma Q A^T A + I)^-1 Q A^T y = Q A^T (A Q A^T + I/sigma)^-1 y for every A and Q{}, the gain the regression converges to (within {worst_mc:.1e} in relative MSE)",
                if commuting { " (the printed form only where A Q = Q A, as for a circulant A with a stationary prior)" } else { "" }
            ))
        };
        Ok(outcome.with_evidence(evidence))
    }
}
