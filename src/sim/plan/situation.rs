//! What the planner's rules see (thesis 1.3, 3.11, 3.12, 3.16, 3.21): the effects of a scene,
//! decided once from the scene file, with the occluder built from its `[occluder]` table. The
//! rules read only this value, never the scene file.

use super::Effect;
use crate::sim::builders::rank_one;
use crate::sim::geometry::paraxial_error;
use crate::sim::occluder::Occluder;
use crate::sim::scene::{ExtraLayer, Glass, OffHalfway, SceneError, SceneFile};

/// The scene as the rules see it: every effect decided once.
#[derive(Debug, Clone)]
pub struct Situation {
    /// Nominal resolution `n` (pixels per side).
    pub n: usize,
    /// A 2D scene.
    pub two_d: bool,
    /// Occluder position, fraction of the way from the observation to the (first) scene plane.
    pub depth: f64,
    /// Distance of every scene plane, the first one first.
    pub distances: Vec<f64>,
    /// Largest tolerated relative departure from the paraxial approximation.
    pub paraxial_tolerance: f64,
    /// Near-field falloff above the tolerance at the first scene plane (3.12).
    pub near: bool,
    /// Occluder off halfway.
    pub off: bool,
    /// How an off-halfway 1D scene is represented.
    pub off_halfway: OffHalfway,
    /// Flat glass in the open cells (3.21).
    pub glass: Option<Glass>,
    /// More occluding layers (3.16).
    pub extra_layers: Vec<ExtraLayer>,
    /// The 0/1 mask matrix of a 2D occluder has rank 1 (3.18).
    pub rank_one: bool,
    /// The occluder.
    pub occluder: Occluder,
}

impl Situation {
    /// Scene planes.
    pub fn planes(&self) -> usize {
        self.distances.len()
    }

    /// Whether the near-field falloff at scene distance `d` exceeds the tolerance.
    pub fn near_at(&self, d: f64) -> bool {
        paraxial_error(d) > self.paraxial_tolerance
    }

    /// The situation of a scene, with every effect and the reason behind its decision, and the
    /// refusals that no rule can lift.
    pub fn new(s: &SceneFile) -> Result<(Situation, Vec<Effect>), SceneError> {
        let g = &s.geometry;
        let n = s.run.n;
        let par = paraxial_error(g.distance);
        let near = par > g.paraxial_tolerance;
        let off = (g.depth - 0.5).abs() > 1e-12;
        let distances: Vec<f64> = std::iter::once(g.distance)
            .chain(g.extra_scene_distances.iter().copied())
            .collect();
        let planes = distances.len();
        let two_d = g.dimension == 2;
        let repeat = s.occluder.repeat;
        let mut effects = vec![
            Effect::new("2D", two_d, format!("geometry.dimension = {}", g.dimension)),
            Effect::new(
                "repeating mask",
                repeat,
                if repeat {
                    format!("one period of {n} cells repeats once: circulant structure")
                } else {
                    format!("{} cells, no repetition: Toeplitz structure", 2 * n - 1)
                },
            ),
            Effect::new(
                "off halfway",
                off,
                format!("occluder at depth {} of the gap (halfway is 0.5)", g.depth),
            ),
            Effect::new(
                "near-field falloff",
                near,
                format!(
                    "largest departure from paraxial 1/(1 + D^2) = {par:.3e} at D = {} {} tolerance {}",
                    g.distance,
                    if near { ">" } else { "<=" },
                    g.paraxial_tolerance
                ),
            ),
            Effect::new(
                "scene depth (several planes)",
                planes > 1,
                format!("{planes} scene plane(s)"),
            ),
        ];
        let occluder = Occluder::from_scene(s)?;
        let mut rank1 = false;
        if two_d {
            if planes == 1 && off && !near && g.off_halfway != OffHalfway::Stretched {
                return Err(SceneError::key(
                    "geometry.off_halfway",
                    "2D scenes off halfway use the stretched representation: set geometry.off_halfway = \"stretched\" (point sampling is 1D only)",
                ));
            }
            rank1 = rank_one(occluder.cells(), occluder.side()).is_some();
            effects.push(Effect::new(
                "separable (rank-1 mask)",
                rank1,
                if rank1 {
                    "the 0/1 mask matrix has rank 1: A X = U X V^T (3.18)"
                } else {
                    "the 0/1 mask matrix has rank > 1"
                },
            ));
        } else {
            effects.push(Effect::new(
                "flat glass",
                s.glass.is_some(),
                match &s.glass {
                    Some(gl) => format!(
                        "open cells are glass of thickness {} and index {}: rays are displaced by Snell's law, none blocked",
                        gl.thickness, gl.index
                    ),
                    None => "no [glass] table".into(),
                },
            ));
            if s.glass.is_none() {
                effects.push(Effect::new(
                    "non-planar occluder",
                    !s.extra_layer.is_empty(),
                    format!("{} extra occluding layer(s)", s.extra_layer.len()),
                ));
            }
        }
        Ok((
            Situation {
                n,
                two_d,
                depth: g.depth,
                distances,
                paraxial_tolerance: g.paraxial_tolerance,
                near,
                off,
                off_halfway: g.off_halfway,
                glass: s.glass.clone(),
                extra_layers: s.extra_layer.clone(),
                rank_one: rank1,
                occluder,
            },
            effects,
        ))
    }

    /// The mean transmissivity `p` of the shot noise `p J`: 1 for glass (nothing is blocked),
    /// otherwise the occluder's open fraction.
    pub fn transmissivity(&self) -> f64 {
        if self.glass.is_some() && !self.two_d {
            1.0
        } else {
            self.occluder.open_fraction()
        }
    }
}
