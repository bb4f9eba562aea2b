//! The simulator's results as the front ends return them (thesis 1.3, 3.7.5, 3.11): the plan of
//! a scene without running it ([`explain`]), and a whole run ([`simulate`]). `umbra simulate
//! --explain [--json]` prints [`Explanation`]; `umbra.explain` returns the same value as a dict
//! (a test compares the two on every example scene).

use crate::sim::plan::Plan;
use crate::sim::run::{Checkpointing, RunReport, Traces};
use crate::sim::scene::{SceneError, SceneFile};
use serde::Serialize;
use std::path::Path;

/// A scene's plan with its text form.
#[derive(Debug, Clone, Serialize)]
pub struct Explanation {
    /// The plan: effects, rules, operator recipe, solver, discretisation.
    #[serde(flatten)]
    pub plan: Plan,
    /// The plan in words, one line each (what `--explain` prints).
    pub text: Vec<String>,
}

/// The plan of a scene, nothing built or run.
pub fn explain(s: &SceneFile) -> Result<Explanation, SceneError> {
    let plan = crate::sim::plan::plan(s)?;
    let text = plan.lines();
    Ok(Explanation { plan, text })
}

/// A finished run.
#[derive(Debug, Clone, Serialize)]
pub struct Simulation {
    /// The plan that was run.
    pub plan: Explanation,
    /// Its numbers.
    pub report: RunReport,
    /// The first sample's scene, observation and reconstruction.
    #[serde(skip)]
    pub traces: Traces,
}

/// The fingerprint of a run for its checkpoint: umbra's version and the contents of the scene
/// file and of every file it names, in order (not their path spelling: `./s.toml` and
/// `/abs/s.toml` are the same run).
pub fn run_fingerprint(scene_path: &Path, s: &SceneFile) -> Result<String, SceneError> {
    let mut text = format!("{}\n", env!("CARGO_PKG_VERSION"));
    for (i, f) in std::iter::once(scene_path.to_path_buf())
        .chain(s.input_files())
        .enumerate()
    {
        let b = crate::io::read_limited(&f, 512 << 20).map_err(|e| SceneError::file("read", &f, e))?;
        text.push_str(&format!("file {i}:{}\n", crate::io::fingerprint_bytes(&b)));
    }
    Ok(crate::io::fingerprint(&text))
}

/// Run a scene, checkpointing to `checkpoint` (the scene's file `scene_path` is part of the
/// checkpoint's fingerprint).
pub fn simulate(s: &SceneFile, checkpoint: Option<(&Path, &Path)>) -> Result<Simulation, SceneError> {
    simulate_observed(s, checkpoint, &|_| {})
}

/// [`simulate`], reporting each sample and conjugate-gradient iteration to `progress`.
pub fn simulate_observed(
    s: &SceneFile,
    checkpoint: Option<(&Path, &Path)>,
    progress: &dyn Fn(crate::sim::run::RunProgress),
) -> Result<Simulation, SceneError> {
    let cp = match checkpoint {
        Some((scene_path, path)) => Some(Checkpointing {
            path,
            fingerprint: run_fingerprint(scene_path, s)?,
        }),
        None => None,
    };
    let out = crate::sim::run::run_observed(s, cp.as_ref(), progress)?;
    let text = out.plan.lines();
    Ok(Simulation {
        plan: Explanation { plan: out.plan, text },
        report: out.report,
        traces: out.traces,
    })
}

/// The first sample's traces as float64 `.npy` files `scene.npy`, `observation.npy` and
/// `reconstruction.npy` in `dir` (square arrays for a 2D run), each written atomically.
pub fn save_traces(dir: &Path, traces: &Traces, two_d: bool) -> Result<(), SceneError> {
    for (name, v) in trace_files(traces) {
        let path = dir.join(name);
        let bytes = crate::mask::npy::f64_npy(&Traces::shape(v.len(), two_d), v);
        crate::io::atomic_write(&path, &bytes).map_err(|e| SceneError::file("write", &path, e))?;
    }
    Ok(())
}

/// The files [`save_traces`] writes.
pub const TRACE_FILES: [&str; 3] = ["scene.npy", "observation.npy", "reconstruction.npy"];

/// The names of the trace files ([`TRACE_FILES`]) and their values.
pub fn trace_files(t: &Traces) -> [(&'static str, &Vec<f64>); 3] {
    let [s, o, r] = TRACE_FILES;
    [(s, &t.scene), (o, &t.observation), (r, &t.reconstruction)]
}
