//! `mi`, `mse`, `limit` and `pstar` as values (thesis 3.6-3.8, 3.13): what `umbra mi`, `umbra
//! limit` and `umbra pstar` print with `--json`, and what the Python package returns.

use super::{ApiError, Conditions};
use crate::info::limits;
use crate::info::mi::{mi_circulant, mi_circulant_2d, mse_circulant, mse_circulant_2d};
use crate::info::model::{Convention, Model, Normalisation, Prior};
use serde::Serialize;

/// A mask for the information engine: `rows x cols` transmissions in `[0, 1]`, row-major
/// (`rows = 1` for a sequence, which may take any prior; a 2D mask takes the IID prior).
#[derive(Debug, Clone, Copy)]
pub struct MaskRef<'a> {
    /// Cells, row-major.
    pub cells: &'a [f64],
    /// Rows (1 for a 1D mask).
    pub rows: usize,
    /// Columns.
    pub cols: usize,
}

impl<'a> MaskRef<'a> {
    /// A 1D mask.
    pub fn seq(cells: &'a [f64]) -> MaskRef<'a> {
        MaskRef {
            cells,
            rows: 1,
            cols: cells.len(),
        }
    }

    fn check(&self) -> Result<(), ApiError> {
        if self.rows.checked_mul(self.cols) != Some(self.cells.len()) {
            return Err(ApiError::wrong_type(
                "mask",
                format!("{} cells do not fill {} x {}", self.cells.len(), self.rows, self.cols),
            ));
        }
        if self.cells.len() > 1 << 26 {
            return Err(ApiError::value(
                "mask",
                format!("{} cells: at most 2^26", self.cells.len()),
            ));
        }
        Ok(())
    }
}

/// The MI of a periodic mask (thesis 3.6, 3.17): `sum_k log2(1 + d_k |a_hat_k|^2 / (n (W + pJ)))`
/// in the log-det convention, halved in Shannon's. Keys as `umbra mi --json`.
#[derive(Debug, Clone, Serialize)]
pub struct MiReport {
    /// Pixels in all.
    pub n: usize,
    /// `[rows, cols]`.
    pub shape: [usize; 2],
    /// Transmissivity, the mean cell.
    pub p: f64,
    /// The MI convention of `mi_bits`.
    pub convention: Convention,
    /// MI in bits.
    pub mi_bits: f64,
    /// `mi_bits / n`.
    pub mi_bits_per_pixel: f64,
    /// The model.
    pub model: Model,
}

/// The LMMSE error of a periodic mask at exposure `t`: `sum_k 1 / (1/d_k + t |a_hat_k|^2 / (n (W + pJ)))`
/// (thesis 3.1). Keys as `umbra mi --json`.
#[derive(Debug, Clone, Serialize)]
pub struct MseReport {
    /// Pixels in all.
    pub n: usize,
    /// `[rows, cols]`.
    pub shape: [usize; 2],
    /// Transmissivity.
    pub p: f64,
    /// Total over the pixels (trace of the posterior covariance).
    pub mse_total: f64,
    /// `mse_total / n`.
    pub mse_per_pixel: f64,
    /// Exposure time.
    pub t: f64,
    /// The model.
    pub model: Model,
}

fn not_finite(what: &str, v: f64, m: &Model) -> ApiError {
    ApiError::value(
        "theta",
        format!(
            "the {what} ({v}) is not finite at theta = {:e}, W = {:e}, J = {:e}: these leave double precision",
            m.theta, m.noise.w, m.noise.j
        ),
    )
}

/// MI of `mask` under `cond` (exact, FFT; accuracy in `docs/accuracy.md`).
pub fn mi(mask: MaskRef, cond: &Conditions) -> Result<MiReport, ApiError> {
    mask.check()?;
    let model = cond.model()?;
    let v = if mask.rows > 1 {
        mi_circulant_2d(mask.cells, mask.rows, mask.cols, &model)?
    } else {
        mi_circulant(mask.cells, &model)?
    };
    if !v.mi_bits.is_finite() {
        return Err(not_finite("MI", v.mi_bits, &model));
    }
    let f = cond.mi_factor();
    Ok(MiReport {
        n: v.n,
        shape: [mask.rows, mask.cols],
        p: v.p,
        convention: cond.convention,
        mi_bits: v.mi_bits * f,
        mi_bits_per_pixel: v.mi_bits_per_pixel * f,
        model,
    })
}

/// LMMSE error of `mask` under `cond` at exposure `t > 0`.
pub fn mse(mask: MaskRef, cond: &Conditions, t: f64) -> Result<MseReport, ApiError> {
    mask.check()?;
    let model = cond.model()?;
    let total = if mask.rows > 1 {
        mse_circulant_2d(mask.cells, mask.rows, mask.cols, &model, t)?
    } else {
        mse_circulant(mask.cells, &model, t)?
    };
    if !total.is_finite() {
        return Err(not_finite("MSE", total, &model));
    }
    let n = mask.cells.len();
    Ok(MseReport {
        n,
        shape: [mask.rows, mask.cols],
        p: mask.cells.iter().sum::<f64>() / n as f64,
        mse_total: total,
        mse_per_pixel: total / n as f64,
        t,
        model,
    })
}

/// The apertures with an `n -> infinity` closed form.
pub const LIMIT_APERTURES: [&str; 5] = ["flat", "onoff", "uniform", "pinhole", "lens"];

/// A closed-form limit (thesis 3.6-3.8, 3.13). Keys as `umbra limit --json`.
#[derive(Debug, Clone, Serialize)]
pub struct LimitReport {
    /// The aperture.
    pub aperture: String,
    /// `W`.
    pub w: f64,
    /// `J`.
    pub j: f64,
    /// `theta`.
    pub theta: f64,
    /// Normalisation.
    pub normalisation: Normalisation,
    /// MI convention.
    pub convention: Convention,
    /// Transmissivity (flat and on-off only).
    pub p: Option<f64>,
    /// `gamma_p = theta / (W + pJ)` where the formula uses it.
    pub gamma_p: Option<f64>,
    /// `c = p (1 - p) gamma_p` of the on-off formula.
    pub c: Option<f64>,
    /// The limit in bits (per pixel if `per_pixel`, else in total).
    pub mi_bits: f64,
    /// Whether `mi_bits` is per pixel.
    pub per_pixel: bool,
    /// Quadrature error estimate (the correlated on-off form).
    pub error_estimate: Option<f64>,
    /// The formula.
    pub form: String,
    /// Anything the reader should know about the value.
    pub note: Option<String>,
}

/// The closed-form limit of `aperture` (one of [`LIMIT_APERTURES`]) under `cond`; `p` for flat
/// and on-off (default `p*` for on-off, 1/2 for flat), `n` for the pinhole.
pub fn limit(aperture: &str, cond: &Conditions, p: Option<f64>, n: usize) -> Result<LimitReport, ApiError> {
    if !LIMIT_APERTURES.contains(&aperture) {
        return Err(ApiError::value(
            "aperture",
            format!("aperture {aperture:?}: one of {}", LIMIT_APERTURES.join(", ")),
        ));
    }
    let model = cond.model()?;
    let (w, j, theta) = (model.noise.w, model.noise.j, model.theta);
    let p_given = p.is_some();
    let p = match p {
        Some(p) if !(p > 0.0 && p < 1.0) => {
            return Err(ApiError::value(
                "p",
                format!("p = {p}: p must lie strictly between 0 and 1"),
            ))
        }
        Some(p) => p,
        None if aperture == "onoff" => limits::pstar(w, j).unwrap_or(0.5),
        None => 0.5,
    };
    if aperture == "pinhole" && n == 0 {
        return Err(ApiError::value("n", "n = 0: the pinhole's MI needs n >= 1 pixels"));
    }
    let gp = model.noise.gamma(theta, p);
    let c_onoff = limits::onoff_c(p, theta, &model.noise);
    let z = model.prior.z();
    let beta = match model.prior {
        Prior::ExpDecay { beta, .. } => Some(beta),
        Prior::Iid => None,
    };
    let total = model.normalisation == Normalisation::Total;
    // (value, form, quadrature error estimate).
    let (value, form, error) = match (aperture, beta, total) {
        ("flat", None, false) => (limits::flat_per_pixel(p, gp), "lim I/n = log2(1 + p(1-p) gamma_p)", None),
        ("flat" | "onoff", _, true) => (
            limits::parseval_total(p, theta, &model.noise, &model.prior),
            "lim I = log2(1 + p^2 gamma_p) + p(1-p) gamma_p m / ln 2, m the prior's AC mean (1 IID; (1-beta)/(Z ln(1/beta)) exponential decay)",
            None,
        ),
        ("flat", Some(b), false) => (
            limits::flat_correlated_per_pixel(p * (1.0 - p) * gp / z, b),
            "lim I/n = [Li2(-c beta) - Li2(-c)]/(ln(1/beta) ln 2)",
            None,
        ),
        ("onoff", None, false) => (limits::onoff_per_pixel_c(c_onoff), "lim I/n = e^(1/c) E1(1/c)/ln 2, c = p(1-p) gamma_p", None),
        ("onoff", Some(b), false) => {
            let r = limits::onoff_correlated_per_pixel(c_onoff / z, b)?;
            (r.value, "lim I/n = int_0^1 E log2(1 + c beta^u E) du (quadrature)", Some(r.error))
        }
        ("uniform", None, false) => (limits::uniform_per_pixel(model.noise.gamma(theta, 0.5)), "lim I/n = E log2(1 + gamma E / 12)", None),
        ("uniform", None, true) => (limits::uniform_total(model.noise.gamma(theta, 0.5)), "lim I = log2(1 + gamma/4) + gamma/(12 ln 2)", None),
        ("pinhole", None, true) => (limits::pinhole_total(n, theta, w, j), "I = n log2(1 + theta/(n(nW + J))) (exact)", None),
        ("lens", None, true) => (limits::lens_total_per_pixel(theta, w, j), "I/n = log2(1 + theta/(W + J))", None),
        _ => {
            return Err(ApiError::value(
                "aperture",
                format!(
                    "no closed form for {aperture} with this prior and normalisation (pinhole and lens: normalisation total, IID; correlated forms: per-pixel)"
                ),
            ))
        }
    };
    if !value.is_finite() {
        return Err(ApiError::new(format!(
            "the {aperture} limit is not a finite number at theta = {}, W = {}, J = {}, p = {p}: theta/(W + pJ) = {} leaves double precision",
            crate::display::num(theta),
            crate::display::num(w),
            crate::display::num(j),
            crate::display::num(gp)
        )));
    }
    // p and gamma_p are shown only for the apertures whose formulas use them.
    let uses_p = matches!(aperture, "flat" | "onoff");
    // gamma_p is infinite at p = 0 with W = 0 (the supremum the note explains): not shown.
    let gamma_shown = match aperture {
        "flat" | "onoff" => Some(gp),
        "uniform" => Some(model.noise.gamma(theta, 0.5)),
        _ => None,
    }
    .filter(|g| g.is_finite());
    let note = (aperture == "onoff" && w == 0.0 && !p_given).then(|| {
        "W = 0: p* = 0 is a supremum, approached as p -> 0; the value is the limit there (c = theta/J)".to_string()
    });
    let f = cond.mi_factor();
    Ok(LimitReport {
        aperture: aperture.to_string(),
        w,
        j,
        theta,
        normalisation: model.normalisation,
        convention: cond.convention,
        p: uses_p.then_some(p),
        gamma_p: gamma_shown,
        c: (aperture == "onoff").then_some(c_onoff),
        mi_bits: value * f,
        per_pixel: !total || aperture == "lens",
        error_estimate: error.map(|e| e * f),
        form: form.to_string(),
        note,
    })
}

/// One approximation of `p*` and where it applies.
#[derive(Debug, Clone, Serialize)]
pub struct PstarApproximation {
    /// The formula.
    pub form: &'static str,
    /// Its range.
    pub applies_when: &'static str,
    /// Whether `(W, J)` is in the range.
    pub applies: bool,
    /// Its value when it applies.
    pub value: Option<f64>,
    /// Its value when it does not (stated as outside its range).
    pub value_outside_range: Option<f64>,
}

/// The optimal transmissivity of random on-off masks (thesis 3.7.2). Keys as `umbra pstar --json`.
#[derive(Debug, Clone, Serialize)]
pub struct PstarReport {
    /// `W`.
    pub w: f64,
    /// `J`.
    pub j: f64,
    /// `p*`.
    pub p: f64,
    /// The two end approximations, `1/2 - J/(8W)` (`J <= W/10`) and `sqrt(W/J)` (`W <= J/10`).
    pub approximations: [PstarApproximation; 2],
}

/// `p*(W, J)` and its approximations.
pub fn pstar(w: f64, j: f64) -> Result<PstarReport, ApiError> {
    let p = limits::pstar(w, j)?;
    let (lo, hi) = limits::pstar_approximations(w, j);
    let approx = |form, applies_when, applies: bool, v: f64| PstarApproximation {
        form,
        applies_when,
        applies,
        value: (applies && v.is_finite()).then_some(v),
        value_outside_range: (!applies && v.is_finite()).then_some(v),
    };
    Ok(PstarReport {
        w,
        j,
        p,
        approximations: [
            approx("1/2 - J/(8W)", "J <= W/10", j <= w / 10.0, lo),
            approx("sqrt(W/J)", "W <= J/10", w <= j / 10.0, hi),
        ],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    // Hostile inputs found by review: an underflowing W + pJ once recursed without end, and
    // p* lost its value when W/J overflowed.
    #[test]
    fn extreme_noise_is_refused_or_exact() {
        let cond = Conditions {
            w: 0.0,
            j: 5e-324,
            ..Conditions::at(10.0)
        };
        // p J = 5e-324 / 3 rounds to 0; at p = 3/4 it rounds to 5e-324 and the (huge) MI is
        // computed exactly by ln1p_ratio's exponent split.
        assert!(mi(MaskRef::seq(&[1.0, 1.0, 0.0, 1.0]), &cond).unwrap().mi_bits > 4000.0);
        for cells in [vec![1.0, 0.0, 0.0], vec![1.0, 0.0, 0.0, 0.0, 0.0]] {
            let e = mi(MaskRef::seq(&cells), &cond).unwrap_err().to_string();
            assert!(e.contains("W + pJ"), "{e}");
            assert!(mse(MaskRef::seq(&cells), &cond, 1.0).is_err());
        }
        let e = mi(
            MaskRef {
                cells: &[1.0, 0.0, 0.0, 0.0],
                rows: 2,
                cols: 2,
            },
            &cond,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("W + pJ"), "{e}");
        // p* = 1/(1 + sqrt(1 + J/W)) at ratios where the old form overflowed.
        assert!((pstar(1e308, 1e-308).unwrap().p - 0.5).abs() < 1e-15);
        let tiny = pstar(1e-300, 1e300).unwrap().p;
        assert!((tiny / 1e-300 - 1.0).abs() < 1e-12, "{tiny}");
        assert!((pstar(1.0, 1.0).unwrap().p - (2f64.sqrt() - 1.0)).abs() < 1e-15);
        assert!(crate::families::arrays::construct_array("mura-2d", "2").is_err());
    }
}
