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

/// `int_a^b f` for finite `a < b`.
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
}
