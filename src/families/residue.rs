//! Residue-class constructions modulo a prime: Paley (quadratic), Hall (sextic),
//! Chowla and Lehmer (quartic, octic). Thesis 3.2.2 and 3.9.

use super::Family;
use crate::numtheory::{is_prime, jacobi, pow_mod, CyclotomicClasses};
use std::collections::BTreeMap;

fn isqrt(n: u64) -> u64 {
    let mut r = (n as f64).sqrt() as u64;
    while r * r > n {
        r -= 1;
    }
    while (r + 1) * (r + 1) <= n {
        r += 1;
    }
    r
}

/// `Some(x)` with `n = mult * x^2 + add`, `x >= 1`, if one exists.
fn solve_form(n: u64, mult: u64, add: u64) -> Option<u64> {
    if n <= add || (n - add) % mult != 0 {
        return None;
    }
    let q = (n - add) / mult;
    let x = isqrt(q);
    (x >= 1 && x * x == q).then_some(x)
}

fn one(key: &str, v: u64) -> BTreeMap<String, u64> {
    BTreeMap::from([(key.to_string(), v)])
}

/// Paley condition: `n` prime, `n = 3 mod 4`.
pub fn paley_condition(n: u64) -> Option<BTreeMap<String, u64>> {
    (n % 4 == 3 && is_prime(n)).then(|| one("p", n))
}

/// Hall condition: `n = 4x^2 + 27` prime.
pub fn hall_condition(n: u64) -> Option<BTreeMap<String, u64>> {
    let x = solve_form(n, 4, 27)?;
    is_prime(n).then(|| BTreeMap::from([("p".into(), n), ("x".into(), x)]))
}

/// Chowla condition: `n = 4x^2 + 1` prime with `x` odd.
pub fn chowla_condition(n: u64) -> Option<BTreeMap<String, u64>> {
    let x = solve_form(n, 4, 1)?;
    (x % 2 == 1 && is_prime(n)).then(|| BTreeMap::from([("p".into(), n), ("x".into(), x)]))
}

/// Lehmer quartic-plus-0 condition: `n = 4x^2 + 9` prime with `x` odd.
pub fn lehmer_quartic_condition(n: u64) -> Option<BTreeMap<String, u64>> {
    let x = solve_form(n, 4, 9)?;
    (x % 2 == 1 && is_prime(n)).then(|| BTreeMap::from([("p".into(), n), ("x".into(), x)]))
}

/// Lehmer octic condition: `n = 8a^2 + 1 = 64b^2 + 9` prime, `a, b` odd.
pub fn octic_condition(n: u64) -> Option<BTreeMap<String, u64>> {
    let a = solve_form(n, 8, 1)?;
    let b = solve_form(n, 64, 9)?;
    (a % 2 == 1 && b % 2 == 1 && is_prime(n))
        .then(|| BTreeMap::from([("p".into(), n), ("a".into(), a), ("b".into(), b)]))
}

/// Lehmer octic-plus-0 condition: `n = 8a^2 + 49 = 64b^2 + 441` prime, `a` odd, `b` even.
pub fn octic_zero_condition(n: u64) -> Option<BTreeMap<String, u64>> {
    let a = solve_form(n, 8, 49)?;
    let b = solve_form(n, 64, 441)?;
    (a % 2 == 1 && b % 2 == 0 && is_prime(n))
        .then(|| BTreeMap::from([("p".into(), n), ("a".into(), a), ("b".into(), b)]))
}

/// Numbers of the family's quadratic form below `below` (to be filtered by the condition).
pub fn form_candidates(f: Family, below: u64) -> Vec<u64> {
    let (mult, add) = match f {
        Family::HallSextic => (4, 27),
        Family::ChowlaQuartic => (4, 1),
        Family::LehmerQuarticZero => (4, 9),
        Family::LehmerOctic => (8, 1),
        Family::LehmerOcticZero => (8, 49),
        _ => return Vec::new(),
    };
    (1u64..)
        .map(|x| mult * x * x + add)
        .take_while(|&n| n < below)
        .collect()
}

/// Paley sequence: `a_i = 1` iff `i` is a nonzero quadratic residue mod `p`
/// (and `a_0 = 1` when `with_zero`). Uses the Jacobi symbol (reciprocity), which
/// equals the Legendre symbol for the prime `p`.
pub fn paley(p: u64, with_zero: bool) -> Vec<u8> {
    (0..p)
        .map(|i| {
            if i == 0 {
                u8::from(with_zero)
            } else {
                u8::from(jacobi(i, p).unwrap_or(0) == 1)
            }
        })
        .collect()
}

/// Paley sequence from Euler's criterion `i^((p-1)/2) = 1 mod p` (thesis 3.2.2), an
/// independent computation used to check [`paley`].
pub fn paley_by_euler(p: u64, with_zero: bool) -> Vec<u8> {
    (0..p)
        .map(|i| {
            if i == 0 {
                u8::from(with_zero)
            } else {
                u8::from(pow_mod(i, (p - 1) / 2, p) == 1)
            }
        })
        .collect()
}

/// Paley sequence as the set of squares `{ x^2 mod p }`: a third, direct computation.
pub fn paley_by_squares(p: u64, with_zero: bool) -> Vec<u8> {
    let mut s = vec![0u8; p as usize];
    for x in 1..p {
        s[((x as u128 * x as u128) % p as u128) as usize] = 1;
    }
    s[0] = u8::from(with_zero);
    s
}

/// Indicator of the nonzero `e`-th power residues mod `p` (cyclotomic class
/// `C_0` of order `e`), plus 0 when `with_zero`.
pub fn power_residues(p: u64, e: u64, with_zero: bool) -> Vec<u8> {
    match CyclotomicClasses::with_smallest_root(p, e) {
        Ok(c) => c.union_indicator(&[0], with_zero),
        Err(_) => vec![0; p as usize],
    }
}

/// Hall's sextic residue difference set for `p = 4x^2 + 27`, in complement form.
///
/// With a primitive root `g` chosen so that 3 lies in the sextic class `C_1`,
/// `D = C_0 u C_1 u C_3` is a `(p, (p-1)/2, (p-3)/4)` difference set (Hall 1956);
/// its complement (which contains 0) has weight `(p+1)/2`.
pub fn hall_sextic(p: u64) -> Vec<u8> {
    let root = (2..p).find(|&g| is_primitive(g, p) && crate::numtheory::cyclotomic_class_index(3, p, g, 6) == Some(1));
    match root.and_then(|g| CyclotomicClasses::new(p, 6, g).ok()) {
        Some(c) => c.union_indicator(&[0, 1, 3], false).iter().map(|&b| 1 - b).collect(),
        None => vec![0; p as usize],
    }
}

fn is_primitive(g: u64, p: u64) -> bool {
    crate::numtheory::factorize(p - 1)
        .iter()
        .all(|&(q, _)| crate::numtheory::pow_mod(g, (p - 1) / q, p) != 1)
}
