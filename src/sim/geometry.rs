//! Flatland geometry of a planar occluder between a scene plane and an observation plane
//! (thesis 1.3, 1.4, 3.11, 3.12). Positions are in units of the observation width; scene and
//! observation have the same width (1) and are centred on each other.
//!
//! - Scene pixel `j` of `n_s` sits at `s_j = (j + 1/2)/n_s`; observation pixel `i` of `n_o` at
//!   `x_i = 1 - (i + 1/2)/n_o` (the thesis' reversed labelling, 1.4, which makes the halfway
//!   occluder Toeplitz rather than Hankel).
//! - The occluder plane is a fraction `f` of the way from the observation to the scene; the ray
//!   from `s` to `x` crosses it at `u = (1 - f) x + f s`, in `[0, 1]`.
//! - The occluder is `2 n - 1` cells of width `1/(2n)` centred at `(c + 1)/(2n)`: at `f = 1/2`
//!   with `n_s = n_o = n`, pixel pair `(i, j)` looks through cell `c = j - i + n - 1` exactly.
//! - The simulator's model is point sampling at pixel centres: `A_ij = o(u_ij) g_ij / n_s`,
//!   with `g = 1` under the paraxial approximation and, in the near field at distance `D`,
//!   the flatland falloff relative to its on-axis value, `g = D^2 / (D^2 + (s - x)^2)`
//!   (from `I(x) = y / (2 pi (x^2 + y^2))`, 1.3).

/// The occluder cell (`0..2n-1`) a ray crossing the occluder plane at `u` passes through.
pub fn cell(u: f64, n: usize) -> usize {
    let c = (2.0 * n as f64 * u - 0.5).floor();
    c.clamp(0.0, (2 * n - 2) as f64) as usize
}

/// Scene pixel centre.
pub fn scene_pos(j: usize, ns: usize) -> f64 {
    (j as f64 + 0.5) / ns as f64
}

/// Observation pixel centre (reversed labelling).
pub fn obs_pos(i: usize, no: usize) -> f64 {
    1.0 - (i as f64 + 0.5) / no as f64
}

/// Where the ray from scene point `s` to observation point `x` crosses the occluder plane at
/// fraction `f` of the way to the scene.
pub fn crossing(s: f64, x: f64, f: f64) -> f64 {
    (1.0 - f) * x + f * s
}

/// Near-field falloff relative to the on-axis value, `D^2 / (D^2 + (s - x)^2)`.
pub fn falloff(s: f64, x: f64, distance: f64) -> f64 {
    let d2 = distance * distance;
    d2 / (d2 + (s - x) * (s - x))
}

/// The largest relative departure from the paraxial approximation over the field, attained
/// at the widest pixel pair (`|s - x|` close to 1): `1 - D^2/(D^2 + 1) = 1/(1 + D^2)`.
pub fn paraxial_error(distance: f64) -> f64 {
    1.0 / (1.0 + distance * distance)
}

/// The brightness of a flat Lambertian surface at distance `r` from the foot of a point source
/// at `height` (thesis eq 1.1): `y / (2 pi (r^2 + y^2))` in flatland (`dimension = 1`),
/// `z / (4 pi (r^2 + z^2)^(3/2))` in 3D (`dimension = 2`).
pub fn illumination(r: f64, height: f64, dimension: usize) -> f64 {
    let q = r * r + height * height;
    if dimension == 1 {
        height / (2.0 * std::f64::consts::PI * q)
    } else {
        height / (4.0 * std::f64::consts::PI * q.powf(1.5))
    }
}

/// How much the brightness of a surface of half-width `half_width` (the radius in 3D) varies
/// when the source is at `height` above its centre: `(I_centre - I_rim) / ((I_centre + I_rim)/2)`,
/// the variation relative to the mean of the brightest and dimmest points (the primary reading
/// of thesis 1.3's "won't vary by more than about 16%"; `docs/conventions.md`).
pub fn paraxial_variation(half_width: f64, height: f64, dimension: usize) -> f64 {
    let (c, r) = (
        illumination(0.0, height, dimension),
        illumination(half_width, height, dimension),
    );
    (c - r) / ((c + r) / 2.0)
}

/// The source height, in surface widths, at which [`paraxial_variation`] equals `target`
/// (`0 < target < 2`): bisection on the decreasing variation, to `1e-12` relative.
pub fn height_for_variation(target: f64, dimension: usize) -> f64 {
    let (mut lo, mut hi) = (1e-6f64, 1e6f64);
    for _ in 0..200 {
        let mid = (lo * hi).sqrt();
        if paraxial_variation(0.5, mid, dimension) > target {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi / lo - 1.0 < 1e-12 {
            break;
        }
    }
    (lo * hi).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    // The 3 m / 2 m example by hand: rim over centre is (9/10)^1.5 = 0.853815, so the variation
    // is (1 - 0.853815) / ((1 + 0.853815)/2) = 0.15772. Flatland, width 20 at 30: rim over
    // centre 900/1000, variation 0.1/0.95.
    #[test]
    fn paraxial_variations_by_hand() {
        let r = 0.9f64.powf(1.5);
        assert!((paraxial_variation(1.0, 3.0, 2) - (1.0 - r) / ((1.0 + r) / 2.0)).abs() < 1e-14);
        assert!((paraxial_variation(10.0, 30.0, 1) - 0.1 / 0.95).abs() < 1e-14);
        let h = height_for_variation(paraxial_variation(1.0, 3.0, 2), 2);
        assert!((h - 1.5).abs() < 1e-9, "{h}");
    }

    #[test]
    fn halfway_pixel_pairs_hit_one_cell_each() {
        let n = 9;
        for i in 0..n {
            for j in 0..n {
                let u = crossing(scene_pos(j, n), obs_pos(i, n), 0.5);
                assert_eq!(cell(u, n), j + n - 1 - i);
            }
        }
        // Stretched: n_s = k, n_o = 2n - k at f = k/(2n) is Toeplitz in j - i.
        let (k, n) = (5usize, 8usize);
        let (ns, no) = (k, 2 * n - k);
        for i in 0..no {
            for j in 0..ns {
                let u = crossing(scene_pos(j, ns), obs_pos(i, no), k as f64 / (2 * n) as f64);
                assert_eq!(cell(u, n), j + no - 1 - i, "i {i} j {j}");
            }
        }
    }
}
