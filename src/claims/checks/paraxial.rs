//! Claims of seed 1.3: `half-light` and `paraxial-16pct`, the two facts behind the paraxial
//! approximation.

use crate::claims::params::Params;
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::info::quad::{integrate, integrate_to_infinity};
use std::f64::consts::PI;

fn ce(e: crate::info::InfoError) -> ClaimError {
    ClaimError::Check(e.to_string())
}

/// `half-light`: `int_R y / (2 pi (x^2 + y^2)) dx = 1/2` for every height `y > 0` (flatland),
/// and its 3D analogue `int_{R^2} z / (4 pi (r^2 + z^2)^{3/2}) = 1/2`, by quadrature.
pub fn half_light(p: &Params) -> Result<Outcome, ClaimError> {
    let tol = p.f64("tolerance")?;
    let mut ev = vec![];
    let mut worst = 0.0f64;
    for y in [1e-3, 0.1, 1.0, 3.0, 1e2, 1e4] {
        // Symmetric: twice the half line. Substitute x = y t so the peak stays at t ~ 1.
        let h = integrate_to_infinity(|t| 1.0 / (2.0 * PI * (t * t + 1.0)), 0.0, 1e-13).map_err(ce)?;
        let flat = 2.0 * h.value;
        // Also without rescaling, to exercise the mapping at every scale.
        let raw = 2.0
            * integrate_to_infinity(|x| y / (2.0 * PI * (x * x + y * y)), 0.0, 1e-13)
                .map_err(ce)?
                .value;
        let three = integrate_to_infinity(
            |r| 2.0 * PI * r * y / (4.0 * PI * (r * r + y * y).powf(1.5)),
            0.0,
            1e-13,
        )
        .map_err(ce)?;
        let e = (flat - 0.5).abs().max((raw - 0.5).abs()).max((three.value - 0.5).abs());
        worst = worst.max(e);
        ev.push(format!(
            "y = {y:e}: flatland {raw:.15} (rescaled {flat:.15}), 3D {:.15} (two-rule error {:.1e})",
            three.value, three.error
        ));
    }
    // A finite surface of half-width L catches (1/pi) atan(L / y): the light that misses it.
    for (l, y) in [(1.0, 3.0), (10.0, 1.0)] {
        let part = integrate(|x| y / (2.0 * PI * (x * x + y * y)), -l, l, 1e-13)
            .map_err(ce)?
            .value;
        ev.push(format!(
            "finite surface |x| <= {l} at y = {y}: {part:.12} = atan(L/y)/pi = {:.12}",
            (l / y).atan() / PI
        ));
    }
    let v = if worst <= tol { Verdict::Holds } else { Verdict::Refuted };
    Ok(Outcome::new(v, format!("every integral is 1/2 to {worst:.1e} (tolerance {tol:.0e})")).with_evidence(ev))
}

/// `paraxial-16pct`: a diffuse point source 3 m from the centre of a flat surface 2 m across;
/// how much does the surface's brightness vary? 3D: `I(r) ~ z / (r^2 + z^2)^{3/2}`.
pub fn paraxial_16pct(p: &Params) -> Result<Outcome, ClaimError> {
    let (z, radius) = (p.f64("distance")?, p.f64("radius")?);
    let printed = p.f64("printed_percent")?;
    let i3 = |r: f64| z / (4.0 * PI * (r * r + z * z).powf(1.5));
    let i2 = |x: f64| z / (2.0 * PI * (x * x + z * z));
    // The brightest and dimmest points over the surface (scanned; the extremes are the centre
    // and the rim since both laws decrease in r).
    let pts: Vec<f64> = (0..=1000).map(|k| radius * k as f64 / 1000.0).collect();
    let (max3, min3) = pts
        .iter()
        .map(|&r| i3(r))
        .fold((0.0f64, f64::INFINITY), |a, v| (a.0.max(v), a.1.min(v)));
    let (max2, min2) = pts
        .iter()
        .map(|&r| i2(r))
        .fold((0.0f64, f64::INFINITY), |a, v| (a.0.max(v), a.1.min(v)));
    let of_peak = 100.0 * (1.0 - min3 / max3);
    let of_rim = 100.0 * (max3 / min3 - 1.0);
    let flat = 100.0 * (1.0 - min2 / max2);
    let ev = vec![
        format!("3D: centre {max3:.6e}, rim {min3:.6e}: the rim is {of_peak:.2}% dimmer than the centre; the centre is {of_rim:.2}% brighter than the rim"),
        format!("the seed's comparison 1/9^(3/2) against 1/10^(3/2): {:.2}%", 100.0 * (1.0 - (9.0f64 / 10.0).powf(1.5))),
        format!("flatland (I = y/(2 pi (x^2 + y^2))): {flat:.2}% dimmer at the rim"),
    ];
    let closest = if (of_peak - printed).abs() < (of_rim - printed).abs() {
        of_peak
    } else {
        of_rim
    };
    let (v, s) = if (closest - printed).abs() <= 0.5 {
        (
            Verdict::Holds,
            format!("the variation is {closest:.2}%, about {printed}%"),
        )
    } else {
        (
            Verdict::HoldsCorrected,
            format!("the brightness varies by {of_peak:.1}% of the centre value ({of_rim:.1}% of the rim's), not {printed}%"),
        )
    };
    let mut o = Outcome::new(v, s).with_evidence(ev);
    if v == Verdict::HoldsCorrected {
        o = o.with_correction(format!(
            "read \"won't vary by more than about {:.0}%\": the rim is {of_peak:.1}% dimmer than the centre ({of_rim:.1}% measured from the rim); the bound of {printed}% holds but is not the value",
            of_peak
        ));
    }
    Ok(o)
}
