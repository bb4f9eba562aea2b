//! `umbra simulate`: run a scene file end to end.

use super::outln;
use super::{check_writable, print_json, CliError, Outcome};
use std::path::PathBuf;
use std::process::ExitCode;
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

pub fn run(a: Args) -> Outcome {
    let s = SceneFile::load(&a.scene)?;
    if a.explain {
        // The plan is printed without simulating: the outputs of a run have nothing to hold.
        for (flag, given) in [
            ("--png", a.png.is_some()),
            ("--save-npy", a.save_npy.is_some()),
            ("--checkpoint", a.checkpoint.is_some()),
        ] {
            if given {
                return Err(CliError::arg(
                    flag,
                    format!("--explain prints the plan without simulating, so {flag} has nothing to write; run once with --explain and once with {flag}"),
                ));
            }
        }
        let e = umbra::api::sim::explain(&s)?;
        if a.json {
            return print_json(&e);
        }
        for l in &e.text {
            outln!("{l}");
        }
        return Ok(ExitCode::SUCCESS);
    }
    for (flag, p) in [("--png", &a.png), ("--checkpoint", &a.checkpoint)] {
        if let Some(p) = p {
            check_writable(flag, p)?;
        }
    }
    if let Some(dir) = &a.save_npy {
        if !dir.is_dir() {
            return Err(CliError::arg(
                "--save-npy",
                format!(
                    "{}: not a directory; give an existing directory to write scene.npy, observation.npy and reconstruction.npy into",
                    dir.display()
                ),
            ));
        }
        for f in umbra::api::sim::TRACE_FILES {
            check_writable("--save-npy", &dir.join(f))?;
        }
    }
    let cp = a.checkpoint.as_deref().map(|p| (a.scene.as_path(), p));
    // Samples, and on the conjugate-gradient route each iteration of the solve (a run at the
    // stated limits takes minutes).
    let bar = super::progress::Progress::new(Some(s.run.samples as u64), "samples");
    let shown = |p: umbra::sim::run::RunProgress| {
        let what = match p.iteration {
            Some((i, r)) => format!("sample {}: CG iteration {i}, residual {r:.1e}", p.sample + 1),
            None => format!("sample {}", p.sample + 1),
        };
        bar.set(p.sample as u64, Some(p.samples as u64), &what);
    };
    let out = umbra::api::sim::simulate_observed(&s, cp, &shown);
    bar.finish();
    let out = out?;
    let two_d = s.geometry.dimension == 2;
    if let Some(p) = &a.png {
        umbra::sim::picture::write(p, s.run.n, two_d, &out.traces)?;
        eprintln!("wrote {}", p.display());
    }
    if let Some(dir) = &a.save_npy {
        umbra::api::sim::save_traces(dir, &out.traces, two_d)?;
        eprintln!(
            "wrote scene.npy, observation.npy, reconstruction.npy in {}",
            dir.display()
        );
    }
    if a.json {
        return print_json(&out);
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
    Ok(ExitCode::SUCCESS)
}
