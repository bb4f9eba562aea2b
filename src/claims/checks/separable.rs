//! Claims of thesis 3.18 and 3.19 on 2D occluders, checked in exact integer arithmetic:
//! `separable-rank1` and `equivalent-occluders`.

use crate::claims::params::{out_of_range, Check};
use crate::claims::{ClaimError, Outcome, Verdict};
use crate::exact::rank::rank_i128;
use crate::sim::plan::tensor_entry;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

/// The transfer tensor of a 0/1 mask as an `n^2 x n^2` integer matrix.
fn tensor(mask: &[i128], n: usize, repeat: bool) -> Vec<i128> {
    (0..n.pow(4))
        .map(|q| tensor_entry(mask, n, repeat, q / (n * n), q % (n * n)))
        .collect()
}

/// Van Loan-Pitsianis rearrangement: `A = U (x) V` (so `A X = U X V^T` for every `X`) iff
/// the matrix `R[(i1, j1), (i2, j2)] = A[(i1, i2), (j1, j2)]` has rank at most 1.
fn rearranged(a: &[i128], n: usize) -> Vec<i128> {
    let nn = n * n;
    let mut r = vec![0; nn * nn];
    for i1 in 0..n {
        for i2 in 0..n {
            for j1 in 0..n {
                for j2 in 0..n {
                    r[(i1 * n + j1) * nn + i2 * n + j2] = a[(i1 * n + i2) * nn + j1 * n + j2];
                }
            }
        }
    }
    r
}

/// Outcome of one mask: (mask rank is 1, tensor separable, U X V^T reproduces A).
fn classify(mask: &[i128], side: usize, n: usize, repeat: bool) -> Result<(bool, bool, bool), ClaimError> {
    let ovf = || ClaimError::Check("i128 overflow in the exact rank".into());
    let rm = rank_i128(mask, side, side).ok_or_else(ovf)?;
    let a = tensor(mask, n, repeat);
    let ra = rank_i128(&rearranged(&a, n), n * n, n * n).ok_or_else(ovf)?;
    let mut kron_ok = true;
    if rm == 1 {
        // M = r c^T: U, V are the 1D (Toeplitz or circulant) operators of r and c.
        let row = (0..side)
            .find(|&i| mask[i * side..(i + 1) * side].iter().any(|&x| x != 0))
            .unwrap_or(0);
        let col = (0..side).find(|&j| mask[row * side + j] != 0).unwrap_or(0);
        let c: Vec<i128> = mask[row * side..(row + 1) * side].to_vec();
        let r: Vec<i128> = (0..side).map(|i| mask[i * side + col]).collect();
        let op1 = |v: &[i128], i: usize, j: usize| if repeat { v[(j + n - i) % n] } else { v[j + n - 1 - i] };
        for (q, &aq) in a.iter().enumerate() {
            let (i, j) = (q / (n * n), q % (n * n));
            let (i1, i2, j1, j2) = (i / n, i % n, j / n, j % n);
            kron_ok &= aq == op1(&r, i1, j1) * op1(&c, i2, j2);
        }
    }
    Ok((rm == 1, ra == 1, kron_ok))
}

/// Checker for `separable-rank1`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeparableRank1 {
    repeat_n: u64,
    sampled_n: u64,
    samples: u64,
    seed: u64,
    edge_n: Vec<u64>,
    cost_n: u64,
}

impl Check for SeparableRank1 {
    fn run(&self) -> Result<Outcome, ClaimError> {
        separable_rank1(self)
    }
}

fn separable_rank1(p: &SeparableRank1) -> Result<Outcome, ClaimError> {
    let exhaustive: Vec<(usize, bool)> = vec![(2, false), (p.repeat_n as usize, true)];
    let sampled_n = p.sampled_n as usize;
    let samples = p.samples as usize;
    let mut ev = vec![];
    let mut bad: Option<String> = None;
    let mut counted = 0usize;
    let mut run = |masks: &mut dyn Iterator<Item = Vec<i128>>,
                   side: usize,
                   n: usize,
                   repeat: bool,
                   label: String|
     -> Result<(), ClaimError> {
        let (mut total, mut rank1, mut sep, mut kron) = (0usize, 0usize, 0usize, 0usize);
        for m in masks {
            if m.iter().all(|&x| x == 0) {
                continue;
            }
            let (r1, s, k) = classify(&m, side, n, repeat)?;
            total += 1;
            rank1 += r1 as usize;
            sep += s as usize;
            kron += (r1 && k) as usize;
            counted += 1;
            if (r1 != s || (r1 && !k)) && bad.is_none() {
                bad = Some(format!(
                    "{label}: mask {m:?}: rank-1 {r1}, separable {s}, U X V^T exact {k}"
                ));
            }
        }
        ev.push(format!(
            "{label}: {total} nonzero masks, {rank1} of rank 1, {sep} with a separable tensor, {kron} reproduced exactly by A X = U X V^T with {} U, V",
            if repeat { "circulant" } else { "Toeplitz" }
        ));
        Ok(())
    };
    for (n, repeat) in exhaustive {
        let side = if repeat { n } else { 2 * n - 1 };
        let cells = side * side;
        if cells > 20 {
            return Err(out_of_range(
                "repeat_n",
                "exhaustive over 2^(side^2) masks: side^2 must be at most 20",
            ));
        }
        let mut it = (0u64..1 << cells).map(|x| (0..cells).map(|b| ((x >> b) & 1) as i128).collect::<Vec<_>>());
        run(
            &mut it,
            side,
            n,
            repeat,
            format!(
                "all {side} x {side} masks (scenes {n} x {n}, {})",
                if repeat { "repeating" } else { "non-repeating" }
            ),
        )?;
    }
    // Larger non-repeating masks: random ones and every rank-1 one.
    let side = 2 * sampled_n - 1;
    let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
    let mut rand_masks = (0..samples).map(|_| {
        (0..side * side)
            .map(|_| (rng.random::<f64>() < 0.5) as i128)
            .collect::<Vec<_>>()
    });
    run(
        &mut rand_masks,
        side,
        sampled_n,
        false,
        format!("{samples} random {side} x {side} masks"),
    )?;
    let vecs: Vec<Vec<i128>> = (1u64..1 << side)
        .map(|x| (0..side).map(|b| ((x >> b) & 1) as i128).collect())
        .collect();
    let step = (vecs.len() / 40).max(1);
    let mut r1 = vecs.iter().step_by(step).flat_map(|r| {
        vecs.iter().step_by(step).map(move |c| {
            r.iter()
                .flat_map(|&a| c.iter().map(move |&b| a * b))
                .collect::<Vec<_>>()
        })
    });
    run(
        &mut r1,
        side,
        sampled_n,
        false,
        format!("rank-1 {side} x {side} masks r c^T (every {step}-th r and c)"),
    )?;
    // The edge occluder (3.18): its tensor in flatland is the integration matrix (lower
    // triangular ones) and the first difference is its exact inverse.
    let mut edge_ok = true;
    for n in p.edge_n.iter().map(|&n| n as usize) {
        let cells: Vec<i128> = (0..2 * n - 1).map(|c| (c < n) as i128).collect();
        let t = |i: usize, j: usize| cells[j + n - 1 - i];
        let d = |i: usize, j: usize| -> i128 { (i == j) as i128 - (j + 1 == i) as i128 };
        for i in 0..n {
            for j in 0..n {
                edge_ok &= t(i, j) == (j <= i) as i128;
                edge_ok &= (0..n).map(|k| d(i, k) * t(k, j)).sum::<i128>() == (i == j) as i128;
            }
        }
    }
    ev.push(format!(
        "edge occluder: the transfer matrix is integration (lower-triangular ones) and the first difference inverts it exactly, n = {:?}: {edge_ok}",
        p.edge_n
    ));
    if !edge_ok && bad.is_none() {
        bad = Some(format!(
            "the edge transfer matrix is not inverted by the first difference at some n in {:?}",
            p.edge_n
        ));
    }
    let n = p.cost_n as f64;
    ev.push(format!(
        "cost of one product at n = {} per side: tensor n^4 = {:.2e} multiply-adds, separable 2 n^3 = {:.2e} (dense U, V)",
        p.cost_n,
        n.powi(4),
        2.0 * n.powi(3)
    ));
    let (v, s) = match &bad {
        None => (
            Verdict::Holds,
            format!("{} masks checked exactly: the tensor is separable exactly when the 0/1 matrix has rank 1, and then A X = U X V^T", counted),
        ),
        Some(b) => (Verdict::Refuted, format!("counterexample: {b}")),
    };
    Ok(Outcome::new(v, s).with_evidence(ev))
}

/// Checker for `equivalent-occluders`: the anti-doorway (three quadrants open) and the
/// doorway (one open) have equal mixed differences `d2/dxdy M`; reconstruct a scene seen
/// through the anti-doorway with the doorway's inverse and compare, exactly.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EquivalentOccluders {
    n_min: u64,
    n_max: u64,
    /// "Wrong by about the pixel count": the error over (pixel count x mean pixel) lies within
    /// this factor of 1 either way.
    about_factor: f64,
}

impl Check for EquivalentOccluders {
    fn run(&self) -> Result<Outcome, ClaimError> {
        equivalent_occluders(self)
    }
}

fn equivalent_occluders(p: &EquivalentOccluders) -> Result<Outcome, ClaimError> {
    let (lo, hi) = (p.n_min as usize, p.n_max as usize);
    let mut ev = vec![];
    let mut lines: Vec<&'static str> = vec![];
    let mut interior_failures: Vec<String> = vec![];
    let mut interior_exact = true;
    let mut ratios = vec![];
    for n in lo..=hi {
        let side = 2 * n - 1;
        // Doorway: cells (a, b) with a, b <= n - 1 open. Anti-doorway: all open except a >= n, b <= n - 1.
        let door: Vec<i128> = (0..side * side)
            .map(|q| ((q / side) < n && (q % side) < n) as i128)
            .collect();
        let anti: Vec<i128> = (0..side * side)
            .map(|q| !((q / side) >= n && (q % side) < n) as i128)
            .collect();
        let mixed = |m: &[i128], a: usize, b: usize| {
            m[a * side + b] - m[(a - 1) * side + b] - m[a * side + b - 1] + m[(a - 1) * side + b - 1]
        };
        let same_mixed = (1..side).all(|a| (1..side).all(|b| mixed(&door, a, b) == mixed(&anti, a, b)));
        let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
        let x: Vec<i128> = (0..n * n).map(|_| rng.random_range(0..10) as i128).collect();
        // Y = A_anti X exactly.
        let y: Vec<i128> = (0..n * n)
            .map(|i| (0..n * n).map(|j| tensor_entry(&anti, n, false, i, j) * x[j]).sum())
            .collect();
        // The doorway tensor is L (x) L with L lower-triangular ones, so its inverse is
        // D (x) D with D the first difference: X_hat = D Y D^T.
        let d = |v: &dyn Fn(usize) -> i128, k: usize| if k == 0 { v(0) } else { v(k) - v(k - 1) };
        let rows: Vec<i128> = (0..n * n).map(|q| d(&|k| y[k * n + q % n], q / n)).collect();
        let xh: Vec<i128> = (0..n * n).map(|q| d(&|k| rows[(q / n) * n + k], q % n)).collect();
        // Check that the doorway tensor really is L (x) L (so D (x) D is its inverse).
        let door_ok = (0..n.pow(4)).all(|q| {
            let (i, j) = (q / (n * n), q % (n * n));
            tensor_entry(&door, n, false, i, j) == ((j / n <= i / n) && (j % n <= i % n)) as i128
        });
        let mut wrong = vec![];
        for q in 0..n * n {
            if xh[q] != x[q] {
                wrong.push((q / n, q % n));
            }
        }
        let edge = |&(r, c): &(usize, usize)| r == 0 || c == 0 || r == n - 1 || c == n - 1;
        let interior_ok = wrong.iter().all(edge);
        if let Some(w) = wrong.iter().find(|w| !edge(w)) {
            interior_failures.push(format!("n = {n}: pixel {w:?}"));
        }
        for (name, on) in [
            ("first row", wrong.iter().any(|w| w.0 == 0)),
            ("last row", wrong.iter().any(|w| w.0 == n - 1)),
            ("first column", wrong.iter().any(|w| w.1 == 0)),
            ("last column", wrong.iter().any(|w| w.1 == n - 1)),
        ] {
            if on && !lines.contains(&name) {
                lines.push(name);
            }
        }
        interior_exact &= interior_ok && same_mixed && door_ok;
        let mean_x = x.iter().map(|v| v.abs()).sum::<i128>() as f64 / (n * n) as f64;
        let worst = (0..n * n).map(|q| (xh[q] - x[q]).abs()).max().unwrap_or(0) as f64;
        ratios.push((n, worst / mean_x / (n * n) as f64));
        ev.push(format!(
            "n = {n}: equal mixed differences {same_mixed}; doorway tensor is L (x) L {door_ok}; {} of {} pixels wrong, all on the border {interior_ok} (at {:?}); largest error {worst} = {:.2} x (pixel count) x (mean |pixel|)",
            wrong.len(),
            n * n,
            &wrong[..wrong.len().min(6)],
            worst / mean_x / (n * n) as f64
        ));
    }
    let r: Vec<f64> = ratios.iter().map(|r| r.1).collect();
    let scale_ok = r.iter().all(|&v| v >= 1.0 / p.about_factor && v <= p.about_factor);
    let (rmin, rmax) = (
        r.iter().cloned().fold(f64::INFINITY, f64::min),
        r.iter().cloned().fold(0.0, f64::max),
    );
    let pts: Vec<(f64, f64)> = ratios
        .iter()
        .map(|&(n, q)| ((n * n) as f64, q * (n * n) as f64))
        .collect();
    let growth = super::Rate::fit(&pts);
    ev.push(format!(
        "largest error / mean |pixel| grows like (pixel count)^e: e = {}; wrong pixels only on the {}",
        growth.describe().replacen("n^", "", 1),
        lines.join(", ")
    ));
    let (v, s) = if interior_exact && scale_ok {
        (
            Verdict::Holds,
            format!(
                "n = {lo}..{hi}: every interior pixel of A_door^-1 A_anti X equals X exactly; the wrong pixels lie on the {} and are off by {rmin:.2} to {rmax:.2} times the pixel count times the mean pixel",
                lines.join(", ")
            ),
        )
    } else if interior_exact {
        (
            Verdict::HoldsCorrected,
            format!(
                "interior pixels are exact, but the border error is {rmin:.2} to {rmax:.2} times the pixel count times the mean pixel, outside a factor {} of it",
                p.about_factor
            ),
        )
    } else {
        (
            Verdict::Refuted,
            format!(
                "interior pixels differ from the scene: {}",
                interior_failures.join(", ")
            ),
        )
    };
    let mut o = Outcome::new(v, s).with_evidence(ev);
    if v == Verdict::HoldsCorrected {
        o = o.with_correction(format!(
            "the border pixels are wrong by {rmin:.2} to {rmax:.2} times the pixel count times the mean pixel (exponent {})",
            growth.describe()
        ));
    }
    Ok(o)
}
