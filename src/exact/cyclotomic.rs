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
    phi_divides(&mut b, budget)
}

/// Whether `Phi_d` divides `b(x) = sum b_r x^r`, `d = b.len() >= 2` (so `b(zeta_d) = 0` for a
/// primitive `d`-th root of unity); `b` is overwritten with the remainder.
fn phi_divides(b: &mut [i128], budget: u128) -> Result<bool, CyclotomicError> {
    let d = b.len();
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

/// The operations [`dft2_vanishes`] spends on frequency `(k, l)` of a `rows x cols` sequence:
/// the fold (`rows cols`) plus the division by `Phi_L`, `L = lcm(d1, d2)`.
pub fn dft2_cost(rows: usize, cols: usize, k: usize, l: usize) -> u128 {
    let big_l = dft2_order(rows, cols, k, l);
    (rows * cols) as u128 + big_l as u128 * big_l as u128
}

/// The order `L = lcm(d1, d2)` of the root of unity that frequency `(k, l)` of a `rows x cols`
/// grid evaluates at: `d1 = rows / gcd(rows, k)`, `d2 = cols / gcd(cols, l)`.
pub fn dft2_order(rows: usize, cols: usize, k: usize, l: usize) -> usize {
    let d1 = rows / num_integer::gcd(rows, k % rows);
    let d2 = cols / num_integer::gcd(cols, l % cols);
    num_integer::lcm(d1, d2)
}

/// Whether the 2D DFT `A(k, l) = sum_(i, j) a_(i j) w_r^(i k) w_c^(j l)` of an integer
/// `rows x cols` array (row-major), `w_r = e^(-2 pi i / rows)`, `w_c = e^(-2 pi i / cols)`,
/// vanishes exactly (thesis 3.8, the 2D spectrum of eq 3.17).
///
/// `w_r^k` is a primitive `d1`-th root and `w_c^l` a primitive `d2`-th root of unity; both are
/// powers of `z = e^(-2 pi i / L)`, `L = lcm(d1, d2)`: `w_r^(i k) = z^(i k L / rows)` and
/// `w_c^(j l) = z^(j l L / cols)` (both exponents are integers because `rows / d1` divides `k`
/// and `cols / d2` divides `l`). So `A(k, l) = B(z)` with `B(x) = sum a_(i j) x^(e_(i j) mod L)`,
/// `e_(i j) = i k L / rows + j l L / cols`, and `z` is a primitive `L`-th root: `A(k, l) = 0`
/// exactly when `Phi_L` divides `B`. `budget` caps the operations of the division.
pub fn dft2_vanishes(
    a: &[i64],
    rows: usize,
    cols: usize,
    k: usize,
    l: usize,
    budget: u128,
) -> Result<bool, CyclotomicError> {
    debug_assert_eq!(a.len(), rows * cols);
    let big_l = dft2_order(rows, cols, k, l).max(1);
    // Exponent steps modulo L: k L / rows and l L / cols (integers, see above).
    let step_i = ((k % rows) as u128 * big_l as u128 / rows as u128) as usize % big_l;
    let step_j = ((l % cols) as u128 * big_l as u128 / cols as u128) as usize % big_l;
    let mut b = vec![0i128; big_l];
    for i in 0..rows {
        let base = (i as u128 * step_i as u128 % big_l as u128) as usize;
        let mut e = base;
        for j in 0..cols {
            b[e] += a[i * cols + j] as i128;
            e += step_j;
            if e >= big_l {
                e -= big_l;
            }
        }
    }
    if big_l == 1 {
        return Ok(b[0] == 0);
    }
    phi_divides(&mut b, budget)
}

/// The Galois orbit of frequency `(k, l)` of a `rows x cols` grid: `(t k mod rows, t l mod cols)`
/// for every `t` coprime to `L` ([`dft2_order`]). The automorphism `z -> z^t` of `Q(z)` maps
/// `A(k, l)` to `A(t k, t l)`, so one exact decision holds for the whole orbit.
pub fn dft2_orbit(rows: usize, cols: usize, k: usize, l: usize) -> Vec<(usize, usize)> {
    let big_l = dft2_order(rows, cols, k, l).max(1);
    let mut out: Vec<(usize, usize)> = (1..=big_l)
        .filter(|&t| num_integer::gcd(t, big_l) == 1)
        .map(|t| {
            (
                (t as u128 * k as u128 % rows as u128) as usize,
                (t as u128 * l as u128 % cols as u128) as usize,
            )
        })
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

/// Exact zero decisions for the 2D DFT of one integer array, with the two structures that make
/// most exact zeros decided cheaply (thesis 3.8: tiled and separable masks).
///
/// - **Periods.** If the array repeats with minimal periods `(p_r, p_c)` (`p_r | rows`,
///   `p_c | cols`), `A(k, l) = 0` unless `rows / p_r` divides `k` and `cols / p_c` divides `l`,
///   and there `A(k, l) = (rows cols / (p_r p_c)) T(k p_r / rows, l p_c / cols)` for the tile `T`.
/// - **Rank one.** If the tile is `t_ij = u_i v_j / t_(i0 j0)` (rank one; `u` its column `j0`,
///   `v` its row `i0`, both integer), `T(k, l) = U(k) V(l) / t_(i0 j0)`: zero exactly when
///   `U(k) = 0` or `V(l) = 0`, two 1D decisions ([`dft_vanishes`]).
/// - Otherwise one [`dft2_vanishes`] per Galois orbit of the tile's frequencies.
#[derive(Debug, Clone)]
pub struct ZeroOracle2d {
    rows: usize,
    cols: usize,
    tile: Vec<i64>,
    tile_rows: usize,
    tile_cols: usize,
    /// `(u, v)` when the tile has rank one.
    factors: Option<(Vec<i64>, Vec<i64>)>,
    /// Per tile frequency: 0 undecided, 1 zero, 2 nonzero.
    state: Vec<u8>,
    /// 1D decisions of `u` and `v` by frequency (0 undecided, 1 zero, 2 nonzero).
    u_state: Vec<u8>,
    v_state: Vec<u8>,
}

fn minimal_period(len: usize, same: impl Fn(usize) -> bool) -> usize {
    (1..=len).find(|&p| len % p == 0 && same(p)).unwrap_or(len)
}

impl ZeroOracle2d {
    /// Analyse a `rows x cols` integer array (row-major).
    pub fn new(a: &[i64], rows: usize, cols: usize) -> Self {
        assert_eq!(
            a.len(),
            rows * cols,
            "ZeroOracle2d: {} cells do not fill {rows} x {cols}",
            a.len()
        );
        let pr = minimal_period(rows, |p| {
            (0..rows * cols).all(|c| a[c] == a[((c / cols + p) % rows) * cols + c % cols])
        });
        let pc = minimal_period(cols, |p| {
            (0..rows * cols).all(|c| a[c] == a[(c / cols) * cols + (c % cols + p) % cols])
        });
        let tile: Vec<i64> = (0..pr * pc).map(|c| a[(c / pc) * cols + c % pc]).collect();
        let factors = tile.iter().position(|&x| x != 0).and_then(|first| {
            let (i0, j0) = (first / pc, first % pc);
            let pivot = tile[first] as i128;
            let rank_one = (0..pr * pc).all(|c| {
                let (i, j) = (c / pc, c % pc);
                tile[c] as i128 * pivot == tile[i * pc + j0] as i128 * tile[i0 * pc + j] as i128
            });
            rank_one.then(|| {
                let u: Vec<i64> = (0..pr).map(|i| tile[i * pc + j0]).collect();
                let v: Vec<i64> = (0..pc).map(|j| tile[i0 * pc + j]).collect();
                (u, v)
            })
        });
        ZeroOracle2d {
            rows,
            cols,
            state: vec![0; pr * pc],
            u_state: vec![0; pr],
            v_state: vec![0; pc],
            tile,
            tile_rows: pr,
            tile_cols: pc,
            factors,
        }
    }

    /// The tile's minimal periods `(p_r, p_c)` and whether it has rank one.
    pub fn structure(&self) -> (usize, usize, bool) {
        (self.tile_rows, self.tile_cols, self.factors.is_some())
    }

    fn decide_1d(seq: &[i64], state: &mut [u8], k: usize, budget: &mut u128) -> Option<bool> {
        if state[k] == 0 {
            let n = seq.len();
            let cost = 2 * n as u128 * n as u128;
            if cost > *budget {
                return None;
            }
            *budget -= cost;
            let z = dft_vanishes(seq, k, u128::MAX).ok()?;
            let d = n / num_integer::gcd(n, k);
            // Every frequency of the same order is a Galois conjugate.
            for (k2, s) in state.iter_mut().enumerate() {
                if n / num_integer::gcd(n, k2) == d {
                    *s = if z { 1 } else { 2 };
                }
            }
        }
        Some(state[k] == 1)
    }

    /// Whether `A(k, l) = 0` exactly; `None` when the decision would pass the remaining
    /// `budget` of operations (which it decrements).
    pub fn vanishes(&mut self, k: usize, l: usize, budget: &mut u128) -> Option<bool> {
        let (sr, sc) = (self.rows / self.tile_rows, self.cols / self.tile_cols);
        if k % sr != 0 || l % sc != 0 {
            return Some(true);
        }
        let (tk, tl) = (k / sr, l / sc);
        if let Some((u, v)) = &self.factors {
            let zu = Self::decide_1d(u, &mut self.u_state, tk, budget)?;
            if zu {
                return Some(true);
            }
            return Self::decide_1d(v, &mut self.v_state, tl, budget);
        }
        let at = tk * self.tile_cols + tl;
        if self.state[at] == 0 {
            let cost = dft2_cost(self.tile_rows, self.tile_cols, tk, tl);
            if cost > *budget {
                return None;
            }
            *budget -= cost;
            let z = dft2_vanishes(&self.tile, self.tile_rows, self.tile_cols, tk, tl, u128::MAX).ok()?;
            for (k2, l2) in dft2_orbit(self.tile_rows, self.tile_cols, tk, tl) {
                self.state[k2 * self.tile_cols + l2] = if z { 1 } else { 2 };
            }
        }
        Some(self.state[at] == 1)
    }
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

    fn direct_2d(a: &[i64], rows: usize, cols: usize, k: usize, l: usize) -> f64 {
        let (mut re, mut im) = (0.0f64, 0.0f64);
        for i in 0..rows {
            for j in 0..cols {
                let t = -2.0 * std::f64::consts::PI * ((i * k) as f64 / rows as f64 + (j * l) as f64 / cols as f64);
                re += a[i * cols + j] as f64 * t.cos();
                im += a[i * cols + j] as f64 * t.sin();
            }
        }
        (re * re + im * im).sqrt()
    }

    #[test]
    fn zeros_2d_match_a_direct_evaluation_and_are_constant_on_orbits() {
        // Every 0/1 array of 3 x 4 and 2 x 6 (4096 each), every frequency: the exact decision
        // agrees with the directly evaluated double sum wherever that is clearly zero or not.
        for (rows, cols) in [(3usize, 4usize), (2, 6)] {
            let mut zeros = 0;
            for x in 1u32..(1 << (rows * cols)) {
                let a: Vec<i64> = (0..rows * cols).map(|i| (x >> i & 1) as i64).collect();
                for k in 0..rows {
                    for l in 0..cols {
                        let m = direct_2d(&a, rows, cols, k, l);
                        let exact = dft2_vanishes(&a, rows, cols, k, l, u128::MAX).unwrap();
                        assert_eq!(exact, m < 1e-9, "{rows}x{cols} x = {x:b}, ({k}, {l}): {m}");
                        zeros += exact as usize;
                        for (k2, l2) in dft2_orbit(rows, cols, k, l) {
                            assert_eq!(dft2_vanishes(&a, rows, cols, k2, l2, u128::MAX).unwrap(), exact);
                        }
                    }
                }
            }
            assert!(zeros > 1000, "{rows}x{cols}: only {zeros} zeros exercised");
        }
        // A one-row array is the 1D test.
        let a = [1i64, 1, 1, 0, 1, 0, 0, 1, 1, 1, 0, 1, 0, 0];
        for l in 0..14 {
            assert_eq!(
                dft2_vanishes(&a, 1, 14, 0, l, u128::MAX).unwrap(),
                dft_vanishes(&a, l, u128::MAX).unwrap()
            );
        }
    }

    #[test]
    fn orbit_sizes_are_euler_phi_of_the_order_on_a_square_grid() {
        // On an n x n grid the orbit of (k, l) is {t (k, l)}: phi(L) distinct points, L its order.
        for (k, l) in [(1usize, 0usize), (2, 3), (4, 6), (0, 5)] {
            let big_l = dft2_order(12, 12, k, l);
            let phi = (1..=big_l).filter(|&t| num_integer::gcd(t, big_l) == 1).count();
            assert_eq!(dft2_orbit(12, 12, k, l).len(), phi, "({k}, {l})");
        }
    }

    #[test]
    fn the_oracle_agrees_with_the_orbit_decision_on_tiled_and_separable_arrays() {
        // Tiled, separable, tiled-separable and generic arrays: the oracle's shortcut decisions
        // equal dft2_vanishes on the full array at every frequency.
        let tile = [1i64, 0, 1, 1, 1, 0];
        let tiled: Vec<i64> = (0..24).map(|c| tile[(c / 6 % 2) * 3 + (c % 6) % 3]).collect();
        let (u, v) = ([1i64, 1, 0, 1, 0, 0], [1i64, 0, 1, 1]);
        let separable: Vec<i64> = (0..24).map(|c| u[c / 4] * v[c % 4]).collect();
        let open = vec![1i64; 24];
        let generic: Vec<i64> = (0..24).map(|c| ((c * 7 + c / 5) % 3 == 0) as i64).collect();
        for (name, a, rows, cols, want) in [
            ("tiled", &tiled, 4usize, 6usize, (2usize, 3usize, false)),
            ("separable", &separable, 6, 4, (6, 4, true)),
            ("open", &open, 4, 6, (1, 1, true)),
            ("generic", &generic, 4, 6, (4, 6, false)),
        ] {
            let mut oracle = ZeroOracle2d::new(a, rows, cols);
            assert_eq!(oracle.structure(), want, "{name}");
            let mut budget = u128::MAX;
            for k in 0..rows {
                for l in 0..cols {
                    let got = oracle.vanishes(k, l, &mut budget).unwrap();
                    assert_eq!(
                        got,
                        dft2_vanishes(a, rows, cols, k, l, u128::MAX).unwrap(),
                        "{name} ({k}, {l})"
                    );
                }
            }
        }
    }
}
