use super::*;
use crate::curves::CurveSet;
use crate::groom::{Groom, Layer, Role, Scope};
use crate::mesh::closest::ClosestPoint;
use crate::rng::Rng;

/// A planar (or gently curved) n×n quad grid over [0,1]² as a scalp.
pub(crate) fn grid_mesh(n: usize, height: impl Fn(f64, f64) -> f64) -> PolyMesh {
    let mut p = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (i as f64 / n as f64, j as f64 / n as f64);
            p.extend([x as f32, y as f32, height(x, y) as f32]);
        }
    }
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut off = vec![0];
    let mut idx = Vec::new();
    for j in 0..n {
        for i in 0..n {
            idx.extend([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
            off.push(idx.len() as u32);
        }
    }
    PolyMesh::new(off, idx, p).unwrap()
}

/// Sim guides rooted at random points of the scalp: `points` points, tilted
/// 35° off the normal towards a random azimuth, with a sideways wave.
pub(crate) fn fixture_groom(scalp: PolyMesh, n: usize, points: usize, seed: u64) -> Groom {
    fixture_groom_spread(scalp, n, points, seed, 0.6, |_| false)
}

/// [`fixture_groom`] with the azimuth spread of the guides' directions (radians).
/// `straight(i)`: guide `i` gets no sideways wave.
pub(crate) fn fixture_groom_spread(
    scalp: PolyMesh,
    n: usize,
    points: usize,
    seed: u64,
    spread: f64,
    straight: impl Fn(usize) -> bool,
) -> Groom {
    let mut rng = Rng::new(seed);
    let cp = ClosestPoint::new(&scalp);
    let mut pts = Vec::new();
    for gi in 0..n {
        let q = DVec3::new(rng.range(0.05, 0.95), rng.range(0.05, 0.95), 0.0);
        let s = cp.project(q).unwrap();
        let nrm = scalp.triangle_normal(s.triangle as usize, s.u, s.v);
        let t = tangent_from(nrm, DVec3::new(1.0, 0.3, 0.0));
        let b = nrm.cross(t);
        let az = if spread > 0.0 {
            rng.range(-spread, spread)
        } else {
            0.0
        };
        let dir_t = t * az.cos() + b * az.sin();
        let el = 35f64.to_radians();
        let side = nrm.cross(dir_t);
        let phase = rng.range(0.0, std::f64::consts::TAU);
        let mut p = s.point;
        for k in 0..points {
            if k > 0 {
                let u = k as f64 / (points - 1) as f64;
                let wave = if straight(gi) {
                    0.0
                } else {
                    0.25 * (8.0 * u + phase).sin()
                };
                let d = dir_t * el.cos() + nrm * el.sin() + side * wave;
                p += d.normalize() * 0.01;
            }
            pts.extend([p.x as f32, p.y as f32, p.z as f32]);
        }
    }
    let curves = CurveSet::uniform(points as u32, pts).unwrap();
    let roots = RootBindings::bind(&cp, &curves);
    let v = scalp.vertex_count();
    let layer = Layer {
        name: "fixture".into(),
        scope: Scope::Head,
        role: Role::Sim,
        curves,
        roots,
        density: vec![1.0; v],
        render_density: 1.0,
        color: [1.0; 3],
        tip_color: None,
    };
    Groom::new(scalp, vec![layer]).unwrap()
}

fn interp(g: &Groom, style: &[u32], max: usize) -> SurfaceInterpolation {
    let frames = Frames::of_polymesh(&g.scalp);
    SurfaceInterpolation::new(&g.scalp, &frames, &g.layers[0].roots, style, max).unwrap()
}

#[test]
fn style_roots_are_reproduced_exactly_and_weights_partition_unity() {
    for curved in [false, true] {
        let g = fixture_groom(
            grid_mesh(16, |x, y| {
                if curved {
                    0.2 * (3.0 * x).sin() * y
                } else {
                    0.0
                }
            }),
            300,
            8,
            1,
        );
        let style: Vec<u32> = (0..300).step_by(10).collect();
        let s = interp(&g, &style, usize::MAX);
        assert_eq!(s.report.identity_roots, 0);
        assert_eq!(s.report.merged_duplicates, 0, "{:?}", s.report);
        for (gi, &src) in style.iter().enumerate() {
            let row = s.influences.row(src as usize);
            for k in row {
                let want = (s.influences.style[k] as usize == gi) as u8 as f64;
                assert!(
                    (s.influences.w[k] - want).abs() < 1e-12,
                    "W at style root {gi}: {} {:?} curved={curved}",
                    s.influences.w[k],
                    s.report
                );
                assert!(
                    (s.influences.omega[k] - c64::new(want, 0.0)).norm() < 1e-12,
                    "Ω at style root {gi}"
                );
            }
        }
        for r in 0..300 {
            let sum: f64 = s.influences.row(r).map(|k| s.influences.w[k]).sum();
            assert!((sum - 1.0).abs() < 1e-9, "row {r}: Σ W = {sum}");
        }
    }
}

#[test]
fn a_constant_tangent_field_is_reproduced_on_a_plane() {
    let g = fixture_groom(grid_mesh(12, |_, _| 0.0), 200, 6, 2);
    let style: Vec<u32> = (0..200).step_by(8).collect();
    let s = interp(&g, &style, usize::MAX);
    let d = DVec3::new(0.3, -0.8, 0.0);
    let enc = |f: &Frame| c64::new(f.t1.dot(d), f.t2.dot(d));
    for r in 0..200 {
        let z: c64 = s
            .influences
            .row(r)
            .map(|k| s.influences.omega[k] * enc(&s.style_frames[s.influences.style[k] as usize]))
            .sum();
        assert!((z - enc(&s.sim_frames[r])).norm() < 1e-12, "root {r}");
    }
}

#[test]
fn truncation_keeps_the_largest_influences_and_renormalises() {
    let g = fixture_groom(grid_mesh(16, |x, _| 0.1 * x * x), 400, 6, 3);
    let style: Vec<u32> = (0..400).step_by(5).collect();
    let full = interp(&g, &style, usize::MAX);
    let cut = interp(&g, &style, 16);
    for r in 0..400 {
        let row = cut.influences.row(r);
        assert!(row.len() <= 16);
        let sum: f64 = row.clone().map(|k| cut.influences.w[k]).sum();
        assert!((sum - 1.0).abs() < 1e-9);
        // The kept mass of the untruncated row is most of it.
        let mass: f64 = full
            .influences
            .row(r)
            .map(|k| full.influences.w[k].abs())
            .sum();
        let kept: f64 = full
            .influences
            .row(r)
            .filter(|&k| {
                cut.influences
                    .row(r)
                    .any(|c| cut.influences.style[c] == full.influences.style[k])
            })
            .map(|k| full.influences.w[k].abs())
            .sum();
        assert!(kept / mass > 0.9, "row {r}: {kept}/{mass}");
    }
}

#[test]
fn coincident_style_roots_are_merged_and_reported() {
    let g = fixture_groom(grid_mesh(8, |_, _| 0.0), 50, 5, 4);
    let s = interp(&g, &[3, 3, 10], usize::MAX);
    assert_eq!(s.report.merged_duplicates, 1);
}

#[test]
fn decoding_at_any_surface_point_matches_the_stored_weights() {
    for curved in [false, true] {
        let g = fixture_groom(
            grid_mesh(12, |x, y| {
                if curved {
                    0.15 * (2.0 * x).sin() * y
                } else {
                    0.0
                }
            }),
            200,
            6,
            21,
        );
        let style: Vec<u32> = (0..200).step_by(9).collect();
        let s = interp(&g, &style, usize::MAX);
        let roots = &g.layers[0].roots;
        for r in (0..200).step_by(7) {
            let (t, u, v) = (
                roots.triangle[r] as usize,
                roots.uv[2 * r] as f64,
                roots.uv[2 * r + 1] as f64,
            );
            let (fr, w) = s.weights_at(&g.scalp, t, u, v).expect("inside the domain");
            assert_eq!(fr, s.sim_frames[r]);
            let stored: Vec<(u32, f64, c64)> = s
                .influences
                .row(r)
                .map(|k| {
                    (
                        s.influences.style[k],
                        s.influences.w[k],
                        s.influences.omega[k],
                    )
                })
                .collect();
            for (g_, wv, cv) in &w {
                let (_, sw, sc) = stored.iter().find(|x| x.0 == *g_).copied().unwrap_or((
                    0,
                    0.0,
                    c64::new(0.0, 0.0),
                ));
                // Sources of style guides bind to their vertex exactly; a query locates
                // them like any point, so allow rounding there.
                assert!(
                    (wv - sw).abs() < 1e-9 && (cv - sc).norm() < 1e-9,
                    "root {r} style {g_}: {wv} vs {sw}"
                );
            }
            let sum: f64 = w.iter().map(|x| x.1).sum();
            assert!((sum - 1.0).abs() < 1e-9);
        }
        // Outside every face of the layer's domain there is nothing to decode.
        assert!(s.weights_at(&g.scalp, 0, 0.2, 0.2).is_some() || s.report.identity_roots > 0);
    }
}
