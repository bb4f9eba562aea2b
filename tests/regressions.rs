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

/// Issue 20: masks whose spectrum has exact zeros (a tiled Paley row, the open aperture) at
/// huge theta. FFT round-off in the zero frequencies (about 1e-31 in |a_hat_k|^2) was counted as
/// signal: 1319.16 bits for the tiled row at theta = 1e40 where the exact per-frequency formula
/// gives 931.58, and 810.5 bits for the open aperture of 31 cells (exact 137.8). The exact
/// formula here: the nonzero frequencies by a direct DFT, the zero ones decided by hand (a
/// 3-fold tiling of a length-7 row vanishes off multiples of 3; the open aperture off 0).
#[test]
fn exact_spectral_zeros_carry_no_signal_at_huge_snr() {
    use umbra::info::mi::{mi_circulant, mse_circulant, power_spectrum};
    use umbra::info::model::{Model, Noise, Normalisation, Prior};
    let direct = |a: &[f64], k: usize| -> f64 {
        let n = a.len();
        let (mut re, mut im) = (0.0f64, 0.0f64);
        for (j, &v) in a.iter().enumerate() {
            let t = -2.0 * std::f64::consts::PI * ((j * k) % n) as f64 / n as f64;
            re += v * t.cos();
            im += v * t.sin();
        }
        re * re + im * im
    };
    let row: Vec<f64> = "1110100".chars().map(|c| (c == '1') as u8 as f64).collect();
    let tiled: Vec<f64> = row.iter().cycle().take(21).copied().collect();
    let open = vec![1.0; 31];
    for (a, zero_off) in [(&tiled, 3usize), (&open, 31usize)] {
        let n = a.len();
        let theta = 1e40;
        let m = Model::new(
            theta,
            Noise::new(1.0, 0.0).unwrap(),
            Prior::Iid,
            Normalisation::PerPixel,
        )
        .unwrap();
        let spec = power_spectrum(a);
        let mut want_mi = 0.0;
        let mut want_mse = 0.0;
        for (k, &s) in spec.iter().enumerate() {
            if k % zero_off != 0 {
                assert_eq!(s, 0.0, "n = {n}, k = {k}: an exact zero must be exactly 0");
                want_mse += theta;
            } else {
                let e = direct(a, k);
                assert!((s - e).abs() <= 1e-12 * e, "n = {n}, k = {k}");
                want_mi += (theta * e / n as f64).log2();
                want_mse += 1.0 / (1.0 / theta + e / n as f64);
            }
        }
        let got = mi_circulant(a, &m).unwrap().mi_bits;
        assert!(
            (got - want_mi).abs() < 1e-9 * want_mi,
            "n = {n}: MI {got} against {want_mi}"
        );
        let mse = mse_circulant(a, &m, 1.0).unwrap();
        assert!(
            (mse - want_mse).abs() < 1e-9 * want_mse,
            "n = {n}: MSE {mse} against {want_mse}"
        );
    }
}

/// A row of ones with two adjacent zeros: `A_hat(k) = -w^(jk) (1 + w^k)` off DC, so
/// `min |A_hat| = 2 sin(pi / (2n))` for odd n (invertible) and 0 at `k = n/2` for even n;
/// in 2D the same holds with `n` the row length.
fn ones_with_two_adjacent_zeros(rows: usize, cols: usize) -> Mask {
    let mut cells = vec![1u8; rows * cols];
    // side by side in the first row (row-major cells)
    cells[5] = 0;
    cells[6] = 0;
    Mask::new(rows, cols, cells).unwrap()
}

#[test]
fn a_tiny_nonzero_frequency_is_not_reported_singular() {
    // n = 20001 is above the 1D determinant limit and the row is not a difference set, so the
    // spectrum comes from the FFT. min |A_hat|^2 = 2.5e-8 lies under the squared-magnitude
    // round-off bound (about 6e-6): a threshold there would call this invertible circulant
    // singular. The exact decision must not.
    let n = 20001;
    let r = check_mask(&ones_with_two_adjacent_zeros(1, n), CheckOptions::default());
    let p = r.power.expect("power spectrum");
    assert_eq!(p.method, "fft");
    assert_eq!(p.singular, Some(false));
    let min = 2.0 * (std::f64::consts::PI / (2.0 * n as f64)).sin();
    let want = (n as f64 - 2.0) / min;
    let got = p
        .condition_number
        .expect("a condition number for an invertible circulant");
    assert!(p.condition_relative_error < 1e-3, "{}", p.condition_relative_error);
    assert!(
        ((got - want) / want).abs() <= p.condition_relative_error,
        "{got} vs {want}"
    );
    assert!(p.error_bound > p.min_power, "the case must sit under the old threshold");
    // The same cells as one column (n x 1) take the same route and give the same answer.
    let column = Mask::new(n, 1, ones_with_two_adjacent_zeros(1, n).cells).unwrap();
    let q = check_mask(&column, CheckOptions::default())
        .power
        .expect("power spectrum");
    assert_eq!(q.singular, Some(false));
    let c = q.condition_number.expect("a condition number for the column");
    assert!(
        ((c - want) / want).abs() <= q.condition_relative_error,
        "column: {c} vs {want}"
    );
    // Even n: 1 + w^(n/2) = 0 exactly, so the circulant is singular.
    let r = check_mask(&ones_with_two_adjacent_zeros(1, 20002), CheckOptions::default());
    let p = r.power.expect("power spectrum");
    assert_eq!((p.singular, p.condition_number, p.min_power), (Some(true), None, 0.0));
}

#[test]
fn exact_zeros_of_a_large_2d_mask_are_decided_exactly() {
    // 70 x 69 = 4830 cells: above the 2D determinant limit, so the FFT path decides. The two
    // zeros sit side by side in a row of 69 (odd): invertible, min |A_hat| = 2 sin(pi / 138).
    let r = check_mask(&ones_with_two_adjacent_zeros(70, 69), CheckOptions::default());
    let p = r.power.expect("power spectrum");
    assert_eq!((p.method, p.singular), ("fft", Some(false)));
    let want = (70.0 * 69.0 - 2.0) / (2.0 * (std::f64::consts::PI / 138.0).sin());
    let got = p.condition_number.unwrap();
    assert!(
        ((got - want) / want).abs() <= p.condition_relative_error.max(1e-12),
        "{got} vs {want}"
    );
    // Transposed (69 x 70, zeros side by side in a row of 70, even): 1 + w^35 = 0.
    let r = check_mask(&ones_with_two_adjacent_zeros(69, 70), CheckOptions::default());
    let p = r.power.expect("power spectrum");
    assert_eq!((p.singular, p.condition_number, p.min_power), (Some(true), None, 0.0));
}

#[test]
fn a_mosaic_is_checked_as_its_own_circulant_too() {
    // 10000110000 is 1.83 periods of 100001. The base is singular (a(-1) = 0 at length 6);
    // the 11-cell row itself is not: det = prod_j a(w^j), computed here in floating point
    // from the definition and rounded (|det| is small, so rounding is exact).
    let cells: Vec<u8> = "10000110000".bytes().map(|b| b - b'0').collect();
    let n = cells.len();
    let (mut re, mut im) = (1.0f64, 0.0f64);
    for j in 0..n {
        let (mut zr, mut zi) = (0.0, 0.0);
        for (k, &a) in cells.iter().enumerate() {
            let ang = 2.0 * std::f64::consts::PI * ((j * k) % n) as f64 / n as f64;
            zr += a as f64 * ang.cos();
            zi += a as f64 * ang.sin();
        }
        (re, im) = (re * zr - im * zi, re * zi + im * zr);
    }
    assert!(im.abs() < 1e-9);
    let want = re.round() as i64;
    let r = check_mask(&Mask::new(1, n, cells).unwrap(), CheckOptions::default());
    assert!(r.tiling.is_some(), "the mosaic must still be reported");
    let base = r.base.as_ref().expect("the base's checks");
    assert_eq!(base.power.as_ref().unwrap().singular, Some(true));
    let own = r.det.as_ref().expect("the mask's own determinant");
    assert_eq!(own.value.as_deref(), Some(want.to_string().as_str()));
    assert_eq!(r.power.as_ref().unwrap().singular, Some(want == 0));
}
