//! FFT MI of a mask (issue 4) and the dense-against-FFT speedup.
//! Figures in docs/performance.md. Run: `cargo bench --bench info`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;
use std::time::Duration;
use umbra::info::dense::mi_dense;
use umbra::info::mi::mi_circulant;
use umbra::info::model::{Model, Noise, Normalisation, Prior};

fn mask(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| ((i.wrapping_mul(2_654_435_761)) >> 7 & 1) as f64)
        .collect()
}

fn bench(c: &mut Criterion) {
    let m = Model::new(10.0, Noise::new(1.0, 1.0).unwrap(), Prior::Iid, Normalisation::PerPixel).unwrap();
    let mut g = c.benchmark_group("mi_fft");
    g.sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4));
    for n in [1usize << 16, 1 << 20] {
        let a = mask(n);
        g.bench_with_input(BenchmarkId::from_parameter(n), &a, |b, a| {
            b.iter(|| mi_circulant(black_box(a), &m).unwrap())
        });
    }
    g.finish();
    let mut g = c.benchmark_group("mi_dense_vs_fft");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for n in [100usize, 500, 1000, 2000] {
        let a = mask(n);
        g.bench_with_input(BenchmarkId::new("fft", n), &a, |b, a| {
            b.iter(|| mi_circulant(black_box(a), &m).unwrap())
        });
        g.bench_with_input(BenchmarkId::new("dense", n), &a, |b, a| {
            b.iter(|| mi_dense(black_box(a), &m).unwrap())
        });
    }
    g.finish();
    let mut g = c.benchmark_group("limits");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    use umbra::info::limits::*;
    g.bench_function("onoff_per_pixel", |b| {
        b.iter(|| onoff_per_pixel(black_box(0.3), black_box(17.0)))
    });
    g.bench_function("flat_correlated_per_pixel", |b| {
        b.iter(|| flat_correlated_per_pixel(black_box(2.5), black_box(0.1)))
    });
    g.bench_function("onoff_correlated_per_pixel", |b| {
        b.iter(|| onoff_correlated_per_pixel(black_box(2.5), black_box(0.1)))
    });
    g.bench_function("pstar", |b| b.iter(|| pstar(black_box(1.0), black_box(10.0))));
    g.finish();
    // Issue 5 target: `umbra design` at n = 1023 in under 2 s (every candidate, edge included).
    let mut g = c.benchmark_group("design");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(5));
    let model = umbra::design::design_model(100.0, 0.1, 1.0).unwrap();
    let opt = umbra::design::rank::Options::default();
    g.bench_function("rank_n1023", |b| {
        b.iter(|| umbra::design::rank::rank(black_box(1023), &model, &opt).unwrap())
    });
    // Toeplitz SVD (issue 5): one n = 512 singular value decomposition.
    let t = umbra::info::toeplitz::toeplitz_from_symbol(&[(0, 1.0), (1, 1.0), (2, 1.0), (4, 1.0)], 512).unwrap();
    g.bench_function("toeplitz_svd_n512", |b| {
        b.iter(|| umbra::info::toeplitz::singular_values(black_box(&t)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
