//! End-to-end runs (thesis 3.7.5): sample scenes, observe them through the planned operator
//! with noise, reconstruct by LMMSE, and report the error, PSNR and MI.

use super::plan::{plan, Plan};
use super::prior::{noise, ScenePrior};
use super::reconstruct::Reconstructor;
use super::scene::{SceneError, SceneFile};
use serde::Serialize;

/// The result of a run.
#[derive(Debug, Clone, Serialize)]
pub struct RunReport {
    /// Representation of the operator.
    pub operator: String,
    /// Why.
    pub representation: String,
    /// Reconstruction route.
    pub route: String,
    /// Scene pixels (per plane; per side in 2D), observation pixels.
    pub pixels: (usize, usize),
    /// Samples averaged.
    pub samples: usize,
    /// Mean squared error per scene pixel, averaged over samples, with a 95% half-width.
    pub mse_per_pixel: (f64, f64),
    /// Expected (posterior) MSE per pixel, when the route gives it.
    pub expected_mse_per_pixel: Option<f64>,
    /// The prior variance per pixel (LMMSE never does worse on average).
    pub prior_variance_per_pixel: f64,
    /// PSNR in dB of the first sample: `10 log10(range^2 / MSE)`, range = max - min of the scene;
    /// `None` when undefined (a one-valued scene sample, or an exact reconstruction).
    pub psnr_db: Option<f64>,
    /// Thesis-convention MI of the operator (bits), when computable.
    pub mi_bits: Option<f64>,
    /// Noise variance per observation pixel.
    pub sigma2: f64,
    /// On the conjugate-gradient route: the worst of the samples' solves (most iterations,
    /// largest true relative residual, converged only if every solve did).
    pub cg: Option<crate::sim::reconstruct::CgStatus>,
    /// The solver's route, reason and cost.
    pub solver: crate::sim::reconstruct::SolverPlan,
}

/// The first sample's vectors, for pictures.
#[derive(Debug, Clone)]
pub struct Traces {
    /// Scene.
    pub scene: Vec<f64>,
    /// Observation (noisy).
    pub observation: Vec<f64>,
    /// Reconstruction.
    pub reconstruction: Vec<f64>,
    /// Scene planes (the scene and reconstruction hold them one after the other).
    pub planes: usize,
}

impl Traces {
    /// The array shape of a trace of `len` values: `[side, side]` for a 2D run whose trace is a
    /// square, `[len]` otherwise (a 2D observation with a border is saved flat).
    pub fn shape(len: usize, two_d: bool) -> Vec<usize> {
        let side = (len as f64).sqrt().round() as usize;
        if two_d && side * side == len {
            vec![side, side]
        } else {
            vec![len]
        }
    }
}

/// Everything a run produces.
pub struct Outcome {
    /// The plan (effects, rules, recipe, solver, discretisation).
    pub plan: Plan,
    /// The operator built from it.
    pub operator: super::operator::Operator,
    /// Numbers.
    pub report: RunReport,
    /// First sample.
    pub traces: Traces,
}

/// The largest scene image read, in bytes.
pub const MAX_IMAGE_FILE_BYTES: u64 = 256 << 20;

/// The largest checkpoint read, in bytes (one float per sample: far below this).
pub const MAX_CHECKPOINT_BYTES: u64 = 64 << 20;

/// Load an image or a NumPy array as the scene: luminance (16-bit TIFF and PNG keep their
/// precision), the middle row in 1D (a 1D array as it is), resized by nearest pixel to `n` (per
/// side), rescaled to the prior's mean and variance.
/// The most pixels an image scene may have (8192 x 8192), checked from the header before the
/// image is decoded: a small compressed file can decode to gigabytes.
pub const MAX_IMAGE_PIXELS: u64 = 1 << 26;

/// Why an image scene cannot be used: each names the problem in words (not the decoder's
/// internal error) and what would be accepted.
#[derive(Debug, thiserror::Error)]
pub enum ImageProblem {
    /// The file cannot be read.
    #[error("cannot read it: {0}")]
    Unreadable(#[source] std::io::Error),
    /// Neither an image format umbra decodes nor a NumPy array.
    #[error("not an image umbra reads (PNG, JPEG, 8/16-bit TIFF, PGM or a .npy array)")]
    UnknownFormat,
    /// A NumPy array that cannot be parsed.
    #[error("{0}")]
    Npy(#[source] crate::mask::MaskError),
    /// A NumPy array with a NaN or infinity.
    #[error("has a non-finite value at (row {row}, column {col}); a scene needs finite intensities")]
    NonFinite {
        /// Row of the first such value.
        row: usize,
        /// Column of the first such value.
        col: usize,
    },
    /// A header that does not decode.
    #[error("its {0} header is corrupt or truncated")]
    CorruptHeader(String),
    /// More pixels than [`MAX_IMAGE_PIXELS`], from the header.
    #[error("{width} x {height} pixels (from its header) is more than the {MAX_IMAGE_PIXELS} pixels an image scene may have; downscale it first")]
    TooLarge {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
    },
    /// A feature of the format the decoder does not read.
    #[error("this {0} file uses a feature umbra's decoder does not read (a compression or colour type); convert it to 8- or 16-bit PNG")]
    Unsupported(String),
    /// Decoding would need more memory than allowed.
    #[error("decoding this {0} file would need more memory than allowed")]
    Memory(String),
    /// Pixel data that does not decode.
    #[error("this {0} file is corrupt or truncated")]
    Corrupt(String),
    /// No pixels.
    #[error("is empty")]
    Empty,
    /// One value wherever it is sampled.
    #[error("is constant where it is sampled: a constant scene carries nothing to reconstruct")]
    Constant,
}

/// Decode an image file's bytes to grey levels, refusing from its header an image of more than
/// [`MAX_IMAGE_PIXELS`].
fn decode_image(bytes: &[u8]) -> Result<image::ImageBuffer<image::Luma<f32>, Vec<f32>>, ImageProblem> {
    let reader = || {
        image::io::Reader::new(std::io::Cursor::new(bytes))
            .with_guessed_format()
            .map_err(ImageProblem::Unreadable)
    };
    let r = reader()?;
    let Some(format) = r.format() else {
        return Err(ImageProblem::UnknownFormat);
    };
    let name = format!("{format:?}");
    let (width, height) = r
        .into_dimensions()
        .map_err(|_| ImageProblem::CorruptHeader(name.clone()))?;
    if u64::from(width) * u64::from(height) > MAX_IMAGE_PIXELS {
        return Err(ImageProblem::TooLarge { width, height });
    }
    let mut r = reader()?;
    let mut limits = image::io::Limits::default();
    limits.max_alloc = Some(16 * MAX_IMAGE_PIXELS);
    r.limits(limits);
    match r.decode() {
        Ok(img) => Ok(img.to_luma32f()),
        Err(image::ImageError::Unsupported(_)) => Err(ImageProblem::Unsupported(name)),
        Err(image::ImageError::Limits(_)) => Err(ImageProblem::Memory(name)),
        Err(_) => Err(ImageProblem::Corrupt(name)),
    }
}

fn image_scene(path: &std::path::Path, n: usize, two_d: bool, prior: &ScenePrior) -> Result<Vec<f64>, SceneError> {
    let bad = |problem: ImageProblem| SceneError::Image {
        path: path.to_path_buf(),
        problem,
    };
    let bytes = crate::io::read_limited(path, MAX_IMAGE_FILE_BYTES).map_err(|e| bad(ImageProblem::Unreadable(e)))?;
    // A NumPy array (1D or 2D, any numeric dtype) by its magic bytes, otherwise an image.
    let (w, h, values): (usize, usize, Vec<f64>) = if bytes.starts_with(b"\x93NUMPY") {
        let a = crate::mask::npy::parse_npy_raw(&bytes).map_err(|e| bad(ImageProblem::Npy(e)))?;
        if let Some(i) = a.values.iter().position(|v| !v.is_finite()) {
            let (row, col) = a.position(i);
            return Err(bad(ImageProblem::NonFinite { row, col }));
        }
        (a.cols, a.rows, a.values)
    } else {
        let img = decode_image(&bytes).map_err(bad)?;
        let (w, h) = (img.width() as usize, img.height() as usize);
        (w, h, img.pixels().map(|p| p.0[0] as f64).collect())
    };
    if w == 0 || h == 0 {
        return Err(bad(ImageProblem::Empty));
    }
    let at = |r: usize, c: usize| values[(r * h / n) * w + c * w / n];
    let raw: Vec<f64> = if two_d {
        (0..n * n).map(|q| at(q / n, q % n)).collect()
    } else if h == 1 {
        (0..n).map(|c| at(0, c)).collect()
    } else {
        (0..n).map(|c| at(n / 2, c)).collect()
    };
    let m = raw.iter().sum::<f64>() / raw.len() as f64;
    let sd = (raw.iter().map(|v| (v - m).powi(2)).sum::<f64>() / raw.len() as f64).sqrt();
    if sd == 0.0 {
        return Err(bad(ImageProblem::Constant));
    }
    Ok(raw
        .iter()
        .map(|v| prior.mean + (v - m) / sd * prior.variance.sqrt())
        .collect())
}

/// Progress of a run over many samples, saved atomically so that a killed run resumes where it
/// stopped: the per-sample errors so far, and a fingerprint of the scene they belong to.
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
pub struct Checkpoint {
    /// Fingerprint of the scene-file text, the files it names, and umbra's version.
    pub fingerprint: String,
    /// MSE of each finished sample, in order.
    pub errors: Vec<f64>,
}

/// Where and how to checkpoint a run.
pub struct Checkpointing<'a> {
    /// The checkpoint file (read if present, rewritten atomically).
    pub path: &'a std::path::Path,
    /// Fingerprint of the scene (see [`crate::io::fingerprint`]).
    pub fingerprint: String,
}

fn load_checkpoint(c: &Checkpointing) -> Result<Vec<f64>, SceneError> {
    match std::fs::symlink_metadata(c.path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(vec![]),
        Err(e) => return Err(SceneError::checkpoint(c.path, e.to_string())),
        Ok(_) => {}
    }
    // An existing file that is not a checkpoint (garbage, truncated, binary) is refused, never
    // silently overwritten.
    let text = crate::io::read_text_limited(c.path, MAX_CHECKPOINT_BYTES)
        .map_err(|e| SceneError::checkpoint(c.path, format!("{e}; delete it to start afresh")))?;
    let cp: Checkpoint = serde_json::from_str(&text).map_err(|e| {
        SceneError::checkpoint(
            c.path,
            format!("not a simulate checkpoint ({e}); delete it to start afresh"),
        )
    })?;
    if cp.fingerprint != c.fingerprint {
        return Err(SceneError::checkpoint(
            c.path,
            format!(
                "belongs to a different scene (the scene file or a file it names changed, or another umbra version wrote it; fingerprint {} against {}); delete it or use another path",
                cp.fingerprint, c.fingerprint
            ),
        ));
    }
    Ok(cp.errors)
}

fn save_checkpoint(c: &Checkpointing, errors: &[f64]) -> Result<(), SceneError> {
    let cp = Checkpoint {
        fingerprint: c.fingerprint.clone(),
        errors: errors.to_vec(),
    };
    let text = serde_json::to_string(&cp)?;
    crate::io::atomic_write(c.path, text.as_bytes()).map_err(|e| SceneError::file("write", c.path, e))
}

/// Run a scene file end to end.
pub fn run(s: &SceneFile) -> Result<Outcome, SceneError> {
    run_checkpointed(s, None)
}

/// Run a scene file end to end, saving progress to a checkpoint (every 5 s and at the end) and
/// resuming from it. Sample `k` uses streams `2k + 1` and `2k + 2` of the seed, so a resumed
/// run gives the same numbers as an uninterrupted one; sample 0 is always recomputed (for the
/// pictures) and must reproduce its saved error bit for bit.
pub fn run_checkpointed(s: &SceneFile, cp: Option<&Checkpointing>) -> Result<Outcome, SceneError> {
    run_observed(s, cp, &|_| {})
}

/// Where a run is: the sample being computed (of `samples`) and, on the conjugate-gradient
/// route, the iteration of its solve and the relative residual the stopping rule reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunProgress {
    /// The sample being computed (0-based).
    pub sample: usize,
    /// Samples in the run.
    pub samples: usize,
    /// The conjugate-gradient iteration and residual, when on that route.
    pub iteration: Option<(usize, f64)>,
}

/// [`run_checkpointed`], reporting where it is to `progress` (at each sample, and at each
/// conjugate-gradient iteration).
pub fn run_observed(
    s: &SceneFile,
    cp: Option<&Checkpointing>,
    progress: &dyn Fn(RunProgress),
) -> Result<Outcome, SceneError> {
    let pl = plan(s)?;
    let op = pl.build()?;
    // The mask may let light through and the geometry still carry none of it to the sensor
    // (a pinhole whose rays all leave the field at an extreme depth): the product with a
    // uniform scene is then exactly zero, and the observation pure noise.
    let lit = op.apply(&vec![1.0; op.cols()]);
    if lit.iter().all(|&v| v == 0.0) {
        return Err(SceneError::Infeasible(format!(
            "no light reaches the observation: at geometry.depth = {} and geometry.distance = {} the open cells of this occluder are seen by no sensor pixel; choose a depth nearer 0.5, a larger n or more open cells",
            crate::display::num(s.geometry.depth),
            crate::display::num(s.geometry.distance)
        )));
    }
    let two_d = s.geometry.dimension == 2;
    let disc = &pl.discretisation;
    let (n_scene, planes) = (disc.grids.n_scene, pl.planes);
    let prior = disc.scene_prior()?;
    let sigma2 = disc.sigma2;
    let rec = Reconstructor::new(&op, &prior, sigma2, disc.side())?;
    // The plan named its solver before the operator existed; the reconstructor decides again
    // from the built operator, and the two must agree (the plan printed is the plan run).
    if rec.route() != pl.solver.route {
        return Err(SceneError::Internal(format!(
            "the plan chose {} but the built operator takes {}",
            pl.solver.route,
            rec.route()
        )));
    }
    let done = match cp {
        Some(c) => load_checkpoint(c)?,
        None => vec![],
    };
    let image = match &s.scene.image {
        Some(p) => Some(image_scene(p, n_scene, two_d, &prior)?),
        None => None,
    };
    if done.len() > s.run.samples {
        return Err(SceneError::checkpoint(
            cp.map_or(std::path::Path::new(""), |c| c.path),
            format!(
                "it holds {} samples but the scene asks for run.samples = {}: it is not this run's; delete it",
                done.len(),
                s.run.samples
            ),
        ));
    }
    let mut errs: Vec<f64> = done.clone();
    let mut first: Option<Traces> = None;
    let mut last_save = std::time::Instant::now();
    let mut cg: Option<crate::sim::reconstruct::CgStatus> = None;
    for k in 0..s.run.samples {
        // Saved samples are re-derived and compared bit for bit at the first, the last and
        // every eighth (a checkpoint edited there is refused); the others are taken as saved.
        if k > 0 && k < done.len() && k + 1 != done.len() && k % 8 != 0 {
            continue;
        }
        // An image is one fixed scene: every sample observes it with its own noise draw.
        let x = match (&s.scene.image, &image) {
            (Some(_), Some(img)) => img.clone(),
            _ => prior.sample(n_scene, planes, two_d, s.run.seed, 2 * k as u64 + 1),
        };
        let ax = op.apply(&x);
        let z = noise(ax.len(), sigma2, s.run.seed, 2 * k as u64 + 2);
        let y: Vec<f64> = ax.iter().zip(&z).map(|(a, b)| a + b).collect();
        let at = |iteration| {
            progress(RunProgress {
                sample: k,
                samples: s.run.samples,
                iteration,
            })
        };
        at(None);
        let solved = rec.solve_observed(&y, prior.mean, &|i, r| at(Some((i, r))));
        if let Some(st) = solved.cg {
            cg = Some(match cg {
                None => st,
                Some(w) => crate::sim::reconstruct::CgStatus {
                    iterations: w.iterations.max(st.iterations),
                    relative_residual: w.relative_residual.max(st.relative_residual),
                    tolerance: st.tolerance,
                    converged: w.converged && st.converged,
                },
            });
        }
        let xh = solved.x_hat;
        let mse = xh.iter().zip(&x).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / x.len() as f64;
        if !mse.is_finite() {
            return Err(SceneError::Infeasible(
                "the reconstruction is not finite: the system is too ill-conditioned for this route".into(),
            ));
        }
        if k < done.len() {
            if mse.to_bits() != done[k].to_bits() {
                return Err(SceneError::checkpoint(
                    cp.map_or(std::path::Path::new(""), |c| c.path),
                    format!(
                        "its sample {k} does not reproduce ({} saved, {mse} now): the scene, a file it names or umbra's build changed since it was written; delete it",
                        done[k]
                    ),
                ));
            }
        } else {
            errs.push(mse);
        }
        if let Some(c) = cp {
            if last_save.elapsed().as_secs_f64() >= 5.0 {
                save_checkpoint(c, &errs)?;
                last_save = std::time::Instant::now();
            }
        }
        if first.is_none() {
            first = Some(Traces {
                scene: x,
                observation: y,
                reconstruction: xh,
                planes,
            });
        }
    }
    if let Some(c) = cp {
        save_checkpoint(c, &errs)?;
    }
    let traces = first.expect("at least one sample");
    let m = errs.iter().sum::<f64>() / errs.len() as f64;
    let hw = if errs.len() > 1 {
        1.96 * (errs.iter().map(|e| (e - m).powi(2)).sum::<f64>() / (errs.len() - 1) as f64 / errs.len() as f64).sqrt()
    } else {
        f64::NAN
    };
    let range = traces.scene.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - traces.scene.iter().cloned().fold(f64::INFINITY, f64::min);
    let mse0 = traces
        .reconstruction
        .iter()
        .zip(&traces.scene)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        / traces.scene.len() as f64;
    let figs = rec.figures();
    let report = RunReport {
        operator: op.kind().into(),
        representation: pl.operator.representation.clone(),
        route: rec.route().into(),
        pixels: (n_scene, disc.grids.n_obs),
        samples: errs.len(),
        mse_per_pixel: (m, hw),
        expected_mse_per_pixel: figs.expected_sse.map(|e| e / op.cols() as f64),
        prior_variance_per_pixel: if two_d {
            prior.spectrum_2d(n_scene).iter().sum::<f64>() / (n_scene * n_scene) as f64
        } else {
            prior.spectrum(n_scene).iter().sum::<f64>() / n_scene as f64
        },
        psnr_db: (range > 0.0 && mse0 > 0.0).then(|| 10.0 * (range * range / mse0).log10()),
        mi_bits: figs.mi_bits,
        sigma2,
        cg,
        solver: rec.solver_plan(),
    };
    drop(rec);
    Ok(Outcome {
        plan: pl,
        operator: op,
        report,
        traces,
    })
}
