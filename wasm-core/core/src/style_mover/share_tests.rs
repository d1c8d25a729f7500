//! The mover's set-up in parts (the app's worker pool): the surface weights
//! each part makes, joined by layer, give the mover one set-up gives, bit
//! for bit; weights that do not fit the layer are refused by name.
use super::nasty_tests::nasty_fixture;
use super::tests::{apply_layer, rotate_about_root};
use super::*;
use crate::mesh::nasty::Defect;
use crate::progress::NoProgress;
use crate::share::Share;
use crate::style_guides::select_style_guides;

fn options(mode: Mode) -> MoverOptions {
    MoverOptions {
        mode,
        ..MoverOptions::default()
    }
}

fn floor(g: &Groom) -> std::sync::Arc<crate::floor::LazyFloor> {
    std::sync::Arc::new(crate::floor::LazyFloor::for_groom(g))
}

/// Each layer's weights from the one part that made them.
fn joined(
    g: &Groom,
    style: &[Vec<u32>],
    o: &MoverOptions,
    of: usize,
) -> Vec<Option<SurfaceWeights>> {
    let parts: Vec<Vec<Option<SurfaceWeights>>> = (0..of)
        .map(|index| weights_share(g, style, o, Share { index, of }, &mut NoProgress).unwrap())
        .collect();
    (0..g.layers.len())
        .map(|l| {
            let made: Vec<&SurfaceWeights> = parts.iter().filter_map(|p| p[l].as_ref()).collect();
            let wanted = sets_up(g, l, &style[l]);
            assert_eq!(
                made.len(),
                wanted as usize,
                "layer {l}: made by one part of {of} exactly when it has a mover"
            );
            made.first().map(|w| (*w).clone())
        })
        .collect()
}

/// Every style guide turned about its root, then every layer applied.
pub(crate) fn sculpted(m: &mut StyleMover, g: &Groom) -> Vec<Vec<f32>> {
    for l in 0..g.layers.len() {
        let Some(lm) = m.layers[l].as_mut() else {
            continue;
        };
        let n = lm.style_count();
        let pts: Vec<f32> = (0..n)
            .flat_map(|k| {
                rotate_about_root(lm.rest(k), DVec3::new(0.3, 1.0, 0.2), 0.4 + 0.01 * k as f64)
            })
            .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32])
            .collect();
        lm.set_sculpts(&(0..n as u32).collect::<Vec<_>>(), &pts)
            .unwrap();
    }
    (0..g.layers.len())
        .map(|l| {
            if m.layers[l].is_some() {
                apply_layer(m, g, l)
            } else {
                Vec::new()
            }
        })
        .collect()
}

pub(crate) fn bits(v: &[Vec<f32>]) -> Vec<Vec<u32>> {
    v.iter()
        .map(|l| l.iter().map(|x| x.to_bits()).collect())
        .collect()
}

#[test]
fn weights_made_in_parts_give_the_mover_of_one_set_up_bit_for_bit() {
    let demo = crate::demo::small(0.05);
    let nasty = nasty_fixture(&Defect::ALL, 900).groom;
    for (name, g) in [("demo", &demo), ("broken head", &nasty)] {
        let style = select_style_guides(g, 5.0, 1).unwrap();
        for mode in [Mode::Pre, Mode::Post] {
            let o = options(mode);
            let mut whole =
                StyleMover::with_floor(g, &style, o.clone(), floor(g), &mut NoProgress).unwrap();
            let want = bits(&sculpted(&mut whole, g));
            for of in [1, 2, 3, g.layers.len() + 1] {
                let given = joined(g, &style, &o, of);
                let mut m = StyleMover::with_weights(
                    g,
                    &style,
                    o.clone(),
                    floor(g),
                    given,
                    &mut NoProgress,
                )
                .unwrap();
                for l in 0..g.layers.len() {
                    if let (Some(a), Some(b)) = (&whole.layers[l], &m.layers[l]) {
                        let (Weights::Surface(a), Weights::Surface(b)) = (&a.weights, &b.weights)
                        else {
                            panic!("surface weights")
                        };
                        assert_eq!(a.influences, b.influences, "{name}, layer {l}");
                        assert_eq!(a.sim_frames, b.sim_frames, "{name}, layer {l}");
                        assert_eq!(a.identity, b.identity, "{name}, layer {l}");
                    }
                }
                assert_eq!(
                    bits(&sculpted(&mut m, g)),
                    want,
                    "{name}, {mode:?}, {of} parts"
                );
            }
        }
        // Some layers given, the others set up here: the same mover.
        let o = options(Mode::Pre);
        let mut given = joined(g, &style, &o, 2);
        given.iter_mut().step_by(2).for_each(|w| *w = None);
        let mut m =
            StyleMover::with_weights(g, &style, o.clone(), floor(g), given, &mut NoProgress)
                .unwrap();
        let mut whole = StyleMover::with_floor(g, &style, o, floor(g), &mut NoProgress).unwrap();
        assert_eq!(
            bits(&sculpted(&mut m, g)),
            bits(&sculpted(&mut whole, g)),
            "{name}: half given"
        );
    }
}

#[test]
fn a_kernel_baseline_has_no_weights_to_share_and_ignores_any_given() {
    let g = crate::demo::small(0.05);
    let style = select_style_guides(&g, 5.0, 1).unwrap();
    let kernel = MoverOptions {
        method: Method::Kernel(KernelVariant::RotatedDelta { gate: true }),
        ..MoverOptions::default()
    };
    let parts = weights_share(
        &g,
        &style,
        &kernel,
        Share { index: 0, of: 1 },
        &mut NoProgress,
    )
    .unwrap();
    assert!(parts.iter().all(Option::is_none));
    let given = joined(&g, &style, &MoverOptions::default(), 1);
    let mut a = StyleMover::with_weights(
        &g,
        &style,
        kernel.clone(),
        floor(&g),
        given,
        &mut NoProgress,
    )
    .unwrap();
    let mut b = StyleMover::with_floor(&g, &style, kernel, floor(&g), &mut NoProgress).unwrap();
    assert_eq!(bits(&sculpted(&mut a, &g)), bits(&sculpted(&mut b, &g)));
}

#[test]
fn weights_that_do_not_fit_the_layer_are_refused_by_name() {
    let g = crate::demo::small(0.05);
    let style = select_style_guides(&g, 5.0, 1).unwrap();
    let o = MoverOptions::default();
    let l = (0..g.layers.len()).max_by_key(|&l| style[l].len()).unwrap();
    let good = joined(&g, &style, &o, 1)[l].clone().unwrap();
    let refused = |w: SurfaceWeights| {
        let mut given = vec![None; g.layers.len()];
        given[l] = Some(w);
        match StyleMover::with_weights(&g, &style, o.clone(), floor(&g), given, &mut NoProgress) {
            Ok(_) => panic!("accepted"),
            Err(e) => e.to_string(),
        }
    };
    let mut other = good.clone();
    other.style[0] += 1;
    assert!(
        refused(other).contains("mover weights"),
        "another style-guide set"
    );
    let mut short = good.clone();
    short.influences.offsets.pop();
    assert!(refused(short).contains("row offsets"));
    let mut flags = good.clone();
    flags.identity.push(false);
    assert!(refused(flags).contains("identity flags"));
    let mut lost = good.clone();
    lost.influences.w.pop();
    assert!(refused(lost).contains("real weights"));
    let mut nan = good.clone();
    nan.influences.omega[3].im = f64::NAN;
    assert!(refused(nan).contains("finite"));
    let mut far = good.clone();
    far.influences.style[1] = style[l].len() as u32;
    assert!(refused(far).contains("style index"));
    let mut down = good.clone();
    if down.influences.offsets.len() > 2 {
        down.influences.offsets[1] = down.influences.offsets[2] + 1;
        assert!(refused(down).contains("never decrease"));
    }
    assert!(weights_share(&g, &style, &o, Share { index: 2, of: 2 }, &mut NoProgress).is_err());
    assert!(weights_share(
        &g,
        &style[..1],
        &o,
        Share { index: 0, of: 1 },
        &mut NoProgress
    )
    .is_err());
}

#[test]
fn the_parts_share_the_set_up_by_cost() {
    let g = crate::demo::small(0.05);
    let style = select_style_guides(&g, 5.0, 1).unwrap();
    let cost = |l: usize| {
        if sets_up(&g, l, &style[l]) {
            (g.layers[l].curves.len() * style[l].len()) as f64
        } else {
            0.0
        }
    };
    let largest = (0..g.layers.len()).map(cost).fold(0.0, f64::max);
    for of in 2..5 {
        let owner = weight_owners(&g, &style, of);
        let mut load = vec![0.0; of];
        (0..g.layers.len()).for_each(|l| load[owner[l]] += cost(l));
        let (lo, hi) = load
            .iter()
            .fold((f64::MAX, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
        assert!(hi - lo <= largest, "{of} parts: {load:?}");
    }
}

#[test]
fn a_regenerate_made_in_parts_picks_the_style_guides_and_makes_the_mover_of_one_worker() {
    use crate::styled::{RegenerateShare, StyledGroom};
    let demo = crate::demo::small(0.05);
    let nasty = nasty_fixture(&Defect::ALL, 900).groom;
    for (name, g) in [("demo", demo), ("broken head", nasty)] {
        let styled = StyledGroom::new(g.clone());
        for (percent, seed) in [(5.0, 1), (2.0, 7)] {
            let want_style = select_style_guides(&g, percent, seed).unwrap();
            let o = options(Mode::Pre);
            let mut whole =
                StyleMover::with_floor(&g, &want_style, o.clone(), floor(&g), &mut NoProgress)
                    .unwrap();
            let want = bits(&sculpted(&mut whole, &g));
            for of in [1, 2, 3, g.layers.len() + 1] {
                let parts: Vec<RegenerateShare> = (0..of)
                    .map(|index| {
                        styled
                            .regenerate_share(
                                percent,
                                seed,
                                &o,
                                Share { index, of },
                                &mut NoProgress,
                            )
                            .unwrap()
                    })
                    .collect();
                let mut style = vec![Vec::new(); g.layers.len()];
                let mut given = vec![None; g.layers.len()];
                for l in 0..g.layers.len() {
                    let owners: Vec<&RegenerateShare> =
                        parts.iter().filter(|p| p.style[l].is_some()).collect();
                    assert_eq!(
                        owners.len(),
                        1,
                        "{name}, layer {l}: one of {of} parts picks it"
                    );
                    let mut weighed = parts.iter().filter(|p| p.weights[l].is_some());
                    assert!(
                        weighed.all(|p| p.style[l].is_some()),
                        "{name}, layer {l}: weights only where picked"
                    );
                    style[l] = owners[0].style[l].clone().unwrap();
                    given[l] = owners[0].weights[l].clone();
                    assert_eq!(
                        given[l].is_some(),
                        sets_up(&g, l, &style[l]),
                        "{name}, layer {l}"
                    );
                }
                assert_eq!(style, want_style, "{name}, {percent} %, {of} parts");
                let mut m = StyleMover::with_weights(
                    &g,
                    &style,
                    o.clone(),
                    floor(&g),
                    given,
                    &mut NoProgress,
                )
                .unwrap();
                assert_eq!(
                    bits(&sculpted(&mut m, &g)),
                    want,
                    "{name}, {percent} %, {of} parts"
                );
            }
        }
        // The groom's own style guides are not touched by its parts.
        assert!(styled.style_sets().iter().all(Vec::is_empty), "{name}");
    }
    let g = StyledGroom::new(crate::demo::small(0.05));
    let o = MoverOptions::default();
    assert!(g
        .regenerate_share(5.0, 1, &o, Share { index: 2, of: 2 }, &mut NoProgress)
        .is_err());
    assert!(g
        .regenerate_share(0.0, 1, &o, Share::WHOLE, &mut NoProgress)
        .is_err());
}

#[test]
fn a_mover_made_from_another_reuses_its_weights_and_is_the_mover_set_up_afresh() {
    use crate::styled::StyledGroom;
    let g = crate::demo::small(0.05);
    let style = select_style_guides(&g, 5.0, 1).unwrap();
    let mut styled = StyledGroom::with(g.clone(), style.clone(), Default::default());
    let kernel = MoverOptions {
        method: Method::Kernel(KernelVariant::RotatedDelta { gate: true }),
        ..MoverOptions::default()
    };
    let fresh = |s: &StyledGroom, o: MoverOptions| {
        let mut m = s.mover(o, &mut NoProgress).unwrap();
        bits(&sculpted(&mut m.mover, &s.groom))
    };
    let pre = styled.mover(options(Mode::Pre), &mut NoProgress).unwrap();
    assert!(pre.mover.surface_weights().iter().any(Option::is_some));
    let k = styled.mover(kernel.clone(), &mut NoProgress).unwrap();
    assert!(
        k.mover.surface_weights().iter().all(Option::is_none),
        "a kernel baseline solves for none"
    );
    for (from, o, what) in [
        (&pre, options(Mode::Post), "pre to post"),
        (&pre, options(Mode::Pre), "pre to pre"),
        (&k, options(Mode::Pre), "kernel to the mover"),
        (&pre, kernel.clone(), "the mover to a kernel"),
    ] {
        let mut m = styled.mover_from(o.clone(), from, &mut NoProgress).unwrap();
        assert_eq!(
            bits(&sculpted(&mut m.mover, &g)),
            fresh(&styled, o),
            "{what}"
        );
    }
    // A layer whose style guides changed since is set up afresh; the others reuse theirs.
    let l = (0..g.layers.len()).max_by_key(|&l| style[l].len()).unwrap();
    let mut fewer = style[l].clone();
    fewer.pop();
    styled.set_style_guides(l, &fewer).unwrap();
    let mut m = styled
        .mover_from(options(Mode::Post), &pre, &mut NoProgress)
        .unwrap();
    assert_eq!(
        bits(&sculpted(&mut m.mover, &g)),
        fresh(&styled, options(Mode::Post)),
        "one layer changed"
    );
    // Another influence cap: nothing is reused.
    let capped = MoverOptions {
        max_influences: 4,
        ..options(Mode::Pre)
    };
    let mut m = styled
        .mover_from(capped.clone(), &pre, &mut NoProgress)
        .unwrap();
    assert_eq!(
        bits(&sculpted(&mut m.mover, &g)),
        fresh(&styled, capped),
        "another cap"
    );
}
