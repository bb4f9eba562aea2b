//! Exact rank of an integer matrix by fraction-free (Bareiss) elimination with row pivoting,
//! in checked `i128` arithmetic: every intermediate is a minor of the input, so for 0/1
//! matrices up to 30 x 30 it stays below Hadamard's bound `30^15 < 2^74`. `None` on overflow.

/// Rank of the `rows x cols` row-major integer matrix `m` (exact).
pub fn rank_i128(m: &[i128], rows: usize, cols: usize) -> Option<usize> {
    assert_eq!(m.len(), rows * cols, "shape");
    let mut a = m.to_vec();
    let mut rank = 0;
    let mut prev = 1i128;
    for c in 0..cols {
        if rank == rows {
            break;
        }
        let Some(p) = (rank..rows).find(|&r| a[r * cols + c] != 0) else {
            continue;
        };
        if p != rank {
            for k in 0..cols {
                a.swap(p * cols + k, rank * cols + k);
            }
        }
        let piv = a[rank * cols + c];
        for r in rank + 1..rows {
            let f = a[r * cols + c];
            for k in c..cols {
                let v = a[r * cols + k]
                    .checked_mul(piv)?
                    .checked_sub(f.checked_mul(a[rank * cols + k])?)?;
                a[r * cols + k] = v / prev;
            }
        }
        prev = piv;
        rank += 1;
    }
    Some(rank)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranks_of_known_matrices() {
        assert_eq!(rank_i128(&[1, 2, 3, 2, 4, 6, 1, 0, 1], 3, 3), Some(2));
        assert_eq!(rank_i128(&[0, 0, 0, 0], 2, 2), Some(0));
        assert_eq!(rank_i128(&[0, 1, 1, 0], 2, 2), Some(2));
        assert_eq!(rank_i128(&[1, 1, 1, 1, 1, 1], 2, 3), Some(1));
        // Vandermonde 5 x 5 on distinct nodes is full rank.
        let v: Vec<i128> = (0..5).flat_map(|i: i128| (0..5).map(move |k| (i + 2).pow(k))).collect();
        assert_eq!(rank_i128(&v, 5, 5), Some(5));
    }
}
