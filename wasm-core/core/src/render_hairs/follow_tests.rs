//! Render hairs follow their guides truthfully: on Sintel (ears, a parting)
//! and the demo, no render hair is longer than the longest guide it blends
//! (plus f32 rounding), and none leaves the box of its guides' points by
//! more than the distance to their farthest root plus the turn the core
//! allows (`2 sin(MAX_TURN_DEG / 2)` × the longest guide).

use glam::DVec3;

use super::*;
use crate::progress::NoProgress;

/// The worst, over every hair: its length over its longest weighted guide's,
/// and how far its farthest point is outside the box of its guides' points,
/// less the distance to their farthest root, × that guide length.
pub(crate) fn follow_stats(g: &Groom, hairs: &RenderHairs) -> (f64, f64, usize) {
    let (mut worst_len, mut worst_out, mut n) = (0.0f64, 0.0f64, 0usize);
    for li in 0..g.layers.len() {
        let count = hairs.layer_len(li);
        if count == 0 {
            continue;
        }
        let layer = &g.layers[li];
        let per = layer_points(g, li, 0);
        let pts = expand_layer(g, hairs, li, 0).unwrap();
        let s = hairs.layer_start[li] as usize;
        for h in 0..count {
            let p: Vec<DVec3> = (0..per)
                .map(|i| {
                    let k = 3 * (h * per + i);
                    DVec3::new(pts[k] as f64, pts[k + 1] as f64, pts[k + 2] as f64)
                })
                .collect();
            let root = p[0];
            let (mut lo, mut hi) = (root, root);
            let mut longest = 0.0f64;
            let mut reach = 0.0f64;

            for k in 0..K {
                if hairs.weights[4 * (s + h) + k] == 0 {
                    continue;
                }
                let c = hairs.guides[4 * (s + h) + k] as usize;
                longest = longest.max(layer.curves.length(c));
                let r = layer.curves.root(c);
                reach = reach.max(r.distance(root));
                for i in 0..layer.curves.curve_len(c) {
                    let q = layer.curves.point(c, i);
                    lo = lo.min(q);
                    hi = hi.max(q);
                }
            }
            let len: f64 = p.windows(2).map(|w| w[1].distance(w[0])).sum();
            let out = p
                .iter()
                .map(|q| ((lo - *q).max(*q - hi).max(DVec3::ZERO).length() - reach).max(0.0))
                .fold(0.0, f64::max);
            worst_len = worst_len.max(len / longest.max(1e-12));
            worst_out = worst_out.max(out / longest.max(1e-12));
            n += 1;
        }
    }
    (worst_len, worst_out, n)
}

fn follows(g: &Groom, name: &str, most_out: f64) {
    let hairs = build(g, 20_000, 1, &mut NoProgress).unwrap();
    let (len, out, n) = follow_stats(g, &hairs);
    let bound = 2.0 * (crate::rotation::MAX_TURN_DEG / 2.0).to_radians().sin();
    assert!(n > 19_000, "{name}: {n} hairs ({} dropped)", hairs.dropped);
    assert!(
        len <= 1.0 + 1e-5,
        "{name}: a hair {len} × its longest guide"
    );
    assert!(
        out <= bound + 1e-5,
        "{name}: a hair {out} × its guide's length out of its guides' box"
    );
    assert!(
        out <= most_out,
        "{name}: a hair {out} × its guide's length out of its guides' box"
    );
}

/// Sintel: before the fold rule and the turn cap, hairs near her ears took
/// the shape of guides across the fold, turned sideways: 0.69 × a length out
/// of their guides' box; now 0.12.
#[test]
fn sintels_render_hairs_follow_their_guides() {
    follows(&crate::brush::bounds_tests::sintel(), "sintel", 0.15);
}

/// The demo: its sharpest folds give 0.37 × a length (0.35 before), within the bound.
#[test]
fn the_demos_render_hairs_follow_their_guides() {
    follows(&crate::demo::small(0.05), "demo", 0.45);
}
