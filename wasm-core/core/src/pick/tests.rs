use super::*;
use crate::progress::NoProgress;
use crate::rng::Rng;
use glam::{Mat3, Quat};

fn demo() -> (Groom, RenderHairs) {
    let g = crate::demo::small(0.03);
    let rh = crate::render_hairs::build(&g, 30_000, 5, &mut NoProgress).unwrap();
    (g, rh)
}

/// The groom's bounding box (every sim-guide point and the scalp).
fn groom_box(g: &Groom) -> Aabb {
    let mut b = Aabb::EMPTY;
    for p in g.scalp.positions().chunks_exact(3) {
        b.grow(Vec3::from_slice(p));
    }
    for l in &g.layers {
        for p in l.curves.points().chunks_exact(3) {
            b.grow(Vec3::from_slice(p));
        }
    }
    b
}

fn view_around(b: &Aabb, yaw: f32, pitch: f32, zoom: f32) -> PickView {
    let c = b.centre();
    let r = (b.max - b.min).length() * 0.5;
    let dir = Vec3::new(
        yaw.sin() * pitch.cos(),
        pitch.sin(),
        yaw.cos() * pitch.cos(),
    );
    let eye = c + dir * r * 2.2 * zoom;
    let (w, h) = (640.0, 480.0);
    PickView {
        view_proj: PickView::look_at(eye, c, 0.8, w / h, 0.01 * r, 20.0 * r),
        width: w,
        height: h,
    }
}

fn everything(s: &PickScene, rh: &RenderHairs) -> PickRequest {
    let n = s.layer_count();
    PickRequest {
        x: 0.0,
        y: 0.0,
        radius: 8.0,
        scalp_occludes: true,
        pickable: vec![[true; 3]; n],
        hairs_drawn: (0..n)
            .map(|l| rh.layer_start[l + 1] - rh.layer_start[l])
            .collect(),
        points_per_hair: 16,
    }
}

/// Style guides: every 20th sim guide of each layer, as drawn.
fn add_style(s: &mut PickScene, g: &Groom) {
    for (li, l) in g.layers.iter().enumerate() {
        let per = l.curves.curve_len(0);
        let picks: Vec<usize> = (0..l.curves.len())
            .step_by(20)
            .filter(|&c| l.curves.curve_len(c) == per)
            .collect();
        let mut pts = Vec::new();
        for &c in &picks {
            let o = l.curves.offsets()[c] as usize;
            pts.extend_from_slice(&l.curves.points()[3 * o..3 * (o + per)]);
        }
        s.set_style(li, picks.len(), &pts).unwrap();
    }
}

/// Cursors: projections of random curve points (so there is something to
/// hit) and random pixels.
fn cursors(view: &PickView, g: &Groom, n: usize, seed: u64) -> Vec<(f32, f32)> {
    let mut r = Rng::new(seed);
    let mut out = Vec::new();
    while out.len() < n {
        if out.len() % 3 == 2 {
            out.push((
                (r.uniform() * view.width as f64) as f32,
                (r.uniform() * view.height as f64) as f32,
            ));
            continue;
        }
        let l = &g.layers[(r.uniform() * g.layers.len() as f64) as usize % g.layers.len()];
        if l.curves.is_empty() {
            continue;
        }
        let c = (r.uniform() * l.curves.len() as f64) as usize % l.curves.len();
        let i = (r.uniform() * l.curves.curve_len(c) as f64) as usize % l.curves.curve_len(c);
        let p = l.curves.point(c, i).as_vec3();
        let q = view.view_proj * p.extend(1.0);
        if q.w <= 0.0 {
            continue;
        }
        let sx = (q.x / q.w + 1.0) * 0.5 * view.width + (r.uniform() as f32 - 0.5) * 6.0;
        let sy = (1.0 - q.y / q.w) * 0.5 * view.height + (r.uniform() as f32 - 0.5) * 6.0;
        out.push((sx, sy));
    }
    out
}

fn same(a: Option<PickHit>, b: Option<PickHit>) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => {
            a.kind == b.kind && a.layer == b.layer && a.index == b.index && a.distance == b.distance
        }
        _ => false,
    }
}

fn assert_bvh_equals_scan(
    s: &mut PickScene,
    g: &Groom,
    req: &PickRequest,
    views: &[PickView],
    per_view: usize,
) -> [usize; 3] {
    let mut kinds = [0usize; 3];
    for (vi, view) in views.iter().enumerate() {
        for (x, y) in cursors(view, g, per_view, 11 + vi as u64) {
            let r = PickRequest {
                x,
                y,
                ..req.clone()
            };
            let (fast, stats) = s.pick(view, &r).unwrap();
            let (slow, scan) = s.pick_scan(view, &r).unwrap();
            assert!(
                same(fast, slow),
                "view {vi} at ({x}, {y}): BVH {fast:?} vs scan {slow:?}"
            );
            assert!(
                stats.segments <= scan.segments,
                "view {vi} at ({x}, {y}): the BVH measured more segments than the scan"
            );
            if let Some(h) = fast {
                kinds[h.kind as usize] += 1;
                assert!(h.distance <= r.radius);
            }
        }
    }
    kinds
}

#[test]
fn the_bvh_picks_exactly_what_a_scan_of_every_segment_picks() {
    let (g, rh) = demo();
    let mut s = PickScene::new(&g, &rh).unwrap();
    add_style(&mut s, &g);
    let b = groom_box(&g);
    let views: Vec<PickView> = [
        (0.0, 0.1, 1.0),
        (1.7, 0.3, 0.8),
        (3.1, -0.2, 1.2),
        (4.4, 0.9, 0.5),
        (0.6, 0.0, 0.3),
    ]
    .iter()
    .map(|&(y, p, z)| view_around(&b, y, p, z))
    .collect();
    let req = everything(&s, &rh);
    let kinds = assert_bvh_equals_scan(&mut s, &g, &req, &views, 40);
    // Every kind was picked somewhere (the test is not vacuous): style guides
    // coincide with their sources, so they are checked alone as well.
    assert!(kinds[0] > 0 && kinds[1] > 0, "{kinds:?}");
    let style_only = PickRequest {
        pickable: vec![[false, false, true]; s.layer_count()],
        ..req.clone()
    };
    let kinds = assert_bvh_equals_scan(&mut s, &g, &style_only, &views, 40);
    assert!(kinds[2] > 0, "{kinds:?}");
    // Level of detail: a quarter of the hairs, 5 points each; no occlusion.
    let lod = PickRequest {
        hairs_drawn: req.hairs_drawn.iter().map(|&n| n.div_ceil(4)).collect(),
        points_per_hair: 5,
        scalp_occludes: false,
        ..req.clone()
    };
    assert_bvh_equals_scan(&mut s, &g, &lod, &views[..3], 30);
}

#[test]
fn after_edits_and_a_posed_scalp_the_refitted_bvh_still_equals_the_scan() {
    let (g, rh) = demo();
    let mut s = PickScene::new(&g, &rh).unwrap();
    add_style(&mut s, &g);
    let b = groom_box(&g);
    let req = everything(&s, &rh);
    let views = [
        view_around(&b, 0.4, 0.2, 0.9),
        view_around(&b, 2.5, 0.5, 0.7),
    ];
    // Warm the boxes, then move things.
    s.pick(&views[0], &req).unwrap();
    let mut g2 = g.clone();
    // Swing every other sim guide of layer 0 about its root (a comb); the
    // rest of the groom is untouched.
    let l = &mut g2.layers[0];
    let rows: Vec<u32> = (0..l.curves.len() as u32).step_by(2).collect();
    let mut pts = Vec::new();
    for &c in &rows {
        let root = l.curves.root(c as usize).as_vec3();
        let rot = Mat3::from_axis_angle(Vec3::new(0.3, 1.0, 0.2).normalize(), 0.8);
        for i in 0..l.curves.curve_len(c as usize) {
            let p = root + rot * (l.curves.point(c as usize, i).as_vec3() - root);
            pts.extend([p.x, p.y, p.z]);
        }
    }
    s.set_rows(0, &rows, &pts).unwrap();
    // Shift a whole layer's points (a post-simulation frame).
    let li = g.layers.len() - 1;
    let moved: Vec<f32> = g.layers[li]
        .curves
        .points()
        .iter()
        .enumerate()
        .map(|(i, &v)| if i % 3 == 1 { v + 0.01 } else { v })
        .collect();
    s.set_points(li, &moved).unwrap();
    // Pose the scalp: a small rotation of every vertex (and its normal).
    let q = Quat::from_axis_angle(Vec3::Y, 0.05);
    let pos: Vec<f32> = g
        .scalp
        .positions()
        .chunks_exact(3)
        .flat_map(|p| (q * Vec3::from_slice(p)).to_array())
        .collect();
    let nor: Vec<f32> = g
        .scalp
        .vertex_normals_f32()
        .chunks_exact(3)
        .flat_map(|p| (q * Vec3::from_slice(p)).to_array())
        .collect();
    s.set_scalp(&pos, &nor).unwrap();
    assert_bvh_equals_scan(&mut s, &g2, &req, &views, 40);
}

#[test]
fn every_render_hair_chunk_lies_in_its_cluster_box_and_matches_the_cpu_expansion() {
    let (g, rh) = demo();
    let mut s = PickScene::new(&g, &rh).unwrap();
    let b = groom_box(&g);
    let req = everything(&s, &rh);
    s.pick(&view_around(&b, 0.0, 0.0, 1.0), &req).unwrap();
    let p = 16u32;
    // The CPU expansion (f64, render_hairs::expand) is the independent reference.
    let expanded = crate::render_hairs::expand(&g, &rh, p as usize).unwrap();
    let mut worst = 0.0f32;
    let mut pts = Vec::new();
    for (li, l) in s.layers.iter().enumerate() {
        let hairs = &l.hairs;
        for (ci, c) in hairs.clusters.iter().enumerate() {
            for chunk in 0..HAIR_CHUNKS {
                let bx = hairs.chunk_box((ci * HAIR_CHUNKS + chunk) as u32, &s.scalp);
                let (j0, j1) = chunk_segments(chunk, p);
                for pos in c.start..c.end {
                    let h = hairs.order[pos as usize];
                    pts.clear();
                    hairs.points(pos, j0, j1, p, l, &s.scalp, &mut pts);
                    for (j, q) in (j0..=j1).zip(&pts) {
                        assert!(
                            bx.contains(*q),
                            "layer {li} hair {h} point {j}: {q} outside {bx:?}"
                        );
                        let e = &expanded[li];
                        let o = 3 * (h as usize * p as usize + j as usize);
                        let r = Vec3::from_slice(&e.points()[o..o + 3]);
                        worst = worst.max(r.distance(*q));
                    }
                }
            }
        }
    }
    assert!(
        worst < 1e-4,
        "f32 hair points vs the f64 expansion: {worst}"
    );
}

#[test]
fn only_pickable_kinds_are_picked_and_the_scalp_hides_what_is_behind_it() {
    let (g, rh) = demo();
    let mut s = PickScene::new(&g, &rh).unwrap();
    add_style(&mut s, &g);
    let b = groom_box(&g);
    let view = view_around(&b, 0.3, 0.2, 1.0);
    let all = everything(&s, &rh);
    let mut occlusion_mattered = 0;
    for (x, y) in cursors(&view, &g, 60, 3) {
        for kind in CurveKind::ALL {
            let mut only = PickRequest {
                x,
                y,
                ..all.clone()
            };
            only.pickable
                .iter_mut()
                .for_each(|f| *f = std::array::from_fn(|k| k == kind as usize));
            if let (Some(h), _) = s.pick(&view, &only).unwrap() {
                assert_eq!(h.kind, kind);
            }
        }
        let mut none = PickRequest {
            x,
            y,
            ..all.clone()
        };
        none.pickable.iter_mut().for_each(|f| *f = [false; 3]);
        assert_eq!(s.pick(&view, &none).unwrap().0, None);
        let shown = s
            .pick(
                &view,
                &PickRequest {
                    x,
                    y,
                    ..all.clone()
                },
            )
            .unwrap()
            .0;
        let through = s
            .pick(
                &view,
                &PickRequest {
                    x,
                    y,
                    scalp_occludes: false,
                    ..all.clone()
                },
            )
            .unwrap()
            .0;
        if !same(shown, through) {
            occlusion_mattered += 1;
            // Seen through the scalp, the pick was further away than what is in front.
            if let (Some(a), Some(b)) = (shown, through) {
                assert!(
                    b.depth > a.depth || b.distance < a.distance,
                    "{a:?} vs {b:?}"
                );
            }
        }
    }
    assert!(
        occlusion_mattered > 0,
        "no cursor where the scalp hid a curve"
    );
}

#[test]
fn a_pick_is_unchanged_by_moving_the_groom_and_the_camera_together() {
    let (g, rh) = demo();
    let mut s = PickScene::new(&g, &rh).unwrap();
    add_style(&mut s, &g);
    let b = groom_box(&g);
    let view = view_around(&b, 1.0, 0.3, 0.8);
    let req = everything(&s, &rh);
    let cur = cursors(&view, &g, 30, 9);
    let before: Vec<Option<PickHit>> = cur
        .iter()
        .map(|&(x, y)| {
            s.pick(
                &view,
                &PickRequest {
                    x,
                    y,
                    ..req.clone()
                },
            )
            .unwrap()
            .0
        })
        .collect();
    // A rigid motion of everything, and the camera moved with it. The motion
    // is exact in binary (a quarter turn and a power-of-two shift) so that no
    // rounding separates the two scenes.
    let t = Mat4::from_translation(Vec3::new(0.5, -0.25, 2.0))
        * Mat4::from_rotation_y(std::f32::consts::FRAC_PI_2);
    let tr = |p: &[f32]| t.transform_point3(Vec3::from_slice(p)).to_array();
    let rot = |p: &[f32]| t.transform_vector3(Vec3::from_slice(p)).to_array();
    let pos: Vec<f32> = g.scalp.positions().chunks_exact(3).flat_map(tr).collect();
    let nor: Vec<f32> = g
        .scalp
        .vertex_normals_f32()
        .chunks_exact(3)
        .flat_map(rot)
        .collect();
    s.set_scalp(&pos, &nor).unwrap();
    for (li, l) in g.layers.iter().enumerate() {
        s.set_points(
            li,
            &l.curves
                .points()
                .chunks_exact(3)
                .flat_map(tr)
                .collect::<Vec<_>>(),
        )
        .unwrap();
        let rn = crate::render_hairs::root_normals_on(&g.scalp, l);
        s.set_root_normals(li, &rn.chunks_exact(3).flat_map(rot).collect::<Vec<_>>())
            .unwrap();
        let st: Vec<f32> = s.layers[li]
            .style
            .points
            .iter()
            .flat_map(|p| t.transform_point3(*p).to_array())
            .collect();
        let n = s.layers[li].style.curve_count();
        s.set_style(li, n, &st).unwrap();
    }
    let moved = PickView {
        view_proj: view.view_proj * t.inverse(),
        ..view
    };
    let mut agree = 0;
    for (i, &(x, y)) in cur.iter().enumerate() {
        let after = s
            .pick(
                &moved,
                &PickRequest {
                    x,
                    y,
                    ..req.clone()
                },
            )
            .unwrap()
            .0;
        match (before[i], after) {
            (Some(a), Some(b)) => {
                assert_eq!(
                    (a.kind, a.layer, a.index),
                    (b.kind, b.layer, b.index),
                    "cursor {i}"
                );
                assert!((a.distance - b.distance).abs() < 1e-2, "{a:?} vs {b:?}");
                agree += 1;
            }
            (a, b) => assert_eq!(a.is_none(), b.is_none(), "cursor {i}: {a:?} vs {b:?}"),
        }
    }
    assert!(agree > 10);
}

#[test]
fn bad_input_gets_named_errors() {
    let (g, rh) = demo();
    let mut s = PickScene::new(&g, &rh).unwrap();
    let e = s.set_points(0, &[0.0; 5]).unwrap_err().to_string();
    assert!(e.contains("sim-guide points"), "{e}");
    let n = g.layers[0].curves.point_count() * 3;
    let mut nan = vec![0.0; n];
    nan[7] = f32::NAN;
    assert!(s
        .set_points(0, &nan)
        .unwrap_err()
        .to_string()
        .contains("finite"));
    assert!(s
        .set_rows(0, &[u32::MAX], &[])
        .unwrap_err()
        .to_string()
        .contains("sim-guide row"));
    assert!(s
        .set_points(99, &[])
        .unwrap_err()
        .to_string()
        .contains("99"));
    assert!(s
        .set_style(0, 3, &[0.0; 10])
        .unwrap_err()
        .to_string()
        .contains("style-guide points"));
    assert!(s
        .set_scalp(&[0.0; 3], &[0.0; 3])
        .unwrap_err()
        .to_string()
        .contains("scalp positions"));
    let b = groom_box(&g);
    let view = view_around(&b, 0.0, 0.0, 1.0);
    let mut req = everything(&s, &rh);
    req.points_per_hair = 1;
    assert!(s
        .pick(&view, &req)
        .unwrap_err()
        .to_string()
        .contains("points per hair"));
    req.points_per_hair = 16;
    req.pickable.pop();
    assert!(s
        .pick(&view, &req)
        .unwrap_err()
        .to_string()
        .contains("pickable"));
    let req = everything(&s, &rh);
    let flat = PickView {
        view_proj: Mat4::ZERO,
        ..view
    };
    assert!(s
        .pick(&flat, &req)
        .unwrap_err()
        .to_string()
        .contains("view-projection"));
    let x = PickRequest {
        x: f32::NAN,
        ..req.clone()
    };
    assert!(s
        .pick(&view, &x)
        .unwrap_err()
        .to_string()
        .contains("cursor x"));
    // Nothing the scene held was lost to the refused input.
    assert!(s.pick(&view, &req).is_ok());
}

#[test]
fn a_brush_step_grows_only_its_clusters_boxes_then_the_idle_refit_makes_them_exact() {
    let (g, rh) = demo();
    let mut s = PickScene::new(&g, &rh).unwrap();
    let b = groom_box(&g);
    let req = everything(&s, &rh);
    let views = [
        view_around(&b, 0.2, 0.1, 0.8),
        view_around(&b, 2.0, 0.4, 0.6),
    ];
    s.pick(&views[0], &req).unwrap();
    // A strong comb of 30 sim guides of the largest layer, in two steps.
    let li = (0..g.layers.len())
        .max_by_key(|&l| g.layers[l].curves.len())
        .unwrap();
    let l = &g.layers[li];
    let rows: Vec<u32> = (0..30).map(|i| (i * 7 % l.curves.len()) as u32).collect();
    let combed = |angle: f32| {
        let mut pts = Vec::new();
        for &c in &rows {
            let root = l.curves.root(c as usize).as_vec3();
            let rot = Mat3::from_axis_angle(Vec3::X, angle);
            for i in 0..l.curves.curve_len(c as usize) {
                pts.extend(
                    (root + rot * (l.curves.point(c as usize, i).as_vec3() - root)).to_array(),
                );
            }
        }
        pts
    };
    // Every hair point of the layer inside its leaf's box (and, once exact, its chunk's box).
    let holds = |s: &PickScene, exact: bool| {
        let hairs = &s.layers[li].hairs;
        let mut out = Vec::new();
        for (ci, c) in hairs.clusters.iter().enumerate() {
            for chunk in 0..HAIR_CHUNKS {
                let prim = (ci * HAIR_CHUNKS + chunk) as u32;
                let bx = hairs.chunk_box(prim, &s.scalp);
                let leaf = hairs.bvh.node(hairs.bvh.leaf_of(prim)).0;
                let (j0, j1) = chunk_segments(chunk, 16);
                for pos in c.start..c.end {
                    out.clear();
                    hairs.points(pos, j0, j1, 16, &s.layers[li], &s.scalp, &mut out);
                    for q in &out {
                        assert!(
                            leaf.contains(*q),
                            "cluster {ci} chunk {chunk}: {q} outside its leaf"
                        );
                        assert!(
                            !exact || bx.contains(*q),
                            "cluster {ci} chunk {chunk}: {q} outside its box"
                        );
                    }
                }
            }
        }
    };
    let pts = combed(0.6);
    s.set_rows(li, &rows, &pts).unwrap();
    s.pick(&views[0], &req).unwrap();
    let pts = combed(1.2);
    s.set_rows(li, &rows, &pts).unwrap();
    s.pick(&views[1], &req).unwrap();
    // Picks only grew the boxes; the exact refit waits.
    assert!(!s.layers[li].hairs.dirty_guides.is_empty() && !s.layers[li].hairs.dirty);
    holds(&s, false);
    // The sim guides' own tree refitted the moved rows' chunks only, exactly.
    let sim = &s.layers[li].sim;
    assert!(sim.dirty_rows.is_empty() && !sim.dirty);
    for i in 0..sim.chunks.len() as u32 {
        let leaf = sim.bvh.node(sim.bvh.leaf_of(i)).0;
        let (a, b) = sim.chunk_range(i);
        for p in &sim.points[a..=b] {
            assert!(leaf.contains(*p), "sim chunk {i}: {p} outside its leaf");
        }
    }
    let mut g2 = g.clone();
    let o = g2.layers[li].curves.offsets().to_vec();
    let dst = g2.layers[li].curves.points_mut();
    let mut k = 0;
    for &c in &rows {
        for i in o[c as usize] as usize..o[c as usize + 1] as usize {
            dst[3 * i..3 * i + 3].copy_from_slice(&pts[3 * k..3 * k + 3]);
            k += 1;
        }
    }
    let grown: Vec<_> = (0..s.layers[li].hairs.bvh.node_count())
        .map(|n| s.layers[li].hairs.bvh.node(n as u32).0)
        .collect();
    // On grown boxes the picks are the scan's.
    assert_bvh_equals_scan(&mut s, &g2, &req, &views, 30);
    // The idle refit: exact again, only the moved guides' clusters remade, every box inside the grown one.
    s.prepare(16).unwrap();
    assert!(
        s.layers[li].hairs.dirty_guides.is_empty(),
        "the exact refit ran"
    );
    assert!(s.layers[li].hairs.moved_by.iter().all(|&m| m == 0.0));
    holds(&s, true);
    for (n, was) in grown.iter().enumerate() {
        let now = s.layers[li].hairs.bvh.node(n as u32).0;
        if now.min.is_finite() {
            assert!(
                was.contains(now.min) && was.contains(now.max),
                "node {n}: {now:?} outside the grown {was:?}"
            );
        }
    }
    assert_bvh_equals_scan(&mut s, &g2, &req, &views, 30);
}
