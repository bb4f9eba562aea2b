//! Claims of thesis 4.5: blind occluder estimation from video. The computation is in
//! [`crate::nlos::blind`]; these checkers set up the declared simulations and compare the
//! measured quantities with the thresholds their claim files declare.

use crate::claims::params::{in_range, out_of_range, Check};
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::nlos::blind::estimate::{Readings, Sampling, Zeros};
use crate::nlos::blind::model::{Motion, Simulation, SnrOn};
use crate::nlos::blind::online::{growth, replacement_age, uniformity, Growth, Uniformity};
use crate::nlos::blind::phase::{success_rate, PhaseSettings};
use crate::nlos::blind::study;
use serde::Deserialize;

impl From<crate::nlos::blind::BlindError> for ClaimError {
    fn from(e: crate::nlos::blind::BlindError) -> Self {
        ClaimError::Check(e.to_string())
    }
}

/// The simulated video every Algorithm 1 claim declares: switching lights (each difference
/// frame exactly `per_frame` impulses) behind a correlated random occluder.
#[derive(Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct Video {
    scene: u64,
    occluder: u64,
    correlation_rounds: u64,
    frames: u64,
    per_frame: u64,
    snr_db: Option<f64>,
    snr_on: SnrOn,
}

impl Video {
    fn simulation(&self, seed: u64) -> Simulation {
        Simulation {
            scene: self.scene as usize,
            occluder: self.occluder as usize,
            open: 0.5,
            correlation_rounds: self.correlation_rounds as usize,
            frames: self.frames as usize,
            channels: 1,
            motion: Motion::Lights {
                per_frame: self.per_frame as usize,
            },
            snr_db: self.snr_db,
            snr_on: self.snr_on,
            effects: Default::default(),
            seed,
        }
    }

    fn check(&self) -> Result<(), ClaimError> {
        self.simulation(0)
            .validate()
            .map_err(|e| out_of_range("video", e.to_string()))
    }

    fn describe(&self) -> String {
        format!(
            "{} frames of a {s} x {s} scene of switching lights ({} per frame) behind a {m} x {m} random occluder ({} majority rounds), {}",
            self.frames,
            self.per_frame,
            self.correlation_rounds,
            match self.snr_db {
                None => "noiseless".to_string(),
                Some(db) => format!("{db} dB on the {} frames", match self.snr_on {
                    SnrOn::Raw => "raw",
                    SnrOn::MeanSubtracted => "mean-subtracted",
                    SnrOn::Difference => "difference",
                }),
            },
            s = self.scene,
            m = self.occluder
        )
    }
}

/// How Algorithm 1's draws are read in a claim file.
#[derive(Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Draws {
    /// Independent draws.
    Random,
    /// Consecutive frames from the first.
    Sequential,
}

/// The regulariser grid a claim file declares: `10^(k / per_decade)` for `k` in `[lo, hi]`.
fn lambda_grid(exponents: [i64; 2], per_decade: u64) -> Vec<f64> {
    (exponents[0]..=exponents[1])
        .map(|k| 10f64.powf(k as f64 / per_decade as f64))
        .collect()
}

fn readings(zeros: Zeros, draws: Draws) -> Readings {
    Readings {
        zeros,
        sampling: match draws {
            Draws::Random => Sampling::WithReplacement,
            Draws::Sequential => Sampling::Sequential { start: 0 },
        },
        ..Readings::default()
    }
}

/// 4.5.5: with ideally sparse frames (each difference frame one impulse) the occluder is read
/// off exactly, and the running geometric mean keeps it exact.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlindIdealSparse {
    sides: Vec<u64>,
    scene: u64,
    frames: u64,
    iterations: u64,
    seeds: Vec<u64>,
    /// Correlation counted as exact (round-off of the FFT correlation and of exp/ln).
    exact: f64,
}

impl Check for BlindIdealSparse {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        if self.sides.is_empty() || self.sides.iter().any(|&m| !(2..=128).contains(&m)) {
            return Err(out_of_range("sides", "occluder sides of 2 to 128"));
        }
        in_range("iterations", self.iterations, 1, 10_000)?;
        in_range("frames", self.frames, self.iterations + 1, 100_000)?;
        if self.seeds.is_empty() {
            return Err(out_of_range("seeds", "at least one seed"));
        }
        Ok(())
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let (mut worst, mut cases, mut bad) = (f64::INFINITY, 0, vec![]);
        for &m in &self.sides {
            for &seed in &self.seeds {
                let v = Video {
                    scene: self.scene,
                    occluder: m,
                    correlation_rounds: 0,
                    frames: self.frames,
                    per_frame: 1,
                    snr_db: None,
                    snr_on: SnrOn::Raw,
                };
                let sim = v.simulation(seed).run()?;
                let ks: Vec<usize> = (1..=self.iterations as usize).collect();
                let curve = study::iteration_curve(&sim, &Readings::default(), &ks, seed)?;
                cases += 1;
                for p in &curve {
                    worst = worst.min(p.correlation);
                    if p.fraction_right != 1.0 || p.correlation < 1.0 - self.exact {
                        bad.push(format!(
                            "m = {m}, seed {seed}, k = {}: {:.6} ({} right)",
                            p.k, p.correlation, p.fraction_right
                        ));
                    }
                }
            }
        }
        let summary = format!(
            "noiseless switching single lights, occluders of side {:?} ({} videos): every estimate A_1 .. A_{} matches the occluder up to a shift, lowest correlation 1 - {:.1e}, {}",
            self.sides,
            cases,
            self.iterations,
            1.0 - worst,
            if bad.is_empty() { "every cell right after thresholding at the mean".to_string() } else { format!("{} estimates not exact", bad.len()) }
        );
        let verdict = if bad.is_empty() {
            Verdict::Holds
        } else {
            Verdict::Refuted
        };
        Ok(Outcome::new(verdict, summary).with_evidence(bad.into_iter().take(5).collect()))
    }
}

/// 4.5.5: "sampling 100 frames" suffices: recovery against iterations, averaged over videos.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlindIterations {
    video: Video,
    seeds: Vec<u64>,
    checkpoints: Vec<u64>,
    /// The thesis' iteration count.
    thesis_iterations: u64,
    zeros: Zeros,
    draws: Draws,
    /// Largest further gain in mean correlation, from the thesis' count to the last checkpoint,
    /// for the count to be "enough".
    tolerance: f64,
}

impl Check for BlindIterations {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        self.video.check()?;
        if self.seeds.is_empty() {
            return Err(out_of_range("seeds", "at least one seed"));
        }
        if !self.checkpoints.windows(2).all(|w| w[0] < w[1]) || !self.checkpoints.contains(&self.thesis_iterations) {
            return Err(out_of_range(
                "checkpoints",
                "ascending iteration counts that include thesis_iterations",
            ));
        }
        in_range("checkpoints", *self.checkpoints.last().unwrap_or(&0), 1, 100_000)
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let ks: Vec<usize> = self.checkpoints.iter().map(|&k| k as usize).collect();
        let mut mean = vec![0.0; ks.len()];
        for &seed in &self.seeds {
            let sim = self.video.simulation(seed).run()?;
            let r = readings(self.zeros, self.draws);
            for (m, p) in mean.iter_mut().zip(study::iteration_curve(&sim, &r, &ks, seed)?) {
                *m += p.correlation / self.seeds.len() as f64;
            }
        }
        let at = |k: u64| mean[self.checkpoints.iter().position(|&c| c == k).expect("checked")];
        let (r0, rt, rl) = (mean[0], at(self.thesis_iterations), *mean.last().expect("checked"));
        let last = *self.checkpoints.last().expect("checked");
        let peak = self.checkpoints[mean
            .iter()
            .enumerate()
            .fold(0, |b, (i, v)| if *v > mean[b] { i } else { b })];
        let curve: Vec<String> = self
            .checkpoints
            .iter()
            .zip(&mean)
            .map(|(k, r)| format!("{k}: {r:.3}"))
            .collect();
        let summary = format!(
            "{} ({} videos): mean recovery (best-shift correlation) by iterations {}; from {} to {last} iterations it changes by {:+.3} (tolerance {}), the best checkpoint is {peak}, and the first frame alone gives {r0:.3}",
            self.video.describe(),
            self.seeds.len(),
            curve.join(", "),
            self.thesis_iterations,
            rl - rt,
            self.tolerance
        );
        let verdict = if rl - rt <= self.tolerance {
            Verdict::Holds
        } else {
            Verdict::Refuted
        };
        let out = Outcome::new(verdict, summary);
        Ok(if verdict == Verdict::Refuted {
            out.with_correction(format!(
                "{} iterations are not enough here: recovery still rises by {:.3} up to {last}",
                self.thesis_iterations,
                rl - rt
            ))
        } else {
            out
        })
    }
}

/// How the occluder is scaled for (4.3).
#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "kebab-case")]
pub enum OccluderScale {
    /// Cells 0 and 1.
    Binary,
    /// Cells divided by the number of open cells (the operator averages).
    UnitSum,
}

/// 4.5.7: "a value of lambda between 1 and 10 yielded the best reconstructions".
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlindLambda {
    video: Video,
    snrs: Vec<f64>,
    seed: u64,
    scale: OccluderScale,
    /// The thesis' range.
    range: [f64; 2],
    /// The grid: `10^(k / per_decade)` for `k` in `[lo, hi]`.
    exponents: [i64; 2],
    per_decade: u64,
}

impl Check for BlindLambda {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        self.video.check()?;
        in_range("per_decade", self.per_decade, 1, 20)?;
        if self.snrs.is_empty() || self.exponents[0] >= self.exponents[1] || self.range[0] >= self.range[1] {
            return Err(out_of_range("snrs", "at least one SNR, an ascending grid and range"));
        }
        Ok(())
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let grid = lambda_grid(self.exponents, self.per_decade);
        let mut rows = vec![];
        let mut inside = true;
        let (mut ratio_lo, mut ratio_hi, mut in_snrs) = (f64::INFINITY, 0.0f64, vec![]);
        for &db in &self.snrs {
            let v = Video {
                snr_db: Some(db),
                ..self.video.clone()
            };
            let sim = v.simulation(self.seed).run()?;
            let scale = match self.scale {
                OccluderScale::Binary => 1.0,
                OccluderScale::UnitSum => 1.0 / sim.occluder.data.iter().sum::<f64>(),
            };
            let sw = study::lambda_sweep(&sim, scale, &grid)?;
            let in_range_best = sw
                .errors
                .iter()
                .filter(|(l, _)| *l >= self.range[0] && *l <= self.range[1])
                .map(|e| e.1)
                .fold(f64::INFINITY, f64::min);
            let here = sw.best.0 >= self.range[0] && sw.best.0 <= self.range[1];
            inside &= here;
            if here {
                in_snrs.push(db);
            }
            ratio_lo = ratio_lo.min(sw.best.0 / sw.map_lambda);
            ratio_hi = ratio_hi.max(sw.best.0 / sw.map_lambda);
            rows.push(format!(
                "{db} dB: best lambda {:.2e} (error {:.2e}), sigma^2/sigma_x^2 = {:.2e}, best in [{}, {}] {:.2e} ({:.1}x the error)",
                sw.best.0,
                sw.best.1,
                sw.map_lambda,
                self.range[0],
                self.range[1],
                in_range_best,
                in_range_best / sw.best.1
            ));
        }
        let summary = format!(
            "true occluder, {} cells, mean-subtracted frames of {}, relative error over a grid of {} per decade from 1e{} to 1e{}: {}",
            match self.scale {
                OccluderScale::Binary => "0/1",
                OccluderScale::UnitSum => "unit-sum",
            },
            Video { snr_db: None, ..self.video.clone() }.describe().replace(", noiseless", ""),
            self.per_decade,
            self.exponents[0] as f64 / self.per_decade as f64,
            self.exponents[1] as f64 / self.per_decade as f64,
            rows.join("; ")
        );
        if inside {
            return Ok(Outcome::new(Verdict::Holds, summary));
        }
        Ok(Outcome::new(Verdict::HoldsCorrected, summary).with_correction(format!(
            "the best lambda follows sigma^2/sigma_x^2 (the posterior-mean value, {ratio_lo:.2} to {ratio_hi:.2} times it on this grid) rather than a fixed range: it lies in [{}, {}] only at {}",
            self.range[0],
            self.range[1],
            if in_snrs.is_empty() {
                "none of the SNRs".to_string()
            } else {
                format!("{in_snrs:?} dB")
            }
        )))
    }
}

/// 4.5.7 footnote: an assumed scene too small gives nonsense, too large gives noise in the
/// margin while the scene stays intelligible.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlindSceneSize {
    video: Video,
    seed: u64,
    sides: Vec<u64>,
    /// `lambda` as a multiple of the posterior-mean value `sigma^2 / sigma_x^2`.
    lambda_factor: f64,
    /// "Nonsense": at least this many times the error of the right size.
    nonsense: f64,
    /// "Intelligible": at most this many times the error of the right size.
    intelligible: f64,
}

impl Check for BlindSceneSize {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        self.video.check()?;
        let s = self.video.scene;
        if !self.sides.contains(&s) || !self.sides.iter().any(|&x| x < s) || !self.sides.iter().any(|&x| x > s) {
            return Err(out_of_range(
                "sides",
                "assumed sides below, at and above the true scene side",
            ));
        }
        if self.lambda_factor.is_nan() || self.lambda_factor <= 0.0 {
            return Err(out_of_range("lambda_factor", "a factor > 0"));
        }
        Ok(())
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let sim = self.video.simulation(self.seed).run()?;
        let sides: Vec<usize> = self.sides.iter().map(|&s| s as usize).collect();
        let lambda = self.lambda_factor * study::map_lambda(&sim, 1.0);
        let pts = study::scene_size_sweep(&sim, &sides, lambda)?;
        let s = self.video.scene as usize;
        let right = pts.iter().find(|p| p.side == s).expect("checked").inside;
        let small_ok = pts
            .iter()
            .filter(|p| p.side < s)
            .all(|p| p.inside >= self.nonsense * right);
        let large_ok = pts
            .iter()
            .filter(|p| p.side > s)
            .all(|p| p.inside <= self.intelligible * right && p.margin > 0.0);
        let rows: Vec<String> = pts
            .iter()
            .map(|p| {
                if p.side > s {
                    format!(
                        "{}: {:.3} (margin energy {:.1}% of the inside)",
                        p.side,
                        p.inside,
                        100.0 * p.margin
                    )
                } else {
                    format!("{}: {:.3}", p.side, p.inside)
                }
            })
            .collect();
        let summary = format!(
            "true occluder, lambda {lambda:.3} ({} times sigma^2/sigma_x^2), {}: relative error on the true scene's part by assumed side {} (true side {s}; nonsense means at least {}x and intelligible at most {}x the error at the true side)",
            self.lambda_factor,
            self.video.describe(),
            rows.join(", "),
            self.nonsense,
            self.intelligible
        );
        let verdict = if small_ok && large_ok {
            Verdict::Holds
        } else {
            Verdict::Refuted
        };
        Ok(Outcome::new(verdict, summary))
    }
}

/// Fig 4-24: reconstruction with the recovered occluder against the true one.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlindRecoveredVsTrue {
    video: Video,
    seeds: Vec<u64>,
    iterations: u64,
    zeros: Zeros,
    draws: Draws,
    exponents: [i64; 2],
    per_decade: u64,
    /// A reconstruction counts as close to the true-occluder one when its relative error
    /// (modulo shift and scale) is at most this.
    max_error: f64,
}

impl Check for BlindRecoveredVsTrue {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        self.video.check()?;
        in_range("iterations", self.iterations, 1, 100_000)?;
        in_range("per_decade", self.per_decade, 1, 20)?;
        if self.seeds.is_empty() || self.exponents[0] >= self.exponents[1] {
            return Err(out_of_range("seeds", "at least one seed and an ascending grid"));
        }
        Ok(())
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let grid = lambda_grid(self.exponents, self.per_decade);
        let mut rows = vec![];
        let mut worst: f64 = 0.0;
        for &seed in &self.seeds {
            let sim = self.video.simulation(seed).run()?;
            let c = study::recovered_vs_true(
                &sim,
                &readings(self.zeros, self.draws),
                self.iterations as usize,
                &grid,
                seed,
            )?;
            worst = worst.max(c.with_recovered.0);
            rows.push(format!(
                "seed {seed}: occluder correlation {:.3} ({:.1}% of cells right), video error {:.2e} with the true occluder (lambda {:.2e}) and {:.2e} with the recovered one (lambda {:.2e})",
                c.occluder_correlation,
                100.0 * c.occluder_fraction_right,
                c.with_true.0,
                c.with_true.1,
                c.with_recovered.0,
                c.with_recovered.1
            ));
        }
        let summary = format!(
            "{}, Algorithm 1 for {} iterations, the recovered occluder thresholded at its mean, each reconstruction at its best lambda (relative error modulo shift and scale): {}; the largest error with the recovered occluder is {worst:.3} (close means at most {})",
            self.video.describe(),
            self.iterations,
            rows.join("; "),
            self.max_error
        );
        let verdict = if worst <= self.max_error {
            Verdict::Supported
        } else {
            Verdict::Refuted
        };
        Ok(Outcome::new(verdict, summary))
    }
}

/// 4.5.15: alternating projections recover binary occluders from spectral magnitudes up to
/// about length 25 (1D) and 5 x 5 (2D), and fail beyond.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseRetrievalLimit {
    sizes_1d: Vec<u64>,
    sizes_2d: Vec<u64>,
    iterations: u64,
    restarts: u64,
    trials: u64,
    frames: u64,
    snr_db: f64,
    seed: u64,
    /// The thesis' limits.
    limit_1d: u64,
    limit_2d: u64,
    /// Success rate that counts as "works".
    works: f64,
    /// A measured limit agrees with the thesis' when within this factor of it.
    factor: f64,
}

impl Check for PhaseRetrievalLimit {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        in_range("iterations", self.iterations, 1, 100_000)?;
        in_range("restarts", self.restarts, 1, 10_000)?;
        in_range("trials", self.trials, 1, 10_000)?;
        in_range("frames", self.frames, 1, 100_000)?;
        if self
            .sizes_1d
            .iter()
            .chain(&self.sizes_2d)
            .any(|&m| !(2..=256).contains(&m))
            || self.sizes_1d.is_empty()
            || self.sizes_2d.is_empty()
        {
            return Err(out_of_range("sizes", "sizes of 2 to 256 in both dimensions"));
        }
        Ok(())
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let mut parts = vec![];
        let mut agree = true;
        let mut limits = vec![];
        for (dims, sizes, limit) in [(1, &self.sizes_1d, self.limit_1d), (2, &self.sizes_2d, self.limit_2d)] {
            for snr in [None, Some(self.snr_db)] {
                let s = PhaseSettings {
                    dims,
                    iterations: self.iterations as usize,
                    restarts: self.restarts as usize,
                    frames: self.frames as usize,
                    snr_db: snr,
                };
                let mut rates = vec![];
                for &m in sizes.iter() {
                    let (w, n) = success_rate(m as usize, &s, self.trials as usize, self.seed)?;
                    rates.push((m, w as f64 / n as f64));
                }
                // The measured limit: the largest size before the first one that fails.
                let measured = rates.iter().take_while(|r| r.1 >= self.works).last().map(|r| r.0);
                if snr.is_some() {
                    limits.push(measured.map_or("none".to_string(), |m| {
                        if dims == 2 {
                            format!("{m} x {m}")
                        } else {
                            m.to_string()
                        }
                    }));
                    agree &= measured.is_some_and(|m| {
                        (m as f64) <= limit as f64 * self.factor && (m as f64) >= limit as f64 / self.factor
                    });
                }
                parts.push(format!(
                    "{dims}D {}: success {} (works up to {})",
                    snr.map_or("exact magnitudes".to_string(), |d| format!(
                        "{d} dB, {} frames",
                        self.frames
                    )),
                    rates
                        .iter()
                        .map(|(m, r)| format!(
                            "{m}{}: {:.0}%",
                            if dims == 2 { format!("x{m}") } else { String::new() },
                            100.0 * r
                        ))
                        .collect::<Vec<_>>()
                        .join(", "),
                    measured.map_or("no size".to_string(), |m| if dims == 2 {
                        format!("{m} x {m}")
                    } else {
                        m.to_string()
                    })
                ));
            }
        }
        let summary = format!(
            "error-reduction alternating projections, {} iterations, {} random restarts (the kept one chosen by its magnitude misfit), {} occluders per size, success modulo shift and half-turn, 'works' at {:.0}%: {}; the thesis' limits are {} (1D) and {l} x {l} (2D)",
            self.iterations,
            self.restarts,
            self.trials,
            100.0 * self.works,
            parts.join("; "),
            self.limit_1d,
            l = self.limit_2d
        );
        if agree {
            return Ok(Outcome::new(Verdict::Holds, summary));
        }
        Ok(Outcome::new(Verdict::HoldsCorrected, summary).with_correction(format!(
            "with {} restarts and magnitudes from {} frames at {} dB the method works up to {} in 1D and {} in 2D, against the thesis' {} and {l} x {l}",
            self.restarts,
            self.frames,
            self.snr_db,
            limits[0],
            limits[1],
            self.limit_1d,
            l = self.limit_2d
        )))
    }
}

/// 4.5.16: with `k1 = 0.8`, `k2 = 0.997` a new occluder is chosen about every 75 frames.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OnlineReplacement {
    k1: f64,
    k2: f64,
    growth: Growth,
    /// The thesis' interval.
    interval: u64,
    /// "Approximately": within this many frames.
    slack: u64,
}

impl Check for OnlineReplacement {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        if !(self.k1 > 0.0 && self.k1 < 1.0 && self.k2 > 0.0 && self.k2 < 1.0) {
            return Err(out_of_range("k1", "k1 and k2 strictly between 0 and 1"));
        }
        Ok(())
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let limit = 100 * self.interval as usize;
        let age = replacement_age(self.k1, self.k2, self.growth, limit);
        // For a negative old score the threshold f_old k1 G(t) moves the other way.
        let (f0, f1) = (
            -self.k1 * growth(0.0, self.k2, self.growth),
            -self.k1 * growth(1.0, self.k2, self.growth),
        );
        let summary = format!(
            "equal positive scores, f(C_new) < f(C_old) k1 G(t) with k1 = {}, k2 = {} and G(t) = {}: the new candidate first wins at age {}; for an old score of -1 the bar moves from {f0:.4} to {f1:.4} in one frame, so a negative old score gets {} to beat as it ages (two of the six weights are rewards, so scores can be negative)",
            self.k1,
            self.k2,
            match self.growth {
                Growth::Printed => "e^(k2 t)",
                Growth::Reciprocal => "k2^(-t)",
            },
            age.map_or(format!("none within {limit} frames"), |a| format!("{a} frames")),
            if f1 < f0 { "harder" } else { "easier" }
        );
        let ok = age.is_some_and(|a| a.abs_diff(self.interval as usize) <= self.slack as usize);
        Ok(Outcome::new(
            if ok { Verdict::Holds } else { Verdict::Refuted },
            summary,
        ))
    }
}

/// 4.5.16: `f_unif` is "a penalty for occluder estimates that are all-on or all-off".
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OnlineUniformity {
    form: Uniformity,
    /// The open fractions near the ends at which the penalty is compared with `c = 1/2`.
    ends: [f64; 2],
}

impl Check for OnlineUniformity {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        if !(self.ends[0] > 0.0 && self.ends[0] < 0.5 && self.ends[1] > 0.5 && self.ends[1] < 1.0) {
            return Err(out_of_range("ends", "one fraction in (0, 1/2) and one in (1/2, 1)"));
        }
        Ok(())
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let (lo, mid, hi) = (
            uniformity(self.ends[0], self.form),
            uniformity(0.5, self.form),
            uniformity(self.ends[1], self.form),
        );
        let (pen_off, pen_on) = (lo > mid, hi > mid);
        let summary = format!(
            "f_unif at open fractions {}, 1/2, {}: {lo:.4}, {mid:.4}, {hi:.4}, so it {} all-off and {} all-on estimates relative to a half-open one",
            self.ends[0],
            self.ends[1],
            if pen_off { "penalises" } else { "rewards" },
            if pen_on { "penalises" } else { "rewards" }
        );
        if pen_off && pen_on {
            return Ok(Outcome::new(Verdict::Holds, summary));
        }
        let (e_lo, e_mid, e_hi) = (
            uniformity(self.ends[0], Uniformity::NegativeEntropy),
            uniformity(0.5, Uniformity::NegativeEntropy),
            uniformity(self.ends[1], Uniformity::NegativeEntropy),
        );
        Ok(Outcome::new(Verdict::Refuted, summary).with_correction(format!(
            "the negative binary entropy c ln c + (1 - c) ln(1 - c) is a penalty for both ends: {e_lo:.4}, {e_mid:.4}, {e_hi:.4} at the same fractions"
        )))
    }
}

/// 4.5.15: joint gradient descent over the occluder and the scene "quickly got stuck in a local
/// optimum, even with relatively favorable initialization".
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlindJointDescent {
    video: Video,
    seeds: Vec<u64>,
    starts: u64,
    iterations: u64,
    data: f64,
    sparsity: f64,
    variation: f64,
    eps: f64,
    /// The favourable start: the truth with this fraction of cells flipped.
    flip: f64,
    /// A descent reaches the occluder when its recovery correlation is at least this.
    reached: f64,
    /// "Stuck": random starts reach the occluder at most this often.
    stuck_rate: f64,
}

impl Check for BlindJointDescent {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        self.video.check()?;
        in_range("starts", self.starts, 1, 1000)?;
        in_range("iterations", self.iterations, 1, 1_000_000)?;
        if self.seeds.is_empty() || !(self.flip > 0.0 && self.flip < 0.5) || self.eps.is_nan() || self.eps <= 0.0 {
            return Err(out_of_range("flip", "at least one seed, flip in (0, 1/2) and eps > 0"));
        }
        Ok(())
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        use crate::nlos::blind::joint::{descend, start, JointSettings};
        use crate::nlos::blind::metrics::recovery;
        let s = JointSettings {
            data: self.data,
            sparsity: self.sparsity,
            variation: self.variation,
            eps: self.eps,
            iterations: self.iterations as usize,
        };
        let (mut random_hits, mut good_hits, mut runs) = (0, 0, 0);
        let (mut random_corr, mut good_corr, mut drop) = (0.0, 0.0, f64::INFINITY);
        for &seed in &self.seeds {
            let sim = self.video.simulation(seed).run()?;
            let ys: Vec<_> = sim.video.iter().map(|f| f[0].clone()).collect();
            for k in 0..self.starts {
                runs += 1;
                for (flip, hits, corr) in [
                    (None, &mut random_hits, &mut random_corr),
                    (Some(self.flip), &mut good_hits, &mut good_corr),
                ] {
                    let a0 = start(&sim.occluder, flip, seed.wrapping_mul(1000) + k);
                    let r = descend(&ys, &a0, self.video.scene as usize, &s)?;
                    drop = drop.min(r.penalty.0 / r.penalty.1.max(f64::MIN_POSITIVE));
                    let c = recovery(&r.occluder, &sim.occluder)?.correlation;
                    *corr += c;
                    if c >= self.reached {
                        *hits += 1;
                    }
                }
            }
        }
        let n = runs as f64;
        let (rr, gr) = (random_hits as f64 / n, good_hits as f64 / n);
        let summary = format!(
            "{}, {} videos x {} starts, projected gradient descent for {} steps on l1 ||Y - A * X||^2 + l2 ||X_D||_1 + l3 TV(X) (l = {}, {}, {}; |x| smoothed by {}): from uniform random occluders {:.0}% of the descents reach the occluder (recovery correlation >= {}; mean {:.3}), from the truth with {:.0}% of its cells flipped {:.0}% (mean {:.3}); every descent lowered its penalty at least {:.1}-fold",
            self.video.describe(),
            self.seeds.len(),
            self.starts,
            self.iterations,
            self.data,
            self.sparsity,
            self.variation,
            self.eps,
            100.0 * rr,
            self.reached,
            random_corr / n,
            100.0 * self.flip,
            100.0 * gr,
            good_corr / n,
            drop
        );
        if rr > self.stuck_rate {
            return Ok(Outcome::new(Verdict::Refuted, summary));
        }
        if gr >= 1.0 - self.stuck_rate {
            return Ok(Outcome::new(Verdict::HoldsCorrected, summary).with_correction(format!(
                "random starts get stuck, but a start with {:.0}% of the cells flipped reaches the occluder in {:.0}% of the descents",
                100.0 * self.flip,
                100.0 * gr
            )));
        }
        Ok(Outcome::new(Verdict::Supported, summary))
    }
}
