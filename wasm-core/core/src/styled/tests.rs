use super::*;
use crate::brush::tests::front_view;
use crate::brush::BrushKind;
use crate::demo::{generate, DemoParams};
use crate::progress::NoProgress;
use crate::sim::motion::MotionKind;
use crate::sim::{Playback, PlaybackError, SimParams};
use crate::style_mover::{Mode, MoverOptions};
use glam::DVec2;

/// The demo at 2 %, its style guides at 10 % (seed 1): the tests' small groom.
pub(crate) fn demo() -> StyledGroom {
    let g = generate(
        &DemoParams {
            size: 0.02,
            ..DemoParams::default()
        },
        &mut NoProgress,
    )
    .unwrap();
    let mut s = StyledGroom::new(g);
    s.select_style_guides(10.0, 1).unwrap();
    s
}

fn mover(s: &StyledGroom, mode: Mode) -> GroomMover {
    s.mover(
        MoverOptions {
            mode,
            ..MoverOptions::default()
        },
        &mut NoProgress,
    )
    .unwrap()
}

fn sim_layer(s: &StyledGroom) -> usize {
    (0..s.groom.layers.len())
        .max_by_key(|&l| s.style_sets()[l].len())
        .unwrap()
}

#[test]
fn a_new_mover_shows_the_rest_and_a_brush_step_moves_only_the_rows_it_names() {
    let s = demo();
    let mut m = mover(&s, Mode::Pre);
    for (l, layer) in s.groom.layers.iter().enumerate() {
        assert_eq!(
            m.moved(l).unwrap(),
            layer.curves.points(),
            "layer {l} starts at rest"
        );
    }
    let l = sim_layer(&s);
    let before = m.moved(l).unwrap().to_vec();
    let guides: Vec<u32> = (0..m.style_count(l) as u32).collect();
    let brush = Brush {
        kind: BrushKind::Comb,
        center: DVec2::new(400.0, 300.0),
        delta: DVec2::new(60.0, 0.0),
        radius: 400.0,
        strength: 1.0,
        falloff: 0.5,
        bend: 0.0,
        ignore_radius: true,
        symmetry: false,
        lie_flat: false,
        drag: false,
        stroke: 1,
    };
    let step = s
        .brush_step(&mut m, l, &guides, &front_view(), &brush)
        .unwrap();
    assert!(!step.rows.is_empty(), "the comb moved something");
    let after = m.moved(l).unwrap().to_vec();
    let off = s.groom.layers[l].curves.offsets();
    let rows: std::collections::HashSet<u32> = step.rows.iter().copied().collect();
    for c in 0..off.len() - 1 {
        let (a, b) = (3 * off[c] as usize, 3 * off[c + 1] as usize);
        if !rows.contains(&(c as u32)) {
            assert_eq!(
                &after[a..b],
                &before[a..b],
                "row {c} was not named and must not move"
            );
        }
    }
    // The rows it names are what a full update gives (the row update is exact).
    let moved_rows = m.moved_rows(l, &step.rows).unwrap();
    let full = m.apply(l).unwrap().to_vec();
    let expect: Vec<f32> = step
        .rows
        .iter()
        .flat_map(|&r| {
            full[3 * off[r as usize] as usize..3 * off[r as usize + 1] as usize].to_vec()
        })
        .collect();
    assert_eq!(moved_rows, expect);
}

#[test]
fn post_simulation_without_a_sculpt_is_the_simulation_and_at_rest_is_the_rest() {
    let s = demo();
    let mut m = mover(&s, Mode::Post);
    let mut pb =
        Playback::solver(&s, MotionKind::HeadTurn, 24.0, 12, SimParams::default()).unwrap();
    pb.seek(6).unwrap();
    pb.apply_to(&s, &mut m).unwrap();
    for (l, layer) in s.groom.layers.iter().enumerate() {
        if layer.role != crate::groom::Role::Sim {
            continue;
        }
        let frame = pb.points(&s, l).unwrap();
        let moved = m.moved(l).unwrap();
        let worst = frame
            .iter()
            .zip(moved)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f32, f32::max);
        assert!(
            worst < 1e-5,
            "layer {l}: the styled frame is {worst} off the simulation"
        );
    }
    m.at_rest(&s.groom).unwrap();
    for (l, layer) in s.groom.layers.iter().enumerate() {
        let worst = layer
            .curves
            .points()
            .iter()
            .zip(m.moved(l).unwrap())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f32, f32::max);
        assert!(
            worst < 1e-5,
            "layer {l}: back at rest is {worst} off the rest"
        );
    }
    // A pre-simulation mover is not restyled by a frame.
    let mut pre = mover(&s, Mode::Pre);
    assert_eq!(pb.apply_to(&s, &mut pre).unwrap(), 0);
    pb.set_rest(&pre).unwrap();
}

#[test]
fn errors_name_what_is_wrong() {
    let s = demo();
    let m = mover(&s, Mode::Pre);
    let l = sim_layer(&s);
    let e = m.style_rest(l, 9999).unwrap_err().to_string();
    assert!(e.starts_with("style guide 9999 does not exist"), "{e}");
    let e = m.moved_rows(l, &[1_000_000]).unwrap_err().to_string();
    assert!(e.starts_with("sim guide 1000000 does not exist"), "{e}");
    assert!(matches!(
        m.moved(99),
        Err(GroomError::NoSuchLayer { index: 99, .. })
    ));
    let bare = StyledGroom::new(s.groom.clone());
    assert!(matches!(
        bare.mover(MoverOptions::default(), &mut NoProgress),
        Err(GroomError::NoStyleGuides)
    ));
    assert!(matches!(
        Playback::cache(&s),
        Err(PlaybackError::NoAnimation)
    ));
    let mut st = s.clone();
    assert!(st.set_style_guides(l, &[u32::MAX]).is_err());
    assert_eq!(st.set_style_guides(l, &[5, 3, 5]).unwrap(), vec![3, 5]);
}

#[test]
fn a_grooms_movers_share_one_floor_built_only_when_first_needed() {
    let s = demo();
    let mut a = mover(&s, Mode::Pre);
    let floor = a.mover.shared_floor();
    assert!(
        !floor.is_built(),
        "setting up a mover does not build the floor"
    );
    for l in 0..s.groom.layers.len() {
        if a.style_count(l) > 0 {
            a.apply(l).unwrap();
        }
    }
    assert!(!floor.is_built(), "nor does moving an unsculpted groom");
    let b = mover(&s, Mode::Post);
    assert!(
        Arc::ptr_eq(&floor, &b.mover.shared_floor()),
        "a second mover (another mode) shares the floor"
    );
    let l = sim_layer(&s);
    let (split, _) = s.split_layer(l, &[0, 1, 2], "split off").unwrap();
    let c = mover(&split, Mode::Pre);
    assert!(
        Arc::ptr_eq(&floor, &c.mover.shared_floor()),
        "a split keeps the scalp, so the floor"
    );
    // Asked for once, it is built for every mover sharing it.
    let exact = crate::floor::Floor::for_groom(&s.groom);
    let _ = b.mover.floor();
    assert!(floor.is_built());
    let p = glam::DVec3::new(0.0, 2.0, 0.3);
    assert_eq!(a.mover.floor().probe(p), exact.probe(p));
    // A floor handed to a mover of another scalp is not used.
    let mut other = demo();
    let mut g = other.groom.clone();
    let moved: Vec<f32> = g.scalp.positions().iter().map(|x| x * 1.5).collect();
    let t = g.scalp.topology();
    g.scalp =
        crate::PolyMesh::new(t.face_offsets().to_vec(), t.face_vertices().to_vec(), moved).unwrap();
    other.groom = g;
    let d = StyleMover::with_floor(
        &other.groom,
        other.style_sets(),
        MoverOptions::default(),
        floor.clone(),
        &mut NoProgress,
    )
    .unwrap();
    assert!(!Arc::ptr_eq(&floor, &d.shared_floor()));
    assert_eq!(d.floor().scalp().positions(), other.groom.scalp.positions());
}

#[test]
fn rest_style_points_are_what_a_new_mover_holds() {
    let s = demo();
    let m = mover(&s, Mode::Pre);
    for l in 0..s.groom.layers.len() {
        let all: Vec<u32> = (0..m.style_count(l) as u32).collect();
        let held = if all.is_empty() {
            Vec::new()
        } else {
            m.sculpts(l, &all).unwrap()
        };
        assert_eq!(s.rest_style_points(l).unwrap(), held, "layer {l}");
    }
    // Curves of different lengths are resampled to the layer's longest, as
    // the mover does.
    let mut g = s.groom.clone();
    let l = sim_layer(&s);
    let c = &g.layers[l].curves;
    let mut offsets = vec![0u32];
    let mut pts = Vec::new();
    for i in 0..c.len() {
        let root = c.root(i);
        for k in 0..2 + i % 7 {
            let (y, z) = (0.01 * k as f64, 0.002 * (k * k) as f64);
            pts.extend([root.x as f32, (root.y + y) as f32, (root.z + z) as f32]);
        }
        offsets.push((pts.len() / 3) as u32);
    }
    g.layers[l].curves = crate::curves::CurveSet::new(offsets, pts).unwrap();
    let mut t = StyledGroom::new(g);
    t.select_style_guides(10.0, 1).unwrap();
    let m = mover(&t, Mode::Pre);
    let all: Vec<u32> = (0..m.style_count(l) as u32).collect();
    assert_eq!(t.rest_style_points(l).unwrap(), m.sculpts(l, &all).unwrap());
    assert!(s.rest_style_points(99).is_err());
}

#[test]
fn a_playbacks_style_guides_are_where_the_frame_has_them_in_either_mode() {
    let s = demo();
    let l = sim_layer(&s);
    let c = &s.groom.layers[l].curves;
    // A sculpt: every style guide's tip raised (the rest is not the frame, in either mode).
    let p = tips_raised(c);
    for mode in [Mode::Pre, Mode::Post] {
        let mut m = mover(&s, mode);
        m.sculpt_from(l, &p).unwrap();
        m.apply(l).unwrap();
        let sculpt = m
            .sculpts(l, &(0..m.style_count(l) as u32).collect::<Vec<_>>())
            .unwrap();
        let mut pb =
            Playback::solver(&s, MotionKind::HeadTurn, 24.0, 24, SimParams::default()).unwrap();
        if mode == Mode::Pre {
            pb.set_rest(&m).unwrap();
        }
        pb.seek(0).unwrap();
        pb.apply_to(&s, &mut m).unwrap();
        // At rest: post-simulation, the sculpt; pre-simulation, the mover's output at
        // the style guides' sim guides (the sculpt where the floor let it be), which the
        // solver starts from.
        let at0 = pb.style_points(&s, &m, l).unwrap();
        let rest = match mode {
            Mode::Pre => m.style_points_on(l, m.moved(l).unwrap()).unwrap(),
            Mode::Post => sculpt.clone(),
        };
        let worst = at0
            .iter()
            .zip(&rest)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f32::max);
        assert!(
            worst < 1e-5,
            "{mode:?}: frame 0's style guides are {worst} off the sculpt"
        );
        pb.seek(18).unwrap();
        pb.apply_to(&s, &mut m).unwrap();
        let at = pb.style_points(&s, &m, l).unwrap();
        // On a frame: each style guide is its source sim guide as drawn there.
        let drawn = match mode {
            Mode::Pre => pb.points(&s, l).unwrap(),
            Mode::Post => m.moved(l).unwrap().to_vec(),
        };
        let n = m.points_per_style_guide(l);
        for (g, &src) in m.style_sources(l).iter().enumerate() {
            let (a, b) = (
                c.offsets()[src as usize] as usize,
                c.offsets()[src as usize + 1] as usize,
            );
            assert_eq!(
                b - a,
                n,
                "the demo's style guides have their sim guides' points"
            );
            let got = &at[3 * n * g..3 * n * (g + 1)];
            let worst = got
                .iter()
                .zip(&drawn[3 * a..3 * b])
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f32::max);
            // Pre-simulation: the simulated sim guide itself. Post-simulation: the
            // tracked sculpt brushes act on, which the moved sim guide follows to
            // within the posed root frames' difference from the style guide's own.
            let tol = if mode == Mode::Pre { 1e-5 } else { 5e-3 };
            assert!(
                worst < tol,
                "{mode:?}: style guide {g} is {worst} off its sim guide at frame 18"
            );
        }
        if mode == Mode::Post {
            let all: Vec<u32> = (0..m.style_count(l) as u32).collect();
            assert_eq!(at, m.sculpts(l, &all).unwrap(), "the tracked sculpts");
        }
        let moved = at
            .iter()
            .zip(&sculpt)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f32::max);
        assert!(
            moved > 1e-3,
            "{mode:?}: the head turn moves the style guides ({moved})"
        );
        // A layer without style guides has none; a wrong layer is named.
        if let Some(still) = (0..s.groom.layers.len()).find(|&x| m.style_count(x) == 0) {
            assert!(pb.style_points(&s, &m, still).unwrap().is_empty());
        }
        assert!(pb.style_points(&s, &m, 99).is_err());
    }
    let m = mover(&s, Mode::Pre);
    let e = m.style_points_on(l, &[0.0; 6]).unwrap_err().to_string();
    assert!(e.contains("sim-guide points of the layer"), "{e}");
}

/// `curves`' points with every curve's tip raised 1 cm, its root kept (a
/// sculpt for [`GroomMover::sculpt_from`]).
pub(crate) fn tips_raised(curves: &crate::curves::CurveSet) -> Vec<f32> {
    let mut p = curves.points().to_vec();
    for k in 0..curves.len() {
        let (a, b) = (
            curves.offsets()[k] as usize,
            curves.offsets()[k + 1] as usize,
        );
        for i in a..b {
            p[3 * i + 1] += 0.01 * (i - a) as f32 / (b - a) as f32;
        }
    }
    p
}

/// The largest coordinate difference of two point arrays.
fn worst_off(a: &[f32], b: &[f32]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f32::max)
}

#[test]
fn post_simulation_rows_moved_on_a_frame_are_styled_in_the_frames_pose_as_the_whole_frame() {
    // A sculpt set again on a turned head's frame (an undo, a brush step) moves the rows it
    // touches as styling that frame does: in the frame's root frames, not the rest's.
    let s = demo();
    let l = sim_layer(&s);
    let mut m = mover(&s, Mode::Post);
    m.sculpt_from(l, &tips_raised(&s.groom.layers[l].curves))
        .unwrap();
    m.apply(l).unwrap();
    let mut pb =
        Playback::solver(&s, MotionKind::HeadTurn, 24.0, 24, SimParams::default()).unwrap();
    pb.seek(18).unwrap();
    pb.apply_to(&s, &mut m).unwrap();
    let framed = m.moved(l).unwrap().to_vec();
    let guides: Vec<u32> = (0..m.style_count(l) as u32).collect();
    let sculpts = m.sculpts(l, &guides).unwrap();
    let rows = m
        .mover
        .layer_mut(l)
        .unwrap()
        .set_sculpts(&guides, &sculpts)
        .unwrap();
    assert!(!rows.is_empty());
    m.apply_rows(l, &rows).unwrap();
    let worst = worst_off(m.moved(l).unwrap(), &framed);
    assert!(
        worst < 1e-5,
        "rows moved again on the frame are {worst} off the frame's styling"
    );
    // The whole layer applied on the frame: the same.
    m.apply(l).unwrap();
    let worst = worst_off(m.moved(l).unwrap(), &framed);
    assert!(
        worst < 1e-5,
        "the layer applied on the frame is {worst} off the frame's styling"
    );
    // Back at rest the rest's frames again.
    m.at_rest(&s.groom).unwrap();
    let at_rest = m.moved(l).unwrap().to_vec();
    m.apply_rows(l, &rows).unwrap();
    assert_eq!(m.moved(l).unwrap(), &at_rest[..]);
}
