//! Modified uniformly redundant arrays (Gottesman and Fenimore 1989) and their
//! decoding arrays, for checking masks that claim to be URA/MURA.
//!
//! 1D MURA of prime length `p`: `a_0 = 0`, `a_i = 1` iff `i` is a quadratic residue.
//! 2D MURA of prime side `p`: `A[0][j] = 0`; `A[i][0] = 1` for `i != 0`; otherwise
//! `A[i][j] = 1` iff `(i/p)(j/p) = 1`. Decoder: `G = 2A - 1` except `G[0][0] = +1`.

use crate::numtheory::jacobi;

/// The 1D MURA of prime length `p`.
pub fn mura_1d(p: u64) -> Vec<u8> {
    (0..p)
        .map(|i| u8::from(i != 0 && jacobi(i, p).unwrap_or(0) == 1))
        .collect()
}

/// The 2D MURA of prime side `p`, row-major.
pub fn mura_2d(p: u64) -> Vec<u8> {
    let chi = |x: u64| jacobi(x, p).unwrap_or(0);
    let mut out = Vec::with_capacity((p * p) as usize);
    for i in 0..p {
        for j in 0..p {
            let v = if i == 0 {
                0
            } else if j == 0 {
                1
            } else {
                u8::from(chi(i) * chi(j) == 1)
            };
            out.push(v);
        }
    }
    out
}
