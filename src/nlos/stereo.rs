//! The doorway (stereo) camera: depth and lateral position from the two door edges' angles
//! (thesis 4.2.2, Figs 4-12 to 4-14; the setting of Bouman et al. 2017, "Turning corners into
//! cameras", section on stereo).
//!
//! **Geometry.** The doorway's two vertical edges are corners at `(0, 0)` and `(B, 0)` (baseline
//! `B`, a wall of zero thickness); a hidden object stands at lateral position `x` and depth
//! `z > 0`. Each edge is an edge camera ([`super::corner_error`]) measuring the angle of the
//! object from the depth axis, towards the other edge:
//!
//! `theta_1 = atan2(x, z)`, `theta_2 = atan2(B - x, z)`.
//!
//! **Triangulation.** `tan(theta_1) = x / z` and `tan(theta_2) = (B - x) / z`, so
//!
//! `z = B / (tan(theta_1) + tan(theta_2))`, `x = z tan(theta_1)`,
//!
//! exact for noiseless angles (the disparity `tan(theta_1) + tan(theta_2) = B / z`).
//!
//! **Corner errors.** Edge `i` misplaced by `(dx_i, dy_i)` in its own edge-camera frame
//! estimates `phi_hat(theta_i, dx_i, dy_i, r)` ([`super::corner_error::phi_hat`]). The right
//! edge's frame is the left one's mirror image, and an object outside the door's span
//! (`x < 0` or `x > B`) has one negative angle, handled by the mirror symmetry
//! `phi_hat(-theta, dx, dy) = -phi_hat(theta, -dx, dy)` (the sign handling of the authors'
//! simulation, adamyedidia/lux `src/corner_error.py`).

//! **Wall thickness** `T` (the door's jambs are the rectangles `x <= 0` and `x >= B` over
//! `0 <= y <= T`, the floor on the side `y < 0`, the hidden scene at depths `z > T`). The shadow
//! line an edge casts grazes the jamb corner that the object's rays pass last: for an object on
//! the door's side of the left jamb (`x >= 0`) the ray through `(0, T)` would continue into the
//! jamb's floor-side face, so the grazing corner is `(0, 0)`; for an object behind the left wall
//! (`x < 0`) the ray through `(0, 0)` would cross the jamb, so it is `(0, T)`. Likewise on the
//! right. With the effective corners at depths `t_1, t_2 in {0, T}`, chosen by the signs of the
//! angles (observable), `tan(theta_1) = x / (z - t_1)` and `tan(theta_2) = (B - x) / (z - t_2)`, so
//!
//! `z = (B + t_1 tan(theta_1) + t_2 tan(theta_2)) / (tan(theta_1) + tan(theta_2))`,
//!
//! `x = (z - t_1) tan(theta_1)`; `T = 0` is the formula above. The authors' real-data code makes
//! the same correction (adamyedidia/lux `edge-imaging/stereo_cam/matchTracks.m`: the baseline
//! reduced by the door's width times the cotangent of the other angle, the depth shifted by it).

use super::corner_error::phi_hat;

/// The effective corner depths `(t_1, t_2)` for angles of the given signs (module docs).
fn corner_depths(thickness: f64, theta_1: f64, theta_2: f64) -> (f64, f64) {
    (
        if theta_1 >= 0.0 { 0.0 } else { thickness },
        if theta_2 >= 0.0 { 0.0 } else { thickness },
    )
}

/// The two edges' angles of an object at `(x, z)`, `z > thickness`, through a door of width `b`
/// in a wall of the given thickness (module docs, "Wall thickness").
pub fn angles_thick(b: f64, thickness: f64, x: f64, z: f64) -> (f64, f64) {
    let t1 = if x >= 0.0 { 0.0 } else { thickness };
    let t2 = if x <= b { 0.0 } else { thickness };
    (x.atan2(z - t1), (b - x).atan2(z - t2))
}

/// Triangulate `(x, z)` through a wall of the given thickness; `None` when the rays do not meet
/// beyond the wall. With a thick wall the disparity `tan(theta_1) + tan(theta_2)` may be
/// negative (an object far behind one wall), and it is zero when the object lies on the line
/// through the two effective corners, where the two angles cannot place it.
pub fn triangulate_thick(b: f64, thickness: f64, theta_1: f64, theta_2: f64) -> Option<(f64, f64)> {
    let (t1, t2) = corner_depths(thickness, theta_1, theta_2);
    let (a1, a2) = (theta_1.tan(), theta_2.tan());
    let disparity = a1 + a2;
    if disparity.is_nan() || disparity == 0.0 || !disparity.is_finite() {
        return None;
    }
    let z = (b + t1 * a1 + t2 * a2) / disparity;
    (z > thickness).then_some(((z - t1) * a1, z))
}

/// The two edges' angles of an object at lateral position `x`, depth `z > 0`, baseline `b`.
pub fn angles(b: f64, x: f64, z: f64) -> (f64, f64) {
    (x.atan2(z), (b - x).atan2(z))
}

/// Triangulate `(x, z)` from the two angles (module docs); `None` when the rays do not meet in
/// front of the door (`tan(theta_1) + tan(theta_2) <= 0`).
pub fn triangulate(b: f64, theta_1: f64, theta_2: f64) -> Option<(f64, f64)> {
    let disparity = theta_1.tan() + theta_2.tan();
    if disparity.is_nan() || disparity <= 0.0 || !disparity.is_finite() {
        return None;
    }
    let z = b / disparity;
    Some((z * theta_1.tan(), z))
}

/// One edge's estimated angle with a corner error, extended to negative angles by mirror
/// symmetry (module docs).
pub fn estimated_angle(theta: f64, (dx, dy): (f64, f64), r: f64) -> Option<f64> {
    if theta >= 0.0 {
        phi_hat(theta, dx, dy, r)
    } else {
        phi_hat(-theta, -dx, dy, r).map(|p| -p)
    }
}

/// The estimated `(x, z)` of an object at `(x, z)` when the edges are misplaced by `e1` and `e2`
/// (each in its own frame), floor radius `r`.
pub fn estimated_position(b: f64, (x, z): (f64, f64), e1: (f64, f64), e2: (f64, f64), r: f64) -> Option<(f64, f64)> {
    let (t1, t2) = angles(b, x, z);
    triangulate(b, estimated_angle(t1, e1, r)?, estimated_angle(t2, e2, r)?)
}

/// First-order depth error of angle errors `(e1, e2)`: `dz = -(z^2 / B) (sec^2 theta_1 e1 +
/// sec^2 theta_2 e2)`, from `z = B / (tan theta_1 + tan theta_2)`.
pub fn depth_sensitivity(b: f64, x: f64, z: f64) -> (f64, f64) {
    let (t1, t2) = angles(b, x, z);
    let k = -z * z / b;
    (k / t1.cos().powi(2), k / t2.cos().powi(2))
}

/// The first-order standard deviation of the depth for independent corner errors
/// `N(0, sigma^2)` in each coordinate of each edge: each edge's angle error has standard
/// deviation `2 sigma / r` ([`super::corner_error::error_law`] with equal sigmas), so
/// `std(z_hat) = (2 sigma / r) sqrt(k_1^2 + k_2^2)` with `k_i` from [`depth_sensitivity`].
pub fn depth_std_law(b: f64, (x, z): (f64, f64), sigma: f64, r: f64) -> f64 {
    let (k1, k2) = depth_sensitivity(b, x, z);
    2.0 * sigma / r * (k1 * k1 + k2 * k2).sqrt()
}

/// Depth statistics of many corner-error draws: mean error, standard deviation, standard error.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DepthMoments {
    /// Mean of `z_hat - z`.
    pub bias: f64,
    /// Standard deviation of `z_hat`.
    pub std: f64,
    /// Standard error of the bias.
    pub se: f64,
    /// Draws whose rays did not meet.
    pub failed: usize,
}

/// Monte Carlo of the depth estimate for independent corner errors `N(0, sigma^2)` in each
/// coordinate of each edge, `samples` seeded draws.
pub fn depth_moments(b: f64, (x, z): (f64, f64), sigma: f64, r: f64, samples: usize, seed: u64) -> DepthMoments {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut g = || sigma * rng.sample::<f64, _>(rand_distr::StandardNormal);
    let (mut sum, mut sum2, mut count, mut failed) = (0.0f64, 0.0f64, 0usize, 0usize);
    for _ in 0..samples {
        let (e1, e2) = ((g(), g()), (g(), g()));
        match estimated_position(b, (x, z), e1, e2, r) {
            Some((_, zh)) => {
                let e = zh - z;
                sum += e;
                sum2 += e * e;
                count += 1;
            }
            None => failed += 1,
        }
    }
    let n = count.max(2) as f64;
    let bias = sum / n;
    let var = ((sum2 - n * bias * bias) / (n - 1.0)).max(0.0);
    DepthMoments {
        bias,
        std: var.sqrt(),
        se: (var / n).sqrt(),
        failed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangulation_is_exact_on_noiseless_angles() {
        for &(b, x, z) in &[(1.0, 0.3, 2.0), (20.0, -15.0, 40.0), (1.0, 2.5, 4.0), (2.0, 1.0, 0.1)] {
            let (t1, t2) = angles(b, x, z);
            let (xh, zh) = triangulate(b, t1, t2).unwrap();
            assert!(
                (xh - x).abs() < 1e-12 * (1.0 + x.abs()) && (zh - z).abs() < 1e-12 * z,
                "{x} {z}: {xh} {zh}"
            );
            // No corner error: the estimate is the truth.
            let (xh, zh) = estimated_position(b, (x, z), (0.0, 0.0), (0.0, 0.0), 1.0).unwrap();
            assert!((xh - x).abs() < 1e-12 * (1.0 + x.abs()) && (zh - z).abs() < 1e-12 * z);
        }
        assert!(triangulate(1.0, -0.5, 0.2).is_none());
    }

    #[test]
    fn thick_walls_triangulate_exactly_on_every_side() {
        for &t in &[0.0, 0.3, 1.0] {
            for &(b, x, z) in &[
                (1.0, 0.3, 2.0),
                (1.0, -2.0, 3.0),
                (1.0, 2.5, 4.0),
                (2.0, 1.0, 1.5),
                (1.0, 0.0, 2.0),
                (1.0, 1.0, 2.0),
                (1.0, -5.0, 3.0),
                (1.0, 7.0, 2.5),
            ] {
                if t == 1.0 && (x, z) == (-2.0, 3.0) {
                    // (0, T), (B, 0) and the object are collinear: no triangulation.
                    let (t1, t2) = angles_thick(b, t, x, z);
                    assert!(triangulate_thick(b, t, t1, t2).is_none());
                    continue;
                }
                let (t1, t2) = angles_thick(b, t, x, z);
                let (xh, zh) = triangulate_thick(b, t, t1, t2).unwrap();
                assert!(
                    (xh - x).abs() < 1e-12 && (zh - z).abs() < 1e-12,
                    "T {t}, ({x}, {z}): ({xh}, {zh})"
                );
            }
        }
        // T = 0 is the thin-wall triangulation.
        let (t1, t2) = angles(1.0, -0.7, 2.0);
        assert_eq!(triangulate_thick(1.0, 0.0, t1, t2), triangulate(1.0, t1, t2));
        // The grazing corner, by ray geometry: an object behind the left wall (x < 0) seen past
        // the left jamb (x <= 0, 0 <= y <= T) along the line through (0, T) clears the jamb's
        // floor-side corner (0, 0) (the line is at x > 0 there), while the line through (0, 0)
        // would cross the jamb at y = T (at x < 0).
        let (t, x, z) = (0.3f64, -2.0f64, 3.0f64);
        let at_y = |cx: f64, cy: f64, y: f64| cx + (x - cx) * (y - cy) / (z - cy);
        assert!(at_y(0.0, t, 0.0) > 0.0 && at_y(0.0, 0.0, t) < 0.0);
    }

    #[test]
    fn first_order_sensitivity_matches_finite_differences() {
        let (b, x, z) = (1.0, 0.4, 3.0);
        let (t1, t2) = angles(b, x, z);
        let (k1, k2) = depth_sensitivity(b, x, z);
        let h = 1e-6;
        let d1 = (triangulate(b, t1 + h, t2).unwrap().1 - triangulate(b, t1 - h, t2).unwrap().1) / (2.0 * h);
        let d2 = (triangulate(b, t1, t2 + h).unwrap().1 - triangulate(b, t1, t2 - h).unwrap().1) / (2.0 * h);
        assert!((d1 - k1).abs() < 1e-6 * k1.abs() && (d2 - k2).abs() < 1e-6 * k2.abs());
    }

    #[test]
    fn depth_moments_are_deterministic_under_a_seed() {
        let a = depth_moments(1.0, (0.5, 2.0), 0.01, 1.0, 2000, 9);
        assert_eq!(a, depth_moments(1.0, (0.5, 2.0), 0.01, 1.0, 2000, 9));
        assert_ne!(a, depth_moments(1.0, (0.5, 2.0), 0.01, 1.0, 2000, 10));
    }
}
