//! Emotes and shots on a real groom (Sintel): identity at weight 0,
//! exactness at weight 1 and at key frames, composition, the level-of-detail
//! round trip, USD round trips, pre- and post-simulation shots.
use super::*;
use crate::curves::CurveSet;
use crate::emote::Ease;
use crate::groom::Role;
use crate::io::emotes::{self, Motion, SetChoice};
use crate::progress::NoProgress;
use crate::style_mover::{Method, Mode, MoverOptions};
use glam::{DQuat, DVec3};

fn styled(percent: f64) -> Document {
    let (doc, scalp) = sintel();
    let mut d = ops::select_style_guides(doc, Some(scalp), percent, 7).unwrap();
    // Through USD once, as a user's file would be.
    d = read(usd::write_usda(&d).unwrap().as_bytes(), "styled.usda").unwrap();
    d
}

fn style_layer(d: &Document) -> &DocLayer {
    d.layers.iter().find(|l| l.role == Role::Style).unwrap()
}

/// A sculpt document: the style layer with each point of curve `g` moved
/// by `f(g, i, point)`.
fn sculpted(d: &Document, f: &dyn Fn(usize, usize, DVec3) -> DVec3) -> Document {
    let s = style_layer(d).clone();
    let c = &s.curves;
    let mut pts = c.points().to_vec();
    for g in 0..c.len() {
        let o = c.offsets()[g] as usize;
        for i in 0..c.curve_len(g) {
            let p = f(g, i, c.point(g, i));
            pts[3 * (o + i)..3 * (o + i) + 3]
                .copy_from_slice(&[p.x as f32, p.y as f32, p.z as f32]);
        }
    }
    Document {
        layers: vec![DocLayer {
            curves: CurveSet::new(c.offsets().to_vec(), pts).unwrap(),
            ..s
        }],
        scalp: None,
        emotes: Vec::new(),
        shots: Vec::new(),
        notes: None,
        colors: Vec::new(),
        ..d.clone()
    }
}

/// Each curve `pick` says turned by `deg` about `axis` at its root (a comb).
fn combed(d: &Document, axis: DVec3, deg: f64, pick: &dyn Fn(usize) -> bool) -> Document {
    let c = &style_layer(d).curves;
    let q = DQuat::from_axis_angle(axis.normalize(), deg.to_radians());
    sculpted(d, &|g, _, p| {
        let root = c.point(g, 0);
        if pick(g) {
            root + q * (p - root)
        } else {
            p
        }
    })
}

/// Every style guide pushed out from the middle of the roots (away from
/// the head, so the scalp's floor leaves it as it is), more towards the tip.
fn pushed_out(d: &Document, amount: f64) -> Document {
    let c = &style_layer(d).curves;
    let mid = (0..c.len()).map(|g| c.root(g)).sum::<DVec3>() / c.len() as f64;
    sculpted(d, &|g, i, p| {
        let out = (c.root(g) - mid).normalize();
        p + out * (amount * i as f64 / (c.curve_len(g) - 1) as f64)
    })
}

fn blend(d: &Document, w: &[(&str, f64)]) -> Document {
    let w: Vec<(String, f64)> = w.iter().map(|(n, w)| (n.to_string(), *w)).collect();
    emotes::move_with_emotes(
        d.clone(),
        &w,
        None,
        MoverOptions::default(),
        &mut NoProgress,
    )
    .unwrap()
    .0
}

fn with_emotes() -> (Document, Document, Document) {
    let d = styled(10.0);
    let n = style_layer(&d).curves.len();
    let a = combed(&d, DVec3::X, 30.0, &|g| g < n / 2);
    let b = combed(&d, DVec3::Z, -20.0, &|g| g >= n / 2);
    let d = emotes::add_emote(d, &a, "bristle").unwrap();
    let d = emotes::add_emote(d, &b, "droop").unwrap();
    (d, a, b)
}

#[test]
fn weight_zero_moves_nothing_and_weight_one_is_the_sculpt_bitwise() {
    let (d, a, _) = with_emotes();
    assert_eq!(d.emotes.len(), 2);
    assert_eq!(d.emotes[0].sim_layers(), vec!["sintel_hair".to_string()]);
    assert_eq!(d.emotes[0].style_guides(), 23);
    let zero = blend(&d, &[("bristle", 0.0), ("droop", 0.0)]);
    assert_eq!(
        zero.layers[0].curves, d.layers[0].curves,
        "weight 0: identity"
    );
    let one = blend(&d, &[("bristle", 1.0)]);
    let (direct, _) = ops::move_groom(
        d.clone(),
        &a,
        None,
        MoverOptions::default(),
        &mut NoProgress,
    )
    .unwrap();
    assert_eq!(
        one.layers[0].curves, direct.layers[0].curves,
        "weight 1: the emote's sculpt"
    );
    assert_eq!(style_layer(&one).curves, style_layer(&a).curves);
    // The emotes travel with the result.
    assert_eq!(one.emotes, d.emotes);
}

#[test]
fn half_a_comb_turns_each_segment_half_as_far() {
    let (d, _, _) = with_emotes();
    let rest = style_layer(&d).curves.clone();
    let half = blend(&d, &[("bristle", 0.5)]);
    let got = &style_layer(&half).curves;
    let one = blend(&d, &[("bristle", 1.0)]);
    let full = &style_layer(&one).curves;
    for g in 0..rest.len() / 2 {
        for i in 1..rest.curve_len(g) {
            let a = rest.point(g, i) - rest.point(g, i - 1);
            let b = got.point(g, i) - got.point(g, i - 1);
            let c = full.point(g, i) - full.point(g, i - 1);
            // Each segment turns half its minimal arc to the full comb (30°
            // for a segment ⟂ the comb's axis); f32 points: within 0.01°.
            let (deg, whole) = (
                a.angle_between(b).to_degrees(),
                a.angle_between(c).to_degrees(),
            );
            assert!(
                (deg - whole / 2.0).abs() < 0.01,
                "guide {g} segment {i}: {deg}° of {whole}°"
            );
            assert!((b.length() / a.length() - 1.0).abs() < 1e-4);
        }
    }
    for g in rest.len() / 2..rest.len() {
        assert_eq!(
            (0..rest.curve_len(g))
                .map(|i| got.point(g, i))
                .collect::<Vec<_>>(),
            (0..rest.curve_len(g))
                .map(|i| rest.point(g, i))
                .collect::<Vec<_>>(),
            "guide {g} is bristle's to leave alone"
        );
    }
}

#[test]
fn emotes_on_disjoint_style_guides_compose_as_one_after_the_other() {
    let (d, a, b) = with_emotes();
    let both = blend(&d, &[("bristle", 1.0), ("droop", 1.0)]);
    // One after the other: bristle's sculpt, then droop's on top of it.
    let n = style_layer(&d).curves.len();
    let mut pts = style_layer(&a).curves.points().to_vec();
    let c = &style_layer(&b).curves;
    let o = 3 * c.offsets()[n / 2] as usize;
    pts[o..].copy_from_slice(&c.points()[o..]);
    let mut ab = a.clone();
    ab.layers[0].curves = CurveSet::new(c.offsets().to_vec(), pts).unwrap();
    let (direct, _) = ops::move_groom(
        d.clone(),
        &ab,
        None,
        MoverOptions::default(),
        &mut NoProgress,
    )
    .unwrap();
    assert_eq!(style_layer(&both).curves, ab.layers[0].curves);
    assert_eq!(both.layers[0].curves, direct.layers[0].curves);
}

#[test]
fn a_coarse_emote_refined_on_a_finer_set_and_back_is_within_half_a_percent() {
    let coarse = styled(5.0);
    let fine = styled(20.0);
    let sculpt = pushed_out(&coarse, 3.0);
    let with = emotes::add_emote(coarse.clone(), &sculpt, "sweep").unwrap();
    let loaded = with.clone().into_groom(None).unwrap();
    let groom = &loaded.groom;
    let kmeans = fine.clone().into_groom(None).unwrap().style_guides;
    let coarse_set = loaded.style_guides.clone();
    let fine_set = emotes::nested(groom, &kmeans, &coarse_set);
    assert_eq!(fine_set[0].len(), kmeans[0].len());
    assert!(fine_set[0].len() > 3 * coarse_set[0].len());
    assert!(
        coarse_set[0]
            .iter()
            .all(|g| fine_set[0].binary_search(g).is_ok()),
        "the levels nest"
    );
    // The emote as its own set's mover carries it to the sim guides (the
    // sculpt read along the rest's spacing, kept above the scalp).
    let (moved, _) = ops::move_groom(
        coarse.clone(),
        &sculpt,
        None,
        MoverOptions::default(),
        &mut NoProgress,
    )
    .unwrap();
    let curve = |c: &CurveSet, g: u32| {
        (0..c.curve_len(g as usize))
            .map(|i| c.point(g as usize, i))
            .collect::<Vec<_>>()
    };
    let truth: Vec<Vec<DVec3>> = coarse_set[0]
        .iter()
        .map(|&g| curve(&moved.layers[0].curves, g))
        .collect();
    let src = style_layer(&coarse).source.as_ref().unwrap();
    let shapes: Vec<Vec<Vec<DVec3>>> = vec![coarse_set[0]
        .iter()
        .map(|s| {
            curve(
                &style_layer(&sculpt).curves,
                src.iter().position(|x| x == s).unwrap() as u32,
            )
        })
        .collect()];
    let guides: Vec<usize> = (0..truth.len()).collect();
    let m1 = |to: &Vec<Vec<u32>>| {
        let on = emotes::carry(groom, &coarse_set, &shapes, to, &mut NoProgress).unwrap();
        let back = emotes::carry(groom, to, &on, &coarse_set, &mut NoProgress).unwrap();
        crate::metrics::compare(&back[0], &truth, &guides, None).shape
    };
    let nested = m1(&fine_set);
    assert!(
        nested.max <= 0.005,
        "M1 mean {:.4} %, max {:.4} %",
        100.0 * nested.mean,
        100.0 * nested.max
    );
    // Without nesting, the harmonic field's peaks at the coarse roots are
    // lost on the way back (ARCHITECTURE.md): far over the bound.
    let loose = m1(&kmeans);
    assert!(
        loose.mean > 4.0 * nested.max.max(1e-4),
        "un-nested M1 {:.3} %",
        100.0 * loose.mean
    );
    // Through the document: a shot on the fine set starts from the coarse emote.
    let with = emotes::add_shot(
        with,
        "s",
        (1.0, 2.0),
        Some(SetChoice {
            percent: 20.0,
            seed: 7,
        }),
        Mode::Pre,
    )
    .unwrap();
    let with = emotes::key_shot(with, "s", 1.0, &[("sweep".into(), 1.0)], None).unwrap();
    let (played, report) =
        emotes::move_shot(with, "s", None, Method::Mover, &mut NoProgress).unwrap();
    assert_eq!(report.frames, 2);
    assert!(report.moved > 100, "{report:?}");
    assert_eq!(played.times, vec![1.0, 2.0]);
    assert_eq!(played.layers[0].samples.len(), 2);
    // The fine set holds the coarse guides, so they end where the emote put them.
    let last = &played.layers[0].samples[1];
    let c = &coarse.layers[0].curves;
    let mut worst = 0.0f64;
    for (g, t) in coarse_set[0].iter().zip(&truth) {
        let o = c.offsets()[*g as usize] as usize;
        for (i, p) in t.iter().enumerate() {
            let q = DVec3::new(
                last[3 * (o + i)] as f64,
                last[3 * (o + i) + 1] as f64,
                last[3 * (o + i) + 2] as f64,
            );
            worst = worst.max(q.distance(*p));
        }
    }
    assert!(worst < 0.05, "coarse guides in the fine shot: {worst}");
}

#[test]
fn a_shot_is_its_keys_blend_exactly_at_key_frames_and_monotone_between() {
    let (d, _, _) = with_emotes();
    let d = emotes::add_shot(d, "take1", (1.0, 9.0), None, Mode::Pre).unwrap();
    let d = emotes::key_shot(d, "take1", 1.0, &[("bristle".into(), 0.0)], None).unwrap();
    let d = emotes::key_shot(
        d,
        "take1",
        9.0,
        &[("bristle".into(), 1.0), ("droop".into(), 0.5)],
        None,
    )
    .unwrap();
    // A smooth key in the middle.
    let d = emotes::key_shot(
        d,
        "take1",
        5.0,
        &[("bristle".into(), 0.5)],
        Some(Ease::Smooth),
    )
    .unwrap();
    let s = d.shot("take1").unwrap();
    assert_eq!(
        s.keys.iter().map(|k| k.frame).collect::<Vec<_>>(),
        vec![1.0, 5.0, 9.0]
    );
    // Keying frame 5 started from the weights there (droop at 0.25) and set bristle.
    assert_eq!(s.keys[1].weight("droop"), 0.25);
    let (played, report) =
        emotes::move_shot(d.clone(), "take1", None, Method::Mover, &mut NoProgress).unwrap();
    assert_eq!(report.frames, 9);
    assert_eq!(played.times, (1..=9).map(f64::from).collect::<Vec<_>>());
    let sim = &played.layers[0];
    assert_eq!(sim.samples.len(), 9);
    // Key frames: the key's blend, bitwise.
    assert_eq!(
        sim.samples[0],
        d.layers[0].curves.points(),
        "frame 1: all weights 0"
    );
    let at9 = blend(&d, &[("bristle", 1.0), ("droop", 0.5)]);
    assert_eq!(sim.samples[8], at9.layers[0].curves.points());
    let at5 = blend(&d, &[("bristle", 0.5), ("droop", 0.25)]);
    assert_eq!(sim.samples[4], at5.layers[0].curves.points());
    // Between keys the bristled tips move one way only.
    let style = style_layer(&played);
    let c = &style.curves;
    let tip = |f: usize, g: usize| {
        let o = c.offsets()[g] as usize + c.curve_len(g) - 1;
        let s = &style.samples[f];
        DVec3::new(s[3 * o] as f64, s[3 * o + 1] as f64, s[3 * o + 2] as f64)
    };
    for g in 0..3 {
        let d: Vec<f64> = (0..9).map(|f| tip(f, g).distance(tip(0, g))).collect();
        assert!(
            d.windows(2).all(|w| w[1] >= w[0] - 1e-6),
            "guide {g}: {d:?}"
        );
        assert!(d[8] > d[4] && d[4] > 0.0);
    }
    // Hand-picked style guides replace the set's on their layer: picking the rig's own gives the
    // same frames; picking fewer changes them.
    let src: Vec<u32> = style_layer(&d).source.clone().unwrap();
    let name = d.layers[0].name.clone();
    let same = emotes::pick_shot_style_guides(d.clone(), "take1", &name, &src).unwrap();
    let (again, _) =
        emotes::move_shot(same, "take1", None, Method::Mover, &mut NoProgress).unwrap();
    assert_eq!(again.layers[0].samples, sim.samples);
    let fewer = emotes::pick_shot_style_guides(d, "take1", &name, &src[..src.len() / 2]).unwrap();
    let (other, _) =
        emotes::move_shot(fewer, "take1", None, Method::Mover, &mut NoProgress).unwrap();
    assert_ne!(other.layers[0].samples[8], sim.samples[8]);
}

#[test]
fn emotes_and_shots_round_trip_through_usda_and_usdc() {
    let (d, _, _) = with_emotes();
    let d = emotes::add_shot(
        d,
        "take 1",
        (10.0, 40.0),
        Some(SetChoice {
            percent: 5.0,
            seed: 3,
        }),
        Mode::Post,
    )
    .unwrap();
    let d = emotes::key_shot(
        d,
        "take 1",
        10.0,
        &[("bristle".into(), 0.25)],
        Some(Ease::Smooth),
    )
    .unwrap();
    let d = emotes::key_shot(d, "take 1", 40.0, &[("droop".into(), 1.0)], None).unwrap();
    let d = emotes::add_shot(d, "still", (1.0, 1.0), None, Mode::Pre).unwrap();
    // Hand-picked style guides of a layer travel with the shot.
    let sim = d
        .layers
        .iter()
        .find(|l| l.role == Role::Sim)
        .unwrap()
        .name
        .clone();
    let d = emotes::pick_shot_style_guides(d, "take 1", &sim, &[9, 3, 3, 0]).unwrap();
    assert_eq!(
        d.shot("take 1").unwrap().picked,
        vec![(sim.clone(), vec![0, 3, 9])]
    );
    let e = emotes::pick_shot_style_guides(d.clone(), "take 1", &sim, &[1 << 30]).unwrap_err();
    assert!(e.to_string().contains("is not one of"), "{e}");
    // A demo motion keeps its name; a still groom has no file motion to move with.
    let d = emotes::set_shot_motion(
        d,
        "still",
        Motion::Demo(crate::sim::motion::MotionKind::Nod),
    )
    .unwrap();
    assert_eq!(d.shot("still").unwrap().motion.name(), "nod");
    let no_file = emotes::set_shot_motion(d.clone(), "still", Motion::File).unwrap_err();
    assert!(no_file.to_string().contains("no time samples"), "{no_file}");
    let text = usd::write_usda(&d).unwrap();
    assert!(text.contains("tuft:motion = \"nod\""));
    assert!(
        text.contains("tuft:weight:bristle.timeSamples"),
        "{}",
        &text[..2000.min(text.len())]
    );
    for back in [
        read(text.as_bytes(), "e.usda").unwrap(),
        read(&usd::write_usdc(&d).unwrap(), "e.usdc").unwrap(),
    ] {
        assert_eq!(
            back.layers.len(),
            d.layers.len(),
            "emote curves are not groom layers"
        );
        assert_eq!(back.emotes, d.emotes);
        assert_eq!(back.shots.len(), 2);
        let (a, b) = (&back.shots[0], &d.shots[0]);
        assert_eq!(
            (&a.name, a.start, a.end, a.set, &a.picked, a.mode, a.motion),
            (&b.name, b.start, b.end, b.set, &b.picked, b.mode, b.motion)
        );
        assert_eq!(a.keys.len(), 2);
        for (x, y) in a.keys.iter().zip(&b.keys) {
            assert_eq!((x.frame, x.ease), (y.frame, y.ease));
            for n in ["bristle", "droop"] {
                assert_eq!(x.weight(n), y.weight(n), "{n} at {}", x.frame);
            }
        }
        assert_eq!(back.shots[1], d.shots[1]);
        assert!(back.warnings.is_empty(), "{:?}", back.warnings);
    }
    // Removing an emote removes its weights from the keys.
    let gone = emotes::remove_emote(d, "droop").unwrap();
    assert_eq!(gone.emotes.len(), 1);
    assert!(gone.shots[0]
        .keys
        .iter()
        .all(|k| k.weights.iter().all(|(n, _)| n != "droop")));
}

#[test]
fn bad_emote_and_shot_input_says_what_is_wrong() {
    let (d, a, _) = with_emotes();
    let msg = |r: Result<Document, ReadError>| r.unwrap_err().to_string();
    assert!(
        msg(emotes::add_emote(d.clone(), &a, "bristle")).contains("already has an emote 'bristle'")
    );
    assert!(msg(emotes::add_emote(d.clone(), &a, " ")).contains("name is empty"));
    assert!(msg(emotes::remove_emote(d.clone(), "nope"))
        .contains("no emote 'nope' (it has bristle, droop)"));
    assert!(msg(emotes::add_shot(
        d.clone(),
        "s",
        (5.0, 2.0),
        None,
        Mode::Pre
    ))
    .contains("out of order"));
    assert!(msg(emotes::key_shot(d.clone(), "s", 1.0, &[], None))
        .contains("no shot 's' (the groom has none)"));
    let s = emotes::add_shot(d.clone(), "s", (1.0, 5.0), None, Mode::Pre).unwrap();
    assert!(msg(emotes::key_shot(
        s.clone(),
        "s",
        1.0,
        &[("x".into(), 1.0)],
        None
    ))
    .contains("no emote 'x'"));
    assert!(msg(emotes::key_shot(
        s.clone(),
        "s",
        1.0,
        &[("bristle".into(), f64::NAN)],
        None
    ))
    .contains("not a number"));
    let w = emotes::key_shot(s, "s", 99.0, &[("bristle".into(), 1.0)], None).unwrap();
    assert!(
        w.warnings
            .iter()
            .any(|w| w.contains("outside its frames 1-5")),
        "{:?}",
        w.warnings
    );
    let unknown = emotes::move_with_emotes(
        d,
        &[("x".into(), 1.0)],
        None,
        MoverOptions::default(),
        &mut NoProgress,
    );
    assert!(unknown.unwrap_err().to_string().contains("no emote 'x'"));
}

#[test]
fn a_post_simulation_shot_rides_on_the_files_frames() {
    let (d, _, _) = with_emotes();
    // An animation cache: the sim layer swaying sideways over three frames.
    let rest = d.layers[0].curves.points().to_vec();
    let sway = |k: usize| -> Vec<f32> {
        let c = &d.layers[0].curves;
        let mut p = rest.clone();
        for g in 0..c.len() {
            let o = c.offsets()[g] as usize;
            for i in 0..c.curve_len(g) {
                p[3 * (o + i)] += 0.02 * k as f32 * i as f32;
            }
        }
        p
    };
    let mut anim = d.clone();
    anim.times = vec![1.0, 2.0, 3.0];
    anim.layers[0].samples = (0..3).map(sway).collect();
    let anim = emotes::add_shot(anim, "post", (1.0, 3.0), None, Mode::Post).unwrap();
    assert_eq!(anim.shot("post").unwrap().motion, Motion::File);
    let anim = emotes::key_shot(anim, "post", 1.0, &[("bristle".into(), 0.0)], None).unwrap();
    let anim = emotes::key_shot(anim, "post", 3.0, &[("bristle".into(), 1.0)], None).unwrap();
    let (played, report) =
        emotes::move_shot(anim, "post", None, Method::Mover, &mut NoProgress).unwrap();
    assert_eq!(report.frames, 3);
    let s = &played.layers[0].samples;
    // Weight 0 on frame 1: the file's frame, bitwise; frame 3 bristles on top of its sway.
    assert_eq!(s[0], sway(0));
    assert_ne!(s[2], sway(2));
    let c = &d.layers[0].curves;
    let roots_kept = (0..c.len()).all(|g| {
        let o = 3 * c.offsets()[g] as usize;
        s[2][o..o + 3] == sway(2)[o..o + 3]
    });
    assert!(roots_kept, "roots stay where the file has them");
}

#[test]
fn a_sessions_emote_layers_become_a_document_emote() {
    let d = styled(10.0);
    let st = style_layer(&d).clone();
    let mut out = d.clone();
    let sources = st.source.clone().unwrap();
    out.add_emote_layer(
        "grin",
        "sintel_hair",
        sources.clone(),
        st.curves.points().to_vec(),
    )
    .unwrap();
    assert_eq!(out.emotes.len(), 1);
    let e = &out.emotes[0].layers[0];
    assert_eq!(
        (e.name.as_str(), e.sim_layer.as_deref()),
        ("sintel_hair_style", Some("sintel_hair"))
    );
    assert_eq!(e.curves, st.curves);
    let back = read(usd::write_usda(&out).unwrap().as_bytes(), "g.usda").unwrap();
    assert_eq!(back.emotes, out.emotes);
    let err = |r: Result<(), ReadError>| r.unwrap_err().to_string();
    assert!(
        err(out.add_emote_layer("grin", "nope", sources.clone(), vec![0.0; 6]))
            .contains("no sim layer 'nope'")
    );
    assert!(
        err(out.add_emote_layer("grin", "sintel_hair", sources, vec![0.0; 7]))
            .contains("7 coordinates for 23 style guides")
    );
    assert!(
        err(out.add_emote_layer("grin", "sintel_hair", vec![9999], vec![0.0; 6]))
            .contains("source 9999 is not a sim guide")
    );
}

#[test]
fn a_layer_carried_to_a_nested_finer_set_keeps_its_guides_and_comes_back() {
    let g = crate::demo::small(0.05);
    let layer = (0..g.layers.len())
        .find(|&l| g.layers[l].role == Role::Sim && g.layers[l].curves.len() >= 60)
        .unwrap();
    let coarse = crate::style_guides::select_style_guides(&g, 5.0, 1).unwrap()[layer].clone();
    let fine0 = crate::style_guides::select_style_guides(&g, 25.0, 2).unwrap()[layer].clone();
    let fine = emotes::nested_layer(&g, layer, &fine0, &coarse);
    assert_eq!(fine.len(), fine0.len(), "nesting keeps the count");
    assert!(
        coarse.iter().all(|c| fine.binary_search(c).is_ok()),
        "the coarse set is inside"
    );
    // A comb on the coarse guides: each turned 25° about x at its root (the session's points: the
    // sim guide's own count).
    let c = &g.layers[layer].curves;
    let per = c.curve_len(coarse[0] as usize);
    let q = DQuat::from_rotation_x(25f64.to_radians());
    let mut points = Vec::new();
    for &s in &coarse {
        let pts: Vec<DVec3> = (0..c.curve_len(s as usize))
            .map(|k| c.point(s as usize, k))
            .collect();
        let root = pts[0];
        assert_eq!(pts.len(), per);
        for p in pts {
            let r = root + q * (p - root);
            points.extend([r.x as f32, r.y as f32, r.z as f32]);
        }
    }
    let up = emotes::carry_layer(&g, layer, (&coarse, &points, per), &fine, per).unwrap();
    assert_eq!(up.len(), 3 * per * fine.len());
    let back = emotes::carry_layer(&g, layer, (&fine, &up, per), &coarse, per).unwrap();
    // The truth is the sculpt as its own mover carries it (read along the rest's spacing, kept above
    // the scalp): the first carry at the coarse guides, which the nested set holds.
    let truth: Vec<f32> = coarse
        .iter()
        .flat_map(|c| {
            let i = fine.binary_search(c).unwrap();
            up[3 * per * i..3 * per * (i + 1)].to_vec()
        })
        .collect();
    // M1 per guide: the farthest point, in % of the guide's length (the issue's bound: 0.5 %).
    let mut worst = 0.0f64;
    for (a, b) in back.chunks_exact(3 * per).zip(truth.chunks_exact(3 * per)) {
        let p = |x: &[f32], i: usize| {
            DVec3::new(x[3 * i] as f64, x[3 * i + 1] as f64, x[3 * i + 2] as f64)
        };
        let len: f64 = (1..per).map(|i| p(b, i).distance(p(b, i - 1))).sum();
        let far = (0..per)
            .map(|i| p(a, i).distance(p(b, i)))
            .fold(0.0, f64::max);
        worst = worst.max(100.0 * far / len);
    }
    assert!(worst < 0.5, "round trip M1 {worst} %");
    // Bad input is named.
    let e = emotes::carry_layer(&g, layer, (&coarse, &points[..9], per), &fine, per).unwrap_err();
    assert!(e.to_string().contains("sculpt numbers"), "{e}");
    let e = emotes::carry_layer(&g, 99, (&coarse, &points, per), &fine, per).unwrap_err();
    assert!(e.to_string().contains("layer 99"), "{e}");
}

#[test]
fn review_notes_ride_on_the_groom_prim_through_usda_and_usdc() {
    let (mut d, _, _) = with_emotes();
    let notes = r#"[{"id":"n1","text":"crown 'too' flat \"here\"\nsee tip","frame":12,"position":[0.5,1.25,-2]},{"id":"n2","text":"ok","frame":3,"at":{"point":[0,1,0]}}]"#;
    d.notes = Some(notes.to_string());
    let text = usd::write_usda(&d).unwrap();
    assert!(
        text.contains("customData"),
        "{}",
        &text[..600.min(text.len())]
    );
    for back in [
        read(text.as_bytes(), "n.usda").unwrap(),
        read(&usd::write_usdc(&d).unwrap(), "n.usdc").unwrap(),
    ] {
        let want: serde_json::Value = serde_json::from_str(notes).unwrap();
        let got: serde_json::Value = serde_json::from_str(back.notes.as_deref().unwrap()).unwrap();
        assert_eq!(got, want);
        assert_eq!(back.layers.len(), d.layers.len());
    }
}
