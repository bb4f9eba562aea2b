//! Counted reconstruction cost of a separable occluder against its transfer tensor (thesis 3.18,
//! lines 3770-3776: "tensor-matrix multiplication will take Theta(n^4) time, whereas the
//! reconstruction using separable occluders will take Theta(n^omega)").
//!
//! Both paths are run with plain loops that count their multiply-adds, so the counts are
//! measured on the code that computes the answer (and the two answers are compared):
//! - tensor: the `n^2 x n^2` matrix `T = V (x) U` (`vec(U X V^T) = (V (x) U) vec(X)`,
//!   column-major `vec`), inverted once by Gauss-Jordan, then applied to `vec(Y)`;
//! - separable: `U` and `V` inverted once, then `X = U^-1 Y V^-T`.

use nalgebra::DMatrix;

/// Counted multiply-adds of one path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Counted {
    /// Once per operator (the inverses).
    pub setup: u64,
    /// Per reconstruction.
    pub solve: u64,
}

/// The two paths at one `n`, with the largest difference between their reconstructions.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CostRow {
    /// Side of the scene and observation.
    pub n: usize,
    /// The transfer tensor as an `n^2 x n^2` matrix.
    pub tensor: Counted,
    /// The separable factors.
    pub separable: Counted,
    /// `max |X_tensor - X_separable|` over the entries.
    pub disagreement: f64,
}

fn matmul(a: &DMatrix<f64>, b: &DMatrix<f64>, ops: &mut u64) -> DMatrix<f64> {
    let mut c = DMatrix::zeros(a.nrows(), b.ncols());
    for i in 0..a.nrows() {
        for k in 0..a.ncols() {
            let aik = a[(i, k)];
            for j in 0..b.ncols() {
                c[(i, j)] += aik * b[(k, j)];
            }
        }
    }
    *ops += (a.nrows() * a.ncols() * b.ncols()) as u64;
    c
}

/// Gauss-Jordan inverse with partial pivoting, counting multiply-adds; `None` if singular to
/// working precision.
fn inverse(m: &DMatrix<f64>, ops: &mut u64) -> Option<DMatrix<f64>> {
    let n = m.nrows();
    let mut a = m.clone();
    let mut inv = DMatrix::<f64>::identity(n, n);
    for c in 0..n {
        let p = (c..n).max_by(|&x, &y| a[(x, c)].abs().total_cmp(&a[(y, c)].abs()))?;
        if a[(p, c)].abs() < 1e-13 * m.amax() {
            return None;
        }
        a.swap_rows(p, c);
        inv.swap_rows(p, c);
        let d = a[(c, c)];
        for j in 0..n {
            a[(c, j)] /= d;
            inv[(c, j)] /= d;
        }
        for r in 0..n {
            if r != c {
                let f = a[(r, c)];
                if f != 0.0 {
                    for j in 0..n {
                        a[(r, j)] -= f * a[(c, j)];
                        inv[(r, j)] -= f * inv[(c, j)];
                    }
                }
                *ops += 2 * n as u64;
            }
        }
    }
    Some(inv)
}

/// Run both reconstructions of `Y = U X V^T` (`U`, `V` square and invertible) and count them.
pub fn reconstruction_cost(u: &DMatrix<f64>, v: &DMatrix<f64>, y: &DMatrix<f64>) -> Option<CostRow> {
    let n = u.nrows();
    let t = v.kronecker(u);
    let (mut ts, mut tr) = (0u64, 0u64);
    let t_inv = inverse(&t, &mut ts)?;
    let vec_y = DMatrix::from_column_slice(n * n, 1, y.as_slice());
    let vec_x = matmul(&t_inv, &vec_y, &mut tr);
    let (mut ss, mut sr) = (0u64, 0u64);
    let (ui, vi) = (inverse(u, &mut ss)?, inverse(v, &mut ss)?);
    let x = matmul(&matmul(&ui, y, &mut sr), &vi.transpose(), &mut sr);
    let disagreement = x
        .iter()
        .zip(vec_x.iter())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    Some(CostRow {
        n,
        tensor: Counted { setup: ts, solve: tr },
        separable: Counted { setup: ss, solve: sr },
        disagreement,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_follow_the_loops_and_both_paths_agree() {
        let n = 5;
        let u = DMatrix::from_fn(n, n, |i, j| ((i + 2 * j) % 3) as f64 + if i == j { 2.0 } else { 0.0 });
        let v = DMatrix::from_fn(n, n, |i, j| {
            ((3 * i + j) % 4) as f64 / 2.0 + if i == j { 3.0 } else { 0.0 }
        });
        let x = DMatrix::from_fn(n, n, |i, j| (i * n + j) as f64 / 7.0);
        let y = &u * &x * v.transpose();
        let r = reconstruction_cost(&u, &v, &y).unwrap();
        // Solve: n^2 x n^2 times a vector; two n x n products.
        assert_eq!(r.tensor.solve, (n * n * n * n) as u64);
        assert_eq!(r.separable.solve, 2 * (n * n * n) as u64);
        // Gauss-Jordan: 2N per eliminated row, N - 1 rows per column, N columns.
        let big = (n * n) as u64;
        assert_eq!(r.tensor.setup, 2 * big * (big - 1) * big);
        assert!(r.disagreement < 1e-9, "{}", r.disagreement);
    }
}
