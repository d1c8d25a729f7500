use super::*;
use crate::demo::{generate, DemoParams};
use crate::progress::NoProgress;
use crate::rng::Rng;

#[test]
fn split_count_gives_every_region_one_and_sums_to_k() {
    assert_eq!(split_count(10, &[50, 50]), vec![5, 5]);
    assert_eq!(split_count(3, &[100, 1, 1]), vec![1, 1, 1]);
    assert_eq!(split_count(7, &[60, 30, 10]).iter().sum::<usize>(), 7);
    assert_eq!(split_count(5, &[2, 1]), vec![2, 1]);
}

#[test]
fn style_guides_are_distinct_per_layer_region_and_deterministic() {
    let g = generate(
        &DemoParams {
            size: 0.05,
            ..DemoParams::default()
        },
        &mut NoProgress,
    )
    .unwrap();
    let s = select_style_guides(&g, 5.0, 7).unwrap();
    assert_eq!(s, select_style_guides(&g, 5.0, 7).unwrap());
    for (l, sel) in g.layers.iter().zip(&s) {
        let k = ((0.05 * l.curves.len() as f64).round() as usize).max(1);
        let (region, regions) = layer_regions(&g.scalp, l);
        assert!(
            sel.len() >= k && sel.len() <= k.max(regions),
            "{}: {} vs {k}",
            l.name,
            sel.len()
        );
        assert!(sel.windows(2).all(|w| w[0] < w[1]));
        // At least one style guide per connected region of the layer.
        for r in 0..regions as u32 {
            assert!(
                sel.iter().any(|&i| region[i as usize] == r),
                "{} region {r}",
                l.name
            );
        }
    }
    // The ears are separate scalp components: the ear layers have two regions each.
    let ear = g.layers.iter().find(|l| l.name == "ear_front").unwrap();
    assert_eq!(layer_regions(&g.scalp, ear).1, 2);
    assert!(select_style_guides(&g, 0.0, 1).is_err());
    assert!(select_style_guides(&g, f64::NAN, 1).is_err());
}

/// The "thin fold" of algorithms.md §7.3: two sheets 2R apart joined by a
/// half-cylinder, normals pointing away from each other.
fn fold_roots(n: usize, r: f64, seed: u64) -> (Vec<DVec3>, Vec<DVec3>) {
    let mut rng = Rng::new(seed);
    let (mut p, mut nrm) = (Vec::new(), Vec::new());
    let half = std::f64::consts::PI * r;
    let total = 2.0 + half;
    for _ in 0..n {
        let s = rng.uniform() * total;
        let y = rng.uniform();
        if s < 1.0 {
            p.push(DVec3::new(1.0 - s, y, r));
            nrm.push(DVec3::Z);
        } else if s < 1.0 + half {
            let a = (s - 1.0) / r;
            p.push(DVec3::new(-r * a.sin(), y, r * a.cos()));
            nrm.push(DVec3::new(-a.sin(), 0.0, a.cos()));
        } else {
            p.push(DVec3::new(s - 1.0 - half, y, -r));
            nrm.push(DVec3::NEG_Z);
        }
    }
    (p, nrm)
}

#[test]
fn normal_augmented_features_never_mix_the_two_sheets_of_a_thin_fold() {
    let (p, n) = fold_roots(1500, 0.03, 4);
    let k = 75;
    let spacing = (2.0 * 1.1 / k as f64).sqrt();
    assert!(covers_thin_part(&p, &n, spacing));
    let mixed = |aug: bool| {
        let mut data = Vec::new();
        for i in 0..p.len() {
            data.extend(p[i].to_array());
            if aug {
                data.extend((n[i] * spacing).to_array());
            }
        }
        let x = Points::new(data, if aug { 6 } else { 3 });
        let km = kmeans(&x, k, 9);
        (0..k)
            .filter(|&c| {
                let m: Vec<usize> = (0..p.len())
                    .filter(|&i| km.labels[i] as usize == c)
                    .collect();
                // Members on both flat sheets (the bend joins them along the surface).
                m.iter().any(|&i| n[i].z == 1.0) && m.iter().any(|&i| n[i].z == -1.0)
            })
            .count()
    };
    let plain = mixed(false);
    let augmented = mixed(true);
    assert!(plain > 20, "plain k-means mixes sheets in {plain} clusters");
    assert_eq!(augmented, 0);
}

/// The scan [`thin_part_hits`] replaces: every root within the spacing.
fn thin_part_hits_scan(roots: &[DVec3], normals: &[DVec3], spacing: f64) -> usize {
    let index = crate::kernel_interpolation::GuideIndex::new(roots.to_vec());
    let mut near = Vec::new();
    let hits = (0..roots.len())
        .filter(|&i| {
            index.within(roots[i], spacing, &mut near);
            near.iter()
                .any(|&g| normals[g as usize].dot(normals[i]) < -0.5)
        })
        .count();
    hits
}

#[test]
fn the_binned_thin_part_test_gives_the_scans_answer_at_every_spacing() {
    let mut r = Rng::new(31);
    let mut cases: Vec<(Vec<DVec3>, Vec<DVec3>)> = Vec::new();
    cases.push(fold_roots(800, 0.03, 5));
    cases.push(fold_roots(800, 0.2, 6));
    // A sphere (normals outward), a hemisphere (no two normals opposed), random normals, and
    // normals of random lengths in a flat sheet with a few flipped.
    let sphere: Vec<DVec3> = (0..600)
        .map(|_| DVec3::new(r.normal(), r.normal(), r.normal()).normalize())
        .collect();
    cases.push((sphere.clone(), sphere.clone()));
    let cap: Vec<DVec3> = sphere
        .iter()
        .map(|p| DVec3::new(p.x, p.y, p.z.abs()))
        .collect();
    cases.push((cap.clone(), cap));
    let pts: Vec<DVec3> = (0..500)
        .map(|_| DVec3::new(r.uniform(), r.uniform(), r.uniform()))
        .collect();
    let nrm: Vec<DVec3> = (0..500)
        .map(|_| DVec3::new(r.normal(), r.normal(), r.normal()).normalize())
        .collect();
    cases.push((pts, nrm));
    let sheet: Vec<DVec3> = (0..500)
        .map(|_| DVec3::new(r.uniform(), r.uniform(), 0.0))
        .collect();
    let flips: Vec<DVec3> = (0..500)
        .map(|i| DVec3::Z * if i % 37 == 0 { -1.3 } else { 0.6 + r.uniform() })
        .collect();
    cases.push((sheet, flips));
    // Many roots within the spacing (the binned search): a dense sphere and a dense fold.
    let dense: Vec<DVec3> = (0..3000)
        .map(|_| DVec3::new(r.normal(), r.normal(), r.normal()).normalize())
        .collect();
    cases.push((dense.clone(), dense));
    cases.push(fold_roots(3000, 0.05, 7));
    let mut seen = [0usize; 2];
    for (k, (p, n)) in cases.iter().enumerate() {
        for spacing in [0.0, 0.01, 0.05, 0.1, 0.3, 1.0, 3.0, 100.0] {
            let want = thin_part_hits_scan(p, n, spacing);
            assert_eq!(
                thin_part_hits(p, n, spacing),
                want,
                "case {k}, spacing {spacing}"
            );
            seen[covers_thin_part(p, n, spacing) as usize] += 1;
        }
    }
    assert!(seen[0] > 5 && seen[1] > 5, "both answers occur: {seen:?}");
}
