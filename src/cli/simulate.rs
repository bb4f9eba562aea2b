//! `umbra simulate`: run a scene file end to end.

use super::{fail, print_json};
use std::path::PathBuf;
use umbra::sim::scene::SceneFile;

#[derive(clap::Args)]
pub struct Args {
    /// The scene file (TOML; see docs/scenes.md and examples/).
    scene: PathBuf,
    /// Print the effects found, why each was included or left out, and the representation.
    #[arg(long)]
    explain: bool,
    /// Write a PNG of scene, observation and reconstruction here.
    #[arg(long)]
    png: Option<PathBuf>,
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
    let cp = match &a.checkpoint {
        Some(path) => match std::fs::read_to_string(&a.scene) {
            Ok(text) => Some(umbra::sim::run::Checkpointing {
                path,
                fingerprint: umbra::maxdet::checkpoint::fingerprint(&format!("{}\n{text}", env!("CARGO_PKG_VERSION"))),
            }),
            Err(e) => return fail(format!("cannot read {}: {e}", a.scene.display())),
        },
        None => None,
    };
    let out = match umbra::sim::run::run_checkpointed(&s, cp.as_ref()) {
        Ok(o) => o,
        Err(e) => return fail(e),
    };
    if a.explain {
        println!("effects:");
        for e in &out.plan.effects {
            println!("  [{}] {}: {}", if e.present { "x" } else { " " }, e.name, e.reason);
        }
        println!("operator: {} ({})", out.plan.operator.kind(), out.plan.representation);
        println!("reconstruction: {}", out.report.route);
    }
    if let Some(p) = &a.png {
        if let Err(e) = umbra::sim::picture::write(p, s.run.n, s.geometry.dimension == 2, &out.traces) {
            return fail(e);
        }
        eprintln!("wrote {}", p.display());
    }
    if a.json {
        #[derive(serde::Serialize)]
        struct J<'a> {
            effects: &'a [umbra::sim::plan::Effect],
            report: &'a umbra::sim::run::RunReport,
        }
        return print_json(&J {
            effects: &out.plan.effects,
            report: &out.report,
        });
    }
    let r = &out.report;
    println!(
        "operator        {} ({} scene x {} observation pixels)",
        r.operator, r.pixels.0, r.pixels.1
    );
    println!("reconstruction  {}", r.route);
    println!(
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
        println!("expected MSE    {e:.6e} per pixel (posterior trace)");
    }
    println!("PSNR            {:.2} dB (first sample)", r.psnr_db);
    match r.mi_bits {
        Some(m) => println!("MI              {m:.4} bits (thesis convention)"),
        None => println!("MI              not computed on the conjugate-gradient route"),
    }
    0
}
