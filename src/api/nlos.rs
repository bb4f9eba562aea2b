//! The corner and doorway cameras for the front ends (thesis 4.1-4.2): a scene file's floor
//! video, the reconstruction of a video, the estimated angle of a misplaced corner and doorway
//! triangulation.

use super::ApiError;
use crate::nlos::corner::{Effects, Estimator, Floor, Settings};
use serde::{Deserialize, Serialize};

impl From<crate::nlos::corner::CornerError> for ApiError {
    fn from(e: crate::nlos::corner::CornerError) -> ApiError {
        let key = match &e {
            crate::nlos::corner::CornerError::Parameter { name, .. } => Some(name.to_string()),
            crate::nlos::corner::CornerError::Video(_) => Some("video".to_string()),
        };
        ApiError {
            key,
            ..ApiError::new(e.to_string())
        }
    }
}

impl From<crate::nlos::video::VideoError> for ApiError {
    fn from(e: crate::nlos::video::VideoError) -> ApiError {
        ApiError::value("video", e.0)
    }
}

/// A corner-camera scene file (`umbra corner simulate`): the floor, the hidden scene and the
/// declared effects.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CornerScene {
    /// Where the corner and the floor are in the frame.
    pub floor: Floor,
    /// The hidden scene.
    pub scene: HiddenScene,
    /// Nuisance light, albedo and noise (all off by default).
    #[serde(default)]
    pub effects: Effects,
    /// Fixes the albedo pattern and the noise.
    #[serde(default)]
    pub seed: u64,
}

/// The hidden scene: either explicit angular bins per frame, or one moving subject.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct HiddenScene {
    /// Angular bins over `[0, pi/2]`.
    pub bins: usize,
    /// Frames (for the moving subject).
    #[serde(default)]
    pub frames: Option<usize>,
    /// Explicit values: one row of `bins` per frame.
    #[serde(default)]
    pub values: Option<Vec<Vec<f64>>>,
    /// The moving subject's width in bins, height and the constant background light.
    #[serde(default)]
    pub subject: Option<[f64; 3]>,
}

impl CornerScene {
    /// Read a scene file (TOML), refusing unknown keys and an ambiguous hidden scene.
    pub fn load(path: &std::path::Path) -> Result<CornerScene, ApiError> {
        let text = crate::io::read_text_limited(path, 64 << 20).map_err(|e| ApiError {
            kind: super::ErrorKind::Io,
            ..ApiError::new(format!("cannot read {}: {e}", path.display()))
        })?;
        toml::from_str(&text).map_err(|e| {
            ApiError::new(format!(
                "{}: {}",
                path.display(),
                crate::display::clip_lines(&e.to_string())
            ))
        })
    }

    /// The hidden scene's frames.
    pub fn frames(&self) -> Result<Vec<Vec<f64>>, ApiError> {
        let s = &self.scene;
        if !(2..=4096).contains(&s.bins) {
            return Err(ApiError::value(
                "scene.bins",
                format!("scene.bins = {}: accepted 2 to 4096 angular bins", s.bins),
            ));
        }
        match (&s.values, &s.subject, s.frames) {
            (Some(v), None, None) => {
                if v.is_empty() || v.iter().any(|r| r.len() != s.bins) {
                    return Err(ApiError::value("scene.values", format!("every frame needs exactly scene.bins = {} values", s.bins)));
                }
                Ok(v.clone())
            }
            (None, Some([w, a, b]), Some(t)) => {
                if !(1..=100_000).contains(&t) || w.is_nan() || *w <= 0.0 || !a.is_finite() || !b.is_finite() {
                    return Err(ApiError::value(
                        "scene.subject",
                        "give frames in 1..=100000 and subject = [width in bins > 0, height, background], all finite",
                    ));
                }
                Ok(crate::nlos::corner::moving_subject(s.bins, t, *w, *a, *b))
            }
            _ => Err(ApiError::value(
                "scene",
                "give either scene.values (one row of bins per frame) or scene.subject = [width, height, background] with scene.frames",
            )),
        }
    }
}

/// A simulated floor video and its hidden scene.
#[derive(Debug, Clone, Serialize)]
pub struct SimulatedVideo {
    /// Frames, rows, columns.
    pub shape: [usize; 3],
    /// The video, frame after frame, row-major.
    #[serde(skip)]
    pub video: Vec<f64>,
    /// The hidden scene, one row of bins per frame.
    #[serde(skip)]
    pub scene: Vec<Vec<f64>>,
    /// Floor pixels inside the quarter disc.
    pub floor_pixels: usize,
}

/// Simulate a scene file's floor video (thesis 4.1, [`crate::nlos::corner::simulate`]). The
/// video must fit in [`crate::nlos::video::MAX_VIDEO_VALUES`] values.
pub fn corner_simulate(s: &CornerScene) -> Result<SimulatedVideo, ApiError> {
    let scene = s.frames()?;
    let size = s.floor.rows.saturating_mul(s.floor.cols).saturating_mul(scene.len());
    if size > crate::nlos::video::MAX_VIDEO_VALUES {
        return Err(ApiError::value(
            "floor",
            format!(
                "{} frames of {} x {} are {size} values, above the {} a video may hold",
                scene.len(),
                s.floor.rows,
                s.floor.cols,
                crate::nlos::video::MAX_VIDEO_VALUES
            ),
        ));
    }
    let video = crate::nlos::corner::simulate(&s.floor, &scene, &s.effects, s.seed)?;
    Ok(SimulatedVideo {
        shape: [scene.len(), s.floor.rows, s.floor.cols],
        video,
        floor_pixels: s.floor.pixels().len(),
        scene,
    })
}

/// A reconstructed 1D video of the hidden scene.
#[derive(Debug, Clone, Serialize)]
pub struct CornerReconstruction {
    /// The saved array's shape: frames, bins and, for a colour video, 3 channels.
    pub shape: Vec<usize>,
    /// Pixels per wedge (`K` values).
    pub wedge_pixels: Vec<usize>,
    /// The settings used.
    pub settings: Settings,
    /// Bin centres in degrees.
    pub angles_degrees: Vec<f64>,
    /// `T x M x C` values, frame after frame.
    #[serde(skip)]
    pub values: Vec<f64>,
}

/// Reconstruct a video: per channel, subtract the mean frame, average over wedges, apply the MAP
/// gain ([`crate::nlos::corner::Estimator`]). `progress` gets the frames done over all channels.
pub fn corner_reconstruct(
    video: &crate::nlos::video::Video,
    corner: (f64, f64),
    radius: f64,
    axis_degrees: f64,
    settings: Settings,
    mut progress: impl FnMut(usize, usize),
) -> Result<CornerReconstruction, ApiError> {
    let floor = Floor {
        rows: video.rows,
        cols: video.cols,
        corner,
        radius,
        axis_degrees,
    };
    let est = Estimator::new(&floor, settings)?;
    let m = settings.bins;
    let total = video.frames * video.channels;
    let mut values = vec![0.0; video.frames * m * video.channels];
    for c in 0..video.channels {
        let grey = video.channel(c);
        let rows = est.reconstruct(&grey, video.frames, |t| progress(c * video.frames + t, total))?;
        for (t, row) in rows.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                values[(t * m + j) * video.channels + c] = *v;
            }
        }
    }
    Ok(CornerReconstruction {
        shape: if video.channels == 1 {
            vec![video.frames, m]
        } else {
            vec![video.frames, m, video.channels]
        },
        wedge_pixels: est.counts.clone(),
        settings,
        angles_degrees: (0..m).map(|j| (j as f64 + 0.5) * 90.0 / m as f64).collect(),
        values,
    })
}

/// The estimated angle of a misplaced corner (thesis 4.2.1).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct CornerErrorResult {
    /// `phi_hat` (radians), `None` where the floor segment is never lit.
    pub phi_hat: Option<f64>,
    /// `phi_hat - theta`.
    pub error: Option<f64>,
    /// Which case of the closed form applied.
    pub side: crate::nlos::corner_error::Side,
    /// `I_max`, by the closed form or (hidden quadrant) numerically.
    pub i_max: f64,
    /// The printed `I_max = 1 + (dx - dy tan theta) / r`.
    pub i_max_printed: f64,
}

/// [`CornerErrorResult`] of a source at `theta` (radians, in `(0, pi/2)`), a corner placed at
/// `(dx, dy)` from the true one, floor radius `r`.
pub fn corner_error(theta: f64, dx: f64, dy: f64, r: f64) -> Result<CornerErrorResult, ApiError> {
    use crate::nlos::corner_error as ce;
    if !(theta > 0.0 && theta < std::f64::consts::FRAC_PI_2) {
        return Err(ApiError::value(
            "theta",
            format!(
                "theta = {}: accepted strictly between 0 and pi/2 radians",
                crate::display::num(theta)
            ),
        ));
    }
    if !(r > 0.0 && r.is_finite()) {
        return Err(ApiError::value(
            "r",
            format!(
                "r = {}: accepted a positive, finite floor radius",
                crate::display::num(r)
            ),
        ));
    }
    for (k, v) in [("dx", dx), ("dy", dy)] {
        if !v.is_finite() {
            return Err(ApiError::value(
                k,
                format!("{k} = {}: accepted a finite offset", crate::display::num(v)),
            ));
        }
    }
    // Offsets beyond 1e6 floor radii (or a radius so small that they are) leave the toy
    // problem's range: the printed form overflows and the segment geometry loses all precision.
    if dx.abs() > 1e6 * r || dy.abs() > 1e6 * r || r < 1e-150 {
        return Err(ApiError::value(
            "r",
            format!(
                "dx = {}, dy = {}, r = {}: the offsets must be within 1e6 floor radii, and r at least 1e-150",
                crate::display::num(dx),
                crate::display::num(dy),
                crate::display::num(r)
            ),
        ));
    }
    let side = ce::domain(theta, dx, dy, r);
    let phi = ce::phi_hat(theta, dx, dy, r);
    let i_max = ce::i_max(theta, dx, dy, r).unwrap_or_else(|| ce::phi_hat_numeric(theta, (dx, dy), r).1);
    Ok(CornerErrorResult {
        phi_hat: phi,
        error: phi.map(|p| p - theta),
        side,
        i_max,
        i_max_printed: ce::i_max_printed(theta, dx, dy, r),
    })
}

/// Triangulate `(x, z)` from a doorway's two edge angles (radians from the depth axis, each
/// towards the other edge), door width `b` and wall thickness `thickness`
/// ([`crate::nlos::stereo::triangulate_thick`]).
pub fn stereo_depth(b: f64, thickness: f64, theta_1: f64, theta_2: f64) -> Result<(f64, f64), ApiError> {
    if thickness.is_nan() || thickness < 0.0 || !thickness.is_finite() {
        return Err(ApiError::value(
            "thickness",
            format!(
                "thickness = {}: accepted a finite wall thickness >= 0",
                crate::display::num(thickness)
            ),
        ));
    }
    if !(b > 0.0 && b.is_finite()) {
        return Err(ApiError::value(
            "baseline",
            format!(
                "baseline = {}: accepted a positive, finite baseline",
                crate::display::num(b)
            ),
        ));
    }
    for (k, v) in [("theta_1", theta_1), ("theta_2", theta_2)] {
        if v.is_nan() || v.abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(ApiError::value(
                k,
                format!(
                    "{k} = {}: accepted strictly between -pi/2 and pi/2 radians",
                    crate::display::num(v)
                ),
            ));
        }
    }
    crate::nlos::stereo::triangulate_thick(b, thickness, theta_1, theta_2).ok_or_else(|| {
        ApiError::new(format!(
            "the two rays do not meet beyond the wall: tan(theta_1) + tan(theta_2) = {} must be nonzero and the depth they give beyond the thickness {}",
            crate::display::num(theta_1.tan() + theta_2.tan()),
            crate::display::num(thickness)
        ))
    })
}
