//! Blind deconvolution target (issue 24): Algorithm 1 with 100 frames of 128 x 128 (a 65 x 65
//! scene, a 64 x 64 occluder) in under 1 s on 2 cores; the thesis reports "a few minutes on a
//! laptop" for 100 frames (4.5.5). Also the inversion (4.3) of a 100-frame video of a 32 x 32
//! scene.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;
use umbra::nlos::blind::estimate::{colour_frames, estimate, FrameKind, Readings};
use umbra::nlos::blind::model::{mean_subtracted, Image, Motion, Simulation, SnrOn};
use umbra::nlos::blind::reconstruct::Inversion;

fn video(scene: usize, occluder: usize, frames: usize) -> umbra::nlos::blind::model::Simulated {
    Simulation {
        scene,
        occluder,
        open: 0.5,
        correlation_rounds: 10,
        frames,
        channels: 1,
        motion: Motion::Lights { per_frame: 2 },
        snr_db: Some(25.0),
        snr_on: SnrOn::Difference,
        effects: Default::default(),
        seed: 1,
    }
    .run()
    .unwrap()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("blind");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(5));
    let sim = video(65, 64, 101);
    let frames = colour_frames(&sim.video, FrameKind::Difference).unwrap();
    g.bench_function("algorithm1_100_frames_128x128", |b| {
        b.iter(|| estimate(black_box(&frames), 100, &Readings::default(), 0, |_, _| {}).unwrap())
    });
    let small = video(32, 32, 100);
    let y: Vec<Image> = mean_subtracted(&small.video.iter().map(|f| f[0].clone()).collect::<Vec<_>>());
    g.bench_function("reconstruct_100_frames_scene32_occluder32", |b| {
        b.iter(|| {
            let inv = Inversion::new(&small.occluder, 32, 63, 63).unwrap();
            inv.solve(black_box(&y), 1.0).unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
