//! The weights memo: a style-guide set that comes back (a regenerate undone,
//! a manual add then remove, a layer split's unchanged layers) is not solved
//! again, and the mover made on the kept weights moves the bits of one
//! solved afresh; it keeps to its budget and to its scalp.
use super::tests::demo;
use super::*;
use crate::progress::NoProgress;
use crate::style_mover::share_tests::{bits, sculpted};
use crate::style_mover::{Mode, MoverOptions};

fn options(mode: Mode) -> MoverOptions {
    MoverOptions {
        mode,
        ..MoverOptions::default()
    }
}

/// What a mover on `s`'s groom and sets moves, solved afresh (a groom of
/// its own, so an empty memo), every style guide sculpted.
fn afresh(s: &StyledGroom, mode: Mode) -> Vec<Vec<u32>> {
    let fresh = StyledGroom::with(
        s.groom.clone(),
        s.style_sets().to_vec(),
        GroomAnimation::default(),
    );
    let mut m = fresh.mover(options(mode), &mut NoProgress).unwrap();
    assert_eq!(fresh.memo().hits(), 0);
    bits(&sculpted(&mut m.mover, &fresh.groom))
}

/// Layers with a mover (those whose weights a set-up solves).
fn solved(m: &GroomMover) -> usize {
    m.mover.layers.iter().filter(|l| l.is_some()).count()
}

#[test]
fn a_set_that_comes_back_is_not_solved_again_and_moves_the_same_bits() {
    let mut s = demo();
    let first = s.style_sets().to_vec();
    let m = s.mover(options(Mode::Pre), &mut NoProgress).unwrap();
    let layers = solved(&m);
    assert!(layers >= 5, "{layers} layers with a mover");
    assert_eq!((s.memo().hits(), s.memo().held().1), (0, layers));
    // Another set (a regenerate), then the first again (its undo).
    s.select_style_guides(4.0, 3).unwrap();
    let other = s.mover(options(Mode::Pre), &mut NoProgress).unwrap();
    // The small layers get the same few style guides at either percentage.
    let same = (0..first.len())
        .filter(|&l| other.mover.layers[l].is_some() && s.style_sets()[l] == first[l])
        .count();
    assert!(same < layers, "{same} of {layers} sets unchanged");
    assert_eq!(
        s.memo().hits(),
        same,
        "only the unchanged sets are not solved"
    );
    for (l, set) in first.iter().enumerate() {
        s.set_style_guides(l, set).unwrap();
    }
    for mode in [Mode::Pre, Mode::Post] {
        let before = s.memo().hits();
        assert!(s.memo().held().1 >= 2 * layers - same);
        let mut back = s.mover(options(mode), &mut NoProgress).unwrap();
        assert_eq!(
            s.memo().hits() - before,
            layers,
            "{mode:?}: every layer from the memo"
        );
        assert_eq!(
            bits(&sculpted(&mut back.mover, &s.groom)),
            afresh(&s, mode),
            "{mode:?}: the same bits as solved afresh"
        );
    }
    // Another influence cap is another solve.
    let before = s.memo().hits();
    let capped = MoverOptions {
        max_influences: 6,
        ..MoverOptions::default()
    };
    s.mover(capped, &mut NoProgress).unwrap();
    assert_eq!(
        s.memo().hits(),
        before,
        "weights of another cap are not taken"
    );
    // A kernel baseline has no surface weights to take or keep.
    let (held, hits) = (s.memo().held(), s.memo().hits());
    s.mover(
        MoverOptions {
            method: crate::style_mover::Method::Kernel(
                crate::interpolation::kernel::KernelVariant::WorldDelta,
            ),
            ..MoverOptions::default()
        },
        &mut NoProgress,
    )
    .unwrap();
    assert_eq!((s.memo().held(), s.memo().hits()), (held, hits));
}

#[test]
fn a_manual_add_then_remove_takes_the_first_sets_weights_back() {
    let mut s = demo();
    let mut m = s.mover(options(Mode::Pre), &mut NoProgress).unwrap();
    let l = (0..s.groom.layers.len())
        .max_by_key(|&l| s.style_sets()[l].len())
        .unwrap();
    let set = s.style_sets()[l].clone();
    let extra = (0..s.groom.layers[l].curves.len() as u32)
        .find(|c| !set.contains(c))
        .unwrap();
    let mut more = set.clone();
    more.push(extra);
    s.set_layer_style_guides(&mut m, l, &more).unwrap();
    assert_eq!(s.memo().hits(), 0, "the added set is solved");
    // Given unsorted and with a repeat, as a caller may.
    let mut again: Vec<u32> = set.iter().rev().copied().collect();
    again.push(set[0]);
    assert_eq!(s.set_layer_style_guides(&mut m, l, &again).unwrap(), set);
    assert_eq!(s.memo().hits(), 1, "the first set's weights come back");
    assert_eq!(
        bits(&sculpted(&mut m.mover, &s.groom)),
        afresh(&s, Mode::Pre)
    );
}

#[test]
fn a_split_groom_takes_the_weights_of_its_unchanged_layers_and_only_theirs() {
    let s = demo();
    let m = s.mover(options(Mode::Pre), &mut NoProgress).unwrap();
    let l = (0..s.groom.layers.len())
        .max_by_key(|&l| s.style_sets()[l].len())
        .unwrap();
    let half: Vec<u32> = (0..s.groom.layers[l].curves.len() as u32 / 2).collect();
    let (split, _) = s.split_layer(l, &half, "front half").unwrap();
    let mut m2 = split.mover(options(Mode::Pre), &mut NoProgress).unwrap();
    // Every layer but the two halves keeps its roots and set (those after
    // them one index on).
    assert_eq!(split.memo().hits(), solved(&m) - 1);
    assert_eq!(solved(&m2), solved(&m) + 1);
    assert_eq!(
        bits(&sculpted(&mut m2.mover, &split.groom)),
        afresh(&split, Mode::Pre)
    );
}

#[test]
fn the_memo_keeps_to_its_budget_dropping_the_longest_unused_and_to_its_scalp() {
    let s = demo();
    let m = s.mover(options(Mode::Pre), &mut NoProgress).unwrap();
    let layers: Vec<usize> = (0..s.groom.layers.len())
        .filter(|&l| m.mover.layers[l].is_some())
        .take(3)
        .collect();
    let w: Vec<SurfaceWeights> = layers
        .iter()
        .map(|&l| m.mover.layer_surface_weights(l).unwrap())
        .collect();
    let cap = MoverOptions::default().max_influences;
    let size = |i: usize| {
        let one = WeightsMemo::default();
        one.keep(&s.groom, layers[i], cap, &w[i]);
        one.held().0
    };
    let memo = WeightsMemo::with_budget(size(0) + size(1) + size(2) - 1);
    memo.keep(&s.groom, layers[0], cap, &w[0]);
    memo.keep(&s.groom, layers[1], cap, &w[1]);
    // The first used since: the second is the longest unused.
    assert!(memo.get(&s.groom, layers[0], cap, &w[0].style).is_some());
    memo.keep(&s.groom, layers[2], cap, &w[2]);
    let (bytes, kept) = memo.held();
    assert!(bytes < size(0) + size(1) + size(2), "{bytes} bytes kept");
    assert_eq!(kept, 2);
    assert!(memo.get(&s.groom, layers[1], cap, &w[1].style).is_none());
    assert_eq!(
        memo.get(&s.groom, layers[0], cap, &w[0].style),
        Some(w[0].clone())
    );
    assert!(memo.get(&s.groom, layers[2], cap, &w[2].style).is_some());
    // Another layer's roots, or another set, find nothing.
    assert!(memo.get(&s.groom, layers[1], cap, &w[0].style).is_none());
    let mut fewer = w[0].style.clone();
    fewer.pop();
    assert!(memo.get(&s.groom, layers[0], cap, &fewer).is_none());
    // Weights larger than the budget are not kept.
    let small = WeightsMemo::with_budget(size(0) - 1);
    small.keep(&s.groom, layers[0], cap, &w[0]);
    assert_eq!(small.held(), (0, 0));
    // A groom over another scalp: nothing of the first is taken, and its
    // weights replace them.
    let mut other = s.groom.clone();
    let moved: Vec<f32> = other.scalp.positions().iter().map(|x| x * 1.5).collect();
    other.scalp = crate::PolyMesh::new(
        other.scalp.topology().face_offsets().to_vec(),
        other.scalp.topology().face_vertices().to_vec(),
        moved,
    )
    .unwrap();
    assert!(memo.get(&other, layers[0], cap, &w[0].style).is_none());
    memo.keep(&other, layers[0], cap, &w[0]);
    assert_eq!(memo.held().1, 1);
    assert!(memo.get(&s.groom, layers[0], cap, &w[0].style).is_none());
    memo.clear();
    assert_eq!(memo.held(), (0, 0));
    assert!(memo.get(&other, layers[0], cap, &w[0].style).is_none());
}
