//! Number-theoretic transforms modulo a word-size prime, in Montgomery form.
//! Used by the multimodular determinant; exact by construction.

use crate::numtheory::Montgomery;

/// A radix-2 NTT of length `len` (a power of two) modulo `mg.m`, with the
/// twiddle tables for a chosen primitive `len`-th root of unity.
#[derive(Debug, Clone)]
pub struct NttPlan {
    mg: Montgomery,
    len: usize,
    /// `tw[h + j] = w_{2h}^j` for each half-length `h`, in Montgomery form.
    tw: Vec<u64>,
    /// Same for the inverse root.
    tw_inv: Vec<u64>,
    /// `len^{-1}` in Montgomery form.
    len_inv: u64,
}

impl NttPlan {
    /// Plan for length `len` given a primitive `len`-th root of unity `root` (plain form).
    pub fn new(mg: Montgomery, len: usize, root: u64) -> Self {
        assert!(len.is_power_of_two());
        let p = mg.m;
        let root_m = mg.to_mont(root);
        let root_inv_m = mg.pow(root_m, (len as u64) - 1);
        let mut tw = vec![0u64; len.max(2)];
        let mut tw_inv = vec![0u64; len.max(2)];
        let mut h = 1;
        while h < len {
            let step = mg.pow(root_m, (len / (2 * h)) as u64);
            let step_inv = mg.pow(root_inv_m, (len / (2 * h)) as u64);
            let (mut w, mut wi) = (mg.to_mont(1), mg.to_mont(1));
            for j in 0..h {
                tw[h + j] = w;
                tw_inv[h + j] = wi;
                w = mg.mul(w, step);
                wi = mg.mul(wi, step_inv);
            }
            h *= 2;
        }
        let len_inv = mg.to_mont(crate::numtheory::modarith::inv_mod(len as u64 % p, p).expect("len invertible"));
        NttPlan {
            mg,
            len,
            tw,
            tw_inv,
            len_inv,
        }
    }

    /// In-place forward (or inverse, scaled by `1/len`) transform of Montgomery-form values.
    pub fn transform(&self, a: &mut [u64], inverse: bool) {
        let n = self.len;
        assert_eq!(a.len(), n);
        let mg = &self.mg;
        // Bit-reversal permutation.
        let mut j = 0usize;
        for i in 1..n {
            let mut bit = n >> 1;
            while j & bit != 0 {
                j ^= bit;
                bit >>= 1;
            }
            j |= bit;
            if i < j {
                a.swap(i, j);
            }
        }
        let tw = if inverse { &self.tw_inv } else { &self.tw };
        let mut h = 1;
        while h < n {
            for start in (0..n).step_by(2 * h) {
                for k in 0..h {
                    let u = a[start + k];
                    let v = mg.mul(a[start + k + h], tw[h + k]);
                    a[start + k] = mg.add(u, v);
                    a[start + k + h] = mg.sub(u, v);
                }
            }
            h *= 2;
        }
        if inverse {
            for x in a.iter_mut() {
                *x = mg.mul(*x, self.len_inv);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numtheory::{modarith::mul_mod, pow_mod, primitive_root};

    #[test]
    fn ntt_convolution_matches_naive() {
        let p = 998_244_353u64; // 119 * 2^23 + 1
        let g = primitive_root(p).unwrap();
        let len = 16;
        let root = pow_mod(g, (p - 1) / len as u64, p);
        let mg = Montgomery::new(p);
        let plan = NttPlan::new(mg, len, root);
        let x: Vec<u64> = (0..len as u64).map(|i| (i * i + 3) % 11).collect();
        let y: Vec<u64> = (0..len as u64).map(|i| (7 * i + 1) % 13).collect();
        let mut naive = vec![0u64; len];
        for i in 0..len {
            for j in 0..len {
                naive[(i + j) % len] = (naive[(i + j) % len] + mul_mod(x[i], y[j], p)) % p;
            }
        }
        let mut xm: Vec<u64> = x.iter().map(|&v| mg.to_mont(v)).collect();
        let mut ym: Vec<u64> = y.iter().map(|&v| mg.to_mont(v)).collect();
        plan.transform(&mut xm, false);
        plan.transform(&mut ym, false);
        let mut z: Vec<u64> = xm.iter().zip(&ym).map(|(&a, &b)| mg.mul(a, b)).collect();
        plan.transform(&mut z, true);
        let z: Vec<u64> = z.iter().map(|&v| mg.from_mont(v)).collect();
        assert_eq!(z, naive);
    }
}
