//! Structure recognised in a mask before it is judged: degenerate masks, tilings (mosaics) of a
//! smaller base period, and separable (rank-1) masks.
//!
//! A mask made by tiling a base pattern `k x l` times is not a new pattern: its periodic
//! autocorrelation on the full array repeats the base's, and every frequency that is not a
//! multiple of `(k, l)` has `A_hat = 0`, so its circulant is singular. The meaningful checks are
//! those of the base, which is what is reported. The same holds for the common mosaic of
//! `2p - 1` cells per side (a base of `p` extended cyclically by `p - 1`), which is periodic with
//! period `p` without the period dividing the side.
//!
//! A separable mask is an outer product, `A = x y^T` with 0/1 factors (the pseudo-noise product
//! array), or `2A - 1 = s t^T` with `+-1` factors (the XNOR product of the thesis 3.17.2; XOR is
//! its complement). Its spectrum is the product of the factors' spectra, and each factor is
//! checked as a 1D mask.

use super::Mask;
use serde::Serialize;

/// A degenerate mask, named; such masks are never called perfect or flat.
pub fn degenerate(mask: &Mask) -> Option<&'static str> {
    let n = mask.cells.len();
    match mask.cells.iter().filter(|&&x| x == 1).count() {
        0 => Some("all cells closed: no light reaches the sensor"),
        w if w == n => Some("all cells open: every AC frequency is zero and the circulant is singular"),
        1 => Some("a single open cell: a pinhole, trivially flat (|A_hat|^2 = 1 everywhere)"),
        w if w + 1 == n => Some("a single closed cell: trivially flat (|A_hat|^2 = 1 off DC), almost no modulation"),
        _ => None,
    }
}

/// A mask that repeats a smaller base period.
#[derive(Debug, Clone, Serialize, PartialEq, Eq)]
pub struct Tiling {
    /// Base period `(rows, cols)`.
    pub base: (usize, usize),
    /// Number of periods along each axis, as a decimal string when a mosaic does not close
    /// (`"1.92"`), otherwise the integer.
    pub repeats: (String, String),
    /// Whether the base tiles the array exactly (the period divides both sides).
    pub exact: bool,
}

/// The smallest period along rows: the least `p < rows` with `row(i) = row(i + p)` for every
/// `i + p < rows`, among divisors of `rows` (exact tilings) or, for mosaics, `p <= (rows + 1)/2`.
fn period(n: usize, same: impl Fn(usize, usize) -> bool) -> (usize, bool) {
    let fits = |p: usize| (0..n - p).all(|i| same(i, i + p));
    for p in 1..n {
        let divides = n % p == 0;
        if !divides && 2 * p > n + 1 {
            continue;
        }
        if fits(p) {
            // A divisor period is an exact tiling only if it also wraps around.
            return (p, divides);
        }
    }
    (n, true)
}

fn repeats(n: usize, p: usize) -> String {
    if n % p == 0 {
        (n / p).to_string()
    } else {
        format!("{:.3}", n as f64 / p as f64)
    }
}

/// The base period of a tiled or mosaicked mask, or `None` if the mask does not repeat.
pub fn tiling(mask: &Mask) -> Option<Tiling> {
    let (r, c) = (mask.rows, mask.cols);
    let row = |i: usize| &mask.cells[i * c..(i + 1) * c];
    let (pr, er) = period(r, |i, j| row(i) == row(j));
    let (pc, ec) = period(c, |a, b| (0..r).all(|i| mask.cells[i * c + a] == mask.cells[i * c + b]));
    if (pr, pc) == (r, c) {
        return None;
    }
    Some(Tiling {
        base: (pr, pc),
        repeats: (repeats(r, pr), repeats(c, pc)),
        exact: er && ec,
    })
}

/// The base period cut from the top-left corner.
pub fn base_of(mask: &Mask, t: &Tiling) -> Mask {
    let (pr, pc) = t.base;
    let cells = (0..pr)
        .flat_map(|i| (0..pc).map(move |j| (i, j)))
        .map(|(i, j)| mask.cells[i * mask.cols + j])
        .collect();
    Mask {
        rows: pr,
        cols: pc,
        cells,
    }
}

/// How a separable mask factors.
#[derive(Debug, Clone, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum SeparableKind {
    /// `A = x y^T` with 0/1 factors (AND product).
    Product,
    /// `2A - 1 = s t^T` with `s = 2x - 1`, `t = 2y - 1`: `A = 1` where `x_i = y_j` (XNOR).
    Xnor,
}

/// A separable (rank-1) mask with its 0/1 factors.
#[derive(Debug, Clone, Serialize, PartialEq, Eq)]
pub struct Separable {
    /// How it factors.
    pub kind: SeparableKind,
    /// The row factor `x` (length `rows`).
    pub x: Vec<u8>,
    /// The column factor `y` (length `cols`).
    pub y: Vec<u8>,
}

/// Recognise a 2D mask that is an AND or XNOR outer product of two 0/1 sequences, each with both
/// values present (a factor that is constant is an extrusion, reported as a tiling instead).
pub fn separable(mask: &Mask) -> Option<Separable> {
    let (r, c) = (mask.rows, mask.cols);
    if r < 2 || c < 2 {
        return None;
    }
    let row = |i: usize| &mask.cells[i * c..(i + 1) * c];
    let nonconstant = |v: &[u8]| v.contains(&0) && v.contains(&1);
    // AND: every nonzero row equals one pattern y.
    if let Some(first) = (0..r).find(|&i| row(i).contains(&1)) {
        let y = row(first).to_vec();
        if (0..r).all(|i| !row(i).contains(&1) || row(i) == y.as_slice()) {
            let x: Vec<u8> = (0..r).map(|i| u8::from(row(i).contains(&1))).collect();
            if nonconstant(&x) && nonconstant(&y) {
                return Some(Separable {
                    kind: SeparableKind::Product,
                    x,
                    y,
                });
            }
        }
    }
    // XNOR: every row equals row 0 or its complement.
    let y = row(0).to_vec();
    let comp: Vec<u8> = y.iter().map(|&b| 1 - b).collect();
    let mut x = Vec::with_capacity(r);
    for i in 0..r {
        if row(i) == y.as_slice() {
            x.push(1);
        } else if row(i) == comp.as_slice() {
            x.push(0);
        } else {
            return None;
        }
    }
    (nonconstant(&x) && nonconstant(&y)).then_some(Separable {
        kind: SeparableKind::Xnor,
        x,
        y,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tile(base: &[u8], br: usize, bc: usize, r: usize, c: usize) -> Mask {
        let cells = (0..r)
            .flat_map(|i| (0..c).map(move |j| base[(i % br) * bc + j % bc]))
            .collect();
        Mask::new(r, c, cells).unwrap()
    }

    #[test]
    fn tilings_and_mosaics_are_found() {
        let base = crate::families::mura::mura_2d(5);
        let t = tiling(&tile(&base, 5, 5, 10, 10)).unwrap();
        assert_eq!((t.base, t.exact), ((5, 5), true));
        let m = tiling(&tile(&base, 5, 5, 9, 9)).unwrap();
        assert_eq!((m.base, m.exact), ((5, 5), false));
        assert!(tiling(&Mask::new(5, 5, base).unwrap()).is_none());
    }

    #[test]
    fn products_are_separable() {
        let x = [1u8, 1, 0, 1, 0, 0, 0];
        let y = [0u8, 1, 1, 0, 1];
        let and: Vec<u8> = x.iter().flat_map(|&a| y.iter().map(move |&b| a & b)).collect();
        let s = separable(&Mask::new(7, 5, and).unwrap()).unwrap();
        assert_eq!(
            (s.kind, s.x.as_slice(), s.y.as_slice()),
            (SeparableKind::Product, &x[..], &y[..])
        );
        let xnor: Vec<u8> = x
            .iter()
            .flat_map(|&a| y.iter().map(move |&b| u8::from(a == b)))
            .collect();
        let s = separable(&Mask::new(7, 5, xnor).unwrap()).unwrap();
        assert_eq!(s.kind, SeparableKind::Xnor);
        assert!(separable(&Mask::new(5, 5, crate::families::mura::mura_2d(5)).unwrap()).is_none());
    }
}
