use super::*;
use crate::curves::CurveSet;
use crate::sim::motion::{self, MotionKind, Rigid};
use glam::Vec3A;

/// `k` straight strands of `n` points, 1 cm segments, growing along `dir` from roots spaced along z.
fn strands(k: usize, n: usize, dir: Vec3A) -> (CurveSet, Vec<f32>) {
    let mut pts = Vec::new();
    let mut normals = Vec::new();
    for c in 0..k {
        let root = Vec3A::new(0.0, 1.0, 0.02 * c as f32);
        for i in 0..n {
            pts.extend((root + dir * (0.01 * i as f32)).to_array());
        }
        normals.extend(dir.to_array());
    }
    (CurveSet::uniform(n as u32, pts).unwrap(), normals)
}

fn params() -> SimParams {
    SimParams {
        margin: 0.0,
        ..SimParams::default()
    }
}

#[test]
fn at_rest_without_gravity_the_strands_do_not_move() {
    let (c, n) = strands(3, 16, Vec3A::new(1.0, 0.2, 0.0).normalize());
    let mut s = StrandSim::new(
        &c,
        &n,
        SimParams {
            gravity: [0.0; 3],
            ..params()
        },
    )
    .unwrap();
    for _ in 0..100 {
        s.step(1.0 / 60.0, &[], &[]).unwrap();
    }
    let moved = s
        .points()
        .iter()
        .zip(c.points())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f32, f32::max);
    assert!(moved < 1e-6, "moved {moved}");
}

#[test]
fn segment_lengths_hold_and_roots_stay_pinned_exactly_under_motion() {
    let (c, n) = strands(4, 32, Vec3A::X);
    let mut s = StrandSim::new(&c, &n, params()).unwrap();
    let rest_roots: Vec<f32> = (0..4)
        .flat_map(|k| c.root(k).as_vec3().to_array())
        .collect();
    let mut worst = 0.0f32;
    for f in 0..240 {
        let (head, _) = motion::sample(
            MotionKind::Shake,
            Vec3A::new(0.0, 0.9, 0.0),
            f as f32 / 60.0,
        );
        let frames = motion::root_frames(&head, &rest_roots);
        s.step(1.0 / 60.0, &frames, &[]).unwrap();
        for (k, fr) in frames.iter().enumerate() {
            assert_eq!(
                s.point(32 * k).to_array(),
                fr.position,
                "root {k} at frame {f}"
            );
        }
        worst = worst.max(s.max_length_error());
    }
    assert!(worst < 1e-5, "segment length drift {worst}");
}

#[test]
fn energy_never_grows_and_damping_brings_a_released_strand_to_rest() {
    // A horizontal strand released under gravity, no damping and no stiffness: the solver may only lose energy.
    let (c, n) = strands(1, 24, Vec3A::X);
    let free = SimParams {
        damping: 0.0,
        bend: 0.0,
        shape: 0.0,
        ..params()
    };
    let mut s = StrandSim::new(&c, &n, free).unwrap();
    let dt = 1.0 / 60.0;
    let e0 = s.energy(dt);
    let mut last = e0;
    for _ in 0..600 {
        s.step(dt, &[], &[]).unwrap();
        let e = s.energy(dt);
        assert!(e <= e0 + 1e-3, "energy {e} above the start {e0}");
        last = e;
    }
    assert!(
        last < e0,
        "a swinging strand loses some energy to the constraints"
    );
    // With damping it settles: hanging down, nearly still.
    let mut d = StrandSim::new(
        &c,
        &n,
        SimParams {
            bend: 0.0,
            shape: 0.0,
            ..params()
        },
    )
    .unwrap();
    for _ in 0..900 {
        d.step(dt, &[], &[]).unwrap();
    }
    let tip = d.point(23);
    assert!(
        (tip.x.abs()) < 0.02 && (tip.y - (1.0 - 0.23)).abs() < 0.01,
        "tip at {tip:?}"
    );
    let speed = d.speed(23, dt);
    assert!(speed < 1e-3, "still moving at {speed} m/s");
}

#[test]
fn the_same_input_gives_the_same_bits() {
    let (c, n) = strands(5, 32, Vec3A::new(0.3, 1.0, 0.1).normalize());
    let roots: Vec<f32> = (0..5)
        .flat_map(|k| c.root(k).as_vec3().to_array())
        .collect();
    let cols = [Collider::Sphere {
        center: [0.1, 1.05, 0.04],
        radius: 0.05,
    }];
    let run = || {
        let mut s = StrandSim::new(&c, &n, SimParams::default()).unwrap();
        for f in 0..120 {
            let (head, _) =
                motion::sample(MotionKind::Nod, Vec3A::new(0.0, 0.95, 0.0), f as f32 / 30.0);
            s.step(1.0 / 30.0, &motion::root_frames(&head, &roots), &cols)
                .unwrap();
        }
        s.points()
    };
    let (a, b) = (run(), run());
    assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
}

#[test]
fn no_point_ends_inside_a_sphere_a_capsule_or_below_the_scalp() {
    // Strands grow up and fall sideways over a sphere and a capsule beside their roots.
    let (c, n) = strands(6, 32, Vec3A::Y);
    let cols = [
        // Clear of the scalp plane (y = 1): a strand is never wedged between a shape and the scalp.
        Collider::Sphere {
            center: [0.12, 1.1, 0.02],
            radius: 0.08,
        },
        Collider::Capsule {
            a: [-0.1, 1.07, -0.05],
            b: [-0.1, 1.07, 0.15],
            radius: 0.05,
        },
    ];
    let p = SimParams {
        gravity: [3.0, -9.81, 0.0],
        margin: 0.001,
        ..SimParams::default()
    };
    let mut s = StrandSim::new(&c, &n, p).unwrap();
    let mut deepest = 0.0f32;
    let mut below = 0.0f32;
    for f in 0..600 {
        // Gravity swings from side to side so the strands hit both shapes.
        s.params.gravity[0] = if (f / 120) % 2 == 0 { 6.0 } else { -6.0 };
        s.step(1.0 / 60.0, &[], &cols).unwrap();
        for k in 0..6 {
            for i in 1..32 {
                let x = s.point(32 * k + i);
                for col in &cols {
                    deepest = deepest.max(-col.distance(x).0);
                }
                below = below.max(-(x.y - 1.0));
            }
        }
    }
    // Stated tolerance: 1 mm (a tenth of a segment); the margin is 1 mm outside.
    assert!(deepest < 1e-3, "a point is {deepest} m inside a collider");
    assert!(
        below < 1e-4,
        "a point is {below} m below its root's tangent plane"
    );
    // Where points touch, the collision has the last word: segments there are off by at most 0.1 % (measured 0.06 %).
    assert!(
        s.max_length_error() < 1e-3,
        "length error {}",
        s.max_length_error()
    );
}

#[test]
fn rigid_motion_of_the_whole_scene_moves_the_result_the_same_way() {
    let (c, n) = strands(3, 16, Vec3A::new(1.0, 0.5, 0.0).normalize());
    let r = Quat::from_axis_angle(glam::Vec3::new(0.3, 1.0, 0.2).normalize(), 0.7);
    let t = Vec3A::new(0.5, -0.2, 0.3);
    let xf = |p: Vec3A| r * p + t;
    let moved_pts: Vec<f32> = c
        .points()
        .chunks(3)
        .flat_map(|p| xf(Vec3A::new(p[0], p[1], p[2])).to_array())
        .collect();
    let moved_n: Vec<f32> = n
        .chunks(3)
        .flat_map(|p| (r * Vec3A::new(p[0], p[1], p[2])).to_array())
        .collect();
    let c2 = CurveSet::uniform(16, moved_pts).unwrap();
    let col = Collider::Sphere {
        center: [0.1, 0.95, 0.02],
        radius: 0.04,
    };
    let col2 = col.transformed(r, [0.0; 3], t.into());
    let g = Vec3A::from(SimParams::default().gravity);
    // The scene and its moved copy, run side by side; the worst distance between them.
    let run = |steps: usize, cols: &[Collider], cols2: &[Collider]| {
        let mut a = StrandSim::new(&c, &n, SimParams::default()).unwrap();
        let moved = SimParams {
            gravity: (r * g).into(),
            ..SimParams::default()
        };
        let mut b = StrandSim::new(&c2, &moved_n, moved).unwrap();
        for _ in 0..steps {
            a.step(1.0 / 60.0, &[], cols).unwrap();
            b.step(1.0 / 60.0, &[], cols2).unwrap();
        }
        (0..48)
            .map(|i| (xf(a.point(i)) - b.point(i)).length())
            .fold(0.0f32, f32::max)
    };
    // Contact makes the motion chaotic (f32 rounding differences grow), so compare over the
    // first 20 steps with the collider, and over a second without contact.
    let err = run(20, &[col], &[col2]);
    assert!(err < 1e-4, "equivariance error {err} m with contact");
    let err = run(60, &[], &[]);
    // f32 rounding of the rotated inputs, grown over 60 swinging steps: below 0.5 mm on 15 cm strands.
    assert!(err < 5e-4, "equivariance error {err} m after a second");
}

#[test]
fn stable_at_24_and_60_steps_per_second_through_every_motion() {
    let (c, n) = strands(4, 32, Vec3A::new(0.2, 1.0, 0.0).normalize());
    let roots: Vec<f32> = (0..4)
        .flat_map(|k| c.root(k).as_vec3().to_array())
        .collect();
    for fps in [24.0f32, 60.0] {
        for kind in MotionKind::ALL {
            let mut s = StrandSim::new(&c, &n, SimParams::default()).unwrap();
            let steps = (kind.duration() * fps) as usize + 1;
            for f in 0..steps {
                let (head, _) = motion::sample(kind, Vec3A::new(0.0, 0.9, 0.0), f as f32 / fps);
                s.step(1.0 / fps, &motion::root_frames(&head, &roots), &[])
                    .unwrap();
            }
            assert!(
                s.points().iter().all(|v| v.is_finite()),
                "{} at {fps} fps",
                kind.name()
            );
            // Strands swinging onto the scalp's tangent plane are pushed off it after the length
            // projection: up to 0.2 % there, 1e-5 elsewhere (segment_lengths_hold test).
            assert!(
                s.max_length_error() < 2e-3,
                "{} at {fps} fps: {}",
                kind.name(),
                s.max_length_error()
            );
            let v = (0..s.point_count())
                .map(|i| s.speed(i, 1.0 / fps))
                .fold(0.0f32, f32::max);
            assert!(v < 20.0, "{} at {fps} fps: {v} m/s", kind.name());
        }
    }
}

#[test]
fn bad_input_is_a_named_error() {
    let (c, n) = strands(2, 8, Vec3A::X);
    let e = StrandSim::new(&c, &n[..3], SimParams::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "simulation: 3 root-normal floats; expected 6 (xyz per curve)"
    );
    let e = StrandSim::new(
        &c,
        &n,
        SimParams {
            bend: f32::NAN,
            ..SimParams::default()
        },
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "simulation parameter bend = NaN is outside [0, 1]"
    );
    let mut s = StrandSim::new(&c, &n, SimParams::default()).unwrap();
    assert_eq!(
        s.step(0.0, &[], &[]).unwrap_err(),
        SimError::BadStep { dt: 0.0 }
    );
    let fr = RootFrame {
        position: [0.0; 3],
        rotation: Quat::IDENTITY,
    };
    assert_eq!(
        s.step(0.01, &[fr], &[]).unwrap_err().to_string(),
        "simulation: 1 root frames; expected 2 (one per curve) or none"
    );
    let bad = Collider::Sphere {
        center: [f32::NAN, 0.0, 0.0],
        radius: 1.0,
    };
    assert_eq!(
        s.step(0.01, &[], &[bad]).unwrap_err().to_string(),
        "simulation: collider 0 has a NaN or infinite value"
    );
    assert_eq!(
        s.set_rest(&[0.0; 3]).unwrap_err(),
        SimError::RestLength {
            expected: 48,
            got: 3
        }
    );
}

#[test]
fn set_rest_makes_a_sculpt_the_shape_the_simulation_returns_to() {
    let (c, n) = strands(1, 16, Vec3A::Y);
    let mut s = StrandSim::new(
        &c,
        &n,
        SimParams {
            gravity: [0.0; 3],
            shape: 0.2,
            ..params()
        },
    )
    .unwrap();
    // Sculpted: the strand bent over towards +x.
    let sculpt: Vec<f32> = (0..16)
        .flat_map(|i| {
            let a = 0.08 * i as f32;
            let p =
                Vec3A::new(0.0, 1.0, 0.0) + Vec3A::new(a.sin(), a.cos(), 0.0) * (0.01 * i as f32);
            p.to_array()
        })
        .collect();
    s.set_rest(&sculpt).unwrap();
    // Push it and let it come back.
    for i in 1..16 {
        s.nudge(i, Vec3A::new(-0.01, 0.0, 0.0) * i as f32 * 0.1);
    }
    for _ in 0..600 {
        s.step(1.0 / 60.0, &[], &[]).unwrap();
    }
    let err = s
        .points()
        .iter()
        .zip(&sculpt)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f32, f32::max);
    assert!(err < 1e-3, "{err} m from the sculpted rest shape");
}

#[test]
fn a_rest_changed_in_flight_keeps_the_strand_where_it_is_and_pulls_it_to_the_new_shape() {
    let (c, n) = strands(1, 16, Vec3A::Y);
    let p = SimParams {
        gravity: [0.0; 3],
        shape: 0.2,
        ..params()
    };
    let mut s = StrandSim::new(&c, &n, p).unwrap();
    let straight = s.points().to_vec();
    let bent: Vec<f32> = (0..16)
        .flat_map(|i| {
            let a = 0.08 * i as f32;
            (Vec3A::new(0.0, 1.0, 0.0) + Vec3A::new(a.sin(), a.cos(), 0.0) * (0.01 * i as f32))
                .to_array()
        })
        .collect();
    // Not placed: nothing moves on the change itself.
    s.set_rest_shape(&bent, false).unwrap();
    assert_eq!(s.points(), &straight[..]);
    for _ in 0..600 {
        s.step(1.0 / 60.0, &[], &[]).unwrap();
    }
    let err = s
        .points()
        .iter()
        .zip(&bent)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f32, f32::max);
    assert!(err < 1e-3, "{err} m from the new rest shape");
    // Placed, it is set_rest: the strand is there at once.
    let mut t = StrandSim::new(&c, &n, p).unwrap();
    t.set_rest_shape(&bent, true).unwrap();
    assert_eq!(t.points(), &bent[..]);
}

#[test]
fn fitted_sphere_and_capsule_sit_inside_their_points() {
    let mut sphere = Vec::new();
    let mut cyl = Vec::new();
    for i in 0..40 {
        for j in 0..20 {
            let (u, v) = (
                i as f32 / 40.0 * std::f32::consts::TAU,
                (j as f32 + 0.5) / 20.0 * std::f32::consts::PI,
            );
            sphere.push(
                Vec3A::new(0.3, 1.2, -0.1)
                    + Vec3A::new(v.sin() * u.cos(), v.cos(), v.sin() * u.sin()) * 0.15,
            );
            cyl.push(Vec3A::new(0.2 * u.cos(), j as f32 * 0.05, 0.2 * u.sin()));
        }
    }
    let Some(Collider::Sphere { center, radius }) = fit_sphere(&sphere, 0.5) else {
        panic!()
    };
    assert!(
        (Vec3A::from(center) - Vec3A::new(0.3, 1.2, -0.1)).length() < 0.01
            && (radius - 0.15).abs() < 0.005
    );
    let Some(Collider::Capsule { a, b, radius }) = fit_capsule(&cyl, 0.5) else {
        panic!()
    };
    assert!((radius - 0.2).abs() < 0.01, "radius {radius}");
    let axis = (Vec3A::from(b) - Vec3A::from(a)).normalize();
    assert!(axis.y.abs() > 0.999, "axis {axis:?}");
}

#[test]
fn motions_start_and_end_at_rest_and_compose() {
    let neck = Vec3A::new(0.0, 0.9, 0.05);
    for kind in MotionKind::ALL {
        for t in [0.0, kind.duration()] {
            let (h, b) = motion::sample(kind, neck, t);
            let p = Vec3A::new(0.1, 1.1, 0.2);
            assert!(
                (h.apply(p) - p).length() < 1e-6 && (b.apply(p) - p).length() < 1e-6,
                "{}",
                kind.name()
            );
        }
        assert_eq!(MotionKind::parse(kind.name()), Some(kind));
    }
    let a = Rigid {
        rotation: Quat::from_rotation_y(0.4),
        pivot: neck,
        translation: Vec3A::new(0.0, 0.2, 0.0),
    };
    let b = Rigid {
        rotation: Quat::from_rotation_x(0.3),
        pivot: Vec3A::new(0.1, 0.0, 0.0),
        translation: Vec3A::X * 0.1,
    };
    let p = Vec3A::new(0.3, -0.2, 0.5);
    assert!((a.then(&b).apply(p) - a.apply(b.apply(p))).length() < 1e-6);
}
