//! Cached complex FFTs (rustfft; plans reused per thread), 1D and 2D, for mask spectra and
//! the simulator.
//! Round-trip error about `1e-16 log2 n` relative to the input norm.

use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use std::cell::RefCell;
use std::sync::Arc;

thread_local! {
    static PLANNER: RefCell<FftPlanner<f64>> = RefCell::new(FftPlanner::new());
}

fn plan(n: usize, inverse: bool) -> Arc<dyn Fft<f64>> {
    PLANNER.with(|p| {
        let mut p = p.borrow_mut();
        if inverse {
            p.plan_fft_inverse(n)
        } else {
            p.plan_fft_forward(n)
        }
    })
}

/// In-place unnormalised forward DFT, `X_k = sum_j x_j e^{-2 pi i jk/n}`.
pub fn forward(buf: &mut [Complex64]) {
    if !buf.is_empty() {
        plan(buf.len(), false).process(buf);
    }
}

/// In-place inverse DFT including the `1/n` factor.
pub fn inverse(buf: &mut [Complex64]) {
    if buf.is_empty() {
        return;
    }
    plan(buf.len(), true).process(buf);
    let s = 1.0 / buf.len() as f64;
    buf.iter_mut().for_each(|z| *z *= s);
}

/// The smallest `2^a 3^b 5^c >= n` (`n >= 1`): a length rustfft transforms fast, for padding.
pub fn good_size(n: usize) -> usize {
    let mut m = n.max(1);
    loop {
        let mut r = m;
        for p in [2, 3, 5] {
            while r % p == 0 {
                r /= p;
            }
        }
        if r == 1 {
            return m;
        }
        m += 1;
    }
}

/// `x` as complex numbers with zero imaginary parts.
pub fn complex(x: &[f64]) -> Vec<Complex64> {
    x.iter().map(|&v| Complex64::new(v, 0.0)).collect()
}

/// 2D forward DFT of a row-major `rows x cols` buffer (rows, then columns).
pub fn forward_2d(buf: &mut [Complex64], rows: usize, cols: usize) {
    transform_2d(buf, rows, cols, false);
}

/// 2D inverse DFT including the `1/(rows cols)` factor.
pub fn inverse_2d(buf: &mut [Complex64], rows: usize, cols: usize) {
    transform_2d(buf, rows, cols, true);
    let s = 1.0 / (rows * cols) as f64;
    buf.iter_mut().for_each(|z| *z *= s);
}

fn transform_2d(buf: &mut [Complex64], rows: usize, cols: usize, inv: bool) {
    if buf.is_empty() {
        return;
    }
    // Every row in one call (rustfft takes a buffer of many rows).
    plan(cols, inv).process(buf);
    // Columns, eight at a time: gathering adjacent columns reads whole cache lines, and one
    // call transforms all eight.
    const W: usize = 8;
    let pc = plan(rows, inv);
    let mut block = vec![Complex64::new(0.0, 0.0); rows * W];
    for c0 in (0..cols).step_by(W) {
        let w = W.min(cols - c0);
        for r in 0..rows {
            for k in 0..w {
                block[k * rows + r] = buf[r * cols + c0 + k];
            }
        }
        pc.process(&mut block[..w * rows]);
        for r in 0..rows {
            for k in 0..w {
                buf[r * cols + c0 + k] = block[k * rows + r];
            }
        }
    }
}
