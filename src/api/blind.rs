//! Blind occluder estimation for the front ends (thesis 4.5): simulate a video from a scene
//! file, estimate the occluder from a video (Algorithm 1), and reconstruct the hidden scene with
//! a given occluder (4.3).

use super::ApiError;
use crate::nlos::blind::estimate::{self, Readings};
use crate::nlos::blind::model::Simulation;
use crate::nlos::blind::reconstruct::Inversion;
use crate::nlos::blind::{BlindError, Image};
use crate::nlos::video::Video;
use serde::Serialize;

impl From<BlindError> for ApiError {
    fn from(e: BlindError) -> ApiError {
        let key = match &e {
            BlindError::Parameter { name, .. } => Some(name.to_string()),
            BlindError::Video(_) => Some("video".to_string()),
        };
        ApiError {
            key,
            ..ApiError::new(e.to_string())
        }
    }
}

/// Read a blind-deconvolution scene file (TOML, the fields of [`Simulation`]), refusing unknown
/// keys.
pub fn load_scene(path: &std::path::Path) -> Result<Simulation, ApiError> {
    let text = crate::io::read_text_limited(path, 1 << 20).map_err(|e| ApiError {
        kind: super::ErrorKind::Io,
        ..ApiError::new(format!("cannot read {}: {e}", path.display()))
    })?;
    let s: Simulation = toml::from_str(&text).map_err(|e| {
        ApiError::new(format!(
            "{}: {}",
            path.display(),
            crate::display::clip_lines(&e.to_string())
        ))
    })?;
    s.validate()?;
    Ok(s)
}

/// A simulated video with its truth.
#[derive(Debug, Clone, Serialize)]
pub struct BlindVideo {
    /// The video's shape: frames, rows, columns and, for colour, 3.
    pub shape: Vec<usize>,
    /// The noise standard deviation used.
    pub sigma: f64,
    /// Open cells of the true occluder.
    pub open_cells: usize,
    /// The video (`T H W C`).
    #[serde(skip)]
    pub video: Video,
    /// The true occluder.
    #[serde(skip)]
    pub occluder: Image,
    /// The hidden scene as a video (`T s s C`).
    #[serde(skip)]
    pub scene: Video,
}

fn to_video(frames: &[Vec<Image>]) -> Result<Video, ApiError> {
    let (t, c) = (frames.len(), frames[0].len());
    let (h, w) = (frames[0][0].rows, frames[0][0].cols);
    let mut values = Vec::with_capacity(t * h * w * c);
    for f in frames {
        for p in 0..h * w {
            for ch in f {
                values.push(ch.data[p]);
            }
        }
    }
    Ok(Video::new(t, h, w, c, values)?)
}

/// The frames of a video as `[t][channel]` images.
pub fn frames_of(v: &Video) -> Vec<Vec<Image>> {
    let per = v.rows * v.cols * v.channels;
    (0..v.frames)
        .map(|t| {
            (0..v.channels)
                .map(|c| Image {
                    rows: v.rows,
                    cols: v.cols,
                    data: v.values[t * per..(t + 1) * per]
                        .iter()
                        .skip(c)
                        .step_by(v.channels)
                        .copied()
                        .collect(),
                })
                .collect()
        })
        .collect()
}

/// Simulate a scene file's video ([`Simulation::run`]).
pub fn simulate(s: &Simulation) -> Result<BlindVideo, ApiError> {
    let sim = s.run()?;
    let video = to_video(&sim.video)?;
    let mut shape = vec![video.frames, video.rows, video.cols];
    if video.channels == 3 {
        shape.push(3);
    }
    Ok(BlindVideo {
        shape,
        sigma: sim.sigma,
        open_cells: sim.occluder.data.iter().filter(|&&v| v == 1.0).count(),
        scene: to_video(&sim.scene)?,
        occluder: sim.occluder,
        video,
    })
}

/// Settings of an occluder estimate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EstimateOptions {
    /// Iterations `K` of Algorithm 1.
    pub iterations: usize,
    /// Fixes the draws.
    pub seed: u64,
    /// The readings of the pseudocode.
    pub readings: Readings,
    /// The occluder's size, to cut the estimate's window of largest sum.
    pub occluder: Option<(usize, usize)>,
}

/// An occluder estimate.
#[derive(Debug, Clone, Serialize)]
pub struct BlindEstimate {
    /// The frame-sized estimate's shape.
    pub shape: [usize; 2],
    /// The settings used.
    pub options: EstimateOptions,
    /// Colour-frames available to draw from.
    pub available: usize,
    /// The occluder-sized window's corner, when a size was given.
    pub window: Option<[usize; 2]>,
    /// Open cells after thresholding the window at its mean.
    pub open_cells: Option<usize>,
    /// The frame-sized estimate `A_K`.
    #[serde(skip)]
    pub estimate: Image,
    /// The window, thresholded at its mean (0/1).
    #[serde(skip)]
    pub occluder: Option<Image>,
}

/// Algorithm 1 on a video (thesis 4.5.5), `progress(k, K)` after each iteration.
pub fn estimate_occluder(
    video: &Video,
    o: EstimateOptions,
    mut progress: impl FnMut(usize, usize),
) -> Result<BlindEstimate, ApiError> {
    let frames = estimate::colour_frames(&frames_of(video), o.readings.frames)?;
    let e = estimate::estimate(&frames, o.iterations, &o.readings, o.seed, |k, _| {
        progress(k, o.iterations)
    })?;
    let (window, occluder) = match o.occluder {
        None => (None, None),
        Some((r, c)) => {
            let (r0, c0, w) = estimate::occluder_window(&e.estimate, r, c)?;
            (Some([r0, c0]), Some(estimate::threshold_at_mean(&w)))
        }
    };
    Ok(BlindEstimate {
        shape: [e.estimate.rows, e.estimate.cols],
        options: o,
        available: frames.len(),
        window,
        open_cells: occluder.as_ref().map(|o| o.data.iter().filter(|&&v| v == 1.0).count()),
        estimate: e.estimate,
        occluder,
    })
}

/// A reconstructed hidden-scene video.
#[derive(Debug, Clone, Serialize)]
pub struct BlindReconstruction {
    /// The saved array's shape: frames, side, side and, for colour, 3.
    pub shape: Vec<usize>,
    /// The regulariser.
    pub lambda: f64,
    /// The largest relative residual of the normal-equation solves.
    pub residual: f64,
    /// The reconstruction (`T s s C`).
    #[serde(skip)]
    pub values: Vec<f64>,
}

/// Reconstruct the mean-subtracted video with `occluder`, assuming a `side x side` scene, at
/// `lambda` (thesis 4.5.7, eq. 4.3), `progress(c, C)` per colour channel.
pub fn reconstruct(
    video: &Video,
    occluder: &Image,
    side: usize,
    lambda: f64,
    mut progress: impl FnMut(usize, usize),
) -> Result<BlindReconstruction, ApiError> {
    if video.frames < 2 {
        return Err(ApiError::value(
            "video",
            format!("{} frame: the mean-subtracted video needs at least 2", video.frames),
        ));
    }
    let inv = Inversion::new(occluder, side, video.rows, video.cols)?;
    let frames = frames_of(video);
    let c = video.channels;
    let mut values = vec![0.0; video.frames * side * side * c];
    let mut residual: f64 = 0.0;
    for ch in 0..c {
        let grey: Vec<Image> = frames.iter().map(|f| f[ch].clone()).collect();
        let r = inv.solve(&crate::nlos::blind::model::mean_subtracted(&grey), lambda)?;
        residual = residual.max(r.residual);
        for (t, f) in r.frames.iter().enumerate() {
            for (p, v) in f.data.iter().enumerate() {
                values[(t * side * side + p) * c + ch] = *v;
            }
        }
        progress(ch + 1, c);
    }
    let mut shape = vec![video.frames, side, side];
    if c == 3 {
        shape.push(3);
    }
    Ok(BlindReconstruction {
        shape,
        lambda,
        residual,
        values,
    })
}

/// Read an occluder: a 2D `.npy` (any numeric dtype, either order) of finite values, at most
/// 2^24 cells.
pub fn read_occluder(path: &std::path::Path) -> Result<Image, ApiError> {
    const MAX: usize = 1 << 24;
    let bytes = crate::io::read_limited(path, (MAX as u64) * 8 + 4096)
        .map_err(|e| ApiError::value("occluder", format!("{}: {e}", path.display())))?;
    let (shape, values) = crate::mask::npy::parse_npy_nd(&bytes, MAX, |s| match s {
        [_, _] => Ok(()),
        s => Err(crate::mask::MaskError::Shape(format!(
            "the array has shape {s:?}; an occluder is a 2D array (rows, columns)"
        ))),
    })
    .map_err(|e| ApiError::value("occluder", format!("{}: {e}", path.display())))?;
    if let Some(at) = values.iter().position(|v| !v.is_finite()) {
        return Err(ApiError::value(
            "occluder",
            format!(
                "{}: cell (row {}, column {}) is not finite",
                path.display(),
                at / shape[1],
                at % shape[1]
            ),
        ));
    }
    if values.is_empty() {
        return Err(ApiError::value(
            "occluder",
            format!(
                "{}: the occluder has shape {shape:?}: it needs at least one cell",
                path.display()
            ),
        ));
    }
    Image::new(shape[0], shape[1], values).map_err(ApiError::from)
}
