//! Exact periodic correlations of 0/1 arrays (1D rows or 2D arrays).
//!
//! `R(u, v) = sum_{i,j} a[i][j] b[(i+u) mod r][(j+v) mod c]`, in integers.
//! For `b = a` this is the periodic autocorrelation whose discrete Fourier
//! transform is `|a_hat|^2` (Wiener-Khinchin), the basis of the exact flatness
//! test of seed sections 3.2.2 and 3.17.2.

use super::bits::BitRow;
use rayon::prelude::*;

/// Periodic cross-correlation of two 0/1 arrays of the same shape `rows x cols`
/// (row-major). Returns `R` row-major, `R[u * cols + v]`. Cost `O(r^2 c^2 / 64)`.
pub fn cross_correlation(a: &[u8], b: &[u8], rows: usize, cols: usize) -> Vec<u64> {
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

/// Periodic autocorrelation `R(u) = sum_j a_j a_{(j+u) mod n}` of a 0/1 row.
/// Cost `O(n^2 / 64)`, parallel over shifts.
pub fn periodic_autocorrelation(a: &[u8]) -> Vec<u64> {
    let row = BitRow::from_cells(a);
    (0..a.len())
        .into_par_iter()
        .map(|u| row.and_count(&row.rotated(u)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
