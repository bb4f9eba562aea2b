//! Hexagonal masks (HURA, Finger and Prince 1985) checked on their lattice.
//!
//! A hexagonal mask lives on the triangular lattice of hexagon centres. In axial coordinates
//! `(i, j)` (two lattice directions 60 degrees apart) a uniformly redundant hexagonal array of
//! order `v` labels each cell `l(i, j) = (i + r j) mod v` and opens it according to a sequence
//! `s` of length `v`: `A(i, j) = s[l(i, j)]`. The labelling is a surjective homomorphism of the
//! lattice onto `Z_v`, so the mask's periodic autocorrelation on the lattice is the cyclic
//! autocorrelation of `s`: the mask is flat exactly when `s` is a `(v, k, lambda)` difference set.
//!
//! The rotation by 60 degrees maps `(i, j)` to `(-j, i + j)` and the label `l` to
//! `r i + (r - 1) j`, which equals `r l` for every cell exactly when `r^2 - r + 1 = 0 (mod v)`:
//! such an `r` makes the labelling hexagonal. About a cell of label `t` the rotation by
//! `60 k` degrees maps label `t + m` to `t + r^k m`, so the mask is `6/k`-fold symmetric when
//! `s(t + r^k m) = s(t + m)` for every `m`. (`r` is a primitive sixth root of unity; for the
//! quadratic-residue HURAs of order `v = 3 mod 4`, `r` is a non-residue, so the 60-degree
//! rotation complements the pattern away from the centre and the symmetry is 3-fold.)
//!
//! Input forms: the label sequence `s` with `r` given (`umbra mask check --hex-labels S --hex-r R`),
//! or a rectangular array in axial coordinates with NaN outside the hexagon (the storage used by
//! Python packages), where `(v, r)` is found: every prime `v` up to the number of cells with a root
//! of `r^2 - r + 1` is tried, and the first labelling that every cell agrees with and that uses
//! every label is kept.

use super::MaskError;
use crate::exact::diffset::{flatness_1d, Flatness1D};
use crate::numtheory::is_prime;
use serde::Serialize;

/// The largest order searched for a hexagonal labelling of an array.
pub const MAX_ORDER: u64 = 20_000;

/// A hexagonal mask on its lattice.
#[derive(Debug, Clone, Serialize, PartialEq, Eq)]
pub struct HexReport {
    /// Order `v` (length of the label sequence).
    pub v: u64,
    /// Multiplier `r` of the labelling `l = (i + r j) mod v`.
    pub r: u64,
    /// Whether `r^2 - r + 1 = 0 (mod v)`: the labelling has the lattice's 6-fold symmetry.
    pub hexagonal_labelling: bool,
    /// Rotational symmetry order (6, 3, 2 or 1) about the best centre.
    pub symmetry_order: u32,
    /// The label `t` of the symmetry centre (when the order exceeds 1).
    pub symmetry_centre_label: Option<u64>,
    /// Whether the 60-degree rotation about that centre complements every cell but the centre.
    pub antisymmetric_60: bool,
    /// The label sequence `s`, as a string of 0/1.
    pub labels: String,
    /// Cells of the given patch (support only); `None` for a label sequence.
    pub cells: Option<u64>,
    /// Open cells of the patch.
    pub open_cells: Option<u64>,
    /// Exact flatness of `s`, which is the mask's flatness on its lattice.
    pub flatness: Flatness1D,
}

/// `(order, centre label, antisymmetric at 60 degrees)`; labels up to 5000 are searched.
fn symmetry(s: &[u8], r: u64) -> (u32, Option<u64>, bool) {
    let v = s.len() as u64;
    if v > 5000 {
        return (1, None, false);
    }
    let at = |t: u64, m: u64| s[((t + m) % v) as usize];
    let invariant = |t: u64, mult: u64| (0..v).all(|m| at(t, mult * m % v) == at(t, m));
    for (k, order) in [(1u32, 6u32), (2, 3), (3, 2)] {
        let mult = (0..k).fold(1u64, |acc, _| acc * r % v);
        if let Some(t) = (0..v).find(|&t| invariant(t, mult)) {
            let anti = order < 6 && (1..v).all(|m| at(t, r * m % v) != at(t, m));
            return (order, Some(t), anti);
        }
    }
    (1, None, false)
}

/// Check a label sequence with multiplier `r`.
pub fn check_labels(s: &[u8], r: u64) -> Result<HexReport, MaskError> {
    let v = s.len() as u64;
    if v < 2 {
        return Err(MaskError::TooSmall);
    }
    if r >= v {
        return Err(MaskError::Shape(format!(
            "--hex-r {r} must be below the order v = {v} (the label sequence's length)"
        )));
    }
    let hexagonal = (r * r + 1) % v == r % v;
    let (order, centre, anti) = if hexagonal { symmetry(s, r) } else { (1, None, false) };
    Ok(HexReport {
        v,
        r,
        hexagonal_labelling: hexagonal,
        symmetry_order: order,
        symmetry_centre_label: centre,
        antisymmetric_60: anti,
        labels: s.iter().map(|&b| if b == 1 { '1' } else { '0' }).collect(),
        cells: None,
        open_cells: None,
        flatness: flatness_1d(s),
    })
}

/// The roots of `r^2 - r + 1 = 0 (mod v)`, by search (v is at most [`MAX_ORDER`]).
fn hex_roots(v: u64) -> Vec<u64> {
    (0..v).filter(|&r| (r * r + 1) % v == r % v).collect()
}

/// Find the hexagonal labelling of a patch in axial coordinates: `cells[i * cols + j]` with
/// `support` marking the cells of the patch. Returns the report, or `None` when no labelling
/// fits (the reason is then the caller's to state).
pub fn find_labelling(cells: &[u8], support: &[bool], rows: usize, cols: usize) -> Option<HexReport> {
    let pts: Vec<(u64, u64, u8)> = (0..rows * cols)
        .filter(|&k| support[k])
        .map(|k| ((k / cols) as u64, (k % cols) as u64, cells[k]))
        .collect();
    let count = pts.len() as u64;
    let open = pts.iter().filter(|p| p.2 == 1).count() as u64;
    for v in 2..=count.min(MAX_ORDER) {
        if !is_prime(v) {
            continue;
        }
        'roots: for r in hex_roots(v) {
            let mut s = vec![2u8; v as usize];
            for &(i, j, a) in &pts {
                let l = ((i + r * j) % v) as usize;
                if s[l] == 2 {
                    s[l] = a;
                } else if s[l] != a {
                    continue 'roots;
                }
            }
            if s.contains(&2) {
                continue;
            }
            let mut rep = check_labels(&s, r).expect("r < v");
            rep.cells = Some(count);
            rep.open_cells = Some(open);
            return Some(rep);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A HURA patch of radius `rad` in axial coordinates, closed on the nonzero squares mod v.
    fn hura_patch(v: u64, r: u64, rad: usize) -> (Vec<u8>, Vec<bool>, usize) {
        let d = 2 * rad + 1;
        let squares: Vec<u64> = (1..v).map(|x| x * x % v).collect();
        let mut cells = vec![0u8; d * d];
        let mut support = vec![false; d * d];
        for i in 0..d {
            for j in 0..d {
                if i + j >= rad && i + j <= 3 * rad {
                    let l = ((i as i64 - rad as i64) + r as i64 * (j as i64 - rad as i64)).rem_euclid(v as i64) as u64;
                    cells[i * d + j] = u8::from(!squares.contains(&l));
                    support[i * d + j] = true;
                }
            }
        }
        (cells, support, d)
    }

    #[test]
    fn a_hura_patch_is_found_on_its_lattice() {
        // v = 19 = 12 + 7, r = 8: 64 - 8 + 1 = 57 = 3 * 19.
        let (cells, support, d) = hura_patch(19, 8, 4);
        let rep = find_labelling(&cells, &support, d, d).unwrap();
        assert_eq!(rep.v, 19);
        assert!(rep.hexagonal_labelling);
        assert_eq!(rep.flatness.difference_set, Some((19, 10, 5)));
        // r = 8 is a non-residue mod 19: 3-fold symmetric, complemented by the 60-degree turn.
        assert_eq!((rep.symmetry_order, rep.antisymmetric_60), (3, true));
    }

    #[test]
    fn a_label_sequence_is_checked() {
        let s: Vec<u8> = (0..7u64).map(|l| u8::from([1u64, 2, 4].contains(&l))).collect();
        let rep = check_labels(&s, 3).unwrap();
        assert!(rep.hexagonal_labelling);
        assert_eq!(rep.flatness.difference_set, Some((7, 3, 1)));
        assert!(!check_labels(&s, 2).unwrap().hexagonal_labelling);
    }
}
