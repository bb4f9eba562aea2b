//! Algorithm 1 (thesis 4.5.5): estimate the occluder by aligning randomly chosen absolute
//! difference frames with the running estimate and taking their running geometric mean.
//!
//! With frames `F[t]` (difference frames `Y_D`, or mean-subtracted `Y_mu` per footnote 1 of
//! 4.5.4; each colour channel of a frame is a frame of its own, footnote 2 of 4.5.5):
//!
//! ```text
//! A_1 = |F[t_1]|
//! for k = 2 .. K:
//!     C[d] = sum_p A_{k-1}[p] |F[t_k]|[p - d]          (cross-correlation, C[0] the centre)
//!     d*   = argmax_d C[d]
//!     S[p] = |F[t_k]|[p - d*]                          (zero outside the frame)
//!     A_k  = A_{k-1}^((k-1)/k) S^(1/k)                  (elementwise)
//! ```
//!
//! The pseudocode leaves choices open; each is a declared [`Readings`] field
//! (docs/conventions.md section 8d): the frames used, how `t_k` is drawn, which shifts the
//! correlation may return, and what a zero does to the geometric mean. Two need no parameter:
//! "a random integer in `[0, T]`" indexes `T` difference frames, so `t_k` is drawn among the
//! frames that exist; and because `S` is zero wherever the shifted frame does not reach, the
//! product vanishes outside the overlap, so "crop the zero-valued entries until it is the same
//! shape as `A_{k-1}`" keeps `A_{k-1}`'s frame, which is what the zero fill already gives.
//!
//! Cost: three real 2D FFTs of the padded size `P >= 2H - 1` per iteration (the running estimate,
//! the new frame and the inverse), planned once and reused; frames are read one at a time.

use super::model::{differences, mean_subtracted, Image};
use super::{bad, BlindError};
use crate::fft;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// Which frames the estimate is built from (4.5.4 and its footnote 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrameKind {
    /// The difference video `Y_D` (Algorithm 1 as printed).
    Difference,
    /// The mean-subtracted video `Y_mu` (footnote 1: better when the scene itself is sparse).
    MeanSubtracted,
}

/// How the frames `t_1, t_2, ..` are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Sampling {
    /// Independent uniform draws (the printed "set t_k to a random integer"): repeats allowed.
    WithReplacement,
    /// A random permutation: no frame twice (needs `K` at most the number of frames).
    WithoutReplacement,
    /// Consecutive frames from a start, as the thesis author's research code ran it.
    Sequential {
        /// The first frame.
        start: usize,
    },
}

/// Which shifts `d` the alignment may choose.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Correlation {
    /// Every shift with any overlap: `|d_r| < H`, `|d_c| < W` (the full correlation).
    Full,
    /// The same-size correlation: `-floor(H/2) <= d_r < H - floor(H/2)` (and so for columns).
    Same,
}

/// What the geometric mean does with zeros.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Zeros {
    /// As printed: `A^((k-1)/k) S^(1/k)`, so a zero anywhere stays zero (absorbing).
    Absorbing,
    /// `exp(((k-1)/k) ln(1 + A) + (1/k) ln(1 + S)) - 1`, the offset form of the research code's
    /// older routine: no value is absorbing.
    OffsetOne,
}

/// The declared readings of Algorithm 1 (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Readings {
    /// Frames used.
    pub frames: FrameKind,
    /// How frames are drawn.
    pub sampling: Sampling,
    /// Shifts allowed.
    pub correlation: Correlation,
    /// Zero handling.
    pub zeros: Zeros,
}

impl Default for Readings {
    /// The pseudocode as printed: difference frames, independent draws, the full correlation,
    /// the plain geometric mean.
    fn default() -> Readings {
        Readings {
            frames: FrameKind::Difference,
            sampling: Sampling::WithReplacement,
            correlation: Correlation::Full,
            zeros: Zeros::Absorbing,
        }
    }
}

/// The outcome of Algorithm 1.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimate {
    /// The final estimate `A_K`, frame-sized.
    pub estimate: Image,
    /// The frames used, in order (indices into the colour-frame list: `t C + c`).
    pub frames: Vec<usize>,
    /// The shift `d*` chosen at each iteration `k >= 2`.
    pub shifts: Vec<(isize, isize)>,
}

/// The frames Algorithm 1 draws from: each channel of each frame of the chosen kind, ordered
/// `t C + c` (`video[t][c]`, every frame the same size).
pub fn colour_frames(video: &[Vec<Image>], kind: FrameKind) -> Result<Vec<Image>, BlindError> {
    let channels = video.first().map_or(0, |f| f.len());
    let Some(first) = video.first().and_then(|f| f.first()) else {
        return Err(BlindError::Video("the video has no frames".into()));
    };
    for (t, f) in video.iter().enumerate() {
        if f.len() != channels || f.iter().any(|c| (c.rows, c.cols) != (first.rows, first.cols)) {
            return Err(BlindError::Video(format!(
                "frame {t} differs in size or channels from frame 0 ({} x {}, {channels} channels)",
                first.rows, first.cols
            )));
        }
    }
    let need = match kind {
        FrameKind::Difference => 2,
        FrameKind::MeanSubtracted => 2,
    };
    if video.len() < need {
        return Err(BlindError::Video(format!(
            "{} frame(s): at least {need} are needed for {} frames",
            video.len(),
            match kind {
                FrameKind::Difference => "difference",
                FrameKind::MeanSubtracted => "mean-subtracted",
            }
        )));
    }
    let per_channel: Vec<Vec<Image>> = (0..channels)
        .map(|c| {
            let grey: Vec<Image> = video.iter().map(|f| f[c].clone()).collect();
            match kind {
                FrameKind::Difference => differences(&grey),
                FrameKind::MeanSubtracted => mean_subtracted(&grey),
            }
        })
        .collect();
    let t = per_channel[0].len();
    Ok((0..t * channels)
        .map(|q| per_channel[q % channels][q / channels].clone())
        .collect())
}

/// The draws `t_1 .. t_K` among `available` frames.
pub fn draws(available: usize, iterations: usize, sampling: Sampling, seed: u64) -> Result<Vec<usize>, BlindError> {
    if available == 0 {
        return Err(BlindError::Video("no frames to draw from".into()));
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    match sampling {
        Sampling::WithReplacement => Ok((0..iterations).map(|_| rng.random_range(0..available)).collect()),
        Sampling::WithoutReplacement => {
            if iterations > available {
                return Err(bad(
                    "iterations",
                    iterations,
                    format!("at most the {available} frames available when drawing without replacement"),
                ));
            }
            let mut all: Vec<usize> = (0..available).collect();
            for i in 0..iterations {
                let j = rng.random_range(i..available);
                all.swap(i, j);
            }
            all.truncate(iterations);
            Ok(all)
        }
        Sampling::Sequential { start } => {
            if start + iterations > available {
                return Err(bad(
                    "iterations",
                    iterations,
                    format!(
                        "at most {} consecutive frames from frame {start} of {available}",
                        available.saturating_sub(start)
                    ),
                ));
            }
            Ok((start..start + iterations).collect())
        }
    }
}

/// Cross-correlation of two same-size nonnegative images by FFT, `C[d] = sum_p A[p] B[p - d]`.
struct Correlator {
    rows: usize,
    cols: usize,
    pad: (usize, usize),
}

impl Correlator {
    fn new(rows: usize, cols: usize) -> Correlator {
        Correlator {
            rows,
            cols,
            pad: (fft::good_size(2 * rows - 1), fft::good_size(2 * cols - 1)),
        }
    }

    /// The padded spectrum of `a / max(a)`: the argmax does not depend on either input's scale,
    /// and dividing first keeps products of values near 1e155 or 1e-200 inside the range.
    fn spectrum(&self, a: &Image) -> Vec<rustfft::num_complex::Complex64> {
        let (p0, p1) = self.pad;
        let top = a.data.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let k = if top > 0.0 { 1.0 / top } else { 1.0 };
        let mut buf = vec![0.0; p0 * p1];
        for r in 0..self.rows {
            for (b, v) in buf[r * p1..r * p1 + self.cols]
                .iter_mut()
                .zip(&a.data[r * self.cols..(r + 1) * self.cols])
            {
                *b = v * k;
            }
        }
        fft::forward_2d_real(&buf, p0, p1, 0..self.rows)
    }

    /// The best shift `d*` among those `corr` allows (the first maximum in row-major order of
    /// `d`, from the most negative shift).
    fn best_shift(&self, a: &Image, b: &Image, corr: Correlation) -> (isize, isize) {
        let (p0, p1) = self.pad;
        let mut fa = self.spectrum(a);
        let fb = self.spectrum(b);
        for (x, y) in fa.iter_mut().zip(&fb) {
            *x *= y.conj();
        }
        let c = fft::inverse_2d_real(&mut fa, p0, p1, 0..p0);
        let (h, w) = (self.rows as isize, self.cols as isize);
        let (rr, cr) = match corr {
            Correlation::Full => ((-(h - 1), h - 1), (-(w - 1), w - 1)),
            Correlation::Same => ((-(h / 2), h - h / 2 - 1), (-(w / 2), w - w / 2 - 1)),
        };
        let mut best = (f64::NEG_INFINITY, (0, 0));
        for dr in rr.0..=rr.1 {
            let row = dr.rem_euclid(p0 as isize) as usize;
            for dc in cr.0..=cr.1 {
                let v = c[row * p1 + dc.rem_euclid(p1 as isize) as usize];
                if v > best.0 {
                    best = (v, (dr, dc));
                }
            }
        }
        best.1
    }
}

/// `S[p] = B[p - d]`, zero where `p - d` leaves the frame.
pub fn shifted(b: &Image, d: (isize, isize)) -> Image {
    let mut out = Image::zeros(b.rows, b.cols);
    for r in 0..b.rows {
        let sr = r as isize - d.0;
        if sr < 0 || sr >= b.rows as isize {
            continue;
        }
        for c in 0..b.cols {
            let sc = c as isize - d.1;
            if sc >= 0 && sc < b.cols as isize {
                out.data[r * b.cols + c] = b.data[sr as usize * b.cols + sc as usize];
            }
        }
    }
    out
}

/// Run Algorithm 1 on `frames` (the colour-frame list, [`colour_frames`]) for `iterations`
/// (`K >= 1`) under `readings`, calling `observe(k, &A_k)` after every iteration (for
/// recovery-against-iterations curves and progress).
pub fn estimate(
    frames: &[Image],
    iterations: usize,
    readings: &Readings,
    seed: u64,
    mut observe: impl FnMut(usize, &Image),
) -> Result<Estimate, BlindError> {
    if iterations == 0 || iterations > 1_000_000 {
        return Err(bad("iterations", iterations, "1 to 1000000 iterations"));
    }
    let Some(first) = frames.first() else {
        return Err(BlindError::Video("no frames to estimate from".into()));
    };
    if let Some(t) = frames.iter().position(|f| (f.rows, f.cols) != (first.rows, first.cols)) {
        return Err(BlindError::Video(format!(
            "colour-frame {t} is {} x {}, frame 0 is {} x {}: every frame must be the same size",
            frames[t].rows, frames[t].cols, first.rows, first.cols
        )));
    }
    if let Some(t) = frames.iter().position(|f| f.data.iter().any(|v| !v.is_finite())) {
        return Err(BlindError::Video(format!(
            "colour-frame {t} holds a value that is not finite"
        )));
    }
    let corr = Correlator::new(first.rows, first.cols);
    // Each iteration costs its grid points plus a fixed overhead worth about 4096 of them.
    let work = iterations as f64 * (corr.pad.0 * corr.pad.1 + 4096) as f64;
    if work > MAX_WORK {
        return Err(bad(
            "iterations",
            iterations,
            format!(
                "at most {} iterations on {} x {} frames (each correlates on a {} x {} grid; the limit is {MAX_WORK:e} grid points in all, 4096 added per iteration)",
                (MAX_WORK / (corr.pad.0 * corr.pad.1 + 4096) as f64) as usize,
                first.rows,
                first.cols,
                corr.pad.0,
                corr.pad.1
            ),
        ));
    }
    if frames.iter().all(|f| f.data.iter().all(|&v| v == 0.0)) {
        return Err(BlindError::Video(
            "every frame Algorithm 1 would use is zero (a static or empty video has no difference frames): the occluder cannot be estimated".into(),
        ));
    }
    let order = draws(frames.len(), iterations, readings.sampling, seed)?;
    let mut a = frames[order[0]].abs();
    observe(1, &a);
    // The running mean is kept in the log domain, L = ln A (ln(1 + A) for offset-one zeros; a
    // zero is -inf, which stays -inf: absorbing), so each pixel costs one ln and one exp.
    type Map = fn(f64) -> f64;
    let (to_log, from_log): (Map, Map) = match readings.zeros {
        Zeros::Absorbing => (f64::ln, f64::exp),
        Zeros::OffsetOne => (f64::ln_1p, f64::exp_m1),
    };
    let mut lg: Vec<f64> = a.data.iter().map(|&v| to_log(v)).collect();
    let mut shifts = Vec::with_capacity(iterations.saturating_sub(1));
    for (i, &t) in order.iter().enumerate().skip(1) {
        use rayon::prelude::*;
        let k = (i + 1) as f64;
        let b = frames[t].abs();
        let d = corr.best_shift(&a, &b, readings.correlation);
        let s = shifted(&b, d);
        let (wa, ws) = ((k - 1.0) / k, 1.0 / k);
        lg.par_chunks_mut(4096)
            .zip(s.data.par_chunks(4096))
            .zip(a.data.par_chunks_mut(4096))
            .for_each(|((l, y), x)| {
                for ((l, &y), x) in l.iter_mut().zip(y).zip(x.iter_mut()) {
                    *l = wa * *l + ws * to_log(y);
                    *x = from_log(*l);
                }
            });
        shifts.push(d);
        observe(i + 1, &a);
    }
    if a.data.iter().all(|&v| v == 0.0) {
        let zero = order.iter().find(|&&t| frames[t].data.iter().all(|&v| v == 0.0));
        return Err(BlindError::Video(match zero {
            Some(t) => format!(
                "the estimate vanished: colour-frame {t}, drawn, is zero everywhere and zeros are absorbing under the printed geometric mean; use the offset-one zeros or a video without static frames"
            ),
            None => "the estimate vanished: the drawn frames' zeros cover every pixel (absorbing under the printed geometric mean); use the offset-one zeros".into(),
        }));
    }
    Ok(Estimate {
        estimate: a,
        frames: order,
        shifts,
    })
}

/// The most work Algorithm 1 may do, in correlation-grid points (iterations times the padded
/// grid plus 4096 for each iteration's fixed cost): about a minute on this kind of machine.
pub const MAX_WORK: f64 = 1.2e9;

/// The `m_r x m_c` window of `estimate` with the largest sum (how the research code extracts the
/// occluder from the frame-sized estimate), with its corner. Ties go to the first in row-major
/// order.
pub fn occluder_window(estimate: &Image, mr: usize, mc: usize) -> Result<(usize, usize, Image), BlindError> {
    if mr == 0 || mc == 0 || mr > estimate.rows || mc > estimate.cols {
        return Err(bad(
            "occluder size",
            format!("{mr} x {mc}"),
            format!(
                "a non-empty window inside the {} x {} estimate",
                estimate.rows, estimate.cols
            ),
        ));
    }
    // Summed-area table.
    let (h, w) = (estimate.rows, estimate.cols);
    let mut s = vec![0.0; (h + 1) * (w + 1)];
    for r in 0..h {
        for c in 0..w {
            s[(r + 1) * (w + 1) + c + 1] =
                estimate.at(r, c) + s[r * (w + 1) + c + 1] + s[(r + 1) * (w + 1) + c] - s[r * (w + 1) + c];
        }
    }
    let mut best = (f64::NEG_INFINITY, 0, 0);
    for r in 0..=h - mr {
        for c in 0..=w - mc {
            let v = s[(r + mr) * (w + 1) + c + mc] - s[r * (w + 1) + c + mc] - s[(r + mr) * (w + 1) + c]
                + s[r * (w + 1) + c];
            if v > best.0 {
                best = (v, r, c);
            }
        }
    }
    Ok((best.1, best.2, estimate.window(best.1, best.2, mr, mc)))
}

/// `1` where `x > mean(x)`, else `0` (the thresholding of 4.5.16's `g(C)`).
pub fn threshold_at_mean(x: &Image) -> Image {
    let m = x.mean();
    Image {
        rows: x.rows,
        cols: x.cols,
        data: x.data.iter().map(|&v| if v > m { 1.0 } else { 0.0 }).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fft_correlation_peak_is_the_direct_sums_peak() {
        let a = Image::new(4, 5, (0..20).map(|k| ((k * 13) % 7) as f64).collect()).unwrap();
        let b = Image::new(4, 5, (0..20).map(|k| ((k * 5 + 3) % 11) as f64).collect()).unwrap();
        let corr = Correlator::new(4, 5);
        for mode in [Correlation::Full, Correlation::Same] {
            let got = corr.best_shift(&a, &b, mode);
            let (rr, cr) = match mode {
                Correlation::Full => ((-3isize, 3isize), (-4isize, 4isize)),
                Correlation::Same => ((-2, 1), (-2, 2)),
            };
            let mut best = (f64::NEG_INFINITY, (0, 0));
            for dr in rr.0..=rr.1 {
                for dc in cr.0..=cr.1 {
                    let s = shifted(&b, (dr, dc));
                    let v: f64 = a.data.iter().zip(&s.data).map(|(x, y)| x * y).sum();
                    if v > best.0 + 1e-9 {
                        best = (v, (dr, dc));
                    }
                }
            }
            assert_eq!(got, best.1, "{mode:?}");
        }
    }

    #[test]
    fn draws_follow_their_reading() {
        let w = draws(10, 10, Sampling::WithoutReplacement, 4).unwrap();
        let mut s = w.clone();
        s.sort();
        assert_eq!(s, (0..10).collect::<Vec<_>>());
        assert_eq!(
            draws(10, 3, Sampling::Sequential { start: 6 }, 0).unwrap(),
            vec![6, 7, 8]
        );
        assert!(draws(10, 11, Sampling::WithoutReplacement, 0).is_err());
        assert!(draws(10, 50, Sampling::WithReplacement, 0)
            .unwrap()
            .iter()
            .all(|&t| t < 10));
    }

    #[test]
    fn the_window_of_largest_sum_is_found() {
        let mut e = Image::zeros(6, 7);
        for (r, c) in [(2, 3), (3, 4), (2, 4)] {
            e.data[r * 7 + c] = 1.0;
        }
        let (r, c, _) = occluder_window(&e, 2, 2).unwrap();
        assert_eq!((r, c), (2, 3));
    }
}
