//! Masks as other tools make and save them, checked as their users would check them.
//!
//! Every fixture is rebuilt here from a description of what a widely used Python package
//! generates (none is imported): the arrays are written in the forms `numpy.save` and
//! `numpy.savetxt` produce and checked through the `umbra mask check` command line, or through
//! the library where the structure is the point. Brute-force computations in this file are the
//! independent check of umbra's exact numbers.

use std::process::Command;
use umbra::mask::npy::npy_bytes;
use umbra::mask::report::{check_mask, CheckOptions};
use umbra::mask::Mask;

mod common;
use common::*;

fn tmp(name: &str, bytes: &[u8]) -> String {
    let dir = std::env::temp_dir().join(format!("umbra-peers-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p.to_string_lossy().into_owned()
}

fn check_json(args: &[&str]) -> serde_json::Value {
    let mut a = vec!["mask", "check", "--json"];
    a.extend_from_slice(args);
    let (code, out, err) = umbra(&a);
    assert_eq!(code, 0, "umbra {a:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}"))
}

/// `numpy.savetxt(path, a)` of a 2D array: rows of `%.18e` values separated by spaces.
fn savetxt(rows: &[Vec<f64>]) -> Vec<u8> {
    let mut s = String::new();
    for r in rows {
        let vals: Vec<String> = r.iter().map(|v| format!("{v:.18e}")).collect();
        s.push_str(&vals.join(" "));
        s.push('\n');
    }
    s.into_bytes()
}

/// `numpy.save` of a float64 array in C order.
fn save_f64(shape: &str, values: &[f64]) -> Vec<u8> {
    let data: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    npy_bytes("<f8", false, shape, &data)
}

fn squares(p: usize, with_zero: bool) -> Vec<bool> {
    let mut s = vec![false; p];
    for x in if with_zero { 0 } else { 1 }..p {
        s[x * x % p] = true;
    }
    s
}

/// Legendre symbol by the squares table.
fn chi(x: usize, p: usize) -> i32 {
    let x = x % p;
    if x == 0 {
        0
    } else if squares(p, false)[x] {
        1
    } else {
        -1
    }
}

/// Row 0 closed, column 0 open below it, otherwise open iff the Legendre symbols of `i` mod `r`
/// and `j` mod `s` agree: the URA of Fenimore and Cannon (1978) for twin primes `s, r = s + 2`,
/// and for `r = s = p` the 2D MURA (Gottesman and Fenimore 1989).
fn residue_array(r: usize, s: usize) -> Vec<Vec<u8>> {
    (0..r)
        .map(|i| {
            (0..s)
                .map(|j| match (i, j) {
                    (0, _) => 0,
                    (_, 0) => 1,
                    _ => u8::from(chi(i, r) * chi(j, s) == 1),
                })
                .collect()
        })
        .collect()
}

fn mura(p: usize) -> Vec<Vec<u8>> {
    residue_array(p, p)
}

/// Brute-force periodic correlation `C(u, v) = sum A(i, j) G(i + u, j + v)`.
fn brute_correlation(a: &[Vec<u8>], g: &[Vec<i64>]) -> Vec<Vec<i64>> {
    let (r, c) = (a.len(), a[0].len());
    (0..r)
        .map(|u| {
            (0..c)
                .map(|v| {
                    let mut s = 0;
                    for i in 0..r {
                        for j in 0..c {
                            s += a[i][j] as i64 * g[(i + u) % r][(j + v) % c];
                        }
                    }
                    s
                })
                .collect()
        })
        .collect()
}

fn as_f64(a: &[Vec<u8>]) -> Vec<Vec<f64>> {
    a.iter().map(|r| r.iter().map(|&x| x as f64).collect()).collect()
}

fn flat(a: &[Vec<u8>]) -> Mask {
    Mask::new(a.len(), a[0].len(), a.concat()).unwrap()
}

// ---------------------------------------------------------------- regression fixtures

/// One package builds its MURA with the residue test applied to `i - 1` and `j - 1` (and 0
/// counted as a square): `A[1:, 0] = 1`, `A[i][j] = 1` iff `[i - 1 is a square] == [j - 1 is a
/// square]`. The review measured MURA-decoding sidelobes from -24 to +12 at p = 13 (issue 13).
/// The lensless-style MURA: residues including 0 and the test shifted by one (`i - 1, j - 1`).
fn off_by_one_mura(p: usize) -> Vec<Vec<u8>> {
    let sq = squares(p, true);
    (0..p)
        .map(|i| {
            (0..p)
                .map(|j| match (i, j) {
                    (0, _) => 0,
                    (_, 0) => 1,
                    _ => u8::from(sq[i - 1] == sq[j - 1]),
                })
                .collect()
        })
        .collect()
}

#[test]
fn off_by_one_mura_is_not_a_mura() {
    let p = 13;
    let a = off_by_one_mura(p);
    // The MURA decoder G = 2A - 1 with G(0, 0) = +1, by brute force.
    let mut g: Vec<Vec<i64>> = a
        .iter()
        .map(|r| r.iter().map(|&x| 2 * x as i64 - 1).collect())
        .collect();
    g[0][0] = 1;
    let c = brute_correlation(&a, &g);
    let side: Vec<i64> = c.concat()[1..].to_vec();
    let (lo, hi) = (*side.iter().min().unwrap(), *side.iter().max().unwrap());
    assert_eq!((lo, hi), (-24, 12), "the published range");

    let path = tmp("offby1.txt", &savetxt(&as_f64(&a)));
    let j = check_json(&[&path]);
    let mura_dec = &j["decoding"][1];
    assert_eq!(mura_dec["decoder"], "mura");
    assert_eq!(mura_dec["perfect"], false);
    assert_eq!(mura_dec["peak"], c[0][0]);
    let keys: Vec<i64> = mura_dec["sidelobes"]
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.parse().unwrap())
        .collect();
    assert_eq!((*keys.iter().min().unwrap(), *keys.iter().max().unwrap()), (lo, hi));
    // Every sidelobe count agrees with the brute force.
    for (k, n) in mura_dec["sidelobes"].as_object().unwrap() {
        let v: i64 = k.parse().unwrap();
        assert_eq!(
            n.as_u64().unwrap(),
            side.iter().filter(|&&x| x == v).count() as u64,
            "value {v}"
        );
    }
    // No shift rescues it, and the distance from the true MURA is reported.
    assert!(j["mura_flipped_cell"].is_null());
    let near = &j["nearest_mura"];
    let truth = mura(p);
    let differ = (0..p * p).filter(|&k| a[k / p][k % p] != truth[k / p][k % p]).count() as u64;
    let differ_t = (0..p * p).filter(|&k| a[k / p][k % p] != truth[k % p][k / p]).count() as u64;
    assert_eq!(near["differing_cells"].as_u64().unwrap(), differ.min(differ_t));
}

/// The "balanced" decoder one package generates for its MURA is `+1` on open cells and `-1` on
/// closed ones, including the MURA's cell (0, 0), where the MURA decoder has `+1`.
#[test]
fn balanced_decoder_with_the_wrong_centre_sign_is_caught_and_repaired() {
    let p = 11;
    let a = mura(p);
    let g: Vec<Vec<f64>> = a
        .iter()
        .map(|r| r.iter().map(|&x| if x == 1 { 1.0 } else { -1.0 }).collect())
        .collect();
    let mpath = tmp("mura11.txt", &savetxt(&as_f64(&a)));
    let gpath = tmp("balanced11.txt", &savetxt(&g));
    let j = check_json(&[&mpath, "--decoder", &gpath]);
    let d = &j["decoder"];
    assert_eq!(d["perfect"], false);
    assert_eq!(d["repairs"], serde_json::json!([[[0, 0], -1, 1]]));
    // With the centre fixed the same file is perfect.
    let mut fixed = g.clone();
    fixed[0][0] = 1.0;
    let fpath = tmp("fixed11.npy", &save_f64("(11, 11)", &fixed.concat()));
    let j = check_json(&[&mpath, "--decoder", &fpath]);
    assert_eq!(j["decoder"]["perfect"], true);
    let gi: Vec<Vec<i64>> = fixed.iter().map(|r| r.iter().map(|&x| x as i64).collect()).collect();
    let c = brute_correlation(&a, &gi);
    assert_eq!(j["decoder"]["peak"], c[0][0]);
    assert_eq!(j["decoder"]["sidelobes"].as_object().unwrap().len(), 1);
    // The text report says which cell to change.
    let (_, out, _) = umbra(&["mask", "check", &mpath, "--decoder", &gpath]);
    assert!(out.contains("perfect if cell (0, 0) is changed from -1 to 1"), "{out}");
}

/// `np.roll` of a MURA is still a MURA: the flipped decoder cell moves with it.
#[test]
fn rolled_mura_is_recognised() {
    let p = 17;
    let base = mura(p);
    for (dr, dc) in [(3usize, 5usize), (16, 0), (0, 9)] {
        let rolled: Vec<Vec<u8>> = (0..p)
            .map(|i| (0..p).map(|j| base[(i + p - dr) % p][(j + p - dc) % p]).collect())
            .collect();
        let r = check_mask(&flat(&rolled), CheckOptions::default());
        assert!(!r.decoding[1].perfect, "the (0,0) MURA decoder fails on a roll");
        assert_eq!(r.mura_flipped_cell, Some((dr as u64, dc as u64)));
        // Independently: the decoder with that cell flipped is perfect by brute force.
        let mut g: Vec<Vec<i64>> = rolled
            .iter()
            .map(|r| r.iter().map(|&x| 2 * x as i64 - 1).collect())
            .collect();
        g[dr][dc] = 1;
        let c = brute_correlation(&rolled, &g).concat();
        assert!(c[1..].iter().all(|&x| x == c[1]) && c[0] > c[1]);
    }
}

/// The URA of Fenimore and Cannon as one package builds it (`r = p + 2` rows, `s = p` columns:
/// row 0 closed, column 0 open, otherwise open iff `C_r(i) C_s(j) = 1`), tiled 2 x 2 with
/// `np.tile`, and also the tiled array rolled to centre it.
#[test]
fn tiled_ura_is_reported_as_its_base() {
    let (s, r) = (5usize, 7usize);
    let base = residue_array(r, s);
    let tiled: Vec<Vec<u8>> = (0..2 * r)
        .map(|i| (0..2 * s).map(|j| base[i % r][j % s]).collect())
        .collect();
    let centred: Vec<Vec<u8>> = (0..2 * r)
        .map(|i| {
            (0..2 * s)
                .map(|j| tiled[(i + 2 * r - (r + 1) / 2) % (2 * r)][(j + 2 * s - (s + 1) / 2) % (2 * s)])
                .collect()
        })
        .collect();
    // Brute force: the base's periodic autocorrelation is two-level (a 2D difference set).
    let bi: Vec<Vec<i64>> = base.iter().map(|r| r.iter().map(|&x| x as i64).collect()).collect();
    let auto = brute_correlation(&base, &bi).concat();
    assert!(auto[1..].iter().all(|&x| x == auto[1]));
    for arr in [&tiled, &centred] {
        let path = tmp(
            "tiled.npy",
            &save_f64(&format!("({}, {})", 2 * r, 2 * s), &as_f64(arr).concat()),
        );
        let j = check_json(&[&path]);
        assert_eq!(j["tiling"]["base"], serde_json::json!([r, s]));
        assert_eq!(j["tiling"]["repeats"], serde_json::json!(["2", "2"]));
        assert_eq!(j["tiling"]["exact"], true);
        let b = &j["base"];
        assert_eq!(b["spectrum_2d"]["fully_flat"], true);
        assert_eq!(b["decoding"][0]["perfect"], true, "URA decoding of the base");
        assert_eq!(b["power"]["min_power_ac"].as_f64().unwrap(), (auto[0] - auto[1]) as f64);
    }
}

/// A mosaic of `2p - 1` cells per side (a base extended cyclically) is found too.
#[test]
fn mosaic_of_a_mura_is_reported_as_its_base() {
    let p = 7;
    let base = mura(p);
    let mosaic: Vec<Vec<u8>> = (0..2 * p - 1)
        .map(|i| (0..2 * p - 1).map(|j| base[i % p][j % p]).collect())
        .collect();
    let r = check_mask(&flat(&mosaic), CheckOptions::default());
    let t = r.tiling.expect("a mosaic");
    assert_eq!((t.base, t.exact), ((p, p), false));
    assert!(r.base.expect("base report").decoding[1].perfect);
}

// ---------------------------------------------------------------- input forms

/// `numpy.savetxt` of a 1D array writes one `%.18e` value per line: a 1D mask.
#[test]
fn savetxt_of_a_sequence_is_a_1d_mask() {
    let seq = [1.0, 1.0, 1.0, 0.0, 1.0, 0.0, 0.0];
    let rows: Vec<Vec<f64>> = seq.iter().map(|&v| vec![v]).collect();
    let path = tmp("seq.txt", &savetxt(&rows));
    let j = check_json(&[&path]);
    assert_eq!(j["shape"], serde_json::json!([1, 7]));
    assert_eq!(j["flatness"]["difference_set"], serde_json::json!([7, 4, 2]));
    assert_eq!(j["det"]["value"], "32");
    assert_eq!(j["hadamard"]["comparison"], "attained");
    assert!(j["reading"][0].as_str().unwrap().contains("7 x 1"), "{}", j["reading"]);
    // The same sequence as integers, one per line, and as a float64 .npy of shape (7, 1) and (1, 7).
    let ints = tmp("seq-int.txt", b"1\n1\n1\n0\n1\n0\n0\n");
    assert_eq!(
        check_json(&[&ints])["flatness"]["difference_set"],
        serde_json::json!([7, 4, 2])
    );
    for shape in ["(7, 1)", "(1, 7)", "(7,)"] {
        let p = tmp("seq.npy", &save_f64(shape, &seq));
        let j = check_json(&[&p]);
        assert_eq!(j["shape"], serde_json::json!([1, 7]), "{shape}");
        assert_eq!(j["det"]["value"], "32", "{shape}");
    }
}

/// `+-1` masks are read as `-1 -> 0`, `+1 -> 1`, and the report says so.
#[test]
fn plus_minus_one_masks_are_mapped_and_the_mapping_is_stated() {
    let pm = [1.0, 1.0, 1.0, -1.0, 1.0, -1.0, -1.0];
    let p = tmp("pm.npy", &save_f64("(7,)", &pm));
    let j = check_json(&[&p]);
    assert_eq!(j["weight"], 4);
    assert!(j["reading"]
        .as_array()
        .unwrap()
        .iter()
        .any(|n| n.as_str().unwrap().contains("-1 -> 0")));
    let (_, out, _) = umbra(&["mask", "check", &p]);
    assert!(out.contains("read as        values -1/+1"), "{out}");
}

/// Float arrays of 0.0/1.0 (what `np.zeros` + assignments give) are binary; other values and
/// NaN are refused with their position.
#[test]
fn float_masks_are_binary_and_bad_cells_are_located() {
    let a = mura(5);
    let p = tmp("mura5.npy", &save_f64("(5, 5)", &as_f64(&a).concat()));
    assert_eq!(check_json(&[&p])["decoding"][1]["perfect"], true);
    let mut bad = as_f64(&a).concat();
    bad[7] = f64::NAN;
    let p = tmp("nan.npy", &save_f64("(5, 5)", &bad));
    let (code, _, err) = umbra(&["mask", "check", &p]);
    assert_eq!(code, 2);
    assert!(
        err.contains("row 1, column 2") && err.contains("NaN") && err.contains("--hexagonal"),
        "{err}"
    );
    bad[7] = 0.5;
    let p = tmp("half.npy", &save_f64("(5, 5)", &bad));
    let (code, _, err) = umbra(&["mask", "check", &p]);
    assert_eq!(code, 2);
    assert!(err.contains("row 1, column 2") && err.contains("0.5"), "{err}");
    let t = tmp("nan.txt", b"1 0 1\n0 nan 1\n1 1 0\n");
    let (code, _, err) = umbra(&["mask", "check", &t]);
    assert_eq!(code, 2);
    assert!(err.contains("row 1, column 1"), "{err}");
}

// ---------------------------------------------------------------- structure

/// A HURA as one package stores it: a `(2R+1) x (2R+1)` array in axial coordinates, NaN outside
/// the hexagon (`R <= i + j <= 3R`), labels `l = (i - R) + r (j - R) mod v` with `r` the smallest
/// root of `r^2 = r - 1 (mod v)`, closed where `l` is a nonzero square.
#[test]
fn nan_padded_hura_is_checked_on_its_lattice() {
    let (v, rad) = (43usize, 5usize);
    let r = (0..v).find(|&r| r * r % v == (r + v - 1) % v).unwrap();
    let sq = squares(v, false);
    let d = 2 * rad + 1;
    let mut cells = vec![f64::NAN; d * d];
    for i in 0..d {
        for j in 0..d {
            if i + j >= rad && i + j < d + rad {
                let l = ((i as i64 - rad as i64) + r as i64 * (j as i64 - rad as i64)).rem_euclid(v as i64) as usize;
                cells[i * d + j] = if sq[l] { 0.0 } else { 1.0 };
            }
        }
    }
    let path = tmp("hura.npy", &save_f64(&format!("({d}, {d})"), &cells));
    let (code, _, err) = umbra(&["mask", "check", &path]);
    assert_eq!(code, 2, "NaN needs --hexagonal");
    assert!(err.contains("--hexagonal"));
    let j = check_json(&[&path, "--hexagonal"]);
    let h = &j["hexagonal"];
    assert_eq!(h["v"], v);
    assert_eq!(h["hexagonal_labelling"], true);
    // Open cells are 0 and the non-squares: a (43, 22, 11) difference set.
    assert_eq!(h["flatness"]["difference_set"], serde_json::json!([43, 22, 11]));
    // r is a primitive sixth root of unity and a non-residue mod 43 (r^21 = r^3 = -1), so the
    // pattern is 3-fold symmetric and the 60-degree turn complements it.
    assert_eq!(h["symmetry_order"], 3);
    assert_eq!(h["antisymmetric_60"], true);
    assert_eq!(j["n"], 3 * rad * rad + 3 * rad + 1);
    // The label-sequence form of the same mask.
    let labels: String = (0..v).map(|l| if sq[l] { '0' } else { '1' }).collect();
    let j = check_json(&["--hex-labels", &labels, "--hex-r", &r.to_string()]);
    assert_eq!(
        j["hexagonal"]["flatness"]["difference_set"],
        serde_json::json!([43, 22, 11])
    );
    // A random hexagonal patch has no labelling.
    let mut noise = cells.clone();
    let mut state = 12345u64;
    for c in noise.iter_mut().filter(|c| !c.is_nan()) {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        *c = ((state >> 33) & 1) as f64;
    }
    let path = tmp("hexnoise.npy", &save_f64(&format!("({d}, {d})"), &noise));
    let j = check_json(&[&path, "--hexagonal"]);
    assert!(j["hexagonal"].is_null());
    assert!(j["hexagonal_note"].as_str().unwrap().contains("no labelling"));
}

fn m_sequence(m: u32) -> Vec<u8> {
    let c = umbra::families::Family::Singer.construct((1u64 << m) - 1).unwrap();
    c.seq
}

/// The pseudo-noise product array (AND of two m-sequences) and the XNOR product of `+-1`
/// m-sequences (`(outer(h, h) + 1) / 2`, the separable mask of lensless cameras) are separable;
/// their factors are checked as 1D masks and the 2D determinant is the product formula.
#[test]
fn separable_masks_are_factored() {
    let (x, y) = (m_sequence(3), m_sequence(4));
    let and: Vec<u8> = x.iter().flat_map(|&a| y.iter().map(move |&b| a & b)).collect();
    let r = check_mask(&Mask::new(7, 15, and).unwrap(), CheckOptions::default());
    let s = r.separable.as_ref().expect("separable");
    assert_eq!((s.x.clone(), s.y.clone()), (x.clone(), y.clone()));
    assert_eq!(r.factors.len(), 2);
    assert_eq!(r.factors[0].flatness.as_ref().unwrap().difference_set, Some((7, 4, 2)));
    // det circ(x y^T) = det circ(x)^cols * det circ(y)^rows.
    let det_of = |m: &umbra::mask::MaskReport| -> num_bigint::BigInt {
        m.det.as_ref().and_then(|d| d.value.as_ref()).unwrap().parse().unwrap()
    };
    let (dx, dy) = (det_of(&r.factors[0]), det_of(&r.factors[1]));
    let want = num_traits::pow(dx, 15) * num_traits::pow(dy, 7);
    assert_eq!(r.det.as_ref().unwrap().value.as_deref().unwrap(), want.to_string());

    let h: Vec<i64> = m_sequence(4).iter().map(|&b| 2 * b as i64 - 1).collect();
    let xnor: Vec<u8> = h
        .iter()
        .flat_map(|&a| h.iter().map(move |&b| ((a * b + 1) / 2) as u8))
        .collect();
    let r = check_mask(&Mask::new(15, 15, xnor).unwrap(), CheckOptions::default());
    assert_eq!(
        r.separable.as_ref().unwrap().kind,
        umbra::mask::structure::SeparableKind::Xnor
    );
    assert!(r.spectrum_2d.as_ref().unwrap().four_level);
}

/// Degenerate masks are named and never called perfect or flat.
#[test]
fn degenerate_masks_are_flagged() {
    for (rows, cols, cells, word) in [
        (4usize, 4usize, vec![1u8; 16], "all cells open"),
        (4, 4, vec![0u8; 16], "all cells closed"),
        (1, 9, vec![0, 0, 0, 0, 1, 0, 0, 0, 0], "single open cell"),
        (3, 3, vec![0, 0, 0, 0, 1, 0, 0, 0, 0], "single open cell"),
    ] {
        let r = check_mask(&Mask::new(rows, cols, cells).unwrap(), CheckOptions::default());
        assert!(r.degenerate.unwrap().contains(word), "{:?}", r.degenerate);
        assert!(r.decoding.iter().all(|d| !d.perfect));
        if let Some(s) = &r.spectrum_2d {
            assert!(!(s.fully_flat && r.degenerate.is_none()));
        }
        if let Some(f) = &r.flatness {
            if word != "single open cell" {
                assert!(f.difference_set.is_none());
            }
        }
    }
}

/// A decoder for the base period of a tiled mask is checked against the base.
#[test]
fn decoder_for_the_base_of_a_mosaic() {
    let p = 5;
    let base = mura(p);
    let tiled: Vec<Vec<f64>> = (0..2 * p)
        .map(|i| (0..2 * p).map(|j| base[i % p][j % p] as f64).collect())
        .collect();
    let mut g: Vec<Vec<f64>> = base
        .iter()
        .map(|r| r.iter().map(|&x| 2.0 * x as f64 - 1.0).collect())
        .collect();
    g[0][0] = 1.0;
    let mp = tmp("tiled5.txt", &savetxt(&tiled));
    let gp = tmp("g5.txt", &savetxt(&g));
    let j = check_json(&[&mp, "--decoder", &gp]);
    assert_eq!(j["base"]["decoder"]["perfect"], true);
    // A decoder of the wrong shape is an error naming both shapes.
    let bad = tmp("g4.txt", &savetxt(&g[..4]));
    let (code, _, err) = umbra(&["mask", "check", &mp, "--decoder", &bad]);
    assert_eq!(code, 2);
    assert!(err.contains("4 x 5") && err.contains("10 x 10"), "{err}");
}

/// A fractional decoder (`A - p/(1 - p) (1 - A)` for a mask of density `p`) is read as exact
/// fractions and checked in integers.
#[test]
fn fractional_decoder_is_exact() {
    // Paley 7: k = 3 of 7 open. Decoder 1 on open, -k/(n-k) = -3/4 on closed.
    let a = [0u8, 1, 1, 0, 1, 0, 0];
    let g: Vec<f64> = a.iter().map(|&x| if x == 1 { 1.0 } else { -0.75 }).collect();
    let mp = tmp("paley7.txt", b"0 1 1 0 1 0 0\n");
    let gp = tmp("frac7.npy", &save_f64("(7,)", &g));
    let j = check_json(&[&mp, "--decoder", &gp]);
    assert_eq!(j["decoder"]["denominator"], 4);
    assert_eq!(j["decoder"]["perfect"], true);
    // Scaled by 4: peak 4 * 3 = 12; sidelobes 4 * lambda - 3 * (k - lambda) = 4 - 6 = -2.
    assert_eq!(j["decoder"]["peak"], 12);
    assert_eq!(j["decoder"]["sidelobes"], serde_json::json!({"-2": 6}));
}

// ---------------------------------------------------------------- the documentation

/// Every `$ umbra ...` command shown in `docs/masks.md` prints what the page says it prints.
#[test]
fn docs_masks_md_shows_real_output() {
    let root = env!("CARGO_MANIFEST_DIR");
    let doc = std::fs::read_to_string(format!("{root}/docs/masks.md")).unwrap();
    let mut checked = 0;
    let mut lines = doc.lines().peekable();
    while let Some(line) = lines.next() {
        let Some(cmd) = line.strip_prefix("$ umbra ") else {
            continue;
        };
        let mut expected = Vec::new();
        while let Some(&next) = lines.peek() {
            if next.starts_with("```") || next.starts_with("$ ") {
                break;
            }
            expected.push(next);
            lines.next();
        }
        let out = Command::new(env!("CARGO_BIN_EXE_umbra"))
            .args(cmd.split_whitespace())
            .current_dir(root)
            .output()
            .unwrap();
        let got = format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        assert_eq!(got.trim_end(), expected.join("\n"), "`umbra {cmd}` in docs/masks.md");
        checked += 1;
    }
    assert!(checked >= 8, "only {checked} commands found in docs/masks.md");
}

/// Every command's `--json` output has exactly the keys `docs/json.md` lists, of the listed types.
#[test]
fn json_output_follows_the_published_schema() {
    let root = env!("CARGO_MANIFEST_DIR");
    let doc = std::fs::read_to_string(format!("{root}/docs/json.md")).unwrap();
    let mut sections = 0;
    for section in doc.split("\n## ").skip(1) {
        let title = section.lines().next().unwrap().trim();
        let example = section
            .lines()
            .find_map(|l| l.strip_prefix("Example: `umbra "))
            .and_then(|l| l.strip_suffix('`'))
            .unwrap_or_else(|| panic!("section {title} has no example"));
        let rows: Vec<(String, String)> = section
            .lines()
            .filter(|l| l.starts_with("| `"))
            .map(|l| {
                let cells: Vec<&str> = l.split(" | ").collect();
                (
                    cells[0].trim_start_matches("| `").trim_end_matches('`').to_string(),
                    cells[1].to_string(),
                )
            })
            .collect();
        let out = Command::new(env!("CARGO_BIN_EXE_umbra"))
            .args(example.split_whitespace())
            .current_dir(root)
            .output()
            .unwrap();
        assert!(out.status.success(), "{title}: `umbra {example}` failed");
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{title}: {e}"));
        let obj = match &v {
            serde_json::Value::Array(items) => items[0].as_object().unwrap().clone(),
            serde_json::Value::Object(o) => o.clone(),
            other => panic!("{title}: not an object or array: {other}"),
        };
        let documented: std::collections::BTreeSet<&str> = rows.iter().map(|(k, _)| k.as_str()).collect();
        let present: std::collections::BTreeSet<&str> = obj.keys().map(String::as_str).collect();
        assert_eq!(present, documented, "{title}: keys in the output vs docs/json.md");
        for (key, ty) in &rows {
            let val = &obj[key.as_str()];
            let nullable = ty.ends_with(" or null");
            let base = ty.trim_end_matches(" or null");
            let ok = match base {
                _ if val.is_null() => nullable,
                "integer" => val.is_i64() || val.is_u64(),
                "number" => val.is_number(),
                "string" => val.is_string(),
                "bool" => val.is_boolean(),
                "array" => val.is_array(),
                "object" => val.is_object(),
                other => panic!("{title}: unknown type {other:?} for {key}"),
            };
            assert!(ok, "{title}: {key} is {val}, documented as {ty}");
        }
        sections += 1;
    }
    assert!(sections >= 10, "{sections} sections");
}

/// MI in bits (log-det convention, IID prior per pixel, W = 1, J = 0) of a 2D periodic mask by a
/// naive 2D DFT: the independent check of `umbra design --mask`.
fn naive_mi_2d(a: &[Vec<u8>], theta: f64) -> f64 {
    let (r, c) = (a.len(), a[0].len());
    let n = (r * c) as f64;
    let mut total = 0.0;
    for k in 0..r {
        for l in 0..c {
            let (mut re, mut im) = (0.0, 0.0);
            for (i, row) in a.iter().enumerate() {
                for (j, &x) in row.iter().enumerate() {
                    let ph = -2.0 * std::f64::consts::PI * ((k * i) as f64 / r as f64 + (l * j) as f64 / c as f64);
                    re += x as f64 * ph.cos();
                    im += x as f64 * ph.sin();
                }
            }
            // W + pJ = 1 at J = 0.
            total += (theta * (re * re + im * im) / n).ln_1p();
        }
    }
    total / std::f64::consts::LN_2
}

#[test]
fn design_ranks_a_users_2d_mask_against_the_2d_candidates() {
    let good = mura(13);
    let bad = off_by_one_mura(13);
    let theta = 50.0;
    let mut mis = vec![];
    for (name, a) in [("good.txt", &good), ("offbyone.txt", &bad)] {
        let rows: Vec<Vec<f64>> = as_f64(a);
        let path = tmp(name, &savetxt(&rows));
        let (code, out, err) = umbra(&["design", "--mask", &path, "--theta", "50", "--json"]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["shape"], serde_json::json!([13, 13]));
        let cands = v["candidates"].as_array().unwrap();
        let user = cands
            .iter()
            .find(|c| c["kind"] == "user")
            .expect("the user's mask is ranked");
        let mine = user["mi_bits"].as_f64().unwrap();
        let naive = naive_mi_2d(a, theta);
        assert!((mine - naive).abs() <= 1e-9 * naive, "{name}: {mine} vs naive {naive}");
        // The 2D MURA of this shape is among the candidates, and nothing reported beats the
        // recommendation except the lens.
        let mura_mi = cands.iter().find(|c| c["kind"] == "family").unwrap()["mi_bits"]
            .as_f64()
            .unwrap();
        assert!((mura_mi - naive_mi_2d(&good, theta)).abs() <= 1e-9 * mura_mi);
        let rec = &cands[v["recommended"].as_u64().unwrap() as usize];
        for c in cands.iter().filter(|c| c["kind"] != "lens") {
            assert!(c["mi_bits"].as_f64().unwrap() <= rec["mi_bits"].as_f64().unwrap());
        }
        mis.push(mine);
    }
    // The off-by-one array is a different mask with a different MI.
    assert!((mis[0] - mis[1]).abs() > 1e-6 * mis[0], "{mis:?}");
    // A 1D file sets n; a decay prior is refused in 2D with a reason.
    let seq = tmp("seq15.txt", b"1\n1\n1\n1\n0\n1\n0\n1\n1\n0\n0\n1\n0\n0\n0\n");
    let (code, out, _) = umbra(&["design", "--mask", &seq, "--theta", "10", "--beta", "0.1", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["n"], 15);
    let path = tmp("good2.txt", &savetxt(&as_f64(&good)));
    let (code, _, err) = umbra(&["design", "--mask", &path, "--theta", "10", "--beta", "0.1"]);
    assert_eq!(code, 2);
    assert!(err.contains("IID prior"), "{err}");
}
