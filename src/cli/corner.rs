//! `umbra corner`: the corner camera (thesis 4.1): simulate a floor video from a scene file,
//! reconstruct the 1D video of the hidden scene from a floor video, and the estimated angle of a
//! misplaced corner (4.2.1).

use super::{distinct, outln, print_json, write_file, CliError, Outcome};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Subcommand)]
pub enum CornerCommand {
    /// Simulate a floor video (.npy of shape (T, H, W)) from a corner scene file (TOML; see
    /// docs/nlos.md and examples/corner/floor.toml).
    Simulate(SimulateArgs),
    /// Reconstruct the hidden scene's 1D video (angle across, time down) from a floor video.
    Reconstruct(ReconstructArgs),
    /// The estimated angle of a corner placed at (dx, dy) from the true one (thesis 4.2.1).
    Error(ErrorArgs),
}

#[derive(clap::Args)]
pub struct SimulateArgs {
    /// The scene file.
    scene: PathBuf,
    /// Write the floor video here (.npy, float64, shape (T, H, W)).
    #[arg(long)]
    out: PathBuf,
    /// Also write the hidden scene (.npy, shape (T, bins)).
    #[arg(long)]
    truth: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

#[derive(clap::Args)]
pub struct ReconstructArgs {
    /// The floor video: .npy of shape (T, H, W) or (T, H, W, 3), or a folder of PNG frames.
    video: PathBuf,
    /// The corner in pixel coordinates: COLUMN,ROW (pixel centres at integers).
    #[arg(long, value_parser = parse_pair)]
    corner: (f64, f64),
    /// Radius of the floor region around the corner, pixels.
    #[arg(long)]
    radius: f64,
    /// Image direction of the ray that sees none of the hidden scene, degrees counterclockwise
    /// from the +column axis (rows grow downwards); the floor runs 90 degrees counterclockwise
    /// from it.
    #[arg(long, default_value_t = 0.0)]
    axis: f64,
    /// Angular bins of the reconstruction (and wedges, unless --wedges).
    #[arg(long, default_value_t = 90)]
    bins: usize,
    /// Wedges the floor is averaged over.
    #[arg(long)]
    wedges: Option<usize>,
    /// Pixel noise variance (the authors' corner-camera code uses 60 on 8-bit frames).
    #[arg(long, default_value_t = 60.0)]
    noise_variance: f64,
    /// Variance of the L2 prior on the angular gradient (the authors' code: 0.16).
    #[arg(long, default_value_t = 0.16)]
    prior_variance: f64,
    /// Write the reconstruction here (.npy, float64, shape (T, bins) or (T, bins, 3)).
    #[arg(long)]
    out: PathBuf,
    /// Write a space-time PNG (angle across, time down, labelled) here.
    #[arg(long)]
    png: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

#[derive(clap::Args)]
pub struct ErrorArgs {
    /// The source's angle theta (radians, in (0, pi/2)).
    #[arg(long)]
    theta: f64,
    /// Offset of the placed corner along the wall's plane (the thesis' dx), in floor radii when
    /// --r is 1.
    #[arg(long, allow_hyphen_values = true)]
    dx: f64,
    /// Offset perpendicular to the wall's plane (the thesis' dy).
    #[arg(long, allow_hyphen_values = true)]
    dy: f64,
    /// Floor radius r.
    #[arg(long, default_value_t = 1.0)]
    r: f64,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

fn parse_pair(s: &str) -> Result<(f64, f64), String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    match parts.as_slice() {
        [a, b] => match (a.parse::<f64>(), b.parse::<f64>()) {
            (Ok(x), Ok(y)) if x.is_finite() && y.is_finite() => Ok((x, y)),
            _ => Err(format!("{s:?}: give two finite numbers COLUMN,ROW, e.g. 12,200")),
        },
        _ => Err(format!(
            "{s:?}: give two numbers COLUMN,ROW separated by a comma, e.g. 12,200"
        )),
    }
}

pub fn run(c: CornerCommand) -> Outcome {
    match c {
        CornerCommand::Simulate(a) => simulate(a),
        CornerCommand::Reconstruct(a) => reconstruct(a),
        CornerCommand::Error(a) => error(a),
    }
}

/// Refuse two outputs naming the same file (the second would silently replace the first).
fn simulate(a: SimulateArgs) -> Outcome {
    distinct(
        &[("scene file", &a.scene)],
        &[("--out", Some(&a.out)), ("--truth", a.truth.as_deref())],
    )?;
    let s = umbra::api::nlos::CornerScene::load(&a.scene)?;
    let v = umbra::api::nlos::corner_simulate(&s)?;
    write_file("--out", &a.out, &umbra::mask::npy::f64_npy(&v.shape, &v.video))?;
    if let Some(t) = &a.truth {
        let flat: Vec<f64> = v.scene.iter().flatten().copied().collect();
        write_file(
            "--truth",
            t,
            &umbra::mask::npy::f64_npy(&[v.scene.len(), s.scene.bins], &flat),
        )?;
    }
    if a.json {
        return print_json(&v);
    }
    outln!(
        "{} frames of {} x {} ({} floor pixels in the quarter disc of radius {} around ({}, {}))",
        v.shape[0],
        v.shape[1],
        v.shape[2],
        v.floor_pixels,
        s.floor.radius,
        s.floor.corner.0,
        s.floor.corner.1
    );
    Ok(ExitCode::SUCCESS)
}

fn reconstruct(a: ReconstructArgs) -> Outcome {
    distinct(
        &[("video", &a.video)],
        &[("--out", Some(&a.out)), ("--png", a.png.as_deref())],
    )?;
    let video = umbra::nlos::video::read_video(&a.video).map_err(umbra::api::ApiError::from)?;
    let settings = umbra::nlos::corner::Settings {
        wedges: a.wedges.unwrap_or(a.bins),
        bins: a.bins,
        noise_variance: a.noise_variance,
        prior_variance: Some(a.prior_variance),
    };
    let bar = super::progress::Progress::new(Some((video.frames * video.channels) as u64), "frames");
    let r = umbra::api::nlos::corner_reconstruct(&video, a.corner, a.radius, a.axis, settings, |done, total| {
        bar.set(done as u64, Some(total as u64), "")
    })?;
    bar.finish();
    let shape: Vec<usize> = if video.channels == 1 {
        r.shape[..2].to_vec()
    } else {
        r.shape.to_vec()
    };
    write_file("--out", &a.out, &umbra::mask::npy::f64_npy(&shape, &r.values))?;
    if let Some(p) = &a.png {
        let c = video.channels;
        let rows: Vec<Vec<f64>> = (0..r.shape[0])
            .map(|t| {
                (0..r.shape[1])
                    .map(|j| (0..c).map(|k| r.values[(t * r.shape[1] + j) * c + k]).sum::<f64>() / c as f64)
                    .collect()
            })
            .collect();
        let title = format!(
            "hidden scene around the corner ({}, {}): {} frames, {} bins",
            a.corner.0, a.corner.1, r.shape[0], r.shape[1]
        );
        write_file("--png", p, &umbra::nlos::video::space_time_png(&rows, &title)?)?;
    }
    if a.json {
        return print_json(&r);
    }
    let empty = r.wedge_pixels.iter().filter(|&&n| n == 0).count();
    outln!(
        "{} frames x {} bins x {} channel(s); {} floor pixels in {} wedges ({} empty)",
        r.shape[0],
        r.shape[1],
        video.channels,
        r.wedge_pixels.iter().sum::<usize>(),
        r.wedge_pixels.len(),
        empty
    );
    Ok(ExitCode::SUCCESS)
}

fn error(a: ErrorArgs) -> Outcome {
    let r = umbra::api::nlos::corner_error(a.theta, a.dx, a.dy, a.r)?;
    if a.json {
        return print_json(&r);
    }
    match r.phi_hat {
        Some(p) => outln!(
            "phi_hat {:.10} rad (error {:+.3e}), {:?} side; I_max {:.10} (printed form {:.10})",
            p,
            p - a.theta,
            r.side,
            r.i_max,
            r.i_max_printed
        ),
        None => outln!(
            "no estimate: the floor segment never reaches the lit side ({:?})",
            r.side
        ),
    }
    Ok(ExitCode::SUCCESS)
}

impl From<umbra::nlos::video::VideoError> for CliError {
    fn from(e: umbra::nlos::video::VideoError) -> CliError {
        CliError::Api(e.into())
    }
}
