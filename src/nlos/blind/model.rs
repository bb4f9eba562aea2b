//! Images, the forward model (4.1) and simulated videos for blind deconvolution (thesis 4.5.1,
//! 4.5.4, 4.5.13).
//!
//! A simulated video has a seeded random binary occluder (Bernoulli cells, optionally made
//! spatially correlated by rounds of a 3 x 3 majority vote, as the thesis' "random correlated
//! process" of 4.5.13), a moving sparse scene on a dark background and IID Gaussian noise at a
//! stated SNR. Where the SNR is measured (raw, mean-subtracted or difference frames) is declared
//! ([`SnrOn`]); the thesis says "on the observation plane" (4.5.13), the raw frames.

use super::{bad, BlindError};
use crate::sim::operator::{Conv2D, ConvOutput};
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// A real image, row-major.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Image {
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// `rows cols` values, row-major.
    pub data: Vec<f64>,
}

impl Image {
    /// A `rows x cols` image of zeros.
    pub fn zeros(rows: usize, cols: usize) -> Image {
        Image {
            rows,
            cols,
            data: vec![0.0; rows * cols],
        }
    }

    /// An image from its values, checking the size.
    pub fn new(rows: usize, cols: usize, data: Vec<f64>) -> Result<Image, BlindError> {
        if rows == 0 || cols == 0 || data.len() != rows * cols {
            return Err(bad(
                "image",
                format!("{} values for {rows} x {cols}", data.len()),
                "a non-empty image with rows x cols values",
            ));
        }
        Ok(Image { rows, cols, data })
    }

    /// Value at `(r, c)`.
    pub fn at(&self, r: usize, c: usize) -> f64 {
        self.data[r * self.cols + c]
    }

    /// The half-turn (rotation by 180 degrees): `B[r, c] = A[R - 1 - r, C - 1 - c]`.
    pub fn half_turn(&self) -> Image {
        Image {
            rows: self.rows,
            cols: self.cols,
            data: self.data.iter().rev().copied().collect(),
        }
    }

    /// The `rows x cols` window at `(r0, c0)`.
    pub fn window(&self, r0: usize, c0: usize, rows: usize, cols: usize) -> Image {
        let mut data = Vec::with_capacity(rows * cols);
        for r in r0..r0 + rows {
            data.extend_from_slice(&self.data[r * self.cols + c0..r * self.cols + c0 + cols]);
        }
        Image { rows, cols, data }
    }

    /// Mean value.
    pub fn mean(&self) -> f64 {
        self.data.iter().sum::<f64>() / self.data.len() as f64
    }

    /// Elementwise absolute value `|X|`.
    pub fn abs(&self) -> Image {
        Image {
            rows: self.rows,
            cols: self.cols,
            data: self.data.iter().map(|v| v.abs()).collect(),
        }
    }
}

/// The full 2D convolution `A * X` of a scene with an occluder (4.1): an
/// `(sr + mr - 1) x (sc + mc - 1)` image, `Y[i] = sum_j A[i - j] X[j]`. By FFT (the operator
/// layer's [`Conv2D`]), exact to about `1e-15` of the largest value.
pub fn convolve_full(occluder: &Image, scene: &Image) -> Image {
    let conv = Conv2D::new(
        (scene.rows, scene.cols),
        (occluder.rows, occluder.cols),
        occluder.data.clone(),
        ConvOutput::Full,
        1.0,
    )
    .expect("non-empty shapes");
    let (rows, cols) = conv.out_shape();
    Image {
        rows,
        cols,
        data: conv.apply(&scene.data),
    }
}

/// The wall's albedo (`None` when white): seeded tiles `1 +- c`.
fn albedo(side: usize, e: &Effects, rng: &mut rand_chacha::ChaCha8Rng) -> Option<Vec<f64>> {
    if e.albedo_contrast == 0.0 {
        return None;
    }
    let tile = if e.albedo_tile == 0 { 4 } else { e.albedo_tile };
    let tiles = side.div_ceil(tile);
    let signs: Vec<f64> = (0..tiles * tiles)
        .map(|_| if rng.random_bool(0.5) { 1.0 } else { -1.0 })
        .collect();
    Some(
        (0..side * side)
            .map(|p| 1.0 + e.albedo_contrast * signs[(p / side / tile) * tiles + (p % side) / tile])
            .collect(),
    )
}

/// The observation of a nearby scene (thesis 4.5.10, eq. 4.5): the shadow of scene pixel `j` is
/// the occluder at `j`, weighed at wall pixel `i` by `z^3 / (u^2 + z^2)^(3/2)` with
/// `u = (i - c_F) + (j - c_s)` per axis (`c_F`, `c_s` the frame's and the scene's centres: the
/// discrete model's scene index runs opposite to the physical source position, so a source and
/// the shadow it casts sit on opposite sides). As `z -> inf` it is [`convolve_full`]. Direct sum
/// over the lit scene pixels, `O(lit m^2)`.
pub fn convolve_nearby(occluder: &Image, scene: &Image, z: f64) -> Image {
    let (mr, mc) = (occluder.rows, occluder.cols);
    let (fr, fc) = (scene.rows + mr - 1, scene.cols + mc - 1);
    let mut y = Image::zeros(fr, fc);
    let (cfr, cfc) = ((fr as f64 - 1.0) / 2.0, (fc as f64 - 1.0) / 2.0);
    let (csr, csc) = ((scene.rows as f64 - 1.0) / 2.0, (scene.cols as f64 - 1.0) / 2.0);
    for jr in 0..scene.rows {
        for jc in 0..scene.cols {
            let x = scene.at(jr, jc);
            if x == 0.0 {
                continue;
            }
            for ar in 0..mr {
                for ac in 0..mc {
                    let a = occluder.at(ar, ac);
                    if a == 0.0 {
                        continue;
                    }
                    let (ir, ic) = (jr + ar, jc + ac);
                    let (ur, uc) = (ir as f64 - cfr + jr as f64 - csr, ic as f64 - cfc + jc as f64 - csc);
                    let g = z.powi(3) / (ur * ur + uc * uc + z * z).powf(1.5);
                    y.data[ir * fc + ic] += a * x * g;
                }
            }
        }
    }
    y
}

/// The mean-subtracted video `Y_mu[t] = Y[t] - mean_t Y[t]` (4.5.4).
pub fn mean_subtracted(frames: &[Image]) -> Vec<Image> {
    let Some(first) = frames.first() else { return vec![] };
    let mut mean = vec![0.0; first.data.len()];
    for f in frames {
        for (m, v) in mean.iter_mut().zip(&f.data) {
            *m += v;
        }
    }
    let t = frames.len() as f64;
    mean.iter_mut().for_each(|m| *m /= t);
    frames
        .iter()
        .map(|f| Image {
            rows: f.rows,
            cols: f.cols,
            data: f.data.iter().zip(&mean).map(|(v, m)| v - m).collect(),
        })
        .collect()
}

/// The difference video `Y_D[t] = Y[t + 1] - Y[t]`, `T - 1` frames from `T` (4.5.4).
pub fn differences(frames: &[Image]) -> Vec<Image> {
    frames
        .windows(2)
        .map(|w| Image {
            rows: w[0].rows,
            cols: w[0].cols,
            data: w[1].data.iter().zip(&w[0].data).map(|(b, a)| b - a).collect(),
        })
        .collect()
}

/// Where the SNR of a simulation is measured: `SNR = 10 log10(P_s / P_n)` with `P_s` the mean
/// square of the noiseless frames of that kind and `P_n` the noise variance in them (`sigma^2`
/// raw, `sigma^2 (1 - 1/T)` mean-subtracted, `2 sigma^2` difference frames).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SnrOn {
    /// The raw observation (thesis 4.5.13, "on the observation plane").
    Raw,
    /// The mean-subtracted frames.
    MeanSubtracted,
    /// The difference frames.
    Difference,
}

/// The moving sparse scene of a simulation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum Motion {
    /// `count` bright discs of `radius` pixels, each moving in a straight line at `speed` pixels
    /// per frame, reflected at the scene's border, on a dark background.
    Blobs {
        /// Number of discs.
        count: usize,
        /// Radius, pixels.
        radius: f64,
        /// Speed, pixels per frame.
        speed: f64,
    },
    /// Lit pixels that switch: in every frame `per_frame` random pixels toggle between off and
    /// on, so each difference frame holds exactly `per_frame` signed impulses.
    Lights {
        /// Toggles per frame.
        per_frame: usize,
    },
}

/// A simulated blind-deconvolution video (`umbra blind simulate`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Simulation {
    /// Scene side `s` (pixels): the scene is `s x s`.
    pub scene: usize,
    /// Occluder side `m` (cells at the observation's pitch).
    pub occluder: usize,
    /// Probability that an occluder cell is open (transmits).
    #[serde(default = "half")]
    pub open: f64,
    /// Rounds of the 3 x 3 majority vote that correlate the occluder (0: IID cells).
    #[serde(default)]
    pub correlation_rounds: usize,
    /// Frames `T`.
    pub frames: usize,
    /// Colour channels, 1 or 3.
    #[serde(default = "one")]
    pub channels: usize,
    /// The moving scene.
    pub motion: Motion,
    /// SNR in dB (`None`: noiseless).
    #[serde(default)]
    pub snr_db: Option<f64>,
    /// Where the SNR is measured.
    #[serde(default = "raw")]
    pub snr_on: SnrOn,
    /// Departures from the model (thesis 4.5.8-4.5.11), all off by default.
    #[serde(default)]
    pub effects: Effects,
    /// Fixes the occluder, the scene and the noise.
    #[serde(default)]
    pub seed: u64,
}

/// Departures from the convolution model (thesis 4.5.10-4.5.11).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Effects {
    /// A wall that is not white: each frame is multiplied by a seeded albedo of tiles `1 +- c`
    /// (4.5.11), `0 <= c < 1`.
    #[serde(default)]
    pub albedo_contrast: f64,
    /// Side of the albedo's tiles (pixels; 0 means 4).
    #[serde(default)]
    pub albedo_tile: usize,
    /// A nearby scene (4.5.10): the distance `z` from the scene plane to the wall, in pixels.
    /// Each scene pixel's light on wall pixel `i` is weighed by `z^3 / (u^2 + z^2)^(3/2)` (eq. 4.5
    /// relative to the head-on value), `u` the lateral offset between the wall pixel and the
    /// source; `None` is the paraxial limit (no falloff).
    #[serde(default)]
    pub distance: Option<f64>,
}

impl Effects {
    fn validate(&self) -> Result<(), BlindError> {
        if self.albedo_contrast.is_nan() || !(0.0..1.0).contains(&self.albedo_contrast) {
            return Err(bad(
                "effects.albedo_contrast",
                crate::display::num(self.albedo_contrast),
                "a contrast c with 0 <= c < 1",
            ));
        }
        if self.albedo_tile > 4096 {
            return Err(bad(
                "effects.albedo_tile",
                self.albedo_tile,
                "a tile side of 1 to 4096 pixels (0 for 4)",
            ));
        }
        if let Some(z) = self.distance {
            if z.is_nan() || !(1.0..=1e9).contains(&z) {
                return Err(bad(
                    "effects.distance",
                    crate::display::num(z),
                    "a distance from 1 to 1e9 pixels (omit it for the paraxial limit)",
                ));
            }
        }
        Ok(())
    }
}

fn half() -> f64 {
    0.5
}
fn one() -> usize {
    1
}
fn raw() -> SnrOn {
    SnrOn::Raw
}

/// The most frame values a simulation may produce (`T H W C`), as for videos.
pub const MAX_SIMULATED_VALUES: usize = crate::nlos::video::MAX_VIDEO_VALUES;

/// A simulated video with its truth.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulated {
    /// The true occluder (`m x m`, 0 closed, 1 open).
    pub occluder: Image,
    /// The scene, `frames[t][channel]`.
    pub scene: Vec<Vec<Image>>,
    /// The observation, `frames[t][channel]`.
    pub video: Vec<Vec<Image>>,
    /// The noise standard deviation used (0 when noiseless).
    pub sigma: f64,
}

impl Simulation {
    /// Check every field, naming the first one out of range.
    pub fn validate(&self) -> Result<(), BlindError> {
        if !(2..=512).contains(&self.scene) {
            return Err(bad("scene", self.scene, "a scene side of 2 to 512 pixels"));
        }
        if !(2..=512).contains(&self.occluder) {
            return Err(bad("occluder", self.occluder, "an occluder side of 2 to 512 cells"));
        }
        if self.open.is_nan() || self.open <= 0.0 || self.open >= 1.0 {
            return Err(bad(
                "open",
                crate::display::num(self.open),
                "a probability strictly between 0 and 1",
            ));
        }
        if self.correlation_rounds > 100 {
            return Err(bad("correlation_rounds", self.correlation_rounds, "0 to 100 rounds"));
        }
        if !(2..=100_000).contains(&self.frames) {
            return Err(bad("frames", self.frames, "2 to 100000 frames"));
        }
        if self.channels != 1 && self.channels != 3 {
            return Err(bad("channels", self.channels, "1 (grey) or 3 (colour)"));
        }
        if let Some(s) = self.snr_db {
            if !s.is_finite() || !(-60.0..=200.0).contains(&s) {
                return Err(bad(
                    "snr_db",
                    crate::display::num(s),
                    "an SNR from -60 to 200 dB (omit it for no noise)",
                ));
            }
        }
        match &self.motion {
            Motion::Blobs { count, radius, speed } => {
                if !(1..=64).contains(count) {
                    return Err(bad("motion.blobs.count", count, "1 to 64 discs"));
                }
                if radius.is_nan() || *radius < 0.5 || *radius > self.scene as f64 {
                    return Err(bad(
                        "motion.blobs.radius",
                        crate::display::num(*radius),
                        "a radius from 0.5 pixels to the scene side",
                    ));
                }
                if !speed.is_finite() || *speed < 0.0 || *speed > self.scene as f64 {
                    return Err(bad(
                        "motion.blobs.speed",
                        crate::display::num(*speed),
                        "a speed from 0 to the scene side per frame",
                    ));
                }
            }
            Motion::Lights { per_frame } => {
                if *per_frame == 0 || *per_frame > self.scene * self.scene {
                    return Err(bad(
                        "motion.lights.per_frame",
                        per_frame,
                        "1 to scene^2 toggles per frame",
                    ));
                }
            }
        }
        self.effects.validate()?;
        let side = self.scene + self.occluder - 1;
        let values = side
            .saturating_mul(side)
            .saturating_mul(self.frames)
            .saturating_mul(self.channels);
        if values > MAX_SIMULATED_VALUES {
            return Err(bad(
                "frames",
                format!(
                    "{} frames of {side} x {side} x {} ({values} values)",
                    self.frames, self.channels
                ),
                format!("at most {MAX_SIMULATED_VALUES} values"),
            ));
        }
        Ok(())
    }

    /// The frame side `s + m - 1`.
    pub fn frame_side(&self) -> usize {
        self.scene + self.occluder - 1
    }

    /// Simulate (module docs): the occluder, the scene and the noisy observation.
    pub fn run(&self) -> Result<Simulated, BlindError> {
        self.validate()?;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(self.seed);
        let occluder = random_occluder(self.occluder, self.open, self.correlation_rounds, &mut rng);
        let scene = moving_scene(self, &mut rng);
        let albedo = albedo(self.frame_side(), &self.effects, &mut rng);
        let mut video: Vec<Vec<Image>> = scene
            .iter()
            .map(|f| {
                f.iter()
                    .map(|x| {
                        let mut y = match self.effects.distance {
                            None => convolve_full(&occluder, x),
                            Some(z) => convolve_nearby(&occluder, x, z),
                        };
                        if let Some(a) = &albedo {
                            y.data.iter_mut().zip(a).for_each(|(v, r)| *v *= r);
                        }
                        y
                    })
                    .collect()
            })
            .collect();
        let sigma = match self.snr_db {
            None => 0.0,
            Some(db) => noise_sigma(&video, self.snr_on, db)?,
        };
        if sigma > 0.0 {
            for f in video.iter_mut() {
                for c in f.iter_mut() {
                    for v in c.data.iter_mut() {
                        *v += sigma * rng.sample::<f64, _>(rand_distr::StandardNormal);
                    }
                }
            }
        }
        Ok(Simulated {
            occluder,
            scene,
            video,
            sigma,
        })
    }
}

/// The noise standard deviation that gives `db` on the chosen frames ([`SnrOn`]).
fn noise_sigma(video: &[Vec<Image>], on: SnrOn, db: f64) -> Result<f64, BlindError> {
    let channels = video[0].len();
    let t = video.len() as f64;
    let mut power = 0.0;
    let mut count = 0usize;
    for c in 0..channels {
        let frames: Vec<Image> = video.iter().map(|f| f[c].clone()).collect();
        let kind = match on {
            SnrOn::Raw => frames,
            SnrOn::MeanSubtracted => mean_subtracted(&frames),
            SnrOn::Difference => differences(&frames),
        };
        for f in &kind {
            power += f.data.iter().map(|v| v * v).sum::<f64>();
            count += f.data.len();
        }
    }
    let ps = power / count as f64;
    let factor = match on {
        SnrOn::Raw => 1.0,
        SnrOn::MeanSubtracted => 1.0 - 1.0 / t,
        SnrOn::Difference => 2.0,
    };
    if ps.is_nan() || ps <= 0.0 {
        return Err(BlindError::Video(match on {
            SnrOn::Raw => "the scene is dark in every frame (a disc with a radius below one pixel can miss every pixel centre), so no noise level gives an SNR: give a larger radius or more discs".into(),
            _ => "the noiseless frames have no signal on the frames the SNR is measured on (a static scene has none in its mean-subtracted or difference frames): give motion or measure the SNR on the raw frames".into(),
        }));
    }
    Ok((ps / (factor * 10f64.powf(db / 10.0))).sqrt())
}

/// A seeded random binary occluder: IID cells open with probability `open`, then `rounds` of the
/// 3 x 3 majority vote (a cell becomes open when more than 4 of the 9 cells around it, itself
/// included, are open; the border wraps around), which makes the pattern spatially correlated.
/// An all-closed or all-open result is redrawn (it is no occluder).
pub fn random_occluder(m: usize, open: f64, rounds: usize, rng: &mut rand_chacha::ChaCha8Rng) -> Image {
    loop {
        let mut a: Vec<f64> = (0..m * m)
            .map(|_| if rng.random_bool(open) { 1.0 } else { 0.0 })
            .collect();
        for _ in 0..rounds {
            let mut b = vec![0.0; m * m];
            for r in 0..m {
                for c in 0..m {
                    let mut s = 0.0;
                    for dr in [m - 1, 0, 1] {
                        for dc in [m - 1, 0, 1] {
                            s += a[((r + dr) % m) * m + (c + dc) % m];
                        }
                    }
                    b[r * m + c] = if s > 4.0 { 1.0 } else { 0.0 };
                }
            }
            a = b;
        }
        let open_cells = a.iter().filter(|&&v| v == 1.0).count();
        if open_cells > 0 && open_cells < m * m {
            return Image {
                rows: m,
                cols: m,
                data: a,
            };
        }
    }
}

/// The scene frames `[t][channel]` of a simulation.
fn moving_scene(s: &Simulation, rng: &mut rand_chacha::ChaCha8Rng) -> Vec<Vec<Image>> {
    let n = s.scene;
    let colour = |rng: &mut rand_chacha::ChaCha8Rng| -> Vec<f64> {
        if s.channels == 1 {
            vec![1.0]
        } else {
            (0..3).map(|_| 0.25 + 0.75 * rng.random::<f64>()).collect()
        }
    };
    match &s.motion {
        Motion::Blobs { count, radius, speed } => {
            let lim = (n as f64 - 1.0).max(0.0);
            let mut blobs: Vec<([f64; 2], [f64; 2], Vec<f64>)> = (0..*count)
                .map(|_| {
                    let p = [rng.random::<f64>() * lim, rng.random::<f64>() * lim];
                    let a = rng.random::<f64>() * std::f64::consts::TAU;
                    (p, [speed * a.cos(), speed * a.sin()], colour(rng))
                })
                .collect();
            (0..s.frames)
                .map(|_| {
                    let mut frame = vec![Image::zeros(n, n); s.channels];
                    for (p, _, col) in &blobs {
                        for r in 0..n {
                            for c in 0..n {
                                let d2 = (r as f64 - p[0]).powi(2) + (c as f64 - p[1]).powi(2);
                                if d2 <= radius * radius {
                                    for (ch, f) in frame.iter_mut().enumerate() {
                                        f.data[r * n + c] += col[ch];
                                    }
                                }
                            }
                        }
                    }
                    for (p, v, _) in blobs.iter_mut() {
                        for k in 0..2 {
                            p[k] += v[k];
                            // Reflect at the border (as many times as the step needs).
                            while p[k] < 0.0 || p[k] > lim {
                                if p[k] < 0.0 {
                                    p[k] = -p[k];
                                } else {
                                    p[k] = 2.0 * lim - p[k];
                                }
                                v[k] = -v[k];
                            }
                        }
                    }
                    frame
                })
                .collect()
        }
        Motion::Lights { per_frame } => {
            let mut state = vec![Image::zeros(n, n); s.channels];
            let cols: Vec<Vec<f64>> = (0..n * n).map(|_| colour(rng)).collect();
            (0..s.frames)
                .map(|t| {
                    if t > 0 {
                        // `per_frame` distinct pixels toggle.
                        let mut picked = std::collections::BTreeSet::new();
                        while picked.len() < *per_frame {
                            picked.insert(rng.random_range(0..n * n));
                        }
                        for p in picked {
                            let on = state[0].data[p] == 0.0;
                            for (ch, f) in state.iter_mut().enumerate() {
                                f.data[p] = if on { cols[p][ch] } else { 0.0 };
                            }
                        }
                    }
                    state.clone()
                })
                .collect()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_full_convolution_equals_the_dense_sum() {
        let a = Image::new(3, 4, (0..12).map(|k| ((k * 7) % 5) as f64 - 1.0).collect()).unwrap();
        let x = Image::new(5, 2, (0..10).map(|k| ((k * 3) % 4) as f64 * 0.5 - 0.3).collect()).unwrap();
        let y = convolve_full(&a, &x);
        assert_eq!((y.rows, y.cols), (7, 5));
        for i in 0..7 {
            for j in 0..5 {
                let mut s = 0.0;
                for p in 0..5 {
                    for q in 0..2 {
                        let (u, v) = (i as isize - p as isize, j as isize - q as isize);
                        if (0..3).contains(&u) && (0..4).contains(&v) {
                            s += a.at(u as usize, v as usize) * x.at(p, q);
                        }
                    }
                }
                assert!((y.at(i, j) - s).abs() < 1e-12, "({i}, {j}): {} against {s}", y.at(i, j));
            }
        }
    }

    #[test]
    fn lights_make_difference_frames_of_exactly_the_toggles() {
        let s = Simulation {
            scene: 6,
            occluder: 4,
            open: 0.5,
            correlation_rounds: 0,
            frames: 5,
            channels: 1,
            motion: Motion::Lights { per_frame: 2 },
            snr_db: None,
            snr_on: SnrOn::Raw,
            effects: Default::default(),
            seed: 3,
        };
        let sim = s.run().unwrap();
        let grey: Vec<Image> = sim.scene.iter().map(|f| f[0].clone()).collect();
        for d in differences(&grey) {
            assert_eq!(d.data.iter().filter(|v| **v != 0.0).count(), 2);
        }
    }

    #[test]
    fn the_noise_level_gives_the_stated_snr() {
        for on in [SnrOn::Raw, SnrOn::MeanSubtracted, SnrOn::Difference] {
            let s = Simulation {
                scene: 12,
                occluder: 8,
                open: 0.5,
                correlation_rounds: 2,
                frames: 40,
                channels: 1,
                motion: Motion::Blobs {
                    count: 2,
                    radius: 1.5,
                    speed: 1.0,
                },
                snr_db: Some(25.0),
                snr_on: on,
                effects: Default::default(),
                seed: 9,
            };
            let noisy = s.run().unwrap();
            let clean = Simulation {
                snr_db: None,
                ..s.clone()
            }
            .run()
            .unwrap();
            let get = |v: &[Vec<Image>]| -> Vec<Image> {
                let f: Vec<Image> = v.iter().map(|f| f[0].clone()).collect();
                match on {
                    SnrOn::Raw => f,
                    SnrOn::MeanSubtracted => mean_subtracted(&f),
                    SnrOn::Difference => differences(&f),
                }
            };
            let (a, b) = (get(&noisy.video), get(&clean.video));
            let (mut ps, mut pn) = (0.0, 0.0);
            for (x, y) in a.iter().zip(&b) {
                for (u, v) in x.data.iter().zip(&y.data) {
                    ps += v * v;
                    pn += (u - v) * (u - v);
                }
            }
            let db = 10.0 * (ps / pn).log10();
            assert!((db - 25.0).abs() < 0.3, "{on:?}: {db} dB");
        }
    }
}

#[cfg(test)]
mod nearby_tests {
    use super::*;

    #[test]
    fn a_far_scene_is_the_convolution_and_a_near_one_follows_eq_4_5() {
        let a = Image::new(3, 3, vec![1.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0, 1.0, 1.0]).unwrap();
        let mut x = Image::zeros(4, 4);
        x.data[5] = 2.0;
        x.data[14] = 0.5;
        let far = convolve_nearby(&a, &x, 1e9);
        let full = convolve_full(&a, &x);
        let e = far
            .data
            .iter()
            .zip(&full.data)
            .map(|(u, v)| (u - v).abs())
            .fold(0.0, f64::max);
        assert!(e < 1e-12, "{e}");
        // One source at scene pixel (1, 1), occluder cell (0, 0): wall pixel (1, 1). Frame centre
        // 2.5, scene centre 1.5: u = (1 - 2.5) + (1 - 1.5) = -2 on both axes.
        let mut one = Image::zeros(4, 4);
        one.data[5] = 1.0;
        let z = 3.0;
        let y = convolve_nearby(&a, &one, z);
        let want = z.powi(3) / (8.0f64 + z * z).powf(1.5);
        assert!((y.at(1, 1) - want).abs() < 1e-15);
    }
}
