//! The occluder's cells from a scene file: families, inline sequences, files, edges, pinholes,
//! boxes, random cells, 2D products and doorways (thesis 1.3, 3.17, 3.18). The planner reads the
//! cells; it does not build them.

use super::scene::{OccluderKind, SceneError, SceneFile};
use crate::families::Family;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A refusal of the occluder's keys (every message names the `occluder.*` key at fault).
fn err(s: impl Into<String>) -> SceneError {
    SceneError::key("occluder", s)
}

/// An occluder as the operators see it: its cells, the scene's resolution `n`, whether the
/// mask repeats, and its dimension. A repeating mask has one period of `n` cells per axis
/// (circulant structure, 3.6), a non-repeating one `2n - 1` (Toeplitz, 3.5); a 2D mask is
/// stored row-major, `side x side`.
#[derive(Debug, Clone, PartialEq)]
pub struct Occluder {
    cells: Vec<f64>,
    n: usize,
    repeat: bool,
    dimension: u8,
}

impl Occluder {
    fn new(cells: Vec<f64>, n: usize, repeat: bool, dimension: u8) -> Result<Occluder, SceneError> {
        let side = if repeat { n } else { (2 * n).saturating_sub(1) };
        let len = if dimension == 2 { side * side } else { side };
        if n == 0 || cells.len() != len {
            return Err(err(format!(
                "an occluder for n = {n} ({}, {}D) has {len} cells, not {}",
                if repeat { "repeating" } else { "non-repeating" },
                dimension,
                cells.len()
            )));
        }
        if cells.iter().any(|c| !c.is_finite()) {
            return Err(err("occluder cells must be finite transmissivities"));
        }
        Ok(Occluder {
            cells,
            n,
            repeat,
            dimension,
        })
    }

    /// A flatland occluder: `n` cells when `repeat`, else `2n - 1`.
    pub fn line(cells: Vec<f64>, n: usize, repeat: bool) -> Result<Occluder, SceneError> {
        Occluder::new(cells, n, repeat, 1)
    }

    /// A 2D occluder: `side x side` cells, row-major, `side = n` when `repeat`, else `2n - 1`.
    pub fn square(cells: Vec<f64>, n: usize, repeat: bool) -> Result<Occluder, SceneError> {
        Occluder::new(cells, n, repeat, 2)
    }

    /// The occluder a scene file describes (its `[occluder]` table at `run.n`).
    pub fn from_scene(s: &SceneFile) -> Result<Occluder, SceneError> {
        let (n, repeat) = (s.run.n, s.occluder.repeat);
        if s.geometry.dimension == 2 {
            Occluder::square(mask_2d(s)?, n, repeat)
        } else {
            Occluder::line(mask_1d(s)?, n, repeat)
        }
    }

    /// The cells (row-major in 2D).
    pub fn cells(&self) -> &[f64] {
        &self.cells
    }

    /// The scene's resolution `n`.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Whether the mask repeats with period `n`.
    pub fn repeat(&self) -> bool {
        self.repeat
    }

    /// 1 or 2.
    pub fn dimension(&self) -> u8 {
        self.dimension
    }

    /// Cells per axis: `n` (repeating) or `2n - 1`.
    pub fn side(&self) -> usize {
        if self.repeat {
            self.n
        } else {
            2 * self.n - 1
        }
    }

    /// Cell `c` of a flatland mask extended over `0..2n - 1` (periodically when repeating).
    pub fn cell(&self, c: usize) -> f64 {
        if self.repeat {
            self.cells[c % self.n]
        } else {
            self.cells[c]
        }
    }

    /// Cell `(a, b)` of a 2D mask extended over `(0..2n - 1)^2` (periodically when repeating).
    pub fn cell_2d(&self, a: usize, b: usize) -> f64 {
        let side = self.side();
        if self.repeat {
            self.cells[(a % self.n) * side + b % self.n]
        } else {
            self.cells[a * side + b]
        }
    }

    /// Mean transmissivity of the cells (the `p` of the shot noise `p J`).
    pub fn open_fraction(&self) -> f64 {
        self.cells.iter().sum::<f64>() / self.cells.len() as f64
    }
}

/// The 1D occluder cells: `n` (repeating) or `2n - 1`.
fn mask_1d(s: &SceneFile) -> Result<Vec<f64>, SceneError> {
    let n = s.run.n;
    let o = &s.occluder;
    let len = if o.repeat { n } else { 2 * n - 1 };
    let what = if o.repeat {
        format!("a repeating mask has one period of n = {n} cells")
    } else {
        format!("a non-repeating mask has 2n - 1 = {len} cells")
    };
    let cells: Vec<f64> = match o.kind {
        OccluderKind::Family => {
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
        OccluderKind::Seq | OccluderKind::File => {
            let m = if o.kind == OccluderKind::Seq {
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
        OccluderKind::Edge => (0..len)
            .map(|c| {
                if o.repeat {
                    (c < n.div_ceil(2)) as u8 as f64
                } else {
                    (c < n) as u8 as f64
                }
            })
            .collect(),
        OccluderKind::Pinhole => (0..len)
            .map(|c| {
                if o.repeat {
                    (c == 0) as u8 as f64
                } else {
                    (c == n - 1) as u8 as f64
                }
            })
            .collect(),
        OccluderKind::Box => {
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
        OccluderKind::Open => vec![1.0; len],
        OccluderKind::Random => {
            let mut rng = ChaCha8Rng::seed_from_u64(s.run.seed);
            rng.set_stream(0);
            let p = o.p.unwrap_or(0.5);
            (0..len).map(|_| (rng.random::<f64>() < p) as u8 as f64).collect()
        }
        k @ OccluderKind::Doorway => return Err(err(format!("occluder.kind = \"{k}\" has no 1D form"))),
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
        if t.occluder.kind == OccluderKind::Doorway {
            t.occluder.kind = OccluderKind::Edge;
        }
        mask_1d(&t)
    };
    let cells = match o.kind {
        OccluderKind::Family => {
            let r = oned()?;
            let b: Vec<u8> = r.iter().map(|&x| x as u8).collect();
            crate::families::xor2d::xor_outer(&b, &b)
                .iter()
                .map(|&x| x as f64)
                .collect()
        }
        OccluderKind::File => {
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
        OccluderKind::Random => {
            let mut rng = ChaCha8Rng::seed_from_u64(s.run.seed);
            rng.set_stream(0);
            let p = o.p.unwrap_or(0.5);
            (0..side * side)
                .map(|_| (rng.random::<f64>() < p) as u8 as f64)
                .collect()
        }
        OccluderKind::Edge => {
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
