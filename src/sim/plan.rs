//! From a scene file to the cheapest exact operator (thesis 1.3, 3.11, 3.12, 3.16, 3.18):
//! decide which effects the geometry calls for, say why, and build the operator.

use super::geometry::{cell, crossing, falloff, obs_pos, paraxial_error, scene_pos};
use super::operator::{check_dense, Operator};
use super::scene::{SceneError, SceneFile};
use crate::families::Family;
use nalgebra::DMatrix;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// One effect and whether it is simulated.
#[derive(Debug, Clone, Serialize)]
pub struct Effect {
    /// Name.
    pub name: &'static str,
    /// Simulated?
    pub present: bool,
    /// Why (the numbers behind the decision).
    pub reason: String,
}

/// The operator chosen for a scene and the reasons.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Every effect considered.
    pub effects: Vec<Effect>,
    /// The operator.
    pub operator: Operator,
    /// Why this representation.
    pub representation: String,
    /// Scene pixels per plane (per side in 2D), observation pixels (per side).
    pub n_scene: usize,
    /// Observation pixels (per side in 2D).
    pub n_obs: usize,
    /// Scene planes.
    pub planes: usize,
    /// Mean transmissivity of the occluder cells (for the shot noise `p J`).
    pub p: f64,
    /// Nominal resolution `n` from the scene file.
    pub n: usize,
    /// The occluder cells (1D: `2n - 1` or `n`; 2D: row-major square).
    pub mask: Vec<f64>,
    /// Side of the mask (its length in 1D).
    pub mask_side: usize,
}

fn err(s: impl Into<String>) -> SceneError {
    SceneError(s.into())
}

/// The 1D occluder cells: `n` (repeating) or `2n - 1`.
pub fn mask_1d(s: &SceneFile) -> Result<Vec<f64>, SceneError> {
    let n = s.run.n;
    let o = &s.occluder;
    let len = if o.repeat { n } else { 2 * n - 1 };
    let what = if o.repeat {
        format!("a repeating mask has one period of n = {n} cells")
    } else {
        format!("a non-repeating mask has 2n - 1 = {len} cells")
    };
    let cells: Vec<f64> = match o.kind.as_str() {
        "family" => {
            let name = o.family.as_deref().unwrap_or("");
            let f = Family::parse(name).ok_or_else(|| {
                err(format!(
                    "occluder.family = {name:?} is not a known family (see `umbra families`)"
                ))
            })?;
            let c = f.construct(len as u64).map_err(|e| {
                err(format!(
                    "occluder.family: {e} ({what}; `umbra families --below N` lists lengths)"
                ))
            })?;
            c.seq.iter().map(|&x| x as f64).collect()
        }
        "seq" | "file" => {
            let m = if o.kind == "seq" {
                crate::mask::parse_seq(o.seq.as_deref().unwrap_or(""))
            } else {
                crate::mask::read_mask_file(&o.file.clone().unwrap_or_default())
            }
            .map_err(|e| err(format!("occluder.{}: {e}", o.kind)))?;
            if s.geometry.dimension == 1 && !m.is_1d() {
                return Err(err(format!(
                    "occluder.{}: a {} x {} mask given for a 1D scene",
                    o.kind, m.rows, m.cols
                )));
            }
            m.cells.iter().map(|&x| x as f64).collect()
        }
        "edge" => (0..len)
            .map(|c| {
                if o.repeat {
                    (c < n.div_ceil(2)) as u8 as f64
                } else {
                    (c < n) as u8 as f64
                }
            })
            .collect(),
        "pinhole" => (0..len)
            .map(|c| {
                if o.repeat {
                    (c == 0) as u8 as f64
                } else {
                    (c == n - 1) as u8 as f64
                }
            })
            .collect(),
        "box" => {
            let m = o.open_cells.unwrap_or(1);
            if m == 0 || m > len {
                return Err(err(format!(
                    "occluder.open_cells = {m} is not accepted: between 1 and {len} ({what})"
                )));
            }
            let start = if o.repeat {
                0
            } else {
                (n - 1).saturating_sub((m - 1) / 2)
            };
            (0..len).map(|c| (c >= start && c < start + m) as u8 as f64).collect()
        }
        "open" => vec![1.0; len],
        "random" => {
            let mut rng = ChaCha8Rng::seed_from_u64(s.run.seed);
            rng.set_stream(0);
            let p = o.p.unwrap_or(0.5);
            (0..len).map(|_| (rng.random::<f64>() < p) as u8 as f64).collect()
        }
        k => return Err(err(format!("occluder.kind = {k:?} has no 1D form"))),
    };
    if cells.len() != len {
        return Err(err(format!(
            "occluder.{}: {} cells given, but {what}",
            o.kind,
            cells.len()
        )));
    }
    if cells.iter().all(|&x| x == 0.0) {
        return Err(err("the occluder blocks every cell: no light reaches the observation"));
    }
    Ok(cells)
}

/// The 2D occluder cells (row-major square of side `n` or `2n - 1`).
fn mask_2d(s: &SceneFile) -> Result<Vec<f64>, SceneError> {
    let n = s.run.n;
    let o = &s.occluder;
    let side = if o.repeat { n } else { 2 * n - 1 };
    let outer = |r: &[f64], c: &[f64]| -> Vec<f64> { r.iter().flat_map(|&a| c.iter().map(move |&b| a * b)).collect() };
    let oned = || {
        let mut t = s.clone();
        t.geometry.dimension = 1;
        if t.occluder.kind == "doorway" {
            t.occluder.kind = "edge".into();
        }
        mask_1d(&t)
    };
    let cells = match o.kind.as_str() {
        "family" => {
            let r = oned()?;
            let b: Vec<u8> = r.iter().map(|&x| x as u8).collect();
            crate::families::xor2d::xor_outer(&b, &b)
                .iter()
                .map(|&x| x as f64)
                .collect()
        }
        "file" => {
            let m = crate::mask::read_mask_file(&o.file.clone().unwrap_or_default())
                .map_err(|e| err(format!("occluder.file: {e}")))?;
            if m.rows != side || m.cols != side {
                return Err(err(format!(
                    "occluder.file: a {} x {} mask, but this scene needs {side} x {side}",
                    m.rows, m.cols
                )));
            }
            m.cells.iter().map(|&x| x as f64).collect()
        }
        "random" => {
            let mut rng = ChaCha8Rng::seed_from_u64(s.run.seed);
            rng.set_stream(0);
            let p = o.p.unwrap_or(0.5);
            (0..side * side)
                .map(|_| (rng.random::<f64>() < p) as u8 as f64)
                .collect()
        }
        "edge" => {
            let r = oned()?;
            outer(&r, &vec![1.0; side])
        }
        _ => {
            let r = oned()?;
            outer(&r, &r)
        }
    };
    if cells.iter().all(|&x| x == 0.0) {
        return Err(err("the occluder blocks every cell: no light reaches the observation"));
    }
    Ok(cells)
}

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
pub fn conv_window_2d(cells: &[f64], n: usize, repeat: bool, ns: usize, no: usize) -> Result<Operator, SceneError> {
    let l = 2 * n - 1;
    let side = if repeat { n } else { l };
    // Flipped (and, when repeating, periodically extended) mask of side 2n - 1.
    let m: Vec<f64> = (0..l * l)
        .map(|q| {
            let (a, b) = (l - 1 - q / l, l - 1 - q % l);
            if repeat {
                cells[(a % n) * side + b % n]
            } else {
                cells[a * side + b]
            }
        })
        .collect();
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
    )
    .map_err(SceneError)?;
    Ok(Operator::Conv2D(conv))
}

/// The halfway, paraxial 1D operator of `cells` (`n` repeating or `2n - 1`).
pub fn halfway_1d(cells: &[f64], n: usize, repeat: bool) -> Operator {
    if repeat {
        // c = j - i + n - 1 reads period cell (j - i - 1) mod n: first row r_j = s[(j - 1) mod n].
        Operator::Circulant {
            row: (0..n).map(|j| cells[(j + n - 1) % n]).collect(),
        }
    } else {
        Operator::Toeplitz {
            rows: n,
            cols: n,
            c: cells.to_vec(),
            scale: 1.0 / n as f64,
        }
    }
}

/// Point-sampled square operator at fraction `f`, with near-field falloff at `distance` when
/// `near` (3.12: the elementwise product of the occlusion and falloff matrices).
pub fn point_sampled(
    cells: &[f64],
    n: usize,
    repeat: bool,
    f: f64,
    distance: Option<f64>,
) -> Result<DMatrix<f64>, SceneError> {
    check_dense(n, n).map_err(SceneError)?;
    let o = |c: usize| if repeat { cells[c % n] } else { cells[c] };
    Ok(DMatrix::from_fn(n, n, |i, j| {
        let (sj, xi) = (scene_pos(j, n), obs_pos(i, n));
        let g = distance.map_or(1.0, |d| falloff(sj, xi, d));
        o(cell(crossing(sj, xi, f), n)) * g / n as f64
    }))
}

/// The point-sampled 2D operator of a `side x side` mask at fraction `f` of the way to the
/// scene, with the near-field falloff of a Lambertian scene seen by a flat sensor at distance
/// `D`: `(D^2 / (D^2 + |s - x|^2))^2` (the square of flatland's factor: inverse-square spreading
/// and the two obliquity cosines; `docs/conventions.md`). Dense, `n^2 x n^2`: the falloff
/// depends on `s - x` and the mask on `(1 - f) x + f s`, so no convolution represents it.
pub fn point_sampled_2d(
    cells: &[f64],
    n: usize,
    repeat: bool,
    f: f64,
    distance: Option<f64>,
) -> Result<DMatrix<f64>, SceneError> {
    check_dense(n * n, n * n).map_err(SceneError)?;
    let side = if repeat { n } else { 2 * n - 1 };
    let o = |a: usize, b: usize| {
        if repeat {
            cells[(a % n) * side + b % n]
        } else {
            cells[a * side + b]
        }
    };
    Ok(DMatrix::from_fn(n * n, n * n, |i, j| {
        let (s1, s2) = (scene_pos(j / n, n), scene_pos(j % n, n));
        let (x1, x2) = (obs_pos(i / n, n), obs_pos(i % n, n));
        let g = distance.map_or(1.0, |d| {
            let d2 = d * d;
            let r2 = (s1 - x1).powi(2) + (s2 - x2).powi(2);
            (d2 / (d2 + r2)).powi(2)
        });
        o(cell(crossing(s1, x1, f), n), cell(crossing(s2, x2, f), n)) * g / (n * n) as f64
    }))
}

/// Decide the effects and build the operator.
pub fn plan(s: &SceneFile) -> Result<Plan, SceneError> {
    let g = &s.geometry;
    let n = s.run.n;
    let repeat = s.occluder.repeat;
    let par = paraxial_error(g.distance);
    let near = par > g.paraxial_tolerance;
    let off = (g.depth - 0.5).abs() > 1e-12;
    let planes = 1 + g.extra_scene_distances.len();
    let mut effects = vec![
        Effect {
            name: "2D",
            present: g.dimension == 2,
            reason: format!("geometry.dimension = {}", g.dimension),
        },
        Effect {
            name: "repeating mask",
            present: repeat,
            reason: if repeat {
                format!("one period of {n} cells repeats once: circulant structure")
            } else {
                format!("{} cells, no repetition: Toeplitz structure", 2 * n - 1)
            },
        },
        Effect {
            name: "off halfway",
            present: off,
            reason: format!("occluder at depth {} of the gap (halfway is 0.5)", g.depth),
        },
        Effect {
            name: "near-field falloff",
            present: near,
            reason: format!(
                "largest departure from paraxial 1/(1 + D^2) = {par:.3e} at D = {} {} tolerance {}",
                g.distance,
                if near { ">" } else { "<=" },
                g.paraxial_tolerance
            ),
        },
        Effect {
            name: "scene depth (several planes)",
            present: planes > 1,
            reason: format!("{planes} scene plane(s)"),
        },
    ];
    if g.dimension == 2 {
        if planes > 1 {
            return Err(err(
                "2D scenes are simulated with one scene plane (off halfway, non-repeating masks and near-field falloff are supported in 2D): remove geometry.extra_scene_distances, or use dimension = 1 for several planes",
            ));
        }
        if off && !near && g.off_halfway != "stretched" {
            return Err(err("2D scenes off halfway use the stretched representation: set geometry.off_halfway = \"stretched\" (point sampling is 1D only)"));
        }
        let cells = mask_2d(s)?;
        let side = if repeat { n } else { 2 * n - 1 };
        let p = cells.iter().sum::<f64>() / cells.len() as f64;
        let r1 = rank_one(&cells, side);
        effects.push(Effect {
            name: "separable (rank-1 mask)",
            present: r1.is_some(),
            reason: if r1.is_some() {
                "the 0/1 mask matrix has rank 1: A X = U X V^T (3.18)".into()
            } else {
                "the 0/1 mask matrix has rank > 1".into()
            },
        });
        let (ns, no) = if off && !near {
            let ns = ((2 * n) as f64 * g.depth).round().clamp(1.0, (2 * n - 1) as f64) as usize;
            (ns, 2 * n - ns)
        } else {
            (n, n)
        };
        let (operator, why) = if near {
            (
                Operator::Dense(point_sampled_2d(&cells, n, repeat, g.depth, Some(g.distance))?),
                format!(
                    "dense 2D point-sampled operator: the near-field falloff (D^2/(D^2 + r^2))^2 depends on the offset s - x while the mask is read at (1 - f) x + f s, so no convolution represents their product ({} x {} entries)",
                    n * n,
                    n * n
                ),
            )
        } else if off {
            (
                conv_window_2d(&cells, n, repeat, ns, no)?,
                format!(
                    "stretched 2D convolution (3.11 along both axes): {no} x {no} observation of a {ns} x {ns} scene, a window of the linear convolution by padded 2D FFT; depth rounded to {ns}/{} = {:.6}",
                    2 * n,
                    ns as f64 / (2 * n) as f64
                ),
            )
        } else if let Some((r, c)) = r1 {
            (
                Operator::Separable {
                    u: Box::new(halfway_1d(&r, n, repeat)),
                    v: Box::new(halfway_1d(&c, n, repeat)),
                },
                format!(
                    "separable: two {} flatland operators, O(n^2 log n) per product",
                    if repeat { "circulant" } else { "Toeplitz" }
                ),
            )
        } else if repeat {
            let m2: Vec<f64> = (0..n * n)
                .map(|q| {
                    let (k, l) = (q / n, q % n);
                    cells[((k + n - 1) % n) * n + (l + n - 1) % n]
                })
                .collect();
            (
                Operator::Circulant2D {
                    rows: n,
                    cols: n,
                    mask: m2,
                },
                "2D circulant: diagonalised by the 2D FFT".into(),
            )
        } else {
            (
                conv_window_2d(&cells, n, false, n, n)?,
                "2D linear convolution: a non-repeating 2D mask halfway is the central n x n window of the full convolution, by padded 2D FFT (no dense matrix)".into(),
            )
        };
        return Ok(Plan {
            effects,
            operator,
            representation: why,
            n_scene: ns,
            n_obs: no,
            planes: 1,
            p,
            n,
            mask: cells,
            mask_side: side,
        });
    }
    let cells = mask_1d(s)?;
    let p = cells.iter().sum::<f64>() / cells.len() as f64;
    let dist = near.then_some(g.distance);
    effects.push(Effect {
        name: "flat glass",
        present: s.glass.is_some(),
        reason: match &s.glass {
            Some(gl) => format!(
                "open cells are glass of thickness {} and index {}: rays are displaced by Snell's law, none blocked",
                gl.thickness, gl.index
            ),
            None => "no [glass] table".into(),
        },
    });
    if let Some(gl) = &s.glass {
        check_dense(n, n).map_err(SceneError)?;
        let frame: Vec<bool> = cells.iter().map(|&c| c > 0.5).collect();
        let a = super::glass::glass_operator(&frame, n, 1.0, g.distance, gl.thickness, gl.index);
        return Ok(Plan {
            effects,
            operator: Operator::Dense(a),
            representation: "dense: refraction moves light by non-integer pixel offsets (shared linearly), with near-field falloff (3.21)".into(),
            n_scene: n,
            n_obs: n,
            planes: 1,
            p: 1.0,
            n,
            mask_side: cells.len(),
            mask: cells,
        });
    }
    effects.push(Effect {
        name: "non-planar occluder",
        present: !s.extra_layer.is_empty(),
        reason: format!("{} extra occluding layer(s)", s.extra_layer.len()),
    });
    if !s.extra_layer.is_empty() {
        use super::layers::{layered_operator, Grid, Layer};
        let mut layers = vec![Layer {
            height: g.depth * g.distance,
            cells: cells.clone(),
            grid: Grid::Mask { n, repeat },
        }];
        for l in &s.extra_layer {
            layers.push(Layer {
                height: l.depth * g.distance,
                cells: l.seq.chars().map(|c| (c == '1') as u8 as f64).collect(),
                grid: Grid::Even,
            });
        }
        let distances: Vec<f64> = std::iter::once(g.distance)
            .chain(g.extra_scene_distances.iter().copied())
            .collect();
        if near {
            return Err(err(
                "[[extra_layer]] occluders are simulated under the paraxial approximation: increase geometry.distance",
            ));
        }
        let op = layered_operator(&layers, &distances, n).map_err(SceneError)?;
        return Ok(Plan {
            effects,
            operator: op,
            representation: "a sum over scene planes of dense point-sampled blocks, each ray's transmission the product over the layers it crosses (3.16)".into(),
            n_scene: n,
            n_obs: n,
            planes,
            p,
            n,
            mask_side: cells.len(),
            mask: cells,
        });
    }
    let (operator, why, ns, no) = if planes > 1 {
        let h = g.depth * g.distance;
        let mut parts = vec![];
        for &d in std::iter::once(&g.distance).chain(&g.extra_scene_distances) {
            let f = h / d;
            let pnear = paraxial_error(d) > g.paraxial_tolerance;
            parts.push(if (f - 0.5).abs() <= 1e-12 && !pnear {
                halfway_1d(&cells, n, repeat)
            } else {
                Operator::Dense(point_sampled(&cells, n, repeat, f, pnear.then_some(d))?)
            });
        }
        (
            Operator::Stack(parts),
            format!("a sum over {planes} scene planes, each point-sampled (an exact structured form only for a plane with the occluder halfway)"),
            n,
            n,
        )
    } else if near {
        (
            Operator::Dense(point_sampled(&cells, n, repeat, g.depth, dist)?),
            "dense: the near-field falloff multiplies the occlusion matrix elementwise (3.12), which breaks Toeplitz structure".into(),
            n,
            n,
        )
    } else if off && g.off_halfway == "stretched" {
        let ns = ((2 * n) as f64 * g.depth).round().clamp(1.0, (2 * n - 1) as f64) as usize;
        let no = 2 * n - ns;
        let c: Vec<f64> = (0..2 * n - 1)
            .map(|k| if repeat { cells[k % n] } else { cells[k] })
            .collect();
        (
            Operator::Toeplitz { rows: no, cols: ns, c, scale: 1.0 / ns as f64 },
            format!(
                "stretched rectangular Toeplitz (3.11): {no} observation x {ns} scene pixels, exact and binary; depth rounded to {ns}/{} = {:.6}",
                2 * n,
                ns as f64 / (2 * n) as f64
            ),
            ns,
            no,
        )
    } else if off {
        (
            Operator::Dense(point_sampled(&cells, n, repeat, g.depth, None)?),
            "dense: point-sampled square operator off halfway (geometry.off_halfway = \"point-sampled\")".into(),
            n,
            n,
        )
    } else {
        let op = halfway_1d(&cells, n, repeat);
        let why = if repeat {
            "circulant: a repeating mask halfway under the paraxial approximation is diagonalised by the FFT"
        } else {
            "Toeplitz: a non-repeating mask halfway; products by FFT embedding"
        };
        (op, why.to_string(), n, n)
    };
    Ok(Plan {
        effects,
        operator,
        representation: why,
        n_scene: ns,
        n_obs: no,
        planes,
        p,
        n,
        mask_side: cells.len(),
        mask: cells,
    })
}
