//! Invariants of the hair style mover (algorithms.md §5.5).
use super::*;
use crate::interpolation::tests::{fixture_groom, fixture_groom_spread, grid_mesh};
use crate::progress::NoProgress;
use crate::style_guides::select_style_guides;

fn mover(g: &Groom, style: &[Vec<u32>], options: MoverOptions) -> StyleMover {
    StyleMover::new(g, style, options, &mut NoProgress).unwrap()
}

fn every_nth(g: &Groom, n: usize) -> Vec<Vec<u32>> {
    g.layers
        .iter()
        .map(|l| (0..l.curves.len() as u32).step_by(n).collect())
        .collect()
}

pub(crate) fn flat(points: &[DVec3]) -> Vec<f32> {
    points
        .iter()
        .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32])
        .collect()
}

/// Rotates each point of a curve about the curve's root and axis `axis` by `angle`.
pub(crate) fn rotate_about_root(points: &[DVec3], axis: DVec3, angle: f64) -> Vec<DVec3> {
    let r = DMat3::from_axis_angle(axis.normalize(), angle);
    points
        .iter()
        .map(|p| points[0] + r * (*p - points[0]))
        .collect()
}

/// Largest distance between `out` and every curve of `c` rotated about its
/// root by `angle` around `axis`.
fn max_error_vs_rotated(c: &crate::curves::CurveSet, out: &[f32], axis: DVec3, angle: f64) -> f64 {
    let mut err = 0.0f64;
    for r in 0..c.len() {
        let pts: Vec<DVec3> = (0..c.curve_len(r)).map(|i| c.point(r, i)).collect();
        let want = rotate_about_root(&pts, axis, angle);
        for (i, w) in want.iter().enumerate() {
            let q = 3 * (c.offsets()[r] as usize + i);
            err = err.max(w.distance(DVec3::new(
                out[q] as f64,
                out[q + 1] as f64,
                out[q + 2] as f64,
            )));
        }
    }
    err
}

pub(crate) fn apply_layer(m: &StyleMover, g: &Groom, l: usize) -> Vec<f32> {
    let c = &g.layers[l].curves;
    let mut out = vec![0.0; c.points().len()];
    m.layer(l)
        .unwrap()
        .apply(c.offsets(), c.points(), &mut out)
        .unwrap();
    out
}

#[test]
fn i1_no_sculpt_leaves_sim_guides_bitwise_unchanged() {
    let g = crate::demo::small(0.05);
    let style = select_style_guides(&g, 5.0, 1).unwrap();
    for method in [
        Method::Mover,
        Method::Kernel(KernelVariant::RotatedDelta { gate: true }),
    ] {
        let mut m = mover(
            &g,
            &style,
            MoverOptions {
                method,
                ..Default::default()
            },
        );
        for l in 0..g.layers.len() {
            assert_eq!(
                apply_layer(&m, &g, l),
                g.layers[l].curves.points(),
                "layer {l}"
            );
        }
        // Sculpting and then restoring a style guide is exact too.
        let l = 0;
        let rest = m.layer(l).unwrap().rest(0).to_vec();
        let bent = rotate_about_root(&rest, DVec3::Y, 0.5);
        m.layer_mut(l).unwrap().set_sculpt(0, &flat(&bent)).unwrap();
        assert_ne!(apply_layer(&m, &g, l), g.layers[l].curves.points());
        m.layer_mut(l).unwrap().set_sculpt(0, &flat(&rest)).unwrap();
        assert_eq!(apply_layer(&m, &g, l), g.layers[l].curves.points());
    }
}

/// The small demo at 5 % style guides with every style guide of its back
/// layer turned about its root, each a little further: the groom, the style
/// guides, the mover, the layer and the sculpts.
fn back_layer_turned() -> (Groom, Vec<Vec<u32>>, StyleMover, usize, Vec<Vec<DVec3>>) {
    let g = crate::demo::small(0.05);
    let style = select_style_guides(&g, 5.0, 2).unwrap();
    let mut m = mover(&g, &style, MoverOptions::default());
    let l = 9; // back
    let lm = m.layer_mut(l).unwrap();
    let mut sculpts = Vec::new();
    for k in 0..lm.style_count() {
        let rest = lm.rest(k).to_vec();
        let s = rotate_about_root(&rest, DVec3::new(0.3, 1.0, 0.2), 0.4 + 0.01 * k as f64);
        lm.set_sculpt(k, &flat(&s)).unwrap();
        sculpts.push(s);
    }
    (g, style, m, l, sculpts)
}

#[test]
fn i2_a_style_guides_source_becomes_its_sculpt() {
    let (g, style, m, l, sculpts) = back_layer_turned();
    let out = apply_layer(&m, &g, l);
    let c = &g.layers[l].curves;
    for (k, &src) in style[l].iter().enumerate() {
        let len = c.length(src as usize);
        for i in 0..c.curve_len(src as usize) {
            let q = 3 * (c.offsets()[src as usize] as usize + i);
            let got = DVec3::new(out[q] as f64, out[q + 1] as f64, out[q + 2] as f64);
            assert!(
                got.distance(sculpts[k][i]) < 1e-5 * len.max(1.0) + 2e-6,
                "style {k} point {i}: {}",
                got.distance(sculpts[k][i])
            );
        }
    }
}

#[test]
fn i6_a_comb_about_the_normal_on_a_plane_rotates_every_sim_guide_with_its_detail() {
    let g = fixture_groom(grid_mesh(14, |_, _| 0.0), 400, 10, 7);
    let style = every_nth(&g, 12);
    let angle = 0.9;
    let mut m = mover(&g, &style, MoverOptions::default());
    let lm = m.layer_mut(0).unwrap();
    for k in 0..lm.style_count() {
        let rest = lm.rest(k).to_vec();
        lm.set_sculpt(k, &flat(&rotate_about_root(&rest, DVec3::Z, angle)))
            .unwrap();
    }
    let out = apply_layer(&m, &g, 0);
    let c = &g.layers[0].curves;
    let max_err = max_error_vs_rotated(c, &out, DVec3::Z, angle);
    // f32 output: the error is rounding of the stored points.
    assert!(max_err < 2e-6, "comb: max error {max_err}");
}

#[test]
fn i7_uniform_lengthening_scales_every_segment() {
    let g = fixture_groom(grid_mesh(12, |x, y| 0.15 * x * y), 300, 8, 8);
    let style = every_nth(&g, 10);
    let mut m = mover(&g, &style, MoverOptions::default());
    let sigma = 1.3;
    let lm = m.layer_mut(0).unwrap();
    for k in 0..lm.style_count() {
        let rest = lm.rest(k).to_vec();
        let s: Vec<DVec3> = rest
            .iter()
            .map(|p| rest[0] + (*p - rest[0]) * sigma)
            .collect();
        lm.set_sculpt(k, &flat(&s)).unwrap();
    }
    let out = apply_layer(&m, &g, 0);
    let c = &g.layers[0].curves;
    for r in 0..c.len() {
        let o = c.offsets()[r] as usize;
        for i in 0..c.curve_len(r) - 1 {
            let a = c.point(r, i + 1).distance(c.point(r, i));
            let q = |k: usize| {
                DVec3::new(
                    out[3 * k] as f64,
                    out[3 * k + 1] as f64,
                    out[3 * k + 2] as f64,
                )
            };
            let b = q(o + i + 1).distance(q(o + i));
            assert!((b / a - sigma).abs() < 1e-4, "guide {r} seg {i}: {}", b / a);
        }
    }
}

#[test]
fn i4_rigid_motion_equivariance_and_i10_determinism() {
    let make = |rot: DMat3, t: DVec3| {
        let base = grid_mesh(10, |x, y| 0.2 * (2.0 * x).sin() * y);
        let p: Vec<f32> = base
            .positions()
            .chunks_exact(3)
            .flat_map(|c| {
                let q = rot * DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64) + t;
                [q.x as f32, q.y as f32, q.z as f32]
            })
            .collect();
        let mesh = PolyMeshOf::new(
            base.topology().face_offsets().to_vec(),
            base.topology().face_vertices().to_vec(),
            p,
        )
        .unwrap();
        let mut g = fixture_groom(grid_mesh(10, |x, y| 0.2 * (2.0 * x).sin() * y), 150, 6, 9);
        let pts: Vec<f32> = g.layers[0]
            .curves
            .points()
            .chunks_exact(3)
            .flat_map(|c| {
                let q = rot * DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64) + t;
                [q.x as f32, q.y as f32, q.z as f32]
            })
            .collect();
        let curves = crate::curves::CurveSet::uniform(6, pts).unwrap();
        g.layers[0].curves = curves;
        g.scalp = mesh;
        g
    };
    let rot = DMat3::from_axis_angle(DVec3::new(1.0, 2.0, 0.5).normalize(), 0.8);
    let t = DVec3::new(0.3, -0.2, 0.7);
    let g0 = make(DMat3::IDENTITY, DVec3::ZERO);
    let g1 = make(rot, t);
    let style = every_nth(&g0, 7);
    let run = |g: &Groom, rot: DMat3| {
        let mut m = mover(g, &style, MoverOptions::default());
        let lm = m.layer_mut(0).unwrap();
        for k in 0..lm.style_count() {
            let rest = lm.rest(k).to_vec();
            lm.set_sculpt(
                k,
                &flat(&rotate_about_root(
                    &rest,
                    rot * DVec3::new(0.2, 0.9, 0.3),
                    0.6,
                )),
            )
            .unwrap();
        }
        apply_layer(&m, g, 0)
    };
    let a = run(&g0, DMat3::IDENTITY);
    assert_eq!(a, run(&g0, DMat3::IDENTITY), "determinism");
    let b = run(&g1, rot);
    let mut err = 0.0f64;
    for (pa, pb) in a.chunks_exact(3).zip(b.chunks_exact(3)) {
        let want = rot * DVec3::new(pa[0] as f64, pa[1] as f64, pa[2] as f64) + t;
        err = err.max(want.distance(DVec3::new(pb[0] as f64, pb[1] as f64, pb[2] as f64)));
    }
    assert!(err < 1e-5, "rigid motion: {err}");
}

use crate::mesh::PolyMesh as PolyMeshOf;

#[test]
fn i8_editing_one_layer_leaves_the_others_and_i11_resample_no_op() {
    let g = crate::demo::small(0.03);
    let style = select_style_guides(&g, 5.0, 3).unwrap();
    let mut m = mover(&g, &style, MoverOptions::default());
    let before: Vec<Vec<f32>> = (0..g.layers.len())
        .map(|l| apply_layer(&m, &g, l))
        .collect();
    let lm = m.layer_mut(0).unwrap();
    let rest = lm.rest(0).to_vec();
    lm.set_sculpt(0, &flat(&rotate_about_root(&rest, DVec3::X, 0.7)))
        .unwrap();
    for l in 1..g.layers.len() {
        assert_eq!(apply_layer(&m, &g, l), before[l], "layer {l}");
    }
    let p: Vec<DVec3> = (0..5)
        .map(|i| DVec3::new(i as f64, 0.5 * i as f64, 0.0))
        .collect();
    assert_eq!(resample(&p, 5), p);
    let r = resample(&p, 9);
    assert_eq!(r.len(), 9);
    assert!((r[8] - p[4]).length() < 1e-12 && (r[4] - p[2]).length() < 1e-12);
}

#[test]
fn post_sim_mode_tracks_the_simulation_and_rides_the_sculpt_on_it() {
    let g = fixture_groom(grid_mesh(12, |_, _| 0.0), 200, 8, 11);
    let style = every_nth(&g, 10);
    let mut m = mover(
        &g,
        &style,
        MoverOptions {
            mode: Mode::Post,
            ..Default::default()
        },
    );
    let c = &g.layers[0].curves;
    // A "simulated" frame: every guide swung about its root normal by 0.3.
    let sim: Vec<f32> = (0..c.len())
        .flat_map(|r| {
            let pts: Vec<DVec3> = (0..c.curve_len(r)).map(|i| c.point(r, i)).collect();
            flat(&rotate_about_root(&pts, DVec3::Z, 0.3))
        })
        .collect();
    let lm = m.layer_mut(0).unwrap();
    // No sculpt: the output equals the simulation exactly.
    lm.track(&sim, c.offsets(), None).unwrap();
    let mut out = vec![0.0; sim.len()];
    lm.apply(c.offsets(), &sim, &mut out).unwrap();
    assert_eq!(out, sim);
    // Sculpt at the rest frame: comb by 0.5; then track the simulated frame.
    lm.track(c.points(), c.offsets(), None).unwrap();
    for k in 0..lm.style_count() {
        let rest = lm.rest(k).to_vec();
        lm.set_sculpt(k, &flat(&rotate_about_root(&rest, DVec3::Z, 0.5)))
            .unwrap();
    }
    lm.track(&sim, c.offsets(), None).unwrap();
    lm.apply(c.offsets(), &sim, &mut out).unwrap();
    // The edit rides on the motion: total comb 0.8 from the rest shape.
    let err = max_error_vs_rotated(c, &out, DVec3::Z, 0.8);
    assert!(err < 2e-6, "post-sim comb: {err}");
}

#[test]
fn manual_add_and_remove_rebuild_one_layer_and_keep_the_other_sculpts() {
    let g = crate::demo::small(0.03);
    let style = select_style_guides(&g, 5.0, 4).unwrap();
    let mut m = mover(&g, &style, MoverOptions::default());
    let l = 9;
    let other: Vec<Vec<f32>> = (0..g.layers.len())
        .map(|k| apply_layer(&m, &g, k))
        .collect();
    // Sculpt style guide 1, then add a sim guide that is not a style guide yet.
    let rest1 = m.layer(l).unwrap().rest(1).to_vec();
    let bent = rotate_about_root(&rest1, DVec3::Y, 0.4);
    m.layer_mut(l).unwrap().set_sculpt(1, &flat(&bent)).unwrap();
    let kept_source = style[l][1];
    let new_sim = (0..g.layers[l].curves.len() as u32)
        .find(|s| !style[l].contains(s))
        .unwrap();
    let after = m.add_style_guide(&g, l, new_sim).unwrap();
    assert_eq!(after.len(), style[l].len() + 1);
    assert!(after.contains(&new_sim));
    let lm = m.layer(l).unwrap();
    let k = lm.style.iter().position(|&s| s == kept_source).unwrap();
    let drift = lm
        .sculpt(k)
        .iter()
        .zip(&bent)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f64::max);
    assert!(
        drift < 1e-6,
        "the existing sculpt survives the rebuild (to f32): {drift}"
    );
    // The new style guide's source is reproduced exactly (it is now constrained).
    let out = apply_layer(&m, &g, l);
    let c = &g.layers[l].curves;
    let o = c.offsets()[new_sim as usize] as usize;
    for i in 0..c.curve_len(new_sim as usize) {
        let p = c.point(new_sim as usize, i);
        let q = DVec3::new(
            out[3 * (o + i)] as f64,
            out[3 * (o + i) + 1] as f64,
            out[3 * (o + i) + 2] as f64,
        );
        assert!(
            p.distance(q) < 1e-5,
            "unsculpted new style guide keeps its source in place"
        );
    }
    for k in (0..g.layers.len()).filter(|&k| k != l) {
        assert_eq!(apply_layer(&m, &g, k), other[k], "layer {k} untouched");
    }
    let removed = m.remove_style_guide(&g, l, new_sim).unwrap();
    assert_eq!(removed, style[l]);
    assert!(m.set_style_guides(&g, l, vec![u32::MAX]).is_err());
}

#[test]
fn i3_segment_lengths_scale_by_the_interpolated_ratio_and_i5_scale_equivariance() {
    let build = |alpha: f64| {
        let mut g = fixture_groom(grid_mesh(10, |x, y| 0.2 * x * y), 200, 8, 12);
        let s = |v: &[f32]| {
            v.iter()
                .map(|x| (*x as f64 * alpha) as f32)
                .collect::<Vec<f32>>()
        };
        let mesh = crate::mesh::PolyMesh::new(
            g.scalp.topology().face_offsets().to_vec(),
            g.scalp.topology().face_vertices().to_vec(),
            s(g.scalp.positions()),
        )
        .unwrap();
        g.layers[0].curves =
            crate::curves::CurveSet::uniform(8, s(g.layers[0].curves.points())).unwrap();
        g.scalp = mesh;
        g
    };
    let run = |g: &Groom| {
        let style = every_nth(g, 9);
        let mut m = mover(g, &style, MoverOptions::default());
        let lm = m.layer_mut(0).unwrap();
        for k in 0..lm.style_count() {
            let rest = lm.rest(k).to_vec();
            // Stretch the outer half of each style guide by 1.5 and bend it.
            let mut s = rotate_about_root(&rest, DVec3::new(0.3, 0.2, 1.0), 0.5);
            for i in (s.len() / 2)..s.len() {
                let base = s[s.len() / 2 - 1];
                s[i] = base + (s[i] - base) * 1.5;
            }
            lm.set_sculpt(k, &flat(&s)).unwrap();
        }
        apply_layer(&m, g, 0)
    };
    let (g1, g2) = (build(1.0), build(3.0));
    let (a, b) = (run(&g1), run(&g2));
    let mut err = 0.0f64;
    for (x, y) in a.iter().zip(&b) {
        err = err.max((*x as f64 * 3.0 - *y as f64).abs());
    }
    assert!(err < 1e-5, "I5 scale equivariance: {err}");
    // I3: each sim segment's length changes by the interpolated ratio of its
    // segment: a geometric mean of the style guides' `ℓ_sculpt / ℓ_rest`
    // (the sculpt read along the rest's spacing, `along_rest`), so between
    // the smallest and the largest of them.
    let c = &g1.layers[0].curves;
    let m = mover(&g1, &every_nth(&g1, 9), MoverOptions::default());
    let lm = m.layer(0).unwrap();
    // Per segment, the smallest and largest ratio among the style guides.
    let (mut lo, mut hi) = (vec![f64::INFINITY; 7], vec![0.0f64; 7]);
    for k in 0..lm.style_count() {
        let rest = lm.rest(k).to_vec();
        let mut sc = rotate_about_root(&rest, DVec3::new(0.3, 0.2, 1.0), 0.5);
        for i in (sc.len() / 2)..sc.len() {
            let base = sc[sc.len() / 2 - 1];
            sc[i] = base + (sc[i] - base) * 1.5;
        }
        let read = along_rest(&rest, &sc);
        for j in 0..7 {
            let w = read[j + 1].distance(read[j]) / rest[j + 1].distance(rest[j]);
            assert!(
                w <= 1.5 + 1e-9,
                "a chord along the sculpt never outgrows it: {w}"
            );
            lo[j] = lo[j].min(w);
            hi[j] = hi[j].max(w);
        }
    }
    assert!(hi.iter().any(|&w| w > 1.1), "{hi:?}");
    for r in 0..c.len() {
        let o = c.offsets()[r] as usize;
        let q = |k: usize| DVec3::new(a[3 * k] as f64, a[3 * k + 1] as f64, a[3 * k + 2] as f64);
        for j in 0..7 {
            let ratio = q(o + j + 1).distance(q(o + j)) / c.point(r, j + 1).distance(c.point(r, j));
            assert!(
                ratio >= lo[j] * (1.0 - 1e-5) && ratio <= hi[j] * (1.0 + 1e-5),
                "guide {r} segment {j}: {ratio} outside [{}, {}]",
                lo[j],
                hi[j]
            );
        }
    }
}

#[test]
fn i9_the_order_of_style_guides_does_not_matter() {
    let g = fixture_groom(grid_mesh(10, |x, _| 0.1 * x), 200, 6, 13);
    let fwd: Vec<u32> = (0..200).step_by(9).collect();
    let mut rev = fwd.clone();
    rev.reverse();
    let run = |style: Vec<u32>| {
        let mut m = mover(&g, std::slice::from_ref(&style), MoverOptions::default());
        let lm = m.layer_mut(0).unwrap();
        for (k, &s) in style.iter().enumerate() {
            let rest = lm.rest(k).to_vec();
            lm.set_sculpt(
                k,
                &flat(&rotate_about_root(&rest, DVec3::Z, 0.2 + 0.001 * s as f64)),
            )
            .unwrap();
        }
        apply_layer(&m, &g, 0)
    };
    let (a, b) = (run(fwd), run(rev));
    let err = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0f32, f32::max);
    assert!(err < 1e-6, "{err}");
}

#[test]
fn i6b_a_lift_about_the_horizontal_axis_lifts_every_sim_guide_rigidly() {
    // All guides combed the same way (no azimuth spread), so one horizontal
    // axis is perpendicular to every guide's direction; the style guides are
    // straight, the other sim guides keep their sideways detail.
    let g = fixture_groom_spread(grid_mesh(14, |_, _| 0.0), 300, 10, 14, 0.0, |i| i % 10 == 0);
    let style = every_nth(&g, 10);
    let c = &g.layers[0].curves;
    let dir = (c.point(0, 1) - c.point(0, 0)) * DVec3::new(1.0, 1.0, 0.0);
    let axis = DVec3::Z.cross(dir).normalize();
    let lift = 0.3;
    let mut m = mover(&g, &style, MoverOptions::default());
    let lm = m.layer_mut(0).unwrap();
    for k in 0..lm.style_count() {
        let rest = lm.rest(k).to_vec();
        lm.set_sculpt(k, &flat(&rotate_about_root(&rest, axis, -lift)))
            .unwrap();
    }
    let out = apply_layer(&m, &g, 0);
    let err = max_error_vs_rotated(c, &out, axis, -lift);
    assert!(err < 2e-6, "lift: {err}");
}

#[test]
fn decoding_at_a_style_root_returns_the_style_guide() {
    let g = fixture_groom(grid_mesh(12, |x, y| 0.1 * x * y), 200, 8, 22);
    let style = every_nth(&g, 9);
    let mut m = mover(&g, &style, MoverOptions::default());
    let lm = m.layer_mut(0).unwrap();
    let rest = lm.rest(2).to_vec();
    let sc = rotate_about_root(&rest, DVec3::new(0.2, 0.4, 1.0), 0.7);
    lm.set_sculpt(2, &flat(&sc)).unwrap();
    let src = style[0][2] as usize;
    let roots = &g.layers[0].roots;
    let (r, s) = lm
        .interpolated_at(
            &g.scalp,
            roots.triangle[src] as usize,
            roots.uv[2 * src] as f64,
            roots.uv[2 * src + 1] as f64,
        )
        .unwrap();
    let len = g.layers[0].curves.length(src);
    for i in 0..rest.len() {
        assert!(
            r[i].distance(rest[i]) < 1e-6 * len + 1e-7,
            "rest point {i}: {}",
            r[i].distance(rest[i])
        );
        assert!(
            s[i].distance(sc[i]) < 1e-6 * len + 1e-7,
            "sculpt point {i}: {}",
            s[i].distance(sc[i])
        );
    }
}

#[test]
fn pre_simulation_on_a_posed_scalp_rides_the_pose() {
    let g = fixture_groom(grid_mesh(10, |x, y| 0.15 * (2.0 * x).sin() * y), 150, 8, 23);
    let style = every_nth(&g, 8);
    let mut m = mover(&g, &style, MoverOptions::default());
    let lm = m.layer_mut(0).unwrap();
    for k in 0..lm.style_count() {
        let rest = lm.rest(k).to_vec();
        lm.set_sculpt(
            k,
            &flat(&rotate_about_root(&rest, DVec3::new(0.1, 0.3, 1.0), 0.5)),
        )
        .unwrap();
    }
    let c = &g.layers[0].curves;
    let roots = &g.layers[0].roots;
    let at_rest = apply_layer(&m, &g, 0);
    // A rigid pose of the scalp.
    let rot = DMat3::from_axis_angle(DVec3::new(0.3, 1.0, 0.2).normalize(), 0.9);
    let t = DVec3::new(0.5, -0.1, 0.3);
    let moved = |v: &[f32]| -> Vec<f32> {
        v.chunks_exact(3)
            .flat_map(|p| {
                let q = rot * DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64) + t;
                [q.x as f32, q.y as f32, q.z as f32]
            })
            .collect()
    };
    let topo = g.scalp.topology();
    let posed = crate::mesh::PolyMesh::new(
        topo.face_offsets().to_vec(),
        topo.face_vertices().to_vec(),
        moved(g.scalp.positions()),
    )
    .unwrap();
    let warped = warp_to_pose(&g.scalp, &posed, roots, c).unwrap();
    let want_warp = moved(c.points());
    let werr = warped
        .iter()
        .zip(&want_warp)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f32, f32::max);
    assert!(
        werr < 2e-6,
        "warp of a rigid pose is the rigid motion: {werr}"
    );
    let mut out = vec![0.0; warped.len()];
    m.layer(0)
        .unwrap()
        .apply_posed(&posed, roots, c.offsets(), &warped, &mut out)
        .unwrap();
    let want = moved(&at_rest);
    let err = out
        .iter()
        .zip(&want)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f32, f32::max);
    assert!(err < 1e-5, "the sculpt rides the pose: {err}");
    // A non-rigid pose (a bend): roots stay on the posed scalp and the sculpt still applies.
    let bent: Vec<f32> = g
        .scalp
        .positions()
        .chunks_exact(3)
        .flat_map(|p| [p[0], p[1], p[2] + 0.2 * p[0] * p[0]])
        .collect();
    let bent = crate::mesh::PolyMesh::new(
        topo.face_offsets().to_vec(),
        topo.face_vertices().to_vec(),
        bent,
    )
    .unwrap();
    let warped = warp_to_pose(&g.scalp, &bent, roots, c).unwrap();
    m.layer(0)
        .unwrap()
        .apply_posed(&bent, roots, c.offsets(), &warped, &mut out)
        .unwrap();
    for r in 0..c.len() {
        let k = 3 * c.offsets()[r] as usize;
        let x = bent.triangle_point(
            roots.triangle[r] as usize,
            roots.uv[2 * r] as f64,
            roots.uv[2 * r + 1] as f64,
        );
        assert!(
            (DVec3::new(out[k] as f64, out[k + 1] as f64, out[k + 2] as f64) - x).length() < 1e-6
        );
    }
    let other = grid_mesh(4, |_, _| 0.0);
    assert!(warp_to_pose(&g.scalp, &other, roots, c).is_err());
}

/// The interpolation sums in `f32` lanes ([`encode::accumulate`]): on a real
/// layer, every interpolated channel is the `f64` sum of the same terms to
/// within the rounding of `f32` sums (`(m + 3) · 2⁻²⁴ · Σ |term|` for `m`
/// influences), for the rest and for a sculpt.
#[test]
fn the_f32_interpolation_is_the_f64_sum_to_its_rounding() {
    let (_, _, m, l, _) = back_layer_turned();
    let lm = m.layer(l).unwrap();
    let Weights::Surface(s) = &lm.weights else {
        panic!("surface weights");
    };
    let inf = &s.influences;
    let segs = lm.segs;
    let mut worst = 0.0f64;
    for (enc, got) in [
        (&lm.rest_enc, &lm.rest_at_sim),
        (&lm.sculpt_enc, &lm.sculpt_at_sim),
    ] {
        for r in 0..lm.sim_count() {
            let count = inf.row(r).count() as f64;
            for j in 0..segs {
                let (mut sum, mut size) = ([0.0f64; 4], [0.0f64; 4]);
                for k in inf.row(r) {
                    let e = enc[inf.style[k] as usize * segs + j];
                    let (or, oi, w) = (inf.omega[k].re, inf.omega[k].im, inf.w[k]);
                    let terms = [
                        [or * e[0], -oi * e[1]],
                        [or * e[1], oi * e[0]],
                        [w * e[2], 0.0],
                        [w.abs() * e[3], 0.0],
                    ];
                    for c in 0..4 {
                        sum[c] += terms[c][0] + terms[c][1];
                        size[c] += terms[c][0].abs() + terms[c][1].abs();
                    }
                }
                let x = got[r * segs + j];
                for c in 0..4 {
                    let bound = (count + 3.0) * f32::EPSILON as f64 / 2.0 * size[c];
                    let off = (x[c] as f64 - sum[c]).abs();
                    assert!(
                        off <= bound,
                        "row {r} segment {j} channel {c}: {} against {} (bound {bound})",
                        x[c],
                        sum[c]
                    );
                    if size[c] > 0.0 {
                        worst = worst.max(off / size[c]);
                    }
                }
            }
        }
    }
    assert!(worst > 0.0, "the sums are f32: some channel rounds");
}
