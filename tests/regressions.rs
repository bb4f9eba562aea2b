//! Regression cases for mistakes seen in circulating mask generators, written
//! from the rules (thesis 3.2.2, 3.9): each wrong variant must be caught.

use umbra::exact::det::{CirculantDet, ClosedForm, Multimodular};
use umbra::exact::diffset::flatness_1d;
use umbra::families::mura::mura_1d;
use umbra::families::residue::{paley, power_residues};
use umbra::mask::{check_mask, report::CheckOptions, Mask};

#[test]
fn mura_with_zero_counted_as_residue_is_not_perfect() {
    for p in [13u64, 29, 101] {
        let good = Mask::new(1, p as usize, mura_1d(p)).unwrap();
        assert!(
            check_mask(&good, CheckOptions::default()).decoding[1].perfect,
            "true MURA {p}"
        );
        let mut bad = mura_1d(p);
        bad[0] = 1;
        let r = check_mask(&Mask::new(1, p as usize, bad).unwrap(), CheckOptions::default());
        assert!(
            !r.decoding[1].perfect,
            "MURA {p} with 0 included must not decode perfectly"
        );
        assert!(!r.decoding[1].offending.is_empty());
    }
}

#[test]
fn quadratic_residue_set_shifted_by_one_is_not_a_ura() {
    for p in [19u64, 43, 103] {
        let qr = paley(p, false);
        // Off-by-one: the residue indicator written starting at index 1 (a_{i+1} = [i is a QR]).
        let shifted: Vec<u8> = (0..p as usize).map(|i| qr[(i + p as usize - 1) % p as usize]).collect();
        // A cyclic shift of a difference set is still one; the real mistake is mixing the
        // shifted residues with an unshifted 0: test that variant.
        let mut mixed = shifted.clone();
        mixed[0] = 1;
        mixed[1] = 0;
        assert!(flatness_1d(&qr).difference_set.is_some());
        assert!(flatness_1d(&mixed).difference_set.is_none(), "p = {p}");
    }
}

/// A naive quartic residue set `{x^4 mod p}` computed with wrapping 64-bit products:
/// `x^4` overflows `i64` once `x > 55108`.
fn naive_quartic_with_overflow(p: u64) -> Vec<u8> {
    let mut s = vec![0u8; p as usize];
    for x in 1..p as i64 {
        let x4 = x.wrapping_mul(x).wrapping_mul(x).wrapping_mul(x);
        s[x4.rem_euclid(p as i64) as usize] = 1;
    }
    s
}

#[test]
fn quartic_residues_with_64_bit_overflow_are_wrong_above_55000() {
    // Chowla primes 4x^2 + 1 (x odd) on either side of the overflow threshold.
    let below = 52901u64;
    let above = 62501u64;
    let right = power_residues(below, 4, false);
    assert_eq!(naive_quartic_with_overflow(below), right, "no overflow below 55108");
    assert!(flatness_1d(&right).difference_set.is_some());
    let right = power_residues(above, 4, false);
    let wrong = naive_quartic_with_overflow(above);
    assert_ne!(wrong, right);
    assert!(
        flatness_1d(&wrong).difference_set.is_none(),
        "overflowed set must not be flat"
    );
    assert_eq!(
        flatness_1d(&right).difference_set,
        Some((above, (above - 1) / 4, (above - 5) / 16))
    );
}

#[test]
fn weight_half_minus_residue_set_falls_short_by_exact_factor() {
    // QR alone (weight (n-1)/2) against QR plus 0 (weight (n+1)/2): the determinants
    // are (n-1)/2 (n+1)/4^((n-1)/2) and (n+1)/2 ((n+1)/4)^((n-1)/2), ratio (n-1)/(n+1).
    for p in [7u64, 11, 43, 211, 1019] {
        let qr: Vec<i64> = paley(p, false).iter().map(|&x| x as i64).collect();
        let qr0: Vec<i64> = paley(p, true).iter().map(|&x| x as i64).collect();
        let d = ClosedForm.det(&qr).unwrap();
        let d0 = ClosedForm.det(&qr0).unwrap();
        assert_eq!(d.clone() * (p + 1), d0.clone() * (p - 1), "p = {p}");
        if p < 300 {
            assert_eq!(Multimodular.det(&qr).unwrap(), d);
        }
        let r = check_mask(
            &Mask::new(1, p as usize, paley(p, false)).unwrap(),
            CheckOptions::default(),
        );
        assert_eq!(r.hadamard.unwrap().comparison, "below");
    }
}
