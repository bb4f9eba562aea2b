//! Number-theoretic transforms modulo a prime `p < 2^62`, with Shoup's precomputed twiddle
//! quotients and Harvey's lazy butterflies (values kept in `[0, 4p)` or `[0, 2p)` between
//! stages, one correction at the end). Used by the multimodular determinant; exact by
//! construction: every value is an integer congruence class, no rounding anywhere.
//!
//! The forward transform is decimation in frequency (natural order in, bit-reversed out) and
//! the inverse decimation in time (bit-reversed in, natural out), so a convolution needs no
//! bit-reversal permutation: the pointwise product is taken in the bit-reversed order.

/// `x w mod p` in `[0, 2p)` for any `x < 2^64`, `w < p`, given `w_sh = floor(w 2^64 / p)`
/// (Shoup): the quotient estimate `floor(x w_sh / 2^64)` is at most one below the true one.
#[inline(always)]
fn mul_shoup(x: u64, w: u64, w_sh: u64, p: u64) -> u64 {
    let q = ((x as u128 * w_sh as u128) >> 64) as u64;
    x.wrapping_mul(w).wrapping_sub(q.wrapping_mul(p))
}

/// `x` if `x < m`, else `x - m`, without a branch (`x < 2m`).
#[inline(always)]
fn reduce_once(x: u64, m: u64) -> u64 {
    x.min(x.wrapping_sub(m))
}

/// A length-`len` NTT (a power of two) modulo `p`, with its twiddle tables.
#[derive(Debug, Clone)]
pub struct NttPlan {
    p: u64,
    len: usize,
    /// `tw[h + j] = w_{2h}^j` for each half-length `h` (plain form), and its Shoup quotient.
    tw: Vec<(u64, u64)>,
    /// Same for the inverse root.
    tw_inv: Vec<(u64, u64)>,
}

/// Shoup's quotient `floor(w 2^64 / p)` of a constant `w < p` (one 128-bit division).
pub fn shoup(w: u64, p: u64) -> u64 {
    (((w as u128) << 64) / p as u128) as u64
}

/// Shoup quotients for many constants modulo one `p` without a division each: with
/// `c = floor(2^127 / p)`, `q = floor(w c / 2^63)` is `floor(w 2^64 / p)` or one below it
/// (the error `w (2^127 / p - c) / 2^63 < 1` as `w < p < 2^63`), and one exact comparison
/// `w 2^64 - q p >= p` decides which.
#[derive(Debug, Clone, Copy)]
pub struct ShoupQuotient {
    p: u64,
    c: u128,
}

impl ShoupQuotient {
    /// The reciprocal of `p`.
    pub fn new(p: u64) -> Self {
        ShoupQuotient {
            p,
            c: (1u128 << 127) / p as u128,
        }
    }

    /// `floor(w 2^64 / p)` for `w < p`.
    #[inline]
    pub fn of(&self, w: u64) -> u64 {
        let q = ((w as u128 * self.c) >> 63) as u64;
        let r = ((w as u128) << 64) - q as u128 * self.p as u128;
        if r >= self.p as u128 {
            q + 1
        } else {
            q
        }
    }
}

/// `x w mod p` in `[0, p)` for `x < 2^64`, `w < p` with its Shoup quotient.
#[inline(always)]
pub fn mul_const(x: u64, w: u64, w_sh: u64, p: u64) -> u64 {
    reduce_once(mul_shoup(x, w, w_sh, p), p)
}

impl NttPlan {
    /// Plan for length `len` given a primitive `len`-th root of unity `root` modulo the prime
    /// `p < 2^62`. One table of `len / 2` powers serves every stage and, through
    /// `w^(-j) = -w^(len/2 - j)` and `floor((p - w) 2^64 / p) = !floor(w 2^64 / p)`, the
    /// inverse too; the Shoup quotients come from one 128-bit reciprocal ([`ShoupQuotient`]).
    pub fn new(p: u64, len: usize, root: u64) -> Self {
        assert!(len.is_power_of_two() && p < (1 << 62) && p % 2 == 1);
        let half = len / 2;
        let quotient = ShoupQuotient::new(p);
        let root_sh = quotient.of(root);
        let mut top = Vec::with_capacity(half.max(1));
        let mut w = 1u64;
        for _ in 0..half.max(1) {
            top.push((w, quotient.of(w)));
            w = mul_const(w, root, root_sh, p);
        }
        let mut tw = vec![(1u64, quotient.of(1)); len.max(2)];
        let mut tw_inv = tw.clone();
        let mut h = 1;
        while h < len {
            let stride = len / (2 * h);
            for j in 0..h {
                tw[h + j] = top[j * stride];
                if j > 0 {
                    let (w, w_sh) = top[half - j * stride];
                    tw_inv[h + j] = (p - w, !w_sh);
                }
            }
            h *= 2;
        }
        NttPlan { p, len, tw, tw_inv }
    }

    /// Forward transform in place: input in `[0, 2p)` in natural order, output the DFT
    /// `A_k = sum_j a_j root^(jk)` in `[0, 2p)`, at bit-reversed positions.
    pub fn forward(&self, a: &mut [u64]) {
        assert_eq!(a.len(), self.len);
        let (p, two_p) = (self.p, 2 * self.p);
        let mut h = self.len / 2;
        while h >= 1 {
            let tw = &self.tw[h..2 * h];
            for block in a.chunks_exact_mut(2 * h) {
                let (lo, hi) = block.split_at_mut(h);
                for ((x, y), &(w, w_sh)) in lo.iter_mut().zip(hi.iter_mut()).zip(tw) {
                    let (u, v) = (*x, *y);
                    *x = reduce_once(u + v, two_p);
                    *y = mul_shoup(u + two_p - v, w, w_sh, p);
                }
            }
            h /= 2;
        }
    }

    /// Inverse transform in place, unscaled: input in `[0, 2p)` at bit-reversed positions,
    /// output `len a_j` in `[0, p)` in natural order.
    pub fn inverse_unscaled(&self, a: &mut [u64]) {
        assert_eq!(a.len(), self.len);
        let (p, two_p) = (self.p, 2 * self.p);
        let mut h = 1;
        while h < self.len {
            let tw = &self.tw_inv[h..2 * h];
            for block in a.chunks_exact_mut(2 * h) {
                let (lo, hi) = block.split_at_mut(h);
                for ((x, y), &(w, w_sh)) in lo.iter_mut().zip(hi.iter_mut()).zip(tw) {
                    // x, y in [0, 4p) on entry to a stage; x reduced to [0, 2p) first.
                    let u = reduce_once(*x, two_p);
                    let v = mul_shoup(*y, w, w_sh, p);
                    *x = u + v;
                    *y = u + two_p - v;
                }
            }
            h *= 2;
        }
        for x in a.iter_mut() {
            *x = reduce_once(reduce_once(*x, two_p), p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numtheory::{modarith::mul_mod, pow_mod, primitive_root};

    /// The largest prime `1 mod 64` below `2^62` (inputs near it stress the lazy ranges).
    fn largest_prime_1_mod_64() -> u64 {
        (0..(1u64 << 56))
            .rev()
            .map(|c| c * 64 + 1)
            .find(|&q| crate::numtheory::is_prime(q))
            .unwrap()
    }

    fn naive_cyclic(x: &[u64], y: &[u64], p: u64) -> Vec<u64> {
        let len = x.len();
        let mut out = vec![0u64; len];
        for i in 0..len {
            for j in 0..len {
                out[(i + j) % len] = (out[(i + j) % len] + mul_mod(x[i], y[j], p)) % p;
            }
        }
        out
    }

    #[test]
    fn convolution_matches_naive_for_small_and_near_2_62_primes() {
        // 998244353 = 119 2^23 + 1, 7340033 = 7 2^20 + 1, and the largest prime 1 mod 64 below 2^62.
        let big = largest_prime_1_mod_64();
        for p in [998_244_353u64, 7_340_033, big] {
            let g = primitive_root(p).unwrap();
            for len in [1usize, 2, 4, 16, 64] {
                if (p - 1) % len as u64 != 0 {
                    continue;
                }
                let root = pow_mod(g, (p - 1) / len as u64, p);
                let plan = NttPlan::new(p, len, root);
                // values near p stress the lazy ranges
                let x: Vec<u64> = (0..len as u64).map(|i| (p - 1 - i * i) % p).collect();
                let y: Vec<u64> = (0..len as u64).map(|i| (p - 1 - 7 * i) % p).collect();
                let (mut xa, mut ya) = (x.clone(), y.clone());
                plan.forward(&mut xa);
                plan.forward(&mut ya);
                let mut z: Vec<u64> = xa.iter().zip(&ya).map(|(&a, &b)| mul_mod(a % p, b % p, p)).collect();
                plan.inverse_unscaled(&mut z);
                let len_inv = pow_mod(len as u64 % p, p - 2, p);
                let z: Vec<u64> = z.iter().map(|&v| mul_mod(v, len_inv, p)).collect();
                assert_eq!(z, naive_cyclic(&x, &y, p), "p = {p}, len = {len}");
            }
        }
    }

    #[test]
    fn shoup_quotients_without_division_match_the_division() {
        let big = largest_prime_1_mod_64();
        for p in [3u64, 7_340_033, 998_244_353, big] {
            let q = ShoupQuotient::new(p);
            let mut w = 1u64;
            for k in 0..2000u64 {
                for x in [w, p - 1 - (k % p.min(2000)), k % p] {
                    assert_eq!(q.of(x), shoup(x, p), "p = {p}, w = {x}");
                }
                w = mul_mod(w, 0x9E37_79B9_7F4A_7C15 % p, p);
            }
        }
    }

    #[test]
    fn forward_is_the_dft_in_bit_reversed_order() {
        let p = 998_244_353u64;
        let len = 32usize;
        let root = pow_mod(primitive_root(p).unwrap(), (p - 1) / len as u64, p);
        let plan = NttPlan::new(p, len, root);
        let a: Vec<u64> = (0..len as u64).map(|i| (i * 31 + 5) % p).collect();
        let mut t = a.clone();
        plan.forward(&mut t);
        let bits = len.trailing_zeros();
        for k in 0..len {
            let want = (0..len).fold(0u64, |s, j| {
                (s + mul_mod(a[j], pow_mod(root, (j * k) as u64, p), p)) % p
            });
            let at = k.reverse_bits() >> (usize::BITS - bits);
            assert_eq!(t[at] % p, want, "k = {k}");
        }
    }
}
