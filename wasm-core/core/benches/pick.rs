//! Picking the curve under the cursor on the full demo: 12,000 sim guides,
//! 602 style guides and 2,000,000 render hairs, seen as the app first shows
//! them (1280 × 800, 35° lens, 8 px radius), cursors on random sim guides.
//! The reference is the same pick by a scan of every drawn segment.
//!   cargo bench -p tuft-core --bench pick
use criterion::{criterion_group, criterion_main, Criterion};
use glam::Vec3;
use std::time::Instant;
use tuft_core::demo::{generate, DemoParams};
use tuft_core::pick::{PickRequest, PickScene, PickView};
use tuft_core::progress::NoProgress;

fn bench(c: &mut Criterion) {
    let groom = generate(&DemoParams::default(), &mut NoProgress).expect("demo");
    let hairs =
        tuft_core::render_hairs::build(&groom, 2_000_000, 1, &mut NoProgress).expect("hairs");
    let style = tuft_core::style_guides::select_style_guides(&groom, 5.0, 1).expect("style guides");
    let t0 = Instant::now();
    let mut scene = PickScene::new(&groom, &hairs).expect("scene");
    eprintln!("pick scene for {} render hairs built in {:.0} ms; (clusters, hairs, guide entries) = {:?}, scalp triangles {}", hairs.len(), t0.elapsed().as_secs_f64() * 1e3, scene.cluster_stats(), groom.scalp.triangles().len());
    for (l, s) in style.iter().enumerate() {
        let c = &groom.layers[l].curves;
        let per = c.max_points();
        let pts: Vec<f32> = s
            .iter()
            .flat_map(|&g| {
                let o = c.offsets()[g as usize] as usize;
                c.points()[3 * o..3 * (o + per)].to_vec()
            })
            .collect();
        scene.set_style(l, s.len(), &pts).expect("style");
    }
    // The app's first view: from (1.2, 0.9, 2.6) towards the groom's bounding sphere.
    let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for p in groom.scalp.positions().chunks_exact(3) {
        lo = lo.min(Vec3::from_slice(p));
        hi = hi.max(Vec3::from_slice(p));
    }
    let centre = 0.5 * (lo + hi);
    let radius = 0.5 * (hi - lo).length() * 1.3;
    let fov = 35f32.to_radians();
    let dist = radius / (fov / 2.0).sin() * 1.05;
    let eye = centre + Vec3::new(1.2, 0.9, 2.6).normalize() * dist;
    let (w, h) = (1280.0, 800.0);
    let view = PickView {
        view_proj: PickView::look_at(eye, centre, fov, w / h, dist / 100.0, dist * 10.0),
        width: w,
        height: h,
    };
    // Cursors: the middle point of every 97th sim guide of every layer, on screen.
    let mut cursors = Vec::new();
    for l in &groom.layers {
        for g in (0..l.curves.len()).step_by(97) {
            let p = l.curves.point(g, l.curves.curve_len(g) / 2).as_vec3();
            let q = view.view_proj * p.extend(1.0);
            let (x, y) = ((q.x / q.w + 1.0) * 0.5 * w, (1.0 - q.y / q.w) * 0.5 * h);
            if q.w > 0.0 && (0.0..w).contains(&x) && (0.0..h).contains(&y) {
                cursors.push((x, y));
            }
        }
    }
    let n = groom.layers.len();
    let counts: Vec<u32> = (0..n)
        .map(|l| hairs.layer_start[l + 1] - hairs.layer_start[l])
        .collect();
    let guides = PickRequest {
        x: 0.0,
        y: 0.0,
        radius: 8.0,
        scalp_occludes: true,
        pickable: vec![[false, true, true]; n],
        hairs_drawn: counts.clone(),
        points_per_hair: 16,
    };
    let everything = PickRequest {
        pickable: vec![[true; 3]; n],
        ..guides.clone()
    };
    let quarter = PickRequest {
        hairs_drawn: counts.iter().map(|&c| c.div_ceil(4)).collect(),
        ..everything.clone()
    };
    for (name, req) in [("guides", &guides), ("all_2M_hairs", &everything)] {
        let mut tot = tuft_core::pick::PickStats::default();
        for &(x, y) in cursors.iter().take(20) {
            let (_, s) = scene
                .pick(
                    &view,
                    &PickRequest {
                        x,
                        y,
                        ..req.clone()
                    },
                )
                .expect("pick");
            tot.segments += s.segments;
            tot.hair_chunks += s.hair_chunks;
            tot.candidates += s.candidates;
            tot.rays += s.rays;
            tot.nodes += s.nodes;
        }
        eprintln!("{name}, per pick: {} segments measured, {} hair chunks evaluated, {} curves within the radius, {} occlusion rays, {} nodes", tot.segments / 20, tot.hair_chunks / 20, tot.candidates / 20, tot.rays / 20, tot.nodes / 20);
    }
    for (name, req) in [("all_2M_hairs", &everything), ("quarter", &quarter)] {
        let mut t: Vec<(f64, bool)> = cursors
            .iter()
            .take(60)
            .map(|&(x, y)| {
                let t0 = Instant::now();
                let (_, s) = scene
                    .pick(
                        &view,
                        &PickRequest {
                            x,
                            y,
                            ..req.clone()
                        },
                    )
                    .expect("pick");
                let ms = t0.elapsed().as_secs_f64() * 1e3;
                if ms > 10.0 && std::env::var("PICK_SLOW").is_ok() {
                    eprintln!("  slow pick at ({x:.0}, {y:.0}): {ms:.1} ms, {s:?}");
                }
                (ms, s.searched_radius)
            })
            .collect();
        t.sort_by(|a, b| a.0.total_cmp(&b.0));
        let fell: Vec<f64> = t.iter().filter(|x| x.1).map(|x| x.0).collect();
        eprintln!("{name}: median {:.2} ms, 90th {:.2} ms, max {:.2} ms; {} of {} searched the radius ({:?} ms)", t[t.len() / 2].0, t[t.len() * 9 / 10].0, t[t.len() - 1].0, fell.len(), t.len(), fell);
    }
    let mut g = c.benchmark_group("pick");
    g.sample_size(20);
    for (name, req) in [
        ("guides", &guides),
        ("all_2M_hairs", &everything),
        ("quarter_of_the_hairs", &quarter),
    ] {
        scene.pick(&view, req).expect("warm");
        let mut i = 0usize;
        g.bench_function(name, |b| {
            b.iter(|| {
                i += 1;
                let (x, y) = cursors[i % cursors.len()];
                scene
                    .pick(
                        &view,
                        &PickRequest {
                            x,
                            y,
                            ..req.clone()
                        },
                    )
                    .expect("pick")
            })
        });
    }
    // An edit (every sim guide of the largest layer moved), then a pick with every hair pickable.
    let big = (0..n)
        .max_by_key(|&l| groom.layers[l].curves.len())
        .expect("a layer");
    let shifted: Vec<f32> = groom.layers[big]
        .curves
        .points()
        .iter()
        .enumerate()
        .map(|(i, &v)| if i % 3 == 0 { v + 1e-3 } else { v })
        .collect();
    let mut i = 0usize;
    g.bench_function("edit_then_pick_all_2M_hairs", |b| {
        b.iter(|| {
            i += 1;
            scene.set_points(big, &shifted).expect("points");
            let (x, y) = cursors[i % cursors.len()];
            scene
                .pick(
                    &view,
                    &PickRequest {
                        x,
                        y,
                        ..everything.clone()
                    },
                )
                .expect("pick")
        })
    });
    g.finish();
    // The reference, a few times each (a scan of 2M hairs takes seconds).
    for (name, req, reps) in [("guides", &guides, 20), ("all_2M_hairs", &everything, 3)] {
        let mut ms = 0.0;
        let mut agree = 0;
        for &(x, y) in cursors.iter().take(reps) {
            let r = PickRequest {
                x,
                y,
                ..req.clone()
            };
            let t = Instant::now();
            let (a, _) = scene.pick_scan(&view, &r).expect("scan");
            ms += t.elapsed().as_secs_f64() * 1e3;
            let (b, _) = scene.pick(&view, &r).expect("pick");
            agree += usize::from(
                a.map(|h| (h.kind, h.layer, h.index)) == b.map(|h| (h.kind, h.layer, h.index)),
            );
        }
        eprintln!(
            "reference scan, {name}: {:.1} ms per pick ({agree}/{reps} picks agree with the BVH)",
            ms / reps as f64
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
