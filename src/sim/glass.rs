//! Flat glass aperture frames (thesis 3.21, Fig 3-48): a frame of `2n - 1` elements halfway
//! between scene and observation, each either flat glass (thickness `t`, index `n_g`) or air.
//! Every ray is transmitted; one crossing glass is displaced towards the normal by Snell's
//! law, `d = t (tan theta_1 - tan theta_2)`, `sin theta_2 = sin theta_1 / n_g`, and lands
//! `d` closer to the point straight across from its source. Near-field falloff
//! `y / (pi (y^2 + dx^2))` (flatland, thesis 1.3, as in 3.21), taken relative to its on-axis
//! value exactly as for occluders, so glass and occluders see the same light. A landing point between pixel
//! centres is shared linearly between the two (the thesis' rule), so the operator is dense.

use super::geometry::scene_pos;
use nalgebra::DMatrix;

/// The glass frame's transfer matrix (`n x n`) for elements `g` (`2n - 1` of them), a scene
/// at distance `y` from the observation, both of width `width`.
pub fn glass_operator(g: &[bool], n: usize, width: f64, y: f64, t: f64, index: f64) -> DMatrix<f64> {
    assert_eq!(g.len(), 2 * n - 1, "2n - 1 frame elements");
    let mut a = DMatrix::zeros(n, n);
    for j in 0..n {
        let s = scene_pos(j, n) * width;
        for i in 0..n {
            // The straight ray towards observation pixel centre i.
            let x = scene_pos(i, n) * width;
            let dx = x - s;
            // The flatland falloff relative to its on-axis value, as for occluders (3.12).
            let light = super::geometry::falloff(s / width, x / width, y / width) / n as f64;
            let u = 0.5 * (s + x) / width;
            let c = ((u * (2 * n - 1) as f64) as usize).min(2 * n - 2);
            let land = if g[c] {
                let th1 = (dx.abs() / y).atan();
                let th2 = (th1.sin() / index).asin();
                let d = t * (th1.tan() - th2.tan());
                x - dx.signum() * d
            } else {
                x
            };
            // Share between the two nearest pixel centres.
            let pos = land / width * n as f64 - 0.5;
            if pos <= 0.0 {
                a[(0, j)] += light;
            } else if pos >= (n - 1) as f64 {
                a[(n - 1, j)] += light;
            } else {
                let k = pos.floor() as usize;
                let fr = pos - k as f64;
                a[(k, j)] += light * (1.0 - fr);
                a[(k + 1, j)] += light * fr;
            }
        }
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_refraction_is_the_open_near_field_aperture() {
        let n = 7;
        let open = crate::sim::plan::point_sampled(
            &crate::sim::plan::Occluder::line(vec![1.0; 2 * n - 1], n, false).unwrap(),
            0.5,
            Some(1.0),
        )
        .unwrap();
        for (g, index) in [(vec![false; 2 * n - 1], 1.5), (vec![true; 2 * n - 1], 1.0)] {
            let a = glass_operator(&g, n, 1.0, 1.0, 0.3, index);
            // Same geometry and light, labelled left to right: flip rows and compare.
            for i in 0..n {
                for j in 0..n {
                    let want = open[(n - 1 - i, j)];
                    assert!((a[(i, j)] - want).abs() < 1e-12, "({i}, {j}): {} vs {want}", a[(i, j)]);
                }
            }
        }
        // Glass keeps all the light (columns sum as without glass) but moves it.
        let g: Vec<bool> = (0..2 * n - 1).map(|c| c % 2 == 0).collect();
        let a = glass_operator(&g, n, 1.0, 1.0, 0.5, 2.4);
        let b = glass_operator(&vec![false; 2 * n - 1], n, 1.0, 1.0, 0.5, 2.4);
        for j in 0..n {
            assert!((a.column(j).sum() - b.column(j).sum()).abs() < 1e-12);
        }
        assert!((&a - &b).abs().max() > 1e-6);
    }
}
