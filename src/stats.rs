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

/// The root of `f` on `[lo, hi]` (`0 < lo < hi`) by bisection in `log x`, `steps` halvings (the
/// root to a relative `(hi/lo)^(2^-steps)`); `None` when `f(lo)` and `f(hi)` have the same sign.
/// A sign change inside the bracket is all it needs (`f` need not be monotone; with several roots
/// it finds one).
pub fn log_bisect<E>(f: impl Fn(f64) -> Result<f64, E>, lo: f64, hi: f64, steps: usize) -> Result<Option<f64>, E> {
    let (fa, fc) = (f(lo)?, f(hi)?);
    if fa.signum() == fc.signum() {
        return Ok(None);
    }
    let (mut a, mut c) = (lo.ln(), hi.ln());
    for _ in 0..steps {
        let m = 0.5 * (a + c);
        if f(m.exp())?.signum() == fa.signum() {
            a = m;
        } else {
            c = m;
        }
    }
    Ok(Some((0.5 * (a + c)).exp()))
}

/// Ranks of `v`, 1-based, ties given their average rank.
pub fn ranks(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
            j += 1;
        }
        for &k in &idx[i..=j] {
            r[k] = (i + j) as f64 / 2.0 + 1.0;
        }
        i = j + 1;
    }
    r
}

/// A correlation coefficient with its 95% interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Correlation {
    /// The coefficient.
    pub r: f64,
    /// 95% interval by Fisher's z.
    pub interval: (f64, f64),
}

/// Correlation of `x` and `y` with a 95% interval by Fisher's z, `se = factor / sqrt(m - 3)`
/// (`factor` 1 for Pearson, 1.06 for Spearman: Fieller, Hartley and Pearson 1957).
fn correlation(x: &[f64], y: &[f64], factor: f64) -> Correlation {
    let m = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / m, y.iter().sum::<f64>() / m);
    let cov: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let vx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let vy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    let r = cov / (vx * vy).sqrt();
    let z = r.clamp(-0.999_999, 0.999_999).atanh();
    let se = factor / (m - 3.0).sqrt();
    Correlation {
        r,
        interval: ((z - 1.96 * se).tanh(), (z + 1.96 * se).tanh()),
    }
}

/// Pearson's linear correlation with a 95% interval (Fisher z, `se = 1/sqrt(m - 3)`).
pub fn pearson(x: &[f64], y: &[f64]) -> Correlation {
    correlation(x, y, 1.0)
}

/// Spearman's rank correlation with a 95% interval (Fisher z, `se = 1.06/sqrt(m - 3)`).
pub fn spearman(x: &[f64], y: &[f64]) -> Correlation {
    correlation(&ranks(x), &ranks(y), 1.06)
}

/// `points` values evenly spaced in `log10` from `10^lo` to `10^(lo + span)`: the end points
/// themselves (`ends = true`) or the midpoints of `points` equal cells (`ends = false`).
pub fn log_grid(lo: f64, span: f64, points: usize, ends: bool) -> Vec<f64> {
    (0..points)
        .map(|i| {
            if ends {
                10f64.powf(lo + span * i as f64 / (points - 1).max(1) as f64)
            } else {
                10f64.powf(lo + span * (i as f64 + 0.5) / points as f64)
            }
        })
        .collect()
}

/// Two-way analysis of a full grid `g[i][j]`: the shares of its total sum of squares explained
/// by the row means and by the column means (main effects; each in `[0, 1]`, their sum at most 1
/// for a complete grid). A zero-variance grid gives `(0, 0)`.
pub fn two_way_shares(g: &[Vec<f64>]) -> (f64, f64) {
    let (r, c) = (g.len(), g.first().map_or(0, |x| x.len()));
    let all: Vec<f64> = g.iter().flatten().copied().collect();
    let mean = all.iter().sum::<f64>() / all.len() as f64;
    let tot: f64 = all.iter().map(|x| (x - mean).powi(2)).sum();
    if tot == 0.0 {
        return (0.0, 0.0);
    }
    let rows: f64 = g
        .iter()
        .map(|x| (x.iter().sum::<f64>() / c as f64 - mean).powi(2) * c as f64)
        .sum();
    let cols: f64 = (0..c)
        .map(|j| (g.iter().map(|x| x[j]).sum::<f64>() / r as f64 - mean).powi(2) * r as f64)
        .sum();
    (rows / tot, cols / tot)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranks_average_ties() {
        assert_eq!(ranks(&[3.0, 1.0, 3.0, 2.0]), vec![3.5, 1.0, 3.5, 2.0]);
    }

    #[test]
    fn correlations_of_known_data() {
        // y = x^3 is monotone: Spearman 1, Pearson below 1 (computed by hand: 0.9283...).
        let x: Vec<f64> = (1..=10).map(f64::from).collect();
        let y: Vec<f64> = x.iter().map(|v| v * v * v).collect();
        assert!((spearman(&x, &y).r - 1.0).abs() < 1e-12);
        let p = pearson(&x, &y);
        assert!((p.r - 0.928_391_165_375).abs() < 1e-9, "{p:?}");
        assert!(p.interval.0 < p.r && p.r < p.interval.1);
        let neg: Vec<f64> = y.iter().map(|v| -v).collect();
        assert!((pearson(&x, &neg).r + p.r).abs() < 1e-12);
    }

    #[test]
    fn two_way_shares_of_additive_grids() {
        // Rows only: every column equal.
        let g = vec![vec![1.0, 1.0], vec![3.0, 3.0]];
        assert_eq!(two_way_shares(&g), (1.0, 0.0));
        // Additive r_i + c_j with row effects +-1 and column effects +-2: shares 1/5 and 4/5.
        let g = vec![vec![-3.0, 1.0], vec![-1.0, 3.0]];
        let (a, b) = two_way_shares(&g);
        assert!((a - 0.2).abs() < 1e-12 && (b - 0.8).abs() < 1e-12, "{a} {b}");
    }

    #[test]
    fn log_grid_ends_and_midpoints() {
        assert_eq!(log_grid(0.0, 2.0, 3, true), vec![1.0, 10.0, 100.0]);
        let m = log_grid(0.0, 2.0, 2, false);
        assert!((m[0] - 10f64.powf(0.5)).abs() < 1e-12 && (m[1] - 10f64.powf(1.5)).abs() < 1e-12);
    }
}
