//! The corner (edge) camera (thesis 4.1; Bouman et al. 2017): a vertical wall edge occludes a
//! hidden scene, and the floor beside it records the scene integrated over angle.
//!
//! **Forward model** (derived from the geometry of [`super::corner_error`]: a floor point at
//! angle `phi` from the ray that sees none of the hidden scene sees exactly the hidden angles
//! below `phi`; a far scene reaches every point of one ray alike, the radial "dimension of
//! constancy" of thesis 3.20). With the hidden scene's angular radiance piecewise constant on
//! `M` bins of width `delta = (pi/2) / M` (bin `j` covers `[j delta, (j+1) delta)`, `x_j` the
//! light of that bin), floor pixel `p` at angle `phi_p` receives
//!
//! `y_p = rho_p (b_p + sum_j A_pj x_j) + noise`, `A_pj = clamp((phi_p - j delta) / delta, 0, 1)`,
//!
//! with the floor albedo `rho_p` (multiplicative) and nuisance light `b_p` (additive) as
//! declared effects ([`Effects`]), each off unless a scene asks for it.
//!
//! **Reconstruction** as the thesis describes it (4.1.3-4.1.4) in Bouman et al.'s estimator:
//!
//! 1. subtract the temporal mean frame from every frame;
//! 2. average the floor over `K` wedges around the corner (wedge `k`: pixels with `phi_p` in
//!    its angular range, `N_k` of them): `z_k = mean_(p in k) y_p`, whose noise variance is
//!    `lambda / N_k` for pixel noise variance `lambda`;
//! 3. the MAP estimate under an L2 prior of variance `sigma_p^2` on the angular gradient, the
//!    unknown including a constant term `v` (light not from the scene, and what the mean frame
//!    leaves): `[v; x] = (A_w^T W A_w + P)^-1 A_w^T W z` with `A_w = [1, A_bar]` (`A_bar` the
//!    wedge means of `A`), `W = diag(N_k / lambda)`, `P = D^T D / sigma_p^2` on `x` (`D` the first
//!    differences), nothing on `v`.
//!
//! The matrix `G = (A_w^T W A_w + P)^-1 A_w^T W` is the estimation gain (Fig 4-4, on wedges).

use nalgebra::{DMatrix, DVector};
use std::f64::consts::FRAC_PI_2;

/// Why a corner-camera computation was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CornerError {
    /// A geometry or parameter outside its accepted range.
    #[error("{name} = {value}: {accepted}")]
    Parameter {
        /// The parameter.
        name: &'static str,
        /// Its value, as given.
        value: String,
        /// What would be accepted.
        accepted: String,
    },
    /// A video that cannot be reconstructed.
    #[error("{0}")]
    Video(String),
}

fn bad(name: &'static str, value: impl std::fmt::Display, accepted: impl Into<String>) -> CornerError {
    CornerError::Parameter {
        name,
        value: value.to_string(),
        accepted: accepted.into(),
    }
}

/// Where the corner is in a floor image and which quarter disc around it is the floor.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Floor {
    /// Image height in pixels.
    pub rows: usize,
    /// Image width in pixels.
    pub cols: usize,
    /// The corner in pixel coordinates `(column, row)` (pixel centres at integers).
    pub corner: (f64, f64),
    /// Radius of the floor region in pixels.
    pub radius: f64,
    /// Image direction of the `phi = 0` ray, degrees counterclockwise from the `+column` axis
    /// with rows growing downwards (so 90 points up the image); the floor is the quarter disc
    /// from it counterclockwise to `axis + 90`.
    pub axis_degrees: f64,
}

impl Floor {
    /// Check that the corner lies inside the frame and the radius is positive and finite.
    pub fn validate(&self) -> Result<(), CornerError> {
        if self.rows == 0 || self.cols == 0 {
            return Err(bad(
                "frame",
                format!("{} x {}", self.rows, self.cols),
                "a frame of at least 1 x 1 pixels",
            ));
        }
        let (c, r) = self.corner;
        if !(c >= 0.0 && c <= (self.cols - 1) as f64) {
            return Err(bad(
                "corner column",
                crate::display::num(c),
                format!("within the frame's columns 0..{}", self.cols - 1),
            ));
        }
        if !(r >= 0.0 && r <= (self.rows - 1) as f64) {
            return Err(bad(
                "corner row",
                crate::display::num(r),
                format!("within the frame's rows 0..{}", self.rows - 1),
            ));
        }
        if !(self.radius > 0.0 && self.radius.is_finite()) {
            return Err(bad(
                "radius",
                crate::display::num(self.radius),
                "a positive, finite number of pixels",
            ));
        }
        if self.axis_degrees.is_nan() || self.axis_degrees.abs() > 3600.0 {
            return Err(bad(
                "axis",
                crate::display::num(self.axis_degrees),
                "an angle in degrees within -3600 to 3600",
            ));
        }
        Ok(())
    }

    /// The floor angle `phi in [0, pi/2]` of pixel `(row, col)`, or `None` outside the quarter
    /// disc (or at the corner itself).
    pub fn angle(&self, row: usize, col: usize) -> Option<f64> {
        let (u, v) = (col as f64 - self.corner.0, self.corner.1 - row as f64);
        let d = (u * u + v * v).sqrt();
        if d == 0.0 || d > self.radius {
            return None;
        }
        let a = v.atan2(u) - self.axis_degrees.to_radians();
        let phi = a.rem_euclid(std::f64::consts::TAU);
        (phi <= FRAC_PI_2).then_some(phi)
    }

    /// `(pixel index, phi)` of every floor pixel, row-major.
    pub fn pixels(&self) -> Vec<(usize, f64)> {
        let mut out = vec![];
        for row in 0..self.rows {
            for col in 0..self.cols {
                if let Some(phi) = self.angle(row, col) {
                    out.push((row * self.cols + col, phi));
                }
            }
        }
        out
    }
}

/// The visibility row of a floor point at angle `phi` for `m` scene bins:
/// `A_j = clamp((phi - j delta) / delta, 0, 1)`, `delta = (pi/2) / m`.
pub fn visibility_row(phi: f64, m: usize) -> Vec<f64> {
    let delta = FRAC_PI_2 / m as f64;
    (0..m)
        .map(|j| ((phi - j as f64 * delta) / delta).clamp(0.0, 1.0))
        .collect()
}

/// The forward matrix `A` (floor pixels x scene bins) of [`visibility_row`]s, with the pixel
/// indices of its rows.
pub fn forward_matrix(floor: &Floor, m: usize) -> (Vec<usize>, DMatrix<f64>) {
    let px = floor.pixels();
    let a = DMatrix::from_fn(px.len(), m, |i, j| visibility_row(px[i].1, m)[j]);
    (px.iter().map(|p| p.0).collect(), a)
}

/// The nuisance effects a scene may declare (thesis 4.1.3): each is off at its default.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Effects {
    /// Nuisance light: `b_p = ambient (1 + ambient_gradient u_p / radius)`, `u_p` the pixel's
    /// column offset from the corner (a floor lit unevenly).
    #[serde(default)]
    pub ambient: f64,
    /// See `ambient`.
    #[serde(default)]
    pub ambient_gradient: f64,
    /// Floor albedo `rho_p = 1 + albedo_contrast q_p` with `q_p` a seeded checkerboard of
    /// `albedo_tile`-pixel tiles taking `+1` and `-1` (a patterned floor); `0` is a uniform floor.
    #[serde(default)]
    pub albedo_contrast: f64,
    /// Tile size of the albedo pattern, pixels.
    #[serde(default = "default_tile")]
    pub albedo_tile: usize,
    /// Standard deviation of independent Gaussian pixel noise.
    #[serde(default)]
    pub noise: f64,
}

fn default_tile() -> usize {
    4
}

impl Default for Effects {
    fn default() -> Self {
        Effects {
            ambient: 0.0,
            ambient_gradient: 0.0,
            albedo_contrast: 0.0,
            albedo_tile: default_tile(),
            noise: 0.0,
        }
    }
}

impl Effects {
    /// Refuse a negative noise, an albedo that could go negative, or a zero tile.
    pub fn validate(&self) -> Result<(), CornerError> {
        if !(self.noise >= 0.0 && self.noise.is_finite()) {
            return Err(bad(
                "noise",
                crate::display::num(self.noise),
                "a finite standard deviation >= 0",
            ));
        }
        if !(self.albedo_contrast >= 0.0 && self.albedo_contrast < 1.0) {
            return Err(bad(
                "albedo_contrast",
                crate::display::num(self.albedo_contrast),
                "in [0, 1) (the albedo 1 +- contrast stays positive)",
            ));
        }
        if self.albedo_tile == 0 {
            return Err(bad("albedo_tile", 0, "at least 1 pixel"));
        }
        for (name, v) in [("ambient", self.ambient), ("ambient_gradient", self.ambient_gradient)] {
            if !v.is_finite() {
                return Err(bad(name, crate::display::num(v), "a finite number"));
            }
        }
        Ok(())
    }
}

/// Simulate a floor video (`T` frames of `rows x cols`, row-major, frame after frame) of a
/// hidden scene given as `T` rows of `m` bin values (the forward model of the module docs).
/// Pixels outside the floor quarter disc show the nuisance light only. `seed` fixes the albedo
/// pattern and the noise.
pub fn simulate(floor: &Floor, scene: &[Vec<f64>], effects: &Effects, seed: u64) -> Result<Vec<f64>, CornerError> {
    use rand::{RngExt, SeedableRng};
    floor.validate()?;
    effects.validate()?;
    let m = scene.first().map_or(0, |s| s.len());
    if m < 2 || scene.iter().any(|s| s.len() != m) {
        return Err(bad(
            "scene",
            format!("{} frames", scene.len()),
            "at least one frame, every frame the same number (>= 2) of angular bins",
        ));
    }
    if let Some((t, _)) = scene.iter().enumerate().find(|(_, s)| s.iter().any(|x| !x.is_finite())) {
        return Err(bad("scene", format!("frame {t}"), "finite bin values"));
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let (rows, cols) = (floor.rows, floor.cols);
    let tiles_r = rows.div_ceil(effects.albedo_tile);
    let tiles_c = cols.div_ceil(effects.albedo_tile);
    let signs: Vec<f64> = (0..tiles_r * tiles_c)
        .map(|_| if rng.random_bool(0.5) { 1.0 } else { -1.0 })
        .collect();
    let mut base = vec![0.0; rows * cols];
    let mut albedo = vec![1.0; rows * cols];
    for row in 0..rows {
        for col in 0..cols {
            let at = row * cols + col;
            let u = col as f64 - floor.corner.0;
            base[at] = effects.ambient * (1.0 + effects.ambient_gradient * u / floor.radius);
            let tile = (row / effects.albedo_tile) * tiles_c + col / effects.albedo_tile;
            albedo[at] = 1.0 + effects.albedo_contrast * signs[tile];
        }
    }
    let px = floor.pixels();
    let delta = FRAC_PI_2 / m as f64;
    let mut video = Vec::with_capacity(scene.len() * rows * cols);
    let mut prefix = vec![0.0; m + 1];
    for frame in scene {
        // sum_j A_pj x_j = (x_0 + ... + x_(b-1)) + f x_b with b = floor(phi / delta), f the
        // fractional part: one prefix sum per frame instead of a visibility row per pixel.
        for j in 0..m {
            prefix[j + 1] = prefix[j] + frame[j];
        }
        let mut img = base.clone();
        for &(at, phi) in &px {
            let b = ((phi / delta) as usize).min(m);
            let f = if b < m { (phi - b as f64 * delta) / delta } else { 0.0 };
            img[at] += prefix[b] + if b < m { f * frame[b] } else { 0.0 };
        }
        for (v, r) in img.iter_mut().zip(&albedo) {
            *v *= r;
            if effects.noise > 0.0 {
                *v += effects.noise * rng.sample::<f64, _>(rand_distr::StandardNormal);
            }
        }
        video.extend(img);
    }
    if let Some(at) = video.iter().position(|v| !v.is_finite()) {
        return Err(CornerError::Video(format!(
            "the simulated frame {} overflows (pixel value {}): scene values, nuisance light and noise must stay well inside the floating-point range",
            at / (rows * cols),
            crate::display::num(video[at])
        )));
    }
    Ok(video)
}

/// The reconstruction's settings (module docs): `wedges` (`K`), `bins` (`M`), the pixel noise
/// variance `lambda` and the gradient prior's variance `sigma_p^2`. `None` is no prior: the
/// weighted least-squares estimate without the constant term (the mean frame is subtracted),
/// which needs at least `M` populated wedges ([`Estimator::new`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    /// Number of wedges the floor is averaged over.
    pub wedges: usize,
    /// Number of angular bins of the reconstruction.
    pub bins: usize,
    /// Pixel noise variance `lambda`.
    pub noise_variance: f64,
    /// Prior variance `sigma_p^2` of the angular gradient; `None` for no prior.
    pub prior_variance: Option<f64>,
}

/// The most bins (and wedges) a reconstruction takes: the gain costs about `M^2 K` operations
/// and `M K` values (1024: about 1e9 operations, a second or two).
pub const MAX_BINS: usize = 1024;

/// The wedge-averaged MAP estimator of a floor geometry (module docs).
#[derive(Debug, Clone)]
pub struct Estimator {
    /// The floor.
    pub floor: Floor,
    /// The settings.
    pub settings: Settings,
    /// Wedge of every floor pixel: `(pixel index, wedge)`.
    pub membership: Vec<(usize, usize)>,
    /// Pixels per wedge, `N_k`.
    pub counts: Vec<usize>,
    /// The gain `G` (`M + 1` rows: `v` first, then the bins; one column per wedge).
    pub gain: DMatrix<f64>,
}

impl Estimator {
    /// Build the gain. Wedges without pixels carry no weight. Without a prior, the constant term
    /// is dropped (the mean frame is already subtracted) and `A_bar^T W A_bar` must be invertible.
    pub fn new(floor: &Floor, settings: Settings) -> Result<Estimator, CornerError> {
        floor.validate()?;
        let (k, m) = (settings.wedges, settings.bins);
        if !(2..=MAX_BINS).contains(&m) {
            return Err(bad("bins", m, format!("2 to {MAX_BINS}")));
        }
        if !(2..=MAX_BINS).contains(&k) {
            return Err(bad("wedges", k, format!("2 to {MAX_BINS}")));
        }
        if !(settings.noise_variance > 0.0 && settings.noise_variance.is_finite()) {
            return Err(bad(
                "noise_variance",
                crate::display::num(settings.noise_variance),
                "a positive, finite variance",
            ));
        }
        if let Some(p) = settings.prior_variance {
            if !(p > 0.0 && p.is_finite()) {
                return Err(bad(
                    "prior_variance",
                    crate::display::num(p),
                    "a positive, finite variance (or none for no prior)",
                ));
            }
        }
        let px = floor.pixels();
        if px.is_empty() {
            return Err(CornerError::Video(format!(
                "the floor quarter disc of radius {} around the corner ({}, {}) holds no pixel of the {} x {} frame",
                floor.radius, floor.corner.0, floor.corner.1, floor.rows, floor.cols
            )));
        }
        let width = FRAC_PI_2 / k as f64;
        let mut counts = vec![0usize; k];
        let mut abar = DMatrix::<f64>::zeros(k, m);
        let mut membership = Vec::with_capacity(px.len());
        for &(at, phi) in &px {
            let w = ((phi / width) as usize).min(k - 1);
            counts[w] += 1;
            membership.push((at, w));
            for (j, a) in visibility_row(phi, m).into_iter().enumerate() {
                abar[(w, j)] += a;
            }
        }
        for w in 0..k {
            if counts[w] > 0 {
                for j in 0..m {
                    abar[(w, j)] /= counts[w] as f64;
                }
            }
        }
        let weights: Vec<f64> = counts.iter().map(|&c| c as f64 / settings.noise_variance).collect();
        let gain = match settings.prior_variance {
            Some(pv) => {
                let mut aw = DMatrix::<f64>::zeros(k, m + 1);
                for w in 0..k {
                    aw[(w, 0)] = 1.0;
                    for j in 0..m {
                        aw[(w, j + 1)] = abar[(w, j)];
                    }
                }
                let wa = DMatrix::from_fn(k, m + 1, |w, j| weights[w] * aw[(w, j)]);
                let mut h = aw.transpose() * &wa;
                for j in 1..m {
                    // D^T D / sigma_p^2 on the bins: first differences x_(j+1) - x_j.
                    let (a, b) = (j, j + 1);
                    h[(a, a)] += 1.0 / pv;
                    h[(b, b)] += 1.0 / pv;
                    h[(a, b)] -= 1.0 / pv;
                    h[(b, a)] -= 1.0 / pv;
                }
                let chol = nalgebra::Cholesky::new(h).ok_or_else(|| {
                    CornerError::Video(format!(
                        "the MAP normal matrix is not positive definite: with {} of {k} wedges populated, a noise variance of {} and a prior variance of {}, the data and the prior are too far apart in scale (or too few wedges hold pixels)",
                        counts.iter().filter(|&&c| c > 0).count(),
                        crate::display::num(settings.noise_variance),
                        crate::display::num(pv)
                    ))
                })?;
                chol.solve(&wa.transpose())
            }
            None => {
                let wa = DMatrix::from_fn(k, m, |w, j| weights[w] * abar[(w, j)]);
                let h = abar.transpose() * &wa;
                let chol = nalgebra::Cholesky::new(h).ok_or_else(|| {
                    CornerError::Video(format!(
                        "without a prior the {m} bins need at least {m} populated wedges with independent averages; {} of {k} wedges hold pixels",
                        counts.iter().filter(|&&c| c > 0).count()
                    ))
                })?;
                let g = chol.solve(&wa.transpose());
                let mut full = DMatrix::<f64>::zeros(m + 1, k);
                full.rows_mut(1, m).copy_from(&g);
                full
            }
        };
        Ok(Estimator {
            floor: *floor,
            settings,
            membership,
            counts,
            gain,
        })
    }

    /// The wedge averages `z_k` of one frame (`rows x cols`, row-major); empty wedges give 0.
    pub fn wedge_means(&self, frame: &[f64]) -> DVector<f64> {
        let mut z = DVector::<f64>::zeros(self.settings.wedges);
        for &(at, w) in &self.membership {
            z[w] += frame[at];
        }
        for (w, &c) in self.counts.iter().enumerate() {
            if c > 0 {
                z[w] /= c as f64;
            }
        }
        z
    }

    /// Reconstruct a video (`frames` frames, row-major, frame after frame): subtract the mean
    /// frame, average over wedges, apply the gain; returns `frames` rows of the `M` bins (the
    /// constant term dropped). `progress` is called with the number of frames done.
    pub fn reconstruct(
        &self,
        video: &[f64],
        frames: usize,
        mut progress: impl FnMut(usize),
    ) -> Result<Vec<Vec<f64>>, CornerError> {
        let size = self.floor.rows * self.floor.cols;
        if frames == 0 || video.len() != frames * size {
            return Err(CornerError::Video(format!(
                "{} values do not make {frames} frames of {} x {}",
                video.len(),
                self.floor.rows,
                self.floor.cols
            )));
        }
        if let Some(bad_at) = video.iter().position(|v| !v.is_finite()) {
            let (t, p) = (bad_at / size, bad_at % size);
            return Err(CornerError::Video(format!(
                "frame {t}, pixel (row {}, column {}) is {}: every pixel must be a finite number",
                p / self.floor.cols,
                p % self.floor.cols,
                video[bad_at]
            )));
        }
        let mut mean = vec![0.0; size];
        for f in video.chunks(size) {
            for (m, v) in mean.iter_mut().zip(f) {
                *m += v;
            }
        }
        mean.iter_mut().for_each(|m| *m /= frames as f64);
        let mut out = Vec::with_capacity(frames);
        let mut frame = vec![0.0; size];
        for (t, f) in video.chunks(size).enumerate() {
            for ((d, v), m) in frame.iter_mut().zip(f).zip(&mean) {
                *d = v - m;
            }
            let x = &self.gain * self.wedge_means(&frame);
            if x.iter().any(|v| !v.is_finite()) {
                return Err(CornerError::Video(format!(
                    "frame {t}'s reconstruction overflows: the video's values (up to {}) are too large to average; rescale the video",
                    crate::display::num(video.iter().fold(0.0f64, |a, v| a.max(v.abs())))
                )));
            }
            out.push(x.iter().skip(1).cloned().collect());
            progress(t + 1);
        }
        Ok(out)
    }

    /// The variance of the derivative estimate `z_(j+1) - z_j` (the difference of adjacent wedge
    /// means, the reconstruction "by taking the derivative" of thesis 4.1.1) under independent
    /// pixel noise of variance `lambda`: `lambda (1 / N_j + 1 / N_(j+1))`, exactly.
    pub fn difference_variance(&self, j: usize) -> f64 {
        self.settings.noise_variance * (1.0 / self.counts[j] as f64 + 1.0 / self.counts[j + 1] as f64)
    }

    /// The exact covariance of the reconstructed bins under independent pixel noise of variance
    /// `lambda`: `G diag(lambda / N_k) G^T` restricted to the bins (the mean-frame subtraction
    /// over many frames is ignored: it scales this by `1 - 1/T`).
    pub fn bin_variances(&self) -> Vec<f64> {
        let m = self.settings.bins;
        (1..=m)
            .map(|j| {
                (0..self.settings.wedges)
                    .filter(|&w| self.counts[w] > 0)
                    .map(|w| self.gain[(j, w)].powi(2) * self.settings.noise_variance / self.counts[w] as f64)
                    .sum()
            })
            .collect()
    }
}

/// A hidden scene with one moving subject (the thesis' Figs 4-5, 4-6): `frames` rows of `m`
/// bins, a constant `background` plus a Gaussian bump of `width` bins and height `amplitude`
/// whose centre moves linearly from 20% to 80% of the angular range.
pub fn moving_subject(m: usize, frames: usize, width: f64, amplitude: f64, background: f64) -> Vec<Vec<f64>> {
    (0..frames)
        .map(|t| {
            let f = if frames > 1 {
                t as f64 / (frames - 1) as f64
            } else {
                0.5
            };
            let centre = (0.2 + 0.6 * f) * m as f64;
            (0..m)
                .map(|j| background + amplitude * (-0.5 * ((j as f64 + 0.5 - centre) / width).powi(2)).exp())
                .collect()
        })
        .collect()
}

/// The blur a gain row is compared with ([`derivative_fit`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Blur {
    /// The smoothing kernel of the gradient prior itself. In the continuum, with the wedge data
    /// `z` the cumulative scene `zeta` plus noise, the MAP estimate smooths `z` by
    /// `(1 + l^4 d^4/du^4)^-1` (the gradient of the scene is the second derivative of `zeta`,
    /// so the prior penalises `|zeta''|^2`; `l^4 = lambda / (N sigma_p^2)` in bins) and then
    /// differentiates. The kernel of `1 / (1 + l^4 w^4)` is
    /// `h(u) ~ e^(-a|u|) (cos(a u) + sin(a|u|))`, `a = 1 / (sqrt(2) l)`, so the gain row is
    /// `h'(u) ~ -sign(u) e^(-a|u|) sin(a|u|)`.
    Prior,
    /// A Gaussian blur: `psi(u) = -u e^(-u^2 / 2)`.
    Gaussian,
    /// No derivative: a Gaussian bump `e^(-u^2 / 2)`, the shape of a gain that only blurs (a
    /// pinhole-like camera's), as the contrast the claim is measured against.
    Bump,
}

impl Blur {
    /// The blurred derivative's shape at `u` (in units of its width).
    pub fn psi(self, u: f64) -> f64 {
        match self {
            Blur::Prior => -u.signum() * (-u.abs()).exp() * u.abs().sin(),
            Blur::Gaussian => -u * (-0.5 * u * u).exp(),
            Blur::Bump => (-0.5 * u * u).exp(),
        }
    }
}

/// How close a gain row is to a blurred angular derivative: the best least-squares fit of
/// `c psi((k - mu) / l)` ([`Blur::psi`]) over a grid of centres `mu` (steps of 1/20 wedge within
/// 3 wedges of the bin) and widths `l` (96 log-spaced widths from 0.3 to 0.3 K).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DerivativeFit {
    /// The bin (row of the gain).
    pub bin: usize,
    /// `|g - c psi| / |g|` at the best fit.
    pub residual: f64,
    /// The best width, in wedges.
    pub width: f64,
    /// The best centre, in wedges.
    pub centre: f64,
}

/// [`DerivativeFit`] of gain row `bin` (`0..M`, the constant term excluded) under `blur`.
pub fn derivative_fit(est: &Estimator, bin: usize, blur: Blur) -> DerivativeFit {
    let k = est.settings.wedges;
    let g: Vec<f64> = (0..k).map(|w| est.gain[(bin + 1, w)]).collect();
    let gg: f64 = g.iter().map(|x| x * x).sum();
    let scale = k as f64 / est.settings.bins as f64;
    let mut best = DerivativeFit {
        bin,
        residual: 1.0,
        width: f64::NAN,
        centre: f64::NAN,
    };
    for wi in 0..96 {
        let l = 0.3 * (k as f64).powf(wi as f64 / 95.0);
        for ci in -60..=60 {
            let mu = (bin as f64 + 0.5) * scale + ci as f64 / 20.0;
            let (mut gp, mut pp) = (0.0, 0.0);
            for (w, &gw) in g.iter().enumerate() {
                let psi = blur.psi((w as f64 + 0.5 - mu) / l);
                gp += gw * psi;
                pp += psi * psi;
            }
            if pp > 0.0 && gg > 0.0 {
                let res = ((gg - gp * gp / pp).max(0.0) / gg).sqrt();
                if res < best.residual {
                    best = DerivativeFit {
                        bin,
                        residual: res,
                        width: l,
                        centre: mu,
                    };
                }
            }
        }
    }
    best
}

/// Nuisance light against albedo (thesis 4.1.3): the relative change the effect makes to the
/// reconstruction of a noiseless video, and, for albedo, how much of that change the per-wedge
/// form explains: with wedge mean albedo `rho_k`, the mean-subtracted wedge data become
/// `rho_k z_k` (plus the within-wedge covariance of albedo and light), so the predicted residual
/// is `G diag(rho_k - 1) z`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct NuisanceResidual {
    /// `|x_effect - x_clean| / |x_clean|` over the whole video.
    pub relative: f64,
    /// `1 - |residual - predicted| / |residual|` for the per-wedge albedo form (NaN without albedo).
    pub explained: f64,
}

/// [`NuisanceResidual`] of `effects` (noise must be 0) on `scene` under the estimator.
pub fn nuisance_residual(
    est: &Estimator,
    scene: &[Vec<f64>],
    effects: &Effects,
    seed: u64,
) -> Result<NuisanceResidual, CornerError> {
    if effects.noise != 0.0 {
        return Err(bad(
            "noise",
            crate::display::num(effects.noise),
            "0: the residual of a nuisance is measured noiselessly",
        ));
    }
    let frames = scene.len();
    let clean = simulate(&est.floor, scene, &Effects::default(), seed)?;
    let dirty = simulate(&est.floor, scene, effects, seed)?;
    let xc = est.reconstruct(&clean, frames, |_| {})?;
    let xd = est.reconstruct(&dirty, frames, |_| {})?;
    let norm = |a: &[Vec<f64>]| a.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
    let diff: Vec<Vec<f64>> = xd
        .iter()
        .zip(&xc)
        .map(|(a, b)| a.iter().zip(b).map(|(p, q)| p - q).collect())
        .collect();
    let relative = norm(&diff) / norm(&xc).max(f64::MIN_POSITIVE);
    let explained = if effects.albedo_contrast > 0.0 {
        // The albedo field alone: a video of a uniform unit floor light with the effect on.
        let unit = vec![vec![0.0; scene[0].len()]];
        let only = Effects {
            ambient: 1.0,
            ambient_gradient: 0.0,
            noise: 0.0,
            ..*effects
        };
        let albedo = simulate(&est.floor, &unit, &only, seed)?;
        let rho = est.wedge_means(&albedo);
        let size = est.floor.rows * est.floor.cols;
        let mut mean = vec![0.0; size];
        for f in clean.chunks(size) {
            mean.iter_mut().zip(f).for_each(|(m, v)| *m += v / frames as f64);
        }
        let mut err2 = 0.0;
        let mut res2 = 0.0;
        for (t, f) in clean.chunks(size).enumerate() {
            let centred: Vec<f64> = f.iter().zip(&mean).map(|(v, m)| v - m).collect();
            let z = est.wedge_means(&centred);
            let scaled = DVector::from_iterator(z.len(), z.iter().zip(rho.iter()).map(|(zk, rk)| zk * (rk - 1.0)));
            let predicted = &est.gain * scaled;
            for j in 0..est.settings.bins {
                err2 += (diff[t][j] - predicted[j + 1]).powi(2);
                res2 += diff[t][j].powi(2);
            }
        }
        1.0 - (err2 / res2.max(f64::MIN_POSITIVE)).sqrt()
    } else {
        f64::NAN
    };
    Ok(NuisanceResidual { relative, explained })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn floor(radius: f64) -> Floor {
        Floor {
            rows: 80,
            cols: 80,
            corner: (10.0, 70.0),
            radius,
            axis_degrees: 0.0,
        }
    }

    #[test]
    fn visibility_matches_direct_integration() {
        // A_pj is the integral over bin j of the indicator alpha < phi_p, in units of the bin:
        // against a 100000-point midpoint rule of the indicator itself.
        let m = 7;
        let delta = FRAC_PI_2 / m as f64;
        for &phi in &[0.0, 0.1, delta, 0.5, 1.0, 1.3, FRAC_PI_2] {
            let row = visibility_row(phi, m);
            for (j, &a) in row.iter().enumerate() {
                let n = 100_000;
                let hits = (0..n)
                    .filter(|&i| (j as f64 + (i as f64 + 0.5) / n as f64) * delta < phi)
                    .count();
                assert!((a - hits as f64 / n as f64).abs() < 2e-5, "phi {phi} bin {j}: {a}");
            }
        }
    }

    #[test]
    fn simulation_equals_the_dense_forward_matrix() {
        let f = floor(40.0);
        let scene = vec![vec![0.0, 1.0, 3.0, 0.5, 2.0], vec![1.0, 1.0, 0.0, 0.0, 4.0]];
        let video = simulate(&f, &scene, &Effects::default(), 1).unwrap();
        let (idx, a) = forward_matrix(&f, 5);
        for (t, s) in scene.iter().enumerate() {
            let y = &a * DVector::from_column_slice(s);
            for (i, &at) in idx.iter().enumerate() {
                assert!((video[t * 6400 + at] - y[i]).abs() < 1e-12);
            }
        }
        // Pixels beyond the radius or outside the quarter see nothing.
        assert_eq!(video[0], 0.0);
    }

    #[test]
    fn unregularised_reconstruction_recovers_a_piecewise_constant_scene() {
        // Noiseless, no nuisance: with M bins and M wedges the wedge means determine the bins
        // up to the mean frame, so the reconstruction equals the scene minus its temporal mean.
        let f = floor(60.0);
        let m = 6;
        let scene: Vec<Vec<f64>> = (0..5)
            .map(|t| (0..m).map(|j| ((t * 3 + j * 5) % 7) as f64).collect())
            .collect();
        let video = simulate(&f, &scene, &Effects::default(), 2).unwrap();
        let est = Estimator::new(
            &f,
            Settings {
                wedges: m,
                bins: m,
                noise_variance: 1.0,
                prior_variance: None,
            },
        )
        .unwrap();
        let rec = est.reconstruct(&video, 5, |_| {}).unwrap();
        for j in 0..m {
            let mean: f64 = scene.iter().map(|s| s[j]).sum::<f64>() / 5.0;
            for t in 0..5 {
                assert!(
                    (rec[t][j] - (scene[t][j] - mean)).abs() < 1e-9,
                    "t {t} bin {j}: {} vs {}",
                    rec[t][j],
                    scene[t][j] - mean
                );
            }
        }
    }

    #[test]
    fn bad_geometry_and_videos_are_refused_by_name() {
        let mut f = floor(30.0);
        f.corner = (200.0, 5.0);
        let e = Estimator::new(
            &f,
            Settings {
                wedges: 10,
                bins: 10,
                noise_variance: 1.0,
                prior_variance: Some(1.0),
            },
        )
        .unwrap_err();
        assert!(e.to_string().contains("corner column"), "{e}");
        let f = floor(30.0);
        let est = Estimator::new(
            &f,
            Settings {
                wedges: 10,
                bins: 10,
                noise_variance: 1.0,
                prior_variance: Some(1.0),
            },
        )
        .unwrap();
        let mut video = vec![0.0; 2 * 6400];
        video[6400 + 81] = f64::NAN;
        let e = est.reconstruct(&video, 2, |_| {}).unwrap_err();
        assert!(e.to_string().contains("frame 1, pixel (row 1, column 1)"), "{e}");
        assert!(est.reconstruct(&video[..100], 2, |_| {}).is_err());
    }
}
