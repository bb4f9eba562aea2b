//! Greedy bit-flip search for the MI-best binary circulant (thesis 3.5, Fig 3-8).

use crate::info::mi::mi_circulant;
use crate::info::model::Model;
use crate::info::InfoError;

/// Hill-climb from `start` by single-cell flips: sweep the cells in order, keep a flip when it
/// raises the thesis-convention MI, stop after a sweep with no improvement (or `max_sweeps`).
/// Returns the local optimum and its MI in bits. Each step is one exact FFT evaluation.
pub fn greedy_mi(start: &[f64], model: &Model, max_sweeps: usize) -> Result<(Vec<f64>, f64), InfoError> {
    let mut a = start.to_vec();
    let mut cur = mi_circulant(&a, model)?.mi_bits;
    for _ in 0..max_sweeps {
        let mut improved = false;
        for j in 0..a.len() {
            a[j] = 1.0 - a[j];
            if a.iter().all(|&x| x == 0.0) {
                a[j] = 1.0 - a[j];
                continue;
            }
            let v = mi_circulant(&a, model)?.mi_bits;
            if v > cur * (1.0 + 1e-14) {
                cur = v;
                improved = true;
            } else {
                a[j] = 1.0 - a[j];
            }
        }
        if !improved {
            break;
        }
    }
    Ok((a, cur))
}

/// Steepest-ascent hill climbing over the `cells` low bits of a bit pattern: at each step every
/// single-bit flip is evaluated (in parallel) and the best taken while it raises `objective` by
/// more than a relative `tie`. Returns the local optimum and its value. The first error of the
/// objective is returned as is.
pub fn steepest_ascent<E: Send>(
    start: u64,
    cells: usize,
    tie: f64,
    objective: impl Fn(u64) -> Result<f64, E> + Sync,
) -> Result<(u64, f64), E> {
    use rayon::prelude::*;
    let mut b = start;
    let mut cur = objective(b)?;
    loop {
        let flips: Result<Vec<(usize, f64)>, E> = (0..cells)
            .into_par_iter()
            .map(|i| Ok((i, objective(b ^ (1 << i))?)))
            .collect();
        let (i, v) = flips?
            .into_iter()
            .fold((0, f64::NEG_INFINITY), |a, x| if x.1 > a.1 { x } else { a });
        if v <= cur + tie * cur.abs() {
            return Ok((b, cur));
        }
        b ^= 1 << i;
        cur = v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steepest_ascent_finds_the_peak_of_a_separable_objective() {
        // Objective: +1 for every set bit among the target's, -1 for every other set bit: the
        // unique maximum is the target, reached from any start.
        let target = 0b1011_0010u64;
        let f = |b: u64| Ok::<f64, ()>((b & target).count_ones() as f64 - (b & !target & 0xff).count_ones() as f64);
        for start in [0u64, 0xff, 0b0100_0001] {
            assert_eq!(steepest_ascent(start, 8, 1e-12, f).unwrap(), (target, 4.0));
        }
    }
}
