//! `umbra mi`, `umbra limit`, `umbra pstar`.

use super::outln;
use super::{check_dir, print_json, Outcome};
use std::path::PathBuf;
use std::process::ExitCode;
use umbra::info::model::{Convention, DecayExponent, DecayNormaliser, Model, Normalisation, Prior, Word};

/// Scene and noise options shared by `mi`, `limit` and `design`: the library's
/// [`umbra::api::Conditions`], its choices parsed by their own enums' words.
#[derive(clap::Args, Clone)]
pub struct Conditions {
    /// Scene variance theta (> 0).
    #[arg(long, allow_hyphen_values = true)]
    theta: f64,
    /// Ambient noise power W (>= 0).
    #[arg(long = "w", default_value_t = 1.0, allow_hyphen_values = true)]
    w: f64,
    /// Scene intensity J driving shot noise (>= 0).
    #[arg(long = "j", default_value_t = 0.0, allow_hyphen_values = true)]
    j: f64,
    /// Scene normalisation: total (d_i = theta/n) or per-pixel (d_i = theta).
    #[arg(long, default_value_t = Normalisation::default_value(), value_parser = super::words::<Normalisation>())]
    normalisation: Normalisation,
    /// Exponential-decay prior with this beta in (0, 1); IID when absent.
    #[arg(long, allow_hyphen_values = true)]
    beta: Option<f64>,
    /// Exponent convention of the decay prior: two-k-over-n (also written 2k/n) or zero-to-one.
    #[arg(long, default_value_t = DecayExponent::default_value(), value_parser = super::words::<DecayExponent>())]
    exponent: DecayExponent,
    /// Normaliser Z of the decay prior: one or unit-mean.
    #[arg(long, default_value_t = DecayNormaliser::default_value(), value_parser = super::words::<DecayNormaliser>())]
    z: DecayNormaliser,
    /// MI convention: log-det (the thesis', log2 det(I + A Q A^T / sigma^2)) or shannon (half of it).
    #[arg(long, default_value_t = Convention::default_value(), value_parser = super::words::<Convention>())]
    pub convention: Convention,
}

impl Conditions {
    /// The same conditions as the library's value (checked by its `model`).
    pub fn to_api(&self) -> umbra::api::Conditions {
        umbra::api::Conditions {
            theta: self.theta,
            w: self.w,
            j: self.j,
            normalisation: self.normalisation,
            beta: self.beta,
            exponent: self.exponent,
            z: self.z,
            convention: self.convention,
        }
    }

    /// The factor from the log-det convention to the one asked for (1 or 1/2).
    pub fn mi_factor(&self) -> f64 {
        self.to_api().mi_factor()
    }

    /// The convention in words, for every output that reports MI.
    pub fn convention_words(&self) -> &'static str {
        self.to_api().convention_words()
    }

    /// The model these options describe.
    pub fn model(&self) -> Result<Model, umbra::api::ApiError> {
        self.to_api().model()
    }
}

#[derive(clap::Args)]
pub struct MiArgs {
    /// A 0/1 mask inline (e.g. 1110100).
    #[arg(long, conflicts_with_all = ["family", "file"])]
    seq: Option<String>,
    /// A family's sequence (with --n).
    #[arg(long, requires = "n")]
    family: Option<String>,
    /// Length for --family.
    #[arg(long)]
    n: Option<u64>,
    /// A standard aperture of length --n: pinhole, edge, open, or box:M (M open cells).
    #[arg(long, requires = "n", conflicts_with_all = ["family", "seq", "file"])]
    aperture: Option<String>,
    /// A text/CSV or .npy mask file, 1D or 2D (a 2D mask takes the IID prior).
    file: Option<PathBuf>,
    #[command(flatten)]
    cond: Conditions,
    /// Exposure time for the MSE (noise variance (W + pJ)/(n t)).
    #[arg(long, default_value_t = 1.0)]
    t: f64,
    /// Time the MI computation as the best of this many calls (reported as mi_seconds).
    #[arg(long, default_value_t = 1)]
    repeat: usize,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub fn mi(a: MiArgs) -> Outcome {
    const MAX: usize = 1 << 26;
    // (cells, rows, cols): rows = 1 for a sequence.
    let mut shape = None;
    let mask: Vec<f64> = if let Some(ap) = &a.aperture {
        umbra::api::mask::aperture_row(ap, a.n.unwrap_or(0) as usize, MAX)?
    } else if let Some(f) = &a.family {
        let seq = umbra::api::mask::family_row(f, a.n.unwrap_or(0), MAX as u64)?;
        seq.iter().map(|&x| x as f64).collect()
    } else {
        let m = super::mask::read_mask(a.seq.clone(), a.file.clone())?;
        if !m.is_1d() {
            shape = Some((m.rows, m.cols));
        }
        m.cells.iter().map(|&x| x as f64).collect()
    };
    let cond = a.cond.to_api();
    let (rows, cols) = shape.unwrap_or((1, mask.len()));
    let m = umbra::api::info::MaskRef {
        cells: &mask,
        rows,
        cols,
    };
    let mut mi_seconds = f64::INFINITY;
    let mut mi_result = umbra::api::info::mi(m, &cond);
    for _ in 0..a.repeat.clamp(1, 1000) {
        let t0 = std::time::Instant::now();
        mi_result = umbra::api::info::mi(m, &cond);
        mi_seconds = mi_seconds.min(t0.elapsed().as_secs_f64());
    }
    let (v, e) = (mi_result?, umbra::api::info::mse(m, &cond, a.t)?);
    let model = v.model;
    if a.json {
        return print_json(&serde_json::json!({
            "n": v.n,
            "shape": v.shape,
            "p": v.p,
            "convention": v.convention,
            "mi_bits": v.mi_bits,
            "mi_bits_per_pixel": v.mi_bits_per_pixel,
            "mse_total": e.mse_total,
            "mse_per_pixel": e.mse_per_pixel,
            "t": e.t,
            "model": model,
            "mi_seconds": mi_seconds,
        }));
    }
    outln!(
        "n = {} ({rows} x {cols}), p = {:.6}, {} normalisation, {} prior",
        v.n,
        v.p,
        model.normalisation,
        match model.prior {
            Prior::Iid => "IID".to_string(),
            Prior::ExpDecay { beta, .. } => format!("exponential-decay (beta = {beta})"),
        }
    );
    outln!(
        "MI              {} bits ({} per pixel), {}",
        umbra::display::ten(v.mi_bits),
        umbra::display::ten(v.mi_bits_per_pixel),
        a.cond.convention_words()
    );
    outln!(
        "LMMSE error     {} total, {} per pixel (t = {})",
        umbra::display::ten(e.mse_total),
        umbra::display::ten(e.mse_per_pixel),
        umbra::display::num(a.t)
    );
    Ok(ExitCode::SUCCESS)
}

#[derive(clap::Args)]
pub struct LimitArgs {
    /// Aperture: flat, onoff, uniform, pinhole or lens.
    #[arg(value_parser = ["flat", "onoff", "uniform", "pinhole", "lens"])]
    aperture: String,
    #[command(flatten)]
    cond: Conditions,
    /// Transmissivity p for flat and onoff (default: p* for onoff, 1/2 for flat).
    #[arg(long, allow_hyphen_values = true)]
    p: Option<f64>,
    /// n for the pinhole (its MI depends on n exactly).
    #[arg(long, default_value_t = 1000)]
    n: usize,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub fn limit(a: LimitArgs) -> Outcome {
    let r = umbra::api::info::limit(&a.aperture, &a.cond.to_api(), a.p, a.n)?;
    if a.json {
        return print_json(&r);
    }
    let params = match (r.p, r.gamma_p) {
        (Some(p), Some(g)) => format!(
            " (p = {}, gamma_p = {})",
            umbra::display::fixed(p, 6),
            umbra::display::num(g)
        ),
        (Some(p), None) => format!(" (p = {})", umbra::display::fixed(p, 6)),
        (None, Some(g)) => format!(" (gamma = {})", umbra::display::num(g)),
        _ => String::new(),
    };
    outln!(
        "{}{params}: {:.12e} bits{}, {}\n  {}{}",
        r.aperture,
        r.mi_bits,
        if r.per_pixel { " per pixel" } else { " in total" },
        a.cond.convention_words(),
        r.form,
        if a.cond.mi_factor() != 1.0 {
            " (the formula is in the log-det convention; halved here)"
        } else {
            ""
        }
    );
    if let Some(e) = r.error_estimate {
        outln!("  quadrature error estimate {:.1e} bits", e);
    }
    if let Some(n) = &r.note {
        outln!("  note: {n}");
    }
    Ok(ExitCode::SUCCESS)
}

#[derive(clap::Args)]
pub struct PstarArgs {
    /// Ambient noise W.
    #[arg(long = "w", allow_hyphen_values = true)]
    w: f64,
    /// Scene intensity J.
    #[arg(long = "j", allow_hyphen_values = true)]
    j: f64,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub fn pstar(a: PstarArgs) -> Outcome {
    let r = umbra::api::info::pstar(a.w, a.j)?;
    if a.json {
        return print_json(&r);
    }
    let show = |x: &umbra::api::info::PstarApproximation| {
        x.value
            .map_or(format!("not applicable unless {}", x.applies_when), |v| {
                umbra::display::fixed(v, 9)
            })
    };
    outln!(
        "p* = {}   (W >> J: 1/2 - J/(8W) = {}; J >> W: sqrt(W/J) = {})",
        umbra::display::fixed(r.p, 9),
        show(&r.approximations[0]),
        show(&r.approximations[1])
    );
    Ok(ExitCode::SUCCESS)
}

pub fn accuracy(dir: &std::path::Path) -> Outcome {
    check_dir(dir, &umbra::api::accuracy::ACCURACY_FILES)?;
    use umbra::accuracy::{functions::FUNCTION_TABLES, METHOD_TABLES};
    let total = (FUNCTION_TABLES + METHOD_TABLES) as u64;
    let bar = super::progress::Progress::new(Some(total), "accuracy tables");
    let files = umbra::api::accuracy::accuracy(&|k, what| bar.set(k as u64, None, what));
    bar.finish();
    super::write_files(dir, files?)
}

pub fn figures(dir: &std::path::Path) -> Outcome {
    check_dir(dir, &umbra::api::figures::FIGURE_FILES)?;
    let bar = super::progress::Progress::new(Some(4), "figure groups");
    let files = umbra::api::figures::figures(&|k, total, what| bar.set(k, Some(total), what));
    bar.finish();
    super::write_files(dir, files?)
}
