//! The planner (thesis 1.3, 3.11, 3.12, 3.16-3.18, 3.21), modelled on an FFT planner: a plan
//! describes the computation without doing it. [`plan`] decides the effects of a scene once
//! ([`Situation`]), asks every rule of [`RULES`] for a [`Recipe`] with its cost, keeps the
//! cheapest proposal that is not dense (a dense one only when no fast one applies), and returns
//! a [`Plan`]: the recipe, the solver the reconstruction will use, the [`Discretisation`] and
//! every rule's answer. Nothing is built until [`Plan::build`]; `umbra simulate --explain` and
//! `umbra.explain` print the same plan without simulating.
//!
//! Adding a representation: its file under `operator/`, one [`Recipe`] variant with its build,
//! shape and cost, one rule in `rules.rs` (see `docs/architecture.md`).

mod recipe;
mod rules;
mod situation;

pub use super::builders::{conv_window_2d, halfway_1d, point_sampled, point_sampled_2d, rank_one, tensor_entry};
pub use super::occluder::Occluder;
pub use recipe::{LayerCells, Recipe, StackPlane};
pub use rules::{Answer, Candidate, Rule, RULES};
pub use situation::Situation;

use super::discretisation::{Discretisation, Grids, PriorSetting};
use super::operator::{Cost, Operator};
use super::reconstruct::{Form, Route, SolverPlan};
use super::scene::{SceneError, SceneFile};
use serde::Serialize;

/// One effect and whether it is simulated.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Effect {
    /// Name.
    pub name: &'static str,
    /// Simulated?
    pub present: bool,
    /// Why (the numbers behind the decision).
    pub reason: String,
}

impl Effect {
    /// An effect with its reason.
    pub fn new(name: &'static str, present: bool, reason: impl Into<String>) -> Effect {
        Effect {
            name,
            present,
            reason: reason.into(),
        }
    }
}

/// One rule's answer for a scene.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RuleReport {
    /// The rule.
    pub rule: &'static str,
    /// The effect or case it handles.
    pub handles: &'static str,
    /// Whether it proposed a representation.
    pub accepted: bool,
    /// Why it accepted or refused.
    pub reason: String,
    /// The planner's estimate of one product of its operator (accepted rules).
    pub cost: Option<Cost>,
    /// Whether the proposal is dense.
    pub dense: bool,
    /// Whether the planner chose it.
    pub chosen: bool,
}

/// The chosen operator as the plan describes it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OperatorPlan {
    /// The recipe.
    pub recipe: Recipe,
    /// The name of the operator it builds.
    pub kind: &'static str,
    /// Why this representation is exact.
    pub representation: String,
    /// `(rows, cols)`: observation and scene values.
    pub shape: (usize, usize),
    /// The cost of one product of the built operator.
    pub product_cost: Cost,
}

/// A scene's plan: what will be built and how it will be solved, with every decision behind
/// it. A value: nothing is built or run.
#[derive(Debug, Clone, Serialize)]
pub struct Plan {
    /// Every effect considered.
    pub effects: Vec<Effect>,
    /// Every rule the planner asked, in order, with its answer.
    pub rules: Vec<RuleReport>,
    /// The operator.
    pub operator: OperatorPlan,
    /// The reconstruction route and its cost.
    pub solver: SolverPlan,
    /// The prior scale, the noise variance and the shot-noise term on the planned grids.
    pub discretisation: Discretisation,
    /// Scene planes.
    pub planes: usize,
    /// The occluder the recipe is built from.
    #[serde(skip)]
    pub occluder: Occluder,
}

impl Plan {
    /// Build the chosen operator.
    pub fn build(&self) -> Result<Operator, SceneError> {
        self.operator.recipe.build(&self.occluder)
    }

    /// The plan in words, one line each: the effects, every rule with its answer and cost, the
    /// operator and the solver (what `umbra simulate --explain` prints).
    pub fn lines(&self) -> Vec<String> {
        let mut out = vec!["effects:".to_string()];
        for e in &self.effects {
            out.push(format!(
                "  [{}] {}: {}",
                if e.present { "x" } else { " " },
                e.name,
                e.reason
            ));
        }
        out.push(
            "rules (the cheapest accepted fast representation is chosen; dense only when no fast one applies):".into(),
        );
        for r in &self.rules {
            let cost = r.cost.map_or(String::new(), |c| {
                format!(
                    ", {:.2e} flops and {:.2e} bytes per product{}",
                    c.flops,
                    c.bytes,
                    if r.dense { ", dense" } else { "" }
                )
            });
            let mark = if r.chosen {
                "=>"
            } else if r.accepted {
                " +"
            } else {
                " -"
            };
            out.push(format!("  {mark} {:<26} {}: {}{cost}", r.rule, r.handles, r.reason));
        }
        out.push(format!(
            "operator: {} ({})",
            self.operator.kind, self.operator.representation
        ));
        let sp = &self.solver;
        out.push(format!(
            "reconstruction: {} ({}; setup {:.2e} flops, {:.2e} flops {})",
            sp.route, sp.reason, sp.setup_flops, sp.solve_flops, sp.solve_unit
        ));
        let d = &self.discretisation;
        out.push(format!(
            "discretisation: {} scene x {} observation pixels{} at nominal n = {}; scene pixel variance {} (theta {} x stretch {}{}); noise variance {} = (W {} + p J {}) x observation / nominal^2",
            d.grids.n_scene,
            d.grids.n_obs,
            if d.grids.dimension == 2 { " per side" } else { "" },
            d.grids.n,
            crate::display::num(d.pixel_variance),
            crate::display::num(d.theta),
            crate::display::num(d.stretch),
            if d.grids.dimension == 2 { "^2" } else { "" },
            crate::display::num(d.sigma2),
            crate::display::num(d.noise.w),
            crate::display::num(d.shot_noise),
        ));
        out
    }
}

/// The solver route of a recipe, decided before anything is built (the reconstructor decides
/// by the same [`Route::choose`] on the built operator).
fn route_of(recipe: &Recipe, two_d: bool) -> Route {
    let form = match recipe {
        Recipe::Circulant { .. } => Form::Circulant,
        Recipe::Circulant2D { .. } => Form::SquareCirculant2D,
        Recipe::Separable { .. } => Form::EqualSeparable,
        _ => Form::Other,
    };
    let (rows, cols) = recipe.shape();
    Route::choose(form, rows, cols, two_d)
}

/// Every rule's answer for a situation, in order.
pub fn answers(t: &Situation) -> Vec<(&'static Rule, Answer)> {
    RULES.iter().map(|r| (r, (r.answer)(t))).collect()
}

/// Every accepted rule's candidate for `s` with its operator built (for tests: all must be the
/// same linear map where their shapes agree, and each recipe must describe what it builds).
pub fn every_candidate(s: &SceneFile) -> Result<Vec<(&'static str, Candidate, Operator)>, SceneError> {
    let (t, _) = Situation::new(s)?;
    let mut out = vec![];
    for (r, a) in answers(&t) {
        if let Answer::Accept(c) = a {
            let op = c.recipe.build(&t.occluder)?;
            out.push((r.name, c, op));
        }
    }
    Ok(out)
}

/// Plan a scene: decide the effects, ask every rule, choose the cheapest accepted proposal that
/// is not dense (or the cheapest dense one when no fast one applies; ties by rule order), the
/// solver and the discretisation. Nothing is built.
pub fn plan(s: &SceneFile) -> Result<Plan, SceneError> {
    let (t, effects) = Situation::new(s)?;
    let mut reports = Vec::with_capacity(RULES.len());
    let mut candidates = vec![];
    for (r, a) in answers(&t) {
        let (accepted, reason, cost, dense) = match a {
            Answer::Accept(c) => {
                let row = (true, c.reason.clone(), Some(c.cost), c.dense);
                candidates.push((reports.len(), c));
                row
            }
            Answer::Refuse(reason) => (false, reason, None, false),
        };
        reports.push(RuleReport {
            rule: r.name,
            handles: r.handles,
            accepted,
            reason,
            cost,
            dense,
            chosen: false,
        });
    }
    // Fast first, then by flops, then by rule order.
    let Some((idx, chosen)) = candidates.into_iter().min_by(|(ia, a), (ib, b)| {
        a.dense
            .cmp(&b.dense)
            .then(a.cost.flops.total_cmp(&b.cost.flops))
            .then(ia.cmp(ib))
    }) else {
        let why: Vec<String> = reports.iter().map(|r| format!("{}: {}", r.rule, r.reason)).collect();
        return Err(SceneError::Infeasible(format!(
            "no representation applies to this scene ({})",
            why.join("; ")
        )));
    };
    reports[idx].chosen = true;
    let recipe = chosen.recipe;
    let (rows, cols) = recipe.shape();
    let (n_scene, n_obs) = recipe.pixels();
    let product_cost = recipe.product_cost();
    let factor_side = match recipe {
        Recipe::Separable { n, .. } => n,
        _ => 0,
    };
    let solver = SolverPlan::new(route_of(&recipe, t.two_d), rows, cols, product_cost, factor_side);
    let discretisation = Discretisation::new(
        Grids {
            dimension: if t.two_d { 2 } else { 1 },
            n: t.n,
            n_scene,
            n_obs,
        },
        s.theta(),
        crate::info::model::Noise {
            w: s.noise.w,
            j: s.noise.j,
        },
        t.transmissivity(),
        PriorSetting {
            kind: s.scene.prior,
            beta: s.scene.beta,
            mean: s.scene.mean,
        },
    );
    Ok(Plan {
        effects,
        rules: reports,
        operator: OperatorPlan {
            kind: recipe.kind(),
            representation: recipe.why(),
            shape: (rows, cols),
            product_cost,
            recipe,
        },
        solver,
        discretisation,
        planes: t.planes(),
        occluder: t.occluder,
    })
}
