//! `umbra design`: rank the candidate apertures under given conditions.

use super::info::Conditions;
use super::outln;
use super::{check_writable, print_json, CliError, Outcome};
use std::path::PathBuf;
use std::process::ExitCode;
use umbra::design::rank::Options;

#[derive(clap::Args)]
pub struct Args {
    /// Resolution (pixels of scene and observation), 2..=65536; or give --sensor-width and --pixel-pitch.
    #[arg(
        long,
        required_unless_present_any = ["sensor_width", "mask"],
        conflicts_with_all = ["sensor_width", "mask"]
    )]
    n: Option<usize>,
    /// Sensor (observation) width, any length unit; with --pixel-pitch gives n = floor(width / pitch).
    #[arg(long, requires = "pixel_pitch", allow_hyphen_values = true, conflicts_with = "mask")]
    sensor_width: Option<f64>,
    /// Pixel pitch, in the unit of --sensor-width.
    #[arg(long, requires = "sensor_width", allow_hyphen_values = true)]
    pixel_pitch: Option<f64>,
    #[command(flatten)]
    cond: Conditions,
    /// Exposure time for the MSE (noise variance (W + pJ)/(n t)).
    #[arg(long, default_value_t = 1.0)]
    t: f64,
    /// Also rank the flat mask nearest this transmissivity (repeatable).
    #[arg(long = "p")]
    p: Vec<f64>,
    /// Seed of the random on-off masks.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Rank your own mask (any format `umbra mask check` reads) with the candidates at its
    /// shape: a 1D mask sets n, a 2D mask makes a 2D design (IID prior).
    #[arg(long)]
    mask: Option<PathBuf>,
    /// Write the recommended mask here (.npy, .png, .csv, otherwise text rows of 0/1).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write an SVG bar chart of MI per pixel here.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Outcome {
    for (flag, p) in [("--out", &a.out), ("--svg", &a.svg)] {
        if let Some(p) = p {
            check_writable(flag, p)?;
        }
    }
    let model = a.cond.model()?;
    let opt = Options {
        t: a.t,
        p_requests: a.p.clone(),
        seed: a.seed,
        ..Options::default()
    };
    let mut user = None;
    if let Some(path) = &a.mask {
        let m = super::mask::read_mask(None, Some(path.clone()))?;
        let (rows, cols) = if m.is_1d() {
            (1, m.cells.len())
        } else {
            (m.rows, m.cols)
        };
        user = Some(umbra::api::design::UserMask {
            name: path.display().to_string(),
            rows,
            cols,
            cells: m.cells.iter().map(|&x| x as f64).collect(),
        });
    }
    let n = match (a.n, a.sensor_width, a.pixel_pitch, &user) {
        (_, _, _, Some(_)) => None,
        (Some(n), _, _, _) => Some(n),
        (None, Some(w), Some(pp), _) => {
            let n = umbra::api::design::pixels_of_sensor(w, pp)?;
            eprintln!(
                "n = floor({w} / {pp}) = {n} pixels; a halfway occluder has cells of width pitch/2 = {} (the same unit)",
                pp / 2.0
            );
            Some(n)
        }
        (None, _, _, _) => {
            return Err(CliError::arg(
                "--n",
                "missing: give --n, --sensor-width with --pixel-pitch, or --mask",
            ))
        }
    };
    let r = umbra::api::design::design(&model, a.cond.convention, opt, n, user)?;
    let conditions = format!(
        "n = {}{}, theta = {}, W = {}, J = {}, {}, {} normalisation, t = {}",
        r.n,
        if r.shape[0] > 1 {
            format!(" ({} x {})", r.shape[0], r.shape[1])
        } else {
            String::new()
        },
        umbra::display::num(model.theta),
        umbra::display::num(model.noise.w),
        umbra::display::num(model.noise.j),
        match model.prior {
            umbra::info::model::Prior::Iid => "IID scene".to_string(),
            umbra::info::model::Prior::ExpDecay { beta, .. } => format!("decay prior beta = {beta}"),
        },
        model.normalisation,
        a.t
    );
    let best = &r.candidates[r.recommended];
    if let Some(path) = &a.out {
        let seq: Vec<u8> = best
            .mask
            .as_deref()
            .unwrap_or(&[])
            .iter()
            .map(|&x| (x > 0.5) as u8)
            .collect();
        // A 1D candidate may be longer than n (the edge camera's 2n - 1 cells): one row.
        let (rows, cols) = if r.shape[0] > 1 {
            (r.shape[0], r.shape[1])
        } else {
            (1, seq.len())
        };
        super::families::write_mask_any(path, &umbra::mask::Mask::new(rows, cols, seq)?)?;
        eprintln!("wrote the recommended mask ({}) to {}", best.name, path.display());
    }
    if let Some(path) = &a.svg {
        let x_label = format!("bits per pixel ({})", a.cond.convention_words());
        let svg = umbra::api::design::chart(&r, &conditions, &x_label)?;
        super::write_file("--svg", path, svg.as_bytes())?;
    }
    for note in &r.notes {
        eprintln!("note: {note}");
    }
    if a.json {
        return print_json(&r);
    }
    outln!("conditions: {conditions}; MI in the {}", a.cond.convention_words());
    outln!(
        "{:<48} {:>6} {:>12} {:>12} {:>12} {:>6}",
        "candidate",
        "p",
        "MI bits",
        "bits/pixel",
        "MSE total",
        "freqs"
    );
    for (i, c) in r.candidates.iter().enumerate() {
        outln!(
            "{:<48} {:>6.3} {:>12.4} {:>12.6} {:>12.5e} {:>6}{}",
            c.name,
            c.p,
            c.mi_bits,
            c.mi_bits_per_pixel,
            c.mse,
            c.frequencies_above_noise.map_or("-".into(), |f| f.to_string()),
            if i == r.recommended { "  <- recommended" } else { "" }
        );
    }
    outln!(
        "effective pixels (best menu scale): {}; recommended: {} ({})",
        r.effective_pixels,
        best.name,
        best.note
    );
    Ok(ExitCode::SUCCESS)
}
