//! The command line: bad input gets a clear error and exit code 2, good input a
//! report. Runs the built `umbra` binary.

mod common;
use common::*;

fn tmp(name: &str, bytes: &[u8]) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("umbra-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

#[test]
fn mask_check_reports_a_flat_sequence() {
    let (code, out, _) = umbra(&["mask", "check", "--seq", "1110100"]);
    assert_eq!(code, 0);
    assert!(out.contains("(7, 4, 2) difference set"), "{out}");
    assert!(out.contains("attained"), "{out}");
}

#[test]
fn bad_masks_are_rejected_with_reasons() {
    for (args, needle) in [
        (vec!["mask", "check", "--seq", "1102"], "holds 0 and 1"),
        (vec!["mask", "check", "--seq", ""], "empty"),
        (vec!["mask", "check", "--seq", "1"], "one cell"),
        (vec!["mask", "check"], "--seq"),
    ] {
        let (code, _, err) = umbra(&args);
        assert_eq!(code, 2, "{args:?}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    let ragged = tmp("ragged.txt", b"101\n10\n");
    let (code, _, err) = umbra(&["mask", "check", ragged.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("ragged"), "{err}");
    let bad_npy = tmp("bad.npy", b"\x93NUMPY\x01\x00\xff\xff{'descr'");
    let (code, _, err) = umbra(&["mask", "check", bad_npy.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("npy"), "{err}");
}

#[test]
fn fake_mura_npy_is_reported_not_flat_with_sidelobes() {
    // A 2D "MURA" of side 7 whose first row wrongly has ones: must not decode perfectly.
    let mut cells = umbra::families::mura::mura_2d(7);
    cells[0] = 1;
    cells[3] = 1;
    let bytes = umbra::mask::npy::npy_bytes("|u1", false, "(7, 7)", &cells);
    let p = tmp("fake_mura.npy", &bytes);
    let (code, out, _) = umbra(&["mask", "check", p.to_str().unwrap()]);
    assert_eq!(code, 0);
    assert!(out.contains("decoding mura  NOT perfect"), "{out}");
    let good = umbra::mask::npy::npy_bytes("|u1", false, "(7, 7)", &umbra::families::mura::mura_2d(7));
    let p = tmp("mura.npy", &good);
    let (_, out, _) = umbra(&["mask", "check", p.to_str().unwrap()]);
    assert!(out.contains("decoding mura  perfect"), "{out}");
}

#[test]
fn families_and_construct_errors() {
    let (code, _, err) = umbra(&["construct", "paley", "13"]);
    assert_eq!(code, 2);
    assert!(err.contains("3 mod 4"), "{err}");
    let (code, _, err) = umbra(&["construct", "nonsense", "7"]);
    assert_eq!(code, 2);
    assert!(err.contains("sequence families:") && err.contains("mura-2d"), "{err}");
    let (code, out, _) = umbra(&["families", "--below", "100", "--family", "singer"]);
    assert_eq!(code, 0);
    assert!(out.contains("[3, 7, 15, 31, 63]"), "{out}");
}

#[test]
fn det_command_and_json() {
    let (code, out, _) = umbra(&["det", "--row", "1,1,0,1,0,0,0", "--method", "multimodular", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["det"]["value"], "24");
    let (code, _, err) = umbra(&["det", "--row", "1,x"]);
    assert_eq!(code, 2);
    assert!(err.contains("integer"), "{err}");
}

#[test]
fn verify_rejects_unknown_claims() {
    let (code, _, err) = umbra(&["verify", "--only", "no-such-claim"]);
    assert_eq!(code, 2);
    assert!(err.contains("no claim"), "{err}");
}

#[test]
fn design_reports_a_recommendation_and_refuses_impossible_conditions() {
    let dir = std::env::temp_dir().join(format!("umbra-design-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("best.npy");
    let svg = dir.join("bars.svg");
    let (code, stdout, _) = umbra(&[
        "design",
        "--n",
        "63",
        "--theta",
        "100",
        "--beta",
        "0.1",
        "--out",
        out.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    assert!(stdout.contains("<- recommended") && stdout.contains("effective pixels"));
    assert!(std::fs::read(&out).unwrap().starts_with(b"\x93NUMPY"));
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    let (code, _, err) = umbra(&["design", "--n", "1", "--theta", "1"]);
    assert_eq!(code, 2);
    assert!(err.contains("at least 2 pixels"), "{err}");
    let (code, _, err) = umbra(&["design", "--n", "31", "--theta", "1", "--w", "0", "--j", "0"]);
    assert_eq!(code, 2);
    assert!(err.contains("W + J"), "{err}");
    let (code, _, err) = umbra(&["design", "--n", "31", "--theta", "1", "--beta", "1"]);
    assert_eq!(code, 2);
    assert!(err.contains("beta"), "{err}");
    let (code, _, err) = umbra(&["design", "--n", "31", "--theta", "1", "--p", "0.01"]);
    assert_eq!(code, 0);
    assert!(err.contains("substituted"), "{err}");
    let (code, _, err) = umbra(&[
        "design",
        "--sensor-width",
        "10",
        "--pixel-pitch",
        "0.25",
        "--theta",
        "1",
    ]);
    assert_eq!(code, 0);
    assert!(err.contains("n = floor(10 / 0.25) = 40"), "{err}");
    let (code, _, err) = umbra(&["design", "--sensor-width", "10", "--pixel-pitch", "-1", "--theta", "1"]);
    assert_eq!(code, 2);
    assert!(err.contains("positive"), "{err}");
    let (code, stdout, _) = umbra(&["design", "--n", "31", "--theta", "1", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert!(v["candidates"].as_array().unwrap().len() >= 6);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn simulate_explains_writes_a_png_and_refuses_bad_scenes() {
    let dir = std::env::temp_dir().join(format!("umbra-sim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("run.png");
    let ex = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/off-halfway.toml");
    let (code, stdout, _) = umbra(&["simulate", ex, "--explain"]);
    assert_eq!(code, 0);
    assert!(
        stdout.contains("[x] off halfway") && stdout.contains("stretched rectangular Toeplitz"),
        "{stdout}"
    );
    // The plan is printed without simulating: an output of a run is refused beside it.
    let (code, _, err) = umbra(&["simulate", ex, "--explain", "--png", png.to_str().unwrap()]);
    assert!(code == 2 && err.contains("--png") && !png.exists(), "{err}");
    let (code, _, _) = umbra(&["simulate", ex, "--png", png.to_str().unwrap()]);
    assert_eq!(code, 0);
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    let (code, stdout, _) = umbra(&["simulate", ex, "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert!(v["report"]["mi_bits"].as_f64().unwrap() > 0.0);
    let cp = dir.join("cp.json");
    let (c1, o1, _) = umbra(&["simulate", ex, "--checkpoint", cp.to_str().unwrap()]);
    let (c2, o2, _) = umbra(&["simulate", ex, "--checkpoint", cp.to_str().unwrap()]);
    assert!(c1 == 0 && c2 == 0 && o1 == o2 && cp.exists(), "{o1}\n{o2}");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[occluder]\nkind = \"family\"\nfamily = \"singer\"\n[noise]\ntheta = 1.0\n[run]\nn = 63\n[geometry]\ndepth = 0.0\n").unwrap();
    let (code, _, err) = umbra(&["simulate", bad.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("geometry.depth"), "{err}");
    let (code, _, err) = umbra(&["simulate", dir.join("missing.toml").to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot read"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 20, from the user's side: `umbra mi` on masks with exact spectral zeros at huge theta
/// (was 1319.16 and 810.5 bits; the exact per-frequency values are 931.58 and 137.8).
#[test]
fn mi_of_masks_with_exact_spectral_zeros_is_exact_at_huge_snr() {
    for (args, want) in [
        (
            vec!["mi", "--seq", "111010011101001110100", "--theta", "1e40", "--json"],
            931.58,
        ),
        (
            vec!["mi", "--aperture", "open", "--n", "31", "--theta", "1e40", "--json"],
            137.8,
        ),
    ] {
        let (code, out, err) = common::umbra(&args);
        assert_eq!(code, 0, "{args:?}: {err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        let bits = v["mi_bits"].as_f64().unwrap_or_else(|| panic!("{out}"));
        assert!((bits - want).abs() < 0.05, "{args:?}: {bits} against {want}");
    }
}

/// Issue 20, the 2D half: a 2D integer mask's exact spectral zeros are decided exactly too.
/// The 6 x 10 open aperture has one nonzero frequency, `|A(0, 0)|^2 = 3600`, exactly as the
/// 1D open aperture of 60 cells, so at theta = 1e40 (where FFT round-off in the 59 zero
/// frequencies would count as signal) both give the same MI and MSE; a 2D tiling of a 2 x 3
/// pattern likewise has only the 6 frequencies of its tile.
#[test]
fn two_dimensional_masks_with_exact_spectral_zeros_are_exact_at_huge_snr() {
    let dir = std::env::temp_dir().join(format!("umbra-zeros2d-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let open = dir.join("open.npy");
    std::fs::write(&open, umbra::mask::npy::npy_bytes("|u1", false, "(6, 10)", &[1u8; 60])).unwrap();
    let run = |args: &[&str]| -> serde_json::Value {
        let (code, out, err) = common::umbra(args);
        assert_eq!(code, 0, "{args:?}: {err}");
        serde_json::from_str(&out).unwrap()
    };
    let two = run(&["mi", open.to_str().unwrap(), "--theta", "1e40", "--json"]);
    let one = run(&["mi", "--aperture", "open", "--n", "60", "--theta", "1e40", "--json"]);
    for key in ["mi_bits", "mse_total"] {
        let (a, b) = (two[key].as_f64().unwrap(), one[key].as_f64().unwrap());
        assert!((a - b).abs() <= 1e-12 * b.abs(), "{key}: 2D {a} against 1D {b}");
    }
    // Tile 1 0 1 / 1 1 0 to 4 x 6: A(2k, 2l) = 4 P(k, l), 0 elsewhere. The tile's |P|^2, by
    // hand: 16 at (0, 0); |1 + w + w^2 ... | gives 1 at (0, 1) and (0, 2); P(1, 0) = 2 - 2 = 0
    // exactly (one more exact zero); 3 at (1, 1) and (1, 2).
    let tile = [1u8, 0, 1, 1, 1, 0];
    let cells: Vec<u8> = (0..24).map(|c| tile[(c / 6 % 2) * 3 + (c % 6) % 3]).collect();
    let tiled = dir.join("tiled.npy");
    std::fs::write(&tiled, umbra::mask::npy::npy_bytes("|u1", false, "(4, 6)", &cells)).unwrap();
    let v = run(&["mi", tiled.to_str().unwrap(), "--theta", "1e40", "--json"]);
    // Per-pixel IID, W = 1, J = 0: s = theta |A|^2 / N with N = 24 and |A|^2 = 16 |P|^2.
    let want: f64 = [16.0f64, 1.0, 1.0, 0.0, 3.0, 3.0]
        .iter()
        .map(|p2| (1.0 + 1e40 * 16.0 * p2 / 24.0).log2())
        .sum();
    let bits = v["mi_bits"].as_f64().unwrap();
    assert!((bits - want).abs() < 1e-9 * want, "tiled: {bits} against {want}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 20: an output path's missing directories are created only when the write succeeds;
/// a refused run leaves none behind (a `--checkpoint /nonexistent/dir/cp.json` once created a
/// directory at the filesystem root).
#[test]
fn a_refused_run_creates_no_output_directory() {
    let base = std::env::temp_dir().join(format!("umbra-nodir-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    std::fs::create_dir_all(&base).unwrap();
    let out = base.join("a").join("b").join("p.npy");
    // n = 8 is not a Paley length: refused after the output path was checked.
    let (code, _, err) = umbra(&["construct", "paley", "8", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        !base.join("a").exists(),
        "a refused run created {}",
        base.join("a").display()
    );
    let (code, _, err) = umbra(&["construct", "paley", "7", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.is_file());
}

/// Issue 20: `--help` and `--version` into a full device fail with exit code 2; `--shard`
/// beyond what `maxdet merge` accepts is refused by `search` too.
#[test]
fn help_to_a_full_device_fails_and_shard_limits_agree() {
    if std::path::Path::new("/dev/full").exists() {
        for args in [["--help"], ["--version"]] {
            let f = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
            let st = std::process::Command::new(env!("CARGO_BIN_EXE_umbra"))
                .args(args)
                .stdout(f)
                .status()
                .unwrap();
            assert_eq!(st.code(), Some(2), "{args:?}");
        }
    }
    let (code, _, err) = umbra(&["maxdet", "search", "--n", "12", "--shard", "1/1048577"]);
    assert_eq!(code, 2);
    assert!(err.contains("1048576"), "{err}");
}

/// Issue 20: `simulate` printed `MI inf bits` when sigma^2 underflowed (w = 1e-310) while
/// `mi` gives a finite value for the same mask and conditions; and a tiled mask with exact
/// spectral zeros at huge theta reported an expected MSE 10^8 below its empirical one.
#[test]
fn simulate_mi_stays_finite_and_exact_zeros_carry_no_gain() {
    let dir = std::env::temp_dir().join(format!("umbra-sim-tiny-w-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = |w: &str, theta: &str, seq: &str| {
        format!(
            "[geometry]\ndistance = 1000.0\ndepth = 0.5\n\n[occluder]\nkind = \"seq\"\nseq = \"{seq}\"\nrepeat = true\n\n[scene]\nprior = \"iid\"\n\n[noise]\nw = {w}\ntheta = {theta}\n\n[run]\nn = {}\nseed = 1\nsamples = 4\n",
            seq.len()
        )
    };
    let f = dir.join("tiny.toml");
    std::fs::write(&f, scene("1e-310", "1.0", "1110100")).unwrap();
    let (code, out, err) = umbra(&["simulate", f.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let mi = v["report"]["mi_bits"].as_f64().unwrap_or_else(|| panic!("{out}"));
    assert!(mi.is_finite() && mi > 0.0, "{out}");
    let f = dir.join("tiled.toml");
    std::fs::write(&f, scene("1.0", "1e40", "111010011101001110100")).unwrap();
    let (code, out, err) = umbra(&["simulate", f.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let r = &v["report"];
    let (exp, emp) = (
        r["expected_mse_per_pixel"].as_f64().unwrap(),
        r["mse_per_pixel"][0].as_f64().unwrap(),
    );
    assert!((emp / exp).ln().abs() < 2.0, "expected {exp}, empirical {emp}: {out}");
}

/// Issue 20: finite limits that were refused: the total form of the on-off limit at W = 0
/// (the supremum theta / (J ln 2) as p -> 0) and the total flat limit under a correlated prior
/// (log2(1 + gamma/4) + (gamma/4) m / ln 2, m = (1 - beta)/ln(1/beta)); and p*'s sqrt(W/J)
/// approximation at W = 1e-300, J = 1e300 (was printed as 0).
#[test]
fn finite_limits_are_computed_not_refused() {
    let get = |args: &[&str]| -> serde_json::Value {
        let (code, out, err) = umbra(args);
        assert_eq!(code, 0, "{args:?}: {err}");
        serde_json::from_str(&out).unwrap()
    };
    let v = get(&[
        "limit",
        "onoff",
        "--normalisation",
        "total",
        "--w",
        "0",
        "--j",
        "1",
        "--theta",
        "10",
        "--json",
    ]);
    let want = 10.0 / std::f64::consts::LN_2;
    assert!((v["mi_bits"].as_f64().unwrap() - want).abs() < 1e-12 * want, "{v}");
    assert!(v["gamma_p"].is_null(), "{v}");
    let v = get(&[
        "limit",
        "flat",
        "--normalisation",
        "total",
        "--beta",
        "0.5",
        "--theta",
        "10",
        "--json",
    ]);
    let m = 0.5 / 2f64.ln();
    let want = (1.0f64 + 2.5).log2() + 2.5 * m / std::f64::consts::LN_2;
    assert!((v["mi_bits"].as_f64().unwrap() - want).abs() < 1e-12 * want, "{v}");
    let v = get(&["pstar", "--w", "1e-300", "--j", "1e300", "--json"]);
    let a = &v["approximations"][1];
    assert_eq!(a["applies"], serde_json::json!(true), "{v}");
    let got = a["value"].as_f64().unwrap();
    assert!((got / 1e-300 - 1.0).abs() < 1e-12, "{v}");
}

/// Issue 20: at theta near 1e-300 intermediate values went subnormal (0.57% error in the on-off
/// correlated limit, 3.1e-7 in mse_total): the range is refused with a message naming theta and
/// what to do.
#[test]
fn subnormal_theta_is_refused_with_the_remedy() {
    for args in [
        vec!["limit", "onoff", "--theta", "1e-300", "--beta", "0.5"],
        vec!["mi", "--seq", "1110100", "--theta", "1e-300"],
    ] {
        let (code, _, err) = umbra(&args);
        assert_eq!(code, 2, "{args:?}");
        assert!(err.contains("theta") && err.contains("1e-200"), "{args:?}: {err}");
    }
}
