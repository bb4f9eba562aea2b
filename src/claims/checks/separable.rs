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

/// Checker for `equivalent-occluders`: a random integer scene seen through the anti-doorway
/// and reconstructed with the doorway's inverse ([`crate::sim::equivalent::substitute`]),
/// exactly; the error is compared with its closed form, counted by place, and each wrong
/// pixel's size set against `N` and `n` times the mean pixel (`N = n^2`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EquivalentOccluders {
    n_min: u64,
    n_max: u64,
    /// Scene pixels are drawn uniformly from `0..pixel_max`.
    pixel_max: u64,
}

impl Check for EquivalentOccluders {
    fn run(&self) -> Result<Outcome, ClaimError> {
        if self.n_min < 3 || self.n_max < self.n_min || self.n_max > 24 {
            return Err(out_of_range("n_min, n_max", "3 <= n_min <= n_max <= 24"));
        }
        if !(2..=1_000_000).contains(&self.pixel_max) {
            return Err(out_of_range("pixel_max", "2..=1000000"));
        }
        equivalent_occluders(self)
    }
}

/// `lo..hi` of a list of ratios, two decimals.
fn span(v: &[f64]) -> String {
    let lo = v.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    format!("{lo:.2} to {hi:.2}")
}

fn equivalent_occluders(p: &EquivalentOccluders) -> Result<Outcome, ClaimError> {
    use crate::sim::equivalent::{predicted_error, substitute, BorderCount, LINE_NAMES};
    let (lo, hi) = (p.n_min as usize, p.n_max as usize);
    let mut ev = vec![];
    let (mut exact_model, mut interior_exact, mut whole_border) = (true, true, true);
    let (mut corner_big, mut rest_small, mut rest_big) = (vec![], vec![], vec![]);
    // Which scale each wrong pixel is nearer to (log distance): N or n times the mean pixel.
    let (mut near_big, mut near_small) = (0usize, 0usize);
    let mut lines: Vec<Option<usize>> = vec![];
    let mut others: Vec<(usize, usize)> = vec![];
    for n in lo..=hi {
        let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
        let x: Vec<i128> = (0..n * n).map(|_| rng.random_range(0..p.pixel_max) as i128).collect();
        let s = substitute(n, &x);
        let closed = predicted_error(n, &x) == s.error;
        let count = BorderCount::of(&s.error, n);
        exact_model &= s.equal_mixed && s.door_is_kronecker && closed;
        interior_exact &= count.interior == 0;
        whole_border &= count.wrong == 4 * n - 4;
        lines.push(count.containing_line());
        others.push((n, count.wrong - (s.error[0] != 0) as usize));
        let mean = x.iter().sum::<i128>() as f64 / (n * n) as f64;
        let (big, small) = (mean * (n * n) as f64, mean * n as f64);
        for (q, &e) in s.error.iter().enumerate().filter(|(_, e)| **e != 0) {
            let a = (e as f64).abs();
            if (a / big).ln().abs() < (a / small).ln().abs() {
                near_big += 1;
            } else {
                near_small += 1;
            }
            if q == 0 {
                corner_big.push(a / big);
            } else {
                rest_small.push(a / small);
                rest_big.push(a / big);
            }
        }
        ev.push(format!(
            "n = {n}: equal mixed differences {}; doorway tensor is L (x) L {}; error equals the closed form (S - c_0 at the corner, -c_j on the rest of the first row) {closed}; {}",
            s.equal_mixed,
            s.door_is_kronecker,
            count.describe()
        ));
    }
    ev.push(format!(
        "corner (0, 0): |error| = {} x N x mean pixel; the other wrong pixels: {} x n x mean pixel ({} x N x mean); nearer N x mean: {near_big} pixels, nearer n x mean: {near_small}",
        span(&corner_big),
        span(&rest_small),
        span(&rest_big)
    ));
    if !(exact_model && interior_exact) {
        return Ok(Outcome::new(
            Verdict::Refuted,
            format!(
                "n = {lo}..{hi}: the reconstruction differs from the scene off the border, or from the closed form (closed form and tensors exact: {exact_model}; interior exact: {interior_exact})"
            ),
        )
        .with_evidence(ev));
    }
    // One border line holding every wrong pixel at every n, or the border as a whole.
    let line = match lines.first().copied().flatten() {
        Some(k) if lines.iter().all(|l| *l == Some(k)) => LINE_NAMES[k].to_string(),
        _ => "border".to_string(),
    };
    let per_n = if others.iter().all(|&(n, k)| k == n - 1) {
        "n - 1".to_string()
    } else {
        format!("{others:?} (n, count)")
    };
    let summary = format!(
        "n = {lo}..{hi}: every pixel off the {line} equals X exactly; wrong are the corner (0, 0), off by {} x N x mean pixel (S - c_0), and the other {per_n} pixels of the {line}, off by {} x n x mean (minus their column sums)",
        span(&corner_big),
        span(&rest_small)
    );
    if whole_border && near_small == 0 {
        return Ok(Outcome::new(Verdict::Holds, summary).with_evidence(ev));
    }
    let correction = format!(
        "of the border only the {line} is wrong, and only its corner is off by about the pixel count N times the mean pixel ({}); its other {per_n} pixels are off by about n = sqrt(N) times the mean ({})",
        span(&corner_big),
        span(&rest_small)
    );
    Ok(Outcome::new(Verdict::HoldsCorrected, summary)
        .with_correction(correction)
        .with_evidence(ev))
}

/// Checker for `reconstruction-cost` (thesis 3.18): the transfer tensor's reconstruction costs
/// `n^4` per image against `n^omega` for the separable factors, counted on the code that
/// computes both.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReconstructionCost {
    /// Primes `3 mod 4` (the Paley factors are invertible there).
    ns: Vec<u64>,
    seed: u64,
    /// The fitted per-image exponents must be within this of 4 (tensor) and 3 (separable,
    /// classical products: omega <= 3).
    exponent_tolerance: f64,
    /// The two reconstructions must agree to this (absolute, scene values of order 1).
    agreement: f64,
}

impl Check for ReconstructionCost {
    fn check_ranges(&self) -> Result<(), ClaimError> {
        self.ns
            .iter()
            .try_for_each(|&n| crate::claims::params::in_range("ns", n, 3, 40))
    }

    fn run(&self) -> Result<Outcome, ClaimError> {
        use crate::sim::cost::reconstruction_cost;
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let mut rows = vec![];
        for &n in &self.ns {
            let a: Vec<f64> = crate::families::Family::PaleyZero
                .construct(n)
                .map_err(|e| ClaimError::Check(e.to_string()))?
                .seq
                .iter()
                .map(|&b| b as f64)
                .collect();
            let u = crate::info::dense::transfer_matrix(&a);
            let x = nalgebra::DMatrix::from_fn(n as usize, n as usize, |_, _| rng.random::<f64>());
            let y = &u * &x * u.transpose();
            rows.push(reconstruction_cost(&u, &u, &y).ok_or_else(|| {
                ClaimError::Check(format!("n = {n}: a Paley factor is singular to working precision"))
            })?);
        }
        let fit = |f: &dyn Fn(&crate::sim::cost::CostRow) -> u64| {
            super::Rate::fit(&rows.iter().map(|r| (r.n as f64, f(r) as f64)).collect::<Vec<_>>())
        };
        let (ts, tr, ss, sr) = (
            fit(&|r| r.tensor.setup),
            fit(&|r| r.tensor.solve),
            fit(&|r| r.separable.setup),
            fit(&|r| r.separable.solve),
        );
        let worst = rows.iter().map(|r| r.disagreement).fold(0.0, f64::max);
        let ev = rows
            .iter()
            .map(|r| format!("n = {}: tensor {} multiply-adds to invert, {} per image; separable {} to invert, {} per image; reconstructions differ by {:.1e}", r.n, r.tensor.setup, r.tensor.solve, r.separable.setup, r.separable.solve, r.disagreement))
            .collect();
        let last = rows[rows.len() - 1];
        let ok = (tr.slope - 4.0).abs() <= self.exponent_tolerance
            && (sr.slope - 3.0).abs() <= self.exponent_tolerance
            && worst <= self.agreement;
        let o = Outcome::new(
            if ok { Verdict::Holds } else { Verdict::Refuted },
            format!(
                "counted multiply-adds per reconstructed image: transfer tensor {} against separable factors {} (classical products, so omega = 3 here); {:.1}x fewer at n = {}; the one-time inversion costs {} for the tensor against {} for the factors; the two reconstructions agree to {worst:.1e}",
                tr.describe(),
                sr.describe(),
                last.tensor.solve as f64 / last.separable.solve.max(1) as f64,
                last.n,
                ts.describe(),
                ss.describe()
            ),
        );
        Ok(o.with_evidence(ev))
    }
}
