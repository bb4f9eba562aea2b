//! The planner's rules (thesis 1.3, 3.6, 3.11, 3.12, 3.16-3.18, 3.21): each a small named
//! function of the [`Situation`] that proposes a [`Recipe`] with the cost of one product, or
//! refuses with its reason. The order of [`RULES`] is the order `--explain` lists them and breaks
//! ties between equal costs.

use super::recipe::{LayerCells, Recipe, StackPlane};
use super::situation::Situation;
use crate::sim::operator::{check_dense, costs, Cost};
use crate::sim::scene::OffHalfway;

/// An accepting rule's proposal: the recipe, the planner's estimate of one product's cost, and
/// whether the operator is a dense matrix.
#[derive(Debug, Clone)]
pub struct Candidate {
    /// What to build.
    pub recipe: Recipe,
    /// Why the rule applies.
    pub reason: String,
    /// The planner's estimate of one product (what the choice compares).
    pub cost: Cost,
    /// A dense matrix (chosen only when no fast proposal exists).
    pub dense: bool,
}

/// A rule's answer.
#[derive(Debug, Clone)]
pub enum Answer {
    /// The rule applies.
    Accept(Candidate),
    /// The rule does not apply, and why.
    Refuse(String),
}

/// One rule of the planner.
pub struct Rule {
    /// Name.
    pub name: &'static str,
    /// The effect or case it handles.
    pub handles: &'static str,
    /// Its answer.
    pub answer: fn(&Situation) -> Answer,
}

/// The rules, in the order they are asked (and listed by `--explain`).
pub const RULES: &[Rule] = &[
    Rule {
        name: "glass",
        handles: "flat glass (3.21)",
        answer: glass,
    },
    Rule {
        name: "layered occluder",
        handles: "non-planar occluder (3.16)",
        answer: layered,
    },
    Rule {
        name: "depth stack",
        handles: "several scene planes (3.16)",
        answer: depth_stack,
    },
    Rule {
        name: "near-field dense",
        handles: "near-field falloff, 1D (3.12)",
        answer: near_field,
    },
    Rule {
        name: "stretched Toeplitz",
        handles: "off halfway, 1D, stretched (3.11)",
        answer: stretched_toeplitz,
    },
    Rule {
        name: "point-sampled dense",
        handles: "any planar paraxial 1D scene (exact at halfway; the point-sampled model off halfway)",
        answer: point_sampled,
    },
    Rule {
        name: "circulant",
        handles: "a repeating 1D mask halfway (3.6)",
        answer: circulant,
    },
    Rule {
        name: "halfway Toeplitz",
        handles: "a finite 1D mask halfway (3.11)",
        answer: halfway_toeplitz,
    },
    Rule {
        name: "2D near-field dense",
        handles: "near-field falloff, 2D (3.12)",
        answer: near_field_2d,
    },
    Rule {
        name: "2D stretched convolution",
        handles: "off halfway, 2D (3.11 along both axes)",
        answer: stretched_conv_2d,
    },
    Rule {
        name: "separable",
        handles: "a rank-1 2D mask halfway (3.18)",
        answer: separable,
    },
    Rule {
        name: "2D circulant",
        handles: "a repeating 2D mask halfway (3.17)",
        answer: circulant_2d,
    },
    Rule {
        name: "2D convolution window",
        handles: "any 2D mask halfway (3.17)",
        answer: conv_window_2d,
    },
    Rule {
        name: "2D dense tensor",
        handles: "any 2D mask halfway, as a matrix (3.17)",
        answer: dense_tensor_2d,
    },
];

fn refuse(why: impl Into<String>) -> Answer {
    Answer::Refuse(why.into())
}

fn accept(recipe: Recipe, reason: String, cost: Cost, dense: bool) -> Answer {
    Answer::Accept(Candidate {
        recipe,
        reason,
        cost,
        dense,
    })
}

/// Accept a dense `r x c` proposal when it fits in memory; otherwise refuse with its size (a
/// plan never proposes what could not be built).
fn accept_dense(recipe: Recipe, reason: String, r: usize, c: usize) -> Answer {
    match check_dense(r, c) {
        Ok(()) => accept(recipe, reason, dense_cost(r, c), true),
        Err(e) => refuse(e.to_string()),
    }
}

/// Accept a fast recipe whose cost the planner prices exactly: one product of the operator
/// it builds.
fn accept_exact(recipe: Recipe, reason: String) -> Answer {
    let cost = recipe.product_cost();
    accept(recipe, reason, cost, false)
}

fn dense_cost(r: usize, c: usize) -> Cost {
    costs::dense(r, c)
}

/// Scene pixels of the stretched operator at the situation's depth: `2n depth` rounded into
/// `1..2n - 1` (thesis 3.11), and the observation pixels `2n - ns`.
fn stretched_pixels(t: &Situation) -> (usize, usize) {
    let n = t.n;
    let ns = ((2 * n) as f64 * t.depth).round().clamp(1.0, (2 * n - 1) as f64) as usize;
    (ns, 2 * n - ns)
}

/// Why a 1D single-plane representation does not apply, if it does not.
fn one_d_planar(t: &Situation) -> Option<String> {
    if t.two_d {
        Some("a 1D representation; the scene is 2D".into())
    } else if t.glass.is_some() {
        Some("the scene has flat glass".into())
    } else if !t.extra_layers.is_empty() {
        Some("the occluder has extra layers".into())
    } else if t.planes() > 1 {
        Some(format!("{} scene planes", t.planes()))
    } else {
        None
    }
}

/// Why a 2D paraxial single-plane representation does not apply, if it does not.
fn two_d_paraxial(t: &Situation) -> Option<String> {
    if !t.two_d {
        Some("a 2D representation; the scene is 1D".into())
    } else if t.planes() > 1 {
        Some(format!("{} scene planes: the depth stack", t.planes()))
    } else if t.near {
        Some("near-field falloff breaks convolution structure".into())
    } else {
        None
    }
}

fn glass(t: &Situation) -> Answer {
    let Some(gl) = &t.glass else {
        return refuse("no [glass] table");
    };
    if t.two_d {
        return refuse("glass is simulated in 1D");
    }
    accept_dense(
        Recipe::Glass {
            n: t.n,
            distance: t.distances[0],
            thickness: gl.thickness,
            index: gl.index,
        },
        format!("glass of thickness {} and index {}", gl.thickness, gl.index),
        t.n,
        t.n,
    )
}

fn layered(t: &Situation) -> Answer {
    if t.extra_layers.is_empty() {
        return refuse("no [[extra_layer]]");
    }
    if t.two_d || t.glass.is_some() {
        return refuse("layered occluders are simulated in 1D without glass");
    }
    if t.near {
        return refuse(
            "[[extra_layer]] occluders are simulated under the paraxial approximation: increase geometry.distance",
        );
    }
    let d0 = t.distances[0];
    let layers = t
        .extra_layers
        .iter()
        .map(|l| {
            let cells: Vec<f64> = l.seq.chars().map(|c| (c == '1') as u8 as f64).collect();
            LayerCells {
                height: l.depth * d0,
                count: cells.len(),
                cells,
            }
        })
        .collect();
    accept_dense(
        Recipe::Layered {
            n: t.n,
            mask_height: t.depth * d0,
            layers,
            distances: t.distances.clone(),
        },
        format!("{} extra layer(s)", t.extra_layers.len()),
        t.n,
        t.n * t.planes(),
    )
}

fn depth_stack(t: &Situation) -> Answer {
    if t.planes() == 1 {
        return refuse("one scene plane");
    }
    if t.glass.is_some() || !t.extra_layers.is_empty() {
        return refuse("handled by another rule (glass or layers)");
    }
    let n = t.n;
    // Pixels per plane and sensor: n (1D) or n^2 (2D).
    let m = if t.two_d { n * n } else { n };
    if let Err(e) = check_dense(m, m) {
        return refuse(e.to_string());
    }
    // One part per plane: halfway and paraxial planes are fast, the others dense.
    let h = t.depth * t.distances[0];
    let planes: Vec<StackPlane> = t
        .distances
        .iter()
        .map(|&d| {
            let fraction = h / d;
            let near = t.near_at(d);
            StackPlane {
                fraction,
                falloff_distance: near.then_some(d),
                fast: (fraction - 0.5).abs() <= 1e-12 && !near,
            }
        })
        .collect();
    // The dense blocks together must fit: the 1 GiB limit is on the whole stack, not per
    // plane (an 11 KB scene with 1000 planes once reached 8 GB).
    let dense_planes = planes.iter().filter(|p| !p.fast).count();
    if let Err(e) = check_dense(m, m.saturating_mul(dense_planes)) {
        return refuse(format!("{dense_planes} dense planes together: {e}"));
    }
    let fast_cost = if t.two_d {
        let pad = crate::fft::good_size(3 * n - 2);
        Cost::fft(pad * pad, 2)
    } else {
        Cost::fft(4 * n, 3)
    };
    let cost = planes.iter().fold(Cost { flops: 0.0, bytes: 0.0 }, |a, p| {
        let c = if p.fast { fast_cost } else { dense_cost(m, m) };
        Cost {
            flops: a.flops + c.flops,
            bytes: a.bytes.max(c.bytes),
        }
    });
    let dense = dense_planes > 0;
    accept(
        Recipe::DepthStack {
            n,
            two_d: t.two_d,
            repeat: t.occluder.repeat(),
            planes,
        },
        format!("{} scene planes", t.planes()),
        cost,
        dense,
    )
}

fn near_field(t: &Situation) -> Answer {
    if let Some(why) = one_d_planar(t) {
        return refuse(why);
    }
    if !t.near {
        return refuse("paraxial: the falloff is within the tolerance");
    }
    accept_dense(
        Recipe::PointSampled {
            n: t.n,
            depth: t.depth,
            falloff_distance: Some(t.distances[0]),
        },
        "the falloff multiplies the occlusion matrix elementwise".into(),
        t.n,
        t.n,
    )
}

fn stretched_toeplitz(t: &Situation) -> Answer {
    if let Some(why) = one_d_planar(t) {
        return refuse(why);
    }
    if t.near {
        return refuse("near field");
    }
    if !t.off {
        return refuse("the occluder is halfway");
    }
    if t.off_halfway != OffHalfway::Stretched {
        return refuse("geometry.off_halfway = \"point-sampled\"");
    }
    let (ns, no) = stretched_pixels(t);
    accept_exact(
        Recipe::StretchedToeplitz { ns, no },
        format!("depth {}: {no} observation x {ns} scene pixels", t.depth),
    )
}

fn point_sampled(t: &Situation) -> Answer {
    if let Some(why) = one_d_planar(t) {
        return refuse(why);
    }
    if t.near {
        return refuse("near field: the near-field rule");
    }
    if t.off && t.off_halfway == OffHalfway::Stretched {
        return refuse("off halfway the scene asks for the stretched representation");
    }
    accept_dense(
        Recipe::PointSampled {
            n: t.n,
            depth: t.depth,
            falloff_distance: None,
        },
        format!("point sampling at depth {}", t.depth),
        t.n,
        t.n,
    )
}

/// Why a 1D halfway paraxial representation does not apply, if it does not.
fn one_d_halfway(t: &Situation) -> Option<String> {
    one_d_planar(t).or_else(|| {
        if t.near {
            Some("near field".into())
        } else if t.off {
            Some("off halfway".into())
        } else {
            None
        }
    })
}

fn circulant(t: &Situation) -> Answer {
    if let Some(why) = one_d_halfway(t) {
        return refuse(why);
    }
    if !t.occluder.repeat() {
        return refuse("the mask does not repeat");
    }
    accept_exact(
        Recipe::Circulant { n: t.n },
        "one period repeats, halfway, paraxial".into(),
    )
}

fn halfway_toeplitz(t: &Situation) -> Answer {
    if let Some(why) = one_d_halfway(t) {
        return refuse(why);
    }
    if t.occluder.repeat() {
        return refuse("the mask repeats: the circulant rule");
    }
    accept_exact(
        Recipe::HalfwayToeplitz { n: t.n },
        "2n - 1 finite cells, halfway, paraxial".into(),
    )
}

fn near_field_2d(t: &Situation) -> Answer {
    if !t.two_d {
        return refuse("a 2D representation; the scene is 1D");
    }
    if t.planes() > 1 {
        return refuse(format!("{} scene planes: the depth stack", t.planes()));
    }
    if !t.near {
        return refuse("paraxial: the falloff is within the tolerance");
    }
    let n = t.n;
    accept_dense(
        Recipe::PointSampled2D {
            n,
            depth: t.depth,
            falloff_distance: Some(t.distances[0]),
        },
        "the falloff depends on s - x, the mask on (1 - f) x + f s".into(),
        n * n,
        n * n,
    )
}

fn stretched_conv_2d(t: &Situation) -> Answer {
    if let Some(why) = two_d_paraxial(t) {
        return refuse(why);
    }
    if !t.off {
        return refuse("the occluder is halfway");
    }
    let (ns, no) = stretched_pixels(t);
    let pad = crate::fft::good_size(ns + 2 * t.n - 2);
    accept(
        Recipe::ConvWindow2D { ns, no },
        format!("depth {}: {no} x {no} observation of a {ns} x {ns} scene", t.depth),
        Cost::fft(pad * pad, 2),
        false,
    )
}

fn separable(t: &Situation) -> Answer {
    if let Some(why) = two_d_paraxial(t) {
        return refuse(why);
    }
    if t.off {
        return refuse("off halfway");
    }
    if !t.rank_one {
        return refuse("the mask matrix has rank > 1");
    }
    accept_exact(
        Recipe::Separable {
            n: t.n,
            repeat: t.occluder.repeat(),
        },
        "the 0/1 mask matrix has rank 1".into(),
    )
}

fn circulant_2d(t: &Situation) -> Answer {
    if let Some(why) = two_d_paraxial(t) {
        return refuse(why);
    }
    if t.off {
        return refuse("off halfway");
    }
    if !t.occluder.repeat() {
        return refuse("the mask does not repeat");
    }
    accept_exact(
        Recipe::Circulant2D { n: t.n },
        "one period repeats, halfway, paraxial".into(),
    )
}

fn conv_window_2d(t: &Situation) -> Answer {
    if let Some(why) = two_d_paraxial(t) {
        return refuse(why);
    }
    if t.off {
        return refuse("off halfway: the stretched rule");
    }
    let pad = crate::fft::good_size(3 * t.n - 2);
    accept(
        Recipe::ConvWindow2D { ns: t.n, no: t.n },
        "the central n x n window of a linear convolution".into(),
        Cost::fft(pad * pad, 2),
        false,
    )
}

fn dense_tensor_2d(t: &Situation) -> Answer {
    if let Some(why) = two_d_paraxial(t) {
        return refuse(why);
    }
    if t.off {
        return refuse("off halfway");
    }
    let n = t.n;
    accept_dense(
        Recipe::DenseTensor2D {
            n,
            repeat: t.occluder.repeat(),
        },
        format!("{} x {} entries fit", n * n, n * n),
        n * n,
        n * n,
    )
}
