//! Equivalent occluders (thesis 3.19): two occluder frames with equal mixed second differences
//! `d2/dxdy M1 = d2/dxdy M2` can stand in for each other in the reconstruction, except at the
//! border.
//!
//! The pair of the thesis: the doorway (one quadrant of a `(2n - 1) x (2n - 1)` frame open:
//! cells `(a, b)` with `a, b < n`) and the anti-doorway (three quadrants open: all but
//! `a >= n, b < n`). With the tensor convention of [`super::builders::tensor_entry`]
//! (`A[(i1, i2), (j1, j2)] = M[j1 + n - 1 - i1, j2 + n - 1 - i2]`, no 1/n), the doorway
//! tensor is `L (x) L` (`L` lower-triangular ones), so its inverse is `D (x) D` with `D` the
//! first difference, and the anti-doorway tensor is `1 1^T - U (x) L` (`U` strictly upper
//! triangular ones). Since `D L = I` and `D U` has first row `(0, 1, ..., 1)` and `-e_i` below,
//!
//! `X_hat = D (A_anti X) D^T = X + E`, `E[0, 0] = S - c_0`, `E[0, j] = -c_j` (`j >= 1`),
//!
//! every other entry of `E` zero, where `S` is the scene's total and `c_j` its column sums
//! (sums over the first index). So only the first row is wrong: the corner by about
//! `N` times the mean pixel (`N = n^2`), the rest of the row by about `n` times it.
//! [`substitute`] computes `X_hat` exactly in integers from the tensors; [`predicted_error`]
//! evaluates the closed form, and the checker compares the two.

use super::builders::tensor_entry;

/// The doorway and anti-doorway frames, each `(2n - 1) x (2n - 1)`, row-major 0/1.
pub fn doorway_pair(n: usize) -> (Vec<i128>, Vec<i128>) {
    let side = 2 * n - 1;
    let door = (0..side * side)
        .map(|q| ((q / side) < n && (q % side) < n) as i128)
        .collect();
    let anti = (0..side * side)
        .map(|q| !((q / side) >= n && (q % side) < n) as i128)
        .collect();
    (door, anti)
}

/// Whether two `side x side` frames have equal mixed second differences
/// `M[a, b] - M[a - 1, b] - M[a, b - 1] + M[a - 1, b - 1]` for `a, b >= 1`.
pub fn equal_mixed_differences(m1: &[i128], m2: &[i128], side: usize) -> bool {
    let mixed = |m: &[i128], a: usize, b: usize| {
        m[a * side + b] - m[(a - 1) * side + b] - m[a * side + b - 1] + m[(a - 1) * side + b - 1]
    };
    (1..side).all(|a| (1..side).all(|b| mixed(m1, a, b) == mixed(m2, a, b)))
}

/// One substitution, computed exactly.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Substitution {
    /// Side of the (square) scene.
    pub n: usize,
    /// Whether the two frames have equal mixed differences.
    pub equal_mixed: bool,
    /// Whether the doorway tensor equals `L (x) L` entry by entry (so `D (x) D` inverts it).
    pub door_is_kronecker: bool,
    /// `X_hat = A_door^-1 A_anti X`, row-major `n x n`.
    pub reconstruction: Vec<i128>,
    /// `X_hat - X`, row-major.
    pub error: Vec<i128>,
}

/// Reconstruct `scene` (row-major `n x n` integers) seen through the anti-doorway with the
/// doorway's inverse, in exact integer arithmetic (`O(n^4)` for the observation).
pub fn substitute(n: usize, scene: &[i128]) -> Substitution {
    assert_eq!(scene.len(), n * n, "scene must have n * n pixels");
    let side = 2 * n - 1;
    let (door, anti) = doorway_pair(n);
    let y: Vec<i128> = (0..n * n)
        .map(|i| (0..n * n).map(|j| tensor_entry(&anti, n, false, i, j) * scene[j]).sum())
        .collect();
    let d = |v: &dyn Fn(usize) -> i128, k: usize| if k == 0 { v(0) } else { v(k) - v(k - 1) };
    let rows: Vec<i128> = (0..n * n).map(|q| d(&|k| y[k * n + q % n], q / n)).collect();
    let xh: Vec<i128> = (0..n * n).map(|q| d(&|k| rows[(q / n) * n + k], q % n)).collect();
    let door_is_kronecker = (0..n.pow(4)).all(|q| {
        let (i, j) = (q / (n * n), q % (n * n));
        tensor_entry(&door, n, false, i, j) == ((j / n <= i / n) && (j % n <= i % n)) as i128
    });
    let error = xh.iter().zip(scene).map(|(a, b)| a - b).collect();
    Substitution {
        n,
        equal_mixed: equal_mixed_differences(&door, &anti, side),
        door_is_kronecker,
        reconstruction: xh,
        error,
    }
}

/// The closed form of the error (module doc): `E[0, 0] = S - c_0`, `E[0, j] = -c_j`, zero
/// elsewhere.
pub fn predicted_error(n: usize, scene: &[i128]) -> Vec<i128> {
    let col = |j: usize| (0..n).map(|i| scene[i * n + j]).sum::<i128>();
    let total: i128 = scene.iter().sum();
    (0..n * n)
        .map(|q| match (q / n, q % n) {
            (0, 0) => total - col(0),
            (0, j) => -col(j),
            _ => 0,
        })
        .collect()
}

/// Where the wrong pixels of an `n x n` error image lie.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct BorderCount {
    /// Side of the image.
    pub n: usize,
    /// Wrong pixels in all.
    pub wrong: usize,
    /// Wrong pixels on the first row, last row, first column, last column; a corner counts on
    /// both of its lines.
    pub on_line: [usize; 4],
    /// Wrong pixels off the border.
    pub interior: usize,
}

/// The names of [`BorderCount::on_line`], in order.
pub const LINE_NAMES: [&str; 4] = ["first row", "last row", "first column", "last column"];

impl BorderCount {
    /// Count the nonzero entries of `error` (row-major `n x n`, `n >= 2`) by place.
    pub fn of(error: &[i128], n: usize) -> BorderCount {
        let mut c = BorderCount {
            n,
            ..BorderCount::default()
        };
        for (q, &e) in error.iter().enumerate() {
            if e == 0 {
                continue;
            }
            let (r, k) = (q / n, q % n);
            c.wrong += 1;
            let on = [r == 0, r == n - 1, k == 0, k == n - 1];
            for (slot, hit) in c.on_line.iter_mut().zip(on) {
                *slot += hit as usize;
            }
            if !on.iter().any(|&h| h) {
                c.interior += 1;
            }
        }
        c
    }

    /// The border line that holds every wrong pixel, if one does (and some pixel is wrong).
    pub fn containing_line(&self) -> Option<usize> {
        (0..4).find(|&k| self.wrong > 0 && self.on_line[k] == self.wrong)
    }

    /// `5 wrong: first row 5 of 5, last row 0 of 5, first column 1 of 5, last column 1 of 5
    /// (a corner counts on both its lines); interior 0`.
    pub fn describe(&self) -> String {
        let lines: Vec<String> = LINE_NAMES
            .iter()
            .zip(self.on_line)
            .map(|(name, k)| format!("{name} {k} of {}", self.n))
            .collect();
        format!(
            "{} wrong: {} (a corner counts on both its lines); interior {}",
            self.wrong,
            lines.join(", "),
            self.interior
        )
    }
}
