//! Determinants of {+-1} matrices (thesis 3.2.1): the power of two that divides them, and the
//! orders where Hadamard's bound `m^(m/2)` is attained (Sylvester's powers of two, Paley's
//! `q + 1`).
//!
//! Divisibility: subtract the first row of an order-`m` {+-1} matrix from each other row. The
//! determinant is unchanged and the `m - 1` other rows now have entries in `{0, +-2}`, so
//! `2^(m-1)` divides it. With `m = n + 1` this is the thesis' "an `(n+1) x (n+1)` {+-1} matrix
//! always has determinant divisible by `2^n`".

use super::det::{bareiss_in_place, DetError};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// The 2-adic valuations of the determinants of a set of {+-1} matrices of one order.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TwoAdic {
    /// The order `m`.
    pub order: usize,
    /// Matrices examined.
    pub matrices: u64,
    /// Of them, nonsingular.
    pub nonsingular: u64,
    /// The smallest power of two dividing a nonzero determinant (`None` when all are zero).
    pub min_valuation: Option<u32>,
    /// The largest `|det|` seen.
    pub max_abs_det: i128,
    /// Every matrix of the order (`true`) or a seeded sample.
    pub exhaustive: bool,
}

/// The largest order [`two_adic_exhaustive`] scans (`2^25` matrices).
pub const MAX_EXHAUSTIVE_ORDER: usize = 5;

/// The largest order [`two_adic_random`] takes (exact Bareiss in `i128` stays exact: the bound
/// `m^(m/2)` and every Bareiss minor fit below `m = 16`).
pub const MAX_RANDOM_ORDER: usize = 16;

fn det_of_bits(bits: u64, m: usize) -> Result<i128, DetError> {
    let mut a = [[0i128; 16]; 16];
    for (i, row) in a.iter_mut().enumerate().take(m) {
        for (j, slot) in row.iter_mut().enumerate().take(m) {
            *slot = if (bits >> (i * m + j)) & 1 == 1 { 1 } else { -1 };
        }
    }
    bareiss_in_place(&mut a[..m])
        .ok_or_else(|| DetError::TooLarge(format!("i128 overflow in an order-{m} {{+-1}} determinant")))
}

fn summarise(order: usize, dets: Vec<i128>, exhaustive: bool) -> TwoAdic {
    let nonzero: Vec<i128> = dets.iter().copied().filter(|&d| d != 0).collect();
    TwoAdic {
        order,
        matrices: dets.len() as u64,
        nonsingular: nonzero.len() as u64,
        min_valuation: nonzero.iter().map(|d| d.trailing_zeros()).min(),
        max_abs_det: dets.iter().map(|d| d.abs()).max().unwrap_or(0),
        exhaustive,
    }
}

/// Every {+-1} matrix of order `1 <= m <= 5`, exact (Bareiss in `i128`).
pub fn two_adic_exhaustive(m: usize) -> Result<TwoAdic, DetError> {
    if !(1..=MAX_EXHAUSTIVE_ORDER).contains(&m) {
        return Err(DetError::TooLarge(format!(
            "the exhaustive scan takes orders 1..={MAX_EXHAUSTIVE_ORDER}; got {m}"
        )));
    }
    let dets: Result<Vec<i128>, DetError> = (0..1u64 << (m * m))
        .into_par_iter()
        .map(|b| det_of_bits(b, m))
        .collect();
    Ok(summarise(m, dets?, true))
}

/// `samples` uniformly random {+-1} matrices of order `1 <= m <= 16` from `seed`, exact.
pub fn two_adic_random(m: usize, samples: u64, seed: u64) -> Result<TwoAdic, DetError> {
    if !(1..=MAX_RANDOM_ORDER).contains(&m) {
        return Err(DetError::TooLarge(format!(
            "random {{+-1}} matrices take orders 1..={MAX_RANDOM_ORDER}; got {m}"
        )));
    }
    let dets: Result<Vec<i128>, DetError> = (0..samples)
        .into_par_iter()
        .map(|s| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (m as u64) << 32 ^ s.wrapping_mul(0x9e37_79b9));
            // m^2 <= 256 bits: four words.
            let words: Vec<u64> = (0..4).map(|_| rng.random::<u64>()).collect();
            let mut a = [[0i128; 16]; 16];
            for (i, row) in a.iter_mut().enumerate().take(m) {
                for (j, slot) in row.iter_mut().enumerate().take(m) {
                    let k = i * m + j;
                    *slot = if (words[k / 64] >> (k % 64)) & 1 == 1 { 1 } else { -1 };
                }
            }
            bareiss_in_place(&mut a[..m]).ok_or_else(|| DetError::TooLarge(format!("i128 overflow at order {m}")))
        })
        .collect();
    Ok(summarise(m, dets?, false))
}

/// Sylvester's Hadamard matrix of order `2^k` (`k <= 12`): `H_1 = [1]`,
/// `H_(2m) = [[H_m, H_m], [H_m, -H_m]]`.
pub fn sylvester(k: u32) -> Vec<Vec<i8>> {
    let m = 1usize << k.min(12);
    (0..m)
        .map(|i| {
            (0..m)
                .map(|j| if (i & j).count_ones() % 2 == 0 { 1 } else { -1 })
                .collect()
        })
        .collect()
}

/// Paley's construction I for a prime `q = 3 (mod 4)`: the bordered matrix of order `q + 1`
/// whose core is the circulant of the Paley sequence (thesis 3.2.2, Theorem 1 (1)).
pub fn paley_one(q: u64) -> Option<Vec<Vec<i8>>> {
    if q % 4 != 3 || !crate::numtheory::is_prime(q) {
        return None;
    }
    Some(super::hadamard::bordered_hadamard(&crate::families::residue::paley(
        q, true,
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    // The valuations against a direct count: at order 2 the determinants are 0 or +-2 (16
    // matrices, 8 nonsingular); at order 3, 0 or +-4 (the maximum of A003433 order 3 is 4).
    #[test]
    fn small_orders_have_the_determinants_counted_by_hand() {
        let t2 = two_adic_exhaustive(2).unwrap();
        assert_eq!(
            (t2.matrices, t2.nonsingular, t2.min_valuation, t2.max_abs_det),
            (16, 8, Some(1), 2)
        );
        let t3 = two_adic_exhaustive(3).unwrap();
        assert_eq!((t3.matrices, t3.min_valuation, t3.max_abs_det), (512, Some(2), 4));
        // Order 4: the maximum is Hadamard's 4^2 = 16.
        assert_eq!(two_adic_exhaustive(4).unwrap().max_abs_det, 16);
        assert!(two_adic_exhaustive(6).is_err());
    }

    #[test]
    fn sylvester_and_paley_are_hadamard() {
        for k in 0..6 {
            assert!(super::super::hadamard::is_hadamard(&sylvester(k)));
        }
        for q in [3, 7, 11, 19, 23] {
            assert!(super::super::hadamard::is_hadamard(&paley_one(q).unwrap()), "q = {q}");
        }
        assert!(paley_one(13).is_none() && paley_one(15).is_none());
        // A matrix that is not Hadamard is recognised as such (the test can fail).
        let mut h = sylvester(3);
        h[2][5] = -h[2][5];
        assert!(!super::super::hadamard::is_hadamard(&h));
    }
}
