//! What accuracy costs in time: for each approximating method, the achieved error
//! against the run time, measured (issue 4, item 7). `umbra accuracy` renders it.
//!
//! Errors are measured against an independent reference: the dense path for FFT MI,
//! the finite-n formula (3.23) for Monte Carlo, the dilogarithm closed form for
//! quadrature, the closed-form limit for finite-n MI, and exact integer determinants
//! for floating-point log-determinants.

pub mod functions;
pub mod reference;

use crate::exact::det::{CirculantDet, Multimodular};
use crate::exact::hadamard::ln_big;
use crate::families::Family;
use crate::info::dense::mi_dense;
use crate::info::expectation::onoff_expected_per_pixel;
use crate::info::limits::{flat_correlated_per_pixel, flat_total};
use crate::info::mi::{mi_circulant, power_spectrum};
use crate::info::model::{Model, Noise, Normalisation, Prior};
use crate::info::montecarlo::{mi_per_pixel, RandomMask};
use crate::info::quad::integrate;
use crate::info::InfoError;
use num_traits::Signed;
use serde::Serialize;
use std::time::Instant;

/// One measured point.
#[derive(Debug, Clone, Serialize)]
pub struct Point {
    /// The knob (n, samples, tolerance, ...), as text.
    pub setting: String,
    /// Achieved error (relative unless the table says otherwise).
    pub error: f64,
    /// Wall seconds per call of the method at this setting (the mean over `repetitions`).
    pub seconds: f64,
    /// Calls timed (enough to fill [`MIN_TIMED_SECONDS`]).
    pub repetitions: usize,
    /// Extra information (reference time, error estimate, evaluations).
    pub note: String,
}

/// One method's table.
#[derive(Debug, Clone, Serialize)]
pub struct Table {
    /// Method name.
    pub method: String,
    /// What the error is measured against.
    pub reference: String,
    /// Points.
    pub points: Vec<Point>,
}

/// One method of the registry: its name and the function measuring its table.
pub struct Method {
    /// Short name (`--only`-style key).
    pub name: &'static str,
    /// Measures the table.
    pub measure: fn() -> Result<Table, InfoError>,
}

/// Every method measured, in report order.
pub const METHODS: &[Method] = &[
    Method {
        name: "fft-mi",
        measure: fft_mi,
    },
    Method {
        name: "monte-carlo",
        measure: monte_carlo,
    },
    Method {
        name: "quadrature",
        measure: quadrature,
    },
    Method {
        name: "finite-n-limit",
        measure: finite_n_limit,
    },
    Method {
        name: "expectation-limit",
        measure: expectation_limit,
    },
    Method {
        name: "fft-logdet",
        measure: fft_logdet,
    },
    Method {
        name: "szego-parter",
        measure: szego_parter,
    },
    Method {
        name: "conjugate-gradients",
        measure: conjugate_gradients,
    },
];

/// Number of tables [`measure`] produces (for progress reporting).
pub const METHOD_TABLES: usize = METHODS.len();

/// A timing covers at least this many wall seconds: a fast call is repeated until it does.
pub const MIN_TIMED_SECONDS: f64 = 0.05;

/// The most calls one timing makes.
pub const MAX_TIMED_CALLS: usize = 100_000;

/// A call's value and its time: the call is repeated until [`MIN_TIMED_SECONDS`] have passed
/// (at most [`MAX_TIMED_CALLS`] times), and the seconds are the mean per call. The value is
/// the first call's (every call computes the same thing).
fn timed<T>(mut f: impl FnMut() -> T) -> ((T, usize), f64) {
    let t = Instant::now();
    let v = f();
    let mut calls = 1;
    while t.elapsed().as_secs_f64() < MIN_TIMED_SECONDS && calls < MAX_TIMED_CALLS {
        std::hint::black_box(f());
        calls += 1;
    }
    ((v, calls), t.elapsed().as_secs_f64() / calls as f64)
}

fn iid() -> Result<Model, InfoError> {
    Model::new(10.0, Noise::new(1.0, 1.0)?, Prior::Iid, Normalisation::PerPixel)
}

fn paley(n: u64) -> Result<Vec<f64>, InfoError> {
    Family::PaleyZero
        .construct(n)
        .map(|c| c.seq.iter().map(|&x| x as f64).collect())
        .map_err(|e| InfoError::Size(e.to_string()))
}

/// Measure every table.
pub fn measure() -> Result<Vec<Table>, InfoError> {
    measure_with(&mut |_, _| {})
}

/// [`measure`], calling `progress(done, method)` after each of the [`METHOD_TABLES`] tables.
pub fn measure_with(progress: &mut dyn FnMut(usize, &str)) -> Result<Vec<Table>, InfoError> {
    let mut tables = Vec::with_capacity(METHODS.len());
    for m in METHODS {
        tables.push((m.measure)()?);
        progress(tables.len(), m.name);
    }
    Ok(tables)
}

/// FFT MI against the dense log-determinant.
fn fft_mi() -> Result<Table, InfoError> {
    let iid = iid()?;
    let mut pts = Vec::new();
    for n in [67u64, 131, 251, 503, 1019] {
        let a = paley(n)?;
        let ((f, calls), tf) = timed(|| mi_circulant(&a, &iid));
        let ((d, _), td) = timed(|| mi_dense(&a, &iid));
        let (f, d) = (f?.mi_bits, d?);
        pts.push(Point {
            setting: format!("n = {n}"),
            error: (f - d).abs() / d,
            seconds: tf,
            repetitions: calls,
            note: format!("dense {td:.3e} s"),
        })
    }
    Ok(Table {
        method: "FFT MI (mi_circulant)".into(),
        reference: "dense Cholesky log det (mi_dense)".into(),
        points: pts,
    })
}

/// Monte Carlo against the finite-n expectation.
fn monte_carlo() -> Result<Table, InfoError> {
    let iid = iid()?;

    let mut pts = Vec::new();
    let n = 1024;
    let exact = onoff_expected_per_pixel(n, 0.5, &iid)?;
    for samples in [8usize, 32, 128, 512, 2048] {
        let ((e, calls), t) = timed(|| mi_per_pixel(RandomMask::OnOff { p: 0.5 }, n, &iid, samples, 1));
        let e = e?;
        pts.push(Point {
            setting: format!("{samples} masks"),
            error: (e.mean - exact).abs() / exact,
            seconds: t,
            repetitions: calls,
            note: format!("95% half-width {:.2e} (relative)", e.half_width / exact),
        })
    }
    Ok(Table {
        method: "Monte Carlo, random on-off p = 1/2, n = 1024".into(),
        reference: "finite-n expectation (3.23)".into(),
        points: pts,
    })
}

/// The quadrature wrapper against a closed form.
fn quadrature() -> Result<Table, InfoError> {
    let mut pts = Vec::new();
    let (c, beta) = (2.5, 0.1);
    let closed = flat_correlated_per_pixel(c, beta);
    for tol in [1e-3, 1e-6, 1e-9, 1e-12, 1e-14] {
        let ((r, calls), t) =
            timed(|| integrate(|u| (c * beta.powf(u)).ln_1p() / std::f64::consts::LN_2, 0.0, 1.0, tol));
        let r = r?;
        pts.push(Point {
            setting: format!("tolerance {tol:.0e}"),
            error: (r.value - closed).abs() / closed,
            seconds: t,
            repetitions: calls,
            note: format!(
                "two-rule error estimate {:.1e}, {} evaluations",
                r.error / closed,
                r.evaluations
            ),
        })
    }
    Ok(Table {
        method: "quadrature wrapper, int_0^1 log2(1 + c beta^u) du".into(),
        reference: "dilogarithm closed form".into(),
        points: pts,
    })
}

/// Finite-n MI against its limit.
fn finite_n_limit() -> Result<Table, InfoError> {
    let mut pts = Vec::new();
    let total = Model::new(10.0, Noise::new(1.0, 0.0)?, Prior::Iid, Normalisation::Total)?;
    for n in [103u64, 1019, 10007, 100003, 1000003] {
        let a = paley(n)?;
        let ((v, calls), t) = timed(|| mi_circulant(&a, &total));
        let lim = flat_total(0.5, 10.0);
        pts.push(Point {
            setting: format!("n = {n}"),
            error: (v?.mi_bits - lim).abs() / lim,
            seconds: t,
            repetitions: calls,
            note: "flat (Paley) mask, total normalisation".into(),
        })
    }
    Ok(Table {
        method: "finite-n MI against its limit (Prop 3.7.1)".into(),
        reference: "log2(1 + gamma/4) + gamma/(4 ln 2)".into(),
        points: pts,
    })
}

/// The finite-n expectation against its limit.
fn expectation_limit() -> Result<Table, InfoError> {
    let iid = iid()?;

    // Random on-off masks: the finite-n expectation (3.23) and Monte Carlo approaching the limit.
    let mut pts = Vec::new();
    let lim = crate::info::limits::onoff_per_pixel(0.5, iid.noise.gamma(iid.theta, 0.5));
    for n in [251usize, 1000, 4001, 16001, 64001] {
        let ((f, calls), t) = timed(|| onoff_expected_per_pixel(n, 0.5, &iid));
        let mc = mi_per_pixel(RandomMask::OnOff { p: 0.5 }, n, &iid, 64, 1)?;
        pts.push(Point {
            setting: format!("n = {n}"),
            error: (f? - lim).abs() / lim,
            seconds: t,
            repetitions: calls,
            note: format!(
                "Monte Carlo (64 masks) off the limit by {:.2e} +- {:.1e}",
                (mc.mean - lim).abs() / lim,
                mc.half_width / lim
            ),
        })
    }
    Ok(Table {
        method: "finite-n expectation (3.23), random on-off p = 1/2, IID".into(),
        reference: "the limit e^(1/c) E1(1/c) / ln 2 (Prop 3.7.2, corrected)".into(),
        points: pts,
    })
}

/// The f64 log-determinant against the exact integer one.
fn fft_logdet() -> Result<Table, InfoError> {
    let mut pts = Vec::new();
    for n in [103u64, 499, 2003, 10007] {
        let a = paley(n)?;
        let row: Vec<i64> = a.iter().map(|&x| x as i64).collect();
        let ((f, calls), tf) = timed(|| power_spectrum(&a).iter().map(|s| 0.5 * s.ln()).sum::<f64>());
        let ((d, _), td) = timed(|| Multimodular.det(&row));
        let exact = ln_big(&d.map_err(|e| InfoError::Accuracy(e.to_string()))?.abs());
        pts.push(Point {
            setting: format!("n = {n}"),
            error: (f - exact).abs() / exact,
            seconds: tf,
            repetitions: calls,
            note: format!("exact multimodular {td:.3e} s"),
        })
    }
    Ok(Table {
        method: "f64 ln|det| from the FFT".into(),
        reference: "exact integer determinant (multimodular)".into(),
        points: pts,
    })
}

/// The Szego / Parter mean against its closed form.
fn szego_parter() -> Result<Table, InfoError> {
    // Szego / Parter (issue 5): the finite-n singular-value mean of T_n(1 - 0.7 e^{if})
    // against its closed-form limit; the error is the finite-n effect, O(1/n).
    use crate::info::toeplitz::{parter_limit, singular_values, szego_mean, toeplitz_from_symbol};
    let co = [(0i64, 1.0), (1, -0.7)];
    let f = |s: f64| (10.0 * s * s).ln_1p();
    let (a, b): (f64, f64) = (1.0 + 10.0 * 1.49, 2.0 * 10.0 * 0.7);
    let closed = ((a + (a * a - b * b).sqrt()) / 2.0).ln();
    let mut pts = Vec::new();
    for n in [64usize, 256, 1024] {
        let t = toeplitz_from_symbol(&co, n)?;
        let ((v, calls), secs) = timed(|| szego_mean(&singular_values(&t), f));
        pts.push(Point {
            setting: format!("n = {n}"),
            error: (v - closed).abs() / closed,
            seconds: secs,
            repetitions: calls,
            note: "nalgebra SVD".into(),
        })
    }
    let ((q, calls), secs) = timed(|| parter_limit(&co, f, 1e-12));
    let q = q?;
    pts.push(Point {
        setting: "quadrature of the limit".into(),
        error: (q.value - closed).abs() / closed,
        seconds: secs,
        repetitions: calls,
        note: format!("two-rule error estimate {:.1e}, {} evaluations", q.error, q.evaluations),
    });
    Ok(Table {
        method: "Szego / Parter mean over singular values (fixed symbol 1 - 0.7 e^(if), F = ln(1 + 10 s^2))".into(),
        reference: "closed form ln((A + sqrt(A^2 - B^2)) / 2)".into(),
        points: pts,
    })
}

/// Conjugate gradients against the dense solve.
fn conjugate_gradients() -> Result<Table, InfoError> {
    // Conjugate gradients (the simulator's route beyond 3000 observations) against the dense
    // Cholesky solve, on a non-repeating Toeplitz operator with a correlated prior.
    use crate::sim::operator::{Operator, Toeplitz};
    use crate::sim::prior::ScenePrior;
    use crate::sim::reconstruct::Reconstructor;
    let n = 1500;
    let prior = ScenePrior::new(crate::sim::scene::PriorKind::ExpDecay, Some(0.1), 100.0, 0.0)
        .map_err(|e| InfoError::Size(e.to_string()))?;
    // A seeded random 0/1 mask (a periodic pattern would make A A^T low-rank and CG trivial).
    let mut rng = {
        use rand::SeedableRng;
        rand_chacha::ChaCha8Rng::seed_from_u64(17)
    };
    let c: Vec<f64> = (0..2 * n - 1)
        .map(|_| (rand::RngExt::random::<f64>(&mut rng) < 0.5) as u8 as f64)
        .collect();
    let op = Operator::Toeplitz(Toeplitz {
        rows: n,
        cols: n,
        c,
        scale: 1.0 / n as f64,
    });
    let sigma2 = 1.0 / n as f64;
    let y = op.apply(&prior.sample(n, 1, false, 3, 1));
    let ((solved, _), td) = timed(|| {
        let r = Reconstructor::new(&op, &prior, sigma2, None).map_err(|e| InfoError::Size(e.to_string()))?;
        let x = r.solve(&y, 0.0).x_hat;
        let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        Ok::<_, InfoError>((x, norm))
    });
    let (direct, dref) = solved?;
    let dref = dref.max(1e-300);
    let mut pts = Vec::new();
    for tol in [1e-2, 1e-4, 1e-7, 1e-10] {
        let cg = Reconstructor::Cg {
            op: &op,
            prior: prior.clone(),
            sigma2,
            tol,
            side: None,
        };
        let ((x, calls), secs) = timed(|| cg.solve(&y, 0.0).x_hat);
        let err = x.iter().zip(&direct).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt() / dref;
        pts.push(Point {
            setting: format!("relative residual {tol:.0e}"),
            error: err,
            seconds: secs,
            repetitions: calls,
            note: format!("dense Cholesky {td:.3e} s"),
        })
    }
    Ok(Table {
        method: "LMMSE by conjugate gradients (n = 1500 Toeplitz, exp-decay prior)".into(),
        reference: "dense Cholesky solve (relative 2-norm error of the estimate)".into(),
        points: pts,
    })
}

/// Markdown report: the function accuracy tables, then the cost of accuracy per method.
pub fn markdown(functions: &[functions::FunctionTable], tables: &[Table]) -> String {
    let mut s = String::from("# Accuracy, and what it costs in time\n\nGenerated by `cargo run --release -- accuracy`; every number is measured on the machine that ran it. Errors are relative.\n");
    s.push_str("\n## Every approximating function against a 320-bit reference\n\nThe reference is independent of the code under test (`src/accuracy/reference.rs`: astro-float at 320 bits, with its own series for E1 and Li2 and its own Gauss-Legendre quadrature). Each grid includes the hard ends of the function's domain and every branch switch of the implementation; the grids over two parameters then refine themselves around their worst points (the 8 neighbours of the 4 worst, at a step halving each round), so that the reported maximum is the maximum the refinement converges to, not a seed grid's. `documented` is the bound the function's doc comment states; the last column says whether the measurement respects it.\n\n| function | grid | points | max error | at | median | ns per call | documented | within |\n|---|---|---|---|---|---|---|---|---|\n");
    for f in functions {
        s.push_str(&format!(
            "| `{}` | {} | {} | {:.2e} | {} | {:.2e} | {:.0} | {:.0e} | {} |\n",
            f.function,
            f.grid,
            f.points,
            f.max_error,
            f.max_at,
            f.median_error,
            f.ns_per_call,
            f.documented,
            if f.within_documented() { "yes" } else { "NO" }
        ));
    }
    s.push_str("\n## What accuracy costs in time, per method\n");
    for t in tables {
        s.push_str(&format!(
            "\n### {}\n\nReference: {}.\n\n| setting | error | seconds per call | calls timed | note |\n|---|---|---|---|---|\n",
            t.method, t.reference
        ));
        for p in &t.points {
            s.push_str(&format!(
                "| {} | {:.2e} | {:.3e} | {} | {} |\n",
                p.setting, p.error, p.seconds, p.repetitions, p.note
            ));
        }
    }
    s.push_str("\nThe plot `docs/accuracy.svg` shows error against time for every method.\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fast_call_is_repeated_until_the_timing_means_something() {
        let mut k = 0usize;
        let ((v, calls), secs) = timed(|| {
            k += 1;
            7
        });
        assert_eq!(v, 7);
        assert_eq!(k, calls);
        // Either the calls fill the minimum time or the cap stopped them.
        assert!(secs * calls as f64 >= MIN_TIMED_SECONDS || calls == MAX_TIMED_CALLS);
        assert!(calls > 1);
    }

    #[test]
    fn the_registry_names_each_method_once() {
        let mut names: Vec<&str> = METHODS.iter().map(|m| m.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), METHODS.len());
        assert_eq!(METHOD_TABLES, 8);
    }
}
