//! Legendre and Jacobi symbols, Euler's criterion, primitive roots and the
//! cyclotomic classes of order `e` (thesis 3.2.2 for quadratic residues, 3.9 for
//! quartic and octic residues).

use super::modarith::{mul_mod, pow_mod};
use super::primes::{factorize, is_prime};
use super::NumberTheoryError;

/// Legendre symbol `(a / p)` in `{-1, 0, 1}` for an odd prime `p`, computed by
/// the Jacobi reciprocity algorithm (no exponentiation).
pub fn legendre(a: u64, p: u64) -> Result<i8, NumberTheoryError> {
    if p < 3 || !is_prime(p) {
        return Err(NumberTheoryError::NotAnOddPrime(p));
    }
    jacobi(a, p)
}

/// Jacobi symbol `(a / n)` for odd `n > 0`, exact.
pub fn jacobi(a: u64, n: u64) -> Result<i8, NumberTheoryError> {
    if n == 0 || n % 2 == 0 {
        return Err(NumberTheoryError::EvenModulus(n));
    }
    let mut a = a % n;
    let mut n = n;
    let mut t = 1i8;
    while a != 0 {
        while a % 2 == 0 {
            a /= 2;
            if n % 8 == 3 || n % 8 == 5 {
                t = -t;
            }
        }
        std::mem::swap(&mut a, &mut n);
        if a % 4 == 3 && n % 4 == 3 {
            t = -t;
        }
        a %= n;
    }
    Ok(if n == 1 { t } else { 0 })
}

/// Euler's criterion: `a^((p-1)/2) mod p`, mapped to `{-1, 0, 1}` (thesis 3.2.2).
/// For an odd prime `p` this equals the Legendre symbol.
pub fn euler_criterion(a: u64, p: u64) -> Result<i8, NumberTheoryError> {
    if p < 3 || !is_prime(p) {
        return Err(NumberTheoryError::NotAnOddPrime(p));
    }
    let r = pow_mod(a, (p - 1) / 2, p);
    Ok(match r {
        0 => 0,
        1 => 1,
        r if r == p - 1 => -1,
        _ => unreachable!("Euler's criterion gives 0 or +-1 modulo a prime"),
    })
}

/// The smallest primitive root modulo the odd prime `p`: `g` with
/// `g^((p-1)/q) != 1` for every prime `q | p - 1`.
pub fn primitive_root(p: u64) -> Result<u64, NumberTheoryError> {
    if p == 2 {
        return Ok(1);
    }
    if !is_prime(p) {
        return Err(NumberTheoryError::NotAnOddPrime(p));
    }
    let qs: Vec<u64> = factorize(p - 1).into_iter().map(|(q, _)| q).collect();
    (2..p)
        .find(|&g| qs.iter().all(|&q| pow_mod(g, (p - 1) / q, p) != 1))
        .ok_or(NumberTheoryError::NotAnOddPrime(p))
}

/// Index of the cyclotomic class of order `e` containing `x != 0 mod p`:
/// the `i in 0..e` with `x (g^i)^{-1}` an `e`-th power, where `g` is the given
/// primitive root. Computed by comparing `x^((p-1)/e)` with `g^(i (p-1)/e)`.
pub fn cyclotomic_class_index(x: u64, p: u64, g: u64, e: u64) -> Option<u64> {
    if x % p == 0 {
        return None;
    }
    let t = (p - 1) / e;
    let target = pow_mod(x, t, p);
    let step = pow_mod(g, t, p);
    let mut cur = 1u64;
    for i in 0..e {
        if cur == target {
            return Some(i);
        }
        cur = mul_mod(cur, step, p);
    }
    None
}

/// The cyclotomic classes of order `e` modulo a prime `p` (`e | p - 1`):
/// `C_i = { g^(e j + i) : j = 0 .. (p-1)/e - 1 }` for a primitive root `g`.
/// `C_0` is the set of nonzero `e`-th power residues.
#[derive(Debug, Clone)]
pub struct CyclotomicClasses {
    /// The prime modulus.
    pub p: u64,
    /// The class order.
    pub e: u64,
    /// The primitive root defining the class labels.
    pub g: u64,
    /// `class[x]` for `x in 0..p`: the class index of `x`, `u8::MAX` for `x = 0`.
    pub class: Vec<u8>,
}

impl CyclotomicClasses {
    /// Build the classes by walking the powers of `g` once (O(p), exact).
    pub fn new(p: u64, e: u64, g: u64) -> Result<Self, NumberTheoryError> {
        if p < 3 || !is_prime(p) {
            return Err(NumberTheoryError::NotAnOddPrime(p));
        }
        if e == 0 || (p - 1) % e != 0 || e > 255 {
            return Err(NumberTheoryError::OrderDoesNotDivide { e, p });
        }
        let mut class = vec![u8::MAX; p as usize];
        let mut x = 1u64;
        for k in 0..(p - 1) {
            class[x as usize] = (k % e) as u8;
            x = mul_mod(x, g, p);
        }
        Ok(CyclotomicClasses { p, e, g, class })
    }

    /// Build the classes with the smallest primitive root.
    pub fn with_smallest_root(p: u64, e: u64) -> Result<Self, NumberTheoryError> {
        let g = primitive_root(p)?;
        Self::new(p, e, g)
    }

    /// Indicator over `Z_p` of the union of the listed classes, optionally with 0.
    pub fn union_indicator(&self, classes: &[u8], with_zero: bool) -> Vec<u8> {
        self.class
            .iter()
            .enumerate()
            .map(|(x, &c)| u8::from(if x == 0 { with_zero } else { classes.contains(&c) }))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_matches_euler_for_primes() {
        for p in [3u64, 7, 11, 13, 101, 65_537, 1_000_000_007] {
            for a in [0u64, 1, 2, 3, 5, 10, 12345, p - 1] {
                assert_eq!(legendre(a, p).unwrap(), euler_criterion(a, p).unwrap(), "a={a} p={p}");
            }
        }
    }

    #[test]
    fn primitive_roots_have_full_order() {
        assert_eq!(primitive_root(7).unwrap(), 3);
        assert_eq!(primitive_root(65_537).unwrap(), 3);
        let p = 1_000_000_007;
        assert_eq!(primitive_root(p).unwrap(), 5);
    }

    #[test]
    fn classes_match_index_function() {
        let c = CyclotomicClasses::with_smallest_root(37, 4).unwrap();
        for x in 1..37u64 {
            assert_eq!(Some(c.class[x as usize] as u64), cyclotomic_class_index(x, 37, c.g, 4));
        }
        assert!(CyclotomicClasses::new(37, 5, 2).is_err());
    }
}
