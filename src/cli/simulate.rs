//! `umbra simulate`: run a scene file end to end.

use super::outln;
use super::{fail, print_json};
use std::path::PathBuf;
use umbra::sim::scene::SceneFile;

#[derive(clap::Args)]
pub struct Args {
    /// The scene file (TOML; see docs/scenes.md and examples/).
    scene: PathBuf,
    /// Print the effects found, every planner rule with its answer and cost, and the solver (with
    /// --json these are in the JSON, and no text is printed).
    #[arg(long)]
    explain: bool,
    /// Write a PNG of scene, observation and reconstruction here.
    #[arg(long)]
    png: Option<PathBuf>,
    /// Save the first sample's scene, observation and reconstruction as float64 .npy files
    /// (scene.npy, observation.npy, reconstruction.npy) in this directory, for re-plotting.
    #[arg(long)]
    save_npy: Option<PathBuf>,
    /// Save progress here (atomically, every 5 s) and resume from it if it exists.
    #[arg(long)]
    checkpoint: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> i32 {
    let s = match SceneFile::load(&a.scene) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    for (flag, p) in [("--png", &a.png), ("--checkpoint", &a.checkpoint)] {
        if let Some(p) = p {
            if let Err(e) = umbra::io::check_writable(p) {
                return fail(format!("{flag} {}: cannot be written: {e}", p.display()));
            }
        }
    }
    if let Some(dir) = &a.save_npy {
        if !dir.is_dir() {
            return fail(format!(
                "--save-npy {}: not a directory; give an existing directory to write scene.npy, observation.npy and reconstruction.npy into",
                dir.display()
            ));
        }
        for f in ["scene.npy", "observation.npy", "reconstruction.npy"] {
            if let Err(e) = umbra::io::check_writable(&dir.join(f)) {
                return fail(format!("--save-npy: {} cannot be written: {e}", dir.join(f).display()));
            }
        }
    }
    let cp = match &a.checkpoint {
        Some(path) => {
            // The fingerprint covers the contents of the scene file and of every file it names
            // (in order, not by how their paths are spelled: `./s.toml` and `/abs/s.toml` are
            // the same run), and umbra's version.
            let mut text = format!("{}\n", env!("CARGO_PKG_VERSION"));
            for (i, f) in std::iter::once(a.scene.clone()).chain(s.input_files()).enumerate() {
                match umbra::io::read_limited(&f, 512 << 20) {
                    Ok(b) => text.push_str(&format!("file {i}:{}\n", umbra::io::fingerprint_bytes(&b))),
                    Err(e) => return fail(format!("cannot read {}: {e}", f.display())),
                }
            }
            Some(umbra::sim::run::Checkpointing {
                path,
                fingerprint: umbra::io::fingerprint(&text),
            })
        }
        None => None,
    };
    let out = match umbra::sim::run::run_checkpointed(&s, cp.as_ref()) {
        Ok(o) => o,
        Err(e) => return fail(e),
    };
    if a.explain && !a.json {
        outln!("effects:");
        for e in &out.plan.effects {
            outln!("  [{}] {}: {}", if e.present { "x" } else { " " }, e.name, e.reason);
        }
        outln!("rules (the cheapest accepted fast representation is chosen; dense only when no fast one applies):");
        for r in &out.plan.rules {
            let cost = r.cost.map_or(String::new(), |c| {
                format!(
                    ", {:.2e} flops and {:.2e} bytes per product{}",
                    c.flops,
                    c.bytes,
                    if r.dense { ", dense" } else { "" }
                )
            });
            outln!(
                "  {} {:<26} {}: {}{cost}",
                if r.chosen {
                    "=>"
                } else if r.accepted {
                    " +"
                } else {
                    " -"
                },
                r.rule,
                r.handles,
                r.reason
            );
        }
        outln!("operator: {} ({})", out.plan.operator.kind(), out.plan.representation);
        let sp = &out.report.solver;
        outln!(
            "reconstruction: {} ({}; setup {:.2e} flops, {:.2e} flops {})",
            sp.route,
            sp.reason,
            sp.setup_flops,
            sp.solve_flops,
            sp.solve_unit
        );
    }
    if let Some(p) = &a.png {
        if let Err(e) = umbra::sim::picture::write(p, s.run.n, s.geometry.dimension == 2, &out.traces) {
            return fail(e);
        }
        eprintln!("wrote {}", p.display());
    }
    if let Some(dir) = &a.save_npy {
        let two_d = s.geometry.dimension == 2;
        let shape = |len: usize| umbra::sim::run::Traces::shape(len, two_d);
        for (name, v) in [
            ("scene.npy", &out.traces.scene),
            ("observation.npy", &out.traces.observation),
            ("reconstruction.npy", &out.traces.reconstruction),
        ] {
            let path = dir.join(name);
            let bytes = umbra::mask::npy::f64_npy(&shape(v.len()), v);
            if let Err(e) = umbra::io::atomic_write(&path, &bytes) {
                return fail(format!("cannot write {}: {e}", path.display()));
            }
        }
        eprintln!(
            "wrote scene.npy, observation.npy, reconstruction.npy in {}",
            dir.display()
        );
    }
    if a.json {
        #[derive(serde::Serialize)]
        struct J<'a> {
            effects: &'a [umbra::sim::plan::Effect],
            rules: &'a [umbra::sim::plan::RuleReport],
            report: &'a umbra::sim::run::RunReport,
        }
        return print_json(&J {
            effects: &out.plan.effects,
            rules: &out.plan.rules,
            report: &out.report,
        });
    }
    let r = &out.report;
    outln!(
        "operator        {} ({} scene x {} observation pixels)",
        r.operator,
        r.pixels.0,
        r.pixels.1
    );
    outln!("reconstruction  {}", r.route);
    outln!(
        "MSE per pixel   {:.6e}{} over {} sample(s); prior variance {:.6e}",
        r.mse_per_pixel.0,
        if r.mse_per_pixel.1.is_finite() {
            format!(" +- {:.2e}", r.mse_per_pixel.1)
        } else {
            String::new()
        },
        r.samples,
        r.prior_variance_per_pixel
    );
    if let Some(e) = r.expected_mse_per_pixel {
        outln!("expected MSE    {e:.6e} per pixel (posterior trace)");
    }
    match r.psnr_db {
        Some(p) => outln!("PSNR            {p:.2} dB (first sample)"),
        None => {
            outln!("PSNR            undefined (the first scene sample has one value, or its reconstruction is exact)")
        }
    }
    if let Some(c) = &r.cg {
        outln!(
            "CG              {} in {} iterations (worst sample): relative residual {:.2e}, tolerance {:.0e}",
            if c.converged { "converged" } else { "NOT converged" },
            c.iterations,
            c.relative_residual,
            c.tolerance
        );
    }
    match r.mi_bits {
        Some(m) => outln!("MI              {m:.4} bits (thesis convention)"),
        None => outln!("MI              not computed on the conjugate-gradient route"),
    }
    0
}
