//! Non-planar occluders and scenes with depth (seed 3.16): occluder cells on several layers,
//! scene planes at several distances, all paraxial and point-sampled. A ray from scene point
//! `s` on the plane at distance `D` to observation point `x` crosses the layer at height `h`
//! at `u = x + (h / D)(s - x)` and is blocked if any layer's cell there is opaque (the
//! transmissions multiply). Cells outside `[0, 1]` are open. The operator is the horizontal
//! concatenation `[A_1 ... A_k]` of one point-sampled `n x n` matrix per scene plane.

use super::geometry::{obs_pos, scene_pos};
use super::operator::{check_dense, Operator};
use nalgebra::DMatrix;

/// One occluder layer: height above the observation and its cells across `[0, 1]`.
#[derive(Debug, Clone)]
pub struct Layer {
    /// Height above the observation plane (same units as the scene distances).
    pub height: f64,
    /// Cells (1 open, 0 opaque), evenly across `[0, 1]`.
    pub cells: Vec<f64>,
}

/// The transfer operator of `layers` for scene planes at `distances` (each beyond every
/// layer), `n` pixels per plane, entries `1/n`.
pub fn layered_operator(layers: &[Layer], distances: &[f64], n: usize) -> Result<Operator, String> {
    check_dense(n, n * distances.len())?;
    for l in layers {
        if l.cells.is_empty() || distances.iter().any(|&d| !(l.height > 0.0 && l.height < d)) {
            return Err(format!(
                "every layer needs cells and a height strictly between 0 and each scene distance (layer at {})",
                l.height
            ));
        }
    }
    let parts = distances
        .iter()
        .map(|&d| {
            Operator::Dense(DMatrix::from_fn(n, n, |i, j| {
                let (s, x) = (scene_pos(j, n), obs_pos(i, n));
                let t: f64 = layers
                    .iter()
                    .map(|l| {
                        let u = x + l.height / d * (s - x);
                        if (0.0..1.0).contains(&u) {
                            l.cells[(u * l.cells.len() as f64) as usize]
                        } else {
                            1.0
                        }
                    })
                    .product();
                t / n as f64
            }))
        })
        .collect();
    Ok(Operator::Stack(parts))
}
