//! Complex quadratic ("chirp", phase-array) sequences of thesis 3.22.
//!
//! Entries are roots of unity `exp(2 pi i e_k / (2n))`, represented exactly by
//! their exponents `e_k mod 2n`. Two readings of the thesis' garbled formula:
//! - [`ChirpRule::ByLengthParity`] (Zadoff-Chu): `e_k = k(k-1)` for odd `n`,
//!   `e_k = (k-1)^2` for even `n`;
//! - [`ChirpRule::ByIndexParity`], the literal OCR reading: `e_k = k^2 - k` for odd
//!   `k`, `e_k = k^2 - 2k + 1` for even `k`, whatever `n`.
//!
//! Which of them is flat is decided exactly in [`crate::exact::phase`].

/// Which reading of the thesis' formula to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChirpRule {
    /// Choose the quadratic by the parity of the length `n` (Zadoff-Chu).
    ByLengthParity,
    /// Choose the quadratic by the parity of the index `k` (literal OCR reading).
    ByIndexParity,
}

/// Exponents `e_k mod 2n`, `k = 0..n-1`, of the chirp of length `n`.
pub fn chirp_exponents(n: u64, rule: ChirpRule) -> Vec<u64> {
    let m = 2 * n;
    (0..n)
        .map(|k| {
            let odd_branch = match rule {
                ChirpRule::ByLengthParity => n % 2 == 1,
                ChirpRule::ByIndexParity => k % 2 == 1,
            };
            let k2 = (k as u128 * k as u128 % m as u128) as u64;
            if odd_branch {
                (k2 + m - k % m) % m
            } else {
                (k2 + 2 * m - (2 * k) % m + 1) % m
            }
        })
        .collect()
}
