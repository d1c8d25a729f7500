use super::*;
use crate::demo::{generate, DemoParams};
use crate::progress::NoProgress;

#[test]
fn separated_blobs_are_found() {
    let mut r = Rng::new(1);
    let centres = [
        DVec3::ZERO,
        DVec3::new(10.0, 0.0, 0.0),
        DVec3::new(0.0, 10.0, 0.0),
    ];
    let pts: Vec<DVec3> = (0..300)
        .map(|i| centres[i % 3] + DVec3::new(r.normal(), r.normal(), r.normal()) * 0.1)
        .collect();
    let km = kmeans(&Points::from_vec3(&pts), 3, 5);
    for i in 0..300 {
        assert_eq!(km.labels[i], km.labels[i % 3], "point {i}");
    }
    assert!(km.inertia < 300.0 * 0.1 * 0.1 * 3.0 * 1.5);
}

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

/// Fixtures from tests/fixtures/kmeans/generate.py (scikit-learn).
fn sklearn_sets() -> Vec<serde_json::Value> {
    let text = include_str!("../../../../tests/fixtures/kmeans/fixtures.json");
    let v: serde_json::Value = serde_json::from_str(text).expect("fixture JSON");
    v["sets"].as_array().expect("sets").clone()
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

#[test]
fn same_initial_centres_as_scikit_learn_give_identical_labels_and_inertia() {
    for set in sklearn_sets() {
        let x = Points::new(floats(&set["points"]), 3);
        let init = Points::new(floats(&set["init"]), 3);
        let km = lloyd(&x, init);
        let want: Vec<u32> = set["labels"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| l.as_u64().unwrap() as u32)
            .collect();
        let name = set["name"].as_str().unwrap();
        assert_eq!(km.labels, want, "{name}: labels differ from scikit-learn");
        let inertia = set["inertia"].as_f64().unwrap();
        assert!(
            (km.inertia - inertia).abs() <= 1e-9 * inertia,
            "{name}: inertia {} vs {inertia}",
            km.inertia
        );
    }
}

#[test]
fn median_inertia_over_20_seeds_is_within_2_percent_of_scikit_learn() {
    for set in sklearn_sets() {
        let x = Points::new(floats(&set["points"]), 3);
        let k = set["k"].as_u64().unwrap() as usize;
        let mut ours: Vec<f64> = (0..20).map(|s| kmeans(&x, k, s).inertia).collect();
        let mut theirs = floats(&set["kmeanspp_inertia"]);
        ours.sort_by(f64::total_cmp);
        theirs.sort_by(f64::total_cmp);
        let (a, b) = ((ours[9] + ours[10]) / 2.0, (theirs[9] + theirs[10]) / 2.0);
        let name = set["name"].as_str().unwrap();
        println!(
            "{name}: median inertia ours {a:.6} scikit-learn {b:.6} ratio {:.4}",
            a / b
        );
        assert!(
            (a - b).abs() <= 0.02 * b,
            "{name}: median inertia {a} vs scikit-learn {b}"
        );
    }
}

#[test]
fn hamerly_gives_lloyds_labels_and_centres() {
    for set in sklearn_sets() {
        let x = Points::new(floats(&set["points"]), 3);
        let init = Points::new(floats(&set["init"]), 3);
        let a = lloyd(&x, init.clone());
        let b = hamerly(&x, init);
        assert_eq!(a.labels, b.labels, "{}", set["name"]);
        assert!((a.inertia - b.inertia).abs() <= 1e-9 * a.inertia);
    }
    let g = generate(
        &DemoParams {
            size: 0.1,
            ..DemoParams::default()
        },
        &mut NoProgress,
    )
    .unwrap();
    let l = &g.layers[0];
    let pts: Vec<DVec3> = (0..l.curves.len()).map(|c| l.curves.root(c)).collect();
    let x = Points::from_vec3(&pts);
    for seed in 0..5 {
        let mut rng = Rng::new(seed);
        let init = kmeans_plusplus(&x, 20, &mut rng);
        let c: Vec<f64> = init.iter().flat_map(|&i| x.row(i).to_vec()).collect();
        assert_eq!(
            lloyd(&x, Points::new(c.clone(), 3)).labels,
            hamerly(&x, Points::new(c, 3)).labels,
            "seed {seed}"
        );
    }
}
