//! Exact spectral flatness of sequences of roots of unity (thesis 3.22).
//!
//! A sequence `d_k = zeta^(e_k)`, `zeta = exp(2 pi i / N)`, has periodic
//! autocorrelation `R(u) = sum_k zeta^(e_k - e_(k+u))`, an element of `Z[zeta]`.
//! `R(u) = 0` exactly iff the integer polynomial `sum_t c_t x^t` (with `c_t` the
//! number of `k` with `e_k - e_(k+u) = t mod N`) is divisible by the cyclotomic
//! polynomial `Phi_N`. If `R(u) = 0` for every `u != 0` then `|d_hat_j|^2 = n` for
//! all `j`, so the unimodular circulant has `|det|^2 = n^n`: Hadamard's bound for
//! matrices with entries of modulus at most 1, attained.

use std::collections::HashMap;

/// Integer polynomial, coefficient `i` at index `i`.
type Poly = Vec<i128>;

fn trim(mut p: Poly) -> Poly {
    while p.len() > 1 && *p.last().unwrap() == 0 {
        p.pop();
    }
    p
}

/// Exact division of `a` by the monic `b` (panics if `b` is not monic; the remainder must be zero).
fn div_exact(a: &Poly, b: &Poly) -> Poly {
    let mut r = a.clone();
    let db = b.len() - 1;
    assert_eq!(*b.last().unwrap(), 1);
    if r.len() <= db {
        return vec![0];
    }
    let mut q = vec![0i128; r.len() - db];
    for i in (0..q.len()).rev() {
        let c = r[i + db];
        q[i] = c;
        if c != 0 {
            for (j, &bj) in b.iter().enumerate() {
                r[i + j] -= c * bj;
            }
        }
    }
    debug_assert!(r.iter().all(|&x| x == 0));
    trim(q)
}

/// Remainder of `a` modulo the monic `b`.
pub fn rem_monic(a: &[i128], b: &[i128]) -> Vec<i128> {
    let mut r = a.to_vec();
    let db = b.len() - 1;
    if r.len() > db {
        for i in (db..r.len()).rev() {
            let c = r[i];
            if c != 0 {
                for (j, &bj) in b.iter().enumerate() {
                    r[i - db + j] -= c * bj;
                }
            }
        }
        r.truncate(db);
    }
    r
}

/// The cyclotomic polynomials `Phi_d` for every `d | N`, computed exactly from
/// `x^d - 1 = prod_{e | d} Phi_e(x)`.
pub fn cyclotomic(n: u64) -> Vec<i128> {
    let mut memo: HashMap<u64, Poly> = HashMap::new();
    cyclo_rec(n, &mut memo)
}

fn cyclo_rec(n: u64, memo: &mut HashMap<u64, Poly>) -> Poly {
    if let Some(p) = memo.get(&n) {
        return p.clone();
    }
    let mut num: Poly = vec![0; n as usize + 1];
    num[0] = -1;
    num[n as usize] = 1;
    for d in 1..n {
        if n % d == 0 {
            let phi = cyclo_rec(d, memo);
            num = div_exact(&num, &phi);
        }
    }
    memo.insert(n, num.clone());
    num
}

/// Outcome of the exact flatness test.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PhaseFlatness {
    /// `R(u) = 0` for every `u != 0`: `|d_hat_j|^2 = n` for all `j`.
    Flat,
    /// The first shift `u` with `R(u) != 0`.
    NotFlat {
        /// The shift.
        shift: u64,
    },
}

/// Decide exactly whether `d_k = exp(2 pi i e_k / N)` has a delta autocorrelation.
pub fn phase_flatness(exponents: &[u64], big_n: u64) -> PhaseFlatness {
    let n = exponents.len();
    let phi = cyclotomic(big_n);
    for u in 1..n {
        let mut c = vec![0i128; big_n as usize];
        for k in 0..n {
            let t = (exponents[k] + big_n - exponents[(k + u) % n] % big_n) % big_n;
            c[t as usize] += 1;
        }
        if rem_monic(&c, &phi).iter().any(|&x| x != 0) {
            return PhaseFlatness::NotFlat { shift: u as u64 };
        }
    }
    PhaseFlatness::Flat
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cyclotomic_polynomials() {
        assert_eq!(cyclotomic(1), vec![-1, 1]);
        assert_eq!(cyclotomic(6), vec![1, -1, 1]);
        assert_eq!(cyclotomic(12), vec![1, 0, -1, 0, 1]);
        // Phi_105 is the first with a coefficient -2.
        assert!(cyclotomic(105).contains(&-2));
    }

    #[test]
    fn zadoff_chu_is_flat_and_constant_is_not() {
        use crate::families::chirp::{chirp_exponents, ChirpRule};
        for n in [2u64, 3, 4, 5, 8, 9, 12, 15] {
            let e = chirp_exponents(n, ChirpRule::ByLengthParity);
            assert_eq!(phase_flatness(&e, 2 * n), PhaseFlatness::Flat, "n = {n}");
        }
        assert_eq!(phase_flatness(&[0, 0, 0], 6), PhaseFlatness::NotFlat { shift: 1 });
    }
}
