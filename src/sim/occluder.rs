//! The occluder's cells from a scene file: families, inline sequences, files, edges, pinholes,
//! boxes, random cells, 2D products and doorways (thesis 1.3, 3.17, 3.18). The planner reads the
//! cells; it does not build them.

use super::scene::{SceneError, SceneFile};
use crate::families::Family;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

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
pub fn mask_2d(s: &SceneFile) -> Result<Vec<f64>, SceneError> {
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
