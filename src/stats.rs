//! Small statistics helpers shared by the checkers.

use statrs::distribution::{ContinuousCDF, StudentsT};

/// Ordinary least squares `y = a + b x`: returns `(b, a, 95% interval of b)` (Student t).
/// With fewer than three points the interval is infinite.
pub fn linear_fit(points: &[(f64, f64)]) -> (f64, f64, (f64, f64)) {
    let m = points.len() as f64;
    let (mx, my) = (
        points.iter().map(|p| p.0).sum::<f64>() / m,
        points.iter().map(|p| p.1).sum::<f64>() / m,
    );
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let b = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>() / sxx;
    let a = my - b * mx;
    if points.len() < 3 {
        return (b, a, (f64::NEG_INFINITY, f64::INFINITY));
    }
    let ssr: f64 = points.iter().map(|p| (p.1 - a - b * p.0).powi(2)).sum();
    let se = (ssr / (m - 2.0) / sxx).sqrt();
    let t = StudentsT::new(0.0, 1.0, m - 2.0)
        .map(|d| d.inverse_cdf(0.975))
        .unwrap_or(f64::INFINITY);
    (b, a, (b - t * se, b + t * se))
}

/// Golden-section search for the maximiser of a unimodal `f` on `[lo, hi]`: `iters` steps,
/// each shrinking the bracket by 0.618, so the answer is within `(hi - lo) 0.618^iters` of
/// the maximiser. The first error of `f` is returned as is.
pub fn golden_max<E>(mut f: impl FnMut(f64) -> Result<f64, E>, lo: f64, hi: f64, iters: usize) -> Result<f64, E> {
    let (mut lo, mut hi) = (lo, hi);
    for _ in 0..iters {
        let (m1, m2) = (lo + (hi - lo) * 0.381_966, hi - (hi - lo) * 0.381_966);
        if f(m1)? < f(m2)? {
            lo = m1;
        } else {
            hi = m2;
        }
    }
    Ok(0.5 * (lo + hi))
}
