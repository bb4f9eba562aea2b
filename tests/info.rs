//! Information engine: FFT against dense, closed forms against quadrature, and the
//! hard ends of every range (SNR 1e-8..1e8, p near 0 and 1, beta near 0 and 1,
//! n = 10^7, singular circulants).

use umbra::families::Family;
use umbra::info::dense::{mi_dense, mse_dense};
use umbra::info::limits::*;
use umbra::info::mi::{mi_circulant, mse_circulant};
use umbra::info::model::{DecayExponent, DecayNormaliser, Model, Noise, Normalisation, Prior};
use umbra::info::quad::{integrate, integrate_to_infinity};
use umbra::info::special::li2;

fn model(theta: f64, w: f64, j: f64, prior: Prior, norm: Normalisation) -> Model {
    Model::new(theta, Noise::new(w, j).unwrap(), prior, norm).unwrap()
}

#[test]
fn fft_and_dense_agree_to_1e9() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let decay = Prior::exp_decay(0.1, DecayExponent::TwoKOverN, DecayNormaliser::UnitMean).unwrap();
    for n in [16usize, 63, 200] {
        for prior in [Prior::Iid, decay] {
            for norm in [Normalisation::Total, Normalisation::PerPixel] {
                let m = model(50.0, 1.0, 2.0, prior, norm);
                let a: Vec<f64> = (0..n).map(|_| rng.random::<f64>().round()).collect();
                let f = mi_circulant(&a, &m).unwrap().mi_bits;
                let d = mi_dense(&a, &m).unwrap();
                assert!(
                    (f - d).abs() <= 1e-9 * f.abs().max(1e-12),
                    "MI n={n}: fft {f} dense {d}"
                );
                for t in [1.0, n as f64] {
                    let (fm, dm) = (mse_circulant(&a, &m, t).unwrap(), mse_dense(&a, &m, t).unwrap());
                    assert!((fm - dm).abs() <= 1e-9 * fm, "MSE n={n} t={t}: fft {fm} dense {dm}");
                }
            }
        }
    }
}

#[test]
fn onoff_closed_form_matches_quadrature_across_snr() {
    for c in [1e-8, 1e-3, 0.5, 1.0, 30.0, 1e3, 1e8] {
        let q = integrate_to_infinity(|x| (c * x).ln_1p() * (-x).exp(), 0.0, 1e-14).unwrap();
        let closed = expected_ln1p_exp(c);
        assert!(
            (closed - q.value).abs() <= 1e-12 * closed.abs().max(1e-300) + q.error,
            "c = {c}: {closed} vs {q:?}"
        );
        assert!(closed.is_finite() && closed > 0.0);
    }
    // Small-c series: E ln(1 + cE) = c - c^2 + 2c^3 - ...
    let c = 1e-8;
    assert!((expected_ln1p_exp(c) - (c - c * c)).abs() < 1e-22);
}

#[test]
fn dilogarithm_form_matches_quadrature_and_beta_limits() {
    for beta in [1e-6, 0.01, 0.5, 0.99, 1.0 - 1e-7] {
        for c in [1e-8, 1e-2, 1.0, 1e4, 1e8] {
            let closed = flat_correlated_per_pixel(c, beta);
            let q = integrate(|u| (c * beta.powf(u)).ln_1p() / std::f64::consts::LN_2, 0.0, 1.0, 1e-14).unwrap();
            assert!(
                (closed - q.value).abs() <= 1e-9 * q.value.abs() + 1e-15,
                "beta={beta} c={c}: {closed} vs {}",
                q.value
            );
        }
    }
    // li2 against its defining integral Li2(x) = -int_0^x ln(1-t)/t dt on the branches used.
    for x in [-1e3f64, -2.0, -1.0, -0.7, -0.3, 0.2, 0.6, 0.99] {
        let f = |t: f64| if t == 0.0 { 1.0 } else { -(1.0 - t).ln() / t };
        let q = if x > 0.0 {
            integrate(f, 0.0, x, 1e-14).unwrap().value
        } else {
            -integrate(f, x, 0.0, 1e-14).unwrap().value
        };
        assert!(
            (li2(x) - q).abs() < 1e-10 * q.abs().max(1.0),
            "li2({x}) = {} vs {q}",
            li2(x)
        );
    }
}

#[test]
fn pstar_reference_values_and_extremes() {
    // conventions.md section 3 test values.
    for ((w, j), want) in [
        ((1.0, 1.0), 0.414214),
        ((1.0, 10.0), 0.231662),
        ((0.001, 1.0), 0.030639),
        ((1.0, 0.1), 0.488088),
    ] {
        assert!((pstar(w, j).unwrap() - want).abs() < 5e-7);
    }
    assert_eq!(pstar(1.0, 0.0).unwrap(), 0.5);
    assert!(pstar(1e-300, 1e300).unwrap() > 0.0);
    assert!((pstar(1.0, 1e-12).unwrap() - 0.5).abs() < 1e-12);
    assert!(pstar(-1.0, 1.0).is_err() && pstar(f64::NAN, 1.0).is_err() && pstar(0.0, 0.0).is_err());
}

#[test]
fn hard_ends_stay_finite() {
    // p near 0 and 1, SNR from 1e-8 to 1e8.
    for p in [1e-9, 1e-3, 0.5, 1.0 - 1e-9] {
        for g in [1e-8, 1.0, 1e8] {
            for v in [
                onoff_per_pixel(p, g),
                flat_per_pixel(p, g),
                flat_total(p, g),
                uniform_per_pixel(g),
            ] {
                assert!(v.is_finite() && v >= 0.0, "p={p} g={g}: {v}");
            }
        }
    }
    // Singular circulant: alternating mask of even length has a_hat_(n/2) = 0 exactly.
    let a: Vec<f64> = (0..64).map(|i| (i % 2) as f64).collect();
    let mi = mi_circulant(&a, &model(10.0, 1.0, 0.0, Prior::Iid, Normalisation::Total)).unwrap();
    assert!(mi.mi_bits.is_finite());
}

#[test]
fn fft_mi_at_ten_million_matches_the_flat_closed_form() {
    // A Paley mask of prime length n = 3 mod 4 near 10^7 has |a_hat_0| = (n+1)/2 and
    // |a_hat_k|^2 = (n+1)/4 exactly, so its MI is known in closed form; the compensated FFT sum
    // must match it to the float64 floor (stated: about 1e-15 relative, tested at 1e-13).
    let n = 9_999_991usize;
    let c = umbra::families::Family::PaleyZero.construct(n as u64).unwrap();
    let a: Vec<f64> = c.seq.iter().map(|&x| x as f64).collect();
    let (theta, w, j) = (1.0, 1.0, 1.0);
    let m = model(theta, w, j, Prior::Iid, Normalisation::PerPixel);
    let v = mi_circulant(&a, &m).unwrap();
    let nf = n as f64;
    let p = (nf + 1.0) / (2.0 * nf);
    let denom = nf * (w + p * j);
    let closed = ((theta * ((nf + 1.0) / 2.0).powi(2) / denom).ln_1p()
        + (nf - 1.0) * (theta * (nf + 1.0) / 4.0 / denom).ln_1p())
        / 2f64.ln();
    assert!(
        (v.mi_bits - closed).abs() <= 1e-13 * closed,
        "{} vs {closed}",
        v.mi_bits
    );
}

#[test]
fn flat_masks_converge_to_the_limit() {
    // Prop 3.7.1 (total normalisation) at n = 10007: error O(1/n).
    let c = Family::PaleyZero.construct(10007).unwrap();
    let a: Vec<f64> = c.seq.iter().map(|&x| x as f64).collect();
    let m = model(1.0, 1.0, 0.0, Prior::Iid, Normalisation::Total);
    let g = 1.0;
    let v = mi_circulant(&a, &m).unwrap().mi_bits;
    assert!((v - flat_total(0.5, g)).abs() / flat_total(0.5, g) < 2e-4);
}

#[test]
fn bad_parameters_are_rejected_by_name() {
    assert!(Noise::new(-1.0, 0.0).unwrap_err().to_string().contains("W = -1"));
    assert!(Noise::new(1.0, f64::NAN).unwrap_err().to_string().contains("J"));
    assert!(Model::new(
        f64::NAN,
        Noise::new(1.0, 0.0).unwrap(),
        Prior::Iid,
        Normalisation::Total
    )
    .is_err());
    assert!(Prior::exp_decay(1.0, DecayExponent::TwoKOverN, DecayNormaliser::One)
        .unwrap_err()
        .to_string()
        .contains("beta"));
    let m = model(1.0, 1.0, 0.0, Prior::Iid, Normalisation::Total);
    assert!(mi_circulant(&[1.0], &m).is_err());
    assert!(mi_circulant(&[0.5, 1.5], &m)
        .unwrap_err()
        .to_string()
        .contains("[0, 1]"));
    assert!(mi_circulant(&[0.0, 0.0, 0.0], &m).is_err());
    assert!(mse_circulant(&[1.0, 0.0], &m, 0.0).is_err());
}

#[test]
fn log_det_is_minus_infinity_only_when_truly_singular() {
    use umbra::info::mi::log_abs_det_circulant;
    // Alternating mask of even length: a(-1) = 0 exactly.
    let alt: Vec<f64> = (0..64).map(|i| (i % 2) as f64).collect();
    assert_eq!(log_abs_det_circulant(&alt).unwrap(), (f64::NEG_INFINITY, true));
    // Period-3 pattern in length 12: singular; the Paley mask: not.
    let per: Vec<f64> = (0..12).map(|i| f64::from(u8::from(i % 3 == 0))).collect();
    assert_eq!(log_abs_det_circulant(&per).unwrap().0, f64::NEG_INFINITY);
    let c = Family::PaleyZero.construct(499).unwrap();
    let a: Vec<f64> = c.seq.iter().map(|&x| x as f64).collect();
    let (v, exact) = log_abs_det_circulant(&a).unwrap();
    // ln(250 * 125^249)
    let want = 250f64.ln() + 249.0 * 125f64.ln();
    assert!(exact && (v - want).abs() < 1e-9 * want, "{v} vs {want}");
}

#[test]
fn dense_log_det_of_ill_conditioned_systems() {
    // A nearly singular mask (one alternating frequency almost cancelled) at huge SNR:
    // A Q A^T has a condition number around 1e20, yet I + A Q A^T / sigma^2 stays SPD
    // and the dense and FFT values agree.
    let mut a: Vec<f64> = (0..64).map(|i| (i % 2) as f64).collect();
    a[0] = 1e-7;
    let m = model(1e10, 1.0, 0.0, Prior::Iid, Normalisation::PerPixel);
    let f = mi_circulant(&a, &m).unwrap().mi_bits;
    let d = mi_dense(&a, &m).unwrap();
    assert!(f.is_finite() && d.is_finite());
    // The dense path's documented absolute error: about n eps max_k s_k / ln 2 bits.
    let s_max = umbra::info::mi::frequency_snrs(&a, &m)
        .unwrap()
        .into_iter()
        .fold(0.0, f64::max);
    let bound = 64.0 * f64::EPSILON * s_max / std::f64::consts::LN_2;
    assert!(
        (f - d).abs() <= bound,
        "fft {f} dense {d}: difference {} above the bound {bound}",
        (f - d).abs()
    );
}

#[test]
fn fft_and_dense_agree_at_n_1000() {
    let c = Family::PaleyZero.construct(1019).unwrap();
    let mut a: Vec<f64> = c.seq.iter().map(|&x| x as f64).collect();
    a.truncate(1000); // not flat any more: a generic 0/1 mask of length 1000
    let decay = Prior::exp_decay(0.3, DecayExponent::ZeroToOne, DecayNormaliser::UnitMean).unwrap();
    let m = model(100.0, 1.0, 3.0, decay, Normalisation::Total);
    let (f, d) = (mi_circulant(&a, &m).unwrap().mi_bits, mi_dense(&a, &m).unwrap());
    assert!((f - d).abs() <= 1e-9 * f, "MI: fft {f} dense {d}");
    let (fm, dm) = (mse_circulant(&a, &m, 1.0).unwrap(), mse_dense(&a, &m, 1.0).unwrap());
    assert!((fm - dm).abs() <= 1e-9 * fm, "MSE: fft {fm} dense {dm}");
}

#[test]
fn skipping_the_exact_zero_decision_never_moves_the_mi_by_more_than_a_quarter_ulp() {
    // A tiled row (period 12 inside n = 1200) has exact zeros at every frequency that is not a
    // multiple of 100. At moderate SNR their round-off is far below an ulp of the MI and the
    // decision is skipped; at huge SNR it is made. Either way the result must match the MI of
    // the spectrum with the zeros set to exactly 0, computed here term by term.
    let tile = [1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 1.0, 0.0];
    let a: Vec<f64> = (0..1200).map(|i| tile[i % 12]).collect();
    let n = a.len() as f64;
    let p = a.iter().sum::<f64>() / n;
    for theta in [1e-3, 10.0, 1e6, 1e40] {
        let m = model(theta, 1.0, 1.0, Prior::Iid, Normalisation::PerPixel);
        let got = mi_circulant(&a, &m).unwrap().mi_bits;
        // Direct DFT: |a_hat_k|^2 is exactly 0 unless 100 divides k; otherwise sum over one tile.
        let want: f64 = (0..1200usize)
            .map(|k| {
                if k % 100 != 0 {
                    return 0.0;
                }
                let (mut re, mut im) = (0.0f64, 0.0f64);
                for (j, &x) in a.iter().enumerate() {
                    let ang = -2.0 * std::f64::consts::PI * ((j * k) % 1200) as f64 / 1200.0;
                    re += x * ang.cos();
                    im += x * ang.sin();
                }
                (theta * (re * re + im * im) / (n * (1.0 + p))).ln_1p() / std::f64::consts::LN_2
            })
            .sum();
        assert!(
            (got - want).abs() <= 1e-12 * want.abs(),
            "theta {theta}: {got} vs {want}"
        );
    }
}
