//! Singer difference sets of length `2^m - 1` from m-sequences (thesis 3.2.2).
//!
//! A primitive polynomial `f` of degree `m` over GF(2) drives a linear feedback
//! shift register whose output has period `2^m - 1` and weight `2^(m-1)`; its
//! ones form a `(2^m - 1, 2^(m-1), 2^(m-2))` difference set. The primitive
//! polynomial is found here by testing the multiplicative order of `x` modulo `f`.

use crate::numtheory::factorize;
use std::collections::BTreeMap;

/// `a * b mod f` in GF(2)[x], polynomials as bit masks, `deg f = m <= 40`.
fn mulmod_gf2(mut a: u64, mut b: u64, f: u64, m: u32) -> u64 {
    let mut r = 0u64;
    let top = 1u64 << m;
    while b != 0 {
        if b & 1 == 1 {
            r ^= a;
        }
        b >>= 1;
        a <<= 1;
        if a & top != 0 {
            a ^= f;
        }
    }
    r
}

fn powmod_gf2(base: u64, mut e: u64, f: u64, m: u32) -> u64 {
    let mut r = 1u64;
    let mut b = base;
    while e > 0 {
        if e & 1 == 1 {
            r = mulmod_gf2(r, b, f, m);
        }
        b = mulmod_gf2(b, b, f, m);
        e >>= 1;
    }
    r
}

/// Whether `f` (bit mask including the `x^m` term) is primitive of degree `m`:
/// `f(0) = 1` and `x` has multiplicative order exactly `2^m - 1` modulo `f`.
pub fn is_primitive_gf2(f: u64, m: u32) -> bool {
    if f & 1 == 0 || f >> m != 1 {
        return false;
    }
    let order = (1u64 << m) - 1;
    if powmod_gf2(2, order, f, m) != 1 {
        return false;
    }
    factorize(order)
        .iter()
        .all(|&(q, _)| powmod_gf2(2, order / q, f, m) != 1)
}

/// The lexicographically smallest primitive polynomial of degree `m`.
pub fn primitive_polynomial(m: u32) -> u64 {
    ((1u64 << m) + 1..(1u64 << (m + 1)))
        .step_by(2)
        .find(|&f| is_primitive_gf2(f, m))
        .expect("primitive polynomials exist in every degree")
}

/// `Some({m, polynomial})` if `n = 2^m - 1`, `2 <= m <= 40`.
pub fn condition(n: u64) -> Option<BTreeMap<String, u64>> {
    let m = (n + 1).trailing_zeros();
    ((n + 1).is_power_of_two() && (2..=40).contains(&m))
        .then(|| BTreeMap::from([("m".into(), m as u64), ("polynomial".into(), primitive_polynomial(m))]))
}

/// One period of the m-sequence of `f`: `s_{t+m} = sum_{i<m} f_i s_{t+i}`, start state `1 0 ... 0`.
pub fn build(m: u32, f: u64) -> Vec<u8> {
    let n = (1usize << m) - 1;
    let mut s = vec![0u8; n + m as usize];
    s[0] = 1;
    for t in 0..n {
        let mut bit = 0u8;
        for i in 0..m as usize {
            if f >> i & 1 == 1 {
                bit ^= s[t + i];
            }
        }
        s[t + m as usize] = bit;
    }
    s.truncate(n);
    s
}
