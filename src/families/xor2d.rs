//! The XOR outer product of two 0/1 sequences (thesis 3.17.2): `C[i][j] = a_i xor b_j`.
//!
//! For flat `a` (length `n`, weight `(n+1)/2`) and `b` (length `m`, weight
//! `(m+1)/2`), writing `s = 1 - 2a`, `t = 1 - 2b` gives `C = (1 - s t^T) / 2`, so
//! `|C_hat(i,j)| = |s_hat_i| |t_hat_j| / 2` away from DC: `sqrt((n+1)(m+1))/2`
//! (AC-AC), `sqrt(m+1)/2` and `sqrt(n+1)/2` (DC-AC, AC-DC), and the DC term is the
//! weight `(nm - 1)/2`. The exact values are certified by
//! [`crate::exact::diffset::spectrum_2d`].

/// Row-major `a.len() x b.len()` array `a_i xor b_j`.
pub fn xor_outer(a: &[u8], b: &[u8]) -> Vec<u8> {
    a.iter().flat_map(|&x| b.iter().map(move |&y| x ^ y)).collect()
}
