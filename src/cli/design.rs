//! `umbra design`: rank the candidate apertures under given conditions.

use super::info::Conditions;
use super::outln;
use super::{fail, print_json};
use std::path::PathBuf;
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

pub fn run(a: Args) -> i32 {
    for (flag, p) in [("--out", &a.out), ("--svg", &a.svg)] {
        if let Some(p) = p {
            if let Err(e) = umbra::io::check_writable(p) {
                return fail(format!("{flag} {}: cannot be written: {e}", p.display()));
            }
        }
    }
    let model = match a.cond.model() {
        Ok(m) => m,
        Err(e) => return fail(e),
    };
    let opt = Options {
        t: a.t,
        p_requests: a.p.clone(),
        seed: a.seed,
        ..Options::default()
    };
    let mut user = None;
    if let Some(path) = &a.mask {
        let m = match super::mask::read_mask(None, Some(path.clone())) {
            Ok(m) => m,
            Err(e) => return fail(e),
        };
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
        (None, Some(w), Some(pp), _) if w.is_finite() && pp.is_finite() && w > 0.0 && pp > 0.0 => {
            // The pixel count: a ratio within 1e-9 (relative) of an integer is that integer, so
            // 0.3 / 0.1 = 2.9999999999999996 is 3 pixels.
            let x = w / pp;
            let n = if (x - x.round()).abs() <= 1e-9 * x.max(1.0) {
                x.round()
            } else {
                x.floor()
            };
            if n > 65536.0 {
                return fail(format!(
                    "--sensor-width {} / --pixel-pitch {} = {} pixels: at most 65536",
                    umbra::display::num(w),
                    umbra::display::num(pp),
                    umbra::display::num(n)
                ));
            }
            eprintln!(
                "n = floor({w} / {pp}) = {n} pixels; a halfway occluder has cells of width pitch/2 = {} (the same unit)",
                pp / 2.0
            );
            Some(n as usize)
        }
        (None, w, pp, _) => {
            return fail(format!(
                "--sensor-width {} and --pixel-pitch {}: both must be positive and finite",
                w.map_or("(missing)".to_string(), |v| v.to_string()),
                pp.map_or("(missing)".to_string(), |v| v.to_string())
            ))
        }
    };
    let r = match umbra::api::design::design(&model, a.cond.convention(), opt, n, user) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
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
        let written = umbra::mask::Mask::new(rows, cols, seq)
            .map_err(|e| e.to_string())
            .and_then(|m| super::families::write_mask_any(path, &m));
        if let Err(e) = written {
            return fail(e);
        }
        eprintln!("wrote the recommended mask ({}) to {}", best.name, path.display());
    }
    if let Some(path) = &a.svg {
        // The lens is a reference, not a candidate: it is stated in the title rather than drawn,
        // so that its bar does not flatten the occluders' differences.
        let lens = r.candidates.iter().find(|c| c.kind == umbra::design::rank::Kind::Lens);
        let shown: Vec<(usize, &umbra::design::rank::Candidate)> = r
            .candidates
            .iter()
            .enumerate()
            .filter(|(_, c)| c.kind != umbra::design::rank::Kind::Lens)
            .collect();
        let bars: Vec<(String, f64)> = shown
            .iter()
            .map(|(i, c)| {
                let mark = if *i == r.recommended { "  (recommended)" } else { "" };
                (format!("{}{mark}", c.name), c.mi_bits_per_pixel.max(0.0))
            })
            .collect();
        let highlight = shown.iter().position(|(i, _)| *i == r.recommended);
        let title = format!(
            "MI per pixel; {conditions}{}",
            lens.map_or(String::new(), |l| format!(
                "; lens {:.3} bits/pixel",
                l.mi_bits_per_pixel
            ))
        );
        let x_label = format!("bits per pixel ({})", a.cond.convention_words());
        let svg = match umbra::plot::bar_chart(&title, &x_label, &bars, highlight) {
            Ok(s) => s,
            Err(e) => return fail(e),
        };
        if let Err(e) = umbra::io::atomic_write(path, svg.as_bytes()) {
            return fail(format!("cannot write {}: {e}", path.display()));
        }
        eprintln!("wrote {}", path.display());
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
    0
}
