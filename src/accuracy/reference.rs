//! High-precision references for the accuracy tables and their tests: arbitrary-precision
//! floating point (astro-float, pure Rust) at 320 bits, about 96 decimal digits, so that a
//! reference is exact to far below the `2^-53` of the values it judges. Used only by
//! `umbra accuracy` and the tests, never by the functions under test.
//!
//! The special functions are written here from their series, independently of
//! `info::special`:
//! - `e^x E1(x)`: the convergent series `E1(x) = -gamma - ln x - sum_(k>=1) (-x)^k / (k k!)` for
//!   `x < 64`, carried with `x log2(e)` extra bits against its cancellation; the asymptotic series
//!   `e^x E1(x) = sum_k (-1)^k k! / x^(k+1)`, stopped at its smallest term, for `x >= 64` (the
//!   first omitted term is below `e^-x sqrt(2 pi x) / x`, under `1e-26` there);
//! - `Li2(x)`: the power series `sum x^k / k^2` for `|x| <= 1/2`, reached by inversion, Landen's
//!   identity and Euler's reflection, each exact, evaluated at full precision;
//! - integrals: composite Gauss-Legendre with nodes refined by Newton's method at full precision.

use astro_float_num::{BigFloat, Consts, Radix, RoundingMode};

/// Working precision in bits.
pub const BITS: usize = 320;

/// Euler's constant to 70 digits (OEIS A001620), for the series of `E1`.
const EULER_GAMMA: &str = "0.5772156649015328606065120900824024310421593359399235988057672348848677";

const RM: RoundingMode = RoundingMode::ToEven;

/// A reference calculator: precision and the constants cache.
pub struct Reference {
    p: usize,
    cc: Consts,
}

/// A high-precision number.
pub type Big = BigFloat;

impl Reference {
    /// A calculator at [`BITS`] bits.
    pub fn new() -> Reference {
        Reference {
            p: BITS,
            cc: Consts::new().expect("the constants cache allocates"),
        }
    }

    /// `x` exactly (every double is a binary fraction). Subnormal doubles are scaled into the
    /// normal range first (the conversion of a subnormal is off by a factor 2 in astro-float
    /// 0.3; the tests pin this).
    pub fn num(&self, x: f64) -> Big {
        if x != 0.0 && x.abs() < f64::MIN_POSITIVE {
            let scale = 2f64.powi(64);
            let big = BigFloat::from_f64(x * scale, self.p);
            return big.div(&BigFloat::from_f64(scale, self.p), self.p, RM);
        }
        BigFloat::from_f64(x, self.p)
    }

    /// The nearest double to `x` (decimal string with every digit, parsed with correct rounding).
    pub fn to_f64(&mut self, x: &Big) -> f64 {
        if x.is_zero() {
            return 0.0;
        }
        x.format(Radix::Dec, RoundingMode::None, &mut self.cc)
            .ok()
            .and_then(|s| s.parse::<f64>().ok())
            .unwrap_or(f64::NAN)
    }

    /// `a + b`, `a - b`, `a b`, `a / b`.
    pub fn add(&self, a: &Big, b: &Big) -> Big {
        a.add(b, self.p, RM)
    }
    /// `a - b`.
    pub fn sub(&self, a: &Big, b: &Big) -> Big {
        a.sub(b, self.p, RM)
    }
    /// `a b`.
    pub fn mul(&self, a: &Big, b: &Big) -> Big {
        a.mul(b, self.p, RM)
    }
    /// `a / b`.
    pub fn div(&self, a: &Big, b: &Big) -> Big {
        a.div(b, self.p, RM)
    }
    /// `ln x`.
    pub fn ln(&mut self, x: &Big) -> Big {
        x.ln(self.p, RM, &mut self.cc)
    }
    /// `e^x`.
    pub fn exp(&mut self, x: &Big) -> Big {
        x.exp(self.p, RM, &mut self.cc)
    }
    /// `sqrt x`.
    pub fn sqrt(&self, x: &Big) -> Big {
        x.sqrt(self.p, RM)
    }
    /// `ln(1 + x)`; for `|x| < 2^-120` the series `x - x^2/2 + x^3/3`, since `1 + x` would round
    /// to 1 at this precision.
    pub fn ln1p(&mut self, x: &Big) -> Big {
        if x.is_zero() {
            return x.clone();
        }
        if x.exponent().is_some_and(|e| e < -120) {
            let x2 = self.mul(x, x);
            let x3 = self.mul(&x2, x);
            let t = self.sub(x, &self.div(&x2, &self.num(2.0)));
            return self.add(&t, &self.div(&x3, &self.num(3.0)));
        }
        let one = self.num(1.0);
        let s = self.add(&one, x);
        self.ln(&s)
    }
    /// `log2 x`.
    pub fn log2(&mut self, x: &Big) -> Big {
        let l = self.ln(x);
        let two = self.num(2.0);
        let l2 = self.ln(&two);
        self.div(&l, &l2)
    }
    /// `ln 2`.
    pub fn ln2(&mut self) -> Big {
        let two = self.num(2.0);
        self.ln(&two)
    }
    /// `pi`.
    pub fn pi(&mut self) -> Big {
        self.cc.pi(self.p, RM)
    }

    fn euler_gamma(&mut self) -> Big {
        BigFloat::parse(EULER_GAMMA, Radix::Dec, self.p, RM, &mut self.cc)
    }

    /// `e^x E1(x)` for `x > 0` (see the module notes).
    pub fn exp_e1(&mut self, x: f64) -> Big {
        assert!(x > 0.0 && x.is_finite());
        if x >= 64.0 {
            let xb = self.num(x);
            let one = self.num(1.0);
            let mut term = self.div(&one, &xb); // k!/x^(k+1) at k = 0
            let mut sum = term.clone();
            let mut k = 1.0;
            loop {
                let kb = self.num(k);
                let next = self.div(&self.mul(&term, &kb), &xb);
                // Stop at the smallest term of the asymptotic series, or when it is negligible.
                if next.abs_cmp(&term).is_some_and(|c| c >= 0) || k > 4.0 * x {
                    break;
                }
                let rel = self.div(&next, &sum);
                term = next;
                sum = if (k as u64) % 2 == 1 {
                    self.sub(&sum, &term)
                } else {
                    self.add(&sum, &term)
                };
                if self.to_f64(&rel).abs() < 1e-90 {
                    break;
                }
                k += 1.0;
            }
            return sum;
        }
        // The series needs about x log2(e) bits against cancellation.
        let extra = (x * std::f64::consts::LOG2_E).ceil() as usize + 64;
        let mut hi = Reference {
            p: self.p + extra,
            cc: Consts::new().expect("the constants cache allocates"),
        };
        let xb = hi.num(x);
        let mut term = hi.num(1.0); // (-x)^k / k!
        let mut sum = hi.num(0.0);
        let neg_x = hi.num(-x);
        let mut k = 1.0;
        loop {
            term = hi.div(&hi.mul(&term, &neg_x), &hi.num(k));
            let add = hi.div(&term, &hi.num(k));
            sum = hi.add(&sum, &add);
            if k > x && hi.to_f64(&hi.div(&add, &sum)).abs() < 1e-100 {
                break;
            }
            k += 1.0;
        }
        let g = hi.euler_gamma();
        let lnx = hi.ln(&xb);
        let e1 = hi.sub(&hi.sub(&hi.num(0.0), &hi.add(&g, &lnx)), &sum);
        let ex = hi.exp(&xb);
        let r = hi.mul(&e1, &ex);
        r.add(&BigFloat::from_f64(0.0, self.p), self.p, RM)
    }

    /// `Li2(x)` for `x <= 1` (see the module notes).
    pub fn li2(&mut self, x: f64) -> Big {
        let xb = self.num(x);
        self.li2_big(&xb)
    }

    /// `Li2(x)` of a high-precision argument.
    pub fn li2_big(&mut self, x: &Big) -> Big {
        let xf = self.to_f64(x);
        let one = self.num(1.0);
        let pi = self.pi();
        let pi2_6 = self.div(&self.mul(&pi, &pi), &self.num(6.0));
        if xf < -1.0 {
            // Li2(x) = -pi^2/6 - ln^2(-x)/2 - Li2(1/x).
            let l = self.ln(&x.neg());
            let inv = self.div(&one, x);
            let r = self.li2_big(&inv);
            let half_l2 = self.div(&self.mul(&l, &l), &self.num(2.0));
            return self.sub(&self.sub(&pi2_6.neg(), &half_l2), &r);
        }
        if xf < -0.5 {
            // Landen: Li2(x) = -Li2(x/(x-1)) - ln^2(1-x)/2.
            let y = self.div(x, &self.sub(x, &one));
            let l = self.ln(&self.sub(&one, x));
            let r = self.li2_big(&y);
            let half_l2 = self.div(&self.mul(&l, &l), &self.num(2.0));
            return self.sub(&r.neg(), &half_l2);
        }
        if xf > 0.5 {
            // Euler: Li2(x) = pi^2/6 - ln(x) ln(1-x) - Li2(1-x).
            let y = self.sub(&one, x);
            if y.is_zero() {
                return pi2_6;
            }
            let (lx, ly) = (self.ln(x), self.ln(&y));
            let prod = self.mul(&lx, &ly);
            let r = self.li2_big(&y);
            return self.sub(&self.sub(&pi2_6, &prod), &r);
        }
        let mut power = x.clone();
        let mut sum = self.num(0.0);
        let mut k = 1.0;
        loop {
            let add = self.div(&power, &self.num(k * k));
            sum = self.add(&sum, &add);
            if sum.is_zero() || self.to_f64(&self.div(&add, &sum)).abs() < 1e-100 {
                break;
            }
            power = self.mul(&power, x);
            k += 1.0;
        }
        sum
    }

    /// Gauss-Legendre nodes and weights on `[-1, 1]` with `m` points, refined by Newton's method
    /// at full precision from double-precision starting values.
    pub fn gauss_legendre(&mut self, m: usize) -> Vec<(Big, Big)> {
        let mut out = Vec::with_capacity(m);
        for i in 0..m {
            let guess = (std::f64::consts::PI * (i as f64 + 0.75) / (m as f64 + 0.5)).cos();
            let mut x = self.num(guess);
            let mut dp = self.num(0.0);
            for _ in 0..8 {
                let (p, d) = self.legendre(m, &x);
                x = self.sub(&x, &self.div(&p, &d));
                dp = d;
            }
            let (_, d) = self.legendre(m, &x);
            dp = if d.is_zero() { dp } else { d };
            let one = self.num(1.0);
            let w = self.div(
                &self.num(2.0),
                &self.mul(&self.sub(&one, &self.mul(&x, &x)), &self.mul(&dp, &dp)),
            );
            out.push((x, w));
        }
        out
    }

    /// `P_m(x)` and `P_m'(x)` by the three-term recurrence.
    fn legendre(&self, m: usize, x: &Big) -> (Big, Big) {
        let (mut p0, mut p1) = (self.num(1.0), x.clone());
        for k in 2..=m {
            let kf = k as f64;
            let a = self.mul(&self.mul(&self.num(2.0 * kf - 1.0), x), &p1);
            let b = self.mul(&self.num(kf - 1.0), &p0);
            let p2 = self.div(&self.sub(&a, &b), &self.num(kf));
            p0 = p1;
            p1 = p2;
        }
        let one = self.num(1.0);
        let mf = self.num(m as f64);
        let d = self.div(
            &self.mul(&mf, &self.sub(&self.mul(x, &p1), &p0)),
            &self.sub(&self.mul(x, x), &one),
        );
        (p1, d)
    }

    /// `int_a^b f(t) dt` by composite Gauss-Legendre: `pieces` equal pieces of `m` nodes each.
    pub fn integrate(
        &mut self,
        a: f64,
        b: f64,
        pieces: usize,
        m: usize,
        f: &mut dyn FnMut(&mut Reference, &Big) -> Big,
    ) -> Big {
        let (ab, bb) = (self.num(a), self.num(b));
        self.integrate_big(&ab, &bb, pieces, m, f)
    }

    /// [`Reference::integrate`] between high-precision end points.
    pub fn integrate_big(
        &mut self,
        ab: &Big,
        bb: &Big,
        pieces: usize,
        m: usize,
        f: &mut dyn FnMut(&mut Reference, &Big) -> Big,
    ) -> Big {
        let (ab, bb) = (ab.clone(), bb.clone());
        let gl = self.gauss_legendre(m);
        let h = self.div(&self.sub(&bb, &ab), &self.num(pieces as f64));
        let half = self.div(&h, &self.num(2.0));
        let mut sum = self.num(0.0);
        for piece in 0..pieces {
            let lo = self.add(&ab, &self.mul(&h, &self.num(piece as f64)));
            let mid = self.add(&lo, &half);
            for (x, w) in &gl {
                let t = self.add(&mid, &self.mul(&half, x));
                let v = f(self, &t);
                sum = self.add(&sum, &self.mul(w, &v));
            }
        }
        self.mul(&sum, &half)
    }
}

impl Default for Reference {
    fn default() -> Self {
        Reference::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values() {
        let mut r = Reference::new();
        // e E1(1) = 0.596347362323194074341078499369279376074... (Abramowitz and Stegun 5.1).
        let v = r.exp_e1(1.0);
        assert!((r.to_f64(&v) - 0.596_347_362_323_194_1).abs() < 1e-16);
        // Li2(-1) = -pi^2/12, Li2(1/2) = pi^2/12 - ln^2(2)/2.
        let pi = std::f64::consts::PI;
        let a = r.li2(-1.0);
        assert!((r.to_f64(&a) + pi * pi / 12.0).abs() < 1e-16);
        let b = r.li2(0.5);
        assert!((r.to_f64(&b) - (pi * pi / 12.0 - 0.5 * 2f64.ln().powi(2))).abs() < 3e-16);
    }

    #[test]
    fn subnormal_and_tiny_arguments_are_exact() {
        let mut r = Reference::new();
        // 5e-324 is 2^-1074; times 2^1074 it is 1.
        let x = r.num(5e-324);
        let one = r.mul(&x, &BigFloat::from_f64(2f64.powi(1023), BITS));
        let one = r.mul(&one, &BigFloat::from_f64(2f64.powi(51), BITS));
        assert_eq!(r.to_f64(&one), 1.0);
        let t = r.num(1e-300);
        let l = r.ln1p(&t);
        assert_eq!(r.to_f64(&l), 1e-300);
    }

    #[test]
    fn the_two_e1_series_meet_at_their_switch() {
        // The series at 63.999999 and the asymptotic series at 64 must agree to the derivative,
        // which the function itself gives: f(x) = e^x E1(x) satisfies f' = f - 1/x.
        let mut r = Reference::new();
        let a = r.exp_e1(64.0);
        let b = r.exp_e1(63.999_999);
        let (a, b) = (r.to_f64(&a), r.to_f64(&b));
        let slope = a - 1.0 / 64.0;
        assert!(((a - b) / 1e-6 - slope).abs() < 1e-9, "{a} {b}");
    }

    #[test]
    fn gauss_legendre_integrates_polynomials_and_smooth_functions() {
        let mut r = Reference::new();
        // int_0^1 t^9 dt = 1/10 exactly with 5 nodes; int_0^1 e^t dt = e - 1.
        let v = r.integrate(0.0, 1.0, 1, 5, &mut |r, t| t.powi(9, r.p, RM));
        assert!((r.to_f64(&v) - 0.1).abs() < 1e-30);
        let e = r.integrate(0.0, 1.0, 2, 16, &mut |r, t| r.exp(t));
        assert!((r.to_f64(&e) - (std::f64::consts::E - 1.0)).abs() < 4e-16);
    }
}
