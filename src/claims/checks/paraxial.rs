//! Claims of thesis 1.3: `half-light` and `paraxial-16pct`, the two facts behind the paraxial
//! approximation.

use crate::claims::params::Check;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::info::quad::{integrate, integrate_to_infinity};
use serde::Deserialize;
use std::f64::consts::PI;

/// `half-light`: `int_R y / (2 pi (x^2 + y^2)) dx = 1/2` for every height `y > 0` (flatland),
/// and its 3D analogue `int_{R^2} z / (4 pi (r^2 + z^2)^{3/2}) = 1/2`, by quadrature.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HalfLight {
    heights: Vec<f64>,
    /// `[half-width L, height y]` of finite surfaces, compared with `atan(L/y)/pi`.
    finite: Vec<[f64; 2]>,
    tolerance: f64,
}

impl Check for HalfLight {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let mut ev = vec![];
        let mut worst = 0.0f64;
        for &y in &self.heights {
            // Symmetric: twice the half line. Rescaled (x = y t) and raw, to exercise the mapping.
            let flat_q = integrate_to_infinity(|t| 1.0 / (2.0 * PI * (t * t + 1.0)), 0.0, 1e-13)?;
            let raw_q = integrate_to_infinity(|x| y / (2.0 * PI * (x * x + y * y)), 0.0, 1e-13)?;
            let (flat, raw) = (2.0 * flat_q.value, 2.0 * raw_q.value);
            let flat_error = 2.0 * flat_q.error.max(raw_q.error);
            let three = integrate_to_infinity(
                |r| 2.0 * PI * r * y / (4.0 * PI * (r * r + y * y).powf(1.5)),
                0.0,
                1e-13,
            )?;
            let e = (flat - 0.5).abs().max((raw - 0.5).abs()).max((three.value - 0.5).abs());
            worst = worst.max(e);
            ev.push(format!(
                "y = {y:e}: flatland {raw:.15} (rescaled {flat:.15}; two-rule error {flat_error:.1e}), 3D {:.15} (two-rule error {:.1e})",
                three.value, three.error
            ));
        }
        let mut worst_finite = 0.0f64;
        for &[l, y] in &self.finite {
            let q = integrate(|x| y / (2.0 * PI * (x * x + y * y)), -l, l, 1e-13)?;
            let part = q.value;
            let exact = (l / y).atan() / PI;
            worst_finite = worst_finite.max((part - exact).abs());
            ev.push(format!(
                "finite surface |x| <= {l} at y = {y}: {part:.12} (two-rule error {:.1e}); atan(L/y)/pi = {exact:.12}: the rest misses it",
                q.error
            ));
        }
        let worst_all = worst.max(worst_finite);
        let v = if worst_all <= self.tolerance {
            Verdict::Holds
        } else {
            Verdict::Refuted
        };
        Ok(Outcome::new(
            v,
            format!(
                "every integral is 1/2 to {worst:.1e}, finite surfaces match atan(L/y)/pi to {worst_finite:.1e} (tolerance {:.0e})",
                self.tolerance
            ),
        )
        .with_evidence(ev))
    }
}

/// Which value a percentage variation is a percentage of.
#[derive(Debug, Clone, Copy, Deserialize, serde::Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Reference {
    /// Of the brightest value (the centre).
    Centre,
    /// Of the dimmest value (the rim).
    Rim,
    /// Of the mean of the two (the symmetric percent difference).
    Mean,
}

impl Reference {
    /// `100 (max - min) / reference`.
    fn percent(self, max: f64, min: f64) -> f64 {
        let r = match self {
            Reference::Centre => max,
            Reference::Rim => min,
            Reference::Mean => 0.5 * (max + min),
        };
        100.0 * (max - min) / r
    }
}

/// `paraxial-16pct`: a diffuse point source at distance `z` from the centre of a flat disc of
/// `radius`; how much does the disc's brightness vary? 3D law `I(r) ~ z / (r^2 + z^2)^{3/2}`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Paraxial16pct {
    distance: f64,
    radius: f64,
    printed_percent: f64,
    about: f64,
    reference: Reference,
    scan_points: u64,
}

impl Check for Paraxial16pct {
    fn run(&self) -> Result<Outcome, ClaimError> {
        let (z, radius) = (self.distance, self.radius);
        let law = |r: f64, z: f64| z / (4.0 * PI * (r * r + z * z).powf(1.5));
        // Scan the disc: both laws decrease in r, and the scan confirms the extremes.
        let pts: Vec<f64> = (0..=self.scan_points)
            .map(|k| radius * k as f64 / self.scan_points as f64)
            .collect();
        let extremes = |z: f64| {
            pts.iter()
                .map(|&r| law(r, z))
                .fold((0.0f64, f64::INFINITY), |a, v| (a.0.max(v), a.1.min(v)))
        };
        let (max3, min3) = extremes(z);
        let pct = self.reference.percent(max3, min3);
        // The crossover: the source distance at which this reading's variation is the printed
        // value (bisection; the variation falls as the source recedes).
        let var_at = |zz: f64| {
            let (a, b) = (law(0.0, zz), law(radius, zz));
            self.reference.percent(a, b)
        };
        let (mut lo, mut hi) = (radius * 1e-3, radius * 1e3);
        for _ in 0..200 {
            let mid = (lo * hi).sqrt();
            if var_at(mid) > self.printed_percent {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let z_star = (lo * hi).sqrt();
        let ev = vec![
            format!(
                "3D: centre {max3:.6e}, rim {min3:.6e}; the variation is {:.2}% of the centre, {:.2}% of the rim, {:.2}% of their mean; this reading: {}",
                Reference::Centre.percent(max3, min3),
                Reference::Rim.percent(max3, min3),
                Reference::Mean.percent(max3, min3),
                self.reference
            ),
            format!(
                "the variation measured against the {} equals {}% with the source at {z_star:.4} (here {z})",
                self.reference, self.printed_percent
            ),
        ];
        let (v, s) = if (pct - self.printed_percent).abs() <= self.about {
            (
                Verdict::Holds,
                format!(
                    "the variation is {pct:.2}% of the {} value: about {}% (within {} points)",
                    self.reference, self.printed_percent, self.about
                ),
            )
        } else {
            (
                Verdict::HoldsCorrected,
                format!(
                    "the variation is {pct:.2}% of the {} value, not about {}%",
                    self.reference, self.printed_percent
                ),
            )
        };
        let mut o = Outcome::new(v, s).with_evidence(ev);
        if v == Verdict::HoldsCorrected {
            o = o.with_correction(format!(
                "measured against the {} the brightness varies by {pct:.1}% ({:.1} points from {}%); it would be {}% with the source at {z_star:.3}",
                self.reference,
                (pct - self.printed_percent).abs(),
                self.printed_percent,
                self.printed_percent
            ));
        }
        Ok(o)
    }
}

super::display_by_name!(Reference);

/// Checker for `paraxial-consistent` (thesis 1.3, Fig 1-6, and 3.15): do the three statements of
/// where the paraxial approximation becomes reasonable agree?
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParaxialConsistent {
    /// Fig 1-6: `[dimension, surface width, source distance]`.
    figure: [f64; 3],
    /// The 3 m / 2 m example: `[dimension, surface width, source distance]`.
    example: [f64; 3],
    /// The rule of 3.15: distance over width.
    rule_ratio: f64,
    /// Variations whose source distance (in widths) is reported in both dimensions.
    reported_variations: Vec<f64>,
}

impl Check for ParaxialConsistent {
    fn run(&self) -> Result<Outcome, ClaimError> {
        use crate::sim::geometry::{height_for_variation, paraxial_variation};
        let v = |s: &[f64; 3]| paraxial_variation(s[1] / 2.0, s[2], s[0] as usize);
        let (fig, ex) = (v(&self.figure), v(&self.example));
        // The rule in the dimension of each example, on a unit width.
        let rule_fig = paraxial_variation(0.5, self.rule_ratio, self.figure[0] as usize);
        let rule_ex = paraxial_variation(0.5, self.rule_ratio, self.example[0] as usize);
        let world = |d: f64| if d as usize == 1 { "flatland" } else { "3D" };
        let ev = vec![
            format!(
                "Fig 1-6 ({}, width {}, source at {}): the brightness varies by {:.2}% of its mean",
                world(self.figure[0]),
                self.figure[1],
                self.figure[2],
                100.0 * fig
            ),
            format!(
                "the example ({}, width {}, source at {}): {:.2}%",
                world(self.example[0]),
                self.example[1],
                self.example[2],
                100.0 * ex
            ),
            format!(
                "the rule (distance {} widths): {:.2}% in flatland, {:.2}% in 3D",
                self.rule_ratio,
                100.0 * paraxial_variation(0.5, self.rule_ratio, 1),
                100.0 * paraxial_variation(0.5, self.rule_ratio, 2)
            ),
            format!(
                "the distance (in widths) for a given variation (flatland, 3D): {}",
                self.reported_variations
                    .iter()
                    .map(|&v| format!(
                        "{}%: {:.3}, {:.3}",
                        100.0 * v,
                        height_for_variation(v, 1),
                        height_for_variation(v, 2)
                    ))
                    .collect::<Vec<_>>()
                    .join("; ")
            ),
        ];
        let consistent = rule_fig <= fig && rule_ex <= ex;
        let s = format!(
            "the rule of 3.15 (distance {} widths) accepts a variation of {:.2}% in the figure's dimension and {:.2}% in the example's, against {:.2}% at Fig 1-6's 'reasonable' distance and {:.2}% in the 3 m / 2 m example: {}",
            self.rule_ratio,
            100.0 * rule_fig,
            100.0 * rule_ex,
            100.0 * fig,
            100.0 * ex,
            if consistent { "the rule is the stricter, so the three agree" } else { "the rule is laxer than an example it should cover" }
        );
        Ok(Outcome::new(
            if consistent {
                Verdict::Supported
            } else {
                Verdict::Refuted
            },
            s,
        )
        .with_evidence(ev))
    }
}
