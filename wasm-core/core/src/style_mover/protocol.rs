//! The ground-truth protocol of algorithms.md §7 on two fixtures: a thin fold
//! (two sheets 0.06 apart joined by a half-cylinder) and a curved polygon head
//! (a quad-dominant sphere). A smooth field of comb rotations and lifts over
//! the surface is applied to every sim guide (keeping its own detail); style
//! guides at a percentage carry it; each method reconstructs all sim guides;
//! M1–M4, M7, M8 and M9 are reported over the sim guides that are not style
//! sources.
// The fixtures' waves use 6.28, as when the figures in ARCHITECTURE.md were
// measured; TAU would move them in the last digits.
#![allow(clippy::approx_constant)]
use super::*;
use crate::curves::CurveSet;
use crate::demo::lat_long_mesh;
use crate::groom::{Layer, RootBindings, Scope};
use crate::mesh::closest::ClosestPoint;
use crate::mesh::PolyMesh;
use crate::metrics::{compare, Report};
use crate::progress::NoProgress;
use crate::rng::Rng;
use crate::style_guides::select_style_guides;

pub(super) struct Fixture {
    pub(super) groom: Groom,
    pub(super) truth: Vec<Vec<DVec3>>,
    pub(super) below: Option<Box<dyn Fn(DVec3, f64) -> bool>>,
}

/// Sim guides of `points` points and length 0.3 at the given surface points,
/// tilted 40° off the normal towards `comb(x)`, with a random sideways wave;
/// the ground truth rotates each by `theta(x)` about its normal, then lifts
/// it by `lift(x)`.
pub(super) fn build(
    mesh: PolyMesh,
    roots: &[DVec3],
    comb: impl Fn(DVec3, DVec3) -> DVec3,
    theta: impl Fn(DVec3) -> f64,
    lift: impl Fn(DVec3) -> f64,
    seed: u64,
) -> (Groom, Vec<Vec<DVec3>>) {
    let cp = ClosestPoint::new(&mesh);
    let mut rng = Rng::new(seed);
    let points = 16;
    let mut pts = Vec::new();
    let mut truth = Vec::new();
    for &q in roots {
        let s = cp.project(q).expect("mesh");
        let n = mesh.triangle_normal(s.triangle as usize, s.u, s.v);
        let t = crate::operators::frames::tangent_from(n, comb(s.point, n));
        let side = n.cross(t);
        let el = 40f64.to_radians();
        let (amp, freq, ph) = (
            rng.range(0.1, 0.3),
            rng.range(2.0, 4.0),
            rng.range(0.0, 6.28),
        );
        let mut c = vec![s.point];
        for k in 1..points {
            let u = k as f64 / (points - 1) as f64;
            let d = (t * el.cos() + n * el.sin() + side * (amp * (freq * 6.28 * u + ph).sin()))
                .normalize();
            c.push(c[k - 1] + d * (0.3 / (points - 1) as f64));
        }
        // Ground truth: comb about n by θ, then lift by δ (towards n).
        let comb_r = DMat3::from_axis_angle(n, theta(s.point));
        let combed: Vec<DVec3> = c.iter().map(|p| c[0] + comb_r * (*p - c[0])).collect();
        let dir = combed[1] - combed[0];
        let axis = dir.cross(n).normalize();
        let lift_r = DMat3::from_axis_angle(axis, -lift(s.point));
        truth.push(combed.iter().map(|p| c[0] + lift_r * (*p - c[0])).collect());
        pts.extend(c.iter().flat_map(|p| [p.x as f32, p.y as f32, p.z as f32]));
    }
    let curves = CurveSet::uniform(points as u32, pts).expect("curves");
    let bindings = RootBindings::bind(&cp, &curves);
    let v = mesh.vertex_count();
    let layer = Layer {
        name: "fixture".into(),
        scope: Scope::Head,
        role: Role::Sim,
        curves,
        roots: bindings,
        density: vec![1.0; v],
        render_density: 1.0,
        color: [1.0; 3],
        tip_color: None,
    };
    (Groom::new(mesh, vec![layer]).expect("groom"), truth)
}

fn fold(r: f64) -> Fixture {
    let half = std::f64::consts::PI * r;
    let total = 2.0 + half;
    let at = |s: f64, y: f64| {
        if s < 1.0 {
            DVec3::new(1.0 - s, y, r)
        } else if s < 1.0 + half {
            let a = (s - 1.0) / r;
            DVec3::new(-r * a.sin(), y, r * a.cos())
        } else {
            DVec3::new(s - 1.0 - half, y, -r)
        }
    };
    // A strip: ns × ny quads along the fold.
    let (ns, ny) = (120usize, 28usize);
    let svals: Vec<f64> = (0..=ns).map(|i| total * i as f64 / ns as f64).collect();
    let mut p = Vec::new();
    for j in 0..=ny {
        for &s in &svals {
            let q = at(s, j as f64 / ny as f64);
            p.extend([q.x as f32, q.y as f32, q.z as f32]);
        }
    }
    let id = |i: usize, j: usize| (j * (ns + 1) + i) as u32;
    let (mut off, mut idx) = (vec![0u32], Vec::new());
    for j in 0..ny {
        for i in 0..ns {
            // Oriented so the top sheet's normal is +z (outward of the fold).
            idx.extend([id(i, j), id(i, j + 1), id(i + 1, j + 1), id(i + 1, j)]);
            off.push(idx.len() as u32);
        }
    }
    let mesh = PolyMesh::new(off, idx, p).expect("fold mesh");
    assert!(
        mesh.vertex_normal(id(ns / 8, ny / 2)).z > 0.9,
        "top sheet normal is +z"
    );
    let mut rng = Rng::new(31);
    let roots: Vec<DVec3> = (0..1500)
        .map(|_| at(rng.range(0.02, total - 0.02), rng.range(0.03, 0.97)))
        .collect();
    let s_of = move |x: DVec3| {
        // Arc length along the fold of a surface point.
        if x.z >= r - 1e-6 && x.x >= 0.0 {
            1.0 - x.x
        } else if x.z <= -r + 1e-6 && x.x >= 0.0 {
            1.0 + half + x.x
        } else {
            1.0 + r
                * (-x.x)
                    .atan2(x.z)
                    .rem_euclid(std::f64::consts::TAU)
                    .min(std::f64::consts::PI)
        }
    };
    let (groom, truth) = build(
        mesh,
        &roots,
        |_, _| DVec3::new(0.0, 1.0, 0.0),
        move |x| (60.0 - 120.0 * s_of(x) / total).to_radians(),
        move |x| (25.0 * (std::f64::consts::PI * s_of(x) / total).sin()).to_radians(),
        5,
    );
    Fixture {
        groom,
        truth,
        below: None,
    }
}

pub(super) fn head() -> Fixture {
    let mesh = lat_long_mesh(64, 40, |u, v| {
        let (th, ph) = (u * std::f64::consts::TAU, v * std::f64::consts::PI);
        DVec3::new(ph.sin() * th.cos(), ph.cos(), ph.sin() * th.sin())
    });
    let mut rng = Rng::new(32);
    let roots: Vec<DVec3> = (0..1500)
        .map(|_| {
            let z = rng.range(0.05, 0.95);
            let a = rng.range(0.0, std::f64::consts::TAU);
            let rho = (1.0 - z * z).sqrt();
            DVec3::new(rho * a.cos(), z, rho * a.sin())
        })
        .collect();
    let (groom, truth) = build(
        mesh,
        &roots,
        // Combed down the head (towards −y along the surface).
        |_, n| DVec3::NEG_Y - n * n.y,
        |x| (70.0 * x.x).to_radians(),
        |x| (20.0 * (1.0 + x.z) / 2.0).to_radians(),
        6,
    );
    // Below the scalp = inside the polygon sphere, whose faces sit up to
    // 1 − cos(π/40) ≈ 0.003 inside the unit sphere: allow that sagitta.
    Fixture {
        groom,
        truth,
        below: Some(Box::new(|p: DVec3, len: f64| {
            p.length() < 1.0 - 0.0031 - 1e-3 * len
        })),
    }
}

/// M6 seams: p99 over pairs of sim guides closer than `rho` of
/// `|Δ_a − Δ_b| / d(a, b)` (Δ = mean point displacement of a guide).
fn seam_p99(rest: &[Vec<DVec3>], moved: &[Vec<DVec3>], guides: &[usize], rho: f64) -> f64 {
    let disp = |g: usize| {
        moved[g]
            .iter()
            .zip(&rest[g])
            .map(|(a, b)| *a - *b)
            .sum::<DVec3>()
            / rest[g].len() as f64
    };
    let d: Vec<DVec3> = guides.iter().map(|&g| disp(g)).collect();
    let mut v = Vec::new();
    for a in 0..guides.len() {
        for b in a + 1..guides.len() {
            let dist = rest[guides[a]][0].distance(rest[guides[b]][0]);
            if dist < rho && dist > 0.0 {
                v.push((d[a] - d[b]).length() / dist);
            }
        }
    }
    v.sort_by(f64::total_cmp);
    v.get(((v.len() as f64 * 0.99) as usize).min(v.len().saturating_sub(1)))
        .copied()
        .unwrap_or(0.0)
}

pub(super) fn run(f: &Fixture, pct: f64, method: Method) -> (Report, f64) {
    let g = &f.groom;
    let style = select_style_guides(g, pct, 1).expect("style guides");
    let mut m = StyleMover::new(
        g,
        &style,
        MoverOptions {
            method,
            ..Default::default()
        },
        &mut NoProgress,
    )
    .expect("mover");
    let c = &g.layers[0].curves;
    let lm = m.layer_mut(0).expect("layer");
    // Identity drift (M8) before sculpting.
    let mut out = vec![0.0; c.points().len()];
    lm.apply(c.offsets(), c.points(), &mut out).expect("apply");
    let drift = out
        .iter()
        .zip(c.points())
        .map(|(a, b)| (a - b).abs() as f64)
        .fold(0.0, f64::max);
    for (k, &src) in style[0].iter().enumerate() {
        let pts: Vec<f32> = f.truth[src as usize]
            .iter()
            .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32])
            .collect();
        lm.set_sculpt(k, &pts).expect("sculpt");
    }
    lm.apply(c.offsets(), c.points(), &mut out).expect("apply");
    let got: Vec<Vec<DVec3>> = (0..c.len())
        .map(|r| {
            (c.offsets()[r] as usize..c.offsets()[r + 1] as usize)
                .map(|k| {
                    DVec3::new(
                        out[3 * k] as f64,
                        out[3 * k + 1] as f64,
                        out[3 * k + 2] as f64,
                    )
                })
                .collect()
        })
        .collect();
    let sources: std::collections::HashSet<u32> = style[0].iter().copied().collect();
    let others: Vec<usize> = (0..c.len())
        .filter(|r| !sources.contains(&(*r as u32)))
        .collect();
    let mut report = compare(&got, &f.truth, &others, f.below.as_deref());
    let rest: Vec<Vec<DVec3>> = (0..c.len())
        .map(|r| (0..c.curve_len(r)).map(|i| c.point(r, i)).collect())
        .collect();
    let rho = 0.06;
    report.seam =
        seam_p99(&rest, &got, &others, rho) / seam_p99(&rest, &f.truth, &others, rho).max(1e-300);
    (report, drift)
}

/// M5 leakage across the fold: comb the style guides of the upper sheet by
/// an extra 30°; `Λ` = mean displacement of the lower sheet's sim guides over
/// the mean displacement of the combed style guides.
fn leakage(f: &Fixture, method: Method) -> f64 {
    let g = &f.groom;
    let style = select_style_guides(g, 5.0, 1).expect("style guides");
    let mut m = StyleMover::new(
        g,
        &style,
        MoverOptions {
            method,
            ..Default::default()
        },
        &mut NoProgress,
    )
    .expect("mover");
    let c = &g.layers[0].curves;
    let n = |r: usize| {
        g.scalp.triangle_normal(
            g.layers[0].roots.triangle[r] as usize,
            g.layers[0].roots.uv[2 * r] as f64,
            g.layers[0].roots.uv[2 * r + 1] as f64,
        )
    };
    let lm = m.layer_mut(0).expect("layer");
    let mut delta = 0.0;
    let mut count = 0;
    for (k, &src) in style[0].iter().enumerate() {
        if n(src as usize).z > 0.99 {
            let rest = lm.rest(k).to_vec();
            let r = DMat3::from_axis_angle(DVec3::Z, 30f64.to_radians());
            let moved: Vec<DVec3> = rest.iter().map(|p| rest[0] + r * (*p - rest[0])).collect();
            delta += moved
                .iter()
                .zip(&rest)
                .map(|(a, b)| a.distance(*b))
                .sum::<f64>()
                / rest.len() as f64;
            count += 1;
            lm.set_sculpt(
                k,
                &moved
                    .iter()
                    .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32])
                    .collect::<Vec<_>>(),
            )
            .expect("sculpt");
        }
    }
    let mut out = vec![0.0; c.points().len()];
    lm.apply(c.offsets(), c.points(), &mut out).expect("apply");
    let (mut moved, mut nlow) = (0.0, 0);
    for r in 0..c.len() {
        if n(r).z < -0.99 {
            let (s, e) = (c.offsets()[r] as usize, c.offsets()[r + 1] as usize);
            moved += (s..e)
                .map(|k| {
                    (0..3)
                        .map(|d| (out[3 * k + d] - c.points()[3 * k + d]) as f64)
                        .map(|x| x * x)
                        .sum::<f64>()
                        .sqrt()
                })
                .sum::<f64>()
                / (e - s) as f64;
            nlow += 1;
        }
    }
    (moved / nlow.max(1) as f64) / (delta / count.max(1) as f64)
}

pub(super) const METHODS: [(&str, Method); 5] = [
    ("mover", Method::Mover),
    (
        "KB1 kernel Δ world",
        Method::Kernel(KernelVariant::WorldDelta),
    ),
    (
        "KB2 kernel Δ rotated",
        Method::Kernel(KernelVariant::RotatedDelta { gate: false }),
    ),
    (
        "KB2 + normal gate",
        Method::Kernel(KernelVariant::RotatedDelta { gate: true }),
    ),
    ("KB3 shape", Method::Kernel(KernelVariant::Shape)),
];

fn protocol(name: &str, f: &Fixture) {
    println!("\n{name}: method | M1 mean / p95 / max | M2 deg | M3 mean / max | total len | M4 | M6 | M7 | M8");
    let mut results = Vec::new();
    for (label, method) in METHODS {
        let (r, drift) = run(f, 5.0, method);
        println!(
            "{name} 5%: {label:22} | {:.2}% / {:.2}% / {:.2}% | {:.2} | {:.2}% / {:.2}% | {:.4} | {:.4} | {:.2} | {:.4} | {drift:e}",
            100.0 * r.shape.mean, 100.0 * r.shape.p95, 100.0 * r.shape.max, r.direction_deg,
            100.0 * r.length.mean, 100.0 * r.length.max, r.total_length_ratio, r.detail, r.seam, r.penetration
        );
        results.push((label, r, drift));
    }
    let mover = results[0].1;
    assert_eq!(results[0].2, 0.0, "{name}: M8 identity drift of the mover");
    let best_kernel_m1 = results[1..]
        .iter()
        .map(|x| x.1.shape.mean)
        .fold(f64::INFINITY, f64::min);
    let best_kernel_m3 = results[1..]
        .iter()
        .map(|x| x.1.length.mean)
        .fold(f64::INFINITY, f64::min);
    assert!(
        mover.shape.mean < best_kernel_m1,
        "{name}: mover M1 {} vs best kernel {best_kernel_m1}",
        mover.shape.mean
    );
    assert!(
        mover.length.mean < best_kernel_m3,
        "{name}: mover M3 {} vs best kernel {best_kernel_m3}",
        mover.length.mean
    );
    // M9: the mover improves with more style guides.
    let m9: Vec<f64> = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|&p| run(f, p, Method::Mover).0.shape.mean)
        .collect();
    println!(
        "{name} M9 mover M1 mean at 1/2/5/10%: {:?}",
        m9.iter()
            .map(|x| format!("{:.2}%", 100.0 * x))
            .collect::<Vec<_>>()
    );
    assert!(
        m9[3] < m9[0],
        "{name}: M1 at 10% ({}) should beat 1% ({})",
        m9[3],
        m9[0]
    );
}

#[test]
fn ground_truth_protocol_on_a_thin_fold() {
    let f = fold(0.03);
    protocol("thin fold", &f);
    // M5: leakage from the upper sheet to the lower one, 0.06 apart in space.
    let mut lk = Vec::new();
    for (label, method) in METHODS {
        let l = leakage(&f, method);
        println!("thin fold M5 leakage Λ(lower ← upper) {label}: {l:.4}");
        lk.push(l);
    }
    // The mover's residual leakage travels along the surface, around the bend;
    // spatial kernels leak straight across the gap unless gated by normals.
    assert!(lk[0] < 0.05, "mover leaks across the fold: {}", lk[0]);
    assert!(
        lk[0] < 0.25 * lk[1],
        "mover {} vs world-space kernel {}",
        lk[0],
        lk[1]
    );
}

#[test]
fn ground_truth_protocol_on_a_curved_polygon_head() {
    protocol("curved head", &head());
}
