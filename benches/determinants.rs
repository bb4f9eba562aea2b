//! Exact circulant determinants: multimodular vs Bareiss vs closed form, on the
//! Paley (quadratic residues plus 0) circulants. Figures in docs/performance.md.
//!
//! Run: `cargo bench --bench determinants`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;
use std::time::Duration;
use umbra::exact::det::{Bareiss, CirculantDet, ClosedForm, Multimodular};
use umbra::families::Family;

fn paley_row(n: u64) -> Vec<i64> {
    Family::PaleyZero
        .construct(n)
        .expect("prime = 3 mod 4")
        .seq
        .iter()
        .map(|&x| x as i64)
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("circulant_det");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    for n in [103u64, 199, 499, 2003, 10007] {
        let row = paley_row(n);
        g.bench_with_input(BenchmarkId::new("multimodular", n), &row, |b, r| {
            b.iter(|| Multimodular.det(black_box(r)))
        });
        g.bench_with_input(BenchmarkId::new("closed_form", n), &row, |b, r| {
            b.iter(|| ClosedForm.det(black_box(r)))
        });
        if n <= 199 {
            g.bench_with_input(BenchmarkId::new("bareiss", n), &row, |b, r| {
                b.iter(|| Bareiss.det(black_box(r)))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
