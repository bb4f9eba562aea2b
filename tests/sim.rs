//! Property tests guarding the simulator (issue 6): linearity, fast products equal to their
//! dense matrices, each effect reducing to the simpler model as its strength vanishes, MI
//! against the information engine, LMMSE never worse than the prior, bit-for-bit
//! reproducibility, and dense operators only where an effect requires them.

use proptest::prelude::*;
use std::path::Path;
use std::process::Command;
use umbra::info::mi::mi_circulant;
use umbra::info::model::{Model, Noise, Normalisation};
use umbra::sim::operator::{Circulant, Circulant2D, Conv2D, ConvOutput, Operator, Separable, Toeplitz};
use umbra::sim::plan::{halfway_1d, plan, point_sampled, Occluder};
use umbra::sim::prior::ScenePrior;
use umbra::sim::reconstruct::Reconstructor;
use umbra::sim::scene::PriorKind;
use umbra::sim::scene::SceneFile;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 24,
        ..ProptestConfig::default()
    }
}

fn cells(bits: &[bool]) -> Vec<f64> {
    let mut v: Vec<f64> = bits.iter().map(|&b| b as u8 as f64).collect();
    if v.iter().all(|&x| x == 0.0) {
        v[0] = 1.0;
    }
    v
}

/// One operator of every representation, built from random cells of side n.
fn operators(n: usize, bits: &[bool]) -> Vec<Operator> {
    let c2 = cells(&bits[..2 * n - 1]);
    let c1 = cells(&bits[..n]);
    let k = 1 + bits.iter().filter(|&&b| b).count() % (2 * n - 1);
    vec![
        halfway_1d(&Occluder::line(c1.to_vec(), n, true).unwrap()),
        halfway_1d(&Occluder::line(c2.to_vec(), n, false).unwrap()),
        Operator::Toeplitz(Toeplitz {
            rows: 2 * n - k,
            cols: k,
            c: c2.clone(),
            scale: 1.0 / k as f64,
        }),
        Operator::Dense(point_sampled(&Occluder::line(c2.to_vec(), n, false).unwrap(), 0.37, Some(0.8)).unwrap()),
        Operator::Stack(vec![
            halfway_1d(&Occluder::line(c1.to_vec(), n, true).unwrap()),
            Operator::Dense(point_sampled(&Occluder::line(c2.to_vec(), n, false).unwrap(), 0.3, None).unwrap()),
        ]),
        Operator::Separable(Separable {
            u: Box::new(halfway_1d(&Occluder::line(c1.to_vec(), n, true).unwrap())),
            v: Box::new(halfway_1d(&Occluder::line(c2.to_vec(), n, false).unwrap())),
        }),
        Operator::Circulant2D(Circulant2D {
            rows: n,
            cols: n,
            mask: (0..n * n).map(|q| bits[q % bits.len()] as u8 as f64).collect(),
        }),
        Operator::Conv2D(
            Conv2D::new(
                (n, n + 1),
                (2.min(n), 3),
                cells(&bits[..2.min(n) * 3]),
                ConvOutput::Full,
                0.5,
            )
            .unwrap(),
        ),
    ]
}

/// The full 2D linear convolution by its definition, `Y[i, j] = s sum_kl M[i - k, j - l] X[k, l]`.
fn naive_conv(x: &[f64], (sr, sc): (usize, usize), m: &[f64], (mr, mc): (usize, usize), s: f64) -> Vec<f64> {
    let (yr, yc) = (sr + mr - 1, sc + mc - 1);
    let mut y = vec![0.0; yr * yc];
    for k in 0..sr {
        for l in 0..sc {
            for a in 0..mr {
                for b in 0..mc {
                    y[(k + a) * yc + (l + b)] += s * m[a * mc + b] * x[k * sc + l];
                }
            }
        }
    }
    y
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    let scale = b.iter().map(|x| x.abs()).fold(1e-300, f64::max);
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol * scale)
}

proptest! {
    #![proptest_config(config())]

    // The 2D linear convolution against its definition (independent of the FFT code), and
    // both adjoints: <A x, y> = <x, A^T y> and, for the occluder, <A(m) x, y> = <m, B(x)^T y>.
    #[test]
    fn conv2d_matches_its_definition_and_both_adjoints_hold(
        sr in 1usize..9, sc in 1usize..9, mr in 1usize..6, mc in 1usize..6, valid in any::<bool>(),
        vals in proptest::collection::vec(-2.0f64..2.0, 300),
        scale in 0.1f64..3.0,
    ) {
        let valid = valid && sr >= mr && sc >= mc;
        let (m, m2) = (&vals[..mr * mc], &vals[100..100 + mr * mc]);
        let x = &vals[30..30 + sr * sc];
        let op = Conv2D::new((sr, sc), (mr, mc), m.to_vec(), if valid { ConvOutput::Valid } else { ConvOutput::Full }, scale).unwrap();
        let full = naive_conv(x, (sr, sc), m, (mr, mc), scale);
        let (yr, yc) = op.out_shape();
        let expect: Vec<f64> = if valid {
            (0..yr).flat_map(|i| (0..yc).map(move |j| (i + mr - 1, j + mc - 1))).map(|(i, j)| full[i * (sc + mc - 1) + j]).collect()
        } else {
            full
        };
        prop_assert!(close(&op.apply(x), &expect, 1e-12), "A x differs from the definition");
        let full2 = naive_conv(x, (sr, sc), m2, (mr, mc), scale);
        if !valid {
            prop_assert!(close(&op.apply_occluder(m2, x), &full2, 1e-12), "A(m) x differs from the definition");
        }
        let y = &vals[150..150 + yr * yc];
        let o = Operator::Conv2D(op);
        for (lhs, rhs, what) in [
            (dot(&o.apply(x), y), dot(x, &o.apply_t(y)), "A^T"),
            (dot(&o.apply_occluder(m2, x).unwrap(), y), dot(m2, &o.occluder_adjoint(x, y).unwrap()), "occluder adjoint"),
        ] {
            let size = norm(&o.apply(x)).max(1e-300) * norm(y) + norm(m2) * norm(y) * norm(x);
            prop_assert!((lhs - rhs).abs() <= 1e-12 * size, "{what}: {lhs} vs {rhs}");
        }
    }

    // Every operator that is a convolution with an occluder: its own occluder gives its own
    // product, and the occluder adjoint is the adjoint of m -> A(m) x.
    #[test]
    fn occluder_products_and_adjoints(
        n in 2usize..14,
        bits in proptest::collection::vec(any::<bool>(), 400),
        xs in proptest::collection::vec(-3.0f64..3.0, 800),
    ) {
        for op in operators(n, &bits) {
            let Some(len) = op.occluder_len() else { continue };
            let x = &xs[..op.cols()];
            let y = &xs[200..200 + op.rows()];
            let m = &xs[500..500 + len];
            let lhs = dot(&op.apply_occluder(m, x).unwrap(), y);
            let rhs = dot(m, &op.occluder_adjoint(x, y).unwrap());
            let size = norm(m) * norm(x) * norm(y) + 1e-300;
            prop_assert!((lhs - rhs).abs() <= 1e-12 * size, "{}: occluder adjoint {lhs} vs {rhs}", op.kind());
        }
    }

    #[test]
    fn fast_products_equal_dense_and_are_linear(
        n in 2usize..14,
        bits in proptest::collection::vec(any::<bool>(), 400),
        xs in proptest::collection::vec(-3.0f64..3.0, 400),
        alpha in -2.0f64..2.0,
    ) {
        for op in operators(n, &bits) {
            let d = op.to_dense().unwrap();
            let x = &xs[..op.cols()];
            let z = &xs[op.cols()..2 * op.cols()];
            let y = &xs[..op.rows()];
            let dense_x: Vec<f64> = (&d * nalgebra::DVector::from_column_slice(x)).iter().copied().collect();
            prop_assert!(close(&op.apply(x), &dense_x, 1e-12), "{}: A x differs from its dense matrix", op.kind());
            let dense_t: Vec<f64> = (d.transpose() * nalgebra::DVector::from_column_slice(y)).iter().copied().collect();
            prop_assert!(close(&op.apply_t(y), &dense_t, 1e-12), "{}: A^T y differs", op.kind());
            let comb: Vec<f64> = x.iter().zip(z).map(|(a, b)| alpha * a + b).collect();
            let lhs = op.apply(&comb);
            let rhs: Vec<f64> = op.apply(x).iter().zip(op.apply(z)).map(|(a, b)| alpha * a + b).collect();
            prop_assert!(close(&lhs, &rhs, 1e-12), "{}: not linear", op.kind());
        }
    }

    #[test]
    fn effects_reduce_to_the_simpler_model(n in 2usize..20, bits in proptest::collection::vec(any::<bool>(), 40)) {
        let c1 = cells(&bits[..n]);
        let c2 = cells(&bits[..2 * n - 1]);
        // Depth 1/2 point-sampled is exactly the circulant / Toeplitz operator.
        for (c, repeat) in [(&c1, true), (&c2, false)] {
            let half = halfway_1d(&Occluder::line(c.to_vec(), n, repeat).unwrap()).to_dense().unwrap();
            let ps = point_sampled(&Occluder::line(c.to_vec(), n, repeat).unwrap(), 0.5, None).unwrap();
            prop_assert!((&half - &ps).abs().max() == 0.0, "depth 1/2 is not the halfway operator");
            // Near field with the distance going to infinity tends to the paraxial operator,
            // with the stated bound 1/(1 + D^2) on the relative departure.
            for d in [10.0, 1e3, 1e6] {
                let nf = point_sampled(&Occluder::line(c.to_vec(), n, repeat).unwrap(), 0.5, Some(d)).unwrap();
                let bound = umbra::sim::geometry::paraxial_error(d) / n as f64;
                prop_assert!((&nf - &half).abs().max() <= bound * (1.0 + 1e-12));
            }
        }
        // One plane of a multi-plane stack is the planar operator.
        let one = Operator::Stack(vec![halfway_1d(&Occluder::line(c1.to_vec(), n, true).unwrap())]);
        prop_assert!((one.to_dense().unwrap() - halfway_1d(&Occluder::line(c1.to_vec(), n, true).unwrap()).to_dense().unwrap()).abs().max() < 1e-14);
        // The stretched operator at depth 1/2 (k = n) is the square halfway Toeplitz operator.
        let st = Operator::Toeplitz(Toeplitz { rows: n, cols: n, c: c2.clone(), scale: 1.0 / n as f64 });
        prop_assert_eq!(st.to_dense().unwrap(), halfway_1d(&Occluder::line(c2.to_vec(), n, false).unwrap()).to_dense().unwrap());
    }

    #[test]
    fn mi_matches_the_information_engine_and_lmmse_beats_the_prior(
        n in 3usize..60,
        bits in proptest::collection::vec(any::<bool>(), 60),
        theta in 0.01f64..1e4,
        beta in 0.01f64..0.99,
    ) {
        let c1 = cells(&bits[..n]);
        let op = halfway_1d(&Occluder::line(c1.to_vec(), n, true).unwrap());
        let prior = ScenePrior::new(PriorKind::ExpDecay, Some(beta), theta, 0.0).unwrap();
        let sigma2 = 1.0 / n as f64;
        let rec = Reconstructor::new(&op, &prior, sigma2, None).unwrap();
        let model = Model::new(theta, Noise::new(1.0, 0.0).unwrap(), prior.prior, Normalisation::PerPixel).unwrap();
        let Operator::Circulant(Circulant { row }) = &op else { unreachable!() };
        let engine = mi_circulant(row, &model).unwrap().mi_bits;
        let sim = rec.figures().mi_bits.unwrap();
        prop_assert!((engine - sim).abs() <= 1e-9 * engine.max(1.0), "{engine} vs {sim}");
        // The dense route on the same operator (as a dense matrix) agrees too.
        let dense = Operator::Dense(op.to_dense().unwrap());
        let rd = Reconstructor::new(&dense, &prior, sigma2, None).unwrap();
        prop_assert!((rd.figures().mi_bits.unwrap() - sim).abs() <= 1e-6 * sim.max(1.0));
        let trace_q: f64 = prior.spectrum(n).iter().sum();
        for f in [rec.figures(), rd.figures()] {
            let e = f.expected_sse.unwrap();
            prop_assert!(e >= 0.0 && e <= trace_q * (1.0 + 1e-12), "expected error {e} above the prior variance {trace_q}");
        }
    }
}

fn scene(text: &str) -> SceneFile {
    SceneFile::parse(text, Path::new(".")).unwrap()
}

const BASE: &str = "[occluder]\nkind = \"family\"\nfamily = \"singer\"\n[noise]\nsnr_db = 10.0\n[scene]\nprior = \"exp-decay\"\nbeta = 0.1\n[run]\nn = 63\nsamples = 3\n";

#[test]
fn same_seed_same_output_bit_for_bit() {
    let s = scene(BASE);
    let a = umbra::sim::run::run(&s).unwrap();
    let b = umbra::sim::run::run(&s).unwrap();
    assert_eq!(a.traces.reconstruction, b.traces.reconstruction);
    assert_eq!(a.traces.observation, b.traces.observation);
    assert_eq!(a.report.mse_per_pixel.0.to_bits(), b.report.mse_per_pixel.0.to_bits());
    let c = umbra::sim::run::run(&scene(&BASE.replace("samples = 3", "samples = 3\nseed = 2"))).unwrap();
    assert_ne!(a.traces.scene, c.traces.scene);
}

#[test]
fn a_dense_operator_is_built_only_when_an_effect_requires_it() {
    let cases = [
        ("", false),
        ("[geometry]\ndepth = 0.3\n", false),
        ("[geometry]\ndistance = 0.7\n", true),
        ("[geometry]\ndepth = 0.3\noff_halfway = \"point-sampled\"\n", true),
        ("[geometry]\ndistance = 100.0\nextra_scene_distances = [150.0]\n", true),
    ];
    for (geom, dense) in cases {
        let p = plan(&scene(&format!("{geom}{BASE}"))).unwrap().build().unwrap();
        let has_dense = match &p {
            Operator::Dense(_) => true,
            Operator::Stack(parts) => parts.iter().any(|q| matches!(q, Operator::Dense(_))),
            _ => false,
        };
        assert_eq!(has_dense, dense, "{geom:?}: {}", p.kind());
    }
    let nr = plan(&scene(
        &BASE
            .replace("n = 63", "n = 64")
            .replace("family = \"singer\"", "family = \"singer\"\nrepeat = false"),
    ))
    .unwrap()
    .build()
    .unwrap();
    assert!(matches!(nr, Operator::Toeplitz(Toeplitz { .. })));
    let sep = plan(&scene("[geometry]\ndimension = 2\n[occluder]\nkind = \"doorway\"\nrepeat = false\n[noise]\ntheta = 1.0\n[run]\nn = 8\n")).unwrap().build().unwrap();
    assert!(matches!(sep, Operator::Separable(Separable { .. })));
}

#[test]
fn reconstruction_error_matches_the_posterior_trace_on_average() {
    // 400 samples: the empirical MSE is within 4 standard errors of the expected one.
    let s = scene(&BASE.replace("samples = 3", "samples = 400"));
    let out = umbra::sim::run::run(&s).unwrap();
    let (m, hw) = out.report.mse_per_pixel;
    let e = out.report.expected_mse_per_pixel.unwrap();
    assert!(
        (m - e).abs() < 2.0 * hw + 1e-12,
        "empirical {m} +- {hw} vs expected {e}"
    );
    assert!(e < out.report.prior_variance_per_pixel);
}

#[test]
fn bad_scene_files_name_the_key() {
    let cases: [(&str, &str); 9] = [
        ("[occluder]\nkind = \"family\"\n", "missing field"),
        (
            &BASE.replace("snr_db = 10.0", "snr_db = 10.0\nloud = 3"),
            "unknown field `loud`",
        ),
        (&format!("[geometry]\ndepth = 1.5\n{BASE}"), "geometry.depth"),
        (&format!("[geometry]\ndistance = -1.0\n{BASE}"), "geometry.distance"),
        (&BASE.replace("n = 63", "n = 0"), "run.n"),
        (&BASE.replace("beta = 0.1", "beta = 1.0"), "scene.beta"),
        (
            &BASE.replace("snr_db = 10.0", "w = 0.0\nj = 0.0\ntheta = 1.0"),
            "noise.w = noise.j = 0",
        ),
        (
            &BASE.replace("family = \"singer\"", "family = \"nope\""),
            "occluder.family",
        ),
        ("[run]\nn = [", "line 2"),
    ];
    for (text, want) in cases {
        let e = match SceneFile::parse(text, Path::new(".")).and_then(|s| plan(&s).map(|_| ())) {
            Err(e) => e.to_string(),
            Ok(()) => panic!("accepted: {text}"),
        };
        assert!(e.contains(want), "{want:?} not in {e:?}");
    }
    // The family exists but not at this length: the error says which lengths would do.
    let e = plan(&scene(&BASE.replace("n = 63", "n = 64"))).unwrap_err().to_string();
    assert!(e.contains("singer") && e.contains("umbra families"), "{e}");
    // A dense operator too large for memory is refused with its size, before anything is built.
    let e = umbra::sim::operator::check_dense(1 << 16, 1 << 16).unwrap_err();
    assert!(e.to_string().contains("GiB"), "{e}");
    let big = format!(
        "[geometry]\ndistance = 0.5\n{}",
        BASE.replace("n = 63", "n = 20000")
            .replace("kind = \"family\"\nfamily = \"singer\"", "kind = \"open\"")
    );
    let e = plan(&scene(&big)).err().unwrap().to_string();
    assert!(e.contains("20000 x 20000") && e.contains("GiB"), "{e}");
    // An unreadable image file.
    let e = umbra::sim::run::run(&scene(
        &BASE.replace("beta = 0.1", "beta = 0.1\nimage = \"/nonexistent/x.png\""),
    ))
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("scene.image"), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn the_scene_parser_never_panics(text in "\\PC{0,200}") {
        let _ = SceneFile::parse(&text, Path::new("."));
    }

    #[test]
    fn mutated_scene_files_never_panic(cut in 0usize..200, junk in "[\\[\\]=\"a-z0-9.\\n -]{0,12}") {
        let base = format!("[geometry]\ndepth = 0.4\n{BASE}");
        let cut = cut.min(base.len());
        let text = format!("{}{}{}", &base[..cut], junk, &base[cut..]);
        if let Ok(s) = SceneFile::parse(&text, Path::new(".")) {
            if s.run.n <= 256 && s.run.samples <= 4 {
                let _ = umbra::sim::run::run(&s);
            }
        }
    }
}

#[test]
fn every_reconstruction_route_agrees_with_the_dense_solve() {
    let prior2 = ScenePrior::new(PriorKind::ExpDecay, Some(0.2), 30.0, 0.5).unwrap();
    let n = 7;
    let door = plan(&scene("[geometry]\ndimension = 2\n[occluder]\nkind = \"doorway\"\nrepeat = false\n[noise]\ntheta = 1.0\n[run]\nn = 7\n")).unwrap().build().unwrap();
    let xor = plan(&scene("[geometry]\ndimension = 2\n[occluder]\nkind = \"family\"\nfamily = \"singer\"\n[noise]\ntheta = 1.0\n[run]\nn = 7\n")).unwrap().build().unwrap();
    for p in [&door, &xor] {
        let x = prior2.sample(n, 1, true, 3, 1);
        let y = p.apply(&x);
        let fast = Reconstructor::new(p, &prior2, 0.01, Some(n)).unwrap();
        assert_ne!(fast.route(), "dense Cholesky");
        // The dense route needs the 2D prior as a dense matrix: build Q column by column.
        let d = prior2.spectrum_2d(n);
        let mut q = nalgebra::DMatrix::zeros(n * n, n * n);
        for j in 0..n * n {
            let mut e = vec![rustfft::num_complex::Complex64::new(0.0, 0.0); n * n];
            e[j].re = 1.0;
            umbra::fft::forward_2d(&mut e, n, n);
            e.iter_mut().zip(&d).for_each(|(z, dk)| *z *= dk);
            umbra::fft::inverse_2d(&mut e, n, n);
            for i in 0..n * n {
                q[(i, j)] = e[i].re;
            }
        }
        let a = p.to_dense().unwrap();
        let mean = nalgebra::DVector::from_element(n * n, 0.5);
        let r = nalgebra::DVector::from_vec(y.clone()) - &a * &mean;
        let s = &a * &q * a.transpose() + nalgebra::DMatrix::identity(n * n, n * n) * 0.01;
        let want = mean + &q * a.transpose() * s.clone().cholesky().unwrap().solve(&r);
        let got = fast.solve(&y, 0.5).x_hat;
        assert!(close(&got, want.as_slice(), 1e-9), "{}", fast.route());
        // The dense and conjugate-gradient routes of a 2D run take the 2D prior covariance too.
        let dense = Operator::Dense(a.clone());
        let direct = Reconstructor::new(&dense, &prior2, 0.01, Some(n)).unwrap();
        assert_eq!(direct.route(), "dense Cholesky");
        assert!(
            close(&direct.solve(&y, 0.5).x_hat, want.as_slice(), 1e-9),
            "2D dense route"
        );
        let cg2 = Reconstructor::Cg {
            op: p,
            prior: prior2.clone(),
            sigma2: 0.01,
            tol: 1e-12,
            side: Some(n),
        };
        assert!(close(&cg2.solve(&y, 0.5).x_hat, want.as_slice(), 1e-8), "2D CG route");
        let mi_dense = (s.cholesky().unwrap().l().diagonal().iter().map(|v| v.ln()).sum::<f64>() * 2.0
            - (n * n) as f64 * 0.01f64.ln())
            / std::f64::consts::LN_2;
        let mi = fast.figures().mi_bits.unwrap();
        assert!((mi - mi_dense).abs() < 1e-8 * mi_dense, "{mi} vs {mi_dense}");
    }
    // Conjugate gradients (forced by size) against the dense route on a Toeplitz operator.
    let prior = ScenePrior::new(PriorKind::ExpDecay, Some(0.3), 10.0, 0.0).unwrap();
    let random_cells = |len: usize, seed: u64| -> Vec<f64> {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..len).map(|_| (rng.random::<f64>() < 0.5) as u8 as f64).collect()
    };
    let c = random_cells(2 * 3100 - 1, 9);
    let op = Operator::Toeplitz(Toeplitz {
        rows: 3100,
        cols: 3100,
        c,
        scale: 1.0 / 3100.0,
    });
    let cg = Reconstructor::new(&op, &prior, 1.0 / 3100.0, None).unwrap();
    assert_eq!(cg.route(), "conjugate gradients");
    let x = prior.sample(3100, 1, false, 5, 1);
    let y = op.apply(&x);
    let small_ok = {
        let sub = Operator::Toeplitz(Toeplitz {
            rows: 300,
            cols: 300,
            c: random_cells(599, 10),
            scale: 1.0 / 300.0,
        });
        let xs = prior.sample(300, 1, false, 5, 1);
        let ys = sub.apply(&xs);
        let d = Reconstructor::new(&sub, &prior, 1.0 / 300.0, None).unwrap();
        let dense = Operator::Dense(sub.to_dense().unwrap());
        let d2 = Reconstructor::new(&dense, &prior, 1.0 / 300.0, None).unwrap();
        let forced_cg = Reconstructor::Cg {
            op: &sub,
            prior: prior.clone(),
            sigma2: 1.0 / 300.0,
            tol: umbra::sim::reconstruct::CG_TOL,
            side: None,
        };
        let want = d2.solve(&ys, 0.0).x_hat;
        close(&d.solve(&ys, 0.0).x_hat, &want, 1e-9) && close(&forced_cg.solve(&ys, 0.0).x_hat, &want, 1e-7)
    };
    assert!(small_ok);
    let xh = cg.solve(&y, 0.0).x_hat;
    let mse = xh.iter().zip(&x).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / 3100.0;
    assert!(
        mse.is_finite() && mse < 10.0,
        "CG reconstruction error {mse} not below the prior variance"
    );
}

#[test]
fn every_example_scene_runs_and_beats_its_prior() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    let mut count = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let s = SceneFile::load(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            let out = umbra::sim::run::run(&s).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            let r = &out.report;
            assert!(r.mse_per_pixel.0 < r.prior_variance_per_pixel, "{}: {r:?}", p.display());
            // MI where the route computes it; on the conjugate-gradient route, convergence instead.
            match &r.cg {
                Some(cg) => assert!(cg.converged && r.mi_bits.is_none(), "{}: {cg:?}", p.display()),
                None => assert!(r.mi_bits.is_some_and(|m| m > 0.0), "{}", p.display()),
            }
            count += 1;
        }
    }
    assert!(count >= 6, "examples/ has {count} scene files");
}

#[test]
fn glass_frames_and_image_scenes_run() {
    let glass = scene(&format!(
        "[geometry]\ndistance = 1.0\n[glass]\nthickness = 0.3\nindex = 1.5\n{}",
        BASE.replace("family = \"singer\"", "family = \"singer\"\nrepeat = false")
            .replace("n = 63", "n = 32")
    ));
    let p = plan(&glass).unwrap();
    assert!(matches!(p.build().unwrap(), Operator::Dense(_)));
    assert!(p.effects.iter().any(|e| e.name == "flat glass" && e.present));
    // All light is kept: every column sums as for the open near-field aperture.
    let open = point_sampled(
        &Occluder::line(vec![1.0; 63].to_vec(), 32, false).unwrap(),
        0.5,
        Some(1.0),
    )
    .unwrap();
    let a = p.build().unwrap().to_dense().unwrap();
    for j in 0..32 {
        assert!((a.column(j).sum() - open.column(j).sum()).abs() < 1e-12);
    }
    assert!(umbra::sim::run::run(&glass).is_ok());
    let e = SceneFile::parse(
        &format!("[glass]\nthickness = 0.3\nindex = 0.5\n{BASE}"),
        Path::new("."),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("glass.index"), "{e}");
    // An image file as the scene: rescaled to the prior's mean and variance.
    let dir = std::env::temp_dir().join(format!("umbra-img-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let img = image::GrayImage::from_fn(40, 30, |x, y| image::Luma([((x * 7 + y * 3) % 256) as u8]));
    let path = dir.join("scene.png");
    img.save(&path).unwrap();
    let s = SceneFile::parse(
        &BASE.replace(
            "beta = 0.1",
            &format!("beta = 0.1\nmean = 2.0\nimage = \"{}\"", path.display()),
        ),
        Path::new("."),
    )
    .unwrap();
    let out = umbra::sim::run::run(&s).unwrap();
    let x = &out.traces.scene;
    let m = x.iter().sum::<f64>() / x.len() as f64;
    assert!((m - 2.0).abs() < 1e-9, "mean {m}");
    // One fixed scene: every sample observes it with its own noise draw.
    assert_eq!(out.report.samples, s.run.samples, "every sample of an image scene runs");
    let _ = std::fs::remove_dir_all(&dir);
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn one_layer_of_a_layered_occluder_is_the_planar_case(
        n in 2usize..16,
        bits in proptest::collection::vec(any::<bool>(), 32),
        depth in 0.05f64..0.95,
        repeat in any::<bool>(),
    ) {
        use umbra::sim::layers::{layered_operator, Grid, Layer};
        let cells = if repeat { cells(&bits[..n]) } else { cells(&bits[..2 * n - 1]) };
        let main = Layer { height: depth * 3.0, cells: cells.clone(), grid: Grid::Mask { n, repeat } };
        let planar = point_sampled(&Occluder::line(cells.to_vec(), n, repeat).unwrap(), depth, None).unwrap();
        let one = layered_operator(std::slice::from_ref(&main), &[3.0], n).unwrap().to_dense().unwrap();
        prop_assert!((&one - &planar).abs().max() < 1e-12);
        // An all-open extra layer changes nothing; an opaque one blocks everything it covers.
        let open = Layer { height: 1.0, cells: vec![1.0; 5], grid: Grid::Even };
        let two = layered_operator(&[main.clone(), open], &[3.0], n).unwrap().to_dense().unwrap();
        prop_assert!((&two - &planar).abs().max() < 1e-12);
        let shut = Layer { height: 1.0, cells: vec![0.0; 5], grid: Grid::Even };
        let dark = layered_operator(&[main, shut], &[3.0], n).unwrap().to_dense().unwrap();
        prop_assert!(dark.abs().max() == 0.0);
    }
}

#[test]
fn extra_layers_in_scene_files() {
    let s = scene(&format!("[[extra_layer]]\ndepth = 0.3\nseq = \"10110\"\n{BASE}"));
    let p = plan(&s).unwrap();
    assert!(p.effects.iter().any(|e| e.name == "non-planar occluder" && e.present));
    assert!(umbra::sim::run::run(&s).is_ok());
    let e = SceneFile::parse(
        &format!("[[extra_layer]]\ndepth = 1.3\nseq = \"10\"\n{BASE}"),
        Path::new("."),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("extra_layer[0].depth"), "{e}");
    let e = SceneFile::parse(
        &format!("[[extra_layer]]\ndepth = 0.3\nseq = \"1x\"\n{BASE}"),
        Path::new("."),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("extra_layer[0].seq"), "{e}");
}

#[test]
fn hard_ends_stay_finite_and_never_worse_than_the_prior() {
    // Tiny and huge SNR, a singular operator (the open aperture repeating: every AC eigenvalue
    // is zero) and an ill-conditioned one (a near-field operator at D = 0.02).
    let cases = [
        BASE.replace("snr_db = 10.0", "theta = 1e-8"),
        BASE.replace("snr_db = 10.0", "theta = 1e8"),
        BASE.replace("kind = \"family\"\nfamily = \"singer\"", "kind = \"open\"")
            .replace("snr_db = 10.0", "theta = 1e6"),
        format!(
            "[geometry]\ndistance = 0.02\n{}",
            BASE.replace("snr_db = 10.0", "theta = 1e6")
                .replace("family = \"singer\"", "family = \"singer\"\nrepeat = false")
                .replace("n = 63", "n = 64")
        ),
    ];
    for text in &cases {
        let out = umbra::sim::run::run(&scene(text)).unwrap();
        let r = &out.report;
        assert!(
            r.mse_per_pixel.0.is_finite() && r.psnr_db.is_none_or(f64::is_finite),
            "{text}: {r:?}"
        );
        let e = r.expected_mse_per_pixel.unwrap();
        assert!(
            e.is_finite() && e >= 0.0 && e <= r.prior_variance_per_pixel * (1.0 + 1e-9),
            "{text}: {r:?}"
        );
        assert!(r.mi_bits.is_some_and(|m| m.is_finite() && m >= 0.0), "{text}: {r:?}");
    }
}

#[test]
fn a_checkpointed_run_resumes_to_the_same_numbers() {
    use umbra::sim::run::{run, run_checkpointed, Checkpoint, Checkpointing};
    let dir = std::env::temp_dir().join(format!("umbra-cp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("cp.json");
    let full = scene(&BASE.replace("samples = 3", "samples = 12"));
    let whole = run(&full).unwrap();
    // A run killed after 5 samples leaves their errors behind (here: written by a 5-sample run).
    let part = run_checkpointed(
        &scene(&BASE.replace("samples = 3", "samples = 5")),
        Some(&Checkpointing {
            path: &path,
            fingerprint: "f".into(),
        }),
    )
    .unwrap();
    let saved: Checkpoint = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(saved.errors.len(), 5);
    assert_eq!(part.report.samples, 5);
    let c = Checkpointing {
        path: &path,
        fingerprint: "f".into(),
    };
    let resumed = run_checkpointed(&full, Some(&c)).unwrap();
    assert_eq!(
        resumed.report.mse_per_pixel.0.to_bits(),
        whole.report.mse_per_pixel.0.to_bits()
    );
    assert_eq!(resumed.traces.reconstruction, whole.traces.reconstruction);
    // A checkpoint of another scene is refused, and so is one that does not reproduce.
    let other = Checkpointing {
        path: &path,
        fingerprint: "g".into(),
    };
    assert!(run_checkpointed(&full, Some(&other))
        .err()
        .unwrap()
        .to_string()
        .contains("different scene"));
    let mut bad = saved.clone();
    bad.errors[0] += 1.0;
    std::fs::write(&path, serde_json::to_string(&bad).unwrap()).unwrap();
    assert!(run_checkpointed(&full, Some(&c))
        .err()
        .unwrap()
        .to_string()
        .contains("does not reproduce"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Scenes given as a `.npy` array or a 16-bit TIFF are read at their precision, and
/// `--save-npy` writes what was simulated back as float64 arrays.
#[test]
fn npy_and_tiff_scenes_and_saved_arrays() {
    let dir = std::env::temp_dir().join(format!("umbra-npy-scene-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // A 2D float64 array: a ramp. Rescaled to mean 0 and theta it keeps its shape exactly.
    let (r, c) = (20usize, 24usize);
    let vals: Vec<f64> = (0..r * c).map(|q| (q % c) as f64 + 0.25 * (q / c) as f64).collect();
    let npy = umbra::mask::npy::f64_npy(&[r, c], &vals);
    std::fs::write(dir.join("ramp.npy"), &npy).unwrap();
    // The same picture as a 16-bit TIFF: values that 8 bits would merge stay distinct.
    let tiff = image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::from_fn(c as u32, r as u32, |x, y| {
        image::Luma([(x as u16) * 2000 + (y as u16) * 500 + 7])
    });
    let mut bytes = std::io::Cursor::new(Vec::new());
    tiff.write_to(&mut bytes, image::ImageOutputFormat::Tiff).unwrap();
    std::fs::write(dir.join("ramp.tif"), bytes.into_inner()).unwrap();
    for name in ["ramp.npy", "ramp.tif"] {
        let text = format!(
            "[occluder]\nkind = \"random\"\np = 0.5\n[scene]\nimage = \"{}\"\n[noise]\ntheta = 100.0\n[run]\nn = 12\n[geometry]\ndimension = 2\n",
            dir.join(name).display()
        );
        let path = dir.join(format!("{name}.toml"));
        std::fs::write(&path, &text).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_umbra"))
            .args(["simulate", path.to_str().unwrap(), "--save-npy", dir.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        let scene = umbra::mask::npy::parse_npy_raw(&std::fs::read(dir.join("scene.npy")).unwrap()).unwrap();
        assert_eq!((scene.rows, scene.cols), (12, 12), "{name}");
        // Nearest-pixel resampling of the ramp: along a row the values rise; rescaled to mean 0.
        let row0 = &scene.values[..12];
        assert!(row0.windows(2).all(|w| w[1] > w[0]), "{name}: {row0:?}");
        let mean = scene.values.iter().sum::<f64>() / 144.0;
        assert!(mean.abs() < 1e-9, "{name}: mean {mean}");
        let var = scene.values.iter().map(|v| v * v).sum::<f64>() / 144.0;
        assert!((var - 100.0).abs() < 1e-6, "{name}: variance {var}");
        for f in ["observation.npy", "reconstruction.npy"] {
            let a = umbra::mask::npy::parse_npy_raw(&std::fs::read(dir.join(f)).unwrap()).unwrap();
            assert!(
                a.values.iter().all(|v| v.is_finite()) && a.values.len() >= 144,
                "{name} {f}"
            );
        }
    }
    // A scene array with a NaN is refused with its position.
    let mut bad = vals.clone();
    bad[c + 3] = f64::NAN;
    std::fs::write(dir.join("bad.npy"), umbra::mask::npy::f64_npy(&[r, c], &bad)).unwrap();
    let text = format!(
        "[occluder]\nkind = \"random\"\np = 0.5\n[scene]\nimage = \"{}\"\n[noise]\ntheta = 100.0\n[run]\nn = 12\n",
        dir.join("bad.npy").display()
    );
    std::fs::write(dir.join("bad.toml"), &text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_umbra"))
        .args(["simulate", dir.join("bad.toml").to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("row 1, column 3"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Conjugate gradients reports its true residual and whether it converged; a run on the CG
/// route carries that status in its report.
#[test]
fn conjugate_gradients_report_residual_and_convergence() {
    use umbra::sim::reconstruct::conjugate_gradient;
    let n = 40;
    let a = nalgebra::DMatrix::from_fn(n, n, |i, j| 1.0 / (1.0 + (i as f64 - j as f64).abs()));
    let s = &a * a.transpose() + nalgebra::DMatrix::identity(n, n) * 1e-3;
    let b: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
    let apply = |v: &[f64]| (&s * nalgebra::DVector::from_column_slice(v)).as_slice().to_vec();
    let (x, st) = conjugate_gradient(apply, &b, 1e-10, 1000, &|_, _| {});
    let res = nalgebra::DVector::from_column_slice(&b) - &s * nalgebra::DVector::from_column_slice(&x);
    let rel = res.norm() / nalgebra::DVector::from_column_slice(&b).norm();
    assert!(
        (st.relative_residual - rel).abs() <= 1e-3 * rel + 1e-15,
        "{st:?} vs {rel}"
    );
    assert!(
        st.converged && st.iterations > 0 && st.relative_residual <= 1e-9,
        "{st:?}"
    );
    // Two iterations cannot reach 1e-14 on this ill-conditioned system: reported, not hidden.
    let (_, st) = conjugate_gradient(apply, &b, 1e-14, 2, &|_, _| {});
    assert!(
        !st.converged && st.iterations == 2 && st.relative_residual > 1e-13,
        "{st:?}"
    );
    // A 1D off-halfway scene beyond the direct solver's size goes by CG and reports it.
    let scene = SceneFile::parse(
        "[occluder]\nkind = \"random\"\np = 0.5\nrepeat = false\n[noise]\ntheta = 10.0\n[run]\nn = 4000\nsamples = 1\n[geometry]\ndepth = 0.3\n",
        Path::new("."),
    )
    .unwrap();
    let out = umbra::sim::run::run(&scene).unwrap();
    let cg = out.report.cg.expect("the CG route reports its status");
    assert_eq!(out.report.route, "conjugate gradients");
    assert!(cg.converged && cg.relative_residual <= 10.0 * cg.tolerance, "{cg:?}");
}

/// The 2D convolution windows the planner uses: at halfway they are the tensor operator of
/// `tensor_entry` (non-repeating and repeating), and off halfway a rank-1 mask gives the
/// Kronecker product of the two 1D stretched Toeplitz operators.
#[test]
fn convolution_windows_match_the_tensor_and_stretched_operators() {
    use umbra::sim::plan::{conv_window_2d, tensor_entry};
    for n in [2usize, 3, 5, 6] {
        for repeat in [false, true] {
            let side = if repeat { n } else { 2 * n - 1 };
            let cells: Vec<f64> = (0..side * side)
                .map(|q| ((q * 7 + q / 3) % 5 < 2) as u8 as f64)
                .collect();
            let d = conv_window_2d(&Occluder::square(cells.to_vec(), n, repeat).unwrap(), n, n)
                .unwrap()
                .to_dense()
                .unwrap();
            // A repeating mask reads period cell (j - i - 1) mod n along each axis, as the
            // planner's 2D circulant (and the 1D circulant) do; a finite one tensor_entry's cell.
            let want = if repeat {
                let m2: Vec<f64> = (0..n * n)
                    .map(|q| cells[((q / n + n - 1) % n) * n + (q % n + n - 1) % n])
                    .collect();
                Operator::Circulant2D(Circulant2D {
                    rows: n,
                    cols: n,
                    mask: m2,
                })
                .to_dense()
                .unwrap()
            } else {
                nalgebra::DMatrix::from_fn(n * n, n * n, |i, j| {
                    tensor_entry(&cells, n, false, i, j) / (n * n) as f64
                })
            };
            assert!((&d - &want).abs().max() < 1e-14, "n = {n}, repeat = {repeat}");
        }
        // Off halfway, a rank-1 non-repeating mask a b^T: the stretched 2D operator is U (x) V.
        let l = 2 * n - 1;
        let a: Vec<f64> = (0..l).map(|k| ((k * 5) % 3 != 0) as u8 as f64).collect();
        let b: Vec<f64> = (0..l).map(|k| ((k * 3) % 4 < 2) as u8 as f64).collect();
        let cells: Vec<f64> = a.iter().flat_map(|&x| b.iter().map(move |&y| x * y)).collect();
        for ns in 1..2 * n {
            let no = 2 * n - ns;
            let d = conv_window_2d(&Occluder::square(cells.to_vec(), n, false).unwrap(), ns, no)
                .unwrap()
                .to_dense()
                .unwrap();
            let t = |c: &[f64]| {
                Operator::Toeplitz(Toeplitz {
                    rows: no,
                    cols: ns,
                    c: c.to_vec(),
                    scale: 1.0 / ns as f64,
                })
                .to_dense()
                .unwrap()
            };
            let want = t(&a).kronecker(&t(&b));
            assert!((&d - &want).abs().max() < 1e-14, "n = {n}, ns = {ns}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    // For random valid scenes: exactly one rule is chosen; it is never costlier than another
    // accepted fast candidate; a dense one is chosen only when no fast one was accepted; and
    // every accepted candidate of the chosen shape is the same linear map (all are exact).
    #[test]
    fn the_planner_keeps_the_cheapest_exact_candidate(
        two_d in any::<bool>(),
        repeat in any::<bool>(),
        n in 2usize..7,
        depth_choice in 0usize..3,
        near in any::<bool>(),
        planes in 1usize..3,
        point in any::<bool>(),
        seed in 0u64..1000,
    ) {
        let depth = [0.5, 0.3, 0.62][depth_choice];
        let mut text = format!(
            "[occluder]\nkind = \"random\"\np = 0.5\nrepeat = {repeat}\n[noise]\ntheta = 10.0\n[run]\nn = {n}\nseed = {seed}\n[geometry]\ndimension = {}\ndepth = {depth}\ndistance = {}\noff_halfway = \"{}\"\n",
            if two_d { 2 } else { 1 },
            if near { 1.5 } else { 1e6 },
            if point && !two_d { "point-sampled" } else { "stretched" },
        );
        if planes == 2 && !two_d {
            text.push_str("extra_scene_distances = [3000000.0]\n");
        }
        let s = SceneFile::parse(&text, Path::new(".")).unwrap();
        let p = match plan(&s) {
            Ok(p) => p,
            // A tiny random mask may come out all closed: a scene the simulator refuses.
            Err(e) if e.to_string().contains("blocks every cell") => {
                prop_assert_eq!(e.key_name(), Some("occluder"));
                return Ok(());
            }
            Err(e) => return Err(TestCaseError::fail(e.to_string())),
        };
        let chosen: Vec<_> = p.rules.iter().filter(|r| r.chosen).collect();
        prop_assert_eq!(chosen.len(), 1);
        let c = chosen[0];
        for r in p.rules.iter().filter(|r| r.accepted) {
            if !r.dense {
                prop_assert!(!c.dense, "dense {} chosen although {} (fast) applies", c.rule, r.rule);
                prop_assert!(c.cost.unwrap().flops <= r.cost.unwrap().flops, "{} costlier than {}", c.rule, r.rule);
            }
        }
        let all = umbra::sim::plan::every_candidate(&s).unwrap();
        let chosen_op = p.build().unwrap();
        let reference = chosen_op.to_dense().unwrap();
        for (name, cand, op) in &all {
            // Each recipe describes the operator it builds: shape, name and product cost.
            prop_assert_eq!(cand.recipe.shape(), (op.rows(), op.cols()), "{}", name);
            prop_assert_eq!(cand.recipe.kind(), op.kind(), "{}", name);
            prop_assert_eq!(cand.recipe.product_cost(), op.cost(), "{}", name);
            if op.rows() == chosen_op.rows() && op.cols() == chosen_op.cols() {
                let d = op.to_dense().unwrap();
                let gap = (&d - &reference).abs().max();
                prop_assert!(gap < 1e-12, "{name} differs from the chosen {} by {gap}", c.rule);
            }
        }
    }
}

proptest! {
    #![proptest_config(config())]

    // Any window of the full convolution (the padding is the smallest period with no
    // wrap-around into the window, scene or occluder): against the definition, and adjoints.
    #[test]
    fn conv2d_windows_match_the_definition(
        sr in 1usize..8, sc in 1usize..8, mr in 1usize..7, mc in 1usize..7,
        a in 0.0f64..1.0, b in 0.0f64..1.0, c in 0.0f64..1.0, d in 0.0f64..1.0,
        vals in proptest::collection::vec(-2.0f64..2.0, 400),
    ) {
        let (fr, fc) = (sr + mr - 1, sc + mc - 1);
        let row = ((fr - 1) as f64 * a) as usize;
        let col = ((fc - 1) as f64 * b) as usize;
        let rows = 1 + ((fr - row - 1) as f64 * c) as usize;
        let cols = 1 + ((fc - col - 1) as f64 * d) as usize;
        let (m, x) = (&vals[..mr * mc], &vals[50..50 + sr * sc]);
        let op = Conv2D::new((sr, sc), (mr, mc), m.to_vec(), ConvOutput::Window { row, col, rows, cols }, 0.7).unwrap();
        let full = naive_conv(x, (sr, sc), m, (mr, mc), 0.7);
        let want: Vec<f64> = (0..rows).flat_map(|i| (0..cols).map(move |j| (i + row) * fc + j + col)).map(|q| full[q]).collect();
        prop_assert!(close(&op.apply(x), &want, 1e-12), "window ({row}, {col}) {rows} x {cols}");
        let y = &vals[150..150 + rows * cols];
        let m2 = &vals[300..300 + mr * mc];
        let o = Operator::Conv2D(op);
        let size = norm(x) * norm(y) * (norm(m) + norm(m2)) + 1e-300;
        prop_assert!((dot(&o.apply(x), y) - dot(x, &o.apply_t(y))).abs() <= 1e-12 * size);
        prop_assert!((dot(&o.apply_occluder(m2, x).unwrap(), y) - dot(m2, &o.occluder_adjoint(x, y).unwrap())).abs() <= 1e-12 * size);
    }
}

/// A scene built as a value is the scene its TOML text describes (every field, through the
/// serialised form), and runs to the same numbers.
#[test]
fn scenes_built_as_values_are_the_scenes_their_files_describe() {
    use umbra::sim::scene::{OccluderSpec, OffHalfway};
    let text = "[geometry]\ndimension = 2\ndepth = 0.4\noff_halfway = \"stretched\"\n[occluder]\nkind = \"random\"\np = 0.3\nrepeat = false\n[scene]\nprior = \"exp-decay\"\nbeta = 0.2\nmean = 0.5\n[noise]\nw = 2.0\nj = 1.0\nsnr_db = 15.0\n[run]\nn = 12\nseed = 9\nsamples = 2\n";
    let parsed = scene(text);
    let built = SceneFile::builder(OccluderSpec::random(0.3).repeating(false), 12)
        .dimension(2)
        .depth(0.4)
        .off_halfway(OffHalfway::Stretched)
        .exp_decay(0.2)
        .mean(0.5)
        .noise(2.0, 1.0)
        .snr_db(15.0)
        .seed(9)
        .samples(2)
        .build()
        .unwrap();
    assert_eq!(
        serde_json::to_value(&parsed).unwrap(),
        serde_json::to_value(&built).unwrap()
    );
    let (a, b) = (
        umbra::sim::run::run(&parsed).unwrap(),
        umbra::sim::run::run(&built).unwrap(),
    );
    assert_eq!(a.report.mse_per_pixel.0.to_bits(), b.report.mse_per_pixel.0.to_bits());
    // A builder validates like the parser: p outside (0, 1) is refused with the key.
    let e = SceneFile::builder(OccluderSpec::random(1.5), 12)
        .build()
        .unwrap_err()
        .to_string();
    assert!(e.contains("occluder.p"), "{e}");
}

/// Settings that are words are enums: an unknown word is refused with the words accepted.
#[test]
fn word_settings_refuse_unknown_words_naming_the_accepted_ones() {
    for (text, bad, good) in [
        ("[occluder]\nkind = \"fmaily\"\n", "fmaily", "family"),
        (
            "[occluder]\nkind = \"open\"\n[scene]\nprior = \"gauss\"\n",
            "gauss",
            "exp-decay",
        ),
        (
            "[occluder]\nkind = \"open\"\n[geometry]\noff_halfway = \"sampled\"\n",
            "sampled",
            "point-sampled",
        ),
    ] {
        let e = SceneFile::parse(&format!("{text}[noise]\ntheta = 1.0\n[run]\nn = 8\n"), Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(e.contains(bad) && e.contains(good), "{e}");
    }
    use umbra::sim::scene::{OccluderKind, PriorKind};
    assert_eq!(OccluderKind::WORDS.len(), 9);
    assert_eq!(PriorKind::ExpDecay.to_string(), "exp-decay");
}

/// The occluder value refuses cells that do not fit its resolution.
#[test]
fn an_occluder_value_has_the_cells_its_resolution_needs() {
    assert!(Occluder::line(vec![1.0; 7], 7, true).is_ok());
    assert!(Occluder::line(vec![1.0; 13], 7, false).is_ok());
    let e = Occluder::line(vec![1.0; 8], 7, true).unwrap_err().to_string();
    assert!(e.contains("7 cells") && e.contains('8'), "{e}");
    assert!(Occluder::square(vec![1.0; 49], 7, true).is_ok());
    assert!(Occluder::square(vec![1.0; 48], 7, true).is_err());
    assert!(Occluder::line(vec![f64::NAN; 7], 7, true).is_err());
    let o = Occluder::square((0..9).map(f64::from).collect(), 3, true).unwrap();
    // Periodic extension: cell (a, b) of the extended 5 x 5 mask is cell (a mod 3, b mod 3).
    assert_eq!(o.cell_2d(4, 3), o.cells()[3]);
    assert_eq!(o.side(), 3);
}

/// A 2D scene on two planes (thesis 3.16 in 2D): the observation is the sum of each plane's
/// shadow; the plane with the occluder halfway is a convolution window, the other is
/// point-sampled, and together they equal the point-sampled operators of both planes side by
/// side (so the fast halfway part agrees with ray tracing at f = 1/2).
#[test]
fn two_scene_planes_in_2d_sum_their_shadows() {
    for repeat in [false, true] {
        let s = scene(&format!(
            "[geometry]\ndimension = 2\ndistance = 1000.0\nextra_scene_distances = [1600.0]\n[occluder]\nkind = \"random\"\np = 0.5\nrepeat = {repeat}\n[noise]\ntheta = 10.0\n[run]\nn = 7\nseed = 3\n"
        ));
        let pl = plan(&s).unwrap();
        assert_eq!(pl.planes, 2);
        let chosen = pl.rules.iter().find(|r| r.chosen).unwrap();
        assert_eq!(chosen.rule, "depth stack");
        let a = pl.build().unwrap().to_dense().unwrap();
        assert_eq!((a.nrows(), a.ncols()), (49, 98));
        let occ = Occluder::from_scene(&s).unwrap();
        let p1 = umbra::sim::plan::point_sampled_2d(&occ, 0.5, None).unwrap();
        let p2 = umbra::sim::plan::point_sampled_2d(&occ, 500.0 / 1600.0, None).unwrap();
        let expect = nalgebra::DMatrix::from_fn(49, 98, |i, j| if j < 49 { p1[(i, j)] } else { p2[(i, j - 49)] });
        assert!((&a - &expect).abs().max() < 1e-15, "repeat = {repeat}");
        let out = umbra::sim::run::run(&s).unwrap();
        assert_eq!(out.traces.scene.len(), 98);
        assert!(out.report.mse_per_pixel.0 < out.report.prior_variance_per_pixel);
    }
}

/// `simulate --explain` on every example lists every rule of the planner, marks exactly one as
/// chosen, gives accepted rules their costs, and names the solver with its cost.
#[test]
fn explain_lists_every_rule_with_costs_for_every_example() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        let out = Command::new(env!("CARGO_BIN_EXE_umbra"))
            .args(["simulate", "--explain", "--json"])
            .arg(&p)
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}: {}",
            p.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let rules = v["rules"].as_array().unwrap();
        assert_eq!(rules.len(), umbra::sim::plan::RULES.len(), "{}", p.display());
        assert_eq!(
            rules.iter().filter(|r| r["chosen"] == true).count(),
            1,
            "{}",
            p.display()
        );
        for r in rules {
            let accepted = r["accepted"] == true;
            assert_eq!(
                accepted,
                r["cost"]["flops"].as_f64().is_some_and(|f| f > 0.0),
                "{}: {r}",
                p.display()
            );
            assert!(!r["reason"].as_str().unwrap().is_empty());
        }
        assert!(v["solver"]["route"].is_string(), "{}", p.display());
        // The CLI prints the library's plan: the same value, field for field, and nothing was
        // run to get it (no report).
        let s = SceneFile::load(&p).unwrap();
        let lib = serde_json::to_value(umbra::api::sim::explain(&s).unwrap()).unwrap();
        assert_eq!(v, lib, "{}", p.display());
        assert!(v.get("report").is_none(), "{}", p.display());
        // The plan's solver is the one the run uses, and its discretisation the run's noise.
        let run = umbra::api::sim::simulate(&s, None).unwrap();
        assert_eq!(
            serde_json::to_value(&run.report.solver).unwrap(),
            v["solver"],
            "{}",
            p.display()
        );
        assert_eq!(
            run.report.sigma2,
            v["discretisation"]["sigma2"].as_f64().unwrap(),
            "{}",
            p.display()
        );
        // The text form prints the same table.
        let text = Command::new(env!("CARGO_BIN_EXE_umbra"))
            .args(["simulate", "--explain"])
            .arg(&p)
            .output()
            .unwrap();
        let t = String::from_utf8_lossy(&text.stdout);
        assert_eq!(
            t.lines().filter(|l| l.trim_start().starts_with("=>")).count(),
            1,
            "{}:\n{t}",
            p.display()
        );
        assert!(t.contains("flops"), "{}:\n{t}", p.display());
        let lines: Vec<&str> = v["text"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| l.as_str().unwrap())
            .collect();
        assert_eq!(t.lines().collect::<Vec<_>>(), lines, "{}", p.display());
    }
}

/// From a hostile-input pass: a geometry that carries no light to the sensor is refused (not run
/// as pure noise), and theta beyond 1e300 written directly is refused as it is from snr_db.
#[test]
fn a_scene_with_no_light_or_an_overflowing_theta_is_refused() {
    let dark = scene("[geometry]\ndimension = 2\ndistance = 3.0\ndepth = 0.01\n[occluder]\nkind = \"pinhole\"\nrepeat = false\n[noise]\nsnr_db = 20.0\n[run]\nn = 8\n");
    let e = match umbra::sim::run::run(&dark) {
        Ok(_) => panic!("a dark scene ran"),
        Err(e) => e.to_string(),
    };
    assert!(
        e.contains("no light reaches the observation") && e.contains("geometry.depth"),
        "{e}"
    );
    for theta in ["1e301", "1e308"] {
        let e = SceneFile::parse(
            &format!("[occluder]\nkind = \"open\"\n[noise]\ntheta = {theta}\n[run]\nn = 8\n"),
            Path::new("."),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("1e300"), "{e}");
    }
}

/// Equivalent occluders (3.19), checked against an independent computation: the two frames'
/// transfer matrices written out from the geometry (observation pixel i sees scene pixel j
/// through frame cell j - i + n - 1), the doorway system solved by floating-point LU, and the
/// places and sizes of the wrong pixels compared with the library's exact substitution and
/// with the places its report names (only the first row; the corner off by S - c_0).
#[test]
fn equivalent_occluders_wrong_pixels_match_an_independent_solve() {
    use umbra::sim::equivalent::{substitute, BorderCount};
    for n in 3..=5usize {
        let side = 2 * n - 1;
        let open_door = |a: usize, b: usize| a < n && b < n;
        let open_anti = |a: usize, b: usize| !(a >= n && b < n);
        let matrix = |open: &dyn Fn(usize, usize) -> bool| {
            nalgebra::DMatrix::from_fn(n * n, n * n, |i, j| {
                let (a, b) = (j / n + n - 1 - i / n, j % n + n - 1 - i % n);
                assert!(a < side && b < side);
                open(a, b) as u8 as f64
            })
        };
        let x: Vec<i128> = (0..n * n).map(|q| ((q * 7 + 3) % 10) as i128).collect();
        let xv = nalgebra::DVector::from_iterator(n * n, x.iter().map(|&v| v as f64));
        let y = matrix(&open_anti) * xv;
        let xh = matrix(&open_door)
            .lu()
            .solve(&y)
            .expect("the doorway matrix is invertible");
        let err: Vec<i128> = (0..n * n).map(|q| xh[q].round() as i128 - x[q]).collect();
        let s = substitute(n, &x);
        assert_eq!(s.error, err, "n = {n}");
        // Independently: the wrong pixels are exactly the first row, the corner off by the
        // total less the first column, the others by minus their column sums.
        let col = |j: usize| (0..n).map(|i| x[i * n + j]).sum::<i128>();
        let total: i128 = x.iter().sum();
        for (q, &e) in err.iter().enumerate() {
            let want = match (q / n, q % n) {
                (0, 0) => total - col(0),
                (0, j) => -col(j),
                _ => 0,
            };
            assert_eq!(e, want, "n = {n}, pixel {q}");
        }
        let c = BorderCount::of(&s.error, n);
        assert_eq!(c.containing_line(), Some(0), "n = {n}: {}", c.describe());
        assert_eq!((c.wrong, c.on_line, c.interior), (n, [n, 0, 1, 1], 0), "n = {n}");
    }
}

/// docs/architecture.md's table of the planner's rules is held to the code: every rule of
/// `RULES` in order with its `handles` text, and the recipe each rule is seen to propose on the
/// example scenes and a few more (every rule must be seen accepting).
#[test]
fn the_architecture_table_lists_every_rule_and_its_recipe() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = std::fs::read_to_string(root.join("docs/architecture.md")).unwrap();
    let table: Vec<Vec<String>> = doc
        .split("## The planner")
        .nth(1)
        .unwrap()
        .lines()
        .skip_while(|l| !l.starts_with("| rule |"))
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            l.trim_matches('|')
                .split(" | ")
                .map(|c| c.trim().trim_matches('`').to_string())
                .collect()
        })
        .collect();
    let names: Vec<&str> = umbra::sim::plan::RULES.iter().map(|r| r.name).collect();
    assert_eq!(table.iter().map(|r| r[0].as_str()).collect::<Vec<_>>(), names);
    for (row, rule) in table.iter().zip(umbra::sim::plan::RULES) {
        assert_eq!(row[1], rule.handles, "{}", rule.name);
    }
    let mut scenes: Vec<SceneFile> = std::fs::read_dir(root.join("examples"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| SceneFile::load(&p).unwrap())
        .collect();
    for extra in [
        "[occluder]\nkind = \"random\"\np = 0.5\nrepeat = false\n[noise]\ntheta = 10.0\n[run]\nn = 16\n",
        "[geometry]\ndimension = 2\n[occluder]\nkind = \"random\"\np = 0.5\nrepeat = true\n[noise]\ntheta = 10.0\n[run]\nn = 8\n",
        "[geometry]\ndimension = 2\n[occluder]\nkind = \"doorway\"\nrepeat = false\n[noise]\ntheta = 1.0\n[run]\nn = 8\n",
    ] {
        scenes.push(scene(extra));
    }
    let mut seen: std::collections::BTreeMap<&str, std::collections::BTreeSet<String>> = Default::default();
    for s in &scenes {
        for (name, cand, _) in umbra::sim::plan::every_candidate(s).unwrap() {
            let v = serde_json::to_value(&cand.recipe).unwrap();
            seen.entry(name)
                .or_default()
                .insert(v["recipe"].as_str().unwrap().to_string());
        }
    }
    for row in &table {
        let got = seen
            .get(row[0].as_str())
            .unwrap_or_else(|| panic!("rule {} never accepted", row[0]));
        assert_eq!(got.iter().collect::<Vec<_>>(), vec![&row[2]], "rule {}", row[0]);
    }
}

/// A long run says where it is: every sample in order and, on the conjugate-gradient route,
/// every iteration of each solve, numbered from 1, the last of each solve at the stopping
/// tolerance, and the most iterations reported equal to the run's worst solve.
#[test]
fn a_run_reports_each_sample_and_each_cg_iteration() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/nonrepeating-2d.toml");
    let s = SceneFile::load(&path).unwrap();
    let seen = std::sync::Mutex::new(vec![]);
    let out = umbra::sim::run::run_observed(&s, None, &|p| seen.lock().unwrap().push(p)).unwrap();
    let seen = seen.into_inner().unwrap();
    let cg = out.report.cg.expect("this example is solved by conjugate gradients");
    let mut worst = 0;
    for k in 0..s.run.samples {
        let mine: Vec<_> = seen.iter().filter(|p| p.sample == k).collect();
        assert!(
            mine[0].iteration.is_none() && mine.iter().all(|p| p.samples == s.run.samples),
            "sample {k}"
        );
        let its: Vec<(usize, f64)> = mine[1..].iter().map(|p| p.iteration.unwrap()).collect();
        assert_eq!(
            its.iter().map(|i| i.0).collect::<Vec<_>>(),
            (1..=its.len()).collect::<Vec<_>>()
        );
        assert!(its.last().unwrap().1 <= cg.tolerance, "sample {k}: {:?}", its.last());
        worst = worst.max(its.len());
    }
    // Samples are reported in order.
    assert!(seen.windows(2).all(|w| w[0].sample <= w[1].sample));
    assert_eq!(worst, cg.iterations);
}
