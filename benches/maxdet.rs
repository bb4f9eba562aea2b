//! Exhaustive maximal-determinant search (issue 3). Figures in docs/performance.md.
//!
//! Run: `cargo bench --bench maxdet`

use criterion::{criterion_group, criterion_main, Criterion};
use std::time::Duration;
use umbra::maxdet::{search, SearchOptions};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("maxdet_search");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(10));
    for n in [24usize, 28] {
        g.bench_function(format!("n={n}"), |b| {
            b.iter(|| search(&SearchOptions::new(n), &|_, _| {}).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
