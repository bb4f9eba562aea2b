//! Special functions for the closed-form limits: `e^x E1(x)` and the dilogarithm.

use std::f64::consts::PI;

/// `e^x E1(x)` for `x > 0`, without overflow at large `x`.
///
/// - `x <= 1`: `E1` from statrs (`function::exponential::integral(x, 1)`), times `e^x`;
/// - `1 < x < 40`: the continued fraction `1/(x + 1 - 1/(x + 3 - 4/(x + 5 - ...)))`, evaluated
///   backwards from depth `ceil(150/x) + 40` (converged to the last bit at every such x);
/// - `x >= 40`: the asymptotic series `sum_k (-1)^k k! / x^(k+1)`, summed until its terms fall
///   below `2^-54` of the sum (at `x >= 40` they do long before they start to grow: the smallest
///   term is about `e^-x sqrt(2 pi x) / x < 1e-18`).
///
/// Accuracy (measured against a 320-bit reference by `umbra accuracy`, `docs/accuracy.md`, and
/// sampled at random by `tests/accuracy.rs`): within `1e-15` relative over `x` in `[1e-300, 1e300]`.
pub fn exp_e1(x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 {
        return f64::NAN;
    }
    if x <= 1.0 {
        return statrs::function::exponential::integral(x, 1).map_or(f64::NAN, |e| e * x.exp());
    }
    if x >= 40.0 {
        let inv = 1.0 / x;
        let (mut term, mut sum) = (inv, inv);
        for k in 1..60 {
            term *= -(k as f64) * inv;
            sum += term;
            if term.abs() <= f64::EPSILON * 0.5 * sum.abs() {
                break;
            }
        }
        return sum;
    }
    // The continued fraction evaluated backwards from a depth that converges at this x (the
    // backward recurrence is stable: measured within one ulp, where forward Lentz evaluation
    // accumulated 3e-15 near x = 1).
    let depth = (150.0 / x).ceil() as usize + 40;
    let mut t = 0.0;
    for i in (1..=depth).rev() {
        let i = i as f64;
        t = i * i / (x + 2.0 * i + 1.0 - t);
    }
    1.0 / (x + 1.0 - t)
}

/// Real dilogarithm `Li2(x) = -int_0^x ln(1 - t)/t dt` for `x <= 1`.
///
/// Reduces to `|y| <= 1/2` with the reflection `x -> 1/x` (x < -1), Landen's identity
/// `Li2(x) = -Li2(x/(x-1)) - ln^2(1-x)/2` (x < -1/2) and Euler's reflection (x > 1/2),
/// then sums the power series. Accuracy (measured, `docs/accuracy.md`): within `1e-15` relative
/// over `x` in `[-1e300, 1]`.
pub fn li2(x: f64) -> f64 {
    if x.is_nan() || x > 1.0 {
        return f64::NAN;
    }
    if x == 1.0 {
        return PI * PI / 6.0;
    }
    if x < -1.0 {
        let l = (-x).ln();
        return -PI * PI / 6.0 - 0.5 * l * l - li2(1.0 / x);
    }
    if x < -0.5 {
        let l = (1.0 - x).ln();
        return -li2(x / (x - 1.0)) - 0.5 * l * l;
    }
    if x > 0.5 {
        return PI * PI / 6.0 - x.ln() * (1.0 - x).ln() - li2(1.0 - x);
    }
    let (mut term, mut sum) = (x, 0.0);
    for k in 1..200 {
        let add = term / (k * k) as f64;
        sum += add;
        if add.abs() < 1e-18 * sum.abs().max(1e-300) {
            break;
        }
        term *= x;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dilog_special_values() {
        // Li2(-1) = -pi^2/12; Li2(1/2) = pi^2/12 - ln^2(2)/2.
        assert!((li2(-1.0) + PI * PI / 12.0).abs() < 1e-15);
        assert!((li2(0.5) - (PI * PI / 12.0 - 0.5 * 2f64.ln().powi(2))).abs() < 1e-15);
        assert!(li2(0.0) == 0.0);
    }

    #[test]
    fn exp_e1_branches_meet() {
        // Both branches at x = 1: e E1(1) = 0.596347362323194...
        let a = exp_e1(1.0);
        let b = exp_e1(1.0 + 1e-12);
        assert!((a - 0.596_347_362_323_194_1).abs() < 1e-14, "{a}");
        assert!((a - b).abs() < 1e-11);
        // Large x: e^x E1(x) ~ 1/x - 1/x^2 + 2/x^3.
        let x = 1e6;
        assert!((exp_e1(x) - (1.0 / x - 1.0 / (x * x) + 2.0 / (x * x * x))).abs() < 1e-20);
    }
}
