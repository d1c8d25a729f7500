//! The brushes' promises on real grooms (the demo creature and Sintel's
//! TressFX hair on her bust), through the mover as the app drives it
//! ([`StyleMover::brush_step`]), over random strokes: the scalp is a floor,
//! comb keeps lengths, grow/shrink stay in their bounds, puff never kinks,
//! smooth settles.

use glam::{DVec2, DVec3};

use super::*;
use crate::groom::Groom;
use crate::progress::NoProgress;
use crate::rng::Rng;
use crate::style_mover::{MoverOptions, StyleMover};

fn demo() -> Groom {
    crate::demo::small(0.05)
}

pub(crate) fn sintel() -> Groom {
    let read = |p: &str| {
        let path = format!(
            "{}/../../tests/fixtures/grooms/sintel/{p}",
            env!("CARGO_MANIFEST_DIR")
        );
        std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
    };
    let doc = crate::io::read(&read("sintel_hair.tfx"), "sintel_hair.tfx").unwrap();
    let (scalp, _) = crate::io::read_mesh(&read("sintel.obj"), "sintel.obj").unwrap();
    doc.into_groom(Some(scalp)).unwrap().groom
}

/// Every 6th sim guide of every layer as a style guide.
fn mover(g: &Groom) -> StyleMover {
    let sets: Vec<Vec<u32>> = g
        .layers
        .iter()
        .map(|l| (0..l.curves.len() as u32).step_by(6).collect())
        .collect();
    StyleMover::new(g, &sets, MoverOptions::default(), &mut NoProgress).unwrap()
}

/// A camera in front of the groom's scalp, 800 × 600.
fn view(g: &Groom, from: DVec3) -> ScreenView {
    let (lo, hi) = g.scalp.bounds();
    let c = (lo + hi) * 0.5;
    let r = lo.distance(hi);
    let eye = c + from.normalize() * 1.6 * r;
    ScreenView::look_at(eye, c, 35.0, (800.0, 600.0), (0.01 * r, 10.0 * r))
}

fn length(p: &[DVec3]) -> f64 {
    p.windows(2).map(|s| s[1].distance(s[0])).sum()
}

fn turning(p: &[DVec3]) -> Vec<f64> {
    let d: Vec<DVec3> = p
        .windows(2)
        .map(|s| (s[1] - s[0]).normalize_or_zero())
        .collect();
    d.windows(2)
        .map(|w| w[0].dot(w[1]).clamp(-1.0, 1.0).acos().to_degrees())
        .collect()
}

/// All style guides' sculpts of every layer: `(layer, guide) → points`.
fn sculpts(m: &StyleMover) -> Vec<Vec<Vec<DVec3>>> {
    m.layers
        .iter()
        .map(|l| match l {
            Some(l) => (0..l.style_count()).map(|g| l.sculpt(g).to_vec()).collect(),
            None => Vec::new(),
        })
        .collect()
}

/// One stroke of `steps` steps of `kind` starting over a random style guide's root.
fn stroke(
    g: &Groom,
    m: &mut StyleMover,
    v: &ScreenView,
    kind: BrushKind,
    rng: &mut Rng,
    id: u64,
    steps: usize,
    strength: f64,
) {
    let li = (0..g.layers.len())
        .filter(|&l| m.layers[l].is_some())
        .nth(rng.next_u64() as usize % g.layers.iter().filter(|_| true).count().max(1));
    let li = li.unwrap_or_else(|| {
        (0..g.layers.len())
            .find(|&l| m.layers[l].is_some())
            .unwrap()
    });
    let lm = m.layers[li].as_ref().unwrap();
    let count = lm.style_count();
    let pick = rng.next_u64() as usize % count;
    let Some((mut at, _)) = v.project(lm.sculpt(pick)[lm.points_per_style_guide() / 2]) else {
        return;
    };
    let guides: Vec<u32> = (0..count as u32).collect();
    let dir = DVec2::new(rng.range(-1.0, 1.0), rng.range(-0.2, 1.0)).normalize_or(DVec2::X);
    for _ in 0..steps {
        let delta = dir * 6.0;
        let b = Brush {
            kind,
            center: at,
            delta,
            radius: 90.0,
            strength,
            falloff: 0.5,
            bend: 0.3,
            ignore_radius: false,
            symmetry: false,
            lie_flat: false,
            drag: false,
            stroke: id,
        };
        m.brush_step(g, li, &guides, v, &b).unwrap();
        at += delta;
    }
}

/// The floor: after random strokes of every brush from three sides, no
/// sculpted point is below the scalp unless it already was (and then no deeper).
fn floor_holds(g: &Groom, name: &str) {
    let closest = crate::mesh::closest::ClosestPoint::new(&g.scalp);
    let mut m = mover(g);
    // The reference: the R*-tree's closest point, not the floor's grid.
    let floor = Floor::for_groom(g);
    let depth = |p: DVec3| exact_depth(g, &closest, p);
    let start = sculpts(&m);
    let mut rng = Rng::new(7);
    let kinds = [
        BrushKind::Comb,
        BrushKind::Rotate,
        BrushKind::Smooth,
        BrushKind::Puff,
        BrushKind::Grow,
    ];
    let mut id = 1;
    for from in [
        DVec3::new(0.0, 0.6, 1.0),
        DVec3::new(1.0, 1.0, 0.2),
        DVec3::new(-0.4, 1.5, -0.6),
    ] {
        let v = view(g, from);
        for k in 0..20 {
            let kind = kinds[k % kinds.len()];
            let strength = if kind == BrushKind::Grow && k % 2 == 0 {
                -1.0
            } else {
                1.0
            };
            stroke(g, &mut m, &v, kind, &mut rng, id, 12, strength);
            id += 1;
        }
    }
    let end = sculpts(&m);
    let tol = floor.tolerance * 1.001;
    let (mut moved, mut below_before, mut below_after) = (0, 0, 0);
    for (a, b) in start.iter().zip(&end) {
        for (ga, gb) in a.iter().zip(b) {
            for (pa, pb) in ga.iter().zip(gb).skip(1) {
                moved += (pa != pb) as usize;
                let (da, db) = (depth(*pa), depth(*pb));
                below_before += (da < -tol) as usize;
                below_after += (db < -tol) as usize;
                assert!(
                    db >= da.min(0.0) - tol,
                    "{name}: a point went {db} deep (was {da})"
                );
            }
        }
    }
    assert!(moved > 500, "{name}: the strokes moved only {moved} points");
    assert!(
        below_after <= below_before,
        "{name}: {below_after} points below the scalp, {below_before} before"
    );
}

#[test]
fn the_scalp_is_a_floor_on_the_demo() {
    floor_holds(&demo(), "demo");
}

#[test]
fn the_scalp_is_a_floor_on_sintel() {
    floor_holds(&sintel(), "sintel");
}

/// Comb, rotate and smooth keep every segment's length (the floor turns
/// points, it does not stretch them); grow stays within its bounds per step
/// and per stroke; puff kinks no strand by more than 15° in a stroke.
fn bounds_hold(g: &Groom, name: &str) {
    let v = view(g, DVec3::new(0.0, 0.7, 1.0));
    let mut rng = Rng::new(11);
    for (id, kind) in [BrushKind::Comb, BrushKind::Rotate, BrushKind::Smooth]
        .into_iter()
        .enumerate()
    {
        let mut m = mover(g);
        let a = sculpts(&m);
        for s in 0..6 {
            stroke(
                g,
                &mut m,
                &v,
                kind,
                &mut rng,
                (10 * id + s) as u64 + 1,
                10,
                1.0,
            );
        }
        let b = sculpts(&m);
        // Sculpts are stored as f32: each step rounds every coordinate (about
        // 1e-7 of the groom's size), so lengths drift by that much per step.
        let (lo, hi) = g.scalp.bounds();
        let allowance = 60.0 * 4.0 * f32::EPSILON as f64 * lo.abs().max(hi.abs()).max_element();
        let mut worst: f64 = 0.0;
        let mut moved = false;
        for (la, lb) in a.iter().zip(&b) {
            for (ga, gb) in la.iter().zip(lb) {
                moved |= ga != gb;
                for (sa, sb) in ga.windows(2).zip(gb.windows(2)) {
                    let (x, y) = (sa[0].distance(sa[1]), sb[0].distance(sb[1]));
                    worst = worst.max((x - y).abs());
                }
            }
        }
        assert!(moved, "{name}: {kind:?} moved nothing");
        assert!(worst <= allowance, "{name}: {kind:?} changed a segment length by {worst} (f32 rounding allows {allowance})");
    }
    // Grow and shrink: one step at most GROW_STEP · |strength|; a stroke at
    // most doubles; shrinking never below SHRINK_MIN of the rest length.
    let f32_slack = {
        let (lo, hi) = g.scalp.bounds();
        64.0 * f32::EPSILON as f64 * lo.abs().max(hi.abs()).max_element()
    };
    for strength in [1.0, -1.0] {
        let mut m = mover(g);
        let rest = sculpts(&m);
        let mut prev = rest.clone();
        for step in 0..60 {
            // One stroke of 60 steps over every guide (the whole screen).
            let b = Brush {
                kind: BrushKind::Grow,
                center: DVec2::new(400.0, 300.0),
                delta: DVec2::ZERO,
                radius: 2000.0,
                strength,
                falloff: 0.0,
                bend: 0.0,
                ignore_radius: true,
                symmetry: false,
                lie_flat: false,
                drag: false,
                stroke: 99,
            };
            for li in 0..g.layers.len() {
                if let Some(lm) = &m.layers[li] {
                    let all: Vec<u32> = (0..lm.style_count() as u32).collect();
                    m.brush_step(g, li, &all, &v, &b).unwrap();
                }
            }
            let now = sculpts(&m);
            for ((lr, lp), ln) in rest.iter().zip(&prev).zip(&now) {
                for ((r, p), n) in lr.iter().zip(lp).zip(ln) {
                    let (lr, lp, ln) = (length(r), length(p), length(n));
                    // f32 storage rounds each of a guide's points by about 1e-7 of the groom's size.
                    assert!(
                        (ln - lp).abs() <= GROW_STEP * lp + f32_slack,
                        "{name}: step {step} changed a length by {}",
                        ln / lp - 1.0
                    );
                    assert!(
                        ln <= GROW_MAX * lr * (1.0 + 1e-5),
                        "{name}: grown to {} × rest",
                        ln / lr
                    );
                    assert!(
                        ln >= SHRINK_MIN * lr * (1.0 - 1e-5),
                        "{name}: shrunk to {} × rest",
                        ln / lr
                    );
                }
            }
            prev = now;
        }
        let total: f64 = prev.iter().flatten().map(|c| length(c)).sum::<f64>()
            / rest.iter().flatten().map(|c| length(c)).sum::<f64>();
        if strength > 0.0 {
            assert!(
                total > 1.9,
                "{name}: a long grow stroke reached {total} × (capped at 2)"
            );
        } else {
            assert!(total < 0.25, "{name}: a long shrink stroke left {total} ×");
        }
    }
    // Puff: no turning angle between consecutive segments grows by more than 15° in a stroke.
    let mut m = mover(g);
    let a = sculpts(&m);
    stroke(g, &mut m, &v, BrushKind::Puff, &mut rng, 500, 40, 1.0);
    let b = sculpts(&m);
    let mut lifted = 0;
    for (la, lb) in a.iter().zip(&b) {
        for (ga, gb) in la.iter().zip(lb) {
            lifted += (ga != gb) as usize;
            for (x, y) in turning(ga).iter().zip(turning(gb)) {
                assert!(
                    y - x <= PUFF_MAX_KINK_DEG,
                    "{name}: puff grew a turn from {x}° to {y}°"
                );
            }
        }
    }
    assert!(lifted > 0, "{name}: puff moved nothing");
}

#[test]
fn brush_bounds_on_the_demo() {
    bounds_hold(&demo(), "demo");
}

#[test]
fn brush_bounds_on_sintel() {
    bounds_hold(&sintel(), "sintel");
}

/// Smooth settles: a second pass over the same strands changes less than the first.
#[test]
fn a_second_smooth_changes_less_than_the_first() {
    for (g, name) in [(demo(), "demo"), (sintel(), "sintel")] {
        let v = view(&g, DVec3::new(0.0, 0.7, 1.0));
        let mut m = mover(&g);
        let b = Brush {
            kind: BrushKind::Smooth,
            center: DVec2::new(400.0, 300.0),
            delta: DVec2::ZERO,
            radius: 2000.0,
            strength: 1.0,
            falloff: 0.0,
            bend: 0.0,
            ignore_radius: true,
            symmetry: false,
            lie_flat: false,
            drag: false,
            stroke: 1,
        };
        let mut change = Vec::new();
        for _ in 0..2 {
            let before = sculpts(&m);
            for li in 0..g.layers.len() {
                if let Some(lm) = &m.layers[li] {
                    let all: Vec<u32> = (0..lm.style_count() as u32).collect();
                    m.brush_step(&g, li, &all, &v, &b).unwrap();
                }
            }
            let after = sculpts(&m);
            let d: f64 = before
                .iter()
                .flatten()
                .flatten()
                .zip(after.iter().flatten().flatten())
                .map(|(a, b)| a.distance(*b))
                .sum();
            change.push(d);
        }
        assert!(change[0] > 0.0, "{name}: smooth moved nothing");
        assert!(
            change[1] < change[0],
            "{name}: the second pass moved {} (the first {})",
            change[1],
            change[0]
        );
    }
}

/// Signed depth over the scalp from the R*-tree alone (independent of the floor's grid).
pub(crate) fn exact_depth(
    g: &Groom,
    closest: &crate::mesh::closest::ClosestPoint,
    p: DVec3,
) -> f64 {
    let s = closest.project(p).unwrap();
    let n = g.scalp.triangle_normal(s.triangle as usize, s.u, s.v);
    if (p - s.point).dot(n) < 0.0 {
        -s.distance
    } else {
        s.distance
    }
}
