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

/// How many different transfer matrices the `2^(2n - 1)` frames of `2n - 1` elements give, for
/// glass frames (thickness `t`, index `index`) and for occluding frames in the same near-field
/// geometry (thesis 3.21: "`2^n` possibilities in both the former and latter case", `n` counting
/// the frame's elements). Two matrices are the same when every entry agrees to `1e-12` of the
/// largest entry (so rounding cannot split one matrix into two).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct FrameCounts {
    /// Frames (`2^(2n - 1)`).
    pub frames: u64,
    /// Distinct glass transfer matrices.
    pub glass: u64,
    /// Distinct occluder transfer matrices.
    pub occluders: u64,
    /// Glass elements that change no entry of the matrix when toggled (each ray crosses one
    /// element, so toggling one element from all-air decides it for every frame).
    pub inert_glass: Vec<usize>,
}

/// Count the distinct transfer matrices of every frame (see [`FrameCounts`]); `n <= 8`.
pub fn distinct_frames(
    n: usize,
    width: f64,
    y: f64,
    t: f64,
    index: f64,
) -> Result<FrameCounts, super::scene::SceneError> {
    use super::occluder::Occluder;
    use std::collections::HashSet;
    if !(2..=8).contains(&n) {
        return Err(super::scene::SceneError::Key {
            key: "n".into(),
            message: format!("{n}: counting every frame takes 2 <= n <= 8 (2^(2n - 1) frames)"),
        });
    }
    let m = 2 * n - 1;
    let key = |a: &DMatrix<f64>| -> Vec<i64> {
        let scale = a.amax().max(f64::MIN_POSITIVE);
        a.iter().map(|x| (x / scale * 1e12).round() as i64).collect()
    };
    let (mut glass, mut occ) = (HashSet::new(), HashSet::new());
    for b in 0u64..1 << m {
        let g: Vec<bool> = (0..m).map(|c| (b >> c) & 1 == 1).collect();
        glass.insert(key(&glass_operator(&g, n, width, y, t, index)));
        let cells: Vec<f64> = g.iter().map(|&x| x as u8 as f64).collect();
        let o = super::builders::point_sampled(&Occluder::line(cells, n, false)?, 0.5, Some(y / width))?;
        occ.insert(key(&o));
    }
    let air = key(&glass_operator(&vec![false; m], n, width, y, t, index));
    let inert_glass = (0..m)
        .filter(|&c| {
            let g: Vec<bool> = (0..m).map(|k| k == c).collect();
            key(&glass_operator(&g, n, width, y, t, index)) == air
        })
        .collect();
    Ok(FrameCounts {
        frames: 1 << m,
        glass: glass.len() as u64,
        occluders: occ.len() as u64,
        inert_glass,
    })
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

    #[test]
    fn the_end_elements_only_see_normal_rays() {
        // n = 3: 5 elements; the rays through the end elements go straight across, so glass
        // there moves nothing and 2^5 frames give 2^3 glass matrices.
        let c = distinct_frames(3, 1.0, 1.0, 0.5, 1.5).unwrap();
        assert_eq!((c.frames, c.glass, c.occluders), (32, 8, 32));
        assert_eq!(c.inert_glass, vec![0, 4]);
        assert!(distinct_frames(9, 1.0, 1.0, 0.5, 1.5).is_err());
    }
}
