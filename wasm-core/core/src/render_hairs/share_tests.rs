//! A pool's parts of the render hairs, laid out by layer, are the whole
//! build's bits: on the demo (13 layers), on Sintel, and for any number of
//! parts (more parts than layers included).

use super::*;
use crate::progress::NoProgress;

/// The parts joined as the app's pool joins them: each layer's range from
/// the one part where it is not empty.
fn join(parts: &[RenderHairs], layers: usize) -> RenderHairs {
    let mut out = RenderHairs {
        layer_start: vec![0],
        ..Default::default()
    };
    for li in 0..layers {
        let owners: Vec<&RenderHairs> = parts.iter().filter(|p| p.layer_len(li) > 0).collect();
        assert!(owners.len() <= 1, "layer {li} is in {} parts", owners.len());
        if let Some(p) = owners.first() {
            let (a, b) = (p.layer_start[li] as usize, p.layer_start[li + 1] as usize);
            out.triangle.extend_from_slice(&p.triangle[a..b]);
            out.uv.extend_from_slice(&p.uv[2 * a..2 * b]);
            out.guides.extend_from_slice(&p.guides[K * a..K * b]);
            out.weights.extend_from_slice(&p.weights[K * a..K * b]);
        }
        out.layer_start.push(out.triangle.len() as u32);
    }
    out.dropped = parts.iter().map(|p| p.dropped).sum();
    out
}

fn parts_equal_whole(g: &Groom, count: u64, seed: u64, name: &str) {
    let whole = build(g, count, seed, &mut NoProgress).unwrap();
    assert!(whole.len() > 1000, "{name}: {} hairs", whole.len());
    for of in 1..=g.layers.len() + 2 {
        let parts: Vec<RenderHairs> = (0..of)
            .map(|i| {
                build_share(g, count, seed, Share::new(i, of).unwrap(), &mut NoProgress).unwrap()
            })
            .collect();
        let joined = join(&parts, g.layers.len());
        assert!(
            joined == whole,
            "{name}: {of} parts differ from the whole build"
        );
        // Each part binds only what it owns: the work is split, not repeated.
        let owner = owners(g, of);
        for (i, p) in parts.iter().enumerate() {
            for li in 0..g.layers.len() {
                if owner[li] != i {
                    assert_eq!(
                        p.layer_len(li),
                        0,
                        "{name}: part {i} of {of} bound layer {li}"
                    );
                }
            }
        }
    }
}

#[test]
fn parts_joined_by_layer_are_the_whole_render_hairs() {
    parts_equal_whole(&crate::demo::small(0.05), 40_000, 7, "demo");
    parts_equal_whole(&crate::brush::bounds_tests::sintel(), 30_000, 3, "sintel");
}

#[test]
fn the_costliest_layers_go_to_different_parts() {
    let g = crate::demo::small(0.05);
    let w = layer_weights(&g);
    let owner = owners(&g, 2);
    let load = |p: usize| -> f64 { (0..w.len()).filter(|&l| owner[l] == p).map(|l| w[l]).sum() };
    let largest = w.iter().cloned().fold(0.0, f64::max);
    assert!(
        (load(0) - load(1)).abs() <= largest,
        "{} vs {}",
        load(0),
        load(1)
    );
    assert!(build_share(&g, 1000, 1, Share { index: 2, of: 2 }, &mut NoProgress).is_err());
}
