//! A playback shared by layer between the workers of a pool: each part
//! plays the layers it owns with the bits the whole playback gives them, in
//! either mode, from the solver or from a file's time samples.
use super::motion::MotionKind;
use super::{sim_owners, Playback, PlaybackError, SimParams};
use crate::groom::Role;
use crate::io::document::GroomAnimation;
use crate::progress::NoProgress;
use crate::share::Share;
use crate::style_mover::{Mode, MoverOptions};
use crate::styled::tests::{demo, tips_raised};
use crate::styled::{GroomMover, StyledGroom};

/// A mover of `mode` with every style guide of every layer sculpted (the
/// tips raised), the worst case of a post-simulation frame.
fn sculpted(s: &StyledGroom, mode: Mode) -> GroomMover {
    let options = MoverOptions {
        mode,
        ..MoverOptions::default()
    };
    let mut m = s.mover(options, &mut NoProgress).unwrap();
    for (l, layer) in s.groom.layers.iter().enumerate() {
        if m.style_count(l) == 0 {
            continue;
        }
        m.sculpt_from(l, &tips_raised(&layer.curves)).unwrap();
        m.apply(l).unwrap();
    }
    m
}

fn sim_layers(s: &StyledGroom) -> Vec<usize> {
    let layers = &s.groom.layers;
    (0..layers.len())
        .filter(|&l| layers[l].role == Role::Sim)
        .collect()
}

/// The parts' layers are the whole's, each in one part.
fn check_partition(s: &StyledGroom, parts: &[Playback]) {
    let mut all: Vec<usize> = parts.iter().flat_map(|p| p.layers()).collect();
    all.sort_unstable();
    assert_eq!(all, sim_layers(s), "every sim layer in exactly one part");
}

/// Every part's layers at `frame`: the whole's points, and in post-simulation
/// mode the whole's styled points, bit for bit.
fn same_frame(
    s: &StyledGroom,
    whole: &mut Playback,
    parts: &mut [Playback],
    movers: &mut [GroomMover],
    frame: usize,
) {
    whole.seek(frame).unwrap();
    whole.apply_to(s, &mut movers[0]).unwrap();
    let (first, rest) = movers.split_at_mut(1);
    for (p, m) in parts.iter_mut().zip(rest) {
        p.seek(frame).unwrap();
        p.apply_to(s, m).unwrap();
        for l in p.layers() {
            let (a, b) = (whole.points(s, l).unwrap(), p.points(s, l).unwrap());
            assert!(
                a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()),
                "frame {frame}, layer {l}: the part's sim guides differ from the whole's"
            );
            let (a, b) = (first[0].moved(l).unwrap(), m.moved(l).unwrap());
            assert!(
                a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()),
                "frame {frame}, layer {l}: the part's styled frame differs from the whole's"
            );
        }
    }
}

fn solver(s: &StyledGroom, share: Share) -> Playback {
    let (motion, params) = (MotionKind::HeadTurn, SimParams::default());
    Playback::solver_share(s, motion, 24.0, 14, params, share).unwrap()
}

#[test]
fn each_part_of_a_shared_playback_plays_its_layers_with_the_wholes_bits_in_either_mode() {
    let s = demo();
    assert!(sim_layers(&s).len() >= 3);
    for mode in [Mode::Post, Mode::Pre] {
        for of in 1..=3 {
            let mut whole = solver(&s, Share::WHOLE);
            let mut parts: Vec<Playback> = (0..of)
                .map(|i| solver(&s, Share::new(i, of).unwrap()))
                .collect();
            check_partition(&s, &parts);
            // Each part its own mover, as each worker of a pool holds its own.
            let mut movers: Vec<GroomMover> = (0..=of).map(|_| sculpted(&s, mode)).collect();
            if mode == Mode::Pre {
                whole.set_rest(&movers[0]).unwrap();
                for (p, m) in parts.iter_mut().zip(&movers[1..]) {
                    p.set_rest(m).unwrap();
                }
            }
            // Forward, back past a snapshot, and on.
            for f in [3, 11, 5, 13] {
                same_frame(&s, &mut whole, &mut parts, &mut movers, f);
            }
            // Parameters of one layer, given to every part: the part that plays it
            // takes them, the others only start over; still the whole's bits.
            let i = sim_layers(&s).len() - 1;
            let stiff = SimParams {
                bend: 0.9,
                ..SimParams::default()
            };
            whole.set_params(&s, i, stiff).unwrap();
            for p in &mut parts {
                p.set_params(&s, i, stiff).unwrap();
                assert_eq!(p.frame(), 0);
            }
            if mode == Mode::Pre {
                whole.set_rest(&movers[0]).unwrap();
                for (p, m) in parts.iter_mut().zip(&movers[1..]) {
                    p.set_rest(m).unwrap();
                }
            }
            for f in [7, 2] {
                same_frame(&s, &mut whole, &mut parts, &mut movers, f);
            }
        }
    }
}

#[test]
fn a_parts_layers_follow_the_layers_points_and_another_parts_layer_is_refused_by_name() {
    let s = demo();
    let owners = sim_owners(&s.groom, 2);
    assert_eq!(
        owners,
        sim_owners(&s.groom, 2),
        "every worker computes the same"
    );
    let part = solver(&s, Share::new(1, 2).unwrap());
    for l in sim_layers(&s) {
        assert_eq!(part.layers().contains(&l), owners[l] == 1, "layer {l}");
    }
    let theirs = *sim_layers(&s)
        .iter()
        .find(|&&l| owners[l] == 0)
        .expect("part 0 plays a layer");
    let e = part.points(&s, theirs).unwrap_err().to_string();
    assert!(e.contains("another part of the pool plays this one"), "{e}");
    // A layer that is not simulated is its rest in any part.
    if let Some(still) = (0..s.groom.layers.len()).find(|&l| s.groom.layers[l].role != Role::Sim) {
        assert_eq!(
            part.points(&s, still).unwrap(),
            s.groom.layers[still].curves.points()
        );
    }
    assert!(matches!(
        Playback::cache_share(&s, Share::new(0, 2).unwrap()),
        Err(PlaybackError::NoAnimation)
    ));
}

#[test]
fn a_shared_playback_of_a_files_samples_styles_each_layer_as_the_whole() {
    let mut s = demo();
    let sims = sim_layers(&s);
    // Three time samples: each sim layer swept sideways a little more each frame.
    s.animation = GroomAnimation {
        times: vec![0.0, 1.0, 2.0],
        fps: 24.0,
        scalp: Vec::new(),
        layers: (0..s.groom.layers.len())
            .map(|l| {
                if !sims.contains(&l) {
                    return Vec::new();
                }
                let rest = s.groom.layers[l].curves.points();
                (0..3)
                    .map(|f| {
                        let mut p = rest.to_vec();
                        p.iter_mut().step_by(3).for_each(|x| *x += 0.002 * f as f32);
                        p
                    })
                    .collect()
            })
            .collect(),
    };
    let mut whole = Playback::cache(&s).unwrap();
    let mut parts: Vec<Playback> = (0..2)
        .map(|i| Playback::cache_share(&s, Share::new(i, 2).unwrap()).unwrap())
        .collect();
    check_partition(&s, &parts);
    let mut movers: Vec<GroomMover> = (0..3).map(|_| sculpted(&s, Mode::Post)).collect();
    for f in [2, 0, 1] {
        same_frame(&s, &mut whole, &mut parts, &mut movers, f);
        given_is_whole(&s, &mut whole, &mut parts, f);
    }
    // A pre-simulation rest needs the solver, in a share as in the whole.
    assert!(matches!(
        parts[0].set_rest(&movers[1]),
        Err(PlaybackError::NeedsSolver { .. })
    ));
}

/// Part 0's mover given every other part's layers at `frame`
/// ([`Playback::apply_given`]) is the whole playback's mover there, bit for
/// bit on every sim layer (the worker showing the groom before an edit).
fn given_is_whole(s: &StyledGroom, whole: &mut Playback, parts: &mut [Playback], frame: usize) {
    let mut want = sculpted(s, Mode::Post);
    let mut mine = sculpted(s, Mode::Post);
    whole.seek(frame).unwrap();
    whole.apply_to(s, &mut want).unwrap();
    for p in parts.iter_mut() {
        p.seek(frame).unwrap();
    }
    parts[0].apply_to(s, &mut mine).unwrap();
    for p in &parts[1..] {
        for l in p.layers() {
            let points = p.points(s, l).unwrap();
            parts[0].apply_given(s, &mut mine, l, &points).unwrap();
        }
    }
    for l in sim_layers(s) {
        let (a, b) = (want.moved(l).unwrap(), mine.moved(l).unwrap());
        assert!(
            a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()),
            "frame {frame}, layer {l}: styled from another part's points, not the whole's bits"
        );
    }
}

#[test]
fn a_part_given_the_other_parts_frames_styles_every_layer_as_the_whole_playback() {
    let s = demo();
    let mut whole = solver(&s, Share::WHOLE);
    let mut parts: Vec<Playback> = (0..3)
        .map(|i| solver(&s, Share::new(i, 3).unwrap()))
        .collect();
    // The others' layers include some that follow the head and some the body.
    let others: Vec<usize> = parts[1..].iter().flat_map(|p| p.layers()).collect();
    let heads = others
        .iter()
        .filter(|&&l| super::motion::follows_head(s.groom.layers[l].scope))
        .count();
    assert!(
        heads > 0 && heads < others.len(),
        "{others:?}: {heads} follow the head"
    );
    for f in [9, 4, 12] {
        given_is_whole(&s, &mut whole, &mut parts, f);
    }
    // Points of another length, or of a layer that is not simulated, are refused by what they are.
    let mut m = sculpted(&s, Mode::Post);
    let l = others[0];
    let short = vec![0.0; 6];
    let e = parts[0]
        .apply_given(&s, &mut m, l, &short)
        .unwrap_err()
        .to_string();
    assert!(e.contains("a sim layer's points at this frame"), "{e}");
    // A pre-simulation mover is left as it is.
    let mut pre = sculpted(&s, Mode::Pre);
    let before = pre.moved(l).unwrap().to_vec();
    let points = parts[1..]
        .iter()
        .find(|p| p.layers().contains(&l))
        .unwrap()
        .points(&s, l)
        .unwrap();
    assert_eq!(parts[0].apply_given(&s, &mut pre, l, &points).unwrap(), 0);
    assert_eq!(pre.moved(l).unwrap(), &before[..]);
}
