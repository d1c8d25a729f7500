//! The floor's grid answers as the exact closest-point query does, and the
//! mover's output kept above the scalp (demo and Sintel, a sphere, nasty meshes).

use glam::{DMat3, DVec3};

use super::*;
use crate::brush::bounds_tests::{exact_depth, sintel};
use crate::groom::Groom;
use crate::progress::NoProgress;
use crate::rng::Rng;
use crate::style_mover::{MoverOptions, StyleMover};

fn sphere() -> PolyMesh {
    crate::demo::lat_long_mesh(32, 20, |u, v| {
        let (th, ph) = (u * std::f64::consts::TAU, v * std::f64::consts::PI);
        DVec3::new(ph.sin() * th.cos(), ph.cos(), ph.sin() * th.sin())
    })
}

/// Random points around a mesh, many of them close to its surface.
fn points_near(mesh: &PolyMesh, n: usize, seed: u64) -> Vec<DVec3> {
    let (lo, hi) = mesh.bounds();
    let d = lo.distance(hi);
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|i| {
            if i % 2 == 0 {
                DVec3::new(
                    rng.range(lo.x - 0.3 * d, hi.x + 0.3 * d),
                    rng.range(lo.y - 0.3 * d, hi.y + 0.3 * d),
                    rng.range(lo.z - 0.3 * d, hi.z + 0.3 * d),
                )
            } else {
                // On a triangle, then off it by up to 2 % of the size.
                let t = (rng.next_u64() % mesh.triangles().len() as u64) as usize;
                let (u, v) = (rng.uniform(), rng.uniform());
                let (u, v) = if u + v > 1.0 {
                    (1.0 - u, 1.0 - v)
                } else {
                    (u, v)
                };
                let off = DVec3::new(
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                );
                mesh.triangle_point(t, u, v) + off * 0.02 * d
            }
        })
        .collect()
}

/// The probe is the R*-tree's answer (distance and side), and `above` agrees
/// with it at heights around the clearance.
fn agrees(mesh: &PolyMesh, name: &str, seed: u64) {
    let f = Floor::new(
        mesh,
        0.3 * {
            let (lo, hi) = mesh.bounds();
            lo.distance(hi)
        },
    );
    let cp = ClosestPoint::new(mesh);
    let (mut grid_answers, mut disagree, mut medial) = (0, 0, 0);
    for p in points_near(mesh, 4000, seed) {
        let s = cp.project(p).unwrap();
        let n = mesh.triangle_normal(s.triangle as usize, s.u, s.v);
        let exact = if (p - s.point).dot(n) < 0.0 {
            -s.distance
        } else {
            s.distance
        };
        let d = f.probe(p).unwrap();
        assert!(
            (d.depth.abs() - exact.abs()).abs() < 1e-12,
            "{name}: probe {p}: {} vs {exact}",
            d.depth
        );
        let near = f.grid.near(p);
        grid_answers += near.is_some() as usize;
        // Far from the surface the grid gives the physical side (its cell
        // centre's: no surface lies between them). The closest normal's side
        // differs from it only where two sheets face each other (the medial
        // surface between an ear and the head): there the centre and the
        // point, with no surface between them, get opposite exact sides.
        let flip = match near {
            Some(Near::Far { centre, .. }) => {
                (f.probe(centre).unwrap().depth < 0.0) != (exact < 0.0)
            }
            _ => false,
        };
        medial += flip as usize;
        for height in [-f.grid.h, -1e-4, 0.0, 1e-4, 0.5 * f.grid.h, f.grid.h] {
            // A tie between triangles can change the side only on the surface itself.
            if exact.abs() < 1e-9 || flip {
                continue;
            }
            disagree += (f.above(p, height) != (exact >= height)) as usize;
        }
    }
    assert!(
        grid_answers > 1000,
        "{name}: the grid answered only {grid_answers} of 4000"
    );
    assert_eq!(
        disagree, 0,
        "{name}: `above` disagreed with the exact depth {disagree} times"
    );
    // The demo's ears and eyeballs sink into its head: between such shells a
    // few points sit on the medial surface (6 of 4,000 there).
    assert!(
        medial <= 8,
        "{name}: {medial} of 4000 points on a medial flip"
    );
}

#[test]
fn the_grid_answers_as_the_exact_query_on_a_sphere() {
    agrees(&sphere(), "sphere", 1);
}

#[test]
fn the_grid_answers_as_the_exact_query_on_the_demo_scalp() {
    agrees(&crate::demo::small(0.05).scalp, "demo", 2);
}

#[test]
fn the_grid_answers_as_the_exact_query_on_nasty_meshes() {
    use crate::mesh::nasty::{nasty_head, Defect};
    for i in 0..4u64 {
        let r = nasty_head(24, 16, &Defect::ALL, 20 + i);
        let (mesh, _) = PolyMesh::repaired(r.offsets, r.vertices, r.positions).unwrap();
        // Distances always; sides may differ where flipped faces meet (their
        // normals disagree), so only the distances are checked here.
        let f = Floor::new(&mesh, 0.1);
        let cp = ClosestPoint::new(&mesh);
        for p in points_near(&mesh, 500, 10 + i) {
            let a = f.probe(p).unwrap().depth.abs();
            let b = cp.project(p).unwrap().distance;
            assert!((a - b).abs() < 1e-12, "nasty mesh {i}: {p}: {a} vs {b}");
        }
    }
}

/// Every style guide of every layer turned about its root by `angle` about
/// the axis that tips it over (towards the scalp), then every layer moved.
fn pushed_down(g: &Groom, angle: f64) -> (StyleMover, Vec<Vec<f32>>, Vec<Vec<f32>>) {
    let sets: Vec<Vec<u32>> = g
        .layers
        .iter()
        .map(|l| (0..l.curves.len() as u32).step_by(5).collect())
        .collect();
    let mut m = StyleMover::new(g, &sets, MoverOptions::default(), &mut NoProgress).unwrap();
    let (mut raw, mut kept) = (Vec::new(), Vec::new());
    for (l, layer) in g.layers.iter().enumerate() {
        let current = layer.curves.points().to_vec();
        let (mut a, mut b) = (current.clone(), current.clone());
        if let Ok(lm) = m.layer_mut(l) {
            let pts: Vec<f32> = (0..lm.style_count())
                .flat_map(|k| {
                    let p = lm.rest(k);
                    let chord = (p[p.len() - 1] - p[0]).normalize_or(DVec3::Y);
                    let axis = chord.cross(DVec3::Y).normalize_or(DVec3::X);
                    let r = DMat3::from_axis_angle(axis, angle);
                    p.iter()
                        .flat_map(|q| {
                            let q = p[0] + r * (*q - p[0]);
                            [q.x as f32, q.y as f32, q.z as f32]
                        })
                        .collect::<Vec<_>>()
                })
                .collect();
            let all: Vec<u32> = (0..lm.style_count() as u32).collect();
            lm.set_sculpts(&all, &pts).unwrap();
            lm.apply(layer.curves.offsets(), &current, &mut a).unwrap();
            m.apply(l, layer.curves.offsets(), &current, &mut b)
                .unwrap();
        }
        raw.push(a);
        kept.push(b);
    }
    (m, raw, kept)
}

fn mover_output_stays_above(g: &Groom, name: &str) {
    let (m, raw, kept) = pushed_down(g, 1.2);
    let cp = ClosestPoint::new(&g.scalp);
    let tol = m.floor().tolerance * 1.001;
    let at =
        |b: &[f32], k: usize| DVec3::new(b[3 * k] as f64, b[3 * k + 1] as f64, b[3 * k + 2] as f64);
    let (mut sunk_raw, mut sunk, mut moved) = (0, 0, 0);
    for (l, layer) in g.layers.iter().enumerate() {
        let o = layer.curves.offsets();
        let cur = layer.curves.points();
        for c in 0..layer.curves.len() {
            let (s, e) = (o[c] as usize, o[c + 1] as usize);
            for k in s + 1..e {
                let (p0, pr, pk) = (at(cur, k), at(&raw[l], k), at(&kept[l], k));
                let d0 = exact_depth(g, &cp, p0);
                sunk_raw += (exact_depth(g, &cp, pr) < d0.min(0.0) - tol) as usize;
                if pk == p0 {
                    continue;
                }
                moved += 1;
                let d = exact_depth(g, &cp, pk);
                if d < d0.min(0.0) - tol {
                    sunk += 1;
                }
                // Lifting turns points, it never stretches a segment.
                let (lr, lk) = (
                    at(&raw[l], k).distance(at(&raw[l], k - 1)),
                    pk.distance(at(&kept[l], k - 1)),
                );
                let (ls, lc) = (lr, at(cur, k).distance(at(cur, k - 1)));
                assert!(
                    (lk - ls).abs() <= 1e-4 * ls + 1e-6 || (lk - lc).abs() <= 1e-4 * lc + 1e-6,
                    "{name}: layer {l} curve {c} segment {k}: length {lk}, moved {ls}, rest {lc}"
                );
            }
        }
    }
    assert!(
        sunk_raw > 100,
        "{name}: the push sank only {sunk_raw} points (not a test of the floor)"
    );
    assert!(moved > 1000, "{name}: only {moved} points moved");
    assert_eq!(
        sunk, 0,
        "{name}: {sunk} moved points below the scalp ({sunk_raw} without the floor)"
    );
}

#[test]
fn the_movers_output_stays_above_the_demo_scalp() {
    mover_output_stays_above(&crate::demo::small(0.05), "demo");
}

#[test]
fn the_movers_output_stays_above_sintels_scalp() {
    mover_output_stays_above(&sintel(), "sintel");
}

#[test]
fn keeping_twice_changes_nothing_and_unmoved_rows_are_untouched() {
    let g = crate::demo::small(0.05);
    let (m, _, kept) = pushed_down(&g, 1.2);
    for (l, layer) in g.layers.iter().enumerate() {
        let o = layer.curves.offsets();
        let rows: Vec<u32> = (0..layer.curves.len() as u32).collect();
        let mut again = kept[l].clone();
        m.floor()
            .keep_rows_above(o, layer.curves.points(), &mut again, &rows, None);
        assert_eq!(again, kept[l], "layer {l}: a second pass moved points");
        // Nothing moved: nothing changes.
        let cur = layer.curves.points().to_vec();
        let mut same = cur.clone();
        let r = m.floor().keep_rows_above(o, &cur, &mut same, &rows, None);
        assert_eq!(same, cur);
        assert_eq!(r, FloorReport::default());
    }
}

/// The floor's contract, with or without anchors: every point of a row it
/// did not put back is where it was, or above the surface as its normal
/// tells (at the height [`Floor::keep`] asks), or at least the clearance from
/// the surface (a point the walk knows it reached without crossing it). The
/// anchors spare queries; their answer is the walk's physical one, so the
/// output is the same but for rare rows (a point that moved from above one
/// sheet to under another without crossing either: a medial point, which the
/// normal calls below). One set of anchors per layer goes through small and
/// large turns one after another (moving where the floor found points clear),
/// from rest and from a `current` off them; the demo and Sintel.
#[test]
fn the_floors_contract_holds_with_anchors_and_they_rarely_change_it() {
    let cases: Vec<(&str, Groom)> = vec![("demo", crate::demo::small(0.05)), ("sintel", sintel())];
    let at =
        |b: &[f32], k: usize| DVec3::new(b[3 * k] as f64, b[3 * k + 1] as f64, b[3 * k + 2] as f64);
    let (mut rows_seen, mut differ) = (0usize, 0usize);
    for (name, g) in &cases {
        let cp = ClosestPoint::new(&g.scalp);
        let anchors: Vec<Anchors> = g
            .layers
            .iter()
            .map(|l| Anchors::new(l.curves.points()))
            .collect();
        for angle in [0.05, 0.1, 0.4, 0.45, 1.2, -0.8, -0.7] {
            let (m, raw, _) = pushed_down(g, angle);
            let f = m.floor();
            for (l, layer) in g.layers.iter().enumerate() {
                let o = layer.curves.offsets();
                let rows: Vec<u32> = (0..layer.curves.len() as u32).collect();
                let shifted: Vec<f32> = layer
                    .curves
                    .points()
                    .iter()
                    .enumerate()
                    .map(|(i, v)| v + if i % 3 == 1 { 0.002 } else { 0.0 })
                    .collect();
                for current in [layer.curves.points(), &shifted[..]] {
                    let mut plain = raw[l].clone();
                    f.keep_rows_above(o, current, &mut plain, &rows, None);
                    for pass in 0..3 {
                        let mut out = raw[l].clone();
                        let a = (pass > 0).then_some(&anchors[l]);
                        f.keep_rows_above(o, current, &mut out, &rows, a);
                        for c in 0..layer.curves.len() {
                            let (s, e) = (o[c] as usize, o[c + 1] as usize);
                            if pass > 0 {
                                rows_seen += 1;
                                differ += (s..e).any(|k| at(&plain, k) != at(&out, k)) as usize;
                            }
                            if (s..e).all(|k| at(&out, k) == at(current, k)) {
                                continue;
                            }
                            let strand: f64 = (s + 1..e)
                                .map(|k| at(current, k).distance(at(current, k - 1)))
                                .sum();
                            let clearance = FLOOR_CLEARANCE * strand;
                            let need = clearance - f.tolerance;
                            for k in s + 1..e {
                                let (p, before) = (at(&out, k), at(current, k));
                                if p == before {
                                    continue;
                                }
                                let (want, slack) = f.keep(exact_depth(g, &cp, before), clearance);
                                let depth = exact_depth(g, &cp, p);
                                let dist = cp.project(p).unwrap().distance;
                                assert!(
                                    depth >= want - slack - 1e-6 || dist >= need - 1e-6,
                                    "{name} angle {angle} layer {l} curve {c} point {k} pass {pass}: depth {depth} (wants {want}), {dist} from the surface (< {need})"
                                );
                            }
                        }
                    }
                }
            }
        }
        // Every anchor still promises no more than the exact distance.
        for (l, a) in anchors.iter().enumerate() {
            for (k, x) in a.at.lock().unwrap().iter().enumerate() {
                if x[3].is_nan() {
                    continue;
                }
                let d = cp.project(anchor_point(x)).unwrap().distance;
                assert!(
                    x[3] as f64 <= d + 1e-12,
                    "{name} layer {l} anchor {k}: {} > {d}",
                    x[3]
                );
            }
        }
    }
    assert!(rows_seen > 1000);
    assert!(
        differ * 200 <= rows_seen,
        "the anchors changed {differ} of {rows_seen} rows (more than the medial cases)"
    );
    eprintln!("anchors changed {differ} of {rows_seen} rows");
}

/// A rest anchor's clearance is a lower bound of the exact depth.
#[test]
fn anchor_clearances_are_lower_bounds() {
    let g = sintel();
    let f = Floor::for_groom(&g);
    let cp = ClosestPoint::new(&g.scalp);
    for layer in &g.layers {
        let pts = layer.curves.points();
        for (k, p) in pts.chunks_exact(3).enumerate().step_by(7) {
            let mut a = [p[0], p[1], p[2], f32::NAN];
            let q = anchor_point(&a);
            let c = f.anchor_clearance(&mut a);
            let d = exact_depth(&g, &cp, q);
            assert!(
                c >= 0.0 && c <= d.max(0.0) + 1e-12,
                "point {k}: clearance {c}, depth {d}"
            );
        }
    }
}

/// What the anchors remember of the `current` points that moved points were
/// kept to gives the answers of asking the floor again: one set of anchors
/// keeps its memory through a run of turns and two alternating `current`s
/// (a stroke's steps, then a simulated frame), the other forgets it before
/// each call; the outputs and the anchors agree bit for bit.
#[test]
fn remembering_the_kept_points_gives_the_answers_of_asking_again() {
    let g = crate::demo::small(0.05);
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let (mut remembering, mut forgetting): (Vec<Anchors>, Vec<Anchors>) = (
        g.layers
            .iter()
            .map(|l| Anchors::new(l.curves.points()))
            .collect(),
        g.layers
            .iter()
            .map(|l| Anchors::new(l.curves.points()))
            .collect(),
    );
    let mut hits = 0;
    for (step, angle) in [0.3, 0.32, 0.34, 0.36, 0.8, 0.82].into_iter().enumerate() {
        let (m, raw, _) = pushed_down(&g, angle);
        let f = m.floor();
        for (l, layer) in g.layers.iter().enumerate() {
            let o = layer.curves.offsets();
            let rows: Vec<u32> = (0..layer.curves.len() as u32).collect();
            let shifted: Vec<f32> = layer
                .curves
                .points()
                .iter()
                .enumerate()
                .map(|(i, v)| v + if i % 3 == 2 { 0.001 } else { 0.0 })
                .collect();
            let current = if step < 4 {
                layer.curves.points()
            } else {
                &shifted[..]
            };
            forgetting[l].kept.lock().unwrap().clear();
            let (mut a, mut b) = (raw[l].clone(), raw[l].clone());
            let ra = f.keep_rows_above(o, current, &mut a, &rows, Some(&remembering[l]));
            let rb = f.keep_rows_above(o, current, &mut b, &rows, Some(&forgetting[l]));
            assert_eq!(ra, rb, "step {step} layer {l}: reports");
            assert_eq!(bits(&a), bits(&b), "step {step} layer {l}: outputs");
            let anchor_bits = |x: &mut Anchors| {
                x.at.get_mut()
                    .unwrap()
                    .iter()
                    .flat_map(|p| p.map(f32::to_bits))
                    .collect::<Vec<_>>()
            };
            assert_eq!(
                anchor_bits(&mut remembering[l]),
                anchor_bits(&mut forgetting[l]),
                "step {step} layer {l}: anchors"
            );
            hits += remembering[l]
                .kept
                .get_mut()
                .unwrap()
                .iter()
                .filter(|k| k.found != Found::Nothing)
                .count();
        }
    }
    assert!(hits > 100, "the memory was used ({hits} points remembered)");
}
