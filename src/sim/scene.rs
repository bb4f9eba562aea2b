//! Scene files (TOML): geometry, occluder, scene prior, noise and run settings. Unknown keys
//! are refused (with their line, from the TOML parser); every value is validated with a
//! message naming the key and what would be accepted. Format: `docs/scenes.md`.

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Defines a setting that is one word in a scene file: a serde enum (kebab-case words) with
/// its list of words (for messages) and its word back (`Display`).
macro_rules! word_setting {
    ($(#[$m:meta])* $name:ident { $($(#[$vm:meta])* $v:ident = $w:literal),+ $(,)? }) => {
        $(#[$m])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize, Serialize)]
        pub enum $name {
            $($(#[$vm])* #[serde(rename = $w)] $v),+
        }
        impl $name {
            /// Every accepted word, in order.
            pub const WORDS: &'static [&'static str] = &[$($w),+];
            /// The word of this setting in a scene file.
            pub fn word(self) -> &'static str {
                match self { $($name::$v => $w),+ }
            }
        }
        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.word())
            }
        }
    };
}

word_setting! {
    /// `occluder.kind`: where the occluder's cells come from (thesis 1.3, 3.17, 3.18).
    OccluderKind {
        /// A named family (`occluder.family`), at the scene's length.
        Family = "family",
        /// Inline cells (`occluder.seq`).
        Seq = "seq",
        /// A mask file (`occluder.file`).
        File = "file",
        /// Open on one side (a half-plane edge in 2D along one axis).
        Edge = "edge",
        /// One open cell.
        Pinhole = "pinhole",
        /// `occluder.open_cells` contiguous open cells.
        Box = "box",
        /// Every cell open.
        Open = "open",
        /// Independent cells open with probability `occluder.p`, drawn from `run.seed`.
        Random = "random",
        /// 2D only: an edge along both axes (the doorway corner of chapter 4).
        Doorway = "doorway",
    }
}

word_setting! {
    /// `scene.prior`: the scene's covariance (thesis 3.3).
    PriorKind {
        /// Independent pixels.
        Iid = "iid",
        /// Exponentially decaying spectrum with `scene.beta` (3.23).
        ExpDecay = "exp-decay",
    }
}

word_setting! {
    /// `geometry.off_halfway`: how an occluder off halfway is represented (3.11).
    OffHalfway {
        /// The exact stretched (rectangular Toeplitz) operator.
        Stretched = "stretched",
        /// A square operator sampling the mask at the crossing point of each ray (dense).
        PointSampled = "point-sampled",
    }
}

/// A whole scene file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// Planes and distances.
    #[serde(default)]
    pub geometry: Geometry,
    /// The occluder.
    pub occluder: OccluderSpec,
    /// Optional: the occluder's open cells are flat glass (thesis 3.21) instead of holes.
    pub glass: Option<Glass>,
    /// Optional `[[extra_layer]]` tables: more occluding layers (a non-planar occluder, 3.16).
    #[serde(default)]
    pub extra_layer: Vec<ExtraLayer>,
    /// The scene prior (or an image).
    #[serde(default)]
    pub scene: Scene,
    /// Noise and signal.
    pub noise: NoiseSpec,
    /// Discretisation and random stream.
    pub run: Run,
}

/// `[geometry]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Geometry {
    /// 1 (flatland) or 2.
    #[serde(default = "one")]
    pub dimension: u8,
    /// Scene-to-observation distance in units of the observation width (default: 1e6, far).
    #[serde(default = "far")]
    pub distance: f64,
    /// Occluder position: fraction of the way from the observation to the scene, in (0, 1).
    #[serde(default = "half")]
    pub depth: f64,
    /// Extra scene planes, as distances (same units); the occluder stays at
    /// `depth * distance` above the observation (thesis 3.16).
    #[serde(default)]
    pub extra_scene_distances: Vec<f64>,
    /// Largest tolerated relative departure from the paraxial approximation (default 0.01).
    #[serde(default = "tol")]
    pub paraxial_tolerance: f64,
    /// Off-halfway representation: "stretched" (exact rectangular Toeplitz, 3.11) or
    /// "point-sampled" (square, dense).
    #[serde(default = "stretched")]
    pub off_halfway: OffHalfway,
}

impl Default for Geometry {
    fn default() -> Self {
        Geometry {
            dimension: 1,
            distance: far(),
            depth: 0.5,
            extra_scene_distances: vec![],
            paraxial_tolerance: tol(),
            off_halfway: stretched(),
        }
    }
}

fn one() -> u8 {
    1
}
fn far() -> f64 {
    1e6
}
fn half() -> f64 {
    0.5
}
fn tol() -> f64 {
    0.01
}
fn stretched() -> OffHalfway {
    OffHalfway::Stretched
}
fn yes() -> bool {
    true
}

/// `[occluder]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OccluderSpec {
    /// Where the cells come from.
    pub kind: OccluderKind,
    /// For `kind = "family"`: a family name (see `umbra families`).
    pub family: Option<String>,
    /// For `kind = "seq"`: the cells, e.g. "1110100".
    pub seq: Option<String>,
    /// For `kind = "file"`: a text/CSV or .npy 0/1 mask (relative to the scene file).
    pub file: Option<PathBuf>,
    /// For `kind = "box"`: open cells.
    pub open_cells: Option<usize>,
    /// For `kind = "random"`: open probability.
    pub p: Option<f64>,
    /// Whether the mask repeats once (period n: circulant) or not (2n - 1 cells: Toeplitz).
    #[serde(default = "yes")]
    pub repeat: bool,
}

/// `[glass]`: every open cell of the occluder is a flat glass element of this thickness and
/// refractive index, every closed cell is air; nothing is blocked (thesis 3.21).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Glass {
    /// Thickness, in observation widths, `0 < t < distance`.
    pub thickness: f64,
    /// Refractive index `>= 1` (air is 1).
    pub index: f64,
}

/// `[[extra_layer]]`: one more occluding layer at `depth` (fraction of the way from the
/// observation to the first scene plane), its cells `seq` evenly across the field of view.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ExtraLayer {
    /// Fraction of the way to the first scene plane, in (0, 1).
    pub depth: f64,
    /// Cells, e.g. "1101"; 1 open, 0 opaque.
    pub seq: String,
}

/// `[scene]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// The covariance.
    #[serde(default = "iid")]
    pub prior: PriorKind,
    /// For exp-decay: beta in (0, 1).
    pub beta: Option<f64>,
    /// Scene mean `mu` (default 0).
    #[serde(default)]
    pub mean: f64,
    /// An image file (PNG, PGM, ...) used as the scene instead of prior samples (2D; a 1D
    /// scene takes the middle row), rescaled to mean `mean` and variance `theta`.
    pub image: Option<PathBuf>,
}

impl Default for Scene {
    fn default() -> Self {
        Scene {
            prior: iid(),
            beta: None,
            mean: 0.0,
            image: None,
        }
    }
}

fn iid() -> PriorKind {
    PriorKind::Iid
}

/// `[noise]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseSpec {
    /// Ambient power `W >= 0` (default 1).
    #[serde(default = "one_f")]
    pub w: f64,
    /// Scene intensity `J >= 0` (shot noise, default 0).
    #[serde(default)]
    pub j: f64,
    /// Scene variance `theta > 0`; or give `snr_db`.
    pub theta: Option<f64>,
    /// `theta = W 10^(snr_db/10)`.
    pub snr_db: Option<f64>,
}

fn one_f() -> f64 {
    1.0
}

/// `[run]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Run {
    /// Pixels per side (scene and observation).
    pub n: usize,
    /// Seed of the random stream (scene samples, noise, random masks).
    #[serde(default = "one_u")]
    pub seed: u64,
    /// Independent scene/noise samples to average the reconstruction error over.
    #[serde(default = "one_us")]
    pub samples: usize,
}

fn one_u() -> u64 {
    1
}
fn one_us() -> usize {
    1
}

/// The largest scene file read, in bytes.
pub const MAX_SCENE_FILE_BYTES: u64 = 1 << 20;

/// A scene-file or simulation error: which key or file, what is wrong, and (for a library or
/// system error underneath) its source.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// A key whose value is not accepted, or keys that do not go together; the message names
    /// the key and what would be accepted.
    #[error("{message}")]
    Key {
        /// The key (`noise.theta`, `occluder.kind`, ...).
        key: String,
        /// What is wrong and what would be accepted.
        message: String,
    },
    /// The scene file is not TOML of the documented shape.
    #[error("scene file: {}", crate::display::clip_lines(&.0.to_string()))]
    Syntax(#[source] toml::de::Error),
    /// A file that cannot be read or written.
    #[error("cannot {action} {}: {source}", path.display())]
    File {
        /// `read` or `write`.
        action: &'static str,
        /// The file.
        path: std::path::PathBuf,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
    /// An image scene (`scene.image`) that cannot be used.
    #[error("scene.image: {}: {problem}", path.display())]
    Image {
        /// The image file.
        path: std::path::PathBuf,
        /// What is wrong with it.
        #[source]
        problem: super::run::ImageProblem,
    },
    /// A checkpoint that cannot be used (unreadable, another scene's, not reproducing).
    #[error("checkpoint {}: {reason}", path.display())]
    Checkpoint {
        /// The checkpoint file.
        path: std::path::PathBuf,
        /// What is wrong and what to do.
        reason: String,
    },
    /// A checkpoint that cannot be serialised.
    #[error("cannot serialise the checkpoint: {0}")]
    Serialise(#[from] serde_json::Error),
    /// A well-formed scene that cannot be simulated as asked (no light reaches the sensor, no
    /// representation applies, the system is too ill-conditioned); the message says what to change.
    #[error("{0}")]
    Infeasible(String),
    /// A broken invariant of umbra itself (a defect: please report it).
    #[error("internal: {0}")]
    Internal(String),
    /// An operator that cannot be built.
    #[error(transparent)]
    Operator(#[from] super::operator::OperatorError),
    /// A picture that cannot be drawn or written.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
    /// A refusal of the information engine.
    #[error(transparent)]
    Info(#[from] crate::info::InfoError),
}

impl SceneError {
    /// A key's value refused, with the message naming the key and what would be accepted.
    pub fn key(key: impl Into<String>, message: impl Into<String>) -> SceneError {
        SceneError::Key {
            key: key.into(),
            message: message.into(),
        }
    }

    /// A checkpoint refused.
    pub fn checkpoint(path: &Path, reason: impl Into<String>) -> SceneError {
        SceneError::Checkpoint {
            path: path.to_path_buf(),
            reason: reason.into(),
        }
    }

    /// A file that cannot be read (`action = "read"`) or written.
    pub fn file(action: &'static str, path: &Path, source: std::io::Error) -> SceneError {
        SceneError::File {
            action,
            path: path.to_path_buf(),
            source,
        }
    }

    /// The key or file the error is about, when there is one (`noise.theta`, `scene.image`,
    /// `checkpoint`).
    pub fn key_name(&self) -> Option<&str> {
        match self {
            SceneError::Key { key, .. } => Some(key),
            SceneError::Image { .. } => Some("scene.image"),
            SceneError::Checkpoint { .. } => Some("checkpoint"),
            _ => None,
        }
    }
}

fn bad(key: &str, value: impl std::fmt::Display, accepted: &str) -> SceneError {
    // A float that would print as a long run of digits (1e300) is shown compactly.
    let v = value.to_string();
    let v = match v.parse::<f64>() {
        Ok(x) if v.len() > 12 => crate::display::num(x),
        _ => v,
    };
    SceneError::key(key, format!("{key} = {v} is not accepted: {accepted}"))
}

impl OccluderSpec {
    /// An `[occluder]` table of `kind` with no other setting (a repeating mask).
    pub fn of_kind(kind: OccluderKind) -> OccluderSpec {
        OccluderSpec {
            kind,
            family: None,
            seq: None,
            file: None,
            open_cells: None,
            p: None,
            repeat: true,
        }
    }

    /// A named family (`umbra families`) at the scene's length.
    pub fn family(name: &str) -> OccluderSpec {
        OccluderSpec {
            family: Some(name.into()),
            ..OccluderSpec::of_kind(OccluderKind::Family)
        }
    }

    /// Inline cells, e.g. `"1110100"`.
    pub fn seq(cells: &str) -> OccluderSpec {
        OccluderSpec {
            seq: Some(cells.into()),
            ..OccluderSpec::of_kind(OccluderKind::Seq)
        }
    }

    /// `open_cells` contiguous open cells.
    pub fn open_box(open_cells: usize) -> OccluderSpec {
        OccluderSpec {
            open_cells: Some(open_cells),
            ..OccluderSpec::of_kind(OccluderKind::Box)
        }
    }

    /// Random cells open with probability `p` (drawn from `run.seed`).
    pub fn random(p: f64) -> OccluderSpec {
        OccluderSpec {
            p: Some(p),
            ..OccluderSpec::of_kind(OccluderKind::Random)
        }
    }

    /// The same table with `repeat` set.
    pub fn repeating(self, repeat: bool) -> OccluderSpec {
        OccluderSpec { repeat, ..self }
    }
}

/// Builds a [`SceneFile`] as a value (library code, comparisons and claims never write TOML
/// text): defaults as in a scene file (halfway, far, IID prior with mean 0, `W = 1`, `J = 0`,
/// seed 1, one sample); [`SceneBuilder::build`] validates like [`SceneFile::parse`].
#[derive(Debug, Clone)]
pub struct SceneBuilder(SceneFile);

impl SceneBuilder {
    /// `geometry.dimension`.
    pub fn dimension(mut self, d: u8) -> Self {
        self.0.geometry.dimension = d;
        self
    }
    /// `geometry.depth`.
    pub fn depth(mut self, f: f64) -> Self {
        self.0.geometry.depth = f;
        self
    }
    /// `geometry.distance`.
    pub fn distance(mut self, d: f64) -> Self {
        self.0.geometry.distance = d;
        self
    }
    /// `geometry.off_halfway`.
    pub fn off_halfway(mut self, r: OffHalfway) -> Self {
        self.0.geometry.off_halfway = r;
        self
    }
    /// `scene.prior = "exp-decay"` with `scene.beta`.
    pub fn exp_decay(mut self, beta: f64) -> Self {
        self.0.scene.prior = PriorKind::ExpDecay;
        self.0.scene.beta = Some(beta);
        self
    }
    /// `scene.mean`.
    pub fn mean(mut self, mu: f64) -> Self {
        self.0.scene.mean = mu;
        self
    }
    /// `noise.w` and `noise.j`.
    pub fn noise(mut self, w: f64, j: f64) -> Self {
        self.0.noise.w = w;
        self.0.noise.j = j;
        self
    }
    /// `noise.snr_db` (clears `noise.theta`).
    pub fn snr_db(mut self, db: f64) -> Self {
        self.0.noise.snr_db = Some(db);
        self.0.noise.theta = None;
        self
    }
    /// `noise.theta` (clears `noise.snr_db`).
    pub fn theta(mut self, theta: f64) -> Self {
        self.0.noise.theta = Some(theta);
        self.0.noise.snr_db = None;
        self
    }
    /// `run.seed`.
    pub fn seed(mut self, seed: u64) -> Self {
        self.0.run.seed = seed;
        self
    }
    /// `run.samples`.
    pub fn samples(mut self, k: usize) -> Self {
        self.0.run.samples = k;
        self
    }
    /// Validate (relative paths resolve against the working directory).
    pub fn build(self) -> Result<SceneFile, SceneError> {
        self.0.validated(Path::new("."))
    }
}

impl SceneFile {
    /// A builder for `occluder` at `n` pixels per side (`theta = 1` until set).
    pub fn builder(occluder: OccluderSpec, n: usize) -> SceneBuilder {
        SceneBuilder(SceneFile {
            geometry: Geometry::default(),
            occluder,
            glass: None,
            extra_layer: vec![],
            scene: Scene::default(),
            noise: NoiseSpec {
                w: 1.0,
                j: 0.0,
                theta: Some(1.0),
                snr_db: None,
            },
            run: Run {
                n,
                seed: one_u(),
                samples: one_us(),
            },
        })
    }

    /// Parse and validate TOML text. `base` resolves relative file paths.
    pub fn parse(text: &str, base: &Path) -> Result<SceneFile, SceneError> {
        let s: SceneFile = toml::from_str(text).map_err(SceneError::Syntax)?;
        s.validated(base)
    }

    /// Validate, and resolve relative file paths against `base` (for a scene deserialised by a
    /// front end from its own values).
    pub fn validated(mut self, base: &Path) -> Result<SceneFile, SceneError> {
        self.validate()?;
        for p in [&mut self.occluder.file, &mut self.scene.image].into_iter().flatten() {
            if p.is_relative() {
                *p = base.join(&*p);
            }
        }
        Ok(self)
    }

    /// Read, parse and validate a scene file.
    pub fn load(path: &Path) -> Result<SceneFile, SceneError> {
        let text =
            crate::io::read_text_limited(path, MAX_SCENE_FILE_BYTES).map_err(|e| SceneError::file("read", path, e))?;
        Self::parse(&text, path.parent().unwrap_or(Path::new(".")))
    }

    /// Every file the scene names (the occluder file, the scene image): with the scene file's
    /// text they decide its outcome, so a checkpoint's fingerprint covers them.
    pub fn input_files(&self) -> Vec<PathBuf> {
        self.occluder
            .file
            .iter()
            .chain(self.scene.image.iter())
            .cloned()
            .collect()
    }

    /// `theta` from `theta` or `snr_db`.
    pub fn theta(&self) -> f64 {
        self.noise
            .theta
            .unwrap_or_else(|| self.noise.w.max(1e-300) * 10f64.powf(self.noise.snr_db.unwrap_or(0.0) / 10.0))
    }

    fn validate(&self) -> Result<(), SceneError> {
        let g = &self.geometry;
        if g.dimension != 1 && g.dimension != 2 {
            return Err(bad("geometry.dimension", g.dimension, "1 (flatland) or 2"));
        }
        if !(g.distance.is_finite() && g.distance > 0.0) {
            return Err(bad(
                "geometry.distance",
                g.distance,
                "a positive finite distance (units of the observation width)",
            ));
        }
        if !(g.depth > 0.0 && g.depth < 1.0) {
            return Err(bad(
                "geometry.depth",
                g.depth,
                "strictly between 0 (at the observation) and 1 (at the scene): the occluder must lie in the gap",
            ));
        }
        for (i, &d) in g.extra_scene_distances.iter().enumerate() {
            if !(d.is_finite() && d > g.depth * g.distance) {
                return Err(bad(
                    &format!("geometry.extra_scene_distances[{i}]"),
                    d,
                    "a finite distance beyond the occluder (greater than depth * distance)",
                ));
            }
        }
        if !(g.paraxial_tolerance > 0.0 && g.paraxial_tolerance < 1.0) {
            return Err(bad(
                "geometry.paraxial_tolerance",
                g.paraxial_tolerance,
                "strictly between 0 and 1",
            ));
        }
        let o = &self.occluder;
        let need = |v: bool, key: &str| {
            if v {
                Ok(())
            } else {
                Err(SceneError::key(
                    format!("occluder.{key}"),
                    format!("occluder.{key} is required when occluder.kind = \"{}\"", o.kind),
                ))
            }
        };
        match o.kind {
            OccluderKind::Family => need(o.family.is_some(), "family")?,
            OccluderKind::Seq => need(o.seq.is_some(), "seq")?,
            OccluderKind::File => need(o.file.is_some(), "file")?,
            OccluderKind::Box => need(o.open_cells.is_some(), "open_cells")?,
            OccluderKind::Random => {
                need(o.p.is_some(), "p")?;
                let p = o.p.unwrap_or(0.5);
                if !(p > 0.0 && p < 1.0) {
                    return Err(bad("occluder.p", p, "strictly between 0 and 1"));
                }
            }
            OccluderKind::Doorway if g.dimension != 2 => return Err(SceneError::key(
                "occluder.kind",
                "occluder.kind = \"doorway\" is a 2D occluder: set geometry.dimension = 2 (in flatland use \"edge\")",
            )),
            _ => {}
        }
        if let Some(gl) = &self.glass {
            if !(gl.thickness > 0.0 && gl.thickness < g.distance) {
                return Err(bad(
                    "glass.thickness",
                    gl.thickness,
                    "strictly between 0 and geometry.distance",
                ));
            }
            if !(gl.index.is_finite() && gl.index >= 1.0) {
                return Err(bad("glass.index", gl.index, "a refractive index >= 1"));
            }
            if g.dimension != 1 || (g.depth - 0.5).abs() > 1e-12 || o.repeat || !g.extra_scene_distances.is_empty() {
                return Err(SceneError::key("glass", "[glass] frames are simulated in flatland, halfway, non-repeating (occluder.repeat = false), one scene plane"));
            }
        }
        for (i, l) in self.extra_layer.iter().enumerate() {
            if !(l.depth > 0.0 && l.depth < 1.0) {
                return Err(bad(
                    &format!("extra_layer[{i}].depth"),
                    l.depth,
                    "strictly between 0 and 1 (inside the gap)",
                ));
            }
            if l.seq.is_empty() || !l.seq.chars().all(|c| c == '0' || c == '1') {
                return Err(bad(
                    &format!("extra_layer[{i}].seq"),
                    &l.seq,
                    "a non-empty string of 0 and 1",
                ));
            }
            if g.dimension != 1 || self.glass.is_some() {
                return Err(SceneError::key(
                    "extra_layer",
                    "[[extra_layer]] occluders are simulated in flatland, without glass",
                ));
            }
        }
        let sc = &self.scene;
        match sc.prior {
            PriorKind::Iid => {}
            PriorKind::ExpDecay => {
                let b = sc.beta.ok_or_else(|| {
                    SceneError::key("scene.beta", "scene.beta is required when scene.prior = \"exp-decay\"")
                })?;
                if !(b > 0.0 && b < 1.0) {
                    return Err(bad(
                        "scene.beta",
                        b,
                        "strictly between 0 and 1 (beta = 1 is the IID scene: use prior = \"iid\")",
                    ));
                }
            }
        }
        if sc.image.is_some() && !g.extra_scene_distances.is_empty() {
            return Err(SceneError::key(
                "scene.image",
                "scene.image is one scene plane: with geometry.extra_scene_distances the planes are drawn from the prior (remove one of the two)",
            ));
        }
        if !sc.mean.is_finite() {
            return Err(bad("scene.mean", sc.mean, "a finite number"));
        }
        let nz = &self.noise;
        if !(nz.w.is_finite() && nz.w >= 0.0) {
            return Err(bad("noise.w", nz.w, "finite and >= 0"));
        }
        if !(nz.j.is_finite() && nz.j >= 0.0) {
            return Err(bad("noise.j", nz.j, "finite and >= 0"));
        }
        if nz.w == 0.0 && nz.j == 0.0 {
            return Err(SceneError::key(
                "noise.w",
                "noise.w = noise.j = 0 is not accepted: with no noise the MI is infinite and LMMSE is an inverse; give W > 0 or J > 0",
            ));
        }
        match (nz.theta, nz.snr_db) {
            (Some(_), Some(_)) => {
                return Err(SceneError::key(
                    "noise.theta",
                    "give noise.theta or noise.snr_db, not both",
                ))
            }
            (None, None) => {
                return Err(SceneError::key(
                    "noise.theta",
                    "noise.theta or noise.snr_db is required",
                ))
            }
            (Some(t), None) if !(t.is_finite() && t > 0.0) => return Err(bad("noise.theta", t, "finite and > 0")),
            (None, Some(db)) if !db.is_finite() || nz.w == 0.0 => {
                return Err(bad(
                    "noise.snr_db",
                    db,
                    "finite, with noise.w > 0 (theta = W 10^(snr_db/10))",
                ))
            }
            _ => {}
        }
        let theta = self.theta();
        if !(theta.is_normal() && (1e-300..=1e300).contains(&theta)) {
            return Err(SceneError::key("noise.theta", format!(
                "theta = {theta:e} (from noise.theta or noise.snr_db and noise.w) is outside 1e-300 to 1e300: the SNR underflows or overflows; keep theta between 1e-300 and 1e300"
            )));
        }
        let r = &self.run;
        if r.n < 2 || r.n > 1 << 22 {
            return Err(bad("run.n", r.n, "between 2 and 4194304 pixels per side"));
        }
        if g.dimension == 2 && r.n > 4096 {
            return Err(bad("run.n", r.n, "at most 4096 per side in 2D"));
        }
        if r.samples == 0 || r.samples > 100_000 {
            return Err(bad("run.samples", r.samples, "between 1 and 100000"));
        }
        Ok(())
    }
}
