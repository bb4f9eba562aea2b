//! Measured properties of blind deconvolution on simulated videos (thesis 4.5.5-4.5.7): recovery
//! against iterations, the regulariser's best value, the assumed scene size, and reconstruction
//! with the recovered occluder against the true one. The claims catalogue and the figures call
//! these; every number they report is computed here.

use super::estimate::{colour_frames, estimate, occluder_window, threshold_at_mean, Readings};
use super::metrics::recovery;
use super::model::{mean_subtracted, Image, Simulated, Simulation};
use super::reconstruct::{video_error, Inversion};
use super::BlindError;
use serde::Serialize;

/// Recovery after `k` iterations.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CurvePoint {
    /// Iterations.
    pub k: usize,
    /// Best-placement normalised correlation with the truth ([`recovery`]).
    pub correlation: f64,
    /// Fraction of cells right after thresholding at the mean.
    pub fraction_right: f64,
}

/// Algorithm 1 on a simulated video, recovery measured at each checkpoint (ascending, the last
/// one the iteration count).
pub fn iteration_curve(
    sim: &Simulated,
    readings: &Readings,
    checkpoints: &[usize],
    seed: u64,
) -> Result<Vec<CurvePoint>, BlindError> {
    let frames = colour_frames(&sim.video, readings.frames)?;
    let last = *checkpoints.last().unwrap_or(&1);
    let mut out = vec![];
    let mut err = None;
    estimate(&frames, last, readings, seed, |k, a| {
        if checkpoints.contains(&k) && err.is_none() {
            match recovery(a, &sim.occluder) {
                Ok(r) => out.push(CurvePoint {
                    k,
                    correlation: r.correlation,
                    fraction_right: r.fraction_right,
                }),
                Err(e) => err = Some(e),
            }
        }
    })?;
    match err {
        Some(e) => Err(e),
        None => Ok(out),
    }
}

/// The mean-subtracted scene and observation of channel 0.
fn channel0(sim: &Simulated) -> (Vec<Image>, Vec<Image>) {
    let x: Vec<Image> = sim.scene.iter().map(|f| f[0].clone()).collect();
    let y: Vec<Image> = sim.video.iter().map(|f| f[0].clone()).collect();
    (mean_subtracted(&x), mean_subtracted(&y))
}

/// `sum ||a - b||^2 / sum ||b||^2` over frames.
fn relative_error(a: &[Image], b: &[Image]) -> f64 {
    let (mut e, mut n) = (0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        for (u, v) in x.data.iter().zip(&y.data) {
            e += (u - v) * (u - v);
            n += v * v;
        }
    }
    e / n
}

/// The regulariser sweep of (4.3) with the true occluder times `scale`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LambdaSweep {
    /// `(lambda, relative error)` on the grid.
    pub errors: Vec<(f64, f64)>,
    /// The grid's best `lambda` and its error.
    pub best: (f64, f64),
    /// The posterior-mean value `scale^2 sigma^2 / sigma_x^2` (noise variance over the
    /// mean-subtracted scene's pixel variance, times the occluder's scale squared).
    pub map_lambda: f64,
}

/// Reconstruct the mean-subtracted video (channel 0) of `sim` with `scale` times the true
/// occluder at every `lambda`, the assumed scene the true one.
pub fn lambda_sweep(sim: &Simulated, scale: f64, lambdas: &[f64]) -> Result<LambdaSweep, BlindError> {
    let (x, y) = channel0(sim);
    let occ = Image {
        data: sim.occluder.data.iter().map(|v| v * scale).collect(),
        ..sim.occluder.clone()
    };
    let inv = Inversion::new(&occ, x[0].rows, y[0].rows, y[0].cols)?;
    let mut errors = vec![];
    for &l in lambdas {
        let r = inv.solve(&y, l)?;
        errors.push((l, relative_error(&r.frames, &x)));
    }
    let best = errors
        .iter()
        .copied()
        .fold((f64::NAN, f64::INFINITY), |b, e| if e.1 < b.1 { e } else { b });
    Ok(LambdaSweep {
        errors,
        best,
        map_lambda: map_lambda(sim, scale),
    })
}

/// The posterior-mean regulariser `scale^2 sigma^2 / sigma_x^2` of a simulation: its noise
/// variance over the mean square of its mean-subtracted scene pixels (channel 0), times the
/// occluder's scale squared.
pub fn map_lambda(sim: &Simulated, scale: f64) -> f64 {
    let (x, _) = channel0(sim);
    let var_x = x.iter().flat_map(|f| f.data.iter()).map(|v| v * v).sum::<f64>() / (x.len() * x[0].data.len()) as f64;
    scale * scale * sim.sigma * sim.sigma / var_x
}

/// One assumed scene side of the scene-size sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SizePoint {
    /// The assumed side `s'`.
    pub side: usize,
    /// Relative error on the part of the true scene the assumed one covers (the centred
    /// `min(s, s')` square).
    pub inside: f64,
    /// The reconstruction's energy outside the true scene, relative to its energy inside (0 when
    /// `s' <= s`).
    pub margin: f64,
}

/// Reconstruct with the true occluder, assuming scene sides `sides` (each differing from the
/// true side by an even number, so that the true scene sits centred), at `lambda`.
pub fn scene_size_sweep(sim: &Simulated, sides: &[usize], lambda: f64) -> Result<Vec<SizePoint>, BlindError> {
    let (x, y) = channel0(sim);
    let s = x[0].rows;
    let mut out = vec![];
    for &side in sides {
        if side.abs_diff(s) % 2 != 0 {
            return Err(super::bad(
                "sides",
                side,
                format!("assumed sides differing from the true {s} by an even number"),
            ));
        }
        let inv = Inversion::new(&sim.occluder, side, y[0].rows, y[0].cols)?;
        let r = inv.solve(&y, lambda)?;
        let common = side.min(s);
        let (ro, to) = ((side - common) / 2, (s - common) / 2);
        let (mut e, mut n, mut inner, mut outer) = (0.0, 0.0, 0.0, 0.0);
        for (rf, tf) in r.frames.iter().zip(&x) {
            for i in 0..side {
                for j in 0..side {
                    let v = rf.at(i, j);
                    let inside = (ro..ro + common).contains(&i) && (ro..ro + common).contains(&j);
                    if inside {
                        let t = tf.at(i - ro + to, j - ro + to);
                        e += (v - t) * (v - t);
                        n += t * t;
                        inner += v * v;
                    } else {
                        outer += v * v;
                    }
                }
            }
        }
        out.push(SizePoint {
            side,
            inside: e / n,
            margin: if inner > 0.0 { outer / inner } else { 0.0 },
        });
    }
    Ok(out)
}

/// Reconstruction with the recovered occluder against the true one (Fig 4-24).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Comparison {
    /// Recovery of the occluder by Algorithm 1.
    pub occluder_correlation: f64,
    /// Fraction of occluder cells right after thresholding.
    pub occluder_fraction_right: f64,
    /// Relative error of the video with the true occluder (modulo shift and scale) and its
    /// `lambda`.
    pub with_true: (f64, f64),
    /// The same with the recovered, thresholded occluder.
    pub with_recovered: (f64, f64),
}

/// Estimate the occluder with Algorithm 1 (`iterations`, `readings`), take the window of the
/// true occluder's size with the largest sum, threshold it at its mean, and reconstruct the
/// mean-subtracted video with it and with the true occluder, each at its best `lambda` on the
/// grid; errors modulo a shift of up to half the occluder and a positive scale, on at most
/// [`COMPARED_FRAMES`] frames evenly spaced through the video.
pub fn recovered_vs_true(
    sim: &Simulated,
    readings: &Readings,
    iterations: usize,
    lambdas: &[f64],
    seed: u64,
) -> Result<Comparison, BlindError> {
    let frames = colour_frames(&sim.video, readings.frames)?;
    let est = estimate(&frames, iterations, readings, seed, |_, _| {})?;
    let rec = recovery(&est.estimate, &sim.occluder)?;
    let (_, _, win) = occluder_window(&est.estimate, sim.occluder.rows, sim.occluder.cols)?;
    let binary = threshold_at_mean(&win);
    let (x, y) = channel0(sim);
    let step = x.len().div_ceil(COMPARED_FRAMES);
    let (x, y): (Vec<Image>, Vec<Image>) = x.into_iter().zip(y).step_by(step).unzip();
    let shift = sim.occluder.rows / 2;
    let best_for = |occ: &Image| -> Result<(f64, f64), BlindError> {
        let inv = Inversion::new(occ, x[0].rows, y[0].rows, y[0].cols)?;
        let mut best = (f64::INFINITY, f64::NAN);
        for &l in lambdas {
            let r = inv.solve(&y, l)?;
            let (e, _) = video_error(&r.frames, &x, shift)?;
            if e < best.0 {
                best = (e, l);
            }
        }
        Ok(best)
    };
    Ok(Comparison {
        occluder_correlation: rec.correlation,
        occluder_fraction_right: rec.fraction_right,
        with_true: best_for(&sim.occluder)?,
        with_recovered: best_for(&binary)?,
    })
}

/// The most frames [`recovered_vs_true`] compares (the shift search costs
/// `(occluder + 1)^2 s^2` per frame).
pub const COMPARED_FRAMES: usize = 24;

/// What one departure from the model does (thesis 4.5.8-4.5.11, Fig 4-23).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Deviation {
    /// Algorithm 1's recovery of the occluder (printed readings, `iterations`).
    pub recovery: f64,
    /// Relative error of the mean-subtracted video reconstructed with the true occluder under the
    /// convolution model, at `lambda = sigma^2 / sigma_x^2`.
    pub reconstruction: f64,
}

/// Simulate `base` with `effects`, estimate the occluder (difference frames, `iterations`) and
/// reconstruct with the true occluder assuming the convolution model.
pub fn deviation(
    base: &Simulation,
    effects: super::model::Effects,
    iterations: usize,
    seed: u64,
) -> Result<Deviation, BlindError> {
    let sim = Simulation {
        effects,
        ..base.clone()
    }
    .run()?;
    let curve = iteration_curve(&sim, &Readings::default(), &[iterations], seed)?;
    let (x, y) = channel0(&sim);
    let lambda = map_lambda(&sim, 1.0).max(1e-12);
    let inv = Inversion::new(&sim.occluder, x[0].rows, y[0].rows, y[0].cols)?;
    let r = inv.solve(&y, lambda)?;
    Ok(Deviation {
        recovery: curve[0].correlation,
        reconstruction: relative_error(&r.frames, &x),
    })
}
