//! Deciding the existence of a cyclic `(v, k, lambda)` difference set by exact
//! search (used for thesis 3.2.2's "attains (3.8) iff" statement).
//!
//! Three tools, all exact:
//! - **Coset projection.** If `D` is a difference set in `Z_v` and `m | v`, the
//!   counts `x_i = |D cap (i + m Z)|` satisfy `sum_i x_i x_(i+t) = lambda v / m`
//!   for `t != 0 mod m` and `sum_i x_i^2 = k - lambda + lambda v / m`. No such integer
//!   vector with `0 <= x_i <= v/m` means no difference set.
//! - **Exhaustive subsets.** Every `k`-set containing 0 (translation makes that
//!   no loss), tested by bit-mask autocorrelation; `v <= 63`.
//! - **CRT lifting.** For `v = r m` with `gcd(r, m) = 1`, `Z_v = Z_r x Z_m`; every
//!   difference set projects to a valid `x` on `Z_m`, so it suffices to try, for
//!   each valid `x` (up to rotation), every choice of `x_j` elements of `Z_r` in
//!   column `j`.

use rayon::prelude::*;

/// Every count vector `x in [0, v/m]^m` (with `x_0 = max x`, one per rotation
/// class at least) satisfying the projection conditions for `(v, k, lambda)`.
pub fn projections(v: u64, k: u64, lambda: u64, m: u64) -> Vec<Vec<u32>> {
    assert!(m > 1 && v % m == 0);
    let cap = (v / m) as u32;
    let r0 = (k - lambda + lambda * v / m) as u32;
    let rt = (lambda * v / m) as u32;
    let mut out = Vec::new();
    let mut x = Vec::with_capacity(m as usize);
    proj_rec(m as usize, k as u32, cap, r0, rt, &mut x, 0, 0, &mut out);
    out
}

#[allow(clippy::too_many_arguments)]
fn proj_rec(m: usize, k: u32, cap: u32, r0: u32, rt: u32, x: &mut Vec<u32>, s: u32, sq: u32, out: &mut Vec<Vec<u32>>) {
    let d = x.len();
    if d == m {
        if s == k && sq == r0 && (1..=m / 2).all(|t| (0..m).map(|i| x[i] * x[(i + t) % m]).sum::<u32>() == rt) {
            out.push(x.clone());
        }
        return;
    }
    let hi = if d == 0 { cap } else { x[0].min(cap) };
    for val in 0..=hi {
        let (s2, q2) = (s + val, sq + val * val);
        let left = (m - d - 1) as u32;
        if s2 > k || q2 > r0 || s2 + hi * left < k {
            continue;
        }
        // The remaining entries (each in 0..=hi) must supply sum `rs` and square sum `rq`:
        // rs^2 <= left * rq (Cauchy-Schwarz) and rq <= hi * rs (since x^2 <= hi x).
        let (rs, rq) = (k - s2, r0 - q2);
        if (left == 0 && (rs != 0 || rq != 0)) || rs * rs > left * rq || rq > hi * rs {
            continue;
        }
        // Non-wrapping partial autocorrelations can only grow.
        x.push(val);
        let ok = (1..=d.min(m / 2)).all(|t| (t..=d).map(|i| x[i] * x[i - t]).sum::<u32>() <= rt);
        if ok {
            proj_rec(m, k, cap, r0, rt, x, s2, q2, out);
        }
        x.pop();
    }
}

/// Whether the bit mask `d` (bits `0..v`) is a `(v, |d|, lambda)` difference set.
fn mask_is_ds(d: u64, v: u32, lambda: u32) -> bool {
    let full = if v == 64 { u64::MAX } else { (1u64 << v) - 1 };
    (1..=v / 2).all(|t| {
        let rot = ((d << t) | (d >> (v - t))) & full;
        (d & rot).count_ones() == lambda
    })
}

/// Exhaustive search over all `k`-subsets of `Z_v` containing 0 (`v <= 63`).
/// Returns a difference set if one exists. Cost `C(v-1, k-1)` mask tests.
pub fn exhaustive_subsets(v: u32, k: u32, lambda: u32) -> Option<Vec<u8>> {
    assert!(v <= 63 && k >= 1);
    let (bits, pick) = (v - 1, k - 1);
    if pick == 0 {
        return mask_is_ds(1, v, lambda).then(|| to_cells(1, v));
    }
    // Split on the lowest chosen bit for parallelism, then Gosper's hack.
    (0..bits).into_par_iter().find_map_any(|low| {
        let rest_bits = bits - low - 1;
        let rest_pick = pick - 1;
        if rest_pick > rest_bits {
            return None;
        }
        let base = 1u64 | (1u64 << (low + 1));
        if rest_pick == 0 {
            return mask_is_ds(base, v, lambda).then(|| to_cells(base, v));
        }
        let mut c: u64 = (1u64 << rest_pick) - 1;
        let limit = 1u64 << rest_bits;
        while c < limit {
            let d = base | (c << (low + 2));
            if mask_is_ds(d, v, lambda) {
                return Some(to_cells(d, v));
            }
            let u = c & c.wrapping_neg();
            let w = c + u;
            c = w | (((c ^ w) >> 2) / u);
        }
        None
    })
}

fn to_cells(d: u64, v: u32) -> Vec<u8> {
    (0..v).map(|i| (d >> i & 1) as u8).collect()
}

/// CRT lifting search for `v = r m`, `gcd(r, m) = 1`, `v <= 63`: tries every
/// column assignment over every valid projection on `Z_m`. Returns a difference
/// set if one exists, and the number of projections tried.
pub fn lift_search(v: u32, k: u32, lambda: u32, r: u32, m: u32) -> (Option<Vec<u8>>, usize) {
    assert_eq!(r * m, v);
    let xs = projections(v as u64, k as u64, lambda as u64, m as u64);
    // Element of Z_v with residues (a mod r, b mod m).
    let crt = |a: u32, b: u32| (0..v).find(|&z| z % r == a && z % m == b).unwrap();
    let table: Vec<Vec<u32>> = (0..r).map(|a| (0..m).map(|b| crt(a, b)).collect()).collect();
    // Subsets of Z_r by size, as bit masks.
    let subsets: Vec<Vec<u32>> = (0..=r)
        .map(|s| (0u32..1 << r).filter(|mask| mask.count_ones() == s).collect())
        .collect();
    let found = xs.par_iter().find_map_any(|x| {
        let mut choice = vec![0usize; m as usize];
        loop {
            let mut d = 0u64;
            for j in 0..m as usize {
                let mask = subsets[x[j] as usize][choice[j]];
                for a in 0..r {
                    if mask >> a & 1 == 1 {
                        d |= 1u64 << table[a as usize][j];
                    }
                }
            }
            if mask_is_ds(d, v, lambda) {
                return Some(to_cells(d, v));
            }
            // Next assignment (odometer).
            let mut j = 0;
            loop {
                if j == m as usize {
                    return None;
                }
                choice[j] += 1;
                if choice[j] < subsets[x[j] as usize].len() {
                    break;
                }
                choice[j] = 0;
                j += 1;
            }
        }
    });
    (found, xs.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_known_difference_sets() {
        assert!(exhaustive_subsets(7, 4, 2).is_some());
        assert!(exhaustive_subsets(15, 8, 4).is_some());
        // (15, 8, 4) also by lifting over Z_3 x Z_5.
        assert!(lift_search(15, 8, 4, 3, 5).0.is_some());
        assert!(lift_search(35, 18, 9, 5, 7).0.is_some());
    }

    #[test]
    fn projection_kills_39() {
        // |a(zeta_3)|^2 = 10 is not a norm from Z[zeta_3]: no (39, 20, 10) set.
        assert!(projections(39, 20, 10, 3).is_empty());
    }

    #[test]
    fn no_11_5_1_style_false_positives() {
        // (13, 4, 1) exists (projective plane of order 3); (13, 5, 1) does not fit the counting.
        assert!(exhaustive_subsets(13, 4, 1).is_some());
        assert!(exhaustive_subsets(13, 6, 2).is_none());
    }
}
