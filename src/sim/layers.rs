//! Non-planar occluders and scenes with depth (thesis 3.16): occluder cells on several layers,
//! scene planes at several distances, all paraxial and point-sampled. A ray from scene point
//! `s` on the plane at distance `D` to observation point `x` crosses the layer at height `h`
//! at `u = x + (h / D)(s - x)` and is blocked if any layer's cell there is opaque (the
//! transmissions multiply). Outside `[0, 1]` an evenly gridded layer is open. The operator is the horizontal
//! concatenation `[A_1 ... A_k]` of one point-sampled `n x n` matrix per scene plane.

use super::geometry::{obs_pos, scene_pos};
use super::operator::{check_dense, Operator, OperatorError};
use nalgebra::DMatrix;

/// One occluder layer: height above the observation and its cells.
#[derive(Debug, Clone)]
pub struct Layer {
    /// Height above the observation plane (same units as the scene distances).
    pub height: f64,
    /// Cells (1 open, 0 opaque).
    pub cells: Vec<f64>,
    /// How the cells sit across `[0, 1]`.
    pub grid: Grid,
}

/// Cell layout of a layer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Grid {
    /// `cells.len()` equal cells across `[0, 1]`.
    Even,
    /// The planar occluder's layout at resolution `n` ([`super::geometry::cell`]): `2n - 1`
    /// cells, or one period of `n` repeated when `repeat`.
    Mask {
        /// Resolution.
        n: usize,
        /// Whether the `n` cells repeat.
        repeat: bool,
    },
}

impl Layer {
    /// Transmission of the ray crossing this layer at `u`.
    fn at(&self, u: f64) -> f64 {
        match self.grid {
            Grid::Even if (0.0..1.0).contains(&u) => self.cells[(u * self.cells.len() as f64) as usize],
            Grid::Even => 1.0,
            Grid::Mask { n, repeat } => {
                let c = super::geometry::cell(u, n);
                if repeat {
                    self.cells[c % n]
                } else {
                    self.cells[c]
                }
            }
        }
    }
}

/// The transfer operator of `layers` for scene planes at `distances` (each beyond every
/// layer), `n` pixels per plane, entries `1/n`.
pub fn layered_operator(layers: &[Layer], distances: &[f64], n: usize) -> Result<Operator, OperatorError> {
    check_dense(n, n * distances.len())?;
    for l in layers {
        if l.cells.is_empty() || distances.iter().any(|&d| !(l.height > 0.0 && l.height < d)) {
            return Err(OperatorError::Shape(format!(
                "every layer needs cells and a height strictly between 0 and each scene distance (layer at {})",
                l.height
            )));
        }
    }
    let parts = distances
        .iter()
        .map(|&d| {
            Operator::Dense(DMatrix::from_fn(n, n, |i, j| {
                let (s, x) = (scene_pos(j, n), obs_pos(i, n));
                let t: f64 = layers.iter().map(|l| l.at(x + l.height / d * (s - x))).product();
                t / n as f64
            }))
        })
        .collect();
    Ok(Operator::Stack(parts))
}
