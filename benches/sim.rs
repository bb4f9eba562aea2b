//! Simulator targets (issue 6): 1D circulant simulate + reconstruct at n ~ 10^6 under 1 s;
//! a 512 x 512 2D circulant scene under 2 s; the separable 2D reconstruction at 64 x 64 at
//! least 50 times faster than the dense tensor path; (issue 15) a 2D linear convolution of a
//! 512 x 512 scene with a 256 x 256 occluder, forward plus adjoint, under 100 ms; and a 2D
//! off-halfway LMMSE reconstruction of a 256 x 256 scene by conjugate gradients under 2 s (its
//! residual and iteration count are printed before the timing).

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{DMatrix, DVector};
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;
use umbra::sim::prior::ScenePrior;
use umbra::sim::reconstruct::Reconstructor;
use umbra::sim::scene::{OccluderSpec, SceneFile};

fn scene(text: &str) -> SceneFile {
    SceneFile::parse(text, Path::new(".")).unwrap()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("sim");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(5));
    let big = scene("[occluder]\nkind = \"family\"\nfamily = \"singer\"\n[scene]\nprior = \"exp-decay\"\nbeta = 0.1\n[noise]\nsnr_db = 10.0\n[run]\nn = 1048575\n");
    g.bench_function("circulant_1d_n1048575_run", |b| {
        b.iter(|| umbra::sim::run::run(black_box(&big)).unwrap())
    });
    let two = scene(
        "[geometry]\ndimension = 2\n[occluder]\nkind = \"random\"\np = 0.5\n[noise]\nsnr_db = 10.0\n[run]\nn = 512\n",
    );
    g.bench_function("circulant_2d_512_run", |b| {
        b.iter(|| umbra::sim::run::run(black_box(&two)).unwrap())
    });
    // Separable (doorway) reconstruction at 64 x 64: Kronecker route against the dense tensor.
    let door = scene("[geometry]\ndimension = 2\n[occluder]\nkind = \"doorway\"\nrepeat = false\n[scene]\nprior = \"exp-decay\"\nbeta = 0.05\n[noise]\nsnr_db = 20.0\n[run]\nn = 64\n");
    let op = umbra::sim::plan::plan(&door).unwrap().build().unwrap();
    let prior = ScenePrior::new(umbra::sim::scene::PriorKind::ExpDecay, Some(0.05), door.theta(), 0.0).unwrap();
    let sigma2 = 1.0 / (64.0 * 64.0);
    let x = prior.sample(64, 1, true, 1, 1);
    let y = op.apply(&x);
    g.bench_function("separable_64_prepare_and_solve", |b| {
        b.iter(|| {
            let r = Reconstructor::new(&op, &prior, sigma2, Some(64)).unwrap();
            r.solve(black_box(&y), 0.0)
        })
    });
    let a = op.to_dense().unwrap();
    let d = prior.spectrum_2d(64);
    // The dense 2D prior covariance, column by column through the 2D FFT.
    let mut q = DMatrix::zeros(4096, 4096);
    for j in 0..4096 {
        let mut e = vec![rustfft::num_complex::Complex64::new(0.0, 0.0); 4096];
        e[j].re = 1.0;
        umbra::fft::forward_2d(&mut e, 64, 64);
        e.iter_mut().zip(&d).for_each(|(z, dk)| *z *= dk);
        umbra::fft::inverse_2d(&mut e, 64, 64);
        q.set_column(j, &DVector::from_iterator(4096, e.iter().map(|z| z.re)));
    }
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    g.bench_function("dense_tensor_64_prepare_and_solve", |b| {
        b.iter(|| {
            let qat = &q * a.transpose();
            let s = &a * &qat + DMatrix::identity(4096, 4096) * sigma2;
            let chol = nalgebra::Cholesky::new(s).unwrap();
            qat * chol.solve(&DVector::from_column_slice(black_box(&y)))
        })
    });
    let (sr, mr) = (512usize, 256usize);
    let mask: Vec<f64> = (0..mr * mr).map(|q| ((q * 7919) % 13 < 6) as u8 as f64).collect();
    let conv = umbra::sim::operator::Operator::Conv2D(
        umbra::sim::operator::Conv2D::new(
            (sr, sr),
            (mr, mr),
            mask,
            umbra::sim::operator::ConvOutput::Full,
            1.0 / (mr * mr) as f64,
        )
        .unwrap(),
    );
    let x: Vec<f64> = (0..sr * sr).map(|q| (q % 17) as f64).collect();
    let yv: Vec<f64> = (0..conv.rows()).map(|q| (q % 11) as f64).collect();
    g.bench_function("conv2d_512_by_256_forward_and_adjoint", |b| {
        b.iter(|| (conv.apply(black_box(&x)), conv.apply_t(black_box(&yv))))
    });
    // Off halfway in 2D: depth 0.4 at n = 320 stretches the scene to 256 x 256 (seen on a
    // 384 x 384 sensor) through a random non-repeating 639 x 639 mask; matrix-free CG.
    let off = SceneFile::builder(OccluderSpec::random(0.5).repeating(false), 320)
        .dimension(2)
        .depth(0.4)
        .snr_db(20.0)
        .build()
        .unwrap();
    let first = umbra::sim::run::run(&off).unwrap();
    let cg = first.report.cg.expect("the off-halfway 2D scene is solved by CG");
    eprintln!(
        "offhalfway_2d_256_cg_run: scene {0} x {0}, {1} CG iterations, relative residual {2:.2e} (tolerance {3:.0e}), converged {4}",
        first.plan.discretisation.grids.n_scene, cg.iterations, cg.relative_residual, cg.tolerance, cg.converged
    );
    assert!(cg.converged && first.plan.discretisation.grids.n_scene == 256);
    g.bench_function("offhalfway_2d_256_cg_run", |b| {
        b.iter(|| umbra::sim::run::run(black_box(&off)).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
