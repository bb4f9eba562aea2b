//! The imaging model as types (thesis 1.4, 3.1; docs/conventions.md 1-4).

use super::{nonneg, positive, InfoError};
use serde::{Deserialize, Serialize};

/// Noise: ambient power `W` and total scene intensity `J` (shot noise); `sigma^2 = (W + p J)/n`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Noise {
    /// Ambient (glare) power `W >= 0`.
    pub w: f64,
    /// Total scene intensity `J >= 0`.
    pub j: f64,
}

impl Noise {
    /// Validated noise; `W = J = 0` is refused (noiseless: the MI is infinite).
    pub fn new(w: f64, j: f64) -> Result<Self, InfoError> {
        let (w, j) = (nonneg("W", w)?, nonneg("J", j)?);
        if w == 0.0 && j == 0.0 {
            return Err(InfoError::Domain {
                name: "W + J",
                value: 0.0,
                accepted: "positive (with no noise the MI is infinite)",
            });
        }
        Ok(Noise { w, j })
    }

    /// `W + p J`, the noise power at transmissivity `p` (`sigma^2 = (W + p J)/n`).
    pub fn power(&self, p: f64) -> f64 {
        self.w + p * self.j
    }

    /// The SNR term `gamma_p = theta / (W + p J)` (thesis 3.7.1).
    pub fn gamma(&self, theta: f64, p: f64) -> f64 {
        theta / self.power(p)
    }
}

/// A modelling choice named by a word: the word the claim files, the command line and the Python
/// package all use (its serde name), with any older spellings still accepted. The command line's
/// value lists, Python's accepted words and the library's parsing all come from [`Word::ALL`].
pub trait Word: Sized + Copy + PartialEq + 'static {
    /// The option's name where a user gives it (`normalisation`, `exponent`, ...).
    const KEY: &'static str;
    /// Every value, the default first.
    const ALL: &'static [Self];
    /// The value's word (its serde name).
    fn word(self) -> &'static str;
    /// Other spellings accepted on input (none by default).
    fn aliases(self) -> &'static [&'static str] {
        &[]
    }
    /// The default value (the first of [`Word::ALL`]).
    fn default_value() -> Self {
        Self::ALL[0]
    }
    /// Every accepted word of every value, in order.
    fn accepted() -> Vec<&'static str> {
        Self::ALL
            .iter()
            .flat_map(|v| std::iter::once(v.word()).chain(v.aliases().iter().copied()))
            .collect()
    }
    /// The value a word names; an unknown word is refused naming the key and every accepted word.
    fn parse(text: &str) -> Result<Self, InfoError> {
        Self::ALL
            .iter()
            .copied()
            .find(|v| v.word() == text || v.aliases().contains(&text))
            .ok_or_else(|| InfoError::Word {
                key: Self::KEY,
                value: text.to_string(),
                accepted: Self::accepted()
                    .iter()
                    .map(|a| format!("{a:?}"))
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }
}

macro_rules! words {
    ($t:ty, $key:literal, [$($v:ident => $w:literal $(| $alias:literal)*),+ $(,)?]) => {
        impl Word for $t {
            const KEY: &'static str = $key;
            const ALL: &'static [Self] = &[$(<$t>::$v),+];
            fn word(self) -> &'static str {
                match self { $(<$t>::$v => $w),+ }
            }
            fn aliases(self) -> &'static [&'static str] {
                match self { $(<$t>::$v => &[$($alias),*]),+ }
            }
        }
        /// The value's [`Word::word`], the name used in claim files, scene files and JSON.
        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.word())
            }
        }
    };
}

/// Scene normalisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Normalisation {
    /// `d_i = theta / n`: the scene's total variance is fixed; the MI stays bounded.
    Total,
    /// `d_i = theta`: each pixel has variance `theta`; report `I / n`.
    PerPixel,
}

/// MI convention.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Convention {
    /// The thesis' `log2 det(I + A Q A^T / sigma^2)`, no factor 1/2.
    LogDet,
    /// Shannon's mutual information of the real Gaussian channel: half the thesis' value.
    Shannon,
}

/// How `u_k` runs over the half spectrum in the exponential-decay prior.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DecayExponent {
    /// `u_k = 2k / n`.
    #[serde(alias = "2k/n")]
    TwoKOverN,
    /// `u_k = (k - 1) / ((n - 1)/2 - 1)`, running from 0 to 1 exactly.
    ZeroToOne,
}

/// Normaliser `Z` of the exponential-decay prior.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DecayNormaliser {
    /// `Z = 1`.
    One,
    /// `Z = (1 - beta) / ln(1/beta)`: the spectrum has unit mean in the limit.
    UnitMean,
}

words!(Normalisation, "normalisation", [PerPixel => "per-pixel", Total => "total"]);
words!(Convention, "convention", [LogDet => "log-det", Shannon => "shannon"]);
words!(DecayExponent, "exponent", [TwoKOverN => "two-k-over-n" | "2k/n", ZeroToOne => "zero-to-one"]);
words!(DecayNormaliser, "z", [One => "one", UnitMean => "unit-mean"]);

/// Scene prior (the diagonal `D` of `Q = F* D F`), before scaling by `theta` or `theta / n`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Prior {
    /// IID scene: every `d_i = 1`.
    Iid,
    /// Exponential decay (thesis 1.4.2): `d_1 = 1`, `d_(k+1) = d_(n-k+1) = beta^(u_k) / Z`.
    ExpDecay {
        /// Correlation parameter, `0 < beta < 1`.
        beta: f64,
        /// The exponent convention.
        exponent: DecayExponent,
        /// The normaliser.
        normaliser: DecayNormaliser,
    },
}

impl Prior {
    /// Validated exponential-decay prior.
    pub fn exp_decay(beta: f64, exponent: DecayExponent, normaliser: DecayNormaliser) -> Result<Prior, InfoError> {
        if !(beta > 0.0 && beta < 1.0) {
            return Err(InfoError::Domain {
                name: "beta",
                value: beta,
                accepted: "strictly between 0 and 1",
            });
        }
        Ok(Prior::ExpDecay {
            beta,
            exponent,
            normaliser,
        })
    }

    /// `Z` of this prior (1 for IID).
    pub fn z(&self) -> f64 {
        match *self {
            Prior::Iid => 1.0,
            Prior::ExpDecay {
                normaliser: DecayNormaliser::One,
                ..
            } => 1.0,
            Prior::ExpDecay {
                beta,
                normaliser: DecayNormaliser::UnitMean,
                ..
            } => (1.0 - beta) / -beta.ln(), // -ln(beta), not ln(1/beta): 1/beta rounds, costing 1e-16/(1 - beta)
        }
    }

    /// The unscaled spectrum `d_0..d_(n-1)` (index 0 = DC), symmetric `d_k = d_(n-k)`.
    pub fn spectrum(&self, n: usize) -> Result<Vec<f64>, InfoError> {
        self.spectrum_on_grid(n, n)
    }

    /// The spectrum on a grid of `n` pixels of the scene whose exponent runs over a reference
    /// grid of `reference` pixels: `u_k` is computed with `reference` in place of `n`, so that
    /// frequency `k` (cycles per scene width) keeps the same variance on every grid. This is how
    /// one continuous scene is represented at several resolutions (`docs/conventions.md`).
    pub fn spectrum_on_grid(&self, n: usize, reference: usize) -> Result<Vec<f64>, InfoError> {
        if n < 2 || reference < 2 {
            return Err(InfoError::Size(format!(
                "n = {n}, reference {reference}: a scene needs at least 2 pixels"
            )));
        }
        Ok(match *self {
            Prior::Iid => vec![1.0; n],
            Prior::ExpDecay { beta, exponent, .. } => {
                let z = self.z();
                let half = (reference - 1) / 2;
                let mut d = vec![0.0; n];
                d[0] = 1.0;
                for (k, dk) in d.iter_mut().enumerate().skip(1) {
                    let kk = k.min(n - k); // symmetric index 1..=n/2
                    let u = match exponent {
                        DecayExponent::TwoKOverN => 2.0 * kk as f64 / reference as f64,
                        DecayExponent::ZeroToOne if half > 1 => (kk - 1) as f64 / (half - 1) as f64,
                        DecayExponent::ZeroToOne => 0.0,
                    };
                    // On the reference grid itself u stays in [0, 1]; finer grids continue the decay.
                    let u = if n == reference { u.min(1.0) } else { u };
                    *dk = beta.powf(u) / z;
                }
                d
            }
        })
    }
}

/// Everything the MI and MSE of a circulant mask depend on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Model {
    /// Signal: the scene variance `theta > 0`.
    pub theta: f64,
    /// Noise.
    pub noise: Noise,
    /// Prior.
    pub prior: Prior,
    /// Normalisation.
    pub normalisation: Normalisation,
}

/// The smallest scene variance a [`Model`] accepts (see [`Model::new`]).
pub const MIN_THETA: f64 = 1e-200;

impl Model {
    /// Validated model. `theta` must lie in [[`MIN_THETA`], finite): below it the scaled scene
    /// spectrum (`theta / n`, `theta beta^u`) and the SNR terms go subnormal and lose digits
    /// (0.57% in the correlated on-off limit at `theta = 1e-300`); rescale `theta`, `W` and
    /// `J` together instead, which leaves every SNR unchanged.
    pub fn new(theta: f64, noise: Noise, prior: Prior, normalisation: Normalisation) -> Result<Model, InfoError> {
        positive("theta", theta)?;
        if theta < MIN_THETA {
            return Err(InfoError::Domain {
                name: "theta",
                value: theta,
                accepted: "at least 1e-200 (below it intermediate values go subnormal; scale theta, W and J up together, which leaves every SNR unchanged)",
            });
        }
        Ok(Model {
            theta,
            noise,
            prior,
            normalisation,
        })
    }

    /// The scaled scene spectrum `d_i` (`theta` or `theta / n` times the prior).
    pub fn scene_spectrum(&self, n: usize) -> Result<Vec<f64>, InfoError> {
        let scale = match self.normalisation {
            Normalisation::Total => self.theta / n as f64,
            Normalisation::PerPixel => self.theta,
        };
        Ok(self.prior.spectrum(n)?.into_iter().map(|d| d * scale).collect())
    }
}

#[cfg(test)]
mod word_tests {
    use super::*;

    fn check<T: Word + Serialize + serde::de::DeserializeOwned + std::fmt::Debug>() {
        for &v in T::ALL {
            // The word is the serde name, and every accepted spelling reads back as the value.
            assert_eq!(serde_json::to_value(v).unwrap(), serde_json::json!(v.word()));
            for w in std::iter::once(v.word()).chain(v.aliases().iter().copied()) {
                assert_eq!(T::parse(w).unwrap(), v);
                assert_eq!(serde_json::from_value::<T>(serde_json::json!(w)).unwrap(), v);
            }
        }
        let e = T::parse("no such word").unwrap_err().to_string();
        assert!(e.contains(T::KEY), "{e}");
        for a in T::accepted() {
            assert!(e.contains(&format!("{a:?}")), "{e} should list {a}");
        }
    }

    #[test]
    fn every_word_is_the_serde_name_and_reads_back() {
        check::<Normalisation>();
        check::<Convention>();
        check::<DecayExponent>();
        check::<DecayNormaliser>();
        assert_eq!(DecayExponent::parse("2k/n").unwrap(), DecayExponent::TwoKOverN);
        assert_eq!(Normalisation::default_value(), Normalisation::PerPixel);
    }
}
