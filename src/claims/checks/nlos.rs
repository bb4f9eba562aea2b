//! Claims of thesis chapter 4 (4.1-4.2): the corner camera, corner-location errors and the
//! doorway camera. The computation is in [`crate::nlos`]; these checkers compare it with the
//! thresholds their claim files declare.

use crate::claims::params::{in_range, out_of_range, Check};
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::nlos::corner_error::{error_table, ErrorRow, Estimate};
use serde::Deserialize;
use std::f64::consts::PI;

impl From<crate::nlos::corner::CornerError> for ClaimError {
    fn from(e: crate::nlos::corner::CornerError) -> Self {
        ClaimError::Check(e.to_string())
    }
}

/// `theta = k pi / steps` for each `k`.
fn angles(ks: &[u64], steps: u64) -> Vec<f64> {
    ks.iter().map(|&k| k as f64 * PI / steps as f64).collect()
}

/// Rows whose angle lies `margin` first-order standard deviations inside `(0, pi/2)`: nearer
/// the ends the estimate's clipping to `[0, pi/2]` moves the moments.
fn unclipped(rows: &[ErrorRow], margin: f64) -> Vec<ErrorRow> {
    rows.iter()
        .filter(|r| r.theta > margin * r.std_law && PI / 2.0 - r.theta > margin * r.std_law)
        .copied()
        .collect()
}

/// Refuse an empty list of `(sigma_x, sigma_y)` pairs or a sigma outside `(0, r/5)` (the
/// error laws are expansions in `sigma / r`).
fn check_sigmas(key: &str, pairs: &[[f64; 2]], r: f64, allow_empty: bool) -> Result<(), ClaimError> {
    if (pairs.is_empty() && !allow_empty) || pairs.iter().flatten().any(|s| !(*s > 0.0 && *s < 0.2 * r)) {
        return Err(out_of_range(key, "give at least one pair, each sigma in (0, r/5)"));
    }
    Ok(())
}

fn check_angles(ks: &[u64], steps: u64, samples: u64) -> Result<(), ClaimError> {
    if ks.is_empty() {
        return Err(out_of_range("theta_k", "is empty: give at least one angle"));
    }
    for &k in ks {
        if k == 0 || 2 * k >= steps {
            return Err(out_of_range(
                "theta_k",
                format!("{k}: theta = k pi / {steps} must lie strictly inside (0, pi/2)"),
            ));
        }
    }
    in_range("samples", samples, 100, 50_000_000)
}

/// Checker for `corner-error-mean` (thesis 4.2.1, finding 1: "the mean error was always 0").
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CornerErrorMean {
    estimate: Estimate,
    r: f64,
    /// `(sigma_x, sigma_y)` pairs; the first is the thesis' own.
    sigmas: Vec<[f64; 2]>,
    theta_k: Vec<u64>,
    theta_steps: u64,
    samples: u64,
    seed: u64,
    /// A mean counts as nonzero beyond this many standard errors.
    z: f64,
    /// Angles nearer the ends than this many standard deviations are left out (clipping).
    clip_margin: f64,
    /// Relative allowance of the second-order mean law (its neglected terms).
    law_tol: f64,
}

impl Check for CornerErrorMean {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        check_angles(&self.theta_k, self.theta_steps, self.samples)?;
        check_sigmas("sigmas", &self.sigmas, self.r, false)
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let thetas = angles(&self.theta_k, self.theta_steps);
        let mut lines = vec![];
        let mut ev = vec![];
        let (mut resolved_total, mut law_miss) = (0usize, 0usize);
        let mut first_resolved: Option<String> = None;
        for (i, &[sx, sy]) in self.sigmas.iter().enumerate() {
            let rows = unclipped(
                &error_table(
                    &thetas,
                    (sx, sy),
                    self.r,
                    self.samples as usize,
                    self.seed + 1000 * i as u64,
                    self.estimate,
                ),
                self.clip_margin,
            );
            let resolved: Vec<&ErrorRow> = rows
                .iter()
                .filter(|r| r.moments.mean.abs() > self.z * r.moments.se_mean)
                .collect();
            let agree = rows
                .iter()
                .filter(|r| {
                    (r.moments.mean - r.mean_law).abs() <= self.z * r.moments.se_mean + self.law_tol * r.mean_law.abs()
                })
                .count();
            resolved_total += resolved.len();
            law_miss += rows.len() - agree;
            if let (None, Some(r)) = (
                &first_resolved,
                resolved.iter().max_by(|a, b| {
                    (a.moments.mean / a.moments.se_mean)
                        .abs()
                        .total_cmp(&(b.moments.mean / b.moments.se_mean).abs())
                }),
            ) {
                first_resolved = Some(format!(
                    "at sigma = ({sx}, {sy}), theta = {:.3}: mean {:.3e} +- {:.1e} against the law's {:.3e}",
                    r.theta, r.moments.mean, r.moments.se_mean, r.mean_law
                ));
            }
            lines.push(format!(
                "sigma = ({sx}, {sy}): nonzero beyond {} SE at {} of {} angles, within the second-order law at {}",
                self.z,
                resolved.len(),
                rows.len(),
                agree
            ));
            ev.extend(rows.iter().map(|r| {
                format!(
                    "sigma ({sx}, {sy}) theta {:.4}: mean {:.4e} (SE {:.2e}), law {:.4e}, {} draws",
                    r.theta, r.moments.mean, r.moments.se_mean, r.mean_law, r.moments.count
                )
            }));
        }
        let summary = format!(
            "{} estimate, r = {}, {} draws per angle: {}",
            match self.estimate {
                Estimate::Geometric => "geometric (I_max/2 crossing)",
                Estimate::Printed => "printed-formula",
            },
            self.r,
            self.samples,
            lines.join("; ")
        );
        let (verdict, correction) = match (resolved_total, law_miss) {
            (0, _) => (Verdict::Holds, None),
            (_, 0) => (
                Verdict::HoldsCorrected,
                Some(format!(
                    "the mean error is zero only to first order; to second order it is {} v / cos(theta), v = (sigma_x^2 cos^2 theta + sigma_y^2 sin^2 theta) / r^2, matched at every angle ({})",
                    match self.estimate {
                        Estimate::Geometric => "-",
                        Estimate::Printed => "-2",
                    },
                    first_resolved.unwrap_or_default()
                )),
            ),
            _ => (Verdict::Refuted, first_resolved.map(|s| format!("the mean is nonzero and the second-order law misses it at {law_miss} angles: {s}"))),
        };
        let mut o = Outcome::new(verdict, summary).with_evidence(ev);
        if let Some(c) = correction {
            o = o.with_correction(c);
        }
        Ok(o)
    }
}

/// Checker for `corner-error-std` (thesis 4.2.1, findings 2 and 3).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CornerErrorStd {
    estimate: Estimate,
    /// Floor radii; the thesis' (`r = 1`) first.
    radii: Vec<f64>,
    /// The pairs that decide the verdict (the thesis' magnitudes; the first is run at every
    /// radius).
    sigmas: Vec<[f64; 2]>,
    /// Larger pairs, reported against the first- and second-order laws.
    larger: Vec<[f64; 2]>,
    theta_k: Vec<u64>,
    theta_steps: u64,
    samples: u64,
    seed: u64,
    z: f64,
    clip_margin: f64,
}

impl Check for CornerErrorStd {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        check_angles(&self.theta_k, self.theta_steps, self.samples)?;
        if self.radii.is_empty() || self.radii.iter().any(|r| !(*r > 0.0 && r.is_finite())) {
            return Err(out_of_range("radii", "give at least one positive radius"));
        }
        let smallest = self.radii.iter().copied().fold(f64::INFINITY, f64::min);
        check_sigmas("sigmas", &self.sigmas, smallest, false)?;
        check_sigmas("larger", &self.larger, self.radii[0], true)
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let thetas = angles(&self.theta_k, self.theta_steps);
        let n = self.samples as f64;
        // The standard error of a sample standard deviation is std / sqrt(2 (n - 1)).
        let se_rel = 1.0 / (2.0 * (n - 1.0)).sqrt();
        let mut lines = vec![];
        let mut ev = vec![];
        let (mut first_miss, mut second_miss) = (0usize, 0usize);
        let mut count = 0usize;
        let mut rate_points = vec![];
        let pairs: Vec<(bool, [f64; 2])> = self
            .sigmas
            .iter()
            .map(|p| (true, *p))
            .chain(self.larger.iter().map(|p| (false, *p)))
            .collect();
        for (ri, &r) in self.radii.iter().enumerate() {
            for (si, &(deciding, [sx, sy])) in pairs.iter().enumerate() {
                if ri > 0 && si > 0 {
                    continue; // other radii at the first sigma pair only
                }
                let rows = unclipped(
                    &error_table(
                        &thetas,
                        (sx, sy),
                        r,
                        self.samples as usize,
                        self.seed + 1000 * (si + 10 * ri) as u64,
                        self.estimate,
                    ),
                    self.clip_margin,
                );
                let dev = |law: f64, s: f64| (s / law - 1.0).abs();
                let worst1 = rows.iter().map(|w| dev(w.std_law, w.moments.std)).fold(0.0, f64::max);
                let worst2 = rows.iter().map(|w| dev(w.std_law_2, w.moments.std)).fold(0.0, f64::max);
                let miss1 = rows
                    .iter()
                    .filter(|w| dev(w.std_law, w.moments.std) > self.z * se_rel)
                    .count();
                let miss2 = rows
                    .iter()
                    .filter(|w| dev(w.std_law_2, w.moments.std) > self.z * se_rel)
                    .count();
                if deciding {
                    first_miss += miss1;
                    count += rows.len();
                }
                if si == 0 {
                    for w in &rows {
                        rate_points.push((r.ln(), w.moments.std.ln() - (w.std_law * r).ln()));
                    }
                }
                second_miss += miss2;
                let ends = (
                    rows.first().map(|w| (w.theta, w.moments.std)),
                    rows.last().map(|w| (w.theta, w.moments.std)),
                );
                lines.push(format!(
                    "{}r = {r}, sigma = ({sx}, {sy}): std from {} to {} over theta, within {:.2}% of 2 sqrt(v) (within {:.2}% of the second-order law)",
                    if deciding { "" } else { "larger: " },
                    ends.0.map_or("-".into(), |(t, s)| format!("{s:.3e} at theta = {t:.3}")),
                    ends.1.map_or("-".into(), |(t, s)| format!("{s:.3e} at theta = {t:.3}")),
                    100.0 * worst1,
                    100.0 * worst2
                ));
                ev.extend(rows.iter().map(|w| {
                    format!(
                        "r {r} sigma ({sx}, {sy}) theta {:.4}: std {:.5e}, 2 sqrt(v) {:.5e}, second order {:.5e}",
                        w.theta, w.moments.std, w.std_law, w.std_law_2
                    )
                }));
            }
        }
        // ln std - ln(2 sqrt(v) r) against ln r (2 sqrt(v) r depends on theta only): slope -1
        // is the law's 1/r.
        let (slope, _, ci) = crate::stats::linear_fit(&rate_points);
        let scales = self.radii.len() < 2 || (ci.0 <= -1.0 && -1.0 <= ci.1);
        let summary = format!(
            "{}; the standard deviation scales as r^{:.3} [{:.3}, {:.3}] (95%) over r = {:?}; the sampling error of a standard deviation is {:.2}% ({} draws)",
            lines.join("; "),
            slope,
            ci.0,
            ci.1,
            self.radii,
            100.0 * se_rel,
            self.samples
        );
        let verdict = if first_miss == 0 && count > 0 && scales {
            Verdict::Holds
        } else {
            Verdict::Refuted
        };
        let mut o = Outcome::new(verdict, summary).with_evidence(ev);
        if second_miss > 0 {
            o = o.with_correction(format!(
                "the second-order law misses {second_miss} angles beyond {} standard errors",
                self.z
            ));
        }
        Ok(o)
    }
}

/// Checker for `stereo-depth-centred` (thesis 4.2.2, Fig 4-12): independent normal corner
/// errors at both door edges leave the depth estimates centred on the true depths.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StereoCentred {
    baseline: f64,
    r: f64,
    depths: Vec<f64>,
    /// Lateral positions, in units of the baseline.
    lateral: Vec<f64>,
    sigma: f64,
    /// The thesis' number of draws, and the larger number used to resolve the bias.
    samples: [u64; 2],
    seed: u64,
    z: f64,
}

impl Check for StereoCentred {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        in_range("samples", self.samples[0], 10, 50_000_000)?;
        in_range("samples", self.samples[1], 10, 50_000_000)?;
        if self.depths.is_empty() || self.lateral.is_empty() || self.depths.iter().any(|z| z.is_nan() || *z <= 0.0) {
            return Err(out_of_range(
                "depths, lateral",
                "give positive depths and at least one lateral position",
            ));
        }
        Ok(())
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        use crate::nlos::stereo::depth_moments;
        let mut ev = vec![];
        let (mut centred_thesis, mut resolved_big, mut cases) = (0usize, 0usize, 0usize);
        let mut worst: Option<(f64, f64, f64, f64)> = None;
        // The t-statistic the thesis' sample size would show, from the precise bias.
        let mut expected_t = 0.0f64;
        let mut law_ratio = (f64::INFINITY, 0.0f64);
        for (i, &z) in self.depths.iter().enumerate() {
            for (j, &u) in self.lateral.iter().enumerate() {
                let x = u * self.baseline;
                let seed = self.seed + (100 * i + j) as u64;
                let small = depth_moments(
                    self.baseline,
                    (x, z),
                    self.sigma,
                    self.r,
                    self.samples[0] as usize,
                    seed,
                );
                let big = depth_moments(
                    self.baseline,
                    (x, z),
                    self.sigma,
                    self.r,
                    self.samples[1] as usize,
                    seed + 7919,
                );
                cases += 1;
                centred_thesis += (small.bias.abs() <= self.z * small.se) as usize;
                expected_t = expected_t.max(big.bias.abs() / (big.std / (self.samples[0] as f64).sqrt()));
                let law = crate::nlos::stereo::depth_std_law(self.baseline, (x, z), self.sigma, self.r);
                law_ratio = (law_ratio.0.min(big.std / law), law_ratio.1.max(big.std / law));
                if big.bias.abs() > self.z * big.se {
                    resolved_big += 1;
                    let t = big.bias / big.se;
                    if worst.is_none_or(|w| t.abs() > (w.2 / w.3).abs()) {
                        worst = Some((z, x, big.bias, big.se));
                    }
                }
                ev.push(format!(
                    "z {z}, x {x}: {} draws bias {:.4} (SE {:.4}, std {:.4}); {} draws bias {:.4} (SE {:.4}); {} failed",
                    self.samples[0], small.bias, small.se, small.std, self.samples[1], big.bias, big.se, big.failed
                ));
            }
        }
        let summary = format!(
            "baseline {}, r = {}, corner errors N(0, {}^2) in each coordinate of each edge: with the thesis' {} draws the mean depth is within {} SE of the truth at {} of {} (depth, lateral) points; with {} draws the bias is resolved at {} of them{}; at the thesis' sample size that bias is at most {:.2} standard errors; the depth's standard deviation is {:.3} to {:.3} times the first-order law",
            self.baseline,
            self.r,
            self.sigma,
            self.samples[0],
            self.z,
            centred_thesis,
            cases,
            self.samples[1],
            resolved_big,
            worst.map_or(String::new(), |(z, x, b, se)| format!(
                ", most at depth {z}, x = {x}: {b:.4} +- {se:.4} ({:.2}% of the depth)",
                100.0 * b / z
            )),
            expected_t,
            law_ratio.0,
            law_ratio.1
        );
        let verdict = match (resolved_big, expected_t <= self.z) {
            (0, _) => Verdict::Holds,
            (_, true) => Verdict::HoldsCorrected,
            (_, false) => Verdict::Refuted,
        };
        let mut o = Outcome::new(verdict, summary).with_evidence(ev);
        if let (Verdict::HoldsCorrected, Some((z, x, b, se))) = (verdict, worst) {
            o = o.with_correction(format!(
                "centred within the thesis' sampling error only: the estimates carry a second-order bias, resolved at {resolved_big} of {cases} points (largest {b:.4} +- {se:.4} at depth {z}, x = {x}), below {} standard errors of the thesis' {} draws",
                self.z,
                self.samples[0]
            ));
        }
        Ok(o)
    }
}

/// Checker for `stereo-single-error-bias` (thesis 4.2.2, Figs 4-13, 4-14): one fixed pair of
/// corner errors biases the depth systematically; equal errors at both edges give a pattern
/// symmetric about the door's centre, opposite ones an asymmetric one.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StereoSingleError {
    baseline: f64,
    r: f64,
    depths: Vec<f64>,
    /// `(dx1, dy1, dx2, dy2)` of each case (Fig 4-13, Fig 4-14).
    errors: Vec<[f64; 4]>,
    /// Lateral positions to report, in units of the baseline.
    lateral: Vec<f64>,
    /// A case's bias counts as systematic when its largest size over the points is at least this
    /// fraction of the depth.
    systematic: f64,
    /// Mirror-symmetric cases agree with their mirror image to this relative tolerance.
    symmetry_tol: f64,
}

impl Check for StereoSingleError {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        if self.depths.is_empty() || self.errors.is_empty() || self.lateral.is_empty() {
            return Err(out_of_range("depths, errors, lateral", "none may be empty"));
        }
        Ok(())
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        use crate::nlos::stereo::estimated_position;
        let b = self.baseline;
        let bias = |e: &[f64; 4], x: f64, z: f64| {
            estimated_position(b, (x, z), (e[0], e[1]), (e[2], e[3]), self.r).map(|(_, zh)| zh - z)
        };
        let mut lines = vec![];

        let mut ok = true;
        for e in &self.errors {
            // Mirror image: the edges swap, so the bias at x under (e1, e2) equals the bias at
            // B - x under (e2, e1); equal errors make the pattern symmetric about B / 2.
            let mirrored = e[0] == e[2] && e[1] == e[3];
            let mut asym = 0.0f64;
            let mut largest = 0.0f64;
            let mut at = vec![];
            for &z in &self.depths {
                for &u in &self.lateral {
                    let x = u * b;
                    let (Some(d), Some(m)) = (bias(e, x, z), bias(e, b - x, z)) else {
                        return Err(ClaimError::Check(format!("the rays do not meet at depth {z}, x = {x}")));
                    };
                    asym = asym.max((d - m).abs() / d.abs().max(m.abs()).max(f64::MIN_POSITIVE));
                    largest = largest.max(d.abs() / z);
                    at.push(format!("{d:+.4} at (x {x}, z {z})"));
                }
            }
            let systematic = largest >= self.systematic;
            let pattern = if mirrored {
                asym <= self.symmetry_tol
            } else {
                asym > self.symmetry_tol
            };
            ok &= systematic && pattern;
            lines.push(format!(
                "errors (dx1, dy1, dx2, dy2) = ({}, {}, {}, {}): depth bias up to {:.2}% of the depth, {} (largest relative difference from the mirror image {:.2e}); {}",
                e[0],
                e[1],
                e[2],
                e[3],
                100.0 * largest,
                if asym <= self.symmetry_tol { "symmetric about the door's centre" } else { "asymmetric" },
                asym,
                at.join(", ")
            ));
        }
        let v = if ok { Verdict::Holds } else { Verdict::Refuted };
        Ok(Outcome::new(
            v,
            format!("baseline {b}, r = {}: {}", self.r, lines.join("; ")),
        ))
    }
}

/// The floor of the corner-camera claims: a square frame with the corner at one side's middle.
#[derive(Deserialize, Clone, Copy)]
#[serde(deny_unknown_fields)]
struct FloorParams {
    /// Floor radius in pixels (the frame is `radius + 4` pixels around the corner).
    radius: f64,
}

impl FloorParams {
    fn floor(self) -> crate::nlos::corner::Floor {
        let side = (self.radius.ceil() as usize) + 4;
        crate::nlos::corner::Floor {
            rows: side,
            cols: side,
            corner: (2.0, (side - 3) as f64),
            radius: self.radius,
            axis_degrees: 0.0,
        }
    }
}

/// Checker for `corner-gain-derivative` (thesis 4.1.4, Fig 4-4): the estimation gain is
/// approximately a blurred angular derivative.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CornerGain {
    blur: crate::nlos::corner::Blur,
    radius: f64,
    bins: u64,
    noise_variance: f64,
    prior_variance: f64,
    /// Rows nearer either end than this fraction of the bins are left out (edge effects).
    margin: f64,
    /// Rows fitted: every `stride`-th interior bin.
    stride: u64,
    /// The gain "looks like" a blurred derivative when, at every fitted row, the derivative's
    /// relative residual times this is below the residual of a blur without derivative.
    contrast: f64,
}

impl Check for CornerGain {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        in_range("bins", self.bins, 8, 720)?;
        in_range("stride", self.stride, 1, self.bins)?;
        if !(self.radius >= 4.0 && self.radius <= 2000.0) {
            return Err(out_of_range("radius", "4 to 2000 pixels"));
        }
        Ok(())
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        use crate::nlos::corner::{derivative_fit, Estimator, Settings};
        let m = self.bins as usize;
        let floor = FloorParams { radius: self.radius }.floor();
        let settings = Settings {
            wedges: m,
            bins: m,
            noise_variance: self.noise_variance,
            prior_variance: Some(self.prior_variance),
        };
        let est = Estimator::new(&floor, settings)?;
        let lo = (self.margin * m as f64).ceil() as usize;
        let fits: Vec<_> = (lo..m.saturating_sub(lo))
            .step_by(self.stride as usize)
            .map(|j| derivative_fit(&est, j, self.blur))
            .collect();
        if fits.is_empty() {
            return Err(out_of_range("margin", "leaves no interior bin to fit"));
        }
        let worst = fits.iter().map(|f| f.residual).fold(0.0, f64::max);
        let bumps: Vec<_> = fits
            .iter()
            .map(|f| derivative_fit(&est, f.bin, crate::nlos::corner::Blur::Bump))
            .collect();
        let best_bump = bumps.iter().map(|f| f.residual).fold(f64::INFINITY, f64::min);
        let separated = fits
            .iter()
            .zip(&bumps)
            .all(|(f, b)| f.residual * self.contrast <= b.residual);
        let mut widths: Vec<f64> = fits.iter().map(|f| f.width).collect();
        widths.sort_by(f64::total_cmp);
        let median_width = widths[widths.len() / 2];
        let empty = est.counts.iter().filter(|&&c| c == 0).count();
        let pixels = est.counts.iter().sum::<usize>();
        // The prior kernel's predicted width l = (lambda / (N sigma_p^2))^(1/4) in bins, N the
        // mean pixels per wedge; its psi is in units of sqrt(2) l.
        let predicted = (self.noise_variance / (pixels as f64 / m as f64 * self.prior_variance)).powf(0.25);
        let summary = format!(
            "{m} bins over a floor of radius {} px ({} floor pixels, {empty} empty wedges), pixel noise variance {}, gradient prior variance {}: every one of {} interior gain rows is the derivative of a {} blur to a relative residual of at most {:.3} (median width {:.2} bins = {:.2} degrees; the prior's kernel predicts sqrt(2) (lambda / (N sigma_p^2))^(1/4) = {:.2} bins), so it explains at least {:.1}% of each row's energy; a blur without derivative leaves at least {:.3}",
            self.radius,
            pixels,
            self.noise_variance,
            self.prior_variance,
            fits.len(),
            match self.blur {
                crate::nlos::corner::Blur::Prior => "prior-kernel",
                crate::nlos::corner::Blur::Gaussian => "Gaussian",
                crate::nlos::corner::Blur::Bump => "bump (no derivative)",
            },
            worst,
            median_width,
            median_width * 90.0 / m as f64,
            std::f64::consts::SQRT_2 * predicted,
            100.0 * (1.0 - worst * worst),
            best_bump
        );
        let v = if separated {
            Verdict::Supported
        } else {
            Verdict::Refuted
        };
        Ok(Outcome::new(v, summary).with_evidence(
            fits.iter()
                .map(|f| {
                    format!(
                        "bin {}: residual {:.4}, width {:.3}, centre {:.2}",
                        f.bin, f.residual, f.width, f.centre
                    )
                })
                .collect(),
        ))
    }
}

/// Which reconstruction `corner-wedge-variance` measures.
#[derive(Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
enum WedgeEstimator {
    /// The difference of adjacent wedge means (the derivative), no prior.
    Difference,
    /// The MAP estimate with the gradient prior.
    Map,
}

/// Checker for `corner-wedge-variance` (thesis 4.1.3): averaging over a wedge reduces the
/// variance of one angular bin as 1 / (pixels in the wedge).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CornerWedgeVariance {
    radii: Vec<f64>,
    bins: u64,
    noise_variance: f64,
    estimator: WedgeEstimator,
    /// The gradient prior's variance, used by the MAP estimator.
    prior_variance: f64,
    /// Monte Carlo frames per radius.
    frames: u64,
    seed: u64,
    z: f64,
}

impl Check for CornerWedgeVariance {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        in_range("bins", self.bins, 4, 360)?;
        in_range("frames", self.frames, 10, 100_000)?;
        if self.radii.len() < 2 || self.radii.iter().any(|r| !(*r >= 4.0 && *r <= 1000.0)) {
            return Err(out_of_range("radii", "at least two radii of 4 to 1000 pixels"));
        }
        Ok(())
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        use crate::nlos::corner::{simulate, Effects, Estimator, Settings};
        let m = self.bins as usize;
        let j = m / 2;
        let map = self.estimator == WedgeEstimator::Map;
        let prior = Some(self.prior_variance);
        let settings = Settings {
            wedges: m,
            bins: m,
            noise_variance: self.noise_variance,
            prior_variance: prior,
        };
        let mut points = vec![];
        let mut ev = vec![];
        let mut worst_t = 0.0f64;
        for (ri, &r) in self.radii.iter().enumerate() {
            let floor = FloorParams { radius: r }.floor();
            let est = Estimator::new(&floor, settings)?;
            // Pixels per wedge about the bin: the harmonic mean of the two wedges the derivative
            // differences (the MAP bin draws on the same two most).
            let (a, b) = (est.counts[j] as f64, est.counts[j + 1] as f64);
            let pixels = 2.0 / (1.0 / a + 1.0 / b);
            let exact = if map {
                est.bin_variances()[j]
            } else {
                est.difference_variance(j)
            };
            // Monte Carlo: noise-only frames through the whole pipeline.
            let frames = self.frames as usize;
            let scene = vec![vec![0.0; m]; frames];
            let noise = Effects {
                noise: self.noise_variance.sqrt(),
                ..Effects::default()
            };
            let video = simulate(&floor, &scene, &noise, self.seed + ri as u64)?;
            let values: Vec<f64> = if map {
                est.reconstruct(&video, frames, |_| {})?.iter().map(|x| x[j]).collect()
            } else {
                let size = floor.rows * floor.cols;
                video
                    .chunks(size)
                    .map(|f| {
                        let z = est.wedge_means(f);
                        z[j + 1] - z[j]
                    })
                    .collect()
            };
            let mean = values.iter().sum::<f64>() / frames as f64;
            let sample = values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (frames - 1) as f64;
            // The mean frame removes one degree of freedom, which the T - 1 divisor restores.
            let se = exact * (2.0 / (frames - 1) as f64).sqrt();
            worst_t = worst_t.max((sample - exact).abs() / se);
            points.push((pixels.ln(), sample.ln()));
            ev.push(format!(
                "radius {r}: {a} and {b} pixels in the two wedges, Monte Carlo variance {sample:.5e} against the exact {exact:.5e} ({:.1} standard errors)",
                (sample - exact).abs() / se
            ));
        }
        let (slope, _, ci) = crate::stats::linear_fit(&points);
        let summary = format!(
            "bin {j} of {m}, {}: the Monte Carlo variance ({} noise-only frames per radius) falls as (pixels per wedge)^{slope:.3} [{:.3}, {:.3}] (95%) over radii {:?}, and matches the exact variance within {worst_t:.1} standard errors at every radius",
            if map {
                format!("MAP estimate with gradient prior variance {}", self.prior_variance)
            } else {
                "difference of adjacent wedge means".to_string()
            },
            self.frames,
            ci.0,
            ci.1,
            self.radii
        );
        let all_within = ci.0 <= -1.0 && -1.0 <= ci.1;
        let mc_ok = worst_t <= self.z;
        let v = if all_within && mc_ok {
            Verdict::Holds
        } else {
            Verdict::Refuted
        };
        Ok(Outcome::new(v, summary).with_evidence(ev))
    }
}

/// Checker for `corner-mean-frame` (thesis 4.1.3): subtracting the temporal mean frame removes
/// additive nuisance light, not a multiplicative albedo.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CornerMeanFrame {
    radius: f64,
    bins: u64,
    frames: u64,
    noise_variance: f64,
    prior_variance: f64,
    ambient: f64,
    ambient_gradient: f64,
    contrasts: Vec<f64>,
    albedo_tile: u64,
    seed: u64,
    /// Nuisance light counts as removed when its relative residual is below this.
    removed: f64,
    /// The albedo residual's exponent in the contrast may differ from 1 by this much.
    exponent_tol: f64,
}

impl Check for CornerMeanFrame {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        in_range("bins", self.bins, 4, 360)?;
        in_range("frames", self.frames, 2, 2000)?;
        in_range("albedo_tile", self.albedo_tile, 1, 1000)?;
        if self.contrasts.len() < 2 || self.contrasts.iter().any(|c| !(*c > 0.0 && *c < 1.0)) {
            return Err(out_of_range("contrasts", "at least two albedo contrasts in (0, 1)"));
        }
        Ok(())
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        use crate::nlos::corner::{moving_subject, nuisance_residual, Effects, Estimator, Settings};
        let m = self.bins as usize;
        let floor = FloorParams { radius: self.radius }.floor();
        let est = Estimator::new(
            &floor,
            Settings {
                wedges: m,
                bins: m,
                noise_variance: self.noise_variance,
                prior_variance: Some(self.prior_variance),
            },
        )?;
        let scene = moving_subject(m, self.frames as usize, m as f64 / 20.0, 1.0, 0.5);
        let ambient = nuisance_residual(
            &est,
            &scene,
            &Effects {
                ambient: self.ambient,
                ambient_gradient: self.ambient_gradient,
                ..Effects::default()
            },
            self.seed,
        )?;
        let mut albedo = vec![];
        for &c in &self.contrasts {
            let e = Effects {
                albedo_contrast: c,
                albedo_tile: self.albedo_tile as usize,
                ..Effects::default()
            };
            albedo.push((c, nuisance_residual(&est, &scene, &e, self.seed)?));
        }
        let pts: Vec<(f64, f64)> = albedo.iter().map(|(c, r)| (c.ln(), r.relative.ln())).collect();
        let (slope, _, ci) = crate::stats::linear_fit(&pts);
        let per_unit = albedo.iter().map(|(c, r)| r.relative / c).sum::<f64>() / albedo.len() as f64;
        let explained = albedo.iter().map(|(_, r)| r.explained).fold(f64::INFINITY, f64::min);
        let summary = format!(
            "noiseless moving subject, {m} bins, radius {} px: nuisance light {} (+{}% across the floor) changes the reconstruction by {:.1e} (relative); a {}-pixel checkerboard albedo of contrast c changes it by {:.3} c (relative, exponent {:.3} [{:.3}, {:.3}] in c over c = {:?}), and scaling each wedge's signal by its mean albedo explains at least {:.1}% of that residual",
            self.radius,
            self.ambient,
            100.0 * self.ambient_gradient,
            ambient.relative,
            self.albedo_tile,
            per_unit,
            slope,
            ci.0,
            ci.1,
            self.contrasts,
            100.0 * explained
        );
        let v = if ambient.relative <= self.removed
            && albedo.iter().all(|(_, r)| r.relative > self.removed)
            && (slope - 1.0).abs() <= self.exponent_tol
        {
            Verdict::Holds
        } else {
            Verdict::Refuted
        };
        Ok(Outcome::new(v, summary).with_evidence(
            albedo
                .iter()
                .map(|(c, r)| {
                    format!(
                        "contrast {c}: residual {:.4e}, explained by the per-wedge form {:.4}",
                        r.relative, r.explained
                    )
                })
                .collect(),
        ))
    }
}

/// The light-field settings of the 4.3-4.4 claims.
#[derive(Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct LightFieldParams {
    nx: u64,
    nu: u64,
    u_max: f64,
    np: u64,
    depth: f64,
    /// Occluder distance from the scene, cells, open fraction.
    occluder: (f64, u64, f64),
}

impl LightFieldParams {
    fn check(&self) -> Result<(), ClaimError> {
        in_range("nx", self.nx, 2, 512)?;
        in_range("nu", self.nu, 1, 512)?;
        in_range("np", self.np, 2, 4096)?;
        in_range("occluder cells", self.occluder.1, 1, 4096)?;
        let (d, _, p) = self.occluder;
        if !(d > 0.0 && d < self.depth && p > 0.0 && p < 1.0 && self.u_max > 0.0) {
            return Err(out_of_range(
                "occluder",
                "distance in (0, depth), open fraction in (0, 1), u_max > 0",
            ));
        }
        Ok(())
    }

    fn setting(&self, seed: Option<u64>) -> crate::nlos::lightfield::LightFieldSetting {
        use rand::{RngExt, SeedableRng};
        let occluder = seed.map(|s| {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(s);
            let cells = (0..self.occluder.1)
                .map(|_| rng.random_bool(self.occluder.2) as u8)
                .collect();
            (self.occluder.0, cells)
        });
        crate::nlos::lightfield::LightFieldSetting {
            nx: self.nx as usize,
            nu: self.nu as usize,
            u_max: self.u_max,
            np: self.np as usize,
            depth: self.depth,
            occluder,
        }
    }
}

/// Checker for `lightfield-row-deficient` (thesis 4.3.1, Fig 4-16): the light-field transfer
/// matrix is sparse and row-deficient.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightFieldRowDeficient {
    settings: Vec<LightFieldParams>,
    seed: u64,
}

impl Check for LightFieldRowDeficient {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        if self.settings.is_empty() {
            return Err(out_of_range("settings", "give at least one setting"));
        }
        self.settings.iter().try_for_each(LightFieldParams::check)
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        let mut lines = vec![];
        let mut ok = true;
        for (k, p) in self.settings.iter().enumerate() {
            for (name, seed) in [("no occluder", None), ("random occluder", Some(self.seed + k as u64))] {
                let s = p.setting(seed);
                let a = s.transfer();
                let nnz = a.iter().filter(|&&v| v != 0.0).count();
                let cols = a.ncols();
                let rank = s.rank();
                let one_per_column = (0..cols).all(|c| a.column(c).iter().filter(|&&v| v != 0.0).count() <= 1);
                ok &= rank < cols && one_per_column;
                lines.push(format!(
                    "{} x {} ({name}): rank {rank} (exact: the pixels some ray reaches), nullity {}, {nnz} nonzeros ({:.3}% dense)",
                    a.nrows(),
                    cols,
                    cols - rank,
                    100.0 * nnz as f64 / (a.nrows() * cols) as f64
                ));
            }
        }
        let v = if ok { Verdict::Holds } else { Verdict::Refuted };
        Ok(Outcome::new(
            v,
            format!("every column holds at most one nonzero; {}", lines.join("; ")),
        ))
    }
}

/// Checker for `lightfield-occluder-conditioning` (thesis 4.3, Fig 4-17): the occluder makes the
/// problem better conditioned.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightFieldConditioning {
    problem: LightFieldProblem,
    setting: LightFieldParams,
    seeds: Vec<u64>,
    /// SNRs (scene variance over noise) at which the MI is compared.
    snrs: Vec<f64>,
}

/// Which operator `lightfield-occluder-conditioning` conditions.
#[derive(Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
enum LightFieldProblem {
    /// The diffuse scene `s` to the observation: `B = A P`.
    DiffuseScene,
    /// The whole light field to the observation: `A`, over its nonzero singular values.
    LightField,
}

impl Check for LightFieldConditioning {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        self.setting.check()?;
        if self.seeds.is_empty() || self.snrs.is_empty() {
            return Err(out_of_range("seeds, snrs", "give at least one of each"));
        }
        Ok(())
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        use crate::nlos::lightfield::{mi_bits, singular_values};
        let op = |s: &crate::nlos::lightfield::LightFieldSetting| match self.problem {
            LightFieldProblem::DiffuseScene => s.diffuse(),
            LightFieldProblem::LightField => s.transfer(),
        };
        // Condition over the nonzero spectrum (relative 1e-12 of the largest: the operators
        // are small integer matrices, whose round-off is near 1e-15 of the largest).
        let cond = |sv: &[f64]| {
            let top = sv.first().copied().unwrap_or(0.0);
            let nz: Vec<f64> = sv.iter().copied().filter(|&v| v > 1e-12 * top).collect();
            (top / nz.last().copied().unwrap_or(f64::NAN), nz.len())
        };
        let open = singular_values(&op(&self.setting.setting(None)));
        let (c_open, r_open) = cond(&open);
        let mut conds = vec![];
        let mut ev = vec![format!(
            "no occluder: singular values {}",
            crate::claims::checks::fmt_vals(&open, 4)
        )];
        let mut mi_wins = vec![0usize; self.snrs.len()];
        for &seed in &self.seeds {
            let sv = singular_values(&op(&self.setting.setting(Some(seed))));
            let (c, r) = cond(&sv);
            conds.push((c, r));
            for (k, &g) in self.snrs.iter().enumerate() {
                mi_wins[k] += (mi_bits(&sv, g) > mi_bits(&open, g)) as usize;
            }
            ev.push(format!(
                "seed {seed}: condition {c:.4e} over {r} nonzero singular values; {}",
                crate::claims::checks::fmt_vals(&sv, 4)
            ));
        }
        let better = conds.iter().filter(|(c, _)| *c < c_open).count();
        let mut sorted: Vec<f64> = conds.iter().map(|c| c.0).collect();
        sorted.sort_by(f64::total_cmp);
        let median = if sorted.len() % 2 == 1 {
            sorted[sorted.len() / 2]
        } else {
            0.5 * (sorted[sorted.len() / 2 - 1] + sorted[sorted.len() / 2])
        };
        let (lo, hi) = conds
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), (c, _)| (a.min(*c), b.max(*c)));
        let summary = format!(
            "{}: without an occluder the condition number is {c_open:.4e} over {r_open} nonzero singular values; with a random occluder (open fraction {}) it is {lo:.4e} to {hi:.4e} (median {median:.4e}), smaller for {better} of {} occluders; the occluded MI is larger for {} of the occluders at SNR {:?}",
            match self.problem {
                LightFieldProblem::DiffuseScene => "diffuse scene to observation (B = A P)",
                LightFieldProblem::LightField => "light field to observation (A)",
            },
            self.setting.occluder.2,
            self.seeds.len(),
            mi_wins.iter().map(|w| w.to_string()).collect::<Vec<_>>().join(", "),
            self.snrs
        );
        let v = if median < c_open {
            Verdict::Holds
        } else {
            Verdict::Refuted
        };
        Ok(Outcome::new(v, summary).with_evidence(ev))
    }
}
