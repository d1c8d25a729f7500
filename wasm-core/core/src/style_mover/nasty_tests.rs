//! The mover on production-like broken scalps ([`crate::mesh::nasty`]): a
//! curved head with each defect alone and all of them together, read into
//! Tuft's repaired working copy. On every one the invariants I1–I5 and
//! I7–I11 hold (I6 and I6b need a planar scalp; they are tested on the plane
//! in `tests.rs`), and the mover beats every kernel baseline of the
//! ground-truth protocol.
use super::protocol::{build, run, Fixture, METHODS};
use super::tests::{apply_layer, flat, rotate_about_root};
use super::*;
use crate::curves::CurveSet;
use crate::groom::{Layer, RootBindings};
use crate::mesh::closest::ClosestPoint;
use crate::mesh::nasty::{nasty_head, Defect};
use crate::mesh::PolyMesh;
use crate::progress::NoProgress;
use crate::rng::Rng;
use crate::style_guides::select_style_guides;

/// Every defect alone, then all of them together.
fn defect_sets() -> Vec<(String, Vec<Defect>)> {
    let mut v: Vec<(String, Vec<Defect>)> = vec![("clean".into(), vec![])];
    v.extend(Defect::ALL.iter().map(|&d| (format!("{d:?}"), vec![d])));
    v.push(("all together".into(), Defect::ALL.to_vec()));
    v
}

/// The ground-truth fixture of the curved head on a broken mesh.
pub(super) fn nasty_fixture(defects: &[Defect], roots: usize) -> Fixture {
    let raw = nasty_head(64, 40, defects, 11);
    let (mesh, _) = PolyMesh::repaired(raw.offsets, raw.vertices, raw.positions).expect("repaired");
    let mut rng = Rng::new(32);
    let roots: Vec<DVec3> = (0..roots)
        .map(|_| {
            let y = rng.range(-0.75, 0.95);
            let a = rng.range(0.0, std::f64::consts::TAU);
            let rho = (1.0 - y * y).sqrt();
            DVec3::new(rho * a.cos(), y, rho * a.sin())
        })
        .collect();
    let (groom, truth) = build(
        mesh,
        &roots,
        |_, n| DVec3::NEG_Y - n * n.y + DVec3::new(0.01, 0.0, 0.0),
        |x| (70.0 * x.x).to_radians(),
        |x| (20.0 * (1.0 + x.z) / 2.0).to_radians(),
        6,
    );
    Fixture {
        groom,
        truth,
        below: None,
    }
}

#[test]
fn on_every_broken_head_the_mover_beats_every_kernel_baseline() {
    for (name, set) in defect_sets() {
        let f = nasty_fixture(&set, 2000);
        let (mover, drift) = run(&f, 5.0, Method::Mover);
        assert_eq!(drift, 0.0, "{name}: I1 identity drift");
        assert!(
            mover.shape.max.is_finite() && mover.length.max.is_finite(),
            "{name}"
        );
        let mut best_m1 = f64::INFINITY;
        let mut best_m3 = f64::INFINITY;
        for (_, method) in &METHODS[1..] {
            let (k, _) = run(&f, 5.0, *method);
            best_m1 = best_m1.min(k.shape.mean);
            best_m3 = best_m3.min(k.length.mean);
        }
        println!(
            "{name}: mover M1 {:.2}% (best kernel {:.2}%), M3 {:.3}% (best kernel {:.3}%)",
            100.0 * mover.shape.mean,
            100.0 * best_m1,
            100.0 * mover.length.mean,
            100.0 * best_m3
        );
        assert!(
            mover.shape.mean < best_m1,
            "{name}: M1 {} vs {best_m1}",
            mover.shape.mean
        );
        assert!(
            mover.length.mean < best_m3,
            "{name}: M3 {} vs {best_m3}",
            mover.length.mean
        );
    }
}

/// The groom with every point (scalp and curves) moved by `f`, bound where it was.
fn mapped(g: &Groom, f: impl Fn(DVec3) -> DVec3) -> Groom {
    let map = |p: &[f32]| -> Vec<f32> {
        p.chunks_exact(3)
            .flat_map(|c| {
                let q = f(DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64));
                [q.x as f32, q.y as f32, q.z as f32]
            })
            .collect()
    };
    let t = g.scalp.topology();
    let mesh = PolyMesh::new(
        t.face_offsets().to_vec(),
        t.face_vertices().to_vec(),
        map(g.scalp.positions()),
    )
    .expect("mapped mesh");
    let layers = g
        .layers
        .iter()
        .map(|l| {
            let curves =
                CurveSet::new(l.curves.offsets().to_vec(), map(l.curves.points())).expect("curves");
            // The bindings move with everything else (a root on the edge of a
            // hole may otherwise re-bind to the other face by a rounding).
            Layer {
                curves,
                ..l.clone()
            }
        })
        .collect();
    Groom::new(mesh, layers).expect("groom")
}

/// Splits the fixture's one layer into two (even and odd curves), for I8.
fn two_layers(g: &Groom) -> Groom {
    let l = &g.layers[0];
    let cp = ClosestPoint::new(&g.scalp);
    let half = |parity: usize, name: &str| {
        let mut off = vec![0u32];
        let mut pts = Vec::new();
        for c in (parity..l.curves.len()).step_by(2) {
            let (a, b) = (
                l.curves.offsets()[c] as usize,
                l.curves.offsets()[c + 1] as usize,
            );
            pts.extend_from_slice(&l.curves.points()[3 * a..3 * b]);
            off.push((pts.len() / 3) as u32);
        }
        let curves = CurveSet::new(off, pts).expect("curves");
        Layer {
            name: name.into(),
            roots: RootBindings::bind(&cp, &curves),
            curves,
            ..l.clone()
        }
    };
    Groom::new(g.scalp.clone(), vec![half(0, "even"), half(1, "odd")]).expect("groom")
}

/// Sculpts every style guide of layer `l` by `f` of its rest points.
fn sculpt_all(
    m: &mut StyleMover,
    l: usize,
    f: impl Fn(usize, &[DVec3]) -> Vec<DVec3>,
) -> Vec<Vec<DVec3>> {
    let lm = m.layer_mut(l).unwrap();
    (0..lm.style_count())
        .map(|k| {
            let rest = lm.rest(k).to_vec();
            let s = f(k, &rest);
            lm.set_sculpt(k, &flat(&s)).unwrap();
            s
        })
        .collect()
}

fn comb(k: usize, rest: &[DVec3]) -> Vec<DVec3> {
    rotate_about_root(rest, DVec3::new(0.3, 1.0, 0.2), 0.4 + 0.01 * k as f64)
}

fn max_dist(a: &[f32], b: &[f32], f: impl Fn(DVec3) -> DVec3) -> f64 {
    a.chunks_exact(3)
        .zip(b.chunks_exact(3))
        .map(|(p, q)| {
            let want = f(DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64));
            want.distance(DVec3::new(q[0] as f64, q[1] as f64, q[2] as f64))
        })
        .fold(0.0, f64::max)
}

#[test]
fn on_every_broken_head_the_invariants_hold() {
    for (name, set) in defect_sets() {
        let g = nasty_fixture(&set, 260).groom;
        let style = select_style_guides(&g, 8.0, 1).unwrap();
        let new = |g: &Groom, style: &[Vec<u32>]| {
            StyleMover::new(g, style, MoverOptions::default(), &mut NoProgress).unwrap()
        };
        let c = &g.layers[0].curves;

        // I1: no sculpt → the sim guides bitwise.
        let mut m = new(&g, &style);
        assert_eq!(apply_layer(&m, &g, 0), c.points(), "{name}: I1");

        // I2: a style guide's source becomes its sculpt; I10: determinism.
        let sculpts = sculpt_all(&mut m, 0, comb);
        let out = apply_layer(&m, &g, 0);
        assert!(out.iter().all(|x| x.is_finite()), "{name}: finite");
        for (k, &src) in style[0].iter().enumerate() {
            let len = c.length(src as usize);
            for i in 0..c.curve_len(src as usize) {
                let q = 3 * (c.offsets()[src as usize] as usize + i);
                let got = DVec3::new(out[q] as f64, out[q + 1] as f64, out[q + 2] as f64);
                assert!(
                    got.distance(sculpts[k][i]) < 1e-5 * len.max(1.0) + 2e-6,
                    "{name}: I2 style {k}"
                );
            }
        }
        let mut again = new(&g, &style);
        sculpt_all(&mut again, 0, comb);
        assert_eq!(apply_layer(&again, &g, 0), out, "{name}: I10");

        // I3 / I7: all style guides lengthened by σ → every sim segment scaled by σ.
        let sigma = 1.3;
        let mut m = new(&g, &style);
        sculpt_all(&mut m, 0, |_, r| {
            r.iter().map(|p| r[0] + (*p - r[0]) * sigma).collect()
        });
        let out = apply_layer(&m, &g, 0);
        let mut worst = 0.0f64;
        for r in 0..c.len() {
            for i in 1..c.curve_len(r) {
                let q = 3 * (c.offsets()[r] as usize + i);
                let p = |k: usize| DVec3::new(out[k] as f64, out[k + 1] as f64, out[k + 2] as f64);
                let rest = c.point(r, i).distance(c.point(r, i - 1));
                let got = p(q).distance(p(q - 3));
                worst = worst.max((got / (sigma * rest) - 1.0).abs());
            }
        }
        assert!(worst < 1e-4, "{name}: I3/I7 segment ratio error {worst}");

        // I4: rigid motion; I5: uniform scale.
        let rot = DMat3::from_axis_angle(DVec3::new(1.0, 2.0, 0.5).normalize(), 0.8);
        let t = DVec3::new(0.3, -0.2, 0.7);
        for (what, f, tol) in [
            (
                "I4 rigid",
                Box::new(move |p: DVec3| rot * p + t) as Box<dyn Fn(DVec3) -> DVec3>,
                2e-5,
            ),
            ("I5 scale", Box::new(|p: DVec3| 2.5 * p), 5e-5),
        ] {
            let g2 = mapped(&g, &f);
            let mut m2 = new(&g2, &style);
            let mut m1 = new(&g, &style);
            sculpt_all(&mut m1, 0, comb);
            let lin = |v: DVec3| f(v) - f(DVec3::ZERO);
            sculpt_all(&mut m2, 0, |k, r| {
                // The same sculpt, moved: comb about the moved axis.
                let axis = lin(DVec3::new(0.3, 1.0, 0.2));
                rotate_about_root(r, axis, 0.4 + 0.01 * k as f64)
            });
            let a = apply_layer(&m1, &g, 0);
            let b = apply_layer(&m2, &g2, 0);
            let err = max_dist(&a, &b, &f);
            assert!(err < tol, "{name}: {what} {err}");
        }

        // I9: the order of style guides does not matter.
        let mut rev = style.clone();
        rev[0].reverse();
        let mut m1 = new(&g, &style);
        let mut m2 = new(&g, &rev);
        sculpt_all(&mut m1, 0, comb);
        let n = rev[0].len();
        sculpt_all(&mut m2, 0, |k, r| comb(n - 1 - k, r));
        let err = max_dist(&apply_layer(&m1, &g, 0), &apply_layer(&m2, &g, 0), |p| p);
        assert!(err < 1e-6, "{name}: I9 {err}");

        // I8: editing one layer never changes another.
        let g2 = two_layers(&g);
        let style2 = select_style_guides(&g2, 8.0, 1).unwrap();
        let mut m = new(&g2, &style2);
        let odd = apply_layer(&m, &g2, 1);
        sculpt_all(&mut m, 0, comb);
        assert_ne!(apply_layer(&m, &g2, 0), g2.layers[0].curves.points());
        assert_eq!(apply_layer(&m, &g2, 1), odd, "{name}: I8");

        // I11: resampling a curve to its own point count is a no-op.
        for r in 0..c.len().min(20) {
            let p: Vec<DVec3> = (0..c.curve_len(r)).map(|i| c.point(r, i)).collect();
            assert_eq!(resample(&p, p.len()), p, "{name}: I11");
        }
    }
}
