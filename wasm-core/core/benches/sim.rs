//! One simulation step of every sim guide of the full demo (12,000 guides ×
//! 32 points, 13 layers) during a head shake, with the head and body colliders.
//!   cargo bench -p tuft-core --bench sim
use criterion::{criterion_group, criterion_main, Criterion};
use tuft_core::demo::{generate, DemoParams};
use tuft_core::motion::MotionKind;
use tuft_core::progress::NoProgress;
use tuft_core::sim::SimParams;
use tuft_core::simulation::GroomSim;

fn bench(c: &mut Criterion) {
    let groom = generate(&DemoParams::default(), &mut NoProgress).expect("demo");
    let mut sim = GroomSim::new(&groom, SimParams::default()).expect("sim");
    let points: usize = sim
        .layers
        .iter()
        .map(|l| l.sim.offsets().last().copied().unwrap_or(0) as usize)
        .sum();
    eprintln!("sim: {} layers, {points} points", sim.layers.len());
    let mut g = c.benchmark_group("sim");
    g.sample_size(20);
    let mut t = 0.0f32;
    g.bench_function("step_full_demo_shake", |b| {
        b.iter(|| {
            t = (t + 1.0 / 60.0) % MotionKind::Shake.duration();
            sim.step(MotionKind::Shake, t, 1.0 / 60.0).expect("step")
        })
    });
    let (head, _) = sim.transforms(MotionKind::Still, 0.0);
    let frames: Vec<Vec<_>> = sim
        .layers
        .iter()
        .map(|l| tuft_core::motion::root_frames(&head, &l.roots))
        .collect();
    g.bench_function("step_full_demo_no_colliders", |b| {
        b.iter(|| {
            for (l, f) in sim.layers.iter_mut().zip(&frames) {
                l.sim.step(1.0 / 60.0, f, &[]).expect("step");
            }
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
