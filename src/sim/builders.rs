//! Operators built from occluder cells and geometry (thesis 1.4, 3.11, 3.12, 3.17, 3.18): the
//! constructions the planner's rules propose.

use super::geometry::{cell, crossing, falloff, obs_pos, scene_pos};
use super::occluder::Occluder;
use super::operator::{check_dense, Circulant, Operator, Toeplitz};
use super::scene::SceneError;
use nalgebra::DMatrix;

/// `M = r c^T` when the 0/1 (or any) matrix `m` (side `k`) has rank at most 1: every nonzero
/// row is a multiple of the first nonzero row. Exact for 0/1 entries.
pub fn rank_one(m: &[f64], k: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    let first = (0..k).find(|&i| m[i * k..(i + 1) * k].iter().any(|&x| x != 0.0))?;
    let base = &m[first * k..(first + 1) * k];
    let piv = base.iter().position(|&x| x != 0.0)?;
    let mut r = vec![0.0; k];
    for i in 0..k {
        let row = &m[i * k..(i + 1) * k];
        let f = row[piv] / base[piv];
        if row.iter().zip(base).any(|(a, b)| (a - f * b).abs() > 1e-12) {
            return None;
        }
        r[i] = f;
    }
    Some((r, base.to_vec()))
}

/// Entry `(i, j)` of the halfway 2D transfer tensor (unnormalised), observation pixel
/// `i = (i1, i2)`, scene pixel `j = (j1, j2)` (row-major): the mask cell
/// `(j1 - i1 + n - 1, j2 - i2 + n - 1)` of a `(2n - 1)`-square mask, or
/// `((j1 - i1) mod n, (j2 - i2) mod n)` of a repeating `n`-square one (thesis 3.17, 3.18).
pub fn tensor_entry<T: Copy>(cells: &[T], n: usize, repeat: bool, i: usize, j: usize) -> T {
    let (i1, i2, j1, j2) = (i / n, i % n, j / n, j % n);
    if repeat {
        cells[((j1 + n - i1) % n) * n + (j2 + n - i2) % n]
    } else {
        cells[(j1 + n - 1 - i1) * (2 * n - 1) + (j2 + n - 1 - i2)]
    }
}

/// The 2D operator of a `side x side` mask (`side = n` repeating, `2n - 1` otherwise) seen from
/// an `ns x ns` scene on an `no x no` sensor, `ns + no = 2n` (halfway: `ns = no = n`):
/// `Y[i] = (1/ns^2) sum_j M[j - i + no - 1] X[j]` (2D indices; `M` periodically extended for a
/// repeating mask), which is the window at `(ns - 1, ns - 1)` of the full linear convolution of
/// `X` with the flipped `M`. Matches [`tensor_entry`] at halfway (tested).
pub fn conv_window_2d(occ: &Occluder, ns: usize, no: usize) -> Result<Operator, SceneError> {
    let l = 2 * occ.n() - 1;
    // Flipped (and, when repeating, periodically extended) mask of side 2n - 1.
    let m: Vec<f64> = (0..l * l).map(|q| occ.cell_2d(l - 1 - q / l, l - 1 - q % l)).collect();
    let conv = super::operator::Conv2D::new(
        (ns, ns),
        (l, l),
        m,
        super::operator::ConvOutput::Window {
            row: ns - 1,
            col: ns - 1,
            rows: no,
            cols: no,
        },
        1.0 / (ns * ns) as f64,
    )?;
    Ok(Operator::Conv2D(conv))
}

/// A period of `n` cells "repeated once" (thesis 3.2): the `2n - 1` cells `s[k mod n]`, the period
/// followed by its first `n - 1` cells, as a finite mask halfway needs. Its halfway Toeplitz
/// operator `T_ij = s[(j - i + n - 1) mod n] / n` is the circulant of the repeating mask.
pub fn repeated_once(period: &[f64]) -> Vec<f64> {
    let n = period.len();
    (0..(2 * n).saturating_sub(1)).map(|k| period[k % n]).collect()
}

/// The halfway, paraxial 1D operator of `cells` (`n` repeating or `2n - 1`).
pub fn halfway_1d(occ: &Occluder) -> Operator {
    let n = occ.n();
    if occ.repeat() {
        // c = j - i + n - 1 reads period cell (j - i - 1) mod n: first row r_j = s[(j - 1) mod n].
        Operator::Circulant(Circulant {
            row: (0..n).map(|j| occ.cell(j + n - 1)).collect(),
        })
    } else {
        Operator::Toeplitz(Toeplitz {
            rows: n,
            cols: n,
            c: occ.cells().to_vec(),
            scale: 1.0 / n as f64,
        })
    }
}

/// Point-sampled square operator at fraction `f`, with near-field falloff at `distance` when
/// `near` (3.12: the elementwise product of the occlusion and falloff matrices).
pub fn point_sampled(occ: &Occluder, f: f64, distance: Option<f64>) -> Result<DMatrix<f64>, SceneError> {
    let n = occ.n();
    check_dense(n, n)?;
    Ok(DMatrix::from_fn(n, n, |i, j| {
        let (sj, xi) = (scene_pos(j, n), obs_pos(i, n));
        let g = distance.map_or(1.0, |d| falloff(sj, xi, d));
        occ.cell(cell(crossing(sj, xi, f), n)) * g / n as f64
    }))
}

/// How close strong near-field falloff is to a flipped pinhole (thesis 3.12, Fig 3-24): the
/// open aperture's near-field operator at `distance` (in observation widths) against every
/// paraxial pinhole (a centred box of `m` of the `2n - 1` occluder cells, halfway), compared by
/// the cosine similarity `<N, P> / (||N|| ||P||)` of the matrices, with `P` as built and with its
/// rows reversed (the vertical reflection).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PinholeLikeness {
    /// The box width (cells) whose flipped operator is most similar.
    pub width: usize,
    /// Its cosine similarity, flipped.
    pub flipped: f64,
    /// The largest similarity of any unflipped pinhole.
    pub unflipped: f64,
}

/// [`PinholeLikeness`] over box widths `1, 3, 5, ..` up to `2n - 1` cells.
pub fn near_field_as_pinhole(n: usize, distance: f64) -> Result<PinholeLikeness, SceneError> {
    let m = 2 * n - 1;
    let open = Occluder::line(vec![1.0; m], n, false)?;
    let near = point_sampled(&open, 0.5, Some(distance))?;
    let cos = |a: &DMatrix<f64>, b: &DMatrix<f64>| a.dot(b) / (a.norm() * b.norm()).max(f64::MIN_POSITIVE);
    let mut best = PinholeLikeness {
        width: 0,
        flipped: f64::NEG_INFINITY,
        unflipped: f64::NEG_INFINITY,
    };
    for width in (1..=m).step_by(2) {
        let cells: Vec<f64> = (0..m)
            .map(|c| f64::from(u8::from(c.abs_diff(n - 1) <= width / 2)))
            .collect();
        let p = point_sampled(&Occluder::line(cells, n, false)?, 0.5, None)?;
        let flipped = DMatrix::from_fn(n, n, |i, j| p[(n - 1 - i, j)]);
        let f = cos(&near, &flipped);
        if f > best.flipped {
            best.flipped = f;
            best.width = width;
        }
        best.unflipped = best.unflipped.max(cos(&near, &p));
    }
    Ok(best)
}

/// The point-sampled 2D operator of a `side x side` mask at fraction `f` of the way to the
/// scene, with the near-field falloff of a Lambertian scene seen by a flat sensor at distance
/// `D`: `(D^2 / (D^2 + |s - x|^2))^2` (the square of flatland's factor: inverse-square spreading
/// and the two obliquity cosines; `docs/conventions.md`). Dense, `n^2 x n^2`: the falloff
/// depends on `s - x` and the mask on `(1 - f) x + f s`, so no convolution represents it.
pub fn point_sampled_2d(occ: &Occluder, f: f64, distance: Option<f64>) -> Result<DMatrix<f64>, SceneError> {
    let n = occ.n();
    check_dense(n * n, n * n)?;
    Ok(DMatrix::from_fn(n * n, n * n, |i, j| {
        let (s1, s2) = (scene_pos(j / n, n), scene_pos(j % n, n));
        let (x1, x2) = (obs_pos(i / n, n), obs_pos(i % n, n));
        let g = distance.map_or(1.0, |d| {
            let d2 = d * d;
            let r2 = (s1 - x1).powi(2) + (s2 - x2).powi(2);
            (d2 / (d2 + r2)).powi(2)
        });
        occ.cell_2d(cell(crossing(s1, x1, f), n), cell(crossing(s2, x2, f), n)) * g / (n * n) as f64
    }))
}
