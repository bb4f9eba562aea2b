//! Corner-location errors of the edge camera (thesis 4.2.1, Figs 4-7 to 4-11).
//!
//! **Frame.** The true corner is the origin. The angle `theta` of a hidden point source is
//! measured from the axis `e_y` (the floor ray that sees none of the hidden scene, `theta = 0`)
//! towards `e_x` (`theta = pi/2`, the floor ray along the wall's plane, which sees all of it);
//! the wall is the half-line `{x <= 0 on the e_x axis}` behind the corner, that is the points
//! `(x, y)` with `y = 0, x < 0` in the coordinates `P = x e_x + y e_y`, and the hidden quadrant
//! is `{x < 0, y < 0}`. These are the thesis' names: a corner placed at `(dx, dy)` gives the
//! printed `I_max = 1 - dy tan(theta) + dx` at `r = 1` (thesis line 4420).
//!
//! **Visibility.** A floor point `P` sees a far source in direction `-(sin theta, cos theta)`
//! unless the ray from `P` towards it crosses the wall: for `y > 0` the ray meets the line `y = 0`
//! at `x = x_P - y_P tan(theta)`, and is blocked when that is `<= 0`. So a floor point with
//! `y > 0` is lit iff `x cos(theta) - y sin(theta) > 0`: the side of the shadow line through the
//! corner at angle `theta`. Points with `y <= 0` (the wall's side of the corner, including the
//! hidden quadrant) are lit: nothing stands between them and the hidden scene.
//!
//! **The estimate.** Hinged at the false corner `c = (dx, dy)`, the wedge intensity at sweep
//! angle `phi` is the lit fraction of the floor segment `c + t (sin phi, cos phi)`,
//! `0 <= t <= r` (Fig 4-9); `I_max` is its maximum over `phi in [0, pi/2]`, and the estimate
//! `phi_hat` is where it first reaches `I_max / 2`.
//!
//! **Closed form** (derived here; the OCR of lines 4420-4428 keeps only fragments). Let
//! `s = dx cos(theta) - dy sin(theta)`, the signed distance of the false corner from the shadow
//! line (positive on the lit side), and `sigma = s / r`. Along the segment the distance grows as
//! `s + t sin(phi - theta)`, so, while the segment stays in `y > 0` or on its lit side:
//!
//! - **dark side** (`s < 0`): `I(phi) = max(0, 1 + sigma / sin(phi - theta))` for `phi > theta`,
//!   `0` below; the maximum is at `phi = pi/2`: `I_max = 1 + sigma / cos(theta)`
//!   (`= 1 + dx - dy tan(theta)` at `r = 1`, the printed form), and
//!   `phi_hat - theta = asin(2 sigma cos(theta) / (sigma - cos(theta)))`. This is the
//!   authors' script (adamyedidia/lux `src/corner_error.py`, `computePhi`) rewritten.
//! - **lit side** (`s > 0`): the segment is wholly lit for `phi >= theta`, so `I_max = 1`, not
//!   the printed form (which exceeds 1 there); `I(phi) = min(1, sigma / sin(theta - phi))`
//!   below, and `phi_hat - theta = -asin(2 sigma)` while `2 sigma <= sin(theta)`; beyond that
//!   `I(0) >= 1/2` and the estimate is `phi_hat = 0`.
//!
//! Both agree to first order, `phi_hat - theta = -2 sigma + O(sigma^2)`; the second-order terms
//! differ (`-2 sigma^2 / cos(theta)` on the dark side, none on the lit side). For
//! `(dx, dy) ~ N(0, diag(sx^2, sy^2))`, `sigma ~ N(0, v)` with
//! `v = (sx^2 cos^2(theta) + sy^2 sin^2(theta)) / r^2`, so the error has standard deviation
//! `2 sqrt(v)` (`2 sx / r` at `theta = 0`, `2 sy / r` at `pi/2`, `2 s / r` for all `theta`
//! when `sx = sy = s`) and mean `-v / cos(theta) + O(v^2)`: zero only to first order.
//!
//! **Domain.** The closed forms hold while the false corner is outside the hidden quadrant
//! (`dx >= 0` or `dy >= 0`), `-sigma < cos(theta)` on the dark side (else `I_max <= 0`: the
//! segment never reaches the lit side) and `theta in (0, pi/2)`. [`domain`] names the case.
//! Inside the hidden quadrant (a quarter of all false corners when `dx` and `dy` are centred),
//! the first part of every segment lies on the hidden side of the wall's line, where the floor
//! sees the source directly, so the intensity gains a lit stretch the printed form does not
//! have; [`intensity`] computes it exactly (two linear conditions along the segment) and
//! [`phi_hat_numeric`] finds its `I_max / 2` crossing. The toy model is the thesis' (Figs 4-7 to
//! 4-10): the light the projection plane receives, whatever a camera would see of it.

use std::f64::consts::FRAC_PI_2;

/// Which closed form applies to a false corner, or why none does ([`domain`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Side {
    /// On the shadow line's dark side, within reach: the printed form.
    Dark,
    /// On the lit side with `2 sigma <= sin(theta)`: `I_max = 1`.
    Lit,
    /// On the lit side with `2 sigma > sin(theta)`: the estimate clips to `phi = 0`.
    LitClipped,
    /// On the dark side with `-sigma >= cos(theta)`: no segment reaches the lit side.
    Unreachable,
    /// Inside the hidden quadrant (`dx < 0` and `dy < 0`): no closed form.
    HiddenQuadrant,
}

/// The signed distance `sigma = (dx cos(theta) - dy sin(theta)) / r` of the false corner from
/// the shadow line, in units of the floor radius (positive: lit side).
pub fn sigma(theta: f64, dx: f64, dy: f64, r: f64) -> f64 {
    (dx * theta.cos() - dy * theta.sin()) / r
}

/// The case of a false corner at `(dx, dy)` for a source at `theta` (module docs, "Domain").
pub fn domain(theta: f64, dx: f64, dy: f64, r: f64) -> Side {
    if dx < 0.0 && dy < 0.0 {
        return Side::HiddenQuadrant;
    }
    let s = sigma(theta, dx, dy, r);
    if s < 0.0 {
        if -s >= theta.cos() {
            Side::Unreachable
        } else {
            Side::Dark
        }
    } else if 2.0 * s <= theta.sin() {
        Side::Lit
    } else {
        Side::LitClipped
    }
}

/// `I_max` in closed form: `1 + sigma / cos(theta)` on the dark side, `1` on the lit side
/// (`None` where no closed form applies). The thesis prints the dark-side form for every false
/// corner (line 4420).
pub fn i_max(theta: f64, dx: f64, dy: f64, r: f64) -> Option<f64> {
    match domain(theta, dx, dy, r) {
        Side::Dark => Some(1.0 + sigma(theta, dx, dy, r) / theta.cos()),
        Side::Lit | Side::LitClipped => Some(1.0),
        Side::Unreachable | Side::HiddenQuadrant => None,
    }
}

/// The printed `I_max = 1 + (dx - dy tan(theta)) / r` (thesis line 4420, lux `maxLight / r`).
pub fn i_max_printed(theta: f64, dx: f64, dy: f64, r: f64) -> f64 {
    1.0 + (dx - dy * theta.tan()) / r
}

/// The estimated angle `phi_hat(theta, dx, dy, r)`, clipped to `[0, pi/2]`: the closed form
/// (module docs) on the dark and lit sides; inside the hidden quadrant, where no closed form
/// applies, the `I_max / 2` crossing of the exact wedge intensity [`intensity`] ([`phi_hat_numeric`]).
/// `None` where the segment never reaches the lit side.
pub fn phi_hat(theta: f64, dx: f64, dy: f64, r: f64) -> Option<f64> {
    let s = sigma(theta, dx, dy, r);
    let c = theta.cos();
    let v = match domain(theta, dx, dy, r) {
        Side::Dark => theta + (2.0 * s * c / (s - c)).clamp(-1.0, 1.0).asin(),
        Side::Lit => theta - (2.0 * s).asin(),
        Side::LitClipped => 0.0,
        Side::HiddenQuadrant => return phi_hat_numeric(theta, (dx, dy), r).0,
        Side::Unreachable => return None,
    };
    Some(v.clamp(0.0, FRAC_PI_2))
}

/// The length of `{t in [lo, hi] : a + b t > 0}`.
fn positive_length(a: f64, b: f64, lo: f64, hi: f64) -> f64 {
    if hi <= lo {
        return 0.0;
    }
    if b == 0.0 {
        return if a > 0.0 { hi - lo } else { 0.0 };
    }
    let root = -a / b;
    if b > 0.0 {
        (hi - root.max(lo)).max(0.0)
    } else {
        (root.min(hi) - lo).max(0.0)
    }
}

/// The exact wedge intensity at sweep angle `phi`: the lit fraction of the segment
/// `c + t (sin phi, cos phi)`, `0 <= t <= r`, from [`lit`]'s two linear conditions (the part with
/// `y <= 0`, all lit, plus the part with `y > 0` on the shadow line's lit side).
pub fn intensity(theta: f64, (dx, dy): (f64, f64), r: f64, phi: f64) -> f64 {
    let cp = phi.cos();
    // y(t) = dy + t cp; the distance to the shadow line f(t) = s0 + t sin(phi - theta).
    let s0 = dx * theta.cos() - dy * theta.sin();
    let ds = (phi - theta).sin();
    // Split [0, r] at the crossing of y = 0.
    let t_y = if cp > 0.0 {
        (-dy / cp).clamp(0.0, r)
    } else if dy <= 0.0 {
        r
    } else {
        0.0
    };
    let (below, above) = if dy <= 0.0 {
        ((0.0, t_y), (t_y, r))
    } else {
        ((0.0, 0.0), (0.0, r))
    };
    let lit_len = (below.1 - below.0) + positive_length(s0, ds, above.0, above.1);
    lit_len / r
}

/// The `I_max / 2` crossing of the exact [`intensity`], found numerically: `I_max` by a sweep
/// of 256 angles refined by golden section around the best, then the first sweep angle
/// reaching `I_max / 2`, refined by 48 bisections (to about `1e-17` rad). The intensity is
/// piecewise smooth with at most three pieces over the sweep, so a feature narrower than the
/// sweep's step (0.35 degrees) would need a false corner within about `r sin(0.006)` of a
/// shadow-line crossing; the tests compare it with the sampled ray geometry. Returns
/// `(phi_hat, I_max)`.
pub fn phi_hat_numeric(theta: f64, corner: (f64, f64), r: f64) -> (Option<f64>, f64) {
    const SWEEP: usize = 256;
    let f = |p: f64| intensity(theta, corner, r, p);
    let grid: Vec<f64> = (0..=SWEEP).map(|i| FRAC_PI_2 * i as f64 / SWEEP as f64).collect();
    let values: Vec<f64> = grid.iter().map(|&p| f(p)).collect();
    let best = (0..=SWEEP)
        .max_by(|&a, &b| values[a].total_cmp(&values[b]))
        .unwrap_or(0);
    let (lo, hi) = (grid[best.saturating_sub(1)], grid[(best + 1).min(SWEEP)]);
    let refined: Result<f64, std::convert::Infallible> = crate::stats::golden_max(|p| Ok(f(p)), lo, hi, 48);
    let top = values[best].max(refined.map(f).unwrap_or(0.0));
    if top <= 0.0 {
        return (None, 0.0);
    }
    (first_crossing(&grid, &values, top / 2.0, 48, f), top)
}

/// The printed estimate applied on every side (the dark-side form; lux `computePhi`), clipped
/// to `[0, pi/2]` as the script does; `None` where its arcsine has no value.
pub fn phi_hat_printed(theta: f64, dx: f64, dy: f64, r: f64) -> Option<f64> {
    let s = sigma(theta, dx, dy, r);
    let c = theta.cos();
    let x = 2.0 * s * c / (s - c);
    (x.abs() <= 1.0).then(|| (theta + x.asin()).clamp(0.0, FRAC_PI_2))
}

/// The first-order error law: `phi_hat - theta ~ N(-v / cos(theta), 4 v)` with
/// `v = (sx^2 cos^2 theta + sy^2 sin^2 theta) / r^2`. Returns `(mean, standard deviation)`.
pub fn error_law(theta: f64, sx: f64, sy: f64, r: f64) -> (f64, f64) {
    let v = (sx * sx * theta.cos().powi(2) + sy * sy * theta.sin().powi(2)) / (r * r);
    (-v / theta.cos(), 2.0 * v.sqrt())
}

/// Whether the floor point `(x, y)` sees a source at `theta` (module docs, "Visibility"), by
/// intersecting the ray from the point towards the source with the wall.
pub fn lit(theta: f64, x: f64, y: f64) -> bool {
    if y <= 0.0 {
        return true;
    }
    // The ray (x, y) - t (sin theta, cos theta) reaches y = 0 at t = y / cos(theta).
    let c = theta.cos();
    if c <= 0.0 {
        return true;
    }
    x - y * theta.tan() > 0.0
}

/// The wedge intensity by ray geometry: the lit fraction of `samples` points (midpoints) of the
/// segment `c + t (sin phi, cos phi)`, `0 <= t <= r`, each decided by [`lit`].
pub fn wedge_intensity(theta: f64, (dx, dy): (f64, f64), r: f64, phi: f64, samples: usize) -> f64 {
    let (sp, cp) = phi.sin_cos();
    let lit_count = (0..samples)
        .filter(|&i| {
            let t = r * (i as f64 + 0.5) / samples as f64;
            lit(theta, dx + t * sp, dy + t * cp)
        })
        .count();
    lit_count as f64 / samples as f64
}

/// The estimate by ray geometry alone (no closed form): `I_max` as the largest
/// [`wedge_intensity`] over `sweep` angles in `[0, pi/2]`, then the first sweep angle whose
/// intensity reaches `I_max / 2`, refined by bisection between it and its predecessor.
/// Returns `(phi_hat, I_max)`; `phi_hat` is `None` when the wedge is never lit.
pub fn phi_hat_by_rays(theta: f64, corner: (f64, f64), r: f64, sweep: usize, samples: usize) -> (Option<f64>, f64) {
    let grid: Vec<f64> = (0..=sweep).map(|i| FRAC_PI_2 * i as f64 / sweep as f64).collect();
    let values: Vec<f64> = grid
        .iter()
        .map(|&p| wedge_intensity(theta, corner, r, p, samples))
        .collect();
    let top = values.iter().cloned().fold(0.0, f64::max);
    if top <= 0.0 {
        return (None, 0.0);
    }
    let f = |p: f64| wedge_intensity(theta, corner, r, p, samples);
    (first_crossing(&grid, &values, top / 2.0, 40, f), top)
}

/// The first angle where a sweep's intensity reaches `half`: the first grid point with
/// `values >= half` (0 when it is the first), refined by `steps` bisections of `f` between it and
/// its predecessor; `None` when no grid point reaches it.
fn first_crossing(grid: &[f64], values: &[f64], half: f64, steps: usize, f: impl Fn(f64) -> f64) -> Option<f64> {
    let first = values.iter().position(|&v| v >= half)?;
    if first == 0 {
        return Some(0.0);
    }
    let (mut lo, mut hi) = (grid[first - 1], grid[first]);
    for _ in 0..steps {
        let mid = 0.5 * (lo + hi);
        if f(mid) >= half {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// Monte Carlo of the error `phi_hat - theta` for corners drawn from `N(0, diag(sx^2, sy^2))`:
/// mean, standard deviation and the standard error of the mean, over `samples` seeded draws.
/// `estimate` maps `(dx, dy)` to `phi_hat` (the closed form, the printed form or the ray
/// geometry); draws it cannot estimate are counted in `.3`.
pub fn error_moments(
    theta: f64,
    (sx, sy): (f64, f64),
    samples: usize,
    seed: u64,
    estimate: impl Fn(f64, f64) -> Option<f64>,
) -> ErrorMoments {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let (mut sum, mut sum2, mut count, mut skipped) = (0.0f64, 0.0f64, 0usize, 0usize);
    for _ in 0..samples {
        let dx: f64 = sx * rng.sample::<f64, _>(rand_distr::StandardNormal);
        let dy: f64 = sy * rng.sample::<f64, _>(rand_distr::StandardNormal);
        match estimate(dx, dy) {
            Some(p) => {
                let e = p - theta;
                sum += e;
                sum2 += e * e;
                count += 1;
            }
            None => skipped += 1,
        }
    }
    // Errors are O(sigma) and their mean O(sigma^2): the one-pass sums lose about
    // eps (std / mean)^2 relative in the variance, far below the sampling error here.
    let n = count.max(1) as f64;
    let mean = sum / n;
    let var = ((sum2 - n * mean * mean) / (n - 1.0).max(1.0)).max(0.0);
    ErrorMoments {
        mean,
        std: var.sqrt(),
        se_mean: (var / n).sqrt(),
        skipped,
        count,
    }
}

/// The moments [`error_moments`] returns.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ErrorMoments {
    /// Mean of `phi_hat - theta`.
    pub mean: f64,
    /// Its standard deviation.
    pub std: f64,
    /// Standard error of the mean.
    pub se_mean: f64,
    /// Draws without an estimate.
    pub skipped: usize,
    /// Draws used.
    pub count: usize,
}

/// Which estimate of `phi_hat` a Monte Carlo uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Estimate {
    /// The `I_max / 2` crossing of the wedge intensity ([`phi_hat`]): the thesis' definition.
    Geometric,
    /// The printed (dark-side) closed form on every side ([`phi_hat_printed`]): how the
    /// authors' script computed it.
    Printed,
}

impl Estimate {
    /// `phi_hat` under this estimate.
    pub fn phi(self, theta: f64, dx: f64, dy: f64, r: f64) -> Option<f64> {
        match self {
            Estimate::Geometric => phi_hat(theta, dx, dy, r),
            Estimate::Printed => phi_hat_printed(theta, dx, dy, r),
        }
    }

    /// The second-order mean of `phi_hat - theta`: `-v / cos(theta)` for the geometric estimate
    /// (the `-2 sigma^2 / cos(theta)` term on the dark half only), `-2 v / cos(theta)` for the
    /// printed form (that term on both halves); `v` as in [`error_law`].
    pub fn mean_law(self, theta: f64, sx: f64, sy: f64, r: f64) -> f64 {
        let (m, _) = error_law(theta, sx, sy, r);
        match self {
            Estimate::Geometric => m,
            Estimate::Printed => 2.0 * m,
        }
    }

    /// The second-order standard deviation of `phi_hat - theta`. Geometric: the error is
    /// `-2 sigma - 2 sigma^2 / cos(theta)` on the dark half and `-2 sigma + O(sigma^3)` on the
    /// lit half, so `E e^2 = 4 v - (8 / cos theta) E[|sigma|^3; sigma < 0]
    /// = 4 v - 8 sqrt(2 / pi) v^(3/2) / cos(theta)`, and the standard deviation is
    /// `2 sqrt(v) (1 - sqrt(2 / pi) sqrt(v) / cos(theta))`. Printed: the `sigma^2` term on both
    /// halves is uncorrelated with `sigma`, so `2 sqrt(v)` to this order.
    pub fn std_law(self, theta: f64, sx: f64, sy: f64, r: f64) -> f64 {
        let (_, s) = error_law(theta, sx, sy, r);
        match self {
            Estimate::Geometric => s * (1.0 - (2.0 / std::f64::consts::PI).sqrt() * (s / 2.0) / theta.cos()),
            Estimate::Printed => s,
        }
    }
}

/// One row of a corner-error Monte Carlo: the source angle, the measured moments and the
/// laws beside them.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ErrorRow {
    /// Source angle.
    pub theta: f64,
    /// Measured moments of `phi_hat - theta`.
    pub moments: ErrorMoments,
    /// Second-order mean law ([`Estimate::mean_law`]).
    pub mean_law: f64,
    /// First-order standard deviation `2 sqrt(v)` ([`error_law`]).
    pub std_law: f64,
    /// Second-order standard deviation ([`Estimate::std_law`]).
    pub std_law_2: f64,
}

/// The error moments at every `theta`, each from its own seeded stream (`seed + index`).
pub fn error_table(
    thetas: &[f64],
    (sx, sy): (f64, f64),
    r: f64,
    samples: usize,
    seed: u64,
    estimate: Estimate,
) -> Vec<ErrorRow> {
    thetas
        .iter()
        .enumerate()
        .map(|(i, &theta)| ErrorRow {
            theta,
            moments: error_moments(theta, (sx, sy), samples, seed.wrapping_add(i as u64), |dx, dy| {
                estimate.phi(theta, dx, dy, r)
            }),
            mean_law: estimate.mean_law(theta, sx, sy, r),
            std_law: error_law(theta, sx, sy, r).1,
            std_law_2: estimate.std_law(theta, sx, sy, r),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    #[test]
    fn closed_form_matches_ray_geometry_on_every_side() {
        // Random (theta, dx, dy, r), including false corners on both sides of the shadow line,
        // near it, behind the wall's plane (dx < 0 or dy < 0 alone) and at clipping: the closed
        // form against the estimate found by ray geometry alone.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut seen = std::collections::BTreeMap::new();
        for _ in 0..150 {
            let theta = rng.random_range(0.05..1.5);
            let r = rng.random_range(0.5..3.0);
            let scale = [0.01, 0.05, 0.2][rng.random_range(0..3)] * r;
            let (dx, dy) = (rng.random_range(-scale..scale), rng.random_range(-scale..scale));
            let side = domain(theta, dx, dy, r);
            *seen.entry(format!("{side:?}")).or_insert(0) += 1;
            if side == Side::Unreachable {
                continue;
            }
            let (rays, top) = phi_hat_by_rays(theta, (dx, dy), r, 300, 8_000);
            let closed = phi_hat(theta, dx, dy, r).unwrap();
            let rays = rays.unwrap();
            // The segment is sampled at 8000 midpoints: intensities within 1.25e-4, so angles
            // within about 1.25e-4 / |dI/dphi|, below 2e-3 here.
            assert!(
                (closed - rays).abs() < 2e-3,
                "{side:?} theta {theta} d ({dx}, {dy}) r {r}: {closed} vs {rays}"
            );
            let exact_top = i_max(theta, dx, dy, r).unwrap_or_else(|| phi_hat_numeric(theta, (dx, dy), r).1);
            assert!((exact_top - top).abs() < 1e-3, "{side:?}: I_max {exact_top} vs {top}");
        }
        for side in ["Dark", "Lit", "HiddenQuadrant"] {
            assert!(
                seen.get(side).copied().unwrap_or(0) > 20,
                "{side} exercised only {seen:?}"
            );
        }
    }

    #[test]
    fn exact_intensity_equals_the_sampled_segment() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
        for _ in 0..2000 {
            let theta = rng.random_range(0.01..1.56);
            let phi = rng.random_range(0.0..FRAC_PI_2);
            let r = rng.random_range(0.2..2.0);
            let c = (rng.random_range(-0.5..0.5), rng.random_range(-0.5..0.5));
            let sampled = wedge_intensity(theta, c, r, phi, 20_000);
            let exact = intensity(theta, c, r, phi);
            assert!(
                (sampled - exact).abs() <= 1.0 / 20_000.0 + 1e-12,
                "theta {theta} phi {phi} c {c:?}: {sampled} vs {exact}"
            );
        }
    }

    #[test]
    fn printed_i_max_is_wrong_on_the_lit_side_only() {
        let (theta, r) = (0.7, 1.0);
        // Dark side: dx - dy tan(theta) < 0.
        let (dx, dy) = (-0.01, 0.02);
        assert_eq!(domain(theta, dx, dy, r), Side::Dark);
        let (_, top) = phi_hat_by_rays(theta, (dx, dy), r, 200, 50_000);
        assert!((i_max_printed(theta, dx, dy, r) - top).abs() < 1e-4);
        // Lit side: the printed form exceeds 1, the ray geometry gives 1.
        let (dx, dy) = (0.02, 0.0);
        assert_eq!(domain(theta, dx, dy, r), Side::Lit);
        let (_, top) = phi_hat_by_rays(theta, (dx, dy), r, 200, 50_000);
        assert!(
            i_max_printed(theta, dx, dy, r) > 1.01 && (top - 1.0).abs() < 1e-12,
            "{top}"
        );
    }

    #[test]
    fn the_error_law_matches_the_closed_form_at_small_sigma() {
        // Monte Carlo of the closed form against N(-v / cos theta, 4 v).
        for &(theta, sx, sy) in &[(0.3, 0.01, 0.01), (1.0, 0.001, 0.01), (0.5, 0.02, 0.005)] {
            let m = error_moments(theta, (sx, sy), 200_000, 3, |dx, dy| phi_hat(theta, dx, dy, 1.0));
            let (mean, std) = error_law(theta, sx, sy, 1.0);
            assert!((m.std - std).abs() < 0.01 * std, "{theta}: std {} vs {std}", m.std);
            assert!(
                (m.mean - mean).abs() < 4.0 * m.se_mean + 0.05 * mean.abs(),
                "{theta}: mean {} vs {mean} (se {})",
                m.mean,
                m.se_mean
            );
        }
    }
}
