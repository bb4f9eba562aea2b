//! The planner (thesis 1.3, 3.11, 3.12, 3.16-3.18): decide which effects a scene calls for,
//! then ask every rule of [`RULES`] for a representation. A rule states the effect it handles
//! and either proposes an exact operator with its [`Cost`] or refuses with its reason; the
//! planner keeps the cheapest proposal that is not dense, and a dense one only when no fast
//! representation applies. `umbra simulate --explain` prints every rule, accepted or refused,
//! with its reason and cost, and the solver the reconstruction will use with its own cost.
//!
//! The occluder's cells come from [`super::occluder`]; the operators from [`super::builders`].

use super::geometry::paraxial_error;
use super::operator::{check_dense, Cost, Operator};
use super::scene::{OffHalfway, SceneError, SceneFile};
use nalgebra::DMatrix;
use serde::Serialize;

pub use super::builders::{conv_window_2d, halfway_1d, point_sampled, point_sampled_2d, rank_one, tensor_entry};
pub use super::occluder::Occluder;

/// One effect and whether it is simulated.
#[derive(Debug, Clone, Serialize)]
pub struct Effect {
    /// Name.
    pub name: &'static str,
    /// Simulated?
    pub present: bool,
    /// Why (the numbers behind the decision).
    pub reason: String,
}

/// The operator chosen for a scene and the reasons.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Every effect considered.
    pub effects: Vec<Effect>,
    /// The operator.
    pub operator: Operator,
    /// Why this representation.
    pub representation: String,
    /// Scene pixels per plane (per side in 2D), observation pixels (per side).
    pub n_scene: usize,
    /// Observation pixels (per side in 2D).
    pub n_obs: usize,
    /// Scene planes.
    pub planes: usize,
    /// Mean transmissivity of the occluder cells (for the shot noise `p J`).
    pub p: f64,
    /// Nominal resolution `n` from the scene file.
    pub n: usize,
    /// The occluder.
    pub occluder: Occluder,
    /// Every rule the planner asked, in order, with its answer.
    pub rules: Vec<RuleReport>,
}

/// One rule's answer for a scene.
#[derive(Debug, Clone, Serialize)]
pub struct RuleReport {
    /// The rule.
    pub rule: &'static str,
    /// The effect or case it handles.
    pub handles: &'static str,
    /// Whether it proposed a representation.
    pub accepted: bool,
    /// Why it accepted or refused.
    pub reason: String,
    /// The cost of one product of its operator (accepted rules).
    pub cost: Option<Cost>,
    /// Whether the proposal is dense.
    pub dense: bool,
    /// Whether the planner chose it.
    pub chosen: bool,
}

fn err(s: impl Into<String>) -> SceneError {
    SceneError(s.into())
}

/// What the rules see: the scene and the effects decided once.
pub struct Situation<'a> {
    /// The scene.
    pub s: &'a SceneFile,
    /// Nominal resolution.
    pub n: usize,
    /// Near-field falloff above the tolerance.
    pub near: bool,
    /// Occluder off halfway.
    pub off: bool,
    /// Scene planes.
    pub planes: usize,
    /// 2D scene.
    pub two_d: bool,
    /// The occluder.
    pub occ: &'a Occluder,
    /// The rank-1 factors of a 2D mask.
    pub rank1: Option<(Vec<f64>, Vec<f64>)>,
}

/// What an accepting rule proposes: the operator with its scene and observation pixels (per
/// side in 2D) and why it is exact.
pub struct Proposal {
    /// The operator.
    pub operator: Operator,
    /// Why this representation is exact here.
    pub why: String,
    /// Scene pixels (per plane; per side in 2D).
    pub n_scene: usize,
    /// Observation pixels (per side in 2D).
    pub n_obs: usize,
}

/// A rule's answer: a proposal (built only if chosen) with its cost, or a refusal.
pub enum Answer<'a> {
    /// The rule applies: the cost of one product, whether it is dense, and the builder.
    Accept {
        /// Why it applies.
        reason: String,
        /// Cost of one product.
        cost: Cost,
        /// A dense matrix.
        dense: bool,
        /// Builds the proposal.
        build: Box<dyn FnOnce() -> Result<Proposal, SceneError> + 'a>,
    },
    /// The rule does not apply, and why.
    Refuse(String),
}

/// One rule of the planner.
pub struct Rule {
    /// Name.
    pub name: &'static str,
    /// The effect or case it handles.
    pub handles: &'static str,
    /// Its answer for a situation.
    pub answer: for<'a> fn(&'a Situation<'a>) -> Answer<'a>,
}

fn refuse(why: impl Into<String>) -> Answer<'static> {
    Answer::Refuse(why.into())
}

fn dense_cost(r: usize, c: usize) -> Cost {
    let e = r as f64 * c as f64;
    Cost {
        flops: 2.0 * e,
        bytes: 8.0 * e,
    }
}

fn one_d_planar(t: &Situation) -> Option<String> {
    if t.two_d {
        Some("a 1D representation; the scene is 2D".into())
    } else if t.s.glass.is_some() {
        Some("the scene has flat glass".into())
    } else if !t.s.extra_layer.is_empty() {
        Some("the occluder has extra layers".into())
    } else if t.planes > 1 {
        Some(format!("{} scene planes", t.planes))
    } else {
        None
    }
}

fn two_d_paraxial(t: &Situation) -> Option<String> {
    if !t.two_d {
        Some("a 2D representation; the scene is 1D".into())
    } else if t.planes > 1 {
        Some(format!("{} scene planes: the depth stack", t.planes))
    } else if t.near {
        Some("near-field falloff breaks convolution structure".into())
    } else {
        None
    }
}

/// The rules, in the order they are asked (and listed by `--explain`).
pub const RULES: &[Rule] = &[
    Rule {
        name: "glass",
        handles: "flat glass (3.21)",
        answer: |t| {
            let Some(gl) = &t.s.glass else {
                return refuse("no [glass] table");
            };
            if t.two_d {
                return refuse("glass is simulated in 1D");
            }
            let n = t.n;
            Answer::Accept {
                reason: format!("glass of thickness {} and index {}", gl.thickness, gl.index),
                cost: dense_cost(n, n),
                dense: true,
                build: Box::new(move || {
                    check_dense(n, n)?;
                    let frame: Vec<bool> = t.occ.cells().iter().map(|&c| c > 0.5).collect();
                    let a = super::glass::glass_operator(&frame, n, 1.0, t.s.geometry.distance, gl.thickness, gl.index);
                    Ok(Proposal {
                        operator: Operator::Dense(a),
                        why: "dense: refraction moves light by non-integer pixel offsets (shared linearly), with near-field falloff (3.21)".into(),
                        n_scene: n,
                        n_obs: n,
                    })
                }),
            }
        },
    },
    Rule {
        name: "layered occluder",
        handles: "non-planar occluder (3.16)",
        answer: |t| {
            if t.s.extra_layer.is_empty() {
                return refuse("no [[extra_layer]]");
            }
            if t.two_d || t.s.glass.is_some() {
                return refuse("layered occluders are simulated in 1D without glass");
            }
            if t.near {
                return refuse("[[extra_layer]] occluders are simulated under the paraxial approximation: increase geometry.distance");
            }
            let n = t.n;
            Answer::Accept {
                reason: format!("{} extra layer(s)", t.s.extra_layer.len()),
                cost: dense_cost(n, n * t.planes),
                dense: true,
                build: Box::new(move || {
                    use super::layers::{layered_operator, Grid, Layer};
                    let g = &t.s.geometry;
                    let mut layers = vec![Layer {
                        height: g.depth * g.distance,
                        cells: t.occ.cells().to_vec(),
                        grid: Grid::Mask {
                            n,
                            repeat: t.occ.repeat(),
                        },
                    }];
                    for l in &t.s.extra_layer {
                        layers.push(Layer {
                            height: l.depth * g.distance,
                            cells: l.seq.chars().map(|c| (c == '1') as u8 as f64).collect(),
                            grid: Grid::Even,
                        });
                    }
                    let distances: Vec<f64> = std::iter::once(g.distance)
                        .chain(g.extra_scene_distances.iter().copied())
                        .collect();
                    Ok(Proposal {
                        operator: layered_operator(&layers, &distances, n)?,
                        why: "a sum over scene planes of dense point-sampled blocks, each ray's transmission the product over the layers it crosses (3.16)".into(),
                        n_scene: n,
                        n_obs: n,
                    })
                }),
            }
        },
    },
    Rule {
        name: "depth stack",
        handles: "several scene planes (3.16)",
        answer: |t| {
            if t.planes == 1 {
                return refuse("one scene plane");
            }
            if t.s.glass.is_some() || !t.s.extra_layer.is_empty() {
                return refuse("handled by another rule (glass or layers)");
            }
            let n = t.n;
            let two_d = t.two_d;
            // Pixels per plane and sensor: n (1D) or n^2 (2D).
            let m = if two_d { n * n } else { n };
            if let Err(e) = check_dense(m, m) {
                return refuse(e.to_string());
            }
            let g = &t.s.geometry;
            let h = g.depth * g.distance;
            // One part per plane: halfway and paraxial planes are fast, the others dense.
            let parts: Vec<(f64, bool)> = std::iter::once(g.distance)
                .chain(g.extra_scene_distances.iter().copied())
                .map(|d| (h / d, paraxial_error(d) > g.paraxial_tolerance))
                .collect();
            let fast = |&(f, pnear): &(f64, bool)| (f - 0.5).abs() <= 1e-12 && !pnear;
            // The dense blocks together must fit: the 1 GiB limit is on the whole stack, not per
            // plane (an 11 KB scene with 1000 planes once reached 8 GB).
            let dense_planes = parts.iter().filter(|p| !fast(p)).count();
            if let Err(e) = check_dense(m, m.saturating_mul(dense_planes)) {
                return refuse(format!("{dense_planes} dense planes together: {e}"));
            }
            let fast_cost = if two_d {
                let pad = crate::fft::good_size(3 * n - 2);
                Cost::fft(pad * pad, 2)
            } else {
                Cost::fft(4 * n, 3)
            };
            let cost = parts.iter().fold(Cost { flops: 0.0, bytes: 0.0 }, |a, p| {
                let c = if fast(p) { fast_cost } else { dense_cost(m, m) };
                Cost {
                    flops: a.flops + c.flops,
                    bytes: a.bytes.max(c.bytes),
                }
            });
            let dense = parts.iter().any(|p| !fast(p));
            Answer::Accept {
                reason: format!("{} scene planes", t.planes),
                cost,
                dense,
                build: Box::new(move || {
                    let mut ops = vec![];
                    for (d, (f, pnear)) in std::iter::once(g.distance)
                        .chain(g.extra_scene_distances.iter().copied())
                        .zip(&parts)
                    {
                        ops.push(match (fast(&(*f, *pnear)), two_d) {
                            (true, false) => halfway_1d(t.occ),
                            (true, true) => conv_window_2d(t.occ, n, n)?,
                            (false, false) => Operator::Dense(point_sampled(t.occ, *f, pnear.then_some(d))?),
                            (false, true) => Operator::Dense(point_sampled_2d(t.occ, *f, pnear.then_some(d))?),
                        });
                    }
                    Ok(Proposal {
                        operator: Operator::Stack(ops),
                        why: format!(
                            "a sum over {} scene planes{}, each point-sampled (an exact structured form only for a plane with the occluder halfway)",
                            t.planes,
                            if two_d { " of n x n pixels" } else { "" }
                        ),
                        n_scene: n,
                        n_obs: n,
                    })
                }),
            }
        },
    },
    Rule {
        name: "near-field dense",
        handles: "near-field falloff, 1D (3.12)",
        answer: |t| {
            if let Some(why) = one_d_planar(t) {
                return refuse(why);
            }
            if !t.near {
                return refuse("paraxial: the falloff is within the tolerance");
            }
            let n = t.n;
            Answer::Accept {
                reason: "the falloff multiplies the occlusion matrix elementwise".into(),
                cost: dense_cost(n, n),
                dense: true,
                build: Box::new(move || {
                    Ok(Proposal {
                        operator: Operator::Dense(point_sampled(t.occ, t.s.geometry.depth, Some(t.s.geometry.distance))?),
                        why: "dense: the near-field falloff multiplies the occlusion matrix elementwise (3.12), which breaks Toeplitz structure".into(),
                        n_scene: n,
                        n_obs: n,
                    })
                }),
            }
        },
    },
    Rule {
        name: "stretched Toeplitz",
        handles: "off halfway, 1D, stretched (3.11)",
        answer: |t| {
            if let Some(why) = one_d_planar(t) {
                return refuse(why);
            }
            if t.near || !t.off || t.s.geometry.off_halfway != OffHalfway::Stretched {
                return refuse(if t.near {
                    "near field".to_string()
                } else if !t.off {
                    "the occluder is halfway".to_string()
                } else {
                    "geometry.off_halfway = \"point-sampled\"".to_string()
                });
            }
            let n = t.n;
            let ns = ((2 * n) as f64 * t.s.geometry.depth)
                .round()
                .clamp(1.0, (2 * n - 1) as f64) as usize;
            let no = 2 * n - ns;
            Answer::Accept {
                reason: format!("depth {}: {no} observation x {ns} scene pixels", t.s.geometry.depth),
                cost: Cost::fft((no + 2 * ns - 2).next_power_of_two(), 3),
                dense: false,
                build: Box::new(move || {
                    let c: Vec<f64> = (0..2 * n - 1).map(|k| t.occ.cell(k)).collect();
                    Ok(Proposal {
                        operator: Operator::Toeplitz { rows: no, cols: ns, c, scale: 1.0 / ns as f64 },
                        why: format!(
                            "stretched rectangular Toeplitz (3.11): {no} observation x {ns} scene pixels, exact and binary; depth rounded to {ns}/{} = {:.6}",
                            2 * n,
                            ns as f64 / (2 * n) as f64
                        ),
                        n_scene: ns,
                        n_obs: no,
                    })
                }),
            }
        },
    },
    Rule {
        name: "point-sampled dense",
        handles: "any planar paraxial 1D scene (exact at halfway; the point-sampled model off halfway)",
        answer: |t| {
            if let Some(why) = one_d_planar(t) {
                return refuse(why);
            }
            if t.near {
                return refuse("near field: the near-field rule");
            }
            if t.off && t.s.geometry.off_halfway == OffHalfway::Stretched {
                return refuse("off halfway the scene asks for the stretched representation");
            }
            let n = t.n;
            Answer::Accept {
                reason: format!("point sampling at depth {}", t.s.geometry.depth),
                cost: dense_cost(n, n),
                dense: true,
                build: Box::new(move || {
                    Ok(Proposal {
                        operator: Operator::Dense(point_sampled(t.occ, t.s.geometry.depth, None)?),
                        why: "dense: point-sampled square operator off halfway (geometry.off_halfway = \"point-sampled\")".into(),
                        n_scene: n,
                        n_obs: n,
                    })
                }),
            }
        },
    },
    Rule {
        name: "circulant",
        handles: "a repeating 1D mask halfway (3.6)",
        answer: |t| {
            if let Some(why) = one_d_planar(t) {
                return refuse(why);
            }
            if t.near || t.off || !t.occ.repeat() {
                return refuse(if t.near {
                    "near field"
                } else if t.off {
                    "off halfway"
                } else {
                    "the mask does not repeat"
                });
            }
            let n = t.n;
            Answer::Accept {
                reason: "one period repeats, halfway, paraxial".into(),
                cost: Cost::fft(n, 3),
                dense: false,
                build: Box::new(move || {
                    Ok(Proposal {
                        operator: halfway_1d(t.occ),
                        why: "circulant: a repeating mask halfway under the paraxial approximation is diagonalised by the FFT".into(),
                        n_scene: n,
                        n_obs: n,
                    })
                }),
            }
        },
    },
    Rule {
        name: "halfway Toeplitz",
        handles: "a finite 1D mask halfway (3.11)",
        answer: |t| {
            if let Some(why) = one_d_planar(t) {
                return refuse(why);
            }
            if t.near || t.off || t.occ.repeat() {
                return refuse(if t.near {
                    "near field"
                } else if t.off {
                    "off halfway"
                } else {
                    "the mask repeats: the circulant rule"
                });
            }
            let n = t.n;
            Answer::Accept {
                reason: "2n - 1 finite cells, halfway, paraxial".into(),
                cost: Cost::fft((3 * n - 2).next_power_of_two(), 3),
                dense: false,
                build: Box::new(move || {
                    Ok(Proposal {
                        operator: halfway_1d(t.occ),
                        why: "Toeplitz: a non-repeating mask halfway; products by FFT embedding".into(),
                        n_scene: n,
                        n_obs: n,
                    })
                }),
            }
        },
    },
    Rule {
        name: "2D near-field dense",
        handles: "near-field falloff, 2D (3.12)",
        answer: |t| {
            if !t.two_d {
                return refuse("a 2D representation; the scene is 1D");
            }
            if t.planes > 1 {
                return refuse(format!("{} scene planes: the depth stack", t.planes));
            }
            if !t.near {
                return refuse("paraxial: the falloff is within the tolerance");
            }
            let n = t.n;
            Answer::Accept {
                reason: "the falloff depends on s - x, the mask on (1 - f) x + f s".into(),
                cost: dense_cost(n * n, n * n),
                dense: true,
                build: Box::new(move || {
                    Ok(Proposal {
                        operator: Operator::Dense(point_sampled_2d(t.occ, t.s.geometry.depth, Some(t.s.geometry.distance))?),
                        why: format!(
                            "dense 2D point-sampled operator: the near-field falloff (D^2/(D^2 + r^2))^2 depends on the offset s - x while the mask is read at (1 - f) x + f s, so no convolution represents their product ({} x {} entries)",
                            n * n,
                            n * n
                        ),
                        n_scene: n,
                        n_obs: n,
                    })
                }),
            }
        },
    },
    Rule {
        name: "2D stretched convolution",
        handles: "off halfway, 2D (3.11 along both axes)",
        answer: |t| {
            if let Some(why) = two_d_paraxial(t) {
                return refuse(why);
            }
            if !t.off {
                return refuse("the occluder is halfway");
            }
            let n = t.n;
            let ns = ((2 * n) as f64 * t.s.geometry.depth)
                .round()
                .clamp(1.0, (2 * n - 1) as f64) as usize;
            let no = 2 * n - ns;
            let pad = crate::fft::good_size(ns + 2 * n - 2);
            Answer::Accept {
                reason: format!(
                    "depth {}: {no} x {no} observation of a {ns} x {ns} scene",
                    t.s.geometry.depth
                ),
                cost: Cost::fft(pad * pad, 2),
                dense: false,
                build: Box::new(move || {
                    Ok(Proposal {
                        operator: conv_window_2d(t.occ, ns, no)?,
                        why: format!(
                            "stretched 2D convolution (3.11 along both axes): {no} x {no} observation of a {ns} x {ns} scene, a window of the linear convolution by padded 2D FFT; depth rounded to {ns}/{} = {:.6}",
                            2 * n,
                            ns as f64 / (2 * n) as f64
                        ),
                        n_scene: ns,
                        n_obs: no,
                    })
                }),
            }
        },
    },
    Rule {
        name: "separable",
        handles: "a rank-1 2D mask halfway (3.18)",
        answer: |t| {
            if let Some(why) = two_d_paraxial(t) {
                return refuse(why);
            }
            if t.off {
                return refuse("off halfway");
            }
            let Some((r, c)) = t.rank1.clone() else {
                return refuse("the mask matrix has rank > 1");
            };
            let n = t.n;
            let one = if t.occ.repeat() {
                Cost::fft(n, 3)
            } else {
                Cost::fft((3 * n - 2).next_power_of_two(), 3)
            };
            Answer::Accept {
                reason: "the 0/1 mask matrix has rank 1".into(),
                cost: Cost {
                    flops: 2.0 * n as f64 * one.flops,
                    bytes: one.bytes + 8.0 * (n * n) as f64,
                },
                dense: false,
                build: Box::new(move || {
                    Ok(Proposal {
                        operator: Operator::Separable {
                            u: Box::new(halfway_1d(&Occluder::line(r, n, t.occ.repeat())?)),
                            v: Box::new(halfway_1d(&Occluder::line(c, n, t.occ.repeat())?)),
                        },
                        why: format!(
                            "separable: two {} flatland operators, O(n^2 log n) per product",
                            if t.occ.repeat() { "circulant" } else { "Toeplitz" }
                        ),
                        n_scene: n,
                        n_obs: n,
                    })
                }),
            }
        },
    },
    Rule {
        name: "2D circulant",
        handles: "a repeating 2D mask halfway (3.17)",
        answer: |t| {
            if let Some(why) = two_d_paraxial(t) {
                return refuse(why);
            }
            if t.off || !t.occ.repeat() {
                return refuse(if t.off {
                    "off halfway"
                } else {
                    "the mask does not repeat"
                });
            }
            let n = t.n;
            Answer::Accept {
                reason: "one period repeats, halfway, paraxial".into(),
                cost: Cost::fft(n * n, 3),
                dense: false,
                build: Box::new(move || {
                    let m2: Vec<f64> = (0..n * n)
                        .map(|q| t.occ.cell_2d(q / n + n - 1, q % n + n - 1))
                        .collect();
                    Ok(Proposal {
                        operator: Operator::Circulant2D {
                            rows: n,
                            cols: n,
                            mask: m2,
                        },
                        why: "2D circulant: diagonalised by the 2D FFT".into(),
                        n_scene: n,
                        n_obs: n,
                    })
                }),
            }
        },
    },
    Rule {
        name: "2D convolution window",
        handles: "any 2D mask halfway (3.17)",
        answer: |t| {
            if let Some(why) = two_d_paraxial(t) {
                return refuse(why);
            }
            if t.off {
                return refuse("off halfway: the stretched rule");
            }
            let n = t.n;
            let pad = crate::fft::good_size(3 * n - 2);
            Answer::Accept {
                reason: "the central n x n window of a linear convolution".into(),
                cost: Cost::fft(pad * pad, 2),
                dense: false,
                build: Box::new(move || {
                    Ok(Proposal {
                        operator: conv_window_2d(t.occ, n, n)?,
                        why: "2D linear convolution: a 2D mask halfway is the central n x n window of the full convolution, by padded 2D FFT (no dense matrix)".into(),
                        n_scene: n,
                        n_obs: n,
                    })
                }),
            }
        },
    },
    Rule {
        name: "2D dense tensor",
        handles: "any 2D mask halfway, as a matrix (3.17)",
        answer: |t| {
            if let Some(why) = two_d_paraxial(t) {
                return refuse(why);
            }
            if t.off {
                return refuse("off halfway");
            }
            let n = t.n;
            if let Err(e) = check_dense(n * n, n * n) {
                return refuse(e.to_string());
            }
            Answer::Accept {
                reason: format!("{} x {} entries fit", n * n, n * n),
                cost: dense_cost(n * n, n * n),
                dense: true,
                build: Box::new(move || {
                    let a = DMatrix::from_fn(n * n, n * n, |i, j| {
                        let v = if t.occ.repeat() {
                            // The period cell (j - i - 1) mod n along each axis, as the circulants read it.
                            let (i1, i2, j1, j2) = (i / n, i % n, j / n, j % n);
                            t.occ.cell_2d(j1 + 2 * n - 1 - i1, j2 + 2 * n - 1 - i2)
                        } else {
                            tensor_entry(t.occ.cells(), n, false, i, j)
                        };
                        v / (n * n) as f64
                    });
                    Ok(Proposal {
                        operator: Operator::Dense(a),
                        why: "dense: the 2D tensor operator".into(),
                        n_scene: n,
                        n_obs: n,
                    })
                }),
            }
        },
    },
];

/// The occluder and the rank-1 factors of a 2D mask, and the effects they add (2D: the
/// rank-1 test; 1D: glass and layers), with the 2D refusals that no rule can lift.
#[allow(clippy::type_complexity)]
fn occluder_and_effects(
    s: &SceneFile,
    effects: &mut Vec<Effect>,
) -> Result<(Occluder, Option<(Vec<f64>, Vec<f64>)>), SceneError> {
    let g = &s.geometry;
    let near = paraxial_error(g.distance) > g.paraxial_tolerance;
    let off = (g.depth - 0.5).abs() > 1e-12;
    let planes = 1 + g.extra_scene_distances.len();
    let two_d = g.dimension == 2;
    let occ = Occluder::from_scene(s)?;
    Ok(if two_d {
        if planes == 1 && off && !near && g.off_halfway != OffHalfway::Stretched {
            return Err(err("2D scenes off halfway use the stretched representation: set geometry.off_halfway = \"stretched\" (point sampling is 1D only)"));
        }
        let r1 = rank_one(occ.cells(), occ.side());
        effects.push(Effect {
            name: "separable (rank-1 mask)",
            present: r1.is_some(),
            reason: if r1.is_some() {
                "the 0/1 mask matrix has rank 1: A X = U X V^T (3.18)".into()
            } else {
                "the 0/1 mask matrix has rank > 1".into()
            },
        });
        (occ, r1)
    } else {
        effects.push(Effect {
            name: "flat glass",
            present: s.glass.is_some(),
            reason: match &s.glass {
                Some(gl) => format!(
                    "open cells are glass of thickness {} and index {}: rays are displaced by Snell's law, none blocked",
                    gl.thickness, gl.index
                ),
                None => "no [glass] table".into(),
            },
        });
        if s.glass.is_none() {
            effects.push(Effect {
                name: "non-planar occluder",
                present: !s.extra_layer.is_empty(),
                reason: format!("{} extra occluding layer(s)", s.extra_layer.len()),
            });
        }
        (occ, None)
    })
}

/// Every accepted rule's proposal for `s`, built (for tests: all must be the same linear map
/// where their shapes agree), with the rule's name and whether it is dense.
pub fn every_proposal(s: &SceneFile) -> Result<Vec<(&'static str, bool, Proposal)>, SceneError> {
    let g = &s.geometry;
    let mut effects = vec![];
    let (occ, rank1) = occluder_and_effects(s, &mut effects)?;
    let t = Situation {
        s,
        n: s.run.n,
        near: paraxial_error(g.distance) > g.paraxial_tolerance,
        off: (g.depth - 0.5).abs() > 1e-12,
        planes: 1 + g.extra_scene_distances.len(),
        two_d: g.dimension == 2,
        occ: &occ,
        rank1,
    };
    let mut out = vec![];
    for r in RULES {
        if let Answer::Accept { dense, build, .. } = (r.answer)(&t) {
            out.push((r.name, dense, build()?));
        }
    }
    Ok(out)
}

/// Decide the effects, ask every rule, and build the chosen operator: the cheapest accepted
/// proposal that is not dense, or the cheapest dense one when no fast one applies.
pub fn plan(s: &SceneFile) -> Result<Plan, SceneError> {
    let g = &s.geometry;
    let n = s.run.n;
    let repeat = s.occluder.repeat;
    let par = paraxial_error(g.distance);
    let near = par > g.paraxial_tolerance;
    let off = (g.depth - 0.5).abs() > 1e-12;
    let planes = 1 + g.extra_scene_distances.len();
    let two_d = g.dimension == 2;
    let mut effects = vec![
        Effect {
            name: "2D",
            present: two_d,
            reason: format!("geometry.dimension = {}", g.dimension),
        },
        Effect {
            name: "repeating mask",
            present: repeat,
            reason: if repeat {
                format!("one period of {n} cells repeats once: circulant structure")
            } else {
                format!("{} cells, no repetition: Toeplitz structure", 2 * n - 1)
            },
        },
        Effect {
            name: "off halfway",
            present: off,
            reason: format!("occluder at depth {} of the gap (halfway is 0.5)", g.depth),
        },
        Effect {
            name: "near-field falloff",
            present: near,
            reason: format!(
                "largest departure from paraxial 1/(1 + D^2) = {par:.3e} at D = {} {} tolerance {}",
                g.distance,
                if near { ">" } else { "<=" },
                g.paraxial_tolerance
            ),
        },
        Effect {
            name: "scene depth (several planes)",
            present: planes > 1,
            reason: format!("{planes} scene plane(s)"),
        },
    ];
    let (occ, rank1) = occluder_and_effects(s, &mut effects)?;
    let t = Situation {
        s,
        n,
        near,
        off,
        planes,
        two_d,
        occ: &occ,
        rank1,
    };
    let mut reports = Vec::with_capacity(RULES.len());
    let mut builders = Vec::new();
    for r in RULES {
        match (r.answer)(&t) {
            Answer::Accept {
                reason,
                cost,
                dense,
                build,
            } => {
                reports.push(RuleReport {
                    rule: r.name,
                    handles: r.handles,
                    accepted: true,
                    reason,
                    cost: Some(cost),
                    dense,
                    chosen: false,
                });
                builders.push((reports.len() - 1, cost, dense, build));
            }
            Answer::Refuse(reason) => reports.push(RuleReport {
                rule: r.name,
                handles: r.handles,
                accepted: false,
                reason,
                cost: None,
                dense: false,
                chosen: false,
            }),
        }
    }
    // Fast first, then by flops, then by rule order.
    let best = builders
        .iter()
        .enumerate()
        .min_by(|(_, a), (_, b)| a.2.cmp(&b.2).then(a.1.flops.total_cmp(&b.1.flops)).then(a.0.cmp(&b.0)))
        .map(|(k, _)| k);
    let Some(k) = best else {
        let why: Vec<String> = reports.iter().map(|r| format!("{}: {}", r.rule, r.reason)).collect();
        return Err(err(format!(
            "no representation applies to this scene ({})",
            why.join("; ")
        )));
    };
    let (idx, _, _, build) = builders.swap_remove(k);
    reports[idx].chosen = true;
    let prop = build()?;
    drop(builders);
    drop(t);
    let p = if s.glass.is_some() && !two_d {
        1.0
    } else {
        occ.open_fraction()
    };
    Ok(Plan {
        effects,
        operator: prop.operator,
        representation: prop.why,
        n_scene: prop.n_scene,
        n_obs: prop.n_obs,
        planes,
        p,
        n,
        occluder: occ,
        rules: reports,
    })
}
