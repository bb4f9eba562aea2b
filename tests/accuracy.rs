//! Accuracy (issue 12): every defect found by the 50-digit review, at its reported point, against
//! a high-precision value; and property tests that sample each approximating function's
//! documented domain at random and check the documented error bound against the 320-bit
//! reference (`src/accuracy/reference.rs`, independent of the code under test).

// The reviewer's reference values are quoted with every digit given.
#![allow(clippy::excessive_precision)]

use proptest::prelude::*;
use std::process::Command;
use umbra::accuracy::reference::Reference;
use umbra::info::limits;
use umbra::info::mi::{ln1p_ratio, mi_circulant, mse_circulant};
use umbra::info::model::{DecayExponent, DecayNormaliser, Model, Noise, Normalisation, Prior};
use umbra::info::special::{exp_e1, li2};

fn rel(a: f64, b: f64) -> f64 {
    if b == 0.0 {
        a.abs()
    } else {
        ((a - b) / b).abs()
    }
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_umbra")).args(args).output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// `[Li2(-c beta) - Li2(-c)] / (ln(1/beta) ln 2)` at 320 bits: the correlated flat limit.
fn flat_correlated_reference(r: &mut Reference, c: f64, b: f64) -> f64 {
    let cb = r.mul(&r.num(c), &r.num(b)).neg();
    let (l1, l2) = (r.li2_big(&cb), r.li2(-c));
    let l = r.ln(&r.num(b)).neg();
    let ln2 = r.ln2();
    let v = r.div(&r.sub(&l1, &l2), &r.mul(&l, &ln2));
    r.to_f64(&v)
}

// --- The defects, each at its reported point -------------------------------------------------

#[test]
fn z_unit_mean_keeps_its_accuracy_as_beta_goes_to_one() {
    // `limit flat --theta 4 --p 0.5 --beta 0.999999999 --z unit-mean`: c = 1, exactly 1 bit.
    let v = json(&[
        "limit",
        "flat",
        "--theta",
        "4",
        "--p",
        "0.5",
        "--beta",
        "0.999999999",
        "--z",
        "unit-mean",
        "--json",
    ]);
    assert!(rel(v["mi_bits"].as_f64().unwrap(), 1.0) < 1e-15, "{v}");
    // `mi --seq 1110100 --theta 1 --beta 0.999999999 --z unit-mean`: 3.8916275101702588 (reviewer's
    // 50-digit value).
    let v = json(&[
        "mi",
        "--seq",
        "1110100",
        "--theta",
        "1",
        "--beta",
        "0.999999999",
        "--z",
        "unit-mean",
        "--json",
    ]);
    assert!(
        rel(v["mi_bits"].as_f64().unwrap(), 3.891_627_510_170_258_8) < 1e-15,
        "{v}"
    );
}

#[test]
fn quadrature_keeps_relative_accuracy_for_tiny_integrals() {
    // `limit onoff --theta 4e-12 --w 1 --j 0 --p 0.5 --beta 1e-9`: 6.9617166077821699e-14.
    let v = json(&[
        "limit", "onoff", "--theta", "4e-12", "--w", "1", "--j", "0", "--p", "0.5", "--beta", "1e-9", "--json",
    ]);
    let bits = v["mi_bits"].as_f64().unwrap();
    assert!(rel(bits, 6.961_716_607_782_169_9e-14) < 1e-14, "{bits}");
    // The CLI reports the error estimate, and it covers the error.
    let est = v["error_estimate"].as_f64().unwrap();
    assert!(est.is_finite() && est <= 1e-14 * bits, "{v}");
}

#[test]
fn exp_e1_is_accurate_beyond_two_to_the_53() {
    // `limit onoff --theta 4e-18 --w 1 --j 0 --p 0.5`: 1.4426950408889635e-18.
    let v = json(&[
        "limit", "onoff", "--theta", "4e-18", "--w", "1", "--j", "0", "--p", "0.5", "--json",
    ]);
    assert!(
        rel(v["mi_bits"].as_f64().unwrap(), 1.442_695_040_888_963_5e-18) < 1e-15,
        "{v}"
    );
    let mut r = Reference::new();
    for x in [1.3, 1.5, 1.9, 2f64.powi(53), 3.0 * 2f64.powi(53)] {
        let want = {
            let b = r.exp_e1(x);
            r.to_f64(&b)
        };
        assert!(rel(exp_e1(x), want) < 1e-15, "x = {x}: {} vs {want}", exp_e1(x));
    }
}

#[test]
fn the_correlated_flat_limit_does_not_overflow_at_huge_c() {
    // `limit flat --theta 4e200 --w 1 --p 0.5 --beta 0.9999`: 664.38554683911345.
    let v = json(&[
        "limit", "flat", "--theta", "4e200", "--w", "1", "--p", "0.5", "--beta", "0.9999", "--json",
    ]);
    assert!(
        rel(v["mi_bits"].as_f64().unwrap(), 664.385_546_839_113_45) < 1e-15,
        "{v}"
    );
    // `--theta 1e12 --w 1e-160`: 569.3715601822673.
    let v = json(&[
        "limit", "flat", "--theta", "1e12", "--w", "1e-160", "--p", "0.5", "--beta", "0.9999", "--json",
    ]);
    assert!(
        rel(v["mi_bits"].as_f64().unwrap(), 569.371_560_182_267_3) < 1e-15,
        "{v}"
    );
    // Just above the old branch switch (`--theta 4e12 --beta 0.999`), against the reference.
    let mut r = Reference::new();
    let (c, b) = (1e12, 0.999);
    let want = flat_correlated_reference(&mut r, c, b);
    assert!(rel(limits::flat_correlated_per_pixel(c, b), want) < 2e-15);
}

#[test]
fn the_mse_sum_is_compensated() {
    // `mi --aperture pinhole --n 1048576 --theta 1e-10 --w 0.001 --j 1`: MSE 1.0485759999999001e-4.
    let v = json(&[
        "mi",
        "--aperture",
        "pinhole",
        "--n",
        "1048576",
        "--theta",
        "1e-10",
        "--w",
        "0.001",
        "--j",
        "1",
        "--json",
    ]);
    assert!(
        rel(v["mse_total"].as_f64().unwrap(), 1.048_575_999_999_900_1e-4) < 1e-15,
        "{v}"
    );
}

#[test]
fn limit_does_not_print_p_for_apertures_that_do_not_use_it() {
    for ap in ["lens", "pinhole", "uniform"] {
        let mut args = vec!["limit", ap, "--theta", "10", "--json"];
        if ap != "uniform" {
            args.extend(["--normalisation", "total"]);
        }
        let v = json(&args);
        assert!(v["p"].is_null(), "{ap}: {v}");
    }
    let v = json(&["limit", "onoff", "--theta", "10", "--json"]);
    assert!(v["p"].is_number(), "{v}");
}

// --- Property tests over the documented domains ----------------------------------------------

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 32,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn exp_e1_within_its_documented_bound(e in -300.0f64..300.0) {
        let x = 10f64.powf(e);
        let mut r = Reference::new();
        let want = { let b = r.exp_e1(x); r.to_f64(&b) };
        prop_assert!(rel(exp_e1(x), want) <= 1e-15, "x = {}: {} vs {}", x, exp_e1(x), want);
    }

    #[test]
    fn li2_within_its_documented_bound(u in -1.0f64..1.0, e in 0.0f64..300.0, big in any::<bool>()) {
        let x = if big { -(10f64.powf(e)) } else { u };
        let mut r = Reference::new();
        let want = { let b = r.li2(x); r.to_f64(&b) };
        prop_assert!(rel(li2(x), want) <= 1e-15, "x = {}: {} vs {}", x, li2(x), want);
    }

    #[test]
    fn flat_correlated_limit_within_its_documented_bound(e in -12.0f64..300.0, b in 1e-9f64..(1.0 - 1e-9)) {
        let c = 10f64.powf(e);
        let mut r = Reference::new();
        let want = flat_correlated_reference(&mut r, c, b);
        prop_assert!(rel(limits::flat_correlated_per_pixel(c, b), want) <= 2e-15, "c = {}, beta = {}", c, b);
    }

    #[test]
    fn onoff_limit_within_its_documented_bound(p in 1e-6f64..(1.0 - 1e-6), e in -12.0f64..12.0) {
        let g = 10f64.powf(e);
        let mut r = Reference::new();
        let want = {
            let v = r.exp_e1(1.0 / (p * (1.0 - p) * g));
            let ln2 = r.ln2();
            let v = r.div(&v, &ln2);
            r.to_f64(&v)
        };
        prop_assert!(rel(limits::onoff_per_pixel(p, g), want) <= 2e-15, "p = {}, gamma = {}", p, g);
    }

    #[test]
    fn pstar_within_its_documented_bound(e in -300.0f64..300.0, scale in -300.0f64..300.0) {
        let (w, j) = (10f64.powf(scale), 10f64.powf(scale + e).min(1e308));
        let mut r = Reference::new();
        let want = {
            let one = r.num(1.0);
            let q = r.sqrt(&r.add(&one, &r.div(&r.num(j), &r.num(w))));
            let v = r.div(&one, &r.add(&one, &q));
            r.to_f64(&v)
        };
        prop_assert!(rel(limits::pstar(w, j).unwrap(), want) <= 1e-15, "W = {}, J = {}", w, j);
    }

    #[test]
    fn ln1p_ratio_within_its_documented_bound(ea in -300.0f64..300.0, eb in -300.0f64..300.0, ec in -300.0f64..300.0) {
        let (a, b, c) = (10f64.powf(ea), 10f64.powf(eb), 10f64.powf(ec));
        let mut r = Reference::new();
        let want = {
            let x = r.div(&r.mul(&r.num(a), &r.num(b)), &r.num(c));
            let v = r.ln1p(&x);
            r.to_f64(&v)
        };
        // The documented domain: results that are normal doubles.
        prop_assume!(want.is_normal());
        prop_assert!(rel(ln1p_ratio(a, b, c), want) <= 1e-15, "a = {}, b = {}, c = {}", a, b, c);
    }

    #[test]
    fn onoff_correlated_limit_within_its_documented_bound(e in -12.0f64..12.0, lb in -9.0f64..-0.0005) {
        let (c, b) = (10f64.powf(e), 10f64.powf(lb));
        let mut r = Reference::new();
        let want = {
            let l = r.ln(&r.num(b)).neg();
            let hi = r.ln(&r.num(c));
            let lo = r.sub(&hi, &l);
            let pieces = (-b.ln()).ceil().max(1.0) as usize;
            let v = r.integrate_big(&lo, &hi, pieces, 20, &mut |r, s| {
                let t = r.exp(s);
                let x = r.div(&r.num(1.0), &t);
                let xf = r.to_f64(&x);
                r.exp_e1(xf)
            });
            let ln2 = r.ln2();
            let v = r.div(&v, &r.mul(&l, &ln2));
            r.to_f64(&v)
        };
        let got = limits::onoff_correlated_per_pixel(c, b).unwrap();
        prop_assert!(rel(got.value, want) <= 1e-15, "c = {}, beta = {}: {:?} vs {}", c, b, got, want);
        prop_assert!((got.value - want).abs() <= got.error.max(1e-15 * want), "the estimate does not cover the error");
    }

    #[test]
    fn finite_n_mi_and_mse_of_flat_masks_within_their_documented_bound(k in 0usize..200, et in -10.0f64..10.0) {
        // A Paley length from the admissible list, and its exact spectrum.
        let ns = umbra::families::Family::PaleyZero.admissible_below(20000);
        let n = ns[k % ns.len()];
        let a: Vec<f64> = umbra::families::Family::PaleyZero.construct(n).unwrap().seq.iter().map(|&x| x as f64).collect();
        let theta = 10f64.powf(et);
        let m = Model::new(theta, Noise::new(1.0, 1.0).unwrap(), Prior::Iid, Normalisation::PerPixel).unwrap();
        let mut r = Reference::new();
        let nb = r.num(n as f64);
        let np1 = r.num(n as f64 + 1.0);
        let p = r.div(&np1, &r.mul(&r.num(2.0), &nb));
        let denom = r.mul(&nb, &r.add(&r.num(1.0), &p));
        let dc = r.div(&r.mul(&r.num(theta), &r.div(&r.mul(&np1, &np1), &r.num(4.0))), &denom);
        let ac = r.div(&r.mul(&r.num(theta), &r.div(&np1, &r.num(4.0))), &denom);
        let ln2 = r.ln2();
        let mi = {
            let a = r.ln1p(&dc);
            let la = r.ln1p(&ac);
            let b = r.mul(&la, &r.num(n as f64 - 1.0));
            let v = r.div(&r.add(&a, &b), &ln2);
            r.to_f64(&v)
        };
        let mse = {
            let d = r.num(theta);
            let one = r.num(1.0);
            let a = r.div(&d, &r.add(&one, &dc));
            let b = r.mul(&r.div(&d, &r.add(&one, &ac)), &r.num(n as f64 - 1.0));
            let v = r.add(&a, &b);
            r.to_f64(&v)
        };
        prop_assert!(rel(mi_circulant(&a, &m).unwrap().mi_bits, mi) <= 3e-15, "n = {}, theta = {}", n, theta);
        prop_assert!(rel(mse_circulant(&a, &m, 1.0).unwrap(), mse) <= 3e-15, "n = {}, theta = {}", n, theta);
    }

    #[test]
    fn decay_priors_with_unit_mean_keep_their_normaliser_exact(lb in -12.0f64..-1e-9) {
        // Z = (1 - beta) / ln(1/beta) to the last bits, however close beta is to 1.
        let beta = 1.0 - 10f64.powf(lb);
        let prior = Prior::exp_decay(beta, DecayExponent::TwoKOverN, DecayNormaliser::UnitMean).unwrap();
        let mut r = Reference::new();
        let want = {
            let b = r.num(beta);
            let lnb = r.ln(&b).neg();
            let v = r.div(&r.sub(&r.num(1.0), &b), &lnb);
            r.to_f64(&v)
        };
        prop_assert!(rel(prior.z(), want) <= 2e-15, "beta = {}", beta);
    }
}

/// Issue 20: the correlated flat limit lost 3.7e-14 relative for c about 2-100 with beta below
/// 1e-3 (theta 7, p 1/2, beta 1e-9: 0.09021699303948627 against 0.090216993039482948), where
/// the integrand's argument crosses 1; the uniform property test rarely drew such a beta. A
/// log-spaced grid over that region, and the reported point from the command line.
#[test]
fn correlated_flat_limit_where_the_argument_crosses_one() {
    let mut worst = (0.0f64, 0.0, 0.0);
    for i in 0..12 {
        for k in 0..7 {
            let c = 10f64.powf(0.01 + 3.0 * i as f64 / 11.0);
            let b = 10f64.powf(-9.0 + k as f64);
            let mut r = Reference::new();
            let want = flat_correlated_reference(&mut r, c, b);
            let e = rel(limits::flat_correlated_per_pixel(c, b), want);
            if e > worst.0 {
                worst = (e, c, b);
            }
        }
    }
    assert!(
        worst.0 <= 2e-15,
        "worst {:.2e} at c = {}, beta = {}",
        worst.0,
        worst.1,
        worst.2
    );
    let v = json(&[
        "limit", "flat", "--theta", "7", "--p", "0.5", "--beta", "1e-9", "--json",
    ]);
    assert!(
        rel(v["mi_bits"].as_f64().unwrap(), 0.090_216_993_039_482_948) < 2e-15,
        "{v}"
    );
}
