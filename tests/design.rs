//! Occluder design (issue 5): exhaustive optimum against an independent enumeration, the
//! menu and the ranking never beating it, pinhole widths at their ends, Toeplitz checks.

use std::f64::consts::PI;
use umbra::design::design_model;
use umbra::design::menu::singer_menu;
use umbra::design::pinhole::{best_circulant, optimal_box};
use umbra::design::rank::{rank, Kind, Options};
use umbra::info::apertures::{box_aperture, open, pinhole};
use umbra::info::mi::mi_circulant;

/// MI by a naive O(n^2) DFT: an enumeration that shares no code with the FFT path.
fn naive_mi(a: &[f64], d: &[f64], w: f64, j: f64) -> f64 {
    let n = a.len();
    let p = a.iter().sum::<f64>() / n as f64;
    let noise = n as f64 * (w + p * j);
    (0..n)
        .map(|k| {
            let (mut re, mut im) = (0.0, 0.0);
            for (i, &x) in a.iter().enumerate() {
                let t = -2.0 * PI * (i * k % n) as f64 / n as f64;
                re += x * t.cos();
                im += x * t.sin();
            }
            (1.0 + d[k] * (re * re + im * im) / noise).log2()
        })
        .sum()
}

#[test]
fn exhaustive_optimum_at_n_15_matches_an_independent_enumeration() {
    let n = 15;
    for (theta, beta) in [(0.1, 0.01), (100.0, 0.0178), (1e4, 0.5)] {
        let model = design_model(theta, beta, 0.0).unwrap();
        let d = model.scene_spectrum(n).unwrap();
        let (mask, best) = best_circulant(n, &model).unwrap();
        let mut naive_best = f64::NEG_INFINITY;
        for x in 1u32..1 << n {
            let a: Vec<f64> = (0..n).map(|i| (x >> i & 1) as f64).collect();
            naive_best = naive_best.max(naive_mi(&a, &d, 1.0, 0.0));
        }
        assert!(
            (best - naive_best).abs() < 1e-9 * best,
            "theta {theta}: {best} vs {naive_best}"
        );
        assert!((naive_mi(&mask, &d, 1.0, 0.0) - best).abs() < 1e-9 * best);
        // No menu entry and no circulant candidate of the ranking beats the optimum.
        for e in singer_menu(n).unwrap() {
            assert!(mi_circulant(&e.mask, &model).unwrap().mi_bits <= best * (1.0 + 1e-12));
        }
        let r = rank(n, &model, &Options::default()).unwrap();
        for c in r
            .candidates
            .iter()
            .filter(|c| matches!(c.kind, Kind::Menu | Kind::Flat | Kind::Pinhole | Kind::Open))
        {
            assert!(
                c.mi_bits <= best * (1.0 + 1e-12),
                "{} beats the exhaustive optimum",
                c.name
            );
        }
    }
}

#[test]
fn pinhole_widths_one_and_n_are_the_pinhole_and_the_open_aperture() {
    let model = design_model(10.0, 0.2, 1.0).unwrap();
    // Closed forms, independent of the FFT: one open cell has |a_hat_k| = 1 at every k; the open
    // aperture has |a_hat_0| = n and nothing else. Per pixel d_k = theta beta^(u_k), noise W + pJ.
    let d = |n: usize| model.scene_spectrum(n).unwrap();
    for n in [2usize, 17, 64] {
        let mi = |a: Vec<f64>| mi_circulant(&a, &model).unwrap().mi_bits;
        let (w, j) = (model.noise.w, model.noise.j);
        let pin: f64 = d(n)
            .iter()
            .map(|dk| (dk / (n as f64 * (w + j / n as f64))).ln_1p())
            .sum::<f64>()
            / 2f64.ln();
        let open_mi = (d(n)[0] * n as f64 / (w + j)).ln_1p() / 2f64.ln();
        assert!((mi(box_aperture(n, 1).unwrap()) - pin).abs() <= 1e-12 * pin, "n = {n}");
        assert!(
            (mi(box_aperture(n, n).unwrap()) - open_mi).abs() <= 1e-12 * open_mi,
            "n = {n}"
        );
        let (m, v) = optimal_box(n, &model).unwrap();
        assert!((1..=n).contains(&m) && v >= mi(pinhole(n).unwrap()) && v >= mi(open(n).unwrap()));
    }
}

#[test]
fn ranking_is_sorted_recommends_an_occluder_and_handles_hard_conditions() {
    for (theta, beta, j) in [(1e-8, 0.5, 0.0), (1e8, 0.001, 10.0), (30.0, 0.999, 1.0)] {
        let model = design_model(theta, beta, j).unwrap();
        let r = rank(63, &model, &Options::default()).unwrap();
        assert!(r.candidates.windows(2).all(|w| w[0].mi_bits >= w[1].mi_bits));
        assert_ne!(r.candidates[r.recommended].kind, Kind::Lens);
        for c in &r.candidates {
            assert!(
                c.mi_bits.is_finite() && c.mi_bits >= 0.0 && c.mse.is_finite() && c.mse > 0.0,
                "{c:?}"
            );
        }
    }
    let model = design_model(1.0, 0.5, 0.0).unwrap();
    assert!(rank(1, &model, &Options::default()).is_err());
    let bad_p = Options {
        p_requests: vec![1.5],
        ..Options::default()
    };
    assert!(rank(31, &model, &bad_p).unwrap_err().to_string().contains("p = 1.5"));
    let far = Options {
        p_requests: vec![0.01],
        ..Options::default()
    };
    let r = rank(40, &model, &far).unwrap();
    assert!(r.notes.iter().any(|n| n.contains("substituted")), "{:?}", r.notes);
}

#[test]
fn toeplitz_svd_near_a_vanishing_symbol() {
    // Symbol 1 - rho e^{if} with rho -> 1 vanishes at f = 0; T_n is then nearly singular
    // (smallest singular value ~ 1/n), yet the Szego mean still converges to the closed form.
    use umbra::info::toeplitz::{singular_values, szego_mean, toeplitz_from_symbol};
    for rho in [0.999, 1.0] {
        let g = 100.0;
        let f = |s: f64| (g * s * s).ln_1p();
        let (a, b) = (1.0 + g * (1.0 + rho * rho), 2.0 * g * rho);
        let exact = ((a + (a * a - b * b).sqrt()) / 2.0).ln();
        let mut last = f64::INFINITY;
        for n in [64usize, 256, 1024] {
            let sv = singular_values(&toeplitz_from_symbol(&[(0, 1.0), (1, -rho)], n).unwrap());
            assert!(sv.iter().all(|s| s.is_finite() && *s >= 0.0));
            let err = (szego_mean(&sv, f) - exact).abs();
            assert!(err < last, "rho {rho}, n {n}: error {err} did not shrink from {last}");
            last = err;
        }
        assert!(last < 0.02, "rho {rho}: {last}");
    }
}

#[test]
fn local_search_from_the_menu_comes_within_half_a_percent_of_the_exhaustive_optimum() {
    use umbra::design::greedy::greedy_mi;
    use umbra::design::menu::{best_entry, half_menu, singer_menu};
    // Over a grid of conditions (SNR, scene correlation, shot noise) at several n, the menu's
    // best entry refined by local search must come within 0.5% of the best of every nonzero
    // 0/1 circulant (brute force here), and never fall below greedy flips from the same start.
    for n in [7usize, 10, 13, 15] {
        let menu = if (n + 1).is_power_of_two() {
            singer_menu(n).unwrap()
        } else {
            half_menu(n)
        };
        for theta in [0.1, 10.0, 1e3, 1e5] {
            for beta in [0.01, 0.3, 0.9] {
                for j in [0.0, 1.0] {
                    let m = umbra::design::design_model(theta, beta, j).unwrap();
                    let best = (1u64..1 << n)
                        .map(|b| {
                            let a: Vec<f64> = (0..n).map(|k| ((b >> k) & 1) as f64).collect();
                            umbra::info::mi::mi_circulant(&a, &m).unwrap().mi_bits
                        })
                        .fold(f64::NEG_INFINITY, f64::max);
                    let start = &menu[best_entry(&menu, &m).unwrap().0].mask;
                    let local = umbra::design::local::local_search_menu(&menu, &m, 4 * n, 300, 1).unwrap();
                    let (_, greedy) = greedy_mi(start, &m, 50).unwrap();
                    let gap = (best - local.mi_bits) / best;
                    assert!(gap <= 0.005, "n {n} theta {theta} beta {beta} J {j}: gap {gap}");
                    assert!(
                        local.mi_bits >= greedy * (1.0 - 1e-12),
                        "n {n} theta {theta} beta {beta} J {j}: below greedy"
                    );
                    assert!(local.mi_bits <= best * (1.0 + 1e-12), "above the exhaustive optimum");
                }
            }
        }
    }
}
