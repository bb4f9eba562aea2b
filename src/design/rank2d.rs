//! The ranking of [`super::rank`] for a 2D sensor of `rows x cols` pixels (thesis 3.17): every
//! candidate is a `rows x cols` periodic mask whose block-circulant transfer matrix has the 2D
//! DFT `A_hat(k, l)` as eigenvalues, so its MI is
//! `sum_{k,l} log2(1 + d |A_hat(k,l)|^2 / (N (W + pJ)))` with `N = rows cols` (IID prior only;
//! see [`crate::info::mi::mi_circulant_2d`]).
//!
//! Candidates: the user's mask (if given), the 2D MURA (`rows = cols` prime) and the twin-prime
//! URA (`cols = rows + 2`, both prime) when the shape admits them, the best separable product
//! `a_i b_j` of two 1D menu entries and their XOR (3.17.2), the optimal box `m1 x m2`, random on-off cells at the
//! finite-N optimal `p*`, the open aperture and a lens for reference.

use super::menu::half_menu;
use super::rank::{Candidate, Kind, Options, Ranking};
use crate::info::expectation::{onoff_expected_per_pixel, onoff_pstar_finite};
use crate::info::mi::{mi_circulant_2d, mse_circulant_2d, power_spectrum, power_spectrum_2d};
use crate::info::model::{Model, Prior};
use crate::info::InfoError;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Largest sensor ranked: `2^20` pixels (each candidate is one 2D FFT of that size; the
/// separable and box searches are `O(N)` per trial).
pub const MAX_CELLS_2D: usize = 1 << 20;

/// Box searches try every `m1 x m2` while `rows cols (rows cols) <= BOX_PAIRS_BUDGET`; above it
/// only boxes of the sensor's aspect ratio (`m2 = round(m1 cols / rows)`).
pub const BOX_PAIRS_BUDGET: usize = 1 << 26;

fn candidate_2d(
    name: String,
    kind: Kind,
    a: Vec<f64>,
    (rows, cols): (usize, usize),
    model: &Model,
    t: f64,
    note: String,
) -> Result<Candidate, InfoError> {
    let mi = mi_circulant_2d(&a, rows, cols, model)?;
    let denom = (rows * cols) as f64 * model.noise.power(mi.p);
    let d = variance(model, rows * cols);
    let above = power_spectrum_2d(&a, rows, cols)
        .power
        .iter()
        .filter(|&&s| d * s / denom >= 1.0)
        .count();
    Ok(Candidate {
        name,
        kind,
        p: mi.p,
        mi_bits: mi.mi_bits,
        mi_bits_per_pixel: mi.mi_bits_per_pixel,
        mse: mse_circulant_2d(&a, rows, cols, model, t)?,
        frequencies_above_noise: Some(above),
        note,
        mask: Some(a),
    })
}

/// Per-frequency scene variance `d` of the IID prior (`theta / N` in total normalisation,
/// `theta` per pixel); only called after [`rank_2d`] has refused other priors.
fn variance(model: &Model, n: usize) -> f64 {
    match model.normalisation {
        crate::info::model::Normalisation::Total => model.theta / n as f64,
        crate::info::model::Normalisation::PerPixel => model.theta,
    }
}

/// MI in bits of the separable mask with 1D power spectra `s` (rows) and `u` (columns) and
/// transmissivity `p`: the 2D spectrum of `a_i b_j` is `|a_hat_k|^2 |b_hat_l|^2`.
fn separable_mi(s: &[f64], u: &[f64], p: f64, model: &Model) -> f64 {
    let n = (s.len() * u.len()) as f64;
    let c = variance(model, s.len() * u.len()) / (n * model.noise.power(p));
    let total = crate::info::accurate_sum(s.iter().flat_map(|&sk| u.iter().map(move |&ul| (c * sk * ul).ln_1p())));
    total / std::f64::consts::LN_2
}

fn outer(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().flat_map(|&x| b.iter().map(move |&y| x * y)).collect()
}

fn mean(a: &[f64]) -> f64 {
    a.iter().sum::<f64>() / a.len() as f64
}

/// Rank the candidate masks of a `rows x cols` sensor (both at least 2, at most
/// [`MAX_CELLS_2D`] cells) under `model`, which must have the IID prior. `opt.user_mask` adds
/// the user's own mask (row-major, `rows cols` values in `[0, 1]`) under its name.
///
/// Exact finite-N values (2D FFT, accuracy as [`mi_circulant_2d`]) except the random candidate:
/// its MI is the finite-N expectation of eq 3.23 with `n = N` (the 2D DFT of IID cells has the
/// 1D distribution at every frequency), its MSE the mean of `opt.random_samples` seeded masks,
/// and its note gives their sample MI mean as a check.
pub fn rank_2d(rows: usize, cols: usize, model: &Model, opt: &Options) -> Result<Ranking, InfoError> {
    if rows < 2 || cols < 2 {
        return Err(InfoError::Size(format!(
            "{rows} x {cols}: a 2D design needs at least 2 pixels along each axis (use a 1D design for a single row or column)"
        )));
    }
    let n = rows
        .checked_mul(cols)
        .filter(|&n| n <= MAX_CELLS_2D)
        .ok_or_else(|| InfoError::Size(format!("{rows} x {cols}: at most {MAX_CELLS_2D} pixels")))?;
    if !matches!(model.prior, Prior::Iid) {
        return Err(InfoError::Size(
            "a 2D design takes the IID prior (give no beta): the exponential-decay prior orders 1D frequencies only"
                .into(),
        ));
    }
    let t = crate::info::positive("t", opt.t)?;
    let shape = (rows, cols);
    let mut out = vec![];
    let mut notes = vec![];
    if let Some((name, a)) = opt.user_mask.clone() {
        if a.len() != n {
            return Err(InfoError::Size(format!(
                "the mask has {} cells; a {rows} x {cols} design needs {n}",
                a.len()
            )));
        }
        out.push(candidate_2d(
            format!("your mask: {name}"),
            Kind::User,
            a,
            shape,
            model,
            t,
            "as given".into(),
        )?);
    }
    // Known 2D families at this exact shape.
    if rows == cols && crate::numtheory::is_prime(rows as u64) {
        let c = crate::families::arrays::construct_array("mura-2d", &rows.to_string())
            .map_err(|e| InfoError::Size(e.to_string()))?;
        out.push(candidate_2d(
            format!("2D MURA {rows} x {cols}"),
            Kind::Family,
            c.cells.iter().map(|&x| x as f64).collect(),
            shape,
            model,
            t,
            "Gottesman-Fenimore 2D MURA".into(),
        )?);
    }
    if cols == rows + 2 && crate::numtheory::is_prime(rows as u64) && crate::numtheory::is_prime(cols as u64) {
        let c = crate::families::arrays::construct_array("ura-2d", &rows.to_string())
            .map_err(|e| InfoError::Size(e.to_string()))?;
        out.push(candidate_2d(
            format!("twin-prime URA {rows} x {cols}"),
            Kind::Family,
            c.cells.iter().map(|&x| x as f64).collect(),
            shape,
            model,
            t,
            c.claim,
        )?);
    }
    // The best separable product of 1D menu entries, by alternating maximisation from the
    // open aperture along the columns (a local optimum over pairs; each trial is O(N)).
    let (menu_r, menu_c) = (half_menu(rows), half_menu(cols));
    let spec_r: Vec<Vec<f64>> = menu_r.iter().map(|e| power_spectrum(&e.mask)).collect();
    let spec_c: Vec<Vec<f64>> = menu_c.iter().map(|e| power_spectrum(&e.mask)).collect();
    let (mut ir, mut ic) = (0usize, 0usize);
    let best_along = |fixed: &[f64], pf: f64, specs: &[Vec<f64>], masks: &[super::menu::MenuEntry], rows_axis: bool| {
        let mut best = (0usize, f64::NEG_INFINITY);
        for (i, s) in specs.iter().enumerate() {
            let p = pf * mean(&masks[i].mask);
            let v = if rows_axis {
                separable_mi(s, fixed, p, model)
            } else {
                separable_mi(fixed, s, p, model)
            };
            if v > best.1 {
                best = (i, v);
            }
        }
        best.0
    };
    for _ in 0..6 {
        let nr = best_along(&spec_c[ic], mean(&menu_c[ic].mask), &spec_r, &menu_r, true);
        let nc = best_along(&spec_r[nr], mean(&menu_r[nr].mask), &spec_c, &menu_c, false);
        let stable = (nr, nc) == (ir, ic);
        (ir, ic) = (nr, nc);
        if stable {
            break;
        }
    }
    out.push(candidate_2d(
        format!(
            "separable: {} ({}) x {} ({})",
            menu_r[ir].source, menu_r[ir].scale, menu_c[ic].source, menu_c[ic].scale
        ),
        Kind::Menu,
        outer(&menu_r[ir].mask, &menu_c[ic].mask),
        shape,
        model,
        t,
        format!(
            "outer product of 1D menu entries (scales 1..{} by 1..{}), alternating maximisation",
            menu_r.last().map_or(1, |e| e.scale),
            menu_c.last().map_or(1, |e| e.scale)
        ),
    )?);
    // Their XOR (thesis 3.17.2): from two flat factors, a four-level flat spectrum near p = 1/2.
    if ir > 0 && ic > 0 {
        let (a, b) = (&menu_r[ir].mask, &menu_c[ic].mask);
        let x: Vec<f64> = a
            .iter()
            .flat_map(|&u| b.iter().map(move |&v| ((u > 0.5) != (v > 0.5)) as u8 as f64))
            .collect();
        out.push(candidate_2d(
            format!(
                "xor: {} ({}) xor {} ({})",
                menu_r[ir].source, menu_r[ir].scale, menu_c[ic].source, menu_c[ic].scale
            ),
            Kind::Menu,
            x,
            shape,
            model,
            t,
            "a_i xor b_j of the separable factors".into(),
        )?);
    }
    // The optimal box m1 x m2 (its spectrum is the product of two 1D box spectra).
    let boxes = |len: usize| -> Vec<Vec<f64>> {
        (1..=len)
            .map(|m| power_spectrum(&crate::info::apertures::box_aperture(len, m).expect("1 <= m <= len")))
            .collect()
    };
    let (box_r, box_c) = (boxes(rows), boxes(cols));
    let all_pairs = n.saturating_mul(n) <= BOX_PAIRS_BUDGET;
    let mut best_box = (1usize, 1usize, f64::NEG_INFINITY);
    for m1 in 1..=rows {
        let m2s: Vec<usize> = if all_pairs {
            (1..=cols).collect()
        } else {
            vec![((m1 * cols + rows / 2) / rows).clamp(1, cols)]
        };
        for m2 in m2s {
            let p = (m1 * m2) as f64 / n as f64;
            let v = separable_mi(&box_r[m1 - 1], &box_c[m2 - 1], p, model);
            if v > best_box.2 {
                best_box = (m1, m2, v);
            }
        }
    }
    let (m1, m2, _) = best_box;
    let box_mask = outer(
        &crate::info::apertures::box_aperture(rows, m1)?,
        &crate::info::apertures::box_aperture(cols, m2)?,
    );
    out.push(candidate_2d(
        format!("optimal pinhole: box of {m1} x {m2} cells"),
        Kind::Pinhole,
        box_mask,
        shape,
        model,
        t,
        if all_pairs {
            format!("exhaustive over all {n} widths m1 x m2")
        } else {
            format!("over boxes of the sensor's aspect ratio ({rows} trials; all pairs above {BOX_PAIRS_BUDGET} N^2)")
        },
    )?);
    // Random on-off cells at the finite-N optimal p.
    let ps = onoff_pstar_finite(n, model)?;
    let expected = onoff_expected_per_pixel(n, ps, model)?;
    let (mut mses, mut mis) = (vec![], vec![]);
    let mut first = None;
    for s in 0..opt.random_samples.max(1) {
        let mut rng = ChaCha8Rng::seed_from_u64(opt.seed);
        rng.set_stream(s as u64 + 1);
        let a = crate::info::montecarlo::RandomMask::OnOff { p: ps }.sample(n, &mut rng);
        mses.push(mse_circulant_2d(&a, rows, cols, model, t)?);
        mis.push(mi_circulant_2d(&a, rows, cols, model)?.mi_bits_per_pixel);
        first.get_or_insert(a);
    }
    let first = first.expect("at least one sample");
    let mut rc = candidate_2d(
        format!("random on-off at p* = {ps:.3}"),
        Kind::Random,
        first,
        shape,
        model,
        t,
        String::new(),
    )?;
    rc.note = format!(
        "MI: expectation over masks (eq 3.23, n = {n}); sample mean of {} seeded masks {:.6} bits/pixel; MSE: their mean",
        mis.len(),
        mean(&mis)
    );
    rc.mi_bits_per_pixel = expected;
    rc.mi_bits = expected * n as f64;
    rc.p = ps;
    rc.mse = mean(&mses);
    out.push(rc);
    out.push(candidate_2d(
        "open aperture".into(),
        Kind::Open,
        vec![1.0; n],
        shape,
        model,
        t,
        "no occluder".into(),
    )?);
    // The lens: A = I with all the light.
    let d = variance(model, n);
    let snr = d * n as f64 / model.noise.power(1.0);
    out.push(Candidate {
        name: "lens (reference)".into(),
        kind: Kind::Lens,
        p: 1.0,
        mi_bits: n as f64 * snr.ln_1p() / std::f64::consts::LN_2,
        mi_bits_per_pixel: snr.ln_1p() / std::f64::consts::LN_2,
        mse: n as f64 / (1.0 / d + t * n as f64 / model.noise.power(1.0)),
        frequencies_above_noise: Some(if snr >= 1.0 { n } else { 0 }),
        note: "A = I: not an occluder, shown for reference".into(),
        mask: None,
    });
    notes.push("the edge camera is a 1D design (a half-plane): not ranked in 2D".into());
    out.sort_by(|a, b| b.mi_bits.total_cmp(&a.mi_bits));
    let recommended = out
        .iter()
        .position(|c| c.kind != Kind::Lens)
        .expect("occluders present");
    Ok(Ranking {
        n,
        shape: [rows, cols],
        candidates: out,
        recommended,
        effective_pixels: menu_r[ir].scale * menu_c[ic].scale,
        notes,
        convention: crate::info::model::Convention::LogDet,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::info::model::{Noise, Normalisation};

    fn model(theta: f64) -> Model {
        Model::new(
            theta,
            Noise::new(1.0, 0.0).unwrap(),
            Prior::Iid,
            Normalisation::PerPixel,
        )
        .unwrap()
    }

    // The separable shortcut (product of 1D spectra) agrees with the 2D FFT of the outer product.
    #[test]
    fn separable_mi_equals_the_2d_fft() {
        let m = model(10.0);
        let a = [1.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0];
        let b = [1.0, 0.0, 1.0, 1.0, 0.0];
        let direct = mi_circulant_2d(&outer(&a, &b), 7, 5, &m).unwrap().mi_bits;
        let p = mean(&a) * mean(&b);
        let short = separable_mi(&power_spectrum(&a), &power_spectrum(&b), p, &m);
        assert!((direct - short).abs() <= 1e-12 * direct, "{direct} {short}");
    }

    // At the smallest shapes the box search is exhaustive: no box beats the reported one.
    #[test]
    fn the_box_is_optimal_and_families_appear() {
        let m = model(100.0);
        let r = rank_2d(5, 7, &m, &Options::default()).unwrap();
        assert!(r.candidates.iter().any(|c| c.name.starts_with("twin-prime URA")));
        let bx = r.candidates.iter().find(|c| c.kind == Kind::Pinhole).unwrap();
        for m1 in 1..=5 {
            for m2 in 1..=7 {
                let a = outer(
                    &crate::info::apertures::box_aperture(5, m1).unwrap(),
                    &crate::info::apertures::box_aperture(7, m2).unwrap(),
                );
                let v = mi_circulant_2d(&a, 5, 7, &m).unwrap().mi_bits;
                assert!(v <= bx.mi_bits * (1.0 + 1e-12), "{m1} x {m2}: {v} > {}", bx.mi_bits);
            }
        }
        let r = rank_2d(13, 13, &m, &Options::default()).unwrap();
        assert!(r.candidates.iter().any(|c| c.name.starts_with("2D MURA")));
        assert!(rank_2d(1, 13, &m, &Options::default()).is_err());
        let decay = crate::design::design_model(100.0, 0.5, 0.0).unwrap();
        assert!(rank_2d(13, 13, &decay, &Options::default()).is_err());
    }
}
