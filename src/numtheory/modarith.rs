//! Modular arithmetic on `u64` that cannot overflow: products go through
//! `u128`, and [`Montgomery`] gives a fast reduction for odd moduli below 2^63.

/// `a * b mod m` for any `u64` operands and `m > 0`, exact (the product is formed in `u128`).
#[inline]
pub fn mul_mod(a: u64, b: u64, m: u64) -> u64 {
    ((a as u128 * b as u128) % m as u128) as u64
}

/// `a + b mod m` for `a, b < m`, without overflow.
#[inline]
pub fn add_mod(a: u64, b: u64, m: u64) -> u64 {
    let (s, carry) = a.overflowing_add(b);
    if carry || s >= m {
        s.wrapping_sub(m)
    } else {
        s
    }
}

/// `a - b mod m` for `a, b < m`.
#[inline]
pub fn sub_mod(a: u64, b: u64, m: u64) -> u64 {
    if a >= b {
        a - b
    } else {
        a + (m - b)
    }
}

/// `base^exp mod m` by square-and-multiply; exact for every `u64` input, `m > 0`.
/// Odd moduli below 2^63 go through Montgomery form (no 128-bit division per step).
pub fn pow_mod(base: u64, exp: u64, m: u64) -> u64 {
    if m == 1 {
        return 0;
    }
    if m % 2 == 1 && m < (1 << 63) {
        let mg = Montgomery::new(m);
        return mg.from_mont(mg.pow(mg.to_mont(base), exp));
    }
    pow_mod_plain(base, exp, m)
}

/// Square-and-multiply with `u128` products and division; any modulus `m > 1`.
fn pow_mod_plain(base: u64, mut exp: u64, m: u64) -> u64 {
    let mut result = 1u64;
    let mut b = base % m;
    while exp > 0 {
        if exp & 1 == 1 {
            result = mul_mod(result, b, m);
        }
        b = mul_mod(b, b, m);
        exp >>= 1;
    }
    result
}

/// Inverse of `a` modulo `m` by the extended Euclidean algorithm, or `None` when
/// `gcd(a, m) != 1`.
pub fn inv_mod(a: u64, m: u64) -> Option<u64> {
    let (mut old_r, mut r) = (a as i128 % m as i128, m as i128);
    let (mut old_s, mut s) = (1i128, 0i128);
    while r != 0 {
        let q = old_r / r;
        (old_r, r) = (r, old_r - q * r);
        (old_s, s) = (s, old_s - q * s);
    }
    if old_r != 1 {
        return None;
    }
    Some(old_s.rem_euclid(m as i128) as u64)
}

/// Montgomery arithmetic for one odd modulus `m < 2^63`.
///
/// Values are kept in Montgomery form `x R mod m` with `R = 2^64`. Every
/// operation returns a fully reduced value in `[0, m)`, so results are exact.
#[derive(Debug, Clone, Copy)]
pub struct Montgomery {
    /// The modulus.
    pub m: u64,
    /// `-m^{-1} mod 2^64`.
    m_neg_inv: u64,
    /// `R^2 mod m`, used to enter Montgomery form.
    r2: u64,
}

impl Montgomery {
    /// Set up Montgomery arithmetic for an odd modulus `m < 2^63`.
    ///
    /// # Panics
    /// Panics if `m` is even or not below 2^63 (an internal invariant: callers
    /// choose the moduli themselves).
    pub fn new(m: u64) -> Self {
        assert!(m % 2 == 1 && m < (1 << 63), "Montgomery modulus must be odd and < 2^63");
        // Newton iteration for m^{-1} mod 2^64.
        let mut inv = m;
        for _ in 0..6 {
            inv = inv.wrapping_mul(2u64.wrapping_sub(m.wrapping_mul(inv)));
        }
        let r_mod = ((1u128 << 64) % m as u128) as u64;
        let r2 = mul_mod(r_mod, r_mod, m);
        Montgomery {
            m,
            m_neg_inv: inv.wrapping_neg(),
            r2,
        }
    }

    /// Montgomery reduction of `t < m * 2^64`: returns `t R^{-1} mod m`.
    #[inline]
    fn reduce(&self, t: u128) -> u64 {
        let q = (t as u64).wrapping_mul(self.m_neg_inv);
        let s = ((t + q as u128 * self.m as u128) >> 64) as u64;
        if s >= self.m {
            s - self.m
        } else {
            s
        }
    }

    /// Enter Montgomery form: `x R mod m`.
    #[inline]
    pub fn to_mont(&self, x: u64) -> u64 {
        self.reduce((x % self.m) as u128 * self.r2 as u128)
    }

    /// Leave Montgomery form.
    #[inline]
    pub fn from_mont(&self, x: u64) -> u64 {
        self.reduce(x as u128)
    }

    /// Product of two values in Montgomery form.
    #[inline]
    pub fn mul(&self, a: u64, b: u64) -> u64 {
        self.reduce(a as u128 * b as u128)
    }

    /// Sum modulo `m`.
    #[inline]
    pub fn add(&self, a: u64, b: u64) -> u64 {
        let s = a + b; // a, b < 2^63, so no overflow
        if s >= self.m {
            s - self.m
        } else {
            s
        }
    }

    /// Difference modulo `m`.
    #[inline]
    pub fn sub(&self, a: u64, b: u64) -> u64 {
        if a >= b {
            a - b
        } else {
            a + self.m - b
        }
    }

    /// Power of a value in Montgomery form.
    pub fn pow(&self, base: u64, mut exp: u64) -> u64 {
        let mut result = self.to_mont(1);
        let mut b = base;
        while exp > 0 {
            if exp & 1 == 1 {
                result = self.mul(result, b);
            }
            b = self.mul(b, b);
            exp >>= 1;
        }
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mul_mod_near_u64_max_does_not_overflow() {
        let m = u64::MAX - 58; // the largest prime below 2^64
        let a = m - 1;
        // (m-1)^2 = 1 mod m
        assert_eq!(mul_mod(a, a, m), 1);
        assert_eq!(pow_mod(a, 1_000_001, m), a);
        // Even modulus and modulus above 2^63 take the plain path.
        assert_eq!(pow_mod(3, 5, 1 << 40), 243);
        assert_eq!(pow_mod(2, 64, m), pow_mod_plain(2, 64, m));
        let odd = 1_000_000_007u64;
        for b in [0u64, 1, 2, 12345, odd - 1] {
            assert_eq!(pow_mod(b, 987_654_321, odd), pow_mod_plain(b, 987_654_321, odd));
        }
    }

    #[test]
    fn montgomery_matches_plain_arithmetic() {
        let m = (1u64 << 62) - 57; // a prime just below 2^62
        let mg = Montgomery::new(m);
        for &(a, b) in &[(3u64, 5u64), (m - 1, m - 1), (123_456_789_012, 987_654_321_098)] {
            let got = mg.from_mont(mg.mul(mg.to_mont(a), mg.to_mont(b)));
            assert_eq!(got, mul_mod(a, b, m));
        }
        assert_eq!(mg.from_mont(mg.pow(mg.to_mont(7), m - 1)), 1);
    }

    #[test]
    fn inverse_mod() {
        assert_eq!(inv_mod(3, 7), Some(5));
        assert_eq!(inv_mod(6, 9), None);
    }
}
