//! The simulation timeline and the two styling modes (talk §3): post-sim
//! identity and tracking on every frame, and pre vs post on a scripted case.
use super::*;
use crate::demo::{generate, DemoParams};
use crate::groom::Groom;
use crate::mesh::PolyMesh;
use crate::progress::NoProgress;
use crate::sim::motion::MotionKind;
use crate::style_guides::select_style_guides;
use crate::style_mover::tests::{flat, rotate_about_root};
use crate::style_mover::StyleMover;
use crate::style_mover::{Mode, MoverOptions};
use glam::{DVec3, Vec3A};

fn small_groom() -> Groom {
    generate(
        &DemoParams {
            size: 0.03,
            ..DemoParams::default()
        },
        &mut NoProgress,
    )
    .unwrap()
}

fn post_mover(g: &Groom, style: &[Vec<u32>]) -> StyleMover {
    StyleMover::new(
        g,
        style,
        MoverOptions {
            mode: Mode::Post,
            ..Default::default()
        },
        &mut NoProgress,
    )
    .unwrap()
}

fn curve(points: &[f32], offsets: &[u32], c: usize) -> Vec<DVec3> {
    (offsets[c] as usize..offsets[c + 1] as usize)
        .map(|k| {
            DVec3::new(
                points[3 * k] as f64,
                points[3 * k + 1] as f64,
                points[3 * k + 2] as f64,
            )
        })
        .collect()
}

fn max_dist(a: &[DVec3], b: &[DVec3]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| p.distance(*q))
        .fold(0.0, f64::max)
}

#[test]
fn seeking_gives_the_bits_that_playing_gives() {
    let g = small_groom();
    let sim = GroomSim::new(&g, SimParams::default()).unwrap();
    let mut played = SimTimeline::new(sim.clone(), MotionKind::Shake, 24.0, 40).unwrap();
    let mut frames = Vec::new();
    for f in 0..40 {
        played.seek(f).unwrap();
        frames.push(played.sim().layers[0].sim.points());
    }
    let mut t = SimTimeline::new(sim, MotionKind::Shake, 24.0, 40).unwrap();
    // Forward jump, back to a snapshot, back to the start, and past the end (clamped).
    for (f, most_steps) in [
        (30, 30),
        (5, 5),
        (17, 8),
        (20, 3),
        (0, 0),
        (39, 39),
        (100, 0),
    ] {
        let steps = t.seek(f).unwrap();
        let f = f.min(39);
        assert_eq!(t.frame(), f);
        assert!(steps <= most_steps, "seek to {f}: {steps} steps");
        assert_eq!(t.sim().layers[0].sim.points(), frames[f], "frame {f}");
    }
    assert!(SimTimeline::new(t.sim().clone(), MotionKind::Still, 5.0, 10).is_err());
    assert!(SimTimeline::new(t.sim().clone(), MotionKind::Still, 24.0, 0).is_err());
}

#[test]
fn the_scalp_follows_the_head_and_body_transforms() {
    let g = small_groom();
    let sim = GroomSim::new(&g, SimParams::default()).unwrap();
    let (head, body) = sim.transforms(MotionKind::Still, 0.0);
    assert!(
        sim.pose_scalp(&g.scalp, &head, &body) == g.scalp.positions(),
        "still: the rest scalp"
    );
    assert_eq!(
        sim.pose_scalp_normals(&g.scalp, &head, &body),
        g.scalp.vertex_normals_f32(),
        "still: the rest normals"
    );
    assert!(sim.vertex_follows_head.iter().any(|&h| h));
    assert!(sim.vertex_follows_head.iter().any(|&h| !h));
    // Mid head turn: head vertices moved, and each root on a head triangle
    // (all of whose vertices follow the head) is where the solver pins it.
    let (head, body) = sim.transforms(MotionKind::HeadTurn, 0.6);
    let posed = sim.pose_scalp(&g.scalp, &head, &body);
    let moved = posed
        .iter()
        .zip(g.scalp.positions())
        .filter(|(a, b)| a != b)
        .count();
    assert!(moved > 0);
    let mesh = PolyMesh::new(
        g.scalp.topology().face_offsets().to_vec(),
        g.scalp.topology().face_vertices().to_vec(),
        posed,
    )
    .unwrap();
    // The turned rest normals agree with the posed mesh's own where the motion is rigid.
    let normals = sim.pose_scalp_normals(&g.scalp, &head, &body);
    let own = mesh.vertex_normals_f32();
    let rigid = (0..g.scalp.vertex_count())
        .filter(|&v| {
            g.scalp.topology().face_offsets().windows(2).all(|w| {
                let f = &g.scalp.topology().face_vertices()[w[0] as usize..w[1] as usize];
                !f.contains(&(v as u32))
                    || f.iter()
                        .all(|&u| sim.vertex_follows_head[u as usize] == sim.vertex_follows_head[v])
            })
        })
        .collect::<Vec<_>>();
    assert!(rigid.len() > 100);
    for &v in &rigid {
        let d = (0..3)
            .map(|c| (normals[3 * v + c] - own[3 * v + c]).abs())
            .fold(0.0f32, f32::max);
        assert!(d < 1e-4, "vertex {v}: {d}");
    }
    let l = &sim.layers[0];
    let layer = &g.layers[l.layer];
    let mut checked = 0;
    for c in 0..layer.curves.len() {
        let t = layer.roots.triangle[c] as usize;
        let f = g.scalp.triangle_face(t) as usize;
        if !g
            .scalp
            .topology()
            .face(f)
            .iter()
            .all(|&v| sim.vertex_follows_head[v as usize])
        {
            continue;
        }
        let p = mesh.triangle_point(
            t,
            layer.roots.uv[2 * c] as f64,
            layer.roots.uv[2 * c + 1] as f64,
        );
        let r = sim.layer_transform(0, &head, &body).apply(Vec3A::new(
            l.roots[3 * c],
            l.roots[3 * c + 1],
            l.roots[3 * c + 2],
        ));
        assert!(p.distance(DVec3::new(r.x as f64, r.y as f64, r.z as f64)) < 1e-4);
        checked += 1;
    }
    assert!(checked > 10);
}

#[test]
fn post_sim_without_a_sculpt_is_the_simulation_exactly_and_tracks_on_every_frame() {
    let g = small_groom();
    let style = select_style_guides(&g, 5.0, 1).unwrap();
    let mut mover = post_mover(&g, &style);
    let sim = GroomSim::new(&g, SimParams::default()).unwrap();
    let mut t = SimTimeline::new(sim, MotionKind::Shake, 24.0, 30).unwrap();
    let mut out: Vec<Vec<f32>> = g
        .layers
        .iter()
        .map(|l| l.curves.points().to_vec())
        .collect();
    for f in 0..30 {
        t.seek(f).unwrap();
        let (head, body) = t.transforms();
        let moved = post_sim_frame(t.sim(), &mut mover, &g, &head, &body, &mut out).unwrap();
        assert_eq!(moved, 0, "frame {f}");
        for l in &t.sim().layers {
            let sim_pts = l.sim.points();
            assert_eq!(out[l.layer], sim_pts, "frame {f}, layer {}", l.layer);
            // The tracking deformer: each style guide is an exact copy of its source.
            if let Ok(lm) = mover.layer(l.layer) {
                let offs = g.layers[l.layer].curves.offsets();
                for k in 0..lm.style_count() {
                    let src = curve(&sim_pts, offs, lm.style[k] as usize);
                    assert_eq!(lm.rest(k), &src[..], "frame {f}, style guide {k}");
                    assert_eq!(lm.sculpt(k), &src[..]);
                }
            }
        }
    }
}

/// Every style guide of the first sim layer tilted by `angle` about its root's
/// first tangent (a puff); returns the layer.
fn tilt_style_guides(g: &Groom, mover: &mut StyleMover, angle: f64) -> usize {
    let li = (0..g.layers.len())
        .find(|&l| mover.layer(l).is_ok())
        .unwrap();
    let lm = mover.layer_mut(li).unwrap();
    for k in 0..lm.style_count() {
        let s = lm.style[k] as usize;
        let t1 = lm.rest_frames()[s].t1;
        let rest = lm.rest(k).to_vec();
        lm.set_sculpt(k, &flat(&rotate_about_root(&rest, t1, angle)))
            .unwrap();
    }
    li
}

#[test]
fn post_sim_sculpt_rides_on_the_motion_on_every_frame() {
    // Scripted "simulation" frames with a known answer: every sim guide swung
    // about its root normal by θ(f), then carried by the head turn. The sculpt
    // combs each style guide about its root normal by 0.5, so on every frame
    // a style guide's source must come out swung by θ(f) + 0.5 and carried by
    // the head (rotations about one axis commute; UpRef keeps the normal).
    let g = small_groom();
    let style = select_style_guides(&g, 5.0, 1).unwrap();
    let mut mover = post_mover(&g, &style);
    let li = (0..g.layers.len())
        .find(|&l| mover.layer(l).is_ok())
        .unwrap();
    let sim = GroomSim::new(&g, SimParams::default()).unwrap();
    let i = sim.layers.iter().position(|l| l.layer == li).unwrap();
    let layer = &g.layers[li];
    let offs = layer.curves.offsets();
    let rest_curve = |c: usize| -> Vec<DVec3> {
        (0..layer.curves.curve_len(c))
            .map(|k| layer.curves.point(c, k))
            .collect()
    };
    let comb = 0.5;
    {
        let lm = mover.layer_mut(li).unwrap();
        for k in 0..lm.style_count() {
            let n = lm.rest_frames()[lm.style[k] as usize].n;
            let rest = lm.rest(k).to_vec();
            lm.set_sculpt(k, &flat(&rotate_about_root(&rest, n, comb)))
                .unwrap();
        }
    }
    let mut out = vec![0.0f32; layer.curves.points().len()];
    for f in 0..24 {
        let theta = 0.03 * f as f64;
        let (head, body) = sim.transforms(MotionKind::HeadTurn, f as f32 / 24.0);
        let r = *sim.layer_transform(i, &head, &body);
        let carry = |p: DVec3| {
            let q = r.apply(Vec3A::new(p.x as f32, p.y as f32, p.z as f32));
            DVec3::new(q.x as f64, q.y as f64, q.z as f64)
        };
        let lm = mover.layer_mut(li).unwrap();
        let normals: Vec<DVec3> = lm.rest_frames().iter().map(|fr| fr.n).collect();
        let frames = rotate_frames(lm.rest_frames(), r.rotation);
        let sim_pts: Vec<f32> = (0..layer.curves.len())
            .flat_map(|c| {
                flat(
                    &rotate_about_root(&rest_curve(c), normals[c], theta)
                        .into_iter()
                        .map(carry)
                        .collect::<Vec<_>>(),
                )
            })
            .collect();
        let rows = lm.post_frame(&sim_pts, offs, frames, &mut out).unwrap();
        assert!(!rows.is_empty());
        for k in 0..lm.style_count() {
            let s = lm.style[k] as usize;
            assert_eq!(
                lm.rest(k),
                &curve(&sim_pts, offs, s)[..],
                "frame {f}: tracking is an exact copy"
            );
            let want: Vec<DVec3> = rotate_about_root(&rest_curve(s), normals[s], theta + comb)
                .into_iter()
                .map(carry)
                .collect();
            // Exact up to f32 where UpRef's twist is whole: a segment within 20° of the root
            // normal fades the twist (algorithms.md §5.2), so there a rotation about the normal
            // no longer commutes with the encoding; those guides are held to 1 % of their length.
            let rc = rest_curve(s);
            let faded = rc.windows(2).any(|w| {
                (w[1] - w[0]).normalize().dot(normals[s]).abs() > 20f64.to_radians().cos()
            });
            let tol = if faded {
                0.01 * layer.curves.length(s)
            } else {
                1e-5
            };
            let d = max_dist(lm.sculpt(k), &want);
            assert!(
                d < tol,
                "frame {f}, style guide {k}: sculpt off by {d} (faded twist: {faded})"
            );
            let d = max_dist(&curve(&out, offs, s), &want);
            assert!(
                d < tol.max(1e-4),
                "frame {f}, source of style guide {k}: off by {d}"
            );
        }
    }
}

#[test]
fn pre_and_post_sim_give_the_different_expected_results_on_a_scripted_case() {
    // Limp hair (no shape or bend stiffness) under gravity, head still; every
    // style guide tilted by 0.6 rad. Pre: the tilted shape is the rest the
    // simulation starts from, so gravity has its say over the sculpt. Post:
    // the unsculpted hair is simulated and the tilt is reapplied every frame.
    let g = small_groom();
    let style = select_style_guides(&g, 5.0, 1).unwrap();
    let params = SimParams {
        bend: 0.0,
        shape: 0.0,
        ..SimParams::default()
    };
    let angle = 0.6;
    // Pre: the mover's output becomes the simulation's rest.
    let mut pre_mover =
        StyleMover::new(&g, &style, MoverOptions::default(), &mut NoProgress).unwrap();
    let li = tilt_style_guides(&g, &mut pre_mover, angle);
    let moved: Vec<Vec<f32>> = g
        .layers
        .iter()
        .enumerate()
        .map(|(l, layer)| {
            let mut out = layer.curves.points().to_vec();
            if let Ok(lm) = pre_mover.layer(l) {
                lm.apply(layer.curves.offsets(), layer.curves.points(), &mut out)
                    .unwrap();
            }
            out
        })
        .collect();
    let mut pre_sim = GroomSim::new(&g, params).unwrap();
    pre_sim.set_rest_points(&moved).unwrap();
    let i = pre_sim.layers.iter().position(|l| l.layer == li).unwrap();
    assert_eq!(
        pre_sim.layers[i].sim.points(),
        moved[li],
        "pre, frame 0: the sculpted rest"
    );
    let mut pre = SimTimeline::new(pre_sim, MotionKind::Still, 24.0, 49).unwrap();
    // Post.
    let mut post_mover = post_mover(&g, &style);
    tilt_style_guides(&g, &mut post_mover, angle);
    let mut post = SimTimeline::new(
        GroomSim::new(&g, params).unwrap(),
        MotionKind::Still,
        24.0,
        49,
    )
    .unwrap();
    let mut out: Vec<Vec<f32>> = g
        .layers
        .iter()
        .map(|l| l.curves.points().to_vec())
        .collect();
    let (head, body) = post.transforms();
    post_sim_frame(post.sim(), &mut post_mover, &g, &head, &body, &mut out).unwrap();
    let offs = g.layers[li].curves.offsets();
    let frame0 = (0..g.layers[li].curves.len())
        .map(|c| max_dist(&curve(&out[li], offs, c), &curve(&moved[li], offs, c)))
        .fold(0.0, f64::max);
    assert!(
        frame0 < 1e-4,
        "frame 0: post equals pre (both the sculpt), off by {frame0}"
    );
    // Two seconds later.
    pre.seek(48).unwrap();
    post.seek(48).unwrap();
    let (head, body) = post.transforms();
    post_sim_frame(post.sim(), &mut post_mover, &g, &head, &body, &mut out).unwrap();
    let pre_pts = pre.sim().layers[i].sim.points();
    let post_sim_pts = post.sim().layers[i].sim.points();
    let lm = post_mover.layer(li).unwrap();
    let (mut post_err, mut post_gap, mut pre_gap, mut pre_drop, mut len) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for k in 0..lm.style_count() {
        let s = lm.style[k] as usize;
        let sim_s = curve(&post_sim_pts, offs, s);
        let out_s = curve(&out[li], offs, s);
        // Post: the source comes out as its tracked sculpt, away from the simulation.
        post_err = post_err.max(max_dist(&out_s, lm.sculpt(k)));
        post_gap = post_gap.max(max_dist(&out_s, &sim_s));
        // Pre: the limp tilted hair fell like the untilted one.
        let p = curve(&pre_pts, offs, s);
        pre_gap = pre_gap.max(max_dist(&p, &sim_s));
        let sculpted = curve(&moved[li], offs, s);
        pre_drop = pre_drop.max(sculpted.last().unwrap().y - p.last().unwrap().y);
        len = len.max(g.layers[li].curves.length(s));
    }
    assert!(
        post_err < 1e-4,
        "post: the source is its sculpt, off by {post_err}"
    );
    assert!(
        post_gap > 0.2 * len,
        "post: the tilt rides on the simulation ({post_gap}, hair length {len})"
    );
    assert!(
        pre_gap < 0.01 * post_gap,
        "pre: gravity undid the tilt ({pre_gap} from the simulation vs post {post_gap})"
    );
    assert!(
        pre_drop > 0.1 * len,
        "pre: gravity lowers the sculpted tips by {pre_drop}"
    );
}

/// Every demo motion keeps segment lengths where strands lie on the head (the ears' tufts
/// hang over it): a point a collider reaches goes to the collider at its segment's length.
/// Before, alternating length and push-out left the tufts' tips 5 % long at size 0.05.
/// No point ends more than 1 cm inside a collider: the root's tangent plane has the last
/// word, and an ear's plane passes through the head's sphere (6 mm measured mid head turn;
/// the old solver 3.4 mm at rest).
#[test]
fn strands_on_the_colliders_keep_their_lengths_under_every_motion() {
    for size in [0.02, 0.05] {
        let g = generate(
            &DemoParams {
                size,
                ..DemoParams::default()
            },
            &mut NoProgress,
        )
        .unwrap();
        for m in [
            MotionKind::Still,
            MotionKind::HeadTurn,
            MotionKind::Nod,
            MotionKind::Shake,
            MotionKind::Jump,
        ] {
            let mut sim = GroomSim::new(&g, crate::sim::SimParams::default()).unwrap();
            let frames = 36;
            for f in 0..frames {
                sim.step(m, f as f32 / 24.0, 1.0 / 24.0).unwrap();
            }
            let (head, body) = sim.transforms(m, (frames - 1) as f32 / 24.0);
            let cols = sim.colliders(&head, &body);
            let (mut touching, mut deepest) = (0, 0.0f32);
            for l in &sim.layers {
                let e = l.sim.max_length_error();
                let name = &g.layers[l.layer].name;
                assert!(e < 1e-3, "size {size}, {m:?}, {name}: length error {e}");
                for i in 0..l.sim.point_count() {
                    for c in &cols {
                        let d = c.distance(l.sim.point(i)).0;
                        deepest = deepest.min(d);
                        touching += usize::from(d < 0.0025);
                    }
                }
            }
            // Where the root plane holds a point in, a few millimetres.
            assert!(
                deepest > -1e-2,
                "size {size}, {m:?}: {deepest} inside a collider"
            );
            assert!(
                touching > 0,
                "size {size}, {m:?}: some strands lie on a collider"
            );
        }
    }
}
