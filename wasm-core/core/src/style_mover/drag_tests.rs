//! A dragged stroke ([`LayerMover::drag_sculpts`]) against the same sculpts
//! set in full ([`LayerMover::set_sculpts`]): the same rows each step, the
//! same result up to rounding while dragging, and the same bits once settled.
use super::tests::{flat, rotate_about_root};
use super::*;
use crate::interpolation::tests::{fixture_groom, grid_mesh};
use crate::progress::NoProgress;
use crate::rng::Rng;

fn mover(g: &Groom, mode: Mode) -> StyleMover {
    let style: Vec<Vec<u32>> = g
        .layers
        .iter()
        .map(|l| (0..l.curves.len() as u32).step_by(7).collect())
        .collect();
    StyleMover::new(
        g,
        &style,
        MoverOptions {
            mode,
            ..Default::default()
        },
        &mut NoProgress,
    )
    .unwrap()
}

/// Every sim guide of the layer moved (layer 0 of `g`).
fn moved(lm: &LayerMover, g: &Groom, current: &[f32]) -> Vec<f32> {
    let c = &g.layers[0].curves;
    let mut out = vec![0.0; current.len()];
    lm.apply(c.offsets(), current, &mut out).unwrap();
    out
}

/// A stroke of `steps` steps over random style guides (some twice in one
/// step), each turned a little about its root, dragged on one mover and set
/// in full on the other; checked as the docs promise.
fn check_stroke(mode: Mode, seed: u64) {
    let g = fixture_groom(
        grid_mesh(10, |x, y| 0.2 * (x * 3.0).sin() * y),
        220,
        9,
        seed,
    );
    let c = &g.layers[0].curves;
    let (mut dragged, mut exact) = (mover(&g, mode), mover(&g, mode));
    // Post-simulation: a tracked frame first, so some rows start stale.
    let current: Vec<f32> = if mode == Mode::Post {
        let sim: Vec<f32> = (0..c.len())
            .flat_map(|r| {
                let pts: Vec<DVec3> = (0..c.curve_len(r)).map(|i| c.point(r, i)).collect();
                flat(&rotate_about_root(&pts, DVec3::new(0.3, 1.0, 0.2), 0.2))
            })
            .collect();
        for m in [&mut dragged, &mut exact] {
            let lm = m.layer_mut(0).unwrap();
            lm.track(&sim, c.offsets(), None).unwrap();
        }
        sim
    } else {
        c.points().to_vec()
    };
    let mut rng = Rng::new(seed);
    let n = exact.layer(0).unwrap().style_count();
    let mut all_rows = std::collections::BTreeSet::new();
    for step in 0..10 {
        let mut guides: Vec<u32> = (0..1 + step % 4)
            .map(|_| (rng.next_u64() % n as u64) as u32)
            .collect();
        if step % 3 == 0 {
            guides.push(guides[0]);
        }
        let axis = DVec3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), 1.0);
        let points: Vec<f32> = guides
            .iter()
            .flat_map(|&k| {
                let now = exact.layer(0).unwrap().sculpt(k as usize).to_vec();
                flat(&rotate_about_root(&now, axis, rng.range(-0.3, 0.3)))
            })
            .collect();
        let a = dragged
            .layer_mut(0)
            .unwrap()
            .drag_sculpts(&guides, &points)
            .unwrap();
        let b = exact
            .layer_mut(0)
            .unwrap()
            .set_sculpts(&guides, &points)
            .unwrap();
        assert_eq!(a, b, "step {step}: the rows a step changes");
        all_rows.extend(a);
        let (da, db) = (
            moved(dragged.layer(0).unwrap(), &g, &current),
            moved(exact.layer(0).unwrap(), &g, &current),
        );
        let err = da
            .iter()
            .zip(&db)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0f32, f32::max);
        assert!(err < 1e-5, "step {step}: a dragged step is {err} off");
    }
    let lm = dragged.layer_mut(0).unwrap();
    let settled = lm.settle();
    assert!(!settled.is_empty());
    assert!(
        settled.iter().all(|r| all_rows.contains(r)),
        "settles only rows the stroke touched"
    );
    assert!(lm.settle().is_empty(), "a second settle has nothing to do");
    let (ra, rb) = (
        &dragged.layer(0).unwrap().sculpt_at_sim,
        &exact.layer(0).unwrap().sculpt_at_sim,
    );
    for (x, y) in ra.iter().zip(rb) {
        assert_eq!(
            x.map(f32::to_bits),
            y.map(f32::to_bits),
            "{mode:?}: settled bits"
        );
    }
    assert_eq!(
        moved(dragged.layer(0).unwrap(), &g, &current),
        moved(exact.layer(0).unwrap(), &g, &current)
    );
}

#[test]
fn a_dragged_stroke_settles_to_the_bits_of_its_sculpts_set_in_full() {
    for seed in [3, 8, 21] {
        check_stroke(Mode::Pre, seed);
        check_stroke(Mode::Post, seed);
    }
}

#[test]
fn a_refused_drag_changes_nothing() {
    let g = fixture_groom(grid_mesh(6, |_, _| 0.0), 60, 6, 4);
    let mut m = mover(&g, Mode::Pre);
    let lm = m.layer_mut(0).unwrap();
    let per = 3 * lm.points_per_style_guide();
    let before = moved(lm, &g, g.layers[0].curves.points());
    let n = lm.style_count() as u32;
    assert!(matches!(
        lm.drag_sculpts(&[0, n], &vec![0.5; 2 * per]),
        Err(GroomError::InvalidParameter { .. })
    ));
    assert!(matches!(
        lm.drag_sculpts(&[0], &vec![0.5; per - 3]),
        Err(GroomError::LengthMismatch { .. })
    ));
    // A bad point in the second guide: the first is not stored either.
    let mut pts = vec![0.5; 2 * per];
    pts[per + 4] = f32::NAN;
    for set in [LayerMover::drag_sculpts, LayerMover::set_sculpts] {
        assert!(matches!(
            set(lm, &[0, 1], &pts),
            Err(GroomError::InvalidParameter { .. })
        ));
        assert_eq!(lm.sculpt(0), lm.rest(0), "nothing stored");
    }
    assert!(lm.settle().is_empty());
    assert_eq!(moved(lm, &g, g.layers[0].curves.points()), before);
}

#[test]
fn an_exact_edit_after_a_drag_leaves_nothing_to_settle() {
    let g = fixture_groom(grid_mesh(6, |_, _| 0.0), 60, 6, 5);
    let mut m = mover(&g, Mode::Pre);
    let lm = m.layer_mut(0).unwrap();
    let rest = lm.rest(0).to_vec();
    let turned = flat(&rotate_about_root(&rest, DVec3::Z, 0.4));
    lm.drag_sculpts(&[0], &turned).unwrap();
    lm.set_sculpts(&[0], &turned).unwrap();
    assert!(
        lm.settle().is_empty(),
        "the full refresh made the rows exact"
    );
    lm.drag_sculpts(&[0], &flat(&rest)).unwrap();
    lm.reset_sculpt();
    assert!(lm.settle().is_empty(), "a reset is exact");
}
