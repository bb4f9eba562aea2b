//! Local search for a better binary circulant from a given start (thesis 3.5: the menu's best
//! entry is a good mask, not the best; Fig 3-8's greedy search starts from it).
//!
//! The objective is the thesis-convention MI of the circulant,
//! `f(a) = sum_k log2(1 + d_k |A_k|^2 / (n (W + p J)))`, `A_k = sum_j a_j w^(-jk)`,
//! `p = |a| / n`. Moves are single-cell flips and (for `n <= SWAP_MAX_N`) swaps of an open and
//! a closed cell, which keep `p`. A flip at `j` changes every `A_k` by `+-w^(-jk)`, a swap of
//! `j` (opened) and `i` (closed) by `w^(-jk) - w^(-ik)`, so each candidate is scored in `O(n)`
//! from the current spectrum instead of an FFT; after an accepted move the spectrum is
//! recomputed by FFT so that round-off does not accumulate, and the final value is the exact
//! [`mi_circulant`] (exact zeros decided). First improvement: the cells are swept in order and
//! a move is taken as soon as it raises `f` by more than a relative `1e-12` (a guard against
//! accepting round-off), until a full pass over every move finds none.

use crate::info::mi::mi_circulant;
use crate::info::model::Model;
use crate::info::InfoError;
use rustfft::num_complex::Complex64;
use serde::Serialize;

/// Pair moves are tried only up to this length (`n^2 / 2` candidates of `O(n)` each per pass).
pub const SWAP_MAX_N: usize = 255;

/// Relative gain below which a move is not taken (round-off in the `O(n)` score is about
/// `n eps` of the value).
const GAIN_TOLERANCE: f64 = 1e-12;

/// The outcome of [`local_search`].
#[derive(Debug, Clone, Serialize)]
pub struct LocalResult {
    /// The local optimum (0/1 cells).
    #[serde(skip)]
    pub mask: Vec<f64>,
    /// Its exact MI in bits (thesis convention).
    pub mi_bits: f64,
    /// The start's exact MI in bits.
    pub start_mi_bits: f64,
    /// Flips taken.
    pub flips: usize,
    /// Pair moves taken (two cells flipped together).
    pub swaps: usize,
    /// Cells where the optimum differs from the start.
    pub cells_changed: usize,
    /// Moves scored.
    pub evaluated: u64,
}

/// The spectrum and the per-frequency gains of the current mask.
struct State {
    n: usize,
    a: Vec<f64>,
    spec: Vec<Complex64>,
    /// `w^(-m)` for `m = 0..n`, `w = exp(2 pi i / n)`.
    roots: Vec<Complex64>,
    /// `d_k` of the model.
    d: Vec<f64>,
}

impl State {
    fn new(a: &[f64], model: &Model) -> Result<State, InfoError> {
        let n = a.len();
        let roots = (0..n)
            .map(|m| {
                let ang = -2.0 * std::f64::consts::PI * m as f64 / n as f64;
                Complex64::new(ang.cos(), ang.sin())
            })
            .collect();
        let mut s = State {
            n,
            a: a.to_vec(),
            spec: vec![],
            roots,
            d: model.scene_spectrum(n)?,
        };
        s.refresh();
        Ok(s)
    }

    fn refresh(&mut self) {
        let mut buf: Vec<Complex64> = self.a.iter().map(|&x| Complex64::new(x, 0.0)).collect();
        crate::fft::forward(&mut buf);
        self.spec = buf;
    }

    /// `f` after adding `c w^(-jk)` to every `A_k` for each `(j, c)` of `changes`, at weight
    /// `weight`; `None` for an all-closed mask. Only `k <= n/2` is evaluated (the mask is real
    /// and `d_k` symmetric), each `0 < k < n/2` counted twice.
    fn score(&self, changes: &[(usize, f64)], weight: f64, model: &Model) -> Option<f64> {
        if weight <= 0.0 {
            return None;
        }
        let n = self.n;
        let denom = n as f64 * model.noise.power(weight / n as f64);
        let mut at = [0usize; 2];
        let mut total = 0.0;
        for k in 0..=n / 2 {
            let mut z = self.spec[k];
            for (m, &(j, c)) in at.iter_mut().zip(changes) {
                z += self.roots[*m] * c;
                *m += j;
                if *m >= n {
                    *m -= n;
                }
            }
            let mult = if k == 0 || 2 * k == n { 1.0 } else { 2.0 };
            total += mult * (self.d[k] * z.norm_sqr() / denom).ln_1p();
        }
        Some(total / std::f64::consts::LN_2)
    }
}

/// First-improvement local search from `start` (0/1 cells) under `model`, at most `max_moves`
/// accepted moves. See the module documentation for the moves and the objective.
pub fn local_search(start: &[f64], model: &Model, max_moves: usize) -> Result<LocalResult, InfoError> {
    let n = start.len();
    if !start.iter().all(|&x| x == 0.0 || x == 1.0) {
        return Err(InfoError::Size("local search takes a 0/1 mask".into()));
    }
    let start_mi = mi_circulant(start, model)?.mi_bits;
    let mut s = State::new(start, model)?;
    let mut weight: f64 = start.iter().sum();
    let mut cur = s.score(&[], weight, model).unwrap_or(f64::NEG_INFINITY);
    let (mut flips, mut swaps, mut evaluated) = (0usize, 0usize, 0u64);
    let better = |v: f64, cur: f64| v > cur + GAIN_TOLERANCE * cur.abs();
    let mut j = 0usize;
    loop {
        // Flips, cyclically from where the last one was taken, until n in a row fail.
        let mut failed = 0usize;
        while failed < n && flips + swaps < max_moves {
            let c = 1.0 - 2.0 * s.a[j];
            evaluated += 1;
            match s.score(&[(j, c)], weight + c, model) {
                Some(v) if better(v, cur) => {
                    s.a[j] = 1.0 - s.a[j];
                    weight += c;
                    s.refresh();
                    cur = s.score(&[], weight, model).unwrap_or(v);
                    flips += 1;
                    failed = 0;
                }
                _ => failed += 1,
            }
            j = (j + 1) % n;
        }
        if n > SWAP_MAX_N || flips + swaps >= max_moves {
            break;
        }
        // One pass over the pairs of cells flipped together (a swap when one is open and the
        // other closed, which keeps p); the first that helps is taken and the flips resume.
        let mut swapped = false;
        'pairs: for i in 0..n {
            for k in i + 1..n {
                let (ci, ck) = (1.0 - 2.0 * s.a[i], 1.0 - 2.0 * s.a[k]);
                evaluated += 1;
                if let Some(v) = s.score(&[(i, ci), (k, ck)], weight + ci + ck, model) {
                    if better(v, cur) {
                        s.a[i] = 1.0 - s.a[i];
                        s.a[k] = 1.0 - s.a[k];
                        weight += ci + ck;
                        s.refresh();
                        cur = s.score(&[], weight, model).unwrap_or(v);
                        swaps += 1;
                        swapped = true;
                        break 'pairs;
                    }
                }
            }
        }
        if !swapped {
            break;
        }
    }
    let mi = mi_circulant(&s.a, model)?.mi_bits;
    let cells_changed = s.a.iter().zip(start).filter(|(x, y)| x != y).count();
    // The exact value decides: a start whose exact MI is higher (round-off in the search's
    // scores) is kept.
    let (mask, mi_bits) = if mi >= start_mi {
        (s.a, mi)
    } else {
        (start.to_vec(), start_mi)
    };
    Ok(LocalResult {
        mask,
        mi_bits,
        start_mi_bits: start_mi,
        flips,
        swaps,
        cells_changed,
        evaluated,
    })
}

/// [`local_search`] from every entry of a menu, then `kicks` rounds of iterated local search
/// from the best optimum found: flip `2, 3, ..., max(2, n / 3)` cells (cycling) drawn by a
/// ChaCha8 generator seeded with `seed`, search again, keep the result if its exact MI is higher. Returns the best local
/// optimum with `start_mi_bits` the best menu entry's MI and `cells_changed` counted against
/// that entry, so that the gain reported is over what the menu alone recommends; `flips`,
/// `swaps` and `evaluated` add up every run.
pub fn local_search_menu(
    menu: &[crate::design::menu::MenuEntry],
    model: &Model,
    max_moves: usize,
    kicks: usize,
    seed: u64,
) -> Result<LocalResult, InfoError> {
    use rand::{RngExt, SeedableRng};
    use rayon::prelude::*;
    let runs: Vec<LocalResult> = menu
        .par_iter()
        .map(|e| local_search(&e.mask, model, max_moves))
        .collect::<Result<_, _>>()?;
    let menu_best = runs.iter().map(|r| r.start_mi_bits).fold(f64::NEG_INFINITY, f64::max);
    // The menu's own recommendation: the entry of highest exact MI (the first on ties).
    let menu_pick = runs.iter().enumerate().fold(0usize, |acc, (i, r)| {
        if r.start_mi_bits > runs[acc].start_mi_bits {
            i
        } else {
            acc
        }
    });
    let menu_mask = menu[menu_pick].mask.clone();
    let (mut flips, mut swaps, mut evaluated) = (0, 0, 0);
    for r in &runs {
        flips += r.flips;
        swaps += r.swaps;
        evaluated += r.evaluated;
    }
    let mut best = runs
        .into_iter()
        .reduce(|a, b| if b.mi_bits > a.mi_bits { b } else { a })
        .ok_or_else(|| InfoError::Size("an empty menu".into()))?;
    let n = best.mask.len();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    for round in 0..kicks {
        let mut a = best.mask.clone();
        // Kick sizes cycle through 2, 3, ..., max(2, n / 3): small kicks explore near the
        // optimum, large ones leave its basin.
        for _ in 0..2 + round % (n / 3).saturating_sub(1).max(1) {
            let j = rng.random_range(0..n);
            a[j] = 1.0 - a[j];
        }
        if a.iter().all(|&x| x == 0.0) {
            continue;
        }
        let r = local_search(&a, model, max_moves)?;
        flips += r.flips;
        swaps += r.swaps;
        evaluated += r.evaluated;
        if r.mi_bits > best.mi_bits {
            best = r;
        }
    }
    let cells_changed = best.mask.iter().zip(&menu_mask).filter(|(x, y)| x != y).count();
    Ok(LocalResult {
        start_mi_bits: menu_best,
        flips,
        swaps,
        evaluated,
        cells_changed,
        ..best
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::design_model;

    #[test]
    fn scores_match_a_fresh_evaluation_after_a_move() {
        let model = design_model(50.0, 0.3, 1.0).unwrap();
        let a: Vec<f64> = (0..31).map(|i| ((i * 7 + 3) % 5 < 2) as u8 as f64).collect();
        let s = State::new(&a, &model).unwrap();
        let w: f64 = a.iter().sum();
        for j in [0usize, 5, 30] {
            let c = 1.0 - 2.0 * a[j];
            let mut b = a.clone();
            b[j] = 1.0 - b[j];
            let want = mi_circulant(&b, &model).unwrap().mi_bits;
            let got = s.score(&[(j, c)], w + c, &model).unwrap();
            assert!((got - want).abs() <= 1e-12 * want, "flip {j}: {got} vs {want}");
        }
        let (j, i) = (
            a.iter().position(|&x| x == 0.0).unwrap(),
            a.iter().position(|&x| x == 1.0).unwrap(),
        );
        let mut b = a.clone();
        b[j] = 1.0;
        b[i] = 0.0;
        let want = mi_circulant(&b, &model).unwrap().mi_bits;
        let got = s.score(&[(j, 1.0), (i, -1.0)], w, &model).unwrap();
        assert!((got - want).abs() <= 1e-12 * want, "swap: {got} vs {want}");
    }

    #[test]
    fn the_result_is_a_local_optimum_no_worse_than_the_start() {
        let model = design_model(200.0, 0.1, 0.0).unwrap();
        let start: Vec<f64> = (0..23).map(|i| (i % 3 == 0) as u8 as f64).collect();
        let r = local_search(&start, &model, 10_000).unwrap();
        assert!(r.mi_bits >= r.start_mi_bits);
        // No single flip improves the result (checked by fresh evaluations).
        for j in 0..start.len() {
            let mut b = r.mask.clone();
            b[j] = 1.0 - b[j];
            if b.contains(&1.0) {
                let v = mi_circulant(&b, &model).unwrap().mi_bits;
                assert!(v <= r.mi_bits * (1.0 + 1e-11), "flip {j} improves: {v} > {}", r.mi_bits);
            }
        }
    }
}
