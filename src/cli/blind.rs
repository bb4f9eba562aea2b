//! `umbra blind`: blind occluder estimation (thesis 4.5): simulate a video from a scene file,
//! estimate the occluder from a video by Algorithm 1, reconstruct the hidden scene with an
//! occluder by (4.3).

use super::{distinct, identity, outln, print_json, write_file, CliError, Outcome};
use std::path::PathBuf;
use std::process::ExitCode;
use umbra::nlos::blind::estimate::{Correlation, FrameKind, Readings, Sampling, Zeros};
use umbra::nlos::blind::picture::{frame_png, montage_png};
use umbra::nlos::blind::Image;

#[derive(clap::Subcommand)]
pub enum BlindCommand {
    /// Simulate a video (.npy of shape (T, H, W) or (T, H, W, 3)) from a scene file (TOML; see
    /// docs/nlos.md and examples/blind/lights.toml).
    Simulate(SimulateArgs),
    /// Estimate the occluder from a video (Algorithm 1).
    Estimate(EstimateArgs),
    /// Reconstruct the hidden scene from a video with a given occluder (eq. 4.3).
    Reconstruct(ReconstructArgs),
}

#[derive(clap::Args)]
pub struct SimulateArgs {
    /// The scene file.
    scene: PathBuf,
    /// Write the video here (.npy, float64).
    #[arg(long)]
    out: PathBuf,
    /// Also write the true occluder (.npy, (m, m), 0 closed and 1 open).
    #[arg(long)]
    occluder: Option<PathBuf>,
    /// Also write the hidden scene (.npy, (T, s, s) or (T, s, s, 3)).
    #[arg(long)]
    truth: Option<PathBuf>,
    /// Also write every frame (channel 0) as PNG into this folder (frame-00000.png, ..).
    #[arg(long)]
    png_frames: Option<PathBuf>,
    /// Also write a montage PNG: the occluder, a scene frame, its observation and a difference frame.
    #[arg(long)]
    montage: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum FramesArg {
    Difference,
    MeanSubtracted,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum DrawsArg {
    WithReplacement,
    WithoutReplacement,
    Sequential,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum CorrelationArg {
    Full,
    Same,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum ZerosArg {
    Absorbing,
    OffsetOne,
}

fn parse_size(s: &str) -> Result<(usize, usize), String> {
    let p: Vec<&str> = s.split([',', 'x']).map(str::trim).collect();
    let n = |t: &str| {
        t.parse::<usize>()
            .map_err(|_| format!("{s:?}: give the occluder size as ROWS,COLUMNS (or one side), whole numbers"))
    };
    match p.as_slice() {
        [a] => n(a).map(|v| (v, v)),
        [a, b] => Ok((n(a)?, n(b)?)),
        _ => Err(format!("{s:?}: give the occluder size as ROWS,COLUMNS (or one side)")),
    }
}

#[derive(clap::Args)]
pub struct EstimateArgs {
    /// The video: .npy of shape (T, H, W) or (T, H, W, 3), or a folder of PNG frames.
    video: PathBuf,
    /// Iterations (frames merged).
    #[arg(long, default_value_t = 100)]
    iterations: usize,
    /// Fixes the random draws.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Frames the estimate is built from.
    #[arg(long, value_enum, default_value = "difference")]
    frames: FramesArg,
    /// How frames are drawn (sequential: from frame --start on).
    #[arg(long, value_enum, default_value = "with-replacement")]
    draws: DrawsArg,
    /// First frame of sequential draws.
    #[arg(long, default_value_t = 0)]
    start: usize,
    /// Shifts the alignment may choose.
    #[arg(long, value_enum, default_value = "full")]
    correlation: CorrelationArg,
    /// Zero handling of the geometric mean.
    #[arg(long, value_enum, default_value = "absorbing")]
    zeros: ZerosArg,
    /// The occluder's size (ROWS,COLUMNS or one side): also cut the window of largest sum and
    /// threshold it at its mean.
    #[arg(long, value_parser = parse_size)]
    occluder_size: Option<(usize, usize)>,
    /// Write the frame-sized estimate here (.npy).
    #[arg(long)]
    out: PathBuf,
    /// Write the thresholded occluder (needs --occluder-size) here (.npy, 0/1).
    #[arg(long)]
    occluder: Option<PathBuf>,
    /// Write a PNG of the estimate (and the thresholded occluder).
    #[arg(long)]
    png: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

#[derive(clap::Args)]
pub struct ReconstructArgs {
    /// The video: .npy of shape (T, H, W) or (T, H, W, 3), or a folder of PNG frames.
    video: PathBuf,
    /// The occluder (.npy, 2D; 0 closed, 1 open, or any real transmissions).
    #[arg(long)]
    occluder: PathBuf,
    /// The assumed scene side (pixels).
    #[arg(long)]
    scene_size: usize,
    /// The regulariser lambda of (4.3) (with a 0/1 occluder and frames in the scene's units, the
    /// noise variance over the scene's pixel variance).
    #[arg(long)]
    lambda: f64,
    /// Write the reconstruction here (.npy, (T, s, s) or (T, s, s, 3)).
    #[arg(long)]
    out: PathBuf,
    /// Write a montage PNG of four reconstructed frames (channel 0).
    #[arg(long)]
    png: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(c: BlindCommand) -> Outcome {
    match c {
        BlindCommand::Simulate(a) => simulate(a),
        BlindCommand::Estimate(a) => estimate(a),
        BlindCommand::Reconstruct(a) => reconstruct(a),
    }
}

fn npy_image(x: &Image) -> Vec<u8> {
    umbra::mask::npy::f64_npy(&[x.rows, x.cols], &x.data)
}

fn simulate(a: SimulateArgs) -> Outcome {
    let outputs = [
        ("--out", Some(a.out.as_path())),
        ("--occluder", a.occluder.as_deref()),
        ("--truth", a.truth.as_deref()),
        ("--montage", a.montage.as_deref()),
    ];
    distinct(&[("scene file", &a.scene)], &outputs)?;
    if let Some(d) = &a.png_frames {
        if d.exists() && !d.is_dir() {
            return Err(CliError::arg(
                "--png-frames",
                format!("{} exists and is not a folder", d.display()),
            ));
        }
        // The frame files would replace any other output in that folder named like a frame.
        let folder = identity(&d.join("x"));
        for (f, p) in outputs.iter().filter_map(|(f, p)| p.map(|p| (*f, p))) {
            let id = identity(p);
            let name = id.file_name().and_then(|n| n.to_str()).unwrap_or("");
            if id.parent() == folder.parent() && name.starts_with("frame-") && name.ends_with(".png") {
                return Err(CliError::arg(
                    f,
                    format!(
                        "{} is where --png-frames writes a frame: give a path outside {} or another name",
                        p.display(),
                        d.display()
                    ),
                ));
            }
        }
    }
    let s = umbra::api::blind::load_scene(&a.scene)?;
    let v = umbra::api::blind::simulate(&s)?;
    write_file("--out", &a.out, &umbra::mask::npy::f64_npy(&v.shape, &v.video.values))?;
    if let Some(p) = &a.occluder {
        write_file("--occluder", p, &npy_image(&v.occluder))?;
    }
    if let Some(p) = &a.truth {
        let mut shape = vec![v.scene.frames, v.scene.rows, v.scene.cols];
        if v.scene.channels == 3 {
            shape.push(3);
        }
        write_file("--truth", p, &umbra::mask::npy::f64_npy(&shape, &v.scene.values))?;
    }
    let frames = umbra::api::blind::frames_of(&v.video);
    let scene = umbra::api::blind::frames_of(&v.scene);
    if let Some(d) = &a.png_frames {
        std::fs::create_dir_all(d)
            .map_err(|e| CliError::arg("--png-frames", format!("cannot create {}: {e}", d.display())))?;
        for (t, f) in frames.iter().enumerate() {
            write_file("--png-frames", &d.join(format!("frame-{t:05}.png")), &frame_png(&f[0])?)?;
        }
    }
    if let Some(p) = &a.montage {
        let t = frames.len() / 2;
        let diff = umbra::nlos::blind::model::differences(&[frames[t - 1][0].clone(), frames[t][0].clone()]);
        let panels = vec![
            ("true occluder".to_string(), v.occluder.clone()),
            (format!("scene, frame {t}"), scene[t][0].clone()),
            (format!("observation, frame {t}"), frames[t][0].clone()),
            (format!("difference, frame {t}"), diff[0].clone()),
        ];
        let title = format!(
            "simulated video: {} frames of {} x {}, noise sigma {:.3e}",
            v.shape[0], v.shape[1], v.shape[2], v.sigma
        );
        write_file("--montage", p, &montage_png(&title, &panels)?)?;
    }
    if a.json {
        return print_json(&v);
    }
    outln!(
        "{} frames of {} x {}{} ({} of {} occluder cells open, noise sigma {})",
        v.shape[0],
        v.shape[1],
        v.shape[2],
        if v.shape.len() == 4 { " x 3" } else { "" },
        v.open_cells,
        v.occluder.data.len(),
        umbra::display::num(v.sigma)
    );
    Ok(ExitCode::SUCCESS)
}

fn estimate(a: EstimateArgs) -> Outcome {
    distinct(
        &[("video", &a.video)],
        &[
            ("--out", Some(&a.out)),
            ("--occluder", a.occluder.as_deref()),
            ("--png", a.png.as_deref()),
        ],
    )?;
    if a.start != 0 && !matches!(a.draws, DrawsArg::Sequential) {
        return Err(CliError::arg(
            "--start",
            "--start is the first frame of --draws sequential: give both, or neither",
        ));
    }
    if a.occluder.is_some() && a.occluder_size.is_none() {
        return Err(CliError::arg(
            "--occluder",
            "writing the thresholded occluder needs --occluder-size ROWS,COLUMNS",
        ));
    }
    let video = umbra::nlos::video::read_video(&a.video).map_err(umbra::api::ApiError::from)?;
    let readings = Readings {
        frames: match a.frames {
            FramesArg::Difference => FrameKind::Difference,
            FramesArg::MeanSubtracted => FrameKind::MeanSubtracted,
        },
        sampling: match a.draws {
            DrawsArg::WithReplacement => Sampling::WithReplacement,
            DrawsArg::WithoutReplacement => Sampling::WithoutReplacement,
            DrawsArg::Sequential => Sampling::Sequential { start: a.start },
        },
        correlation: match a.correlation {
            CorrelationArg::Full => Correlation::Full,
            CorrelationArg::Same => Correlation::Same,
        },
        zeros: match a.zeros {
            ZerosArg::Absorbing => Zeros::Absorbing,
            ZerosArg::OffsetOne => Zeros::OffsetOne,
        },
    };
    let opts = umbra::api::blind::EstimateOptions {
        iterations: a.iterations,
        seed: a.seed,
        readings,
        occluder: a.occluder_size,
    };
    let bar = super::progress::Progress::new(Some(a.iterations as u64), "iterations");
    let e = umbra::api::blind::estimate_occluder(&video, opts, |k, total| bar.set(k as u64, Some(total as u64), ""))?;
    bar.finish();
    write_file("--out", &a.out, &npy_image(&e.estimate))?;
    if let (Some(p), Some(o)) = (&a.occluder, &e.occluder) {
        write_file("--occluder", p, &npy_image(o))?;
    }
    if let Some(p) = &a.png {
        let mut panels = vec![(format!("estimate A_{}", a.iterations), e.estimate.clone())];
        if let Some(o) = &e.occluder {
            panels.push(("window, thresholded at its mean".to_string(), o.clone()));
        }
        let title = format!("Algorithm 1: {} iterations over {} frames", a.iterations, e.available);
        write_file("--png", p, &montage_png(&title, &panels)?)?;
    }
    if a.json {
        return print_json(&e);
    }
    outln!(
        "estimate of {} x {} from {} iterations over {} colour-frames{}",
        e.shape[0],
        e.shape[1],
        a.iterations,
        e.available,
        match (e.window, e.open_cells, a.occluder_size) {
            (Some(w), Some(open), Some((r, c))) => format!(
                "; the {r} x {c} window at ({}, {}) has {open} open cells after thresholding",
                w[0], w[1]
            ),
            _ => String::new(),
        }
    );
    Ok(ExitCode::SUCCESS)
}

fn reconstruct(a: ReconstructArgs) -> Outcome {
    distinct(
        &[("video", &a.video), ("--occluder file", &a.occluder)],
        &[("--out", Some(&a.out)), ("--png", a.png.as_deref())],
    )?;
    let video = umbra::nlos::video::read_video(&a.video).map_err(umbra::api::ApiError::from)?;
    let occ = umbra::api::blind::read_occluder(&a.occluder)?;
    let bar = super::progress::Progress::new(Some(video.channels as u64), "channels");
    let r = umbra::api::blind::reconstruct(&video, &occ, a.scene_size, a.lambda, |c, total| {
        bar.set(c as u64, Some(total as u64), "")
    })?;
    bar.finish();
    write_file("--out", &a.out, &umbra::mask::npy::f64_npy(&r.shape, &r.values))?;
    if let Some(p) = &a.png {
        let (t, s, c) = (r.shape[0], r.shape[1], video.channels);
        let panels: Vec<(String, Image)> = (0..4)
            .map(|q| {
                let f = q * (t - 1) / 3;
                let data = (0..s * s).map(|p| r.values[(f * s * s + p) * c]).collect();
                (format!("frame {f}"), Image { rows: s, cols: s, data })
            })
            .collect();
        let title = format!(
            "reconstruction (eq. 4.3), lambda {}, scene {s} x {s}",
            umbra::display::num(a.lambda)
        );
        write_file("--png", p, &montage_png(&title, &panels)?)?;
    }
    if a.json {
        return print_json(&r);
    }
    outln!(
        "{} frames of {} x {}{} (lambda {}, largest relative residual {:.1e})",
        r.shape[0],
        r.shape[1],
        r.shape[2],
        if r.shape.len() == 4 { " x 3" } else { "" },
        umbra::display::num(r.lambda),
        r.residual
    );
    Ok(ExitCode::SUCCESS)
}
