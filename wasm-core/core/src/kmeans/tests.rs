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

/// The roots of the first layer of the demo at size 0.1.
fn demo_roots() -> Vec<DVec3> {
    let g = generate(
        &DemoParams {
            size: 0.1,
            ..DemoParams::default()
        },
        &mut NoProgress,
    )
    .unwrap();
    let l = &g.layers[0];
    (0..l.curves.len()).map(|c| l.curves.root(c)).collect()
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
    let pts = demo_roots();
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

/// Greedy k-means++ without pruning: every candidate's potential summed over
/// every point, and every point's distance kept up to date.
fn seeding_by_full_scans(x: &Points, k: usize, rng: &mut Rng) -> Vec<usize> {
    let n = x.len();
    let first = ((rng.uniform() * n as f64) as usize).min(n - 1);
    let mut chosen = vec![first];
    let mut closest: Vec<f64> = (0..n).map(|i| d2(x.row(i), x.row(first))).collect();
    let trials = 2 + (k as f64).ln().floor() as usize;
    for _ in 1..k {
        // The same draws (draw.rs is tested against numpy's rule on its own).
        let draw = draw::Draw::new(&closest);
        let pot = draw.potential();
        let mut best = (f64::INFINITY, 0);
        for _ in 0..trials {
            let c = draw.pick(&closest, rng.uniform() * pot);
            let p: f64 = (0..n).map(|i| closest[i].min(d2(x.row(i), x.row(c)))).sum();
            if p < best.0 {
                best = (p, c);
            }
        }
        for i in 0..n {
            closest[i] = closest[i].min(d2(x.row(i), x.row(best.1)));
        }
        chosen.push(best.1);
    }
    chosen
}

/// The pruned seeding (members farthest first, only the reachable prefix
/// visited) chooses the centres a scan of every point chooses — on a demo
/// layer and on scattered points in 3 and 6 dimensions. (Two candidates
/// whose potentials tie may be told apart by rounding, as the two sum them
/// in different orders: the demo's layer, a regular scatter, has such ties
/// once most of its points are centres, so it stops at 40 centres.)
#[test]
fn the_pruned_seeding_chooses_what_full_scans_choose() {
    let demo = demo_roots();
    let mut r = Rng::new(9);
    let blobs: Vec<f64> = (0..3000)
        .map(|i| r.normal() + if i % 12 < 6 { 4.0 } else { 0.0 })
        .collect();
    for (name, x) in [
        ("demo", Points::from_vec3(&demo)),
        ("3-d", Points::new(blobs.clone(), 3)),
        ("6-d", Points::new(blobs, 6)),
    ] {
        for (k, seed) in [(2, 0), (9, 1), (40, 2), (120, 3)] {
            if name == "demo" && k > 40 {
                continue;
            }
            assert_eq!(
                kmeans_plusplus(&x, k, &mut Rng::new(seed)),
                seeding_by_full_scans(&x, k, &mut Rng::new(seed)),
                "{name}, k {k}, seed {seed}"
            );
        }
    }
}

/// `kmeans` starts Hamerly from the assignment k-means++ leaves (no full
/// first pass): the same result, bit for bit, as from a full first pass —
/// on a demo layer and on a messy set (duplicate points, ties between
/// centres, a far outlier, more centres than distinct points in a corner).
#[test]
fn the_seeding_assignment_gives_the_same_kmeans_as_a_full_first_pass() {
    let demo = demo_roots();
    let mut messy = Vec::new();
    for i in 0..400 {
        let t = i as f64;
        // A lattice (many exact ties), repeated points, and one outlier.
        messy.push(DVec3::new((i % 7) as f64, ((i / 7) % 5) as f64, 0.0));
        if i % 3 == 0 {
            messy.push(DVec3::new((i % 7) as f64, ((i / 7) % 5) as f64, 0.0));
        }
        messy.push(DVec3::new(
            0.5 * (t * 0.37).sin(),
            0.5 * (t * 0.11).cos(),
            1.0,
        ));
    }
    messy.push(DVec3::new(1e4, -1e4, 3e3));
    messy.extend(std::iter::repeat_n(DVec3::splat(-2.0), 9));
    for (name, pts, ks) in [
        ("demo", demo, vec![2, 20, 60]),
        ("messy", messy, vec![2, 7, 35, 120]),
    ] {
        let x = Points::from_vec3(&pts);
        for k in ks {
            for seed in 0..4 {
                let got = kmeans(&x, k, seed);
                let init = kmeans_plusplus(&x, k, &mut Rng::new(seed));
                let c: Vec<f64> = init.iter().flat_map(|&i| x.row(i).to_vec()).collect();
                let want = hamerly(&x, Points::new(c.clone(), 3));
                assert_eq!(got, want, "{name}, k {k}, seed {seed}");
                // Lloyd scans every centre for every point: the independent reference.
                let plain = lloyd(&x, Points::new(c, 3));
                assert_eq!(got.labels, plain.labels, "{name}, k {k}, seed {seed}");
                assert!((got.inertia - plain.inertia).abs() <= 1e-9 * plain.inertia.max(1e-300));
            }
        }
    }
}

/// The axis sweep finds what a scan of every centre in index order finds:
/// the same closest and second closest (the first of equals), the same three distances,
/// and each centre's nearest other — on lattices full of ties, repeated
/// centres, and along every axis.
#[test]
fn the_sweep_answers_as_a_scan_of_every_centre() {
    let mut rng = Rng::new(7);
    for case in 0..6 {
        let mut c = Vec::new();
        for i in 0..60 {
            let p = match case % 3 {
                // A lattice: many points equidistant from several centres.
                0 => [(i % 4) as f64, ((i / 4) % 5) as f64, (i / 20) as f64],
                // Random, with every fifth centre repeated.
                1 => [
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                ],
                // All on one plane across the sweep's axis (every key equal).
                _ => [0.0, rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)],
            };
            c.extend_from_slice(&p);
            if i % 5 == 0 {
                c.extend_from_slice(&p);
            }
        }
        let centres = Points::new(c, 3);
        let k = centres.len();
        let along = sweep::Sweep::new(&centres, case % 3);
        let near = along.nearest_others();
        for a in 0..k {
            let want = (0..k)
                .filter(|&o| o != a)
                .map(|o| d2(centres.row(a), centres.row(o)))
                .fold(f64::INFINITY, f64::min);
            assert_eq!(near[a].to_bits(), want.to_bits(), "case {case}, centre {a}");
        }
        for q in 0..400 {
            let x = if q < k {
                centres.row(q).to_vec()
            } else {
                vec![
                    (rng.range(-1.0, 4.0) * 2.0).round() / 2.0,
                    rng.range(-1.0, 5.0),
                    (rng.range(-1.0, 3.0) * 2.0).round() / 2.0,
                ]
            };
            // Every centre by (distance, index): the first two, and the third distance.
            let mut all: Vec<(f64, u32)> =
                (0..k).map(|o| (d2(&x, centres.row(o)), o as u32)).collect();
            all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let want = (
                all[0].1,
                all[0].0.sqrt(),
                all[1].1,
                all[1].0.sqrt(),
                all[2].0.sqrt(),
            );
            let got = along.three_closest(&x).expect("finite");
            let bits = |t: sweep::Three| (t.0, t.1.to_bits(), t.2, t.3.to_bits(), t.4.to_bits());
            assert_eq!(bits(got), bits(want), "case {case}, query {q}");
            assert_eq!(
                bits(sweep::three_closest_scan(&x, &centres)),
                bits(want),
                "case {case}, query {q}"
            );
        }
        assert!(along.three_closest(&[f64::NAN, 0.0, 0.0]).is_none());
    }
}

/// How far a cluster's lower bounds may drop: the sweep finds the largest
/// term `m_c − max(0, |c − c_a| − 2 reach − near)` over every other centre,
/// bit for bit as a scan of them all — with moves of every size (one centre
/// moving far, many not at all), clusters of every reach, and centres that
/// coincide.
#[test]
fn the_lower_bound_drops_are_the_largest_term_over_every_centre() {
    let mut rng = Rng::new(11);
    for case in 0..8 {
        let k = [2, 3, 17, 60][case % 4];
        let mut c = Vec::new();
        for i in 0..k {
            let p = if i % 7 == 3 {
                // A repeat of the centre before it.
                c[c.len() - 3..].to_vec()
            } else {
                vec![
                    rng.range(-4.0, 4.0),
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                ]
            };
            c.extend(p);
        }
        let centres = Points::new(c, 3);
        let moved: Vec<f64> = (0..k)
            .map(|i| match i % 5 {
                0 => 0.0,
                1 => rng.range(0.0, 3.0),
                _ => rng.range(0.0, 0.05),
            })
            .collect();
        let reach: Vec<f64> = (0..k).map(|_| rng.range(0.0, 0.6)).collect();
        let along = sweep::Sweep::new(&centres, case % 3);
        let near: Vec<f64> = along.nearest_others().iter().map(|d| d.sqrt()).collect();
        let mut got = vec![f64::NAN; k];
        along.lower_drops(&moved, &near, &reach, &mut got);
        for a in 0..k {
            let base = 2.0 * reach[a] + near[a];
            let want = (0..k).filter(|&o| o != a).fold(0.0f64, |m, o| {
                let d = d2(centres.row(a), centres.row(o)).sqrt();
                let room = (d - base - 1e-12 * (d + base)).max(0.0);
                m.max(moved[o] - room)
            });
            assert_eq!(got[a].to_bits(), want.to_bits(), "case {case}, centre {a}");
        }
    }
}

/// Hamerly's iterations with the second closest's own bound and the local
/// drops give Lloyd's labels, centres and iteration count exactly: points
/// spread evenly (every point near a boundary somewhere), in three and in
/// six dimensions (the normal-augmented features), from k-means++ centres.
#[test]
fn hamerly_with_its_bounds_gives_lloyds_result_on_even_spreads() {
    let mut rng = Rng::new(3);
    for dim in [3usize, 6] {
        for (n, k) in [(500usize, 9usize), (2000, 70), (300, 150)] {
            let data: Vec<f64> = (0..n * dim)
                .map(|j| {
                    let v = rng.range(-1.0, 1.0);
                    // A lattice in the first coordinate: many exact ties.
                    if j % dim == 0 {
                        (v * 8.0).round() / 8.0
                    } else {
                        v
                    }
                })
                .collect();
            let x = Points::new(data, dim);
            for seed in 0..3 {
                let init = kmeans_plusplus(&x, k, &mut Rng::new(seed));
                let c: Vec<f64> = init.iter().flat_map(|&i| x.row(i).to_vec()).collect();
                let want = lloyd(&x, Points::new(c.clone(), dim));
                let got = hamerly(&x, Points::new(c, dim));
                assert_eq!(
                    got.labels, want.labels,
                    "dim {dim}, n {n}, k {k}, seed {seed}"
                );
                assert_eq!(
                    got.centers, want.centers,
                    "dim {dim}, n {n}, k {k}, seed {seed}"
                );
                assert_eq!(got.iterations, want.iterations, "dim {dim}, n {n}, k {k}");
                let seeded = kmeans(&x, k, seed);
                assert_eq!(
                    seeded.labels, want.labels,
                    "dim {dim}, n {n}, k {k}, seed {seed}"
                );
            }
        }
    }
}
