//! Exact periodic correlations of 0/1 arrays (1D rows or 2D arrays).
//!
//! `R(u, v) = sum_{i,j} a[i][j] b[(i+u) mod r][(j+v) mod c]`, in integers.
//! For `b = a` this is the periodic autocorrelation whose discrete Fourier
//! transform is `|a_hat|^2` (Wiener-Khinchin), the basis of the exact flatness
//! test of thesis sections 3.2.2 and 3.17.2.

use super::bits::BitRow;
use rayon::prelude::*;

/// Above this many cells the correlations are computed by the exact number-theoretic transform
/// ([`cross_correlation_ntt`], `O(N log N)`) instead of bit-parallel shifts (`O(N^2 / 64)`).
pub const NTT_ABOVE_CELLS: usize = 4096;

/// The NTT prime `29 * 2^57 + 1` (below `2^63`, as the Montgomery arithmetic needs), whose
/// multiplicative group has a subgroup of every order `2^k`, `k <= 57`; 3 generates the group.
/// Correlation values are at most the number of cells (`<= 2^24`), far below it, so the residues
/// are the exact integers.
pub const NTT_PRIME: u64 = 29 * (1 << 57) + 1;

/// Periodic cross-correlation of two 0/1 arrays of the same shape `rows x cols`
/// (row-major). Returns `R` row-major, `R[u * cols + v]`. Exact in integers: bit-parallel shifts
/// for small arrays, the number-theoretic transform above [`NTT_ABOVE_CELLS`] cells.
pub fn cross_correlation(a: &[u8], b: &[u8], rows: usize, cols: usize) -> Vec<u64> {
    if rows * cols > NTT_ABOVE_CELLS {
        return cross_correlation_ntt(a, b, rows, cols);
    }
    cross_correlation_bits(a, b, rows, cols)
}

/// [`cross_correlation`] by bit-parallel shifts, `O(r^2 c^2 / 64)`.
pub fn cross_correlation_bits(a: &[u8], b: &[u8], rows: usize, cols: usize) -> Vec<u64> {
    assert_eq!(a.len(), rows * cols);
    assert_eq!(b.len(), rows * cols);
    let a_rows: Vec<BitRow> = a.chunks(cols).map(BitRow::from_cells).collect();
    let b_rows: Vec<BitRow> = b.chunks(cols).map(BitRow::from_cells).collect();
    // For each column shift v, all rows of b rotated by v.
    let mut out = vec![0u64; rows * cols];
    out.par_chunks_mut(cols).enumerate().for_each(|(u, out_row)| {
        for (v, slot) in out_row.iter_mut().enumerate() {
            let mut total = 0;
            for i in 0..rows {
                let br = b_rows[(i + u) % rows].rotated(v);
                total += a_rows[i].and_count(&br);
            }
            *slot = total;
        }
    });
    out
}

/// [`cross_correlation`] by an exact number-theoretic transform modulo [`NTT_PRIME`]: the 2D
/// linear correlation embedded in one transform of length `2^k >= (2r - 1)(2c - 1)` (rows padded
/// to width `2c - 1` so that no index carries into the next row), then folded modulo `r` and
/// `c`. `O(N log N)` for `N = rc`; every value is an exact integer because it is below the prime.
pub fn cross_correlation_ntt(a: &[u8], b: &[u8], rows: usize, cols: usize) -> Vec<u64> {
    use crate::exact::det::ntt::NttPlan;
    use crate::numtheory::Montgomery;
    assert_eq!(a.len(), rows * cols);
    assert_eq!(b.len(), rows * cols);
    let (r, c) = (rows, cols);
    let w = 2 * c - 1;
    let len = ((2 * r - 1) * w).next_power_of_two();
    let mg = Montgomery::new(NTT_PRIME);
    // A primitive len-th root of unity: 3^((p-1)/len).
    let root = crate::numtheory::modarith::pow_mod(3, (NTT_PRIME - 1) / len as u64, NTT_PRIME);
    let plan = NttPlan::new(NTT_PRIME, len, root);
    // x = a reversed in both axes, y = b, both on the padded grid (plain form).
    let mut x = vec![0u64; len];
    let mut y = vec![0u64; len];
    for i in 0..r {
        for j in 0..c {
            if a[(r - 1 - i) * c + (c - 1 - j)] != 0 {
                x[i * w + j] = 1;
            }
            if b[i * c + j] != 0 {
                y[i * w + j] = 1;
            }
        }
    }
    plan.forward(&mut x);
    plan.forward(&mut y);
    // Montgomery products carry R^-1; entering y's transform into Montgomery form first
    // (y R) cancels it, so the pointwise products are plain.
    for (xi, yi) in x.iter_mut().zip(&y) {
        *xi = mg.mul(*xi, mg.to_mont(*yi));
    }
    plan.inverse_unscaled(&mut x);
    let len_inv = crate::numtheory::modarith::inv_mod(len as u64 % NTT_PRIME, NTT_PRIME).expect("len invertible");
    for xi in x.iter_mut() {
        *xi = crate::numtheory::mul_mod(*xi, len_inv, NTT_PRIME);
    }
    // Linear correlation at (s, t) (s < 2r - 1, t < 2c - 1) is shift (s - (r - 1), t - (c - 1)).
    let mut out = vec![0u64; r * c];
    for s in 0..2 * r - 1 {
        let u = (s + 1) % r; // (s - (r - 1)) mod r
        for t in 0..w {
            let v = (t + 1) % c;
            out[u * c + v] += x[s * w + t];
        }
    }
    out
}

/// Periodic autocorrelation `R(u) = sum_j a_j a_{(j+u) mod n}` of a 0/1 row. Exact:
/// bit-parallel shifts (`O(n^2 / 64)`, parallel over shifts) up to [`NTT_ABOVE_CELLS`] cells,
/// the number-theoretic transform above.
pub fn periodic_autocorrelation(a: &[u8]) -> Vec<u64> {
    if a.len() > NTT_ABOVE_CELLS {
        return cross_correlation_ntt(a, a, 1, a.len());
    }
    let row = BitRow::from_cells(a);
    (0..a.len())
        .into_par_iter()
        .map(|u| row.and_count(&row.rotated(u)))
        .collect()
}

/// The Hamming distances between the rows of the 0/1 circulant `circ(a)` (thesis 3.2.2, Fig 3-3):
/// rows `i` and `j` differ exactly as rows `0` and `j - i` do, in
/// `d(u) = #{t : a_t != a_(t+u mod n)} = 2 (k - R(u))` places, `k` the weight and `R` the periodic
/// autocorrelation. Returns each distinct distance with the number of shifts `u = 1..n-1` at it,
/// in increasing order of distance (empty for `n < 2`). Exact in integers.
pub fn row_distances(a: &[u8]) -> Vec<(u64, usize)> {
    let r = periodic_autocorrelation(a);
    let k = r.first().copied().unwrap_or(0);
    let mut counts = std::collections::BTreeMap::new();
    for &ru in r.iter().skip(1) {
        *counts.entry(2 * (k - ru)).or_insert(0usize) += 1;
    }
    counts.into_iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ntt_prime_has_the_claimed_structure() {
        assert!(crate::numtheory::is_prime(NTT_PRIME));
        assert_eq!((NTT_PRIME - 1) % (1 << 57), 0);
        // 3 is a generator: 3^((p-1)/q) != 1 for each prime q | p - 1 = 2^57 * 29.
        for q in [2u64, 29] {
            assert_ne!(
                crate::numtheory::modarith::pow_mod(3, (NTT_PRIME - 1) / q, NTT_PRIME),
                1
            );
        }
    }

    #[test]
    fn ntt_correlation_equals_the_bit_method() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for (r, c) in [(1usize, 2usize), (1, 7), (1, 100), (3, 5), (7, 7), (16, 9), (2, 65)] {
            let a: Vec<u8> = (0..r * c).map(|_| rng.random_range(0..2u8)).collect();
            let b: Vec<u8> = (0..r * c).map(|_| rng.random_range(0..2u8)).collect();
            assert_eq!(
                cross_correlation_ntt(&a, &b, r, c),
                cross_correlation_bits(&a, &b, r, c),
                "{r} x {c}"
            );
        }
        // All ones: every value is the cell count.
        let ones = vec![1u8; 5000];
        assert!(periodic_autocorrelation(&ones).iter().all(|&v| v == 5000));
    }

    fn naive(a: &[u8], b: &[u8], r: usize, c: usize) -> Vec<u64> {
        let mut out = vec![0; r * c];
        for u in 0..r {
            for v in 0..c {
                let mut s = 0;
                for i in 0..r {
                    for j in 0..c {
                        s += (a[i * c + j] * b[((i + u) % r) * c + (j + v) % c]) as u64;
                    }
                }
                out[u * c + v] = s;
            }
        }
        out
    }

    #[test]
    fn bitset_correlation_matches_naive() {
        let (r, c) = (5, 70);
        let a: Vec<u8> = (0..r * c).map(|i| ((i * 31 + 7) % 5 < 2) as u8).collect();
        let b: Vec<u8> = (0..r * c).map(|i| ((i * 17 + 3) % 7 < 3) as u8).collect();
        assert_eq!(cross_correlation(&a, &b, r, c), naive(&a, &b, r, c));
        let row: Vec<u8> = a[..c].to_vec();
        assert_eq!(periodic_autocorrelation(&row), naive(&row, &row, 1, c));
    }

    #[test]
    fn row_distances_count_differing_cells_directly() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for n in [1usize, 2, 3, 7, 12, 31, 64] {
            let a: Vec<u8> = (0..n).map(|_| rng.random_range(0..2u8)).collect();
            let mut direct = std::collections::BTreeMap::new();
            for u in 1..n {
                let d = (0..n).filter(|&t| a[t] != a[(t + u) % n]).count() as u64;
                *direct.entry(d).or_insert(0usize) += 1;
            }
            assert_eq!(row_distances(&a), direct.into_iter().collect::<Vec<_>>(), "n = {n}");
        }
        // The Paley mask of Fig 3-3 (n = 11, 0 included): every pair of rows differs in 6 places.
        let paley11 = crate::families::residue::paley(11, true);
        assert_eq!(row_distances(&paley11), vec![(6, 10)]);
    }
}
