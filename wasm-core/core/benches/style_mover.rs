//! Native figures beside bench/style-mover.mjs: k-means for all layers, mover
//! set-up, a full update (every style guide moved) and a 30-guide brush step,
//! on the full demo at 5 % style guides; the scalp's floor on a full update
//! and on a comb step from the front.
//!   cargo bench -p tuft-core --bench style_mover
use criterion::{criterion_group, criterion_main, Criterion};
use glam::DVec2;
use glam::{DMat3, DVec3};
use tuft_core::brush::{Brush, BrushKind, ScreenView};
use tuft_core::demo::{generate, DemoParams};
use tuft_core::progress::NoProgress;
use tuft_core::style_guides::select_style_guides;
use tuft_core::style_mover::{MoverOptions, StyleMover};

fn rotated(points: &[DVec3], a: f64) -> Vec<f32> {
    let r = DMat3::from_rotation_y(a);
    points
        .iter()
        .flat_map(|p| {
            let q = points[0] + r * (*p - points[0]);
            [q.x as f32, q.y as f32, q.z as f32]
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let groom = generate(&DemoParams::default(), &mut NoProgress).expect("demo");
    let style = select_style_guides(&groom, 5.0, 1).expect("style guides");
    let mut g = c.benchmark_group("style_mover");
    g.sample_size(10);
    g.bench_function("kmeans_all_layers_5pct", |b| {
        b.iter(|| select_style_guides(&groom, 5.0, 1).expect("k-means"))
    });
    g.bench_function("setup", |b| {
        b.iter(|| {
            StyleMover::new(&groom, &style, MoverOptions::default(), &mut NoProgress)
                .expect("mover")
        })
    });
    let mut mover =
        StyleMover::new(&groom, &style, MoverOptions::default(), &mut NoProgress).expect("mover");
    let mut outs: Vec<Vec<f32>> = groom
        .layers
        .iter()
        .map(|l| l.curves.points().to_vec())
        .collect();
    g.bench_function("full_update_all_style_guides", |b| {
        b.iter(|| {
            for (l, layer) in groom.layers.iter().enumerate() {
                let Some(lm) = mover.layers[l].as_mut() else {
                    continue;
                };
                let n = lm.style_count();
                let pts: Vec<f32> = (0..n).flat_map(|k| rotated(lm.rest(k), 0.3)).collect();
                lm.set_sculpts(&(0..n as u32).collect::<Vec<_>>(), &pts)
                    .expect("sculpt");
                lm.apply(layer.curves.offsets(), layer.curves.points(), &mut outs[l])
                    .expect("apply");
            }
        })
    });
    g.bench_function("full_update_all_style_guides_with_floor", |b| {
        b.iter(|| {
            for (l, layer) in groom.layers.iter().enumerate() {
                let Some(lm) = mover.layers[l].as_mut() else {
                    continue;
                };
                let n = lm.style_count();
                let pts: Vec<f32> = (0..n).flat_map(|k| rotated(lm.rest(k), 0.3)).collect();
                lm.set_sculpts(&(0..n as u32).collect::<Vec<_>>(), &pts)
                    .expect("sculpt");
                mover
                    .apply(
                        l,
                        layer.curves.offsets(),
                        layer.curves.points(),
                        &mut outs[l],
                    )
                    .expect("apply");
            }
        })
    });
    // A comb step from the front (radius 100 px, 800 × 600), every layer,
    // with and without the scalp as its floor (the sculpts reset between).
    let (lo, hi) = groom.scalp.bounds();
    let (c, r) = ((lo + hi) * 0.5, lo.distance(hi));
    let view = ScreenView::look_at(
        c + DVec3::new(0.0, 0.3, 1.0).normalize() * 1.6 * r,
        c,
        35.0,
        (800.0, 600.0),
        (0.01 * r, 10.0 * r),
    );
    let at = view
        .project(c + DVec3::new(0.0, 0.3, 1.0).normalize() * 0.4 * r)
        .expect("front")
        .0;
    let comb = |stroke: u64| Brush {
        kind: BrushKind::Comb,
        center: at,
        delta: DVec2::new(8.0, 2.0),
        radius: 100.0,
        strength: 0.7,
        falloff: 0.5,
        bend: 0.3,
        ignore_radius: false,
        symmetry: false,
        lie_flat: false,
        drag: false,
        stroke,
    };
    let floor = tuft_core::floor::Floor::for_groom(&groom);
    for (name, with) in [
        ("comb_step_front_no_floor", false),
        ("comb_step_front_with_floor", true),
    ] {
        let mut stroke = 0;
        g.bench_function(name, |b| {
            b.iter(|| {
                stroke += 1;
                for l in 0..groom.layers.len() {
                    let Some(lm) = mover.layers[l].as_mut() else {
                        continue;
                    };
                    if stroke % 8 == 0 {
                        lm.reset_sculpt();
                    }
                    let all: Vec<u32> = (0..lm.style_count() as u32).collect();
                    tuft_core::brush::sculpt(
                        &groom,
                        l,
                        lm,
                        &all,
                        &view,
                        &comb(stroke / 8),
                        with.then_some(&floor),
                    )
                    .expect("brush");
                }
            })
        });
    }
    let back = groom
        .layers
        .iter()
        .position(|l| l.name == "back")
        .expect("back layer");
    let lm = mover.layers[back].as_mut().expect("back mover");
    let c0 = lm.rest(0)[0];
    let mut near: Vec<(f64, u32)> = (0..lm.style_count())
        .map(|k| (lm.rest(k)[0].distance_squared(c0), k as u32))
        .collect();
    near.sort_by(|a, b| a.0.total_cmp(&b.0));
    let near: Vec<u32> = near.iter().take(30).map(|x| x.1).collect();
    let layer = &groom.layers[back];
    g.bench_function("brush_step_30_style_guides", |b| {
        b.iter(|| {
            let pts: Vec<f32> = near
                .iter()
                .flat_map(|&k| rotated(lm.rest(k as usize), 0.2))
                .collect();
            let rows = lm.set_sculpts(&near, &pts).expect("sculpt");
            lm.apply_rows(
                layer.curves.offsets(),
                layer.curves.points(),
                &mut outs[back],
                &rows,
            )
            .expect("apply");
        })
    });
    // The same step with the scalp as the floor, as a stroke makes it (each
    // step turned a little further): set in full, then dragged.
    for (name, drag) in [
        ("brush_step_30_style_guides_with_floor", false),
        ("brush_step_30_style_guides_dragged_with_floor", true),
    ] {
        let mut step = 0u32;
        g.bench_function(name, |b| {
            b.iter(|| {
                step += 1;
                let lm = mover.layers[back].as_mut().expect("back mover");
                let a = 0.3 + 0.01 * (step % 20) as f64;
                let pts: Vec<f32> = near
                    .iter()
                    .flat_map(|&k| rotated(lm.rest(k as usize), a))
                    .collect();
                let rows = if drag {
                    lm.drag_sculpts(&near, &pts)
                } else {
                    lm.set_sculpts(&near, &pts)
                }
                .expect("sculpt");
                mover
                    .apply_rows(
                        back,
                        layer.curves.offsets(),
                        layer.curves.points(),
                        &mut outs[back],
                        &rows,
                    )
                    .expect("apply");
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
