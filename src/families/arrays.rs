//! Coded-aperture arrays built from the sequence families, for `umbra construct`:
//!
//! | name | argument | array | property |
//! |---|---|---|---|
//! | `mura` | prime `p = 1 mod 4` | `1 x p` | MURA (Gottesman and Fenimore 1989): `a_0 = 0`, `a_i = 1` iff `i` is a square; perfect with the MURA decoder |
//! | `mura-2d` | prime `p` | `p x p` | 2D MURA; perfect with the MURA decoder |
//! | `ura-2d` | `p` with `p`, `p + 2` prime | `p x (p + 2)` | twin-prime URA (Fenimore and Cannon 1978): a 2D difference set |
//! | `xor` | `FAM:N,FAM:M` | `N x M` | `a_i xor b_j` of two flat sequences (thesis 3.17.2): four-level spectrum |
//! | `xnor` | `FAM:N,FAM:M` | `N x M` | `1 - (a_i xor b_j)`, the complement |

use super::{mura, twin_prime, xor2d, Family, FamilyError, ALL_FAMILIES};
use crate::numtheory::is_prime;
use serde::Serialize;

/// The array family names, in listing order.
pub const ARRAY_FAMILIES: [&str; 5] = ["mura", "mura-2d", "ura-2d", "xor", "xnor"];

/// A constructed array with its provenance.
#[derive(Debug, Clone, Serialize)]
pub struct ArrayConstruction {
    /// Family name.
    pub family: String,
    /// The argument it was built from.
    pub argument: String,
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// What the construction promises (to be checked with `umbra mask check`, not trusted).
    pub claim: String,
    /// Cells, row-major.
    pub cells: Vec<u8>,
}

fn prime_arg(arg: &str, what: &str) -> Result<u64, FamilyError> {
    let p: u64 = arg
        .parse()
        .map_err(|_| FamilyError::Argument(format!("{what}: expected a whole number, got {arg:?}")))?;
    if !is_prime(p) {
        return Err(FamilyError::Argument(format!("{what}: {p} is not prime")));
    }
    Ok(p)
}

fn sequence(spec: &str) -> Result<(Family, u64, Vec<u8>), FamilyError> {
    let (name, n) = spec
        .split_once(':')
        .ok_or_else(|| FamilyError::Argument(format!("{spec:?}: expected FAMILY:N, e.g. paley:7")))?;
    let fam = Family::parse(name).ok_or_else(|| {
        FamilyError::Argument(format!(
            "unknown family {name:?}; known: {}",
            ALL_FAMILIES.iter().map(|f| f.name()).collect::<Vec<_>>().join(", ")
        ))
    })?;
    let n: u64 = n
        .parse()
        .map_err(|_| FamilyError::Argument(format!("{spec:?}: the length after ':' must be a whole number")))?;
    if n > 1 << 12 {
        return Err(FamilyError::Argument(format!(
            "{spec:?}: each factor of a 2D product is at most 4096 long"
        )));
    }
    let c = fam.construct(n)?;
    Ok((fam, n, c.seq))
}

/// Build an array family at an argument; the error names what would be accepted.
pub fn construct_array(family: &str, arg: &str) -> Result<ArrayConstruction, FamilyError> {
    let build = |rows: usize, cols: usize, claim: String, cells: Vec<u8>| ArrayConstruction {
        family: family.to_string(),
        argument: arg.to_string(),
        rows,
        cols,
        claim,
        cells,
    };
    match family {
        "mura" => {
            let p = prime_arg(arg, "mura")?;
            if p % 4 != 1 {
                return Err(FamilyError::Argument(format!(
                    "mura: p = {p} is not 1 mod 4 (for p = 3 mod 4 the residues are the Paley difference set: use paley)"
                )));
            }
            Ok(build(1, p as usize, "perfect MURA decoding".into(), mura::mura_1d(p)))
        }
        "mura-2d" => {
            let p = prime_arg(arg, "mura-2d")?;
            if p == 2 {
                return Err(FamilyError::Argument(
                    "mura-2d: p = 2 has no quadratic character; give an odd prime".into(),
                ));
            }
            if p > 4093 {
                return Err(FamilyError::Argument(format!(
                    "mura-2d: p = {p} gives more than 4096 x 4096 cells"
                )));
            }
            Ok(build(
                p as usize,
                p as usize,
                "perfect MURA decoding".into(),
                mura::mura_2d(p),
            ))
        }
        "ura-2d" => {
            let p = prime_arg(arg, "ura-2d")?;
            if !is_prime(p + 2) {
                return Err(FamilyError::Argument(format!(
                    "ura-2d: p + 2 = {} is not prime (twin primes are needed)",
                    p + 2
                )));
            }
            if p > 4093 {
                return Err(FamilyError::Argument(format!(
                    "ura-2d: p = {p} gives more than 4096 x 4096 cells"
                )));
            }
            let v = p * (p + 2);
            Ok(build(
                p as usize,
                (p + 2) as usize,
                format!("2D ({v}, {}, {}) difference set", (v - 1) / 2, (v - 3) / 4),
                twin_prime::build_2d(p, false),
            ))
        }
        "xor" | "xnor" => {
            let (a, b) = arg.split_once(',').ok_or_else(|| {
                FamilyError::Argument(format!("{family}: expected FAMILY:N,FAMILY:M, e.g. paley:7,singer:15"))
            })?;
            let (fa, na, sa) = sequence(a)?;
            let (fb, nb, sb) = sequence(b)?;
            let mut cells = xor2d::xor_outer(&sa, &sb);
            if family == "xnor" {
                cells.iter_mut().for_each(|c| *c = 1 - *c);
            }
            Ok(build(
                na as usize,
                nb as usize,
                format!("four-level spectrum ({} of {} and {})", family, fa.name(), fb.name()),
                cells,
            ))
        }
        _ => Err(FamilyError::Argument(format!(
            "unknown family {family:?}; sequence families: {}; arrays: {}",
            ALL_FAMILIES.iter().map(|f| f.name()).collect::<Vec<_>>().join(", "),
            ARRAY_FAMILIES.join(", ")
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arguments_are_checked() {
        assert!(construct_array("mura", "13").is_ok());
        assert!(construct_array("mura", "7")
            .unwrap_err()
            .to_string()
            .contains("1 mod 4"));
        assert!(construct_array("mura-2d", "12")
            .unwrap_err()
            .to_string()
            .contains("not prime"));
        assert!(construct_array("ura-2d", "7")
            .unwrap_err()
            .to_string()
            .contains("p + 2"));
        assert!(construct_array("xor", "paley:7")
            .unwrap_err()
            .to_string()
            .contains("FAMILY:N,FAMILY:M"));
        let x = construct_array("xor", "paley:7,singer:15").unwrap();
        assert_eq!((x.rows, x.cols, x.cells.len()), (7, 15, 105));
    }
}
