//! Twin-prime difference sets (Stanton-Sprott 1958, Whiteman 1962), thesis 3.2.2.
//!
//! For primes `p` and `q = p + 2`, `v = pq`, identify `Z_v` with `Z_p x Z_q`.
//! `D = { x : x = 0 mod q } u { x : x != 0 mod p, x != 0 mod q, (x/p)(x/q) = 1 }`
//! is a `(v, (v-1)/2, (v-3)/4)` difference set; its complement has weight `(v+1)/2`.

use crate::numtheory::{is_prime, jacobi};
use std::collections::BTreeMap;

/// `Some({p, q})` if `n = p(p+2)` with both prime.
pub fn condition(n: u64) -> Option<BTreeMap<String, u64>> {
    // p^2 + 2p = n  =>  p = sqrt(n + 1) - 1
    let r = ((n + 1) as f64).sqrt().round() as u64;
    if r < 2 || r * r != n + 1 {
        return None;
    }
    let p = r - 1;
    (is_prime(p) && is_prime(p + 2)).then(|| BTreeMap::from([("p".into(), p), ("q".into(), p + 2)]))
}

/// Every `p(p+2) < below` with both prime.
pub fn all_below(below: u64) -> Vec<u64> {
    (2u64..)
        .map(|p| p * (p + 2))
        .take_while(|&n| n < below)
        .filter(|&n| condition(n).is_some())
        .collect()
}

/// The twin-prime set for `p, p + 2` (complemented when `complement`).
pub fn build(p: u64, complement: bool) -> Vec<u8> {
    let q = p + 2;
    let v = p * q;
    (0..v)
        .map(|x| {
            let (g, h) = (x % p, x % q);
            let inside = h == 0 || (g != 0 && jacobi(g, p).unwrap_or(0) * jacobi(h, q).unwrap_or(0) == 1);
            u8::from(inside != complement)
        })
        .collect()
}

/// The twin-prime set as a `p x (p + 2)` array (row-major): cell `(i, j)` holds the element
/// `x` of `Z_pq` with `x = i mod p`, `x = j mod q` (the Chinese remainder isomorphism
/// `Z_pq = Z_p x Z_q`). The 2D periodic autocorrelation is the 1D one read through the
/// isomorphism, so the array is a 2D difference set: the URA of Fenimore and Cannon (1978) up
/// to the cell `(0, 0)`, which the difference set includes.
pub fn build_2d(p: u64, complement: bool) -> Vec<u8> {
    let q = p + 2;
    let seq = build(p, complement);
    let v = p * q;
    let mut out = vec![0u8; v as usize];
    for x in 0..v {
        let (i, j) = (x % p, x % q);
        out[(i * q + j) as usize] = seq[x as usize];
    }
    out
}
