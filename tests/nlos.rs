//! The corner camera from the user's side (thesis 4.1, 4.2.1): `umbra corner simulate`,
//! `reconstruct` and `error`, with the bad videos users have.

mod common;
use common::umbra;
use std::path::{Path, PathBuf};

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("umbra-nlos-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn npy_f64(path: &Path) -> (Vec<usize>, Vec<f64>) {
    let bytes = std::fs::read(path).unwrap();
    umbra::mask::npy::parse_npy_nd(&bytes, 1 << 27, |_| Ok(())).unwrap()
}

const SCENE: &str = r#"
seed = 3
[floor]
rows = 64
cols = 64
corner = [3.0, 60.0]
radius = 58.0
axis_degrees = 0.0
[scene]
bins = 30
frames = 12
subject = [1.5, 1.0, 0.2]
[effects]
ambient = 10.0
ambient_gradient = 0.5
noise = 0.01
"#;

/// A subject moving across the hidden scene shows as a trajectory: in every frame the
/// reconstruction's brightest bin is within one bin of the subject's (the truth minus its mean
/// over time, which is what the mean-frame subtraction leaves), and the run is deterministic.
#[test]
fn a_moving_subject_is_reconstructed_as_its_trajectory() {
    let d = dir("track");
    let scene = d.join("s.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let (video, truth, rec) = (d.join("v.npy"), d.join("t.npy"), d.join("r.npy"));
    let s = |p: &Path| p.to_str().unwrap().to_string();
    let (code, _, err) = umbra(&[
        "corner",
        "simulate",
        &s(&scene),
        "--out",
        &s(&video),
        "--truth",
        &s(&truth),
    ]);
    assert_eq!(code, 0, "{err}");
    let first = std::fs::read(&video).unwrap();
    let (code, _, err) = umbra(&["corner", "simulate", &s(&scene), "--out", &s(&video)]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        first,
        std::fs::read(&video).unwrap(),
        "the same seed gives the same video"
    );
    let (code, _, err) = umbra(&[
        "corner",
        "reconstruct",
        &s(&video),
        "--corner",
        "3,60",
        "--radius",
        "58",
        "--bins",
        "30",
        "--noise-variance",
        "1e-4",
        "--prior-variance",
        "1",
        "--out",
        &s(&rec),
        "--png",
        &s(&d.join("st.png")),
    ]);
    assert_eq!(code, 0, "{err}");
    let (shape, x) = npy_f64(&rec);
    assert_eq!(shape, vec![12, 30]);
    let (tshape, t) = npy_f64(&truth);
    assert_eq!(tshape, vec![12, 30]);
    for f in 0..12 {
        let mean = |j: usize| (0..12).map(|g| t[g * 30 + j]).sum::<f64>() / 12.0;
        let argmax = |v: &dyn Fn(usize) -> f64| (0..30).max_by(|&a, &b| v(a).total_cmp(&v(b))).unwrap();
        let want = argmax(&|j| t[f * 30 + j] - mean(j));
        let got = argmax(&|j| x[f * 30 + j]);
        assert!(
            (want as i64 - got as i64).abs() <= 1,
            "frame {f}: brightest bin {got}, subject at {want}"
        );
    }
    assert!(std::fs::read(d.join("st.png")).unwrap().starts_with(b"\x89PNG"));
    let _ = std::fs::remove_dir_all(&d);
}

/// Bad videos and geometry are refused with exit code 2, naming the frame or the argument.
#[test]
fn bad_videos_and_corners_are_refused_by_name() {
    let d = dir("bad");
    let s = |p: &Path| p.to_str().unwrap().to_string();
    let out = d.join("r.npy");
    let good = d.join("good.npy");
    let values: Vec<f64> = (0..2 * 16 * 16).map(|v| (v % 7) as f64).collect();
    std::fs::write(&good, umbra::mask::npy::f64_npy(&[2, 16, 16], &values)).unwrap();
    let run = |video: &Path, corner: &str| {
        umbra(&[
            "corner",
            "reconstruct",
            &s(video),
            "--corner",
            corner,
            "--radius",
            "12",
            "--bins",
            "8",
            "--out",
            &s(&out),
        ])
    };
    // A corner outside the frame.
    let (code, _, err) = run(&good, "40,3");
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("corner column") && err.contains("0..15"), "{err}");
    // A corner that is not two numbers.
    let (code, _, err) = run(&good, "3");
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("COLUMN,ROW"), "{err}");
    // A 2D array is not a video.
    let flat = d.join("flat.npy");
    std::fs::write(&flat, umbra::mask::npy::f64_npy(&[16, 16], &values[..256])).unwrap();
    let (code, _, err) = run(&flat, "2,13");
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("(T, H, W)"), "{err}");
    // A NaN names its frame and pixel.
    let mut bad = values.clone();
    bad[256 + 16 * 3 + 5] = f64::NAN;
    let nan = d.join("nan.npy");
    std::fs::write(&nan, umbra::mask::npy::f64_npy(&[2, 16, 16], &bad)).unwrap();
    let (code, _, err) = run(&nan, "2,13");
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("frame 1, pixel (row 3, column 5)"), "{err}");
    // PNG frames of different sizes name the frame.
    let frames = d.join("frames");
    std::fs::create_dir_all(&frames).unwrap();
    for (i, (w, h)) in [(16u32, 16u32), (16, 12)].iter().enumerate() {
        let img = image::GrayImage::from_fn(*w, *h, |x, y| image::Luma([((x + y) % 255) as u8]));
        img.save(frames.join(format!("f{i:03}.png"))).unwrap();
    }
    let (code, _, err) = run(&frames, "2,11");
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("frame 1") && err.contains("same size"), "{err}");
    // The good video reconstructs; nothing is written on a refusal.
    assert!(!out.exists());
    let (code, _, err) = run(&good, "2,13");
    assert_eq!(code, 0, "{err}");
    let _ = std::fs::remove_dir_all(&d);
}

/// `umbra corner error` against values recomputed independently (numpy, exact intervals along
/// the floor segment; dark side: I_max = 0.973154, phi_hat - theta = +0.0400; lit side: I_max = 1).
#[test]
fn corner_error_matches_an_independent_recomputation() {
    for (dx, dy, i_max, err) in [("-0.01", "0.02", 0.973154, 0.0400), ("0.02", "0", 1.0, -0.0306)] {
        let (code, out, e) = umbra(&["corner", "error", "--theta", "0.7", "--dx", dx, "--dy", dy, "--json"]);
        assert_eq!(code, 0, "{e}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert!((v["i_max"].as_f64().unwrap() - i_max).abs() < 1e-6, "{out}");
        assert!((v["error"].as_f64().unwrap() - err).abs() < 1e-4, "{out}");
    }
    let (code, _, e) = umbra(&["corner", "error", "--theta", "2", "--dx", "0", "--dy", "0"]);
    assert_eq!(code, 2);
    assert!(e.contains("theta") && e.contains("pi/2"), "{e}");
}

/// The example scene of docs/nlos.md simulates.
#[test]
fn the_documented_example_scene_simulates() {
    let d = dir("example");
    let out = d.join("floor.npy");
    let (code, stdout, err) = umbra(&[
        "corner",
        "simulate",
        "examples/corner/floor.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("60 frames of 96 x 96"), "{stdout}");
    let (shape, _) = npy_f64(&out);
    assert_eq!(shape, vec![60, 96, 96]);
    let _ = std::fs::remove_dir_all(&d);
}

/// Found by a hostile pass: overflowing values, a bins count that would take minutes, two
/// outputs on one path and offsets far outside the floor are refused with exit code 2.
#[test]
fn hostile_inputs_are_refused_not_computed() {
    let d = dir("hostile");
    let s = |p: &Path| p.to_str().unwrap().to_string();
    let huge = d.join("huge.npy");
    let values: Vec<f64> = (0..2 * 16 * 16).map(|v| 2.5e307 * (v % 7) as f64).collect();
    std::fs::write(&huge, umbra::mask::npy::f64_npy(&[2, 16, 16], &values)).unwrap();
    let out = d.join("r.npy");
    let (code, _, err) = umbra(&[
        "corner",
        "reconstruct",
        &s(&huge),
        "--corner",
        "2,13",
        "--radius",
        "12",
        "--bins",
        "8",
        "--out",
        &s(&out),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("overflows") && !out.exists(), "{err}");
    let (code, _, err) = umbra(&[
        "corner",
        "reconstruct",
        &s(&huge),
        "--corner",
        "2,13",
        "--radius",
        "12",
        "--bins",
        "4096",
        "--out",
        &s(&out),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("bins = 4096"), "{err}");
    let (code, _, err) = umbra(&[
        "corner",
        "reconstruct",
        &s(&huge),
        "--corner",
        "2,13",
        "--radius",
        "12",
        "--out",
        &s(&out),
        "--png",
        &s(&out),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("two different paths"), "{err}");
    let scene = d.join("s.toml");
    std::fs::write(&scene, SCENE.replace("noise = 0.01", "noise = 1e308")).unwrap();
    let (code, _, err) = umbra(&["corner", "simulate", &s(&scene), "--out", &s(&out)]);
    assert_eq!(code, 2);
    assert!(err.contains("overflows") && !out.exists(), "{err}");
    let (code, _, err) = umbra(&[
        "corner", "error", "--theta", "0.5", "--dx", "0.1", "--dy", "0.1", "--r", "1e-320",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("1e6 floor radii"), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}

/// An output on the input it reads would destroy it after the read; every spelling of one path
/// is refused before anything is read or written, with exit code 2, and the input is unchanged.
#[test]
fn corner_outputs_on_their_inputs_are_refused() {
    let d = dir("same-path");
    let scene = d.join("s.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let video = d.join("v.npy");
    let s = |p: &Path| p.to_str().unwrap().to_string();
    let (code, _, err) = umbra(&["corner", "simulate", &s(&scene), "--out", &s(&video)]);
    assert_eq!(code, 0, "{err}");
    let before = std::fs::read(&video).unwrap();
    let dotted = format!("{}/./v.npy", d.display());
    let args = ["--corner", "3,60", "--radius", "58", "--bins", "30"];
    for out in [s(&video), dotted.clone()] {
        let mut a = vec!["corner", "reconstruct", video.to_str().unwrap()];
        a.extend(args);
        a.extend(["--out", &out]);
        let (code, _, err) = umbra(&a);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("is the video being read"), "{err}");
    }
    assert_eq!(before, std::fs::read(&video).unwrap(), "the input must be untouched");
    let (code, _, err) = umbra(&["corner", "simulate", &s(&scene), "--out", &s(&scene)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("is the scene file being read"), "{err}");
    assert_eq!(std::fs::read_to_string(&scene).unwrap(), SCENE);
}
