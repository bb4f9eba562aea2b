//! Exact zeros of the DFT of an integer sequence, by cyclotomic divisibility.
//!
//! For an integer sequence `a` of length `n`, `a_hat_k = a(w^k)` with `w = e^(-2 pi i / n)`.
//! `w^k` is a primitive `d`-th root of unity, `d = n / gcd(n, k)`, so `a_hat_k = 0` exactly when
//! the cyclotomic polynomial `Phi_d` divides `a(x)`; since `Phi_d` divides `x^d - 1`, it is
//! enough to fold `a` modulo `x^d - 1` (`b_r = sum_(j = r mod d) a_j`) and divide `b` by
//! `Phi_d`. `Phi_d = prod_(e | d) (x^e - 1)^mu(d / e)` is built by multiplying and dividing by
//! binomials (`O(d tau(d))`), and the remainder is taken against its nonzero terms only
//! (`O((d - phi(d)) nnz(Phi_d))`). All integer arithmetic, with overflow refused.
//!
//! A frequency decided this way is exactly zero or exactly nonzero: no floating-point threshold
//! enters the decision (`docs/conventions.md`, "Exact zeros of a spectrum").

/// Why an exact decision could not be made.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CyclotomicError {
    /// An intermediate coefficient left `i128`.
    #[error("cyclotomic division of order {0} overflowed 128-bit integers")]
    Overflow(usize),
    /// The division would take more than the budget of operations.
    #[error("cyclotomic division of order {order} needs about {ops} operations, above the budget {budget}")]
    Budget {
        /// `d`.
        order: usize,
        /// Estimated operations.
        ops: u128,
        /// The budget.
        budget: u128,
    },
}

/// The Moebius function.
pub fn moebius(mut m: usize) -> i8 {
    let mut sign = 1i8;
    let mut p = 2;
    while p * p <= m {
        if m % p == 0 {
            m /= p;
            if m % p == 0 {
                return 0;
            }
            sign = -sign;
        }
        p += 1;
    }
    if m > 1 {
        sign = -sign;
    }
    sign
}

/// The coefficients (constant term first) of the `d`-th cyclotomic polynomial, `d >= 1`.
pub fn cyclotomic(d: usize) -> Result<Vec<i128>, CyclotomicError> {
    let divisors: Vec<usize> = (1..=d).filter(|e| d % e == 0).collect();
    // Numerator: prod (x^e - 1) over mu(d/e) = +1; denominator: over mu = -1. Multiply the
    // numerator factors first, then divide (each division is exact).
    let mut poly = vec![1i128];
    let mul = |poly: &mut Vec<i128>, e: usize| -> Result<(), CyclotomicError> {
        let mut out = vec![0i128; poly.len() + e];
        for (i, &c) in poly.iter().enumerate() {
            out[i] = out[i].checked_sub(c).ok_or(CyclotomicError::Overflow(d))?;
            out[i + e] = out[i + e].checked_add(c).ok_or(CyclotomicError::Overflow(d))?;
        }
        *poly = out;
        Ok(())
    };
    for &e in &divisors {
        if moebius(d / e) == 1 {
            mul(&mut poly, e)?;
        }
    }
    for &e in &divisors {
        if moebius(d / e) == -1 {
            // poly = q (x^e - 1): q_i = q_(i-e) - poly_i, from the bottom.
            let len = poly.len() - e;
            let mut q = vec![0i128; len];
            for i in 0..len {
                let prev = if i >= e { q[i - e] } else { 0 };
                q[i] = prev.checked_sub(poly[i]).ok_or(CyclotomicError::Overflow(d))?;
            }
            poly = q;
        }
    }
    while poly.len() > 1 && poly[poly.len() - 1] == 0 {
        poly.pop();
    }
    Ok(poly)
}

/// Whether `a(w^k) = 0` exactly, `w = e^(-2 pi i / n)`, `n = a.len()`, for an integer sequence.
/// `budget` caps the operations of the division.
pub fn dft_vanishes(a: &[i64], k: usize, budget: u128) -> Result<bool, CyclotomicError> {
    let n = a.len();
    let d = (n / num_integer::gcd(n, k % n.max(1))).max(1);
    let mut b = vec![0i128; d];
    for (j, &x) in a.iter().enumerate() {
        b[j % d] += x as i128;
    }
    if d == 1 {
        return Ok(b[0] == 0);
    }
    let phi = cyclotomic(d)?;
    let deg = phi.len() - 1;
    let terms: Vec<(usize, i128)> = phi[..deg]
        .iter()
        .enumerate()
        .filter(|(_, c)| **c != 0)
        .map(|(i, &c)| (i, c))
        .collect();
    let ops = (d - deg) as u128 * (terms.len() as u128 + 1);
    if ops > budget {
        return Err(CyclotomicError::Budget { order: d, ops, budget });
    }
    // Phi_d is monic: reduce from the top.
    for top in (deg..d).rev() {
        let c = b[top];
        if c == 0 {
            continue;
        }
        b[top] = 0;
        for &(i, t) in &terms {
            let v = c.checked_mul(t).ok_or(CyclotomicError::Overflow(d))?;
            let at = top - deg + i;
            b[at] = b[at].checked_sub(v).ok_or(CyclotomicError::Overflow(d))?;
        }
    }
    Ok(b[..deg].iter().all(|&c| c == 0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cyclotomic_polynomials_are_the_known_ones() {
        assert_eq!(cyclotomic(1).unwrap(), vec![-1, 1]);
        assert_eq!(cyclotomic(2).unwrap(), vec![1, 1]);
        assert_eq!(cyclotomic(6).unwrap(), vec![1, -1, 1]);
        assert_eq!(cyclotomic(12).unwrap(), vec![1, 0, -1, 0, 1]);
        // Phi_105 is the first with a coefficient -2 (at x^7 and x^41).
        let p = cyclotomic(105).unwrap();
        assert_eq!(p.len(), 49);
        assert_eq!((p[7], p[41]), (-2, -2));
        assert!(p.iter().all(|c| (-2..=1).contains(c)));
    }

    #[test]
    fn zeros_match_a_direct_evaluation_away_from_rounding() {
        // Every 0/1 sequence of length 12: the exact decision agrees with the DFT evaluated
        // directly wherever the DFT is clearly zero (< 1e-9) or clearly not (> 1e-3).
        let n = 12;
        for x in 1u32..(1 << n) {
            let a: Vec<i64> = (0..n).map(|i| (x >> i & 1) as i64).collect();
            for k in 0..n {
                let (mut re, mut im) = (0.0f64, 0.0f64);
                for (j, &v) in a.iter().enumerate() {
                    let t = -2.0 * std::f64::consts::PI * (j * k) as f64 / n as f64;
                    re += v as f64 * t.cos();
                    im += v as f64 * t.sin();
                }
                let m = (re * re + im * im).sqrt();
                let exact = dft_vanishes(&a, k, u128::MAX).unwrap();
                if m < 1e-9 {
                    assert!(exact, "x = {x:b}, k = {k}: {m}");
                } else {
                    assert!(!exact, "x = {x:b}, k = {k}: {m}");
                }
            }
        }
    }
}
