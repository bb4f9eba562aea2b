//! The joint-descent baseline of thesis 4.5.15 ("Failed Alternate Approach: Greedy Search"):
//! minimise a penalty over the occluder and the scene video together by projected gradient
//! descent.
//!
//! The thesis lists the terms without their norms; umbra reads them as (docs/conventions.md
//! section 8d)
//!
//! ```text
//! P(A, X) = l1 sum_t ||Y[t] - A * X[t]||_2^2            (deviation from the observation)
//!         + l2 sum_t ||X[t+1] - X[t]||_1                 (sparsity of the difference video)
//!         + l3 sum_t sum_ij |X[t]_ij - X[t]_(i+1)j| + |X[t]_ij - X[t]_i(j+1)|   (total variation)
//! ```
//!
//! the squared data term of Gaussian noise and the L1 norms that make sparsity and total
//! variation convex, each `|x|` smoothed to `sqrt(x^2 + eps^2)`. Each step moves `X` along its
//! gradient (the data term's `-2 A^T (Y - A X)`) and `A` along its own (the occluder adjoint
//! `-2 sum_t G(X[t], Y[t] - A * X[t])` of the operator layer's [`Conv2D`]), with step sizes from
//! Lipschitz bounds of the data term, then projects `A` onto `[0, 1]` and `X` onto `X >= 0`.

use super::model::Image;
use super::{bad, BlindError};
use crate::sim::operator::{Conv2D, ConvOutput};
use rand::{RngExt, SeedableRng};
use serde::Serialize;

/// The penalty's weights and the descent's length.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct JointSettings {
    /// Weight of the data term.
    pub data: f64,
    /// Weight of the difference video's L1 norm.
    pub sparsity: f64,
    /// Weight of the total variation.
    pub variation: f64,
    /// Smoothing of `|x|`.
    pub eps: f64,
    /// Gradient steps.
    pub iterations: usize,
}

/// The result of one descent.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointResult {
    /// The occluder estimate, `[0, 1]` cells.
    #[serde(skip)]
    pub occluder: Image,
    /// The penalty at the start and at the end.
    pub penalty: (f64, f64),
}

fn smooth_abs(x: f64, eps: f64) -> (f64, f64) {
    let r = (x * x + eps * eps).sqrt();
    (r, x / r)
}

/// The penalty, its gradient with respect to each frame of `X`, and with respect to `A`.
type Gradients = (f64, Vec<Vec<f64>>, Vec<f64>);

/// The penalty and its gradients with respect to `X` (per frame) and `A`.
fn penalty(a: &Image, xs: &[Image], ys: &[Image], s: &JointSettings) -> Result<Gradients, BlindError> {
    let (sr, sc) = (xs[0].rows, xs[0].cols);
    let conv = Conv2D::new((sr, sc), (a.rows, a.cols), a.data.clone(), ConvOutput::Full, 1.0)
        .map_err(|e| bad("occluder", format!("{} x {}", a.rows, a.cols), e.to_string()))?;
    let mut p = 0.0;
    let mut gx = vec![vec![0.0; sr * sc]; xs.len()];
    let mut ga = vec![0.0; a.data.len()];
    for (t, (x, y)) in xs.iter().zip(ys).enumerate() {
        let r: Vec<f64> = conv.apply(&x.data).iter().zip(&y.data).map(|(m, o)| o - m).collect();
        p += s.data * r.iter().map(|v| v * v).sum::<f64>();
        for (g, v) in gx[t].iter_mut().zip(conv.apply_t(&r)) {
            *g -= 2.0 * s.data * v;
        }
        for (g, v) in ga.iter_mut().zip(conv.occluder_adjoint(&x.data, &r)) {
            *g -= 2.0 * s.data * v;
        }
        // Total variation.
        for i in 0..sr {
            for j in 0..sc {
                let q = i * sc + j;
                for (nb, ok) in [(q + sc, i + 1 < sr), (q + 1, j + 1 < sc)] {
                    if ok {
                        let (v, d) = smooth_abs(x.data[q] - x.data[nb], s.eps);
                        p += s.variation * v;
                        gx[t][q] += s.variation * d;
                        gx[t][nb] -= s.variation * d;
                    }
                }
            }
        }
        if t + 1 < xs.len() {
            let (now, next) = gx.split_at_mut(t + 1);
            for (q, (g0, g1)) in now[t].iter_mut().zip(next[0].iter_mut()).enumerate() {
                let (v, d) = smooth_abs(xs[t + 1].data[q] - x.data[q], s.eps);
                p += s.sparsity * v;
                *g1 += s.sparsity * d;
                *g0 -= s.sparsity * d;
            }
        }
    }
    Ok((p, gx, ga))
}

/// One descent from `start` (the occluder) and a zero scene, on grey frames `ys` of an
/// `s x s` scene behind an `m x m` occluder (`ys` of `(s + m - 1)` a side).
pub fn descend(ys: &[Image], start: &Image, side: usize, s: &JointSettings) -> Result<JointResult, BlindError> {
    if ys.is_empty() || start.rows + side - 1 != ys[0].rows || start.cols + side - 1 != ys[0].cols {
        return Err(bad(
            "frames",
            ys.first()
                .map_or("none".to_string(), |y| format!("{} x {}", y.rows, y.cols)),
            "frames of (scene + occluder - 1) pixels a side",
        ));
    }
    if s.iterations == 0 {
        return Err(bad("iterations", 0, "at least one gradient step"));
    }
    let mut a = start.clone();
    let mut xs = vec![Image::zeros(side, side); ys.len()];
    let mut first = None;
    let mut last = 0.0;
    for _ in 0..s.iterations {
        let (p, gx, ga) = penalty(&a, &xs, ys, s)?;
        first.get_or_insert(p);
        last = p;
        // Lipschitz bounds of the data term: ||A||^2 <= (sum |A|)^2 for X, and for A the
        // largest sum_t (sum |X_t|)^2.
        let na: f64 = a.data.iter().map(|v| v.abs()).sum::<f64>().max(1.0);
        let nx: f64 = xs
            .iter()
            .map(|x| x.data.iter().map(|v| v.abs()).sum::<f64>().powi(2))
            .sum::<f64>()
            .max(1.0);
        let step_x = 1.0 / (2.0 * s.data * na * na + 8.0 * (s.variation + s.sparsity) / s.eps);
        let step_a = 1.0 / (2.0 * s.data * nx);
        for (x, g) in xs.iter_mut().zip(&gx) {
            for (v, d) in x.data.iter_mut().zip(g) {
                *v = (*v - step_x * d).max(0.0);
            }
        }
        for (v, d) in a.data.iter_mut().zip(&ga) {
            *v = (*v - step_a * d).clamp(0.0, 1.0);
        }
    }
    Ok(JointResult {
        occluder: a,
        penalty: (first.unwrap_or(last), last),
    })
}

/// A start: uniform random cells, or the truth with a fraction `flip` of its cells flipped
/// (a favourable start).
pub fn start(truth: &Image, flip: Option<f64>, seed: u64) -> Image {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let data = match flip {
        None => truth.data.iter().map(|_| rng.random::<f64>()).collect(),
        Some(f) => truth
            .data
            .iter()
            .map(|&v| if rng.random_bool(f) { 1.0 - v } else { v })
            .collect(),
    };
    Image { data, ..truth.clone() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gradients_match_finite_differences() {
        let a = Image::new(3, 3, vec![0.9, 0.1, 0.7, 0.4, 0.8, 0.2, 0.3, 0.6, 0.5]).unwrap();
        let xs: Vec<Image> = (0..3)
            .map(|t| Image::new(4, 4, (0..16).map(|k| (((k * 7 + t * 3) % 5) as f64) * 0.3).collect()).unwrap())
            .collect();
        let ys: Vec<Image> = (0..3)
            .map(|t| Image::new(6, 6, (0..36).map(|k| (((k * 5 + t) % 7) as f64) * 0.4).collect()).unwrap())
            .collect();
        let s = JointSettings {
            data: 1.0,
            sparsity: 0.3,
            variation: 0.2,
            eps: 0.05,
            iterations: 1,
        };
        let (_, gx, ga) = penalty(&a, &xs, &ys, &s).unwrap();
        let h = 1e-6;
        for q in [0, 4, 8] {
            let (mut up, mut dn) = (a.clone(), a.clone());
            up.data[q] += h;
            dn.data[q] -= h;
            let fd = (penalty(&up, &xs, &ys, &s).unwrap().0 - penalty(&dn, &xs, &ys, &s).unwrap().0) / (2.0 * h);
            assert!(
                (fd - ga[q]).abs() < 1e-5 * fd.abs().max(1.0),
                "A[{q}]: {fd} against {}",
                ga[q]
            );
        }
        for (t, q) in [(0, 0), (1, 5), (2, 15)] {
            let (mut up, mut dn) = (xs.clone(), xs.clone());
            up[t].data[q] += h;
            dn[t].data[q] -= h;
            let fd = (penalty(&a, &up, &ys, &s).unwrap().0 - penalty(&a, &dn, &ys, &s).unwrap().0) / (2.0 * h);
            assert!(
                (fd - gx[t][q]).abs() < 1e-5 * fd.abs().max(1.0),
                "X[{t}][{q}]: {fd} against {}",
                gx[t][q]
            );
        }
    }
}
