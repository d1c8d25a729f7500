//! One simulation step of every sim guide of the full demo (12,000 guides ×
//! 32 points, 13 layers) during a head shake, with the head and body colliders.
//!   cargo bench -p tuft-core --bench sim
use criterion::{criterion_group, criterion_main, Criterion};
use tuft_core::demo::{generate, DemoParams};
use tuft_core::progress::NoProgress;
use tuft_core::sim::motion::MotionKind;
use tuft_core::sim::GroomSim;
use tuft_core::sim::SimParams;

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
        .map(|l| tuft_core::sim::motion::root_frames(&head, &l.roots))
        .collect();
    g.bench_function("step_full_demo_no_colliders", |b| {
        b.iter(|| {
            for (l, f) in sim.layers.iter_mut().zip(&frames) {
                l.sim.step(1.0 / 60.0, f, &[]).expect("step");
            }
        })
    });
    g.finish();
    post_frame(c, &groom);
}

/// The post-simulation mover on one simulated frame of the full demo (5 %
/// style guides): the identity (no sculpt), a local sculpt (30 neighbouring
/// style guides of the largest layer), and every style guide sculpted.
fn post_frame(c: &mut Criterion, groom: &tuft_core::Groom) {
    use tuft_core::sim::{post_sim_frame, SimTimeline};
    use tuft_core::style_mover::{Mode, MoverOptions, StyleMover};
    let style = tuft_core::style_guides::select_style_guides(groom, 5.0, 1).expect("style guides");
    let sim = GroomSim::new(groom, SimParams::default()).expect("sim");
    let mut t = SimTimeline::new(sim, MotionKind::HeadTurn, 24.0, 48).expect("timeline");
    t.seek(20).expect("seek");
    let (head, body) = t.transforms();
    let big = (0..groom.layers.len())
        .filter(|&l| !style[l].is_empty())
        .max_by_key(|&l| groom.layers[l].curves.len())
        .expect("a layer");
    let lift = |m: &mut StyleMover, l: usize, k: usize| {
        let lm = m.layer_mut(l).expect("layer");
        let r = lm.rest(k).to_vec();
        let n = r.len();
        let p: Vec<f32> = r
            .iter()
            .enumerate()
            .flat_map(|(i, q)| {
                [
                    q.x as f32,
                    (q.y + 0.02 * i as f64 / n as f64) as f32,
                    q.z as f32,
                ]
            })
            .collect();
        lm.set_sculpt(k, &p).expect("sculpt");
    };
    let mover = || {
        StyleMover::new(
            groom,
            &style,
            MoverOptions {
                mode: Mode::Post,
                ..Default::default()
            },
            &mut NoProgress,
        )
        .expect("mover")
    };
    let none = mover();
    let mut local = mover();
    {
        let lm = local.layer(big).expect("layer");
        let r0 = lm.rest(0)[0];
        let mut near: Vec<usize> = (0..lm.style_count()).collect();
        near.sort_by(|&a, &b| {
            lm.rest(a)[0]
                .distance(r0)
                .total_cmp(&lm.rest(b)[0].distance(r0))
        });
        for k in near.into_iter().take(30) {
            lift(&mut local, big, k);
        }
    }
    let mut all = mover();
    for l in 0..groom.layers.len() {
        if let Ok(lm) = all.layer(l) {
            for k in 0..lm.style_count() {
                lift(&mut all, l, k);
            }
        }
    }
    let mut out: Vec<Vec<f32>> = groom
        .layers
        .iter()
        .map(|l| l.curves.points().to_vec())
        .collect();
    let mut g = c.benchmark_group("post_sim_frame");
    g.sample_size(20);
    for (name, mut m) in [
        ("none", none),
        ("local_30_style_guides", local),
        ("every_style_guide", all),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                post_sim_frame(t.sim(), &mut m, groom, &head, &body, &mut out).expect("post frame")
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
