//! Property tests for the exact determinant methods (claim `hadamard-01-bound`
//! and the exact core of thesis 3.2): the three methods agree, `|det|` is
//! invariant under rotation, reversal and multipliers, and the complement
//! relation holds exactly.

use num_bigint::BigInt;
use num_traits::Signed;
use proptest::prelude::*;
use umbra::exact::det::{bareiss_det, det_circulant, Bareiss, CirculantDet, ClosedForm, Multimodular};
use umbra::exact::hadamard::cmp_hadamard_01;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 64,
        ..ProptestConfig::default()
    }
}

fn row01() -> impl Strategy<Value = Vec<i64>> {
    prop::collection::vec(0i64..2, 2..40)
}

proptest! {
    #![proptest_config(config())]

    /// Larger entries and lengths across several NTT sizes (the lazy butterflies keep values
    /// up to 4p between stages; entries near 2^40 and negative ones exercise the reduction).
    #[test]
    fn multimodular_agrees_with_bareiss_on_large_entries(
        row in prop::collection::vec(prop_oneof![-(1i64 << 40)..(1i64 << 40), -3i64..4], 30..70),
    ) {
        prop_assert_eq!(Bareiss.det(&row).unwrap(), Multimodular.det(&row).unwrap());
    }

    #[test]
    fn methods_agree_on_random_rows(row in prop::collection::vec(-5i64..6, 1..30)) {
        let b = Bareiss.det(&row).unwrap();
        let m = Multimodular.det(&row).unwrap();
        prop_assert_eq!(&b, &m);
        if let Ok(c) = ClosedForm.det(&row) {
            prop_assert_eq!(&b, &c);
        }
        // The chooser uses Bareiss at these lengths: compare it with the other methods.
        prop_assert_eq!(det_circulant(&row).unwrap().value, m);
    }

    #[test]
    fn chooser_agrees_with_bareiss_above_its_switch(row in prop::collection::vec(-2i64..3, 25..40)) {
        // Above the switch the chooser is multimodular: Bareiss is the independent reference.
        prop_assert_eq!(det_circulant(&row).unwrap().value, Bareiss.det(&row).unwrap());
    }

    #[test]
    fn det_invariant_under_rotation_reversal_multipliers(row in row01(), shift in 0usize..40, u in 1usize..40) {
        let n = row.len();
        let d = Multimodular.det(&row).unwrap().abs();
        let rotated: Vec<i64> = (0..n).map(|i| row[(i + shift) % n]).collect();
        prop_assert_eq!(Multimodular.det(&rotated).unwrap().abs(), d.clone());
        let reversed: Vec<i64> = (0..n).map(|i| row[(n - i) % n]).collect();
        prop_assert_eq!(Multimodular.det(&reversed).unwrap().abs(), d.clone());
        if num_integer::gcd(u, n) == 1 {
            let mut mult = vec![0i64; n];
            for (i, &x) in row.iter().enumerate() {
                mult[(u * i) % n] = x;
            }
            prop_assert_eq!(Multimodular.det(&mult).unwrap().abs(), d);
        }
    }

    #[test]
    fn complement_relation(row in row01()) {
        // Eigenvalues of 1 - a: n - k at j = 0 and -a(w^j) otherwise, so
        // k det circ(1 - a) = (-1)^(n-1) (n - k) det circ(a).
        let n = row.len() as i64;
        let k: i64 = row.iter().sum();
        let comp: Vec<i64> = row.iter().map(|&x| 1 - x).collect();
        let lhs = BigInt::from(k) * Multimodular.det(&comp).unwrap();
        let sign = if (n - 1) % 2 == 0 { 1 } else { -1 };
        let rhs = BigInt::from(sign * (n - k)) * Multimodular.det(&row).unwrap();
        prop_assert_eq!(lhs, rhs);
    }

    #[test]
    fn hadamard_bound_on_random_01_matrices(n in 1usize..14, bits in prop::collection::vec(0u8..2, 196)) {
        let m: Vec<Vec<BigInt>> = (0..n).map(|i| (0..n).map(|j| BigInt::from(bits[i * 14 + j])).collect()).collect();
        let d = bareiss_det(&m).unwrap();
        prop_assert_ne!(cmp_hadamard_01(&d, n as u64), std::cmp::Ordering::Greater);
    }
}

#[test]
fn multimodular_at_a_large_prime_agrees_with_closed_form() {
    // n = 2003 (prime, 3 mod 4): the closed form from the certificate and the
    // multimodular evaluation are independent computations.
    let c = umbra::families::Family::PaleyZero.construct(2003).unwrap();
    let row: Vec<i64> = c.seq.iter().map(|&x| x as i64).collect();
    assert_eq!(Multimodular.det(&row).unwrap(), ClosedForm.det(&row).unwrap());
}

#[test]
fn singular_rows_give_exact_zero() {
    // Alternating rows of even length: a(-1) = 0 exactly.
    for n in [4usize, 10, 64, 130] {
        let row: Vec<i64> = (0..n).map(|i| (i % 2) as i64).collect();
        assert_eq!(Multimodular.det(&row).unwrap(), BigInt::from(0));
    }
}
