//! Cached complex FFTs (rustfft; plans reused per thread), 1D and 2D, for mask spectra and
//! the simulator.
//! Round-trip error about `1e-16 log2 n` relative to the input norm.

use rayon::prelude::*;
use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use std::cell::RefCell;
use std::sync::Arc;

thread_local! {
    static PLANNER: RefCell<FftPlanner<f64>> = RefCell::new(FftPlanner::new());
    static REAL_PLANNER: RefCell<realfft::RealFftPlanner<f64>> = RefCell::new(realfft::RealFftPlanner::new());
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
    forward_2d_rows(buf, rows, cols, 0..rows);
}

/// [`forward_2d`] of a buffer that is zero outside the rows in `nonzero`: the other rows'
/// transforms (zero) are skipped. Exact, the same values as [`forward_2d`].
pub fn forward_2d_rows(buf: &mut [Complex64], rows: usize, cols: usize, nonzero: std::ops::Range<usize>) {
    if buf.is_empty() {
        return;
    }
    let nonzero = nonzero.start.min(rows)..nonzero.end.min(rows);
    row_pass(&mut buf[nonzero.start * cols..nonzero.end * cols], cols, false);
    column_pass(buf, rows, cols, false);
}

/// 2D inverse DFT including the `1/(rows cols)` factor.
pub fn inverse_2d(buf: &mut [Complex64], rows: usize, cols: usize) {
    inverse_2d_rows(buf, rows, cols, 0..rows);
}

/// [`inverse_2d`] correct on the rows in `keep` only (columns first, then the row transforms
/// of the rows kept; the other rows hold partial results). Exact on the rows kept.
pub fn inverse_2d_rows(buf: &mut [Complex64], rows: usize, cols: usize, keep: std::ops::Range<usize>) {
    if buf.is_empty() {
        return;
    }
    column_pass(buf, rows, cols, true);
    let keep = keep.start.min(rows)..keep.end.min(rows);
    let part = &mut buf[keep.start * cols..keep.end * cols];
    row_pass(part, cols, true);
    let s = 1.0 / (rows * cols) as f64;
    part.par_iter_mut().for_each(|z| *z *= s);
}

/// The half spectrum of a real `rows x cols` array that is zero outside the rows in
/// `nonzero`: `rows x (cols/2 + 1)` values `X[k, l]`, `l <= cols/2` (the rest follow from
/// `X[k, l] = conj X[-k, -l]`). Real-input row transforms (realfft), then complex columns: about
/// half the work and memory of [`forward_2d`] on the complexified array, the same values to
/// rounding.
pub fn forward_2d_real(x: &[f64], rows: usize, cols: usize, nonzero: std::ops::Range<usize>) -> Vec<Complex64> {
    let h = cols / 2 + 1;
    let mut out = vec![Complex64::new(0.0, 0.0); rows * h];
    if rows == 0 || cols == 0 {
        return out;
    }
    let nonzero = nonzero.start.min(rows)..nonzero.end.min(rows);
    let r2c = REAL_PLANNER.with(|p| p.borrow_mut().plan_fft_forward(cols));
    out[nonzero.start * h..nonzero.end * h]
        .par_chunks_mut(h)
        .zip(x[nonzero.start * cols..nonzero.end * cols].par_chunks(cols))
        .for_each_init(
            || (vec![0.0; cols], r2c.make_scratch_vec()),
            |(row, scratch), (o, xr)| {
                row.copy_from_slice(xr);
                r2c.process_with_scratch(row, o, scratch)
                    .expect("buffers of the planned lengths");
            },
        );
    column_pass(&mut out, rows, h, false);
    out
}

/// The real `rows x cols` array of a half spectrum from [`forward_2d_real`] (after any
/// pointwise product with another such spectrum), on the rows in `keep` only, row-major
/// `keep.len() x cols`, with the `1/(rows cols)` factor. `spec` is overwritten.
pub fn inverse_2d_real(spec: &mut [Complex64], rows: usize, cols: usize, keep: std::ops::Range<usize>) -> Vec<f64> {
    let h = cols / 2 + 1;
    let keep = keep.start.min(rows)..keep.end.min(rows);
    let mut out = vec![0.0; keep.len() * cols];
    if rows == 0 || cols == 0 {
        return out;
    }
    column_pass(spec, rows, h, true);
    let c2r = REAL_PLANNER.with(|p| p.borrow_mut().plan_fft_inverse(cols));
    let s = 1.0 / (rows * cols) as f64;
    out.par_chunks_mut(cols)
        .zip(spec[keep.start * h..keep.end * h].par_chunks_mut(h))
        .for_each_init(
            || c2r.make_scratch_vec(),
            |scratch, (o, z)| {
                // Each row is the transform of a real row: its DC (and, for even cols, Nyquist)
                // value is real; only rounding makes the imaginary part nonzero.
                z[0].im = 0.0;
                if cols % 2 == 0 {
                    z[h - 1].im = 0.0;
                }
                c2r.process_with_scratch(z, o, scratch)
                    .expect("buffers of the planned lengths, real DC and Nyquist");
                o.iter_mut().for_each(|v| *v *= s);
            },
        );
    out
}

/// Rows of at least this many values per parallel task.
const ROW_TASK: usize = 1 << 14;

/// The transform of every row of `buf` (rows of length `cols`), rows split between threads.
fn row_pass(buf: &mut [Complex64], cols: usize, inv: bool) {
    if buf.is_empty() {
        return;
    }
    let p = plan(cols, inv);
    let per = ROW_TASK.div_ceil(cols).max(1) * cols;
    buf.par_chunks_mut(per).for_each(|chunk| p.process(chunk));
}

/// The buffer of a [`column_pass`], shared between tasks that touch disjoint columns.
struct Columns(*mut Complex64);

// SAFETY: the pointer is used only inside `column_pass`, whose tasks read and write disjoint
// sets of columns of a buffer borrowed mutably for the whole call.
unsafe impl Sync for Columns {}

impl Columns {
    fn at(&self, i: usize) -> *mut Complex64 {
        // SAFETY (of the callers): `i < rows * cols`, inside the buffer.
        self.0.wrapping_add(i)
    }
}

/// The transform of every column, eight adjacent columns gathered per task (whole cache lines
/// read, one call per block) and written back by the same task, blocks split between threads;
/// identical values at any thread count.
fn column_pass(buf: &mut [Complex64], rows: usize, cols: usize, inv: bool) {
    const W: usize = 8;
    assert_eq!(buf.len(), rows * cols, "a {rows} x {cols} buffer");
    let p = plan(rows, inv);
    let shared = Columns(buf.as_mut_ptr());
    let shared = &shared;
    (0..cols.div_ceil(W)).into_par_iter().for_each(|b| {
        let (c0, w) = (b * W, W.min(cols - b * W));
        let mut block = vec![Complex64::new(0.0, 0.0); rows * w];
        for r in 0..rows {
            for k in 0..w {
                // SAFETY: r * cols + c0 + k < rows * cols; columns c0..c0 + w belong to this
                // task alone.
                block[k * rows + r] = unsafe { *shared.at(r * cols + c0 + k) };
            }
        }
        p.process(&mut block);
        for r in 0..rows {
            for k in 0..w {
                // SAFETY: as above.
                unsafe { *shared.at(r * cols + c0 + k) = block[k * rows + r] };
            }
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data(rows: usize, cols: usize, zero_outside: std::ops::Range<usize>) -> Vec<f64> {
        (0..rows * cols)
            .map(|q| {
                if zero_outside.contains(&(q / cols)) {
                    ((q * 7919) % 1009) as f64 / 1009.0 - 0.5
                } else {
                    0.0
                }
            })
            .collect()
    }

    /// The DFT by its definition, for a small array.
    fn naive(x: &[f64], rows: usize, cols: usize) -> Vec<Complex64> {
        let tau = 2.0 * std::f64::consts::PI;
        (0..rows * cols)
            .map(|q| {
                let (k, l) = (q / cols, q % cols);
                (0..rows * cols).fold(Complex64::new(0.0, 0.0), |acc, p| {
                    let (i, j) = (p / cols, p % cols);
                    let ph = -tau * ((k * i) as f64 / rows as f64 + (l * j) as f64 / cols as f64);
                    acc + Complex64::from_polar(x[p], ph)
                })
            })
            .collect()
    }

    #[test]
    fn the_2d_transforms_match_the_definition_and_each_other() {
        for (rows, cols) in [(6, 10), (9, 7), (12, 9), (1, 5)] {
            let x = data(rows, cols, 1..rows.max(2) - 1);
            let want = naive(&x, rows, cols);
            let mut full = complex(&x);
            forward_2d(&mut full, rows, cols);
            let nz = 1..rows.max(2) - 1;
            let half = forward_2d_real(&x, rows, cols, nz.clone());
            let mut pruned = complex(&x);
            forward_2d_rows(&mut pruned, rows, cols, nz);
            let h = cols / 2 + 1;
            for q in 0..rows * cols {
                assert!((full[q] - want[q]).norm() < 1e-12, "{rows} x {cols} at {q}");
                assert!((pruned[q] - want[q]).norm() < 1e-12);
                if q % cols < h {
                    assert!((half[(q / cols) * h + q % cols] - want[q]).norm() < 1e-12);
                }
            }
            // Back: the kept rows of the inverse are the input rows.
            let mut spec = half.clone();
            let keep = rows / 3..rows;
            let back = inverse_2d_real(&mut spec, rows, cols, keep.clone());
            let mut cback = full.clone();
            inverse_2d_rows(&mut cback, rows, cols, keep.clone());
            for (t, r) in keep.enumerate() {
                for c in 0..cols {
                    assert!((back[t * cols + c] - x[r * cols + c]).abs() < 1e-13);
                    assert!((cback[r * cols + c].re - x[r * cols + c]).abs() < 1e-13);
                }
            }
        }
    }

    #[test]
    fn the_2d_transforms_do_not_depend_on_the_thread_count() {
        let (rows, cols) = (96, 160);
        let x = data(rows, cols, 0..rows);
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| {
                    let mut a = complex(&x);
                    forward_2d(&mut a, rows, cols);
                    (a, forward_2d_real(&x, rows, cols, 0..rows))
                })
        };
        let (one, two) = (run(1), run(2));
        assert!(one
            .0
            .iter()
            .zip(&two.0)
            .all(|(a, b)| a.re.to_bits() == b.re.to_bits() && a.im.to_bits() == b.im.to_bits()));
        assert!(one
            .1
            .iter()
            .zip(&two.1)
            .all(|(a, b)| a.re.to_bits() == b.re.to_bits() && a.im.to_bits() == b.im.to_bits()));
    }
}
