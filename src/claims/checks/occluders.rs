//! Claims `dmbc-best-toeplitz` and `constant-ranking` (thesis 3.2): finite (non-repeating) 0/1
//! occluders halfway, scanned exhaustively by `design::toeplitz`.

use crate::claims::params::{in_range, Check};
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::design::toeplitz::{
    all_mi, best_mi, det_of_bits, discordant_pairs, high_snr_mi_of_bits, max_det, repeated_once_bits, MAX_N,
};
use crate::families::Family;
use serde::Deserialize;

/// What "outperforms" is measured by.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Criterion {
    /// `|det T|`: the MI at high SNR up to a constant (3.2, assumption 2).
    Det,
    /// The MI at each finite SNR of a grid.
    Mi,
}

/// Checker for `dmbc-best-toeplitz` (thesis 3.2.2, lines 1836-1842).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DmbcBestToeplitz {
    ns: Vec<u64>,
    family: String,
    criterion: Criterion,
    thetas: Vec<f64>,
    /// MIs within this (relative) of the best count as the best.
    tie: f64,
}

impl Check for DmbcBestToeplitz {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        self.ns.iter().try_for_each(|&n| in_range("ns", n, 2, MAX_N as u64))
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let fam = Family::parse(&self.family)
            .ok_or_else(|| crate::claims::params::out_of_range("family", "not a sequence family"))?;
        let mut ev = vec![];
        let mut late: Vec<(usize, f64)> = vec![];
        for &n in &self.ns {
            let n = n as usize;
            let dmbc = repeated_once_bits(&fam.construct(n as u64)?.seq);
            match self.criterion {
                Criterion::Det => {
                    let (best, at) = max_det(n)?;
                    let d = det_of_bits(dmbc, n)?.abs();
                    ev.push(format!("n = {n}: the {} mask repeated once has |det T| = {d}; the largest over all 2^{} finite masks is {best} ({at} masks)", self.family, 2 * n - 1));
                    if d != best {
                        late.push((n, f64::INFINITY));
                    }
                }
                Criterion::Mi => {
                    let mut first_best = None;
                    for &theta in &self.thetas {
                        let s = theta / n as f64;
                        let (b, mask) = best_mi(n, s)?;
                        let d = crate::design::toeplitz::mi_of_bits(dmbc, n, s)?;
                        let is_best = d >= b - self.tie * b.abs();
                        ev.push(format!("n = {n}, theta = {theta:e}: best MI {b:.6} bits (mask {mask:0w$b}), the repeated {} mask {d:.6}", self.family, w = 2 * n - 1));
                        if !is_best {
                            first_best = None;
                        } else if first_best.is_none() {
                            first_best = Some(theta);
                        }
                    }
                    match first_best {
                        Some(t) if t == self.thetas[0] => {}
                        Some(t) => late.push((n, t)),
                        None => late.push((n, f64::INFINITY)),
                    }
                }
            }
        }
        let what = match self.criterion {
            Criterion::Det => "|det T| (the high-SNR criterion)".to_string(),
            Criterion::Mi => format!(
                "MI at every theta from {:e} to {:e}",
                self.thetas[0],
                self.thetas[self.thetas.len() - 1]
            ),
        };
        let o = if late.is_empty() {
            Outcome::new(
                Verdict::Holds,
                format!(
                    "at n = {:?} the {} mask repeated once is the best of every finite 0/1 occluder halfway by {what}",
                    self.ns, self.family
                ),
            )
        } else if late.iter().all(|l| l.1.is_finite()) {
            let s = late
                .iter()
                .map(|(n, t)| format!("n = {n} from theta = {t:e}"))
                .collect::<Vec<_>>()
                .join(", ");
            Outcome::new(
                Verdict::HoldsCorrected,
                format!(
                    "the repeated {} mask is the best finite occluder by MI only above an SNR: {s}",
                    self.family
                ),
            )
            .with_correction(format!(
                "best of all finite occluders only at high SNR ({s}); below, another occluder wins"
            ))
        } else {
            Outcome::new(
                Verdict::Refuted,
                format!(
                    "another finite occluder beats the repeated {} mask by {what} at n = {:?}",
                    self.family,
                    late.iter().map(|l| l.0).collect::<Vec<_>>()
                ),
            )
        };
        Ok(o.with_evidence(ev))
    }
}

/// Which SNR regime the ranking is compared in.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Regime {
    /// The identity term dropped (3.2, assumption 2): `log2 det(s T T^T)`.
    HighSnr,
    /// The full MI `log2 det(I + s T T^T)` at each SNR of a grid.
    Finite,
}

/// Checker for `constant-ranking` (thesis 3.2, lines 1565-1571).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstantRanking {
    n: u64,
    regime: Regime,
    /// Scene-observation distances `d` of the flatland constant `1/(2 pi d)` (eq 3.4).
    distances: Vec<f64>,
    thetas: Vec<f64>,
    /// Orders within this (relative) are ties, not swaps.
    tie: f64,
}

impl Check for ConstantRanking {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        in_range("n", self.n, 2, 8)
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let n = self.n as usize;
        let masks = 1u64 << (2 * n - 1);
        let mut ev = vec![];
        let mut worst: (f64, f64, f64) = (0.0, 0.0, 0.0);
        let mut nonsingular = 0usize;
        for &d in &self.distances {
            let g = (2.0 * std::f64::consts::PI * d).powi(-2);
            match self.regime {
                Regime::HighSnr => {
                    // Scored twice, with the constant (s g) and without it (s), each by its own
                    // Cholesky; the nonsingular masks only (a singular one is minus infinity in both).
                    let s = self.thetas[0] / n as f64;
                    let pairs: Vec<(f64, f64)> = (0..masks)
                        .filter(|&b| det_of_bits(b, n).is_ok_and(|x| x != 0))
                        .filter_map(|b| Some((high_snr_mi_of_bits(b, n, g * s)?, high_snr_mi_of_bits(b, n, s)?)))
                        .collect();
                    let shift = -(n as f64) * g.log2();
                    let dev = pairs.iter().map(|(k, dr)| (dr - k - shift).abs()).fold(0.0, f64::max);
                    let (kept, dropped): (Vec<f64>, Vec<f64>) = pairs.iter().copied().unzip();
                    nonsingular = pairs.len();
                    let swaps = discordant_pairs(&kept, &dropped, self.tie);
                    ev.push(format!("d = {d}: {} nonsingular masks; dropping the constant raises every high-SNR MI by n log2(2 pi d)^2 = {shift:.6} bits (largest deviation {dev:.1e}); pairs that swap order: {swaps}", pairs.len()));
                    worst.0 = worst.0.max(dev);
                    worst.1 = worst.1.max(swaps as f64);
                }
                Regime::Finite => {
                    for &theta in &self.thetas {
                        let s = theta / n as f64;
                        let (kept, dropped) = (all_mi(n, g * s)?, all_mi(n, s)?);
                        let swaps = discordant_pairs(&kept, &dropped, self.tie);
                        let frac = swaps as f64 / (masks * (masks - 1) / 2) as f64;
                        let top = |v: &[f64]| {
                            v.iter()
                                .enumerate()
                                .fold(
                                    (0usize, f64::NEG_INFINITY),
                                    |a, (i, &x)| if x > a.1 { (i, x) } else { a },
                                )
                                .0
                        };
                        ev.push(format!("d = {d}, theta = {theta:e}: {swaps} of the mask pairs swap order ({:.3}%); the best mask {} (kept {:0w$b}, dropped {:0w$b})", 100.0 * frac, if top(&kept) == top(&dropped) { "is the same" } else { "changes" }, top(&kept), top(&dropped), w = 2 * n - 1));
                        if frac > worst.1 {
                            worst = (worst.0, frac, theta);
                        }
                    }
                }
            }
        }
        let o = match self.regime {
            Regime::HighSnr if worst.0 <= 1e-9 && worst.1 == 0.0 => Outcome::new(Verdict::Holds, format!("with the identity term dropped, removing the constant 1/(2 pi d) shifts the MI of each of the {nonsingular} nonsingular finite masks (of {masks}) at n = {n} by the same n log2(2 pi d)^2 (to {:.1e} bits) at every d, so the ranking is unchanged", worst.0)),
            Regime::HighSnr => Outcome::new(Verdict::Refuted, format!("the high-SNR MI shift differs between masks by up to {:.1e} bits and {} pairs swap", worst.0, worst.1)),
            Regime::Finite if worst.1 == 0.0 => Outcome::new(Verdict::Holds, format!("no pair of the {masks} masks swaps order at any SNR of the grid")),
            Regime::Finite => Outcome::new(Verdict::Refuted, format!("at finite SNR dropping the constant reorders occluders: up to {:.3}% of the pairs of the {masks} finite masks at n = {n} swap (theta = {:e})", 100.0 * worst.1, worst.2)),
        };
        Ok(o.with_evidence(ev))
    }
}

/// Checker for `near-field-flipped-pinhole` (thesis 3.12, Fig 3-24): very strong near-field
/// falloff gives the transfer matrix of a pinhole reflected vertically.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NearFieldFlippedPinhole {
    n: u64,
    /// The thesis' distance (in observation widths), which decides.
    distance: f64,
    /// Further distances, reported: where the likeness fades.
    scan: Vec<f64>,
}

impl Check for NearFieldFlippedPinhole {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        crate::claims::params::in_range("n", self.n, 3, 400)
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        use crate::sim::builders::near_field_as_pinhole;
        let n = self.n as usize;
        let at = near_field_as_pinhole(n, self.distance).map_err(|e| ClaimError::Check(e.to_string()))?;
        let mut ev = vec![];
        for &d in std::iter::once(&self.distance).chain(&self.scan) {
            let l = near_field_as_pinhole(n, d).map_err(|e| ClaimError::Check(e.to_string()))?;
            ev.push(format!(
                "D = {d}: best flipped pinhole {} of {} cells, cosine similarity {:.4}; best unflipped {:.4}",
                l.width,
                2 * n - 1,
                l.flipped,
                l.unflipped
            ));
        }
        // The thesis gives no number for "look identical": the similarity is reported, and the
        // verdict rests on the reflection (reflected pinholes fit better than any unreflected one).
        let (v, s) = if at.flipped > at.unflipped {
            (
                Verdict::Supported,
                format!(
                    "at D = {} (n = {n}) the open aperture's near-field transfer matrix has cosine similarity {:.4} with a pinhole of {} of {} cells reflected vertically, against at most {:.4} for any pinhole unreflected",
                    self.distance,
                    at.flipped,
                    at.width,
                    2 * n - 1,
                    at.unflipped
                ),
            )
        } else {
            (
                Verdict::Refuted,
                format!(
                    "at D = {} (n = {n}) an unreflected pinhole fits the near-field matrix as well as any reflected one ({:.4} against {:.4})",
                    self.distance, at.unflipped, at.flipped
                ),
            )
        };
        Ok(Outcome::new(v, s).with_evidence(ev))
    }
}
