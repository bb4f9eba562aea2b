//! A wrapper around the `quadrature` crate that is honest about its error.
//!
//! The crate integrates finite intervals only, caps its evaluations, silently
//! turns a NaN integrand into 0, and its double-exponential error estimate is far
//! too optimistic. Here: infinite ranges are mapped (`x = a + t/(1-t)`), a NaN or
//! infinite integrand value is an error, and the reported error is the difference
//! between two independent rules (double-exponential and Clenshaw-Curtis).

use super::InfoError;
use std::cell::Cell;

/// An integral with an honest error estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Integral {
    /// The double-exponential value.
    pub value: f64,
    /// `|DE - Clenshaw-Curtis|` (plus both rules' own estimates).
    pub error: f64,
    /// Function evaluations used by both rules.
    pub evaluations: u32,
}

fn both(f: &dyn Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> Result<Integral, InfoError> {
    let first = both_absolute(f, a, b, tol)?;
    // The crate's tolerance is absolute: for an integral below 1 in magnitude, integrate again
    // scaled to unit size, so that `tol` is relative to the integral (a 1e-14 MI keeps its
    // digits).
    let m = first.value.abs();
    if !(1e-300..1.0).contains(&m) {
        return Ok(first);
    }
    let g = |x: f64| f(x) / m;
    let second = both_absolute(&g, a, b, tol)?;
    Ok(Integral {
        value: second.value * m,
        error: second.error * m,
        evaluations: first.evaluations + second.evaluations,
    })
}

fn both_absolute(f: &dyn Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> Result<Integral, InfoError> {
    let bad = Cell::new(None::<f64>);
    let g = |x: f64| {
        let y = f(x);
        if !y.is_finite() {
            bad.set(Some(x));
            0.0
        } else {
            y
        }
    };
    let de = quadrature::double_exponential::integrate(g, a, b, tol);
    let cc = quadrature::clenshaw_curtis::integrate(g, a, b, tol);
    if let Some(x) = bad.get() {
        return Err(InfoError::Accuracy(format!("the integrand is not finite at x = {x}")));
    }
    Ok(Integral {
        value: de.integral,
        error: (de.integral - cc.integral).abs() + de.error_estimate.abs() + cc.error_estimate.abs(),
        evaluations: de.num_function_evaluations + cc.num_function_evaluations,
    })
}

/// `int_a^b f` for finite `a < b`, to a tolerance `tol` relative to the integral's magnitude
/// (absolute for integrals of magnitude at least 1).
pub fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> Result<Integral, InfoError> {
    if !(a.is_finite() && b.is_finite()) {
        return Err(InfoError::Domain {
            name: "integration bound",
            value: if a.is_finite() { b } else { a },
            accepted: "finite (use integrate_to_infinity)",
        });
    }
    both(&f, a, b, tol)
}

/// `int_a^inf f`, mapped to `[0, 1)` by `x = a + t/(1-t)`.
pub fn integrate_to_infinity(f: impl Fn(f64) -> f64, a: f64, tol: f64) -> Result<Integral, InfoError> {
    let g = |t: f64| {
        if t >= 1.0 {
            return 0.0;
        }
        let s = 1.0 - t;
        let y = f(a + t / s) / (s * s);
        if y.is_nan() && f(a + t / s) == 0.0 {
            0.0
        } else {
            y
        }
    };
    both(&g, 0.0, 1.0, tol)
}

/// Nodes and weights of the 24-point Gauss-Legendre rule on `[-1, 1]`, by Newton's method on
/// the Legendre recurrence (computed once; accurate to a few ulps).
pub fn gauss_legendre_24() -> (&'static [f64; 24], &'static [f64; 24]) {
    static RULE: std::sync::OnceLock<([f64; 24], [f64; 24])> = std::sync::OnceLock::new();
    let r = RULE.get_or_init(|| {
        const M: usize = 24;
        let (mut x, mut w) = ([0.0; M], [0.0; M]);
        for i in 0..M {
            let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (M as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, z);
                for k in 2..=M {
                    let kf = k as f64;
                    let p2 = ((2.0 * kf - 1.0) * z * p1 - (kf - 1.0) * p0) / kf;
                    p0 = p1;
                    p1 = p2;
                }
                dp = M as f64 * (z * p1 - p0) / (z * z - 1.0);
                let dz = p1 / dp;
                z -= dz;
                if dz.abs() <= 1e-17 {
                    break;
                }
            }
            x[i] = z;
            w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
        }
        (x, w)
    });
    (&r.0, &r.1)
}

/// `int_a^b f` by composite 24-point Gauss-Legendre over `pieces` equal pieces. Exact for
/// polynomials of degree 47 on each piece; for a function analytic in an ellipse around each
/// piece the error falls like `rho^-48` (rho the ellipse's parameter), so it is the method for
/// smooth integrands whose nearest singularity is known.
pub fn gauss_legendre(f: impl Fn(f64) -> f64, a: f64, b: f64, pieces: usize) -> f64 {
    let (x, w) = gauss_legendre_24();
    let h = (b - a) / pieces as f64;
    let mut total = 0.0;
    for k in 0..pieces {
        let mid = a + h * (k as f64 + 0.5);
        let s: f64 = x.iter().zip(w).map(|(xi, wi)| wi * f(mid + 0.5 * h * xi)).sum();
        total += 0.5 * h * s;
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_integrals_and_nan_detection() {
        let r = integrate_to_infinity(|x| (-x).exp(), 0.0, 1e-12).unwrap();
        assert!((r.value - 1.0).abs() < 1e-10 && r.error < 1e-8, "{r:?}");
        let r = integrate(|x| x.sin(), 0.0, std::f64::consts::PI, 1e-12).unwrap();
        assert!((r.value - 2.0).abs() < 1e-12);
        assert!(integrate(|x| (x - 0.5).ln(), 0.0, 1.0, 1e-10).is_err());
    }

    #[test]
    fn gauss_legendre_is_exact_for_degree_47_and_converges_for_analytic_functions() {
        let v = gauss_legendre(|x| x.powi(47) * 48.0, 0.0, 1.0, 1);
        assert!((v - 1.0).abs() < 1e-14, "{v}");
        let e = gauss_legendre(f64::exp, 0.0, 3.0, 2);
        assert!((e - (3f64.exp() - 1.0)).abs() < 1e-14 * e, "{e}");
        let (x, w) = gauss_legendre_24();
        assert!((w.iter().sum::<f64>() - 2.0).abs() < 1e-14 && x.iter().all(|v| v.abs() < 1.0));
    }
}
