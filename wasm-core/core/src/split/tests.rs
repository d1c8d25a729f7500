//! Layer splits: by selection and by scalp part on the demo and on a messy
//! groom; curves, roots and density partitioned exactly; named refusals.
use super::*;
use crate::demo::small;

fn layer_index(g: &Groom, name: &str) -> usize {
    g.layers.iter().position(|l| l.name == name).unwrap()
}

#[test]
fn a_selection_moves_to_a_new_layer_after_it_and_nothing_is_lost() {
    let g = small(0.05);
    let l = layer_index(&g, "crown");
    let n = g.layers[l].curves.len() as u32;
    let chosen: Vec<u32> = (0..n).filter(|c| c % 3 == 1).chain([1, 4]).collect();
    let (s, split) = g.split_layer(l, &chosen, "  fringe ").unwrap();
    assert_eq!(s.layers.len(), g.layers.len() + 1);
    assert_eq!(s.layers[l + 1].name, "fringe");
    assert_eq!(s.layers[l + 1].scope, g.layers[l].scope);
    assert_eq!(s.layers[l].name, "crown");
    for (a, b) in g.layers[l + 1..].iter().zip(&s.layers[l + 2..]) {
        assert_eq!(a.name, b.name, "the layers after it shift by one");
        assert_eq!(a.curves.points(), b.curves.points());
    }
    assert_eq!(split.moved.len(), (0..n).filter(|c| c % 3 == 1).count());
    assert_eq!(split.kept.len() + split.moved.len(), n as usize);
    // Every curve is in exactly one of the two, with its points and root.
    let (src, kept, moved) = (&g.layers[l], &s.layers[l], &s.layers[l + 1]);
    for c in 0..n {
        let (to, i) = split.place(c).unwrap();
        let dst = if to == l { kept } else { moved };
        assert_eq!(to == l + 1, c % 3 == 1);
        let a = src.curves.offsets()[c as usize] as usize
            ..src.curves.offsets()[c as usize + 1] as usize;
        let b = dst.curves.offsets()[i as usize] as usize
            ..dst.curves.offsets()[i as usize + 1] as usize;
        assert_eq!(
            src.curves.points()[3 * a.start..3 * a.end],
            dst.curves.points()[3 * b.start..3 * b.end]
        );
        assert_eq!(
            src.roots.triangle[c as usize],
            dst.roots.triangle[i as usize]
        );
        assert_eq!(
            src.roots.uv[2 * c as usize..2 * c as usize + 2],
            dst.roots.uv[2 * i as usize..2 * i as usize + 2]
        );
    }
    // The density is partitioned: each vertex's value is on exactly one side.
    for v in 0..src.density.len() {
        let (d, a, b) = (src.density[v], kept.density[v], moved.density[v]);
        assert!(a == 0.0 || b == 0.0, "vertex {v} on both sides");
        assert_eq!(a + b, d, "vertex {v}");
    }
    assert!(moved.density.iter().any(|&d| d > 0.0) && kept.density.iter().any(|&d| d > 0.0));
    // Points and indices go across and back exactly.
    let offsets = src.curves.offsets();
    let (pk, pm) = split.split_points(offsets, src.curves.points());
    assert_eq!(pk, kept.curves.points());
    assert_eq!(pm, moved.curves.points());
    assert_eq!(split.join_points(offsets, &pk, &pm), src.curves.points());
    let (ik, im) = split.split_indices(&[0, 1, 2, 4, 999]);
    // 0 and 2 stay (now 0 and 1), 1 and 4 moved (now 0 and 1), 999 is no curve.
    assert_eq!(ik, vec![0, 1]);
    assert_eq!(im, vec![0, 1]);
}

#[test]
fn a_scalp_part_splits_off_the_curves_rooted_on_it() {
    // One layer holding the whole groom (as an imported groom arrives): the
    // parts are the head, the ears, the body and tail.
    let mut g = small(0.05);
    let all: Vec<usize> = (0..g.layers.len()).collect();
    let merged = crate::split::tests::merge_all(&mut g, &all);
    let parts = merged.layer_parts(0).unwrap();
    assert!(parts.len() >= 4, "{parts:?}");
    let total: u32 = parts.iter().map(|p| p.curves).sum();
    assert_eq!(total as usize, merged.layers[0].curves.len());
    let smallest = parts.iter().min_by_key(|p| p.curves).unwrap();
    let on = merged.curves_on_part(0, smallest.part).unwrap();
    assert_eq!(on.len() as u32, smallest.curves);
    let (s, _) = merged.split_layer(0, &on, "ear").unwrap();
    assert_eq!(s.layers[1].curves.len() as u32, smallest.curves);
    assert_eq!(
        s.layer_parts(1).unwrap().len(),
        1,
        "the new layer is on one part"
    );
    assert!(merged
        .curves_on_part(0, 10_000)
        .unwrap_err()
        .to_string()
        .contains("no part 10000"));
}

/// Every layer of `g` in `which` as one sim layer named "all" (density summed).
pub fn merge_all(g: &mut Groom, which: &[usize]) -> Groom {
    let mut offsets = vec![0u32];
    let mut points = Vec::new();
    let mut roots = RootBindings::default();
    let mut density = vec![0.0f32; g.scalp.vertex_count()];
    for &l in which {
        let layer = &g.layers[l];
        if layer.role != Role::Sim {
            continue;
        }
        for c in 0..layer.curves.len() {
            let (a, b) = (layer.curves.offsets()[c], layer.curves.offsets()[c + 1]);
            points.extend_from_slice(&layer.curves.points()[3 * a as usize..3 * b as usize]);
            offsets.push(offsets.last().unwrap() + b - a);
        }
        roots.triangle.extend(&layer.roots.triangle);
        roots.uv.extend(&layer.roots.uv);
        roots.distance.extend(&layer.roots.distance);
        for (d, s) in density.iter_mut().zip(&layer.density) {
            *d += s;
        }
    }
    let layer = Layer {
        name: "all".into(),
        curves: CurveSet::new(offsets, points).unwrap(),
        roots,
        density,
        ..g.layers[0].clone()
    };
    Groom::new(g.scalp.clone(), vec![layer]).unwrap()
}

#[test]
fn splits_that_cannot_be_made_are_named() {
    let g = small(0.03);
    let l = layer_index(&g, "crown");
    let n = g.layers[l].curves.len() as u32;
    let e = |r: Result<(Groom, LayerSplit), GroomError>| r.unwrap_err().to_string();
    assert!(e(g.split_layer(l, &[], "x")).contains("no curves are chosen"));
    let all: Vec<u32> = (0..n).collect();
    assert!(e(g.split_layer(l, &all, "x")).contains("rename the layer instead"));
    assert!(e(g.split_layer(l, &[n], "x")).contains(&format!("curve {n} does not exist")));
    assert!(e(g.split_layer(l, &[0], "muzzle")).contains("another layer has it"));
    assert!(e(g.split_layer(l, &[0], " ")).contains("needs a name"));
    assert!(e(g.split_layer(99, &[0], "x")).contains("99"));
}

#[test]
fn an_animation_splits_with_its_layer() {
    let g = small(0.03);
    let l = layer_index(&g, "crown");
    let (_, split) = g.split_layer(l, &[0, 2], "two").unwrap();
    let rest = g.layers[l].curves.points().to_vec();
    let moved: Vec<f32> = rest.iter().map(|v| v + 1.0).collect();
    let anim = crate::io::document::GroomAnimation {
        times: vec![0.0, 1.0],
        fps: 24.0,
        scalp: Vec::new(),
        layers: (0..g.layers.len())
            .map(|i| {
                if i == l {
                    vec![rest.clone(), moved.clone()]
                } else {
                    Vec::new()
                }
            })
            .collect(),
    };
    let out = anim.split(&split, g.layers[l].curves.offsets());
    assert_eq!(out.layers.len(), g.layers.len() + 1);
    let (k, m) = split.split_points(g.layers[l].curves.offsets(), &moved);
    assert_eq!(out.layers[l][1], k);
    assert_eq!(out.layers[l + 1][1], m);
    assert!(out.layers[l + 2].is_empty());
}
