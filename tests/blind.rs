//! Blind occluder estimation from the user's side (thesis 4.5): `umbra blind simulate`,
//! `estimate` and `reconstruct`, the library's model against dense computations, and the bad
//! inputs users have.

mod common;
use common::umbra;
use std::path::{Path, PathBuf};
use umbra::nlos::blind::estimate::{colour_frames, estimate, FrameKind, Readings};
use umbra::nlos::blind::metrics::recovery;
use umbra::nlos::blind::model::{convolve_full, Image, Motion, Simulation, SnrOn};
use umbra::sim::operator::{Conv2D, ConvOutput};

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("umbra-blind-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn npy(path: &Path) -> (Vec<usize>, Vec<f64>) {
    let bytes = std::fs::read(path).unwrap();
    umbra::mask::npy::parse_npy_nd(&bytes, 1 << 27, |_| Ok(())).unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

const IDEAL: &str = r#"
scene = 10
occluder = 7
frames = 40
seed = 4
[motion.lights]
per_frame = 1
"#;

/// Noiseless single switching lights: the thresholded window the CLI writes is the true
/// occluder up to a shift, cell for cell, and the run is deterministic under a seed.
#[test]
fn the_cli_recovers_an_ideal_occluder_exactly() {
    let d = dir("ideal");
    std::fs::write(d.join("s.toml"), IDEAL).unwrap();
    let (code, _, err) = umbra(&[
        "blind",
        "simulate",
        s(&d.join("s.toml")),
        "--out",
        s(&d.join("v.npy")),
        "--occluder",
        s(&d.join("o.npy")),
    ]);
    assert_eq!(code, 0, "{err}");
    let (shape, _) = npy(&d.join("v.npy"));
    assert_eq!(shape, vec![40, 16, 16]);
    for run in ["a", "b"] {
        let (code, _, err) = umbra(&[
            "blind",
            "estimate",
            s(&d.join("v.npy")),
            "--iterations",
            "25",
            "--seed",
            "3",
            "--occluder-size",
            "7",
            "--out",
            s(&d.join(format!("e{run}.npy"))),
            "--occluder",
            s(&d.join(format!("w{run}.npy"))),
        ]);
        assert_eq!(code, 0, "{err}");
    }
    assert_eq!(
        std::fs::read(d.join("ea.npy")).unwrap(),
        std::fs::read(d.join("eb.npy")).unwrap()
    );
    let (_, truth) = npy(&d.join("o.npy"));
    let (wshape, got) = npy(&d.join("wa.npy"));
    assert_eq!(wshape, vec![7, 7]);
    // The occluder is 7 x 7 inside a 16 x 16 frame: the window of largest sum is the occluder
    // itself when its shadow is exact.
    assert_eq!(got, truth);
}

/// The forward model is the dense sum `Y[i] = sum_j A[i - j] X[j]`, and the occluder adjoint
/// passes the dot-product test `<A(m) x, y> = <m, G(x, y)>` on a non-square case.
#[test]
fn the_forward_model_and_the_occluder_adjoint_against_dense_sums() {
    let a = Image::new(3, 5, (0..15).map(|k| ((k * 7 + 1) % 4) as f64).collect()).unwrap();
    let x = Image::new(4, 2, (0..8).map(|k| (k as f64 * 0.7).sin()).collect()).unwrap();
    let y = convolve_full(&a, &x);
    let mut dense = vec![0.0; 6 * 6];
    for i in 0..6 {
        for j in 0..6 {
            for p in 0..4 {
                for q in 0..2 {
                    if i >= p && j >= q && i - p < 3 && j - q < 5 {
                        dense[i * 6 + j] += a.at(i - p, j - q) * x.at(p, q);
                    }
                }
            }
        }
    }
    let e = y
        .data
        .iter()
        .zip(&dense)
        .map(|(u, v)| (u - v).abs())
        .fold(0.0, f64::max);
    assert!(e < 1e-12, "{e}");
    let conv = Conv2D::new((4, 2), (3, 5), a.data.clone(), ConvOutput::Full, 1.0).unwrap();
    let m: Vec<f64> = (0..15).map(|k| (k as f64 * 1.3).cos()).collect();
    let w: Vec<f64> = (0..36).map(|k| ((k * 5) % 7) as f64 - 3.0).collect();
    let lhs: f64 = conv
        .apply_occluder(&m, &x.data)
        .iter()
        .zip(&w)
        .map(|(u, v)| u * v)
        .sum();
    let rhs: f64 = m
        .iter()
        .zip(conv.occluder_adjoint(&x.data, &w))
        .map(|(u, v)| u * v)
        .sum();
    assert!((lhs - rhs).abs() < 1e-10 * lhs.abs().max(1.0), "{lhs} against {rhs}");
}

/// Recovery is measured modulo shift, scale and half-turn: an estimate that is the occluder,
/// shifted, scaled and half-turned, scores 1; the metric computed on a scaled estimate equals the
/// unscaled one.
#[test]
fn recovery_is_invariant_to_the_ambiguities() {
    let sim = Simulation {
        scene: 8,
        occluder: 6,
        open: 0.5,
        correlation_rounds: 0,
        frames: 3,
        channels: 1,
        motion: Motion::Lights { per_frame: 1 },
        snr_db: None,
        snr_on: SnrOn::Raw,
        effects: Default::default(),
        seed: 11,
    }
    .run()
    .unwrap();
    let occ = &sim.occluder;
    let turned = occ.half_turn();
    let mut e = Image::zeros(13, 13);
    for r in 0..6 {
        for c in 0..6 {
            e.data[(r + 5) * 13 + c + 2] = 3.5 * turned.at(r, c) + 0.25;
        }
    }
    let r1 = recovery(&e, occ).unwrap();
    assert!((r1.correlation - 1.0).abs() < 1e-12 && r1.fraction_right == 1.0 && r1.at == (5, 2));
    let scaled = Image {
        data: e.data.iter().map(|v| v * 40.0).collect(),
        ..e.clone()
    };
    assert_eq!(recovery(&scaled, occ).unwrap().at, r1.at);
    // Algorithm 1's estimate on this noiseless video is exact after one frame.
    let frames = colour_frames(&sim.video, FrameKind::Difference).unwrap();
    let est = estimate(&frames, 2, &Readings::default(), 1, |_, _| {}).unwrap();
    assert!(recovery(&est.estimate, occ).unwrap().correlation > 1.0 - 1e-12);
}

/// The posterior-mean regulariser and the replacement age the claims report, recomputed here
/// from their definitions.
#[test]
fn the_numbers_blind_summaries_report_match_independent_computations() {
    // ln(1/k1) / -ln(k2) = 74.27 for 0.8 and 0.997, so the first whole age is 75.
    let age = ((1.0f64 / 0.8).ln() / -(0.997f64.ln())).floor() as usize + 1;
    assert_eq!(
        umbra::nlos::blind::online::replacement_age(0.8, 0.997, umbra::nlos::blind::online::Growth::Reciprocal, 1000),
        Some(age)
    );
    let sim = Simulation {
        scene: 6,
        occluder: 4,
        open: 0.5,
        correlation_rounds: 0,
        frames: 5,
        channels: 1,
        motion: Motion::Lights { per_frame: 2 },
        snr_db: Some(10.0),
        snr_on: SnrOn::Raw,
        effects: Default::default(),
        seed: 2,
    }
    .run()
    .unwrap();
    // sigma_x^2: mean square of the scene minus its temporal mean.
    let t = sim.scene.len();
    let mut sq = 0.0;
    for p in 0..36 {
        let m: f64 = sim.scene.iter().map(|f| f[0].data[p]).sum::<f64>() / t as f64;
        sq += sim.scene.iter().map(|f| (f[0].data[p] - m).powi(2)).sum::<f64>();
    }
    let want = sim.sigma * sim.sigma / (sq / (36 * t) as f64);
    let got = umbra::nlos::blind::study::map_lambda(&sim, 1.0);
    assert!((got - want).abs() < 1e-12 * want, "{got} against {want}");
}

/// Bad videos, sizes and settings are refused with exit code 2 and a message naming them.
#[test]
fn bad_inputs_are_refused_by_name() {
    let d = dir("bad");
    std::fs::write(d.join("s.toml"), IDEAL).unwrap();
    let v = d.join("v.npy");
    assert_eq!(umbra(&["blind", "simulate", s(&d.join("s.toml")), "--out", s(&v)]).0, 0);
    let two_d = d.join("flat.npy");
    std::fs::write(&two_d, umbra::mask::npy::f64_npy(&[4, 4], &[1.0; 16])).unwrap();
    let mut nan = vec![0.0; 3 * 4 * 4];
    nan[20] = f64::NAN;
    let nan_path = d.join("nan.npy");
    std::fs::write(&nan_path, umbra::mask::npy::f64_npy(&[3, 4, 4], &nan)).unwrap();
    let occ = d.join("occ.npy");
    std::fs::write(
        &occ,
        umbra::mask::npy::f64_npy(&[3, 3], &[1.0, 0.0, 1.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0]),
    )
    .unwrap();
    let out = d.join("o.npy");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["blind", "estimate", s(&two_d), "--out", s(&out)], "shape [4, 4]"),
        (vec!["blind", "estimate", s(&nan_path), "--out", s(&out)], "frame 1"),
        (
            vec!["blind", "estimate", s(&v), "--iterations", "0", "--out", s(&out)],
            "iterations = 0",
        ),
        (
            vec![
                "blind",
                "estimate",
                s(&v),
                "--iterations",
                "60",
                "--draws",
                "without-replacement",
                "--out",
                s(&out),
            ],
            "39 frames available",
        ),
        (
            vec!["blind", "estimate", s(&v), "--occluder-size", "20", "--out", s(&out)],
            "occluder size",
        ),
        (
            vec!["blind", "estimate", s(&v), "--occluder", s(&occ), "--out", s(&out)],
            "--occluder-size",
        ),
        (
            vec!["blind", "estimate", s(&v), "--out", s(&out), "--png", s(&out)],
            "two different paths",
        ),
        (
            vec![
                "blind",
                "reconstruct",
                s(&v),
                "--occluder",
                s(&occ),
                "--scene-size",
                "10",
                "--lambda",
                "0",
                "--out",
                s(&out),
            ],
            "lambda = 0",
        ),
        (
            vec![
                "blind",
                "reconstruct",
                s(&v),
                "--occluder",
                s(&occ),
                "--scene-size",
                "100",
                "--lambda",
                "1",
                "--out",
                s(&out),
            ],
            "scene size = 100",
        ),
        (
            vec![
                "blind",
                "reconstruct",
                s(&v),
                "--occluder",
                s(&v),
                "--scene-size",
                "10",
                "--lambda",
                "1",
                "--out",
                s(&out),
            ],
            "2D array",
        ),
    ];
    for (args, want) in cases {
        let (code, _, err) = umbra(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err:?} lacks {want:?}");
        assert!(!err.contains("panicked"), "{err}");
    }
    std::fs::write(
        d.join("bad.toml"),
        "scene = 10\noccluder = 7\nframes = 1\n[motion.lights]\nper_frame = 1\n",
    )
    .unwrap();
    let (code, _, err) = umbra(&["blind", "simulate", s(&d.join("bad.toml")), "--out", s(&out)]);
    assert_eq!(code, 2);
    assert!(err.contains("frames = 1"), "{err}");
}

/// Found by a hostile pass: values near 1e155 or 1e-200 overflowed or underflowed the
/// correlation and the normal equations (finite but wrong estimates, a residual of 0); an
/// all-zero video gave an all-zero occluder; outputs could replace the input or each other under
/// a different spelling of one path.
#[test]
fn extreme_scales_are_exact_and_degenerate_videos_and_paths_are_refused() {
    let d = dir("hostile");
    std::fs::write(d.join("s.toml"), IDEAL).unwrap();
    let v = d.join("v.npy");
    let o = d.join("o.npy");
    assert_eq!(
        umbra(&[
            "blind",
            "simulate",
            s(&d.join("s.toml")),
            "--out",
            s(&v),
            "--occluder",
            s(&o)
        ])
        .0,
        0
    );
    let (shape, values) = npy(&v);
    let est = |path: &Path, out: &Path| {
        let (code, _, err) = umbra(&[
            "blind",
            "estimate",
            s(path),
            "--iterations",
            "20",
            "--draws",
            "sequential",
            "--out",
            s(out),
        ]);
        assert_eq!(code, 0, "{err}");
        npy(out).1
    };
    let base = est(&v, &d.join("e.npy"));
    let rec = |path: &Path, out: &Path| {
        let (code, _, err) = umbra(&[
            "blind",
            "reconstruct",
            s(path),
            "--occluder",
            s(&o),
            "--scene-size",
            "10",
            "--lambda",
            "0.01",
            "--out",
            s(out),
        ]);
        assert_eq!(code, 0, "{err}");
        npy(out).1
    };
    let rbase = rec(&v, &d.join("r.npy"));
    for k in [1e155, 1e300, 1e-200, 1e-300] {
        let p = d.join("scaled.npy");
        let scaled: Vec<f64> = values.iter().map(|x| x * k).collect();
        std::fs::write(&p, umbra::mask::npy::f64_npy(&shape, &scaled)).unwrap();
        let e = est(&p, &d.join("es.npy"));
        let top = base.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let err = e.iter().zip(&base).map(|(a, b)| (a / k - b).abs()).fold(0.0, f64::max) / top;
        assert!(err < 1e-10, "scale {k}: {err}");
        if k < 1e200 && k > 1e-250 {
            let r = rec(&p, &d.join("rs.npy"));
            let top = rbase.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let err = r.iter().zip(&rbase).map(|(a, b)| (a / k - b).abs()).fold(0.0, f64::max) / top;
            assert!(err < 1e-10, "reconstruction at scale {k}: {err}");
        }
    }
    let z = d.join("zero.npy");
    std::fs::write(&z, umbra::mask::npy::f64_npy(&[5, 4, 4], &[2.0; 80])).unwrap();
    let (code, _, err) = umbra(&["blind", "estimate", s(&z), "--out", s(&d.join("x.npy"))]);
    assert_eq!(code, 2);
    assert!(err.contains("is zero"), "{err}");
    let (code, _, err) = umbra(&["blind", "estimate", s(&v), "--out", s(&v)]);
    assert!(code == 2 && err.contains("being read"), "{err}");
    let fresh = d.join("fresh.npy");
    let dotted = d.join(".").join("fresh.npy");
    let (code, _, err) = umbra(&[
        "blind",
        "estimate",
        s(&v),
        "--out",
        s(&fresh),
        "--occluder",
        s(&dotted),
        "--occluder-size",
        "7",
    ]);
    assert!(code == 2 && err.contains("two different paths"), "{err}");
    assert!(!fresh.exists());
    let (code, _, err) = umbra(&[
        "blind",
        "estimate",
        s(&v),
        "--out",
        s(&d.join("x.npy")),
        "--iterations",
        "1000000",
    ]);
    assert!(code == 2 && err.contains("at most"), "{err}");
}
