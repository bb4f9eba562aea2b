//! Scene priors and samples for the simulator (thesis 1.4.2): stationary Gaussian scenes
//! `x = mu + F^{-1} (sqrt(d) . F w)`, `w` white, whose covariance is exactly the circulant
//! `Q = F* diag(d) F` the information engine uses; 2D scenes use `d_kl = d_k d_l`.
//!
//! Discretisation scaling (so that one continuous scene and noise are represented at any
//! pixel counts): scene pixel variance `theta n_s / n`, observation noise variance
//! `(W + p J) n_o / n^2`, operator entries `1/n_s`. At `n_s = n_o = n` these are the
//! information engine's per-pixel conventions (`d = theta`, `sigma^2 = (W + pJ)/n`).

use super::scene::{PriorKind, SceneError};
use crate::fft;
use crate::info::model::{DecayExponent, DecayNormaliser, Prior};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rustfft::num_complex::Complex64;

/// `len` independent N(0, 1) values (rand_distr's ziggurat sampler on the ChaCha stream).
fn standard_normal(rng: &mut ChaCha8Rng, len: usize) -> Vec<f64> {
    use rand::RngExt;
    (0..len)
        .map(|_| rng.sample::<f64, _>(rand_distr::StandardNormal))
        .collect()
}

/// The scene's prior: a 1D spectrum shape (scaled by `variance`) and a mean.
#[derive(Debug, Clone)]
pub struct ScenePrior {
    /// IID or exponential decay (`u_k = 2k/n`, `Z = 1`).
    pub prior: Prior,
    /// Per-pixel variance scale (`theta n_s / n`).
    pub variance: f64,
    /// Mean.
    pub mean: f64,
    /// The grid the exponential-decay exponent refers to (`None`: each grid its own). With a
    /// reference, planes of different pixel counts represent the same continuous scene.
    pub reference: Option<usize>,
}

impl ScenePrior {
    /// Build from the scene file's `prior`/`beta` with the given per-pixel variance (an
    /// exponential decay without `beta` takes 0.5).
    pub fn new(prior: PriorKind, beta: Option<f64>, variance: f64, mean: f64) -> Result<ScenePrior, SceneError> {
        let prior = match prior {
            PriorKind::Iid => Prior::Iid,
            PriorKind::ExpDecay => {
                Prior::exp_decay(beta.unwrap_or(0.5), DecayExponent::TwoKOverN, DecayNormaliser::One)?
            }
        };
        Ok(ScenePrior {
            prior,
            variance,
            mean,
            reference: None,
        })
    }

    /// The same prior with its exponent referred to a grid of `n` pixels (one continuous scene
    /// at every resolution).
    pub fn with_reference(mut self, n: usize) -> Self {
        self.reference = Some(n.max(2));
        self
    }

    /// The unscaled spectrum shape of `n` pixels. A single pixel (the stretched operator at an
    /// extreme depth) is its own DC term, and `d_0 = 1` in every prior.
    fn shape(&self, n: usize) -> Vec<f64> {
        if n < 2 {
            return vec![1.0; n];
        }
        self.prior
            .spectrum_on_grid(n, self.reference.unwrap_or(n))
            .expect("Prior::spectrum_on_grid fails only for grids of fewer than 2 pixels")
    }

    /// Eigenvalues `d_k` of the covariance of one plane of `n` pixels.
    pub fn spectrum(&self, n: usize) -> Vec<f64> {
        self.shape(n).iter().map(|d| d * self.variance).collect()
    }

    /// 2D eigenvalues `d_kl = variance * s_k s_l` (row-major `n x n`).
    pub fn spectrum_2d(&self, n: usize) -> Vec<f64> {
        let s = self.shape(n);
        (0..n * n).map(|q| self.variance * s[q / n] * s[q % n]).collect()
    }

    /// `Q v` for one plane (FFT).
    pub fn apply(&self, v: &[f64]) -> Vec<f64> {
        let d = self.spectrum(v.len());
        let mut b = fft::complex(v);
        fft::forward(&mut b);
        b.iter_mut().zip(&d).for_each(|(z, dk)| *z *= dk);
        fft::inverse(&mut b);
        b.iter().map(|z| z.re).collect()
    }

    /// `Q v` for one `side x side` image (2D FFT with [`ScenePrior::spectrum_2d`]).
    pub fn apply_2d(&self, v: &[f64], side: usize) -> Vec<f64> {
        let d = self.spectrum_2d(side);
        let mut b = fft::complex(v);
        fft::forward_2d(&mut b, side, side);
        b.iter_mut().zip(&d).for_each(|(z, dk)| *z *= dk);
        fft::inverse_2d(&mut b, side, side);
        b.iter().map(|z| z.re).collect()
    }

    /// One sample of `planes` planes of `n` pixels (1D) or one `n x n` image (`two_d`), from
    /// stream `stream` of `seed`.
    pub fn sample(&self, n: usize, planes: usize, two_d: bool, seed: u64, stream: u64) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        if two_d {
            // Planes one after the other, each n x n row-major (one plane draws exactly what a
            // single-plane scene draws).
            let d = self.spectrum_2d(n);
            let mut out = Vec::with_capacity(n * n * planes);
            for _ in 0..planes {
                let mut b: Vec<Complex64> = fft::complex(&standard_normal(&mut rng, n * n));
                fft::forward_2d(&mut b, n, n);
                b.iter_mut().zip(&d).for_each(|(z, dk)| *z *= dk.sqrt());
                fft::inverse_2d(&mut b, n, n);
                out.extend(b.iter().map(|z| z.re + self.mean));
            }
            return out;
        }
        let d = self.spectrum(n);
        let mut out = Vec::with_capacity(n * planes);
        for _ in 0..planes {
            let mut b = fft::complex(&standard_normal(&mut rng, n));
            fft::forward(&mut b);
            b.iter_mut().zip(&d).for_each(|(z, dk)| *z *= dk.sqrt());
            fft::inverse(&mut b);
            out.extend(b.iter().map(|z| z.re + self.mean));
        }
        out
    }
}

/// White Gaussian noise of variance `sigma2`.
pub fn noise(len: usize, sigma2: f64, seed: u64, stream: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    standard_normal(&mut rng, len)
        .iter()
        .map(|z| z * sigma2.sqrt())
        .collect()
}
