use super::*;

const W: f64 = 800.0;
const ALL: [BrushKind; 5] = [
    BrushKind::Comb,
    BrushKind::Grow,
    BrushKind::Puff,
    BrushKind::Smooth,
    BrushKind::Rotate,
];
const H: f64 = 600.0;

/// A camera at (0, 0.5, 4) looking down −z (OpenGL clip conventions, as three.js).
pub(crate) fn front_view() -> ScreenView {
    let (near, far) = (0.1, 100.0);
    let f = 1.0 / (35f64.to_radians() / 2.0).tan();
    let proj = DMat4::from_cols(
        DVec4::new(f / (W / H), 0.0, 0.0, 0.0),
        DVec4::new(0.0, f, 0.0, 0.0),
        DVec4::new(0.0, 0.0, (far + near) / (near - far), -1.0),
        DVec4::new(0.0, 0.0, 2.0 * far * near / (near - far), 0.0),
    );
    let view = DMat4::from_translation(-DVec3::new(0.0, 0.5, 4.0));
    ScreenView {
        view_proj: proj * view,
        width: W,
        height: H,
    }
}

/// A wavy curve of `n` points rooted at `root`, growing along +y.
fn curve(root: DVec3, n: usize, phase: f64) -> Vec<DVec3> {
    (0..n)
        .map(|i| {
            let t = i as f64 / (n - 1) as f64;
            root + DVec3::new(
                0.05 * (t * 6.0 + phase).sin() * t,
                0.6 * t,
                0.03 * (t * 4.0).cos() * t,
            )
        })
        .collect()
}

fn brush(kind: BrushKind, center: DVec2, delta: DVec2) -> Brush {
    Brush {
        kind,
        center,
        delta,
        radius: 400.0,
        strength: 0.8,
        falloff: 0.5,
        bend: 0.0,
        ignore_radius: false,
        symmetry: false,
        lie_flat: false,
        drag: false,
        stroke: 0,
    }
}

fn run(pts: &mut [DVec3], normals: &[DVec3], per: usize, view: &ScreenView, b: &Brush) -> Vec<u32> {
    apply(&mut BrushCurves::new(pts, per, normals), view, b).unwrap()
}

fn two_curves() -> (Vec<DVec3>, Vec<DVec3>) {
    let mut p = curve(DVec3::new(0.2, 0.3, 0.0), 12, 0.3);
    p.extend(curve(DVec3::new(-0.25, 0.2, 0.05), 12, 1.1));
    (
        p,
        vec![
            DVec3::new(0.3, 0.9, 0.1).normalize(),
            DVec3::new(-0.2, 0.9, 0.3).normalize(),
        ],
    )
}

fn seg_lengths(p: &[DVec3], per: usize) -> Vec<f64> {
    p.chunks(per).flat_map(lengths).collect()
}

fn center_px(view: &ScreenView, p: DVec3) -> DVec2 {
    view.project(p).unwrap().0
}

#[test]
fn zero_strength_and_far_brushes_change_nothing() {
    let view = front_view();
    let (p0, n) = two_curves();
    for kind in ALL {
        let mut p = p0.clone();
        let mut b = brush(kind, DVec2::new(W / 2.0, H / 2.0), DVec2::new(30.0, -10.0));
        b.strength = 0.0;
        assert!(run(&mut p, &n, 12, &view, &b).is_empty(), "{kind:?}");
        assert_eq!(p, p0, "{kind:?} at strength 0");
        let mut b = brush(kind, DVec2::new(-5000.0, -5000.0), DVec2::new(30.0, -10.0));
        b.radius = 10.0;
        assert!(
            run(&mut p, &n, 12, &view, &b).is_empty(),
            "{kind:?} far away"
        );
        assert_eq!(p, p0);
    }
}

#[test]
fn roots_never_move_and_comb_smooth_puff_rotate_keep_lengths() {
    let view = front_view();
    let (p0, n) = two_curves();
    let l0 = seg_lengths(&p0, 12);
    for kind in [
        BrushKind::Comb,
        BrushKind::Puff,
        BrushKind::Smooth,
        BrushKind::Rotate,
    ] {
        for bend in [0.0, 1.0] {
            let mut p = p0.clone();
            let mut b = brush(
                kind,
                center_px(&view, DVec3::new(0.0, 0.6, 0.0)),
                DVec2::new(60.0, 25.0),
            );
            b.bend = bend;
            let changed = run(&mut p, &n, 12, &view, &b);
            assert_eq!(changed, vec![0, 1], "{kind:?}");
            assert_ne!(p, p0);
            assert_eq!(p[0], p0[0]);
            assert_eq!(p[12], p0[12]);
            for (a, b) in seg_lengths(&p, 12).iter().zip(&l0) {
                assert!(
                    (a - b).abs() < 1e-12 * b.max(1.0),
                    "{kind:?} bend {bend}: length {a} vs {b}"
                );
            }
        }
    }
}

#[test]
fn comb_moves_tips_along_the_drag_on_screen() {
    let view = front_view();
    let (mut p, n) = two_curves();
    let tip0 = center_px(&view, p[11]);
    let b = brush(
        BrushKind::Comb,
        center_px(&view, p[6]),
        DVec2::new(80.0, 0.0),
    );
    run(&mut p, &n, 12, &view, &b);
    let tip1 = center_px(&view, p[11]);
    assert!(tip1.x - tip0.x > 20.0, "tip moved {:?} → {:?}", tip0, tip1);
}

#[test]
fn grow_and_shrink_scale_every_segment_exactly_with_a_hard_brush() {
    let view = front_view();
    let (p0, n) = two_curves();
    for s in [0.25, -0.4] {
        let mut p = p0.clone();
        let mut b = brush(BrushKind::Grow, DVec2::new(W / 2.0, H / 2.0), DVec2::ZERO);
        b.falloff = 0.0;
        b.radius = 5000.0;
        b.strength = s;
        run(&mut p, &n, 12, &view, &b);
        for (a, b) in seg_lengths(&p, 12).iter().zip(seg_lengths(&p0, 12)) {
            assert!((a / b - (1.0 + GROW_STEP * s)).abs() < 1e-12);
        }
        // Directions are kept.
        let dirs = |q: &[DVec3]| q.chunks(12).flat_map(directions).collect::<Vec<_>>();
        for (a, b) in dirs(&p).iter().zip(dirs(&p0)) {
            assert!((a.normalize() - b.normalize()).length() < 1e-12);
        }
    }
}

#[test]
fn puff_lifts_towards_the_root_normal() {
    let view = front_view();
    let (p0, n) = two_curves();
    let mut p = p0.clone();
    run(
        &mut p,
        &n,
        12,
        &view,
        &brush(BrushKind::Puff, DVec2::new(W / 2.0, H / 2.0), DVec2::ZERO),
    );
    for c in 0..2 {
        let align = |q: &[DVec3]| {
            directions(&q[c * 12..(c + 1) * 12])
                .iter()
                .map(|d| d.normalize().dot(n[c]))
                .sum::<f64>()
        };
        assert!(align(&p) > align(&p0) + 0.1, "curve {c}");
    }
}

#[test]
fn smooth_reduces_turning() {
    let view = front_view();
    let (p0, n) = two_curves();
    let turning = |q: &[DVec3]| {
        q.chunks(12)
            .map(|c| {
                directions(c)
                    .windows(2)
                    .map(|d| {
                        d[0].normalize()
                            .dot(d[1].normalize())
                            .clamp(-1.0, 1.0)
                            .acos()
                    })
                    .sum::<f64>()
            })
            .sum::<f64>()
    };
    let mut p = p0.clone();
    let b = brush(BrushKind::Smooth, DVec2::new(W / 2.0, H / 2.0), DVec2::ZERO);
    for _ in 0..5 {
        run(&mut p, &n, 12, &view, &b);
    }
    assert!(
        turning(&p) < 0.7 * turning(&p0),
        "{} vs {}",
        turning(&p),
        turning(&p0)
    );
}

#[test]
fn rotate_is_rigid_about_the_root() {
    let view = front_view();
    let (p0, n) = two_curves();
    let mut p = p0.clone();
    let mut b = brush(BrushKind::Rotate, DVec2::ZERO, DVec2::new(100.0, 0.0));
    b.ignore_radius = true;
    run(&mut p, &n, 12, &view, &b);
    for c in 0..2 {
        let (a, q) = (&p0[c * 12..(c + 1) * 12], &p[c * 12..(c + 1) * 12]);
        for i in 0..12 {
            for j in 0..12 {
                assert!((a[i].distance(a[j]) - q[i].distance(q[j])).abs() < 1e-12);
            }
        }
        // The tip turned to the right on screen.
        assert!(center_px(&view, q[11]).x > center_px(&view, a[11]).x + 5.0);
    }
}

#[test]
fn strokes_are_equivariant_under_rigid_motions_of_scene_and_camera() {
    let view = front_view();
    let (p0, n0) = two_curves();
    let t = DMat4::from_rotation_translation(
        glam::DQuat::from_euler(glam::EulerRot::XYZ, 0.3, -0.7, 1.1),
        DVec3::new(0.4, -2.0, 3.0),
    );
    let moved_view = ScreenView {
        view_proj: view.view_proj * t.inverse(),
        ..view
    };
    for kind in ALL {
        let b = brush(
            kind,
            center_px(&view, DVec3::new(0.0, 0.6, 0.0)),
            DVec2::new(40.0, -20.0),
        );
        let mut p = p0.clone();
        run(&mut p, &n0, 12, &view, &b);
        let mut q: Vec<DVec3> = p0.iter().map(|x| t.transform_point3(*x)).collect();
        let nq: Vec<DVec3> = n0.iter().map(|x| t.transform_vector3(*x)).collect();
        run(&mut q, &nq, 12, &moved_view, &b);
        for (a, b) in p.iter().zip(&q) {
            assert!(t.transform_point3(*a).distance(*b) < 1e-9, "{kind:?}");
        }
    }
}

#[test]
fn symmetry_keeps_a_mirrored_pair_mirrored() {
    let view = front_view();
    let right = curve(DVec3::new(0.3, 0.3, 0.0), 10, 0.4);
    let left: Vec<DVec3> = right.iter().map(|p| *p * MIRROR).collect();
    let nr = DVec3::new(0.4, 0.9, 0.1).normalize();
    let normals = vec![nr, nr * MIRROR];
    for kind in ALL {
        let mut p = right.clone();
        p.extend(&left);
        let mut b = brush(kind, center_px(&view, right[5]), DVec2::new(50.0, 30.0));
        b.radius = 120.0;
        b.symmetry = true;
        let changed = run(&mut p, &normals, 10, &view, &b);
        assert_eq!(changed, vec![0, 1], "{kind:?}: both sides change");
        for i in 0..10 {
            assert!(
                (p[i] * MIRROR).distance(p[10 + i]) < 1e-12,
                "{kind:?} point {i}"
            );
        }
        // Without symmetry only the brushed side changes.
        let mut q = right.clone();
        q.extend(&left);
        b.symmetry = false;
        assert_eq!(run(&mut q, &normals, 10, &view, &b), vec![0], "{kind:?}");
    }
}

/// The error message of a brush step that must fail.
fn error_of(
    p: &mut [DVec3],
    normals: &[DVec3],
    per: usize,
    view: &ScreenView,
    b: &Brush,
) -> String {
    apply(&mut BrushCurves::new(p, per, normals), view, b)
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_brushes_get_named_errors() {
    let view = front_view();
    let (mut p, n) = two_curves();
    let mut b = brush(BrushKind::Comb, DVec2::new(f64::NAN, 0.0), DVec2::ZERO);
    let e = error_of(&mut p, &n, 12, &view, &b);
    assert!(e.contains("brush centre x"), "{e}");
    b.center = DVec2::ZERO;
    b.radius = 0.0;
    let e = error_of(&mut p, &n, 12, &view, &b);
    assert!(e.contains("brush radius"), "{e}");
    b.radius = 10.0;
    let e = error_of(&mut p, &n, 7, &view, &b);
    assert!(e.contains("brush curves"), "{e}");
    let bad_view = ScreenView { width: 0.0, ..view };
    let e = error_of(&mut p, &n, 12, &bad_view, &b);
    assert!(e.contains("brush view"), "{e}");
}

#[test]
fn brushes_act_on_front_facing_roots_only_but_a_selection_turns_whole() {
    let view = front_view();
    // Two strands at the same place on screen: one rooted on a surface facing
    // the camera (+z, the camera is at z = 4), one on a surface facing away.
    let mut p: Vec<DVec3> = curve(DVec3::new(0.0, 0.3, 0.5), 12, 0.0);
    p.extend(curve(DVec3::new(0.0, 0.3, -0.5), 12, 0.0));
    let n = vec![DVec3::Z, -DVec3::Z];
    let c = center_px(&view, p[6]);
    for kind in ALL {
        let mut q = p.clone();
        let changed = run(
            &mut q,
            &n,
            12,
            &view,
            &brush(kind, c, DVec2::new(30.0, 10.0)),
        );
        assert_eq!(changed, vec![0], "{kind:?}");
    }
    let mut q = p.clone();
    let mut b = brush(BrushKind::Rotate, c, DVec2::new(30.0, 10.0));
    b.ignore_radius = true;
    assert_eq!(run(&mut q, &n, 12, &view, &b), vec![0, 1]);
}
