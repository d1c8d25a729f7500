//! A groom's sim guides under a scalp motion: one [`StrandSim`] per sim
//! layer (each with its own parameters), a head sphere and a body capsule
//! fitted to the roots, and the demo motions applied per scope (head, eye
//! and face follow the head; body follows the body).

use glam::{DQuat, DVec3, Quat, Vec3A};

use crate::error::GroomError;
use crate::groom::{Groom, Role, Scope};
use crate::interpolation::Frame;
use crate::mesh::PolyMesh;
use crate::share::Share;
use crate::sim::motion::{self, MotionKind, Rigid};
use crate::sim::{fit_capsule, fit_sphere, Collider, SimError, SimParams, StrandSim};
use crate::style_mover::StyleMover;

/// One simulated layer.
#[derive(Clone, Debug)]
pub struct SimLayer {
    /// Index of the layer in the groom.
    pub layer: usize,
    pub scope: Scope,
    pub sim: StrandSim,
    /// Rest root of each curve, xyz.
    pub roots: Vec<f32>,
}

/// The simulation of every sim layer of a groom.
#[derive(Clone, Debug)]
pub struct GroomSim {
    pub layers: Vec<SimLayer>,
    /// The head collider at rest (follows the head) and the body's (follows the body).
    pub head: Option<Collider>,
    pub body: Option<Collider>,
    /// The pivot of head motions.
    pub neck: Vec3A,
    /// Per scalp vertex: whether it follows the head (else the body).
    pub vertex_follows_head: Vec<bool>,
}

fn v(p: DVec3) -> Vec3A {
    Vec3A::new(p.x as f32, p.y as f32, p.z as f32)
}

/// The part that simulates each groom layer when `of` workers share a
/// playback ([`GroomSim::new_share`]): by the layers' points, which a solver
/// step and a post-simulation frame both go over.
pub fn sim_owners(groom: &Groom, of: usize) -> Vec<usize> {
    let costs: Vec<f64> = groom
        .layers
        .iter()
        .map(|l| match l.role {
            Role::Sim => l.curves.points().len() as f64,
            _ => 0.0,
        })
        .collect();
    crate::share::assign(&costs, of)
}

impl GroomSim {
    /// Sets up every sim layer at rest with `params` (per layer later via `layers[i].sim.params`).
    pub fn new(groom: &Groom, params: SimParams) -> Result<Self, SimError> {
        Self::new_share(groom, params, Share::WHOLE)
    }

    /// Part `share` of the simulation: the sim layers that part owns
    /// ([`sim_owners`]), under the colliders of the whole groom (fitted to
    /// every layer's roots), so each layer moves with the same bits as in
    /// the whole simulation: layers do not touch each other.
    pub fn new_share(groom: &Groom, params: SimParams, share: Share) -> Result<Self, SimError> {
        let owners = sim_owners(groom, share.of);
        let mut layers = Vec::new();
        let (mut head_pts, mut body_pts) = (Vec::new(), Vec::new());
        for (li, l) in groom.layers.iter().enumerate() {
            if l.role != Role::Sim || l.curves.is_empty() {
                continue;
            }
            let mine = share.owns(&owners, li);
            let n = l.curves.len();
            let mut normals = Vec::with_capacity(3 * n);
            let mut roots = Vec::with_capacity(3 * n);
            for c in 0..n {
                let (t, u, w) = (
                    l.roots.triangle[c] as usize,
                    l.roots.uv[2 * c] as f64,
                    l.roots.uv[2 * c + 1] as f64,
                );
                let nrm = groom.scalp.triangle_normal(t, u, w);
                normals.extend([nrm.x as f32, nrm.y as f32, nrm.z as f32]);
                let r = l.curves.root(c);
                roots.extend([r.x as f32, r.y as f32, r.z as f32]);
                if motion::follows_head(l.scope) {
                    head_pts.push(v(r));
                } else {
                    body_pts.push(v(r));
                }
            }
            if !mine {
                continue;
            }
            layers.push(SimLayer {
                layer: li,
                scope: l.scope,
                sim: StrandSim::new(&l.curves, &normals, params)?,
                roots,
            });
        }
        // Inside the surface the roots lie on: every root is on or outside its shape.
        let head = fit_sphere(&head_pts, 0.0);
        let body = fit_capsule(&body_pts, 0.0);
        let neck = match (head, body) {
            (Some(Collider::Sphere { center, radius }), Some(b)) => {
                // On the head's surface, towards the body.
                let c = Vec3A::from(center);
                c - b.distance(c).1 * radius
            }
            (Some(Collider::Sphere { center, radius }), None) => {
                Vec3A::from(center) - Vec3A::Y * radius
            }
            _ => Vec3A::ZERO,
        };
        let vertex_follows_head = vertex_follows(groom, head, body);
        Ok(GroomSim {
            layers,
            head,
            body,
            neck,
            vertex_follows_head,
        })
    }

    /// Pre-simulation: makes `points` (per groom layer, the layer's curve
    /// layout; e.g. the style mover's output) the rest shape every sim layer
    /// runs from, and puts the strands there.
    pub fn set_rest_points(&mut self, points: &[Vec<f32>]) -> Result<(), SimError> {
        self.set_rest_shapes(points, true)
    }

    /// The rest shapes of every sim layer (per groom layer); with `place`
    /// the strands are put there, else they keep their state (see
    /// [`StrandSim::set_rest_shape`]).
    pub fn set_rest_shapes(&mut self, points: &[Vec<f32>], place: bool) -> Result<(), SimError> {
        for l in &mut self.layers {
            if let Some(p) = points.get(l.layer) {
                l.sim.set_rest_shape(p, place)?;
            }
        }
        Ok(())
    }

    /// The transform a layer's roots follow.
    pub fn layer_transform<'a>(&self, i: usize, head: &'a Rigid, body: &'a Rigid) -> &'a Rigid {
        if motion::follows_head(self.layers[i].scope) {
            head
        } else {
            body
        }
    }

    /// The scalp's rest vertex normals turned with each vertex's transform
    /// (exactly the rest normals where it does not move).
    pub fn pose_scalp_normals(&self, scalp: &PolyMesh, head: &Rigid, body: &Rigid) -> Vec<f32> {
        let mut out = scalp.vertex_normals_f32();
        for (v, n) in out.chunks_exact_mut(3).enumerate() {
            let r = if self.vertex_follows_head.get(v).copied().unwrap_or(true) {
                head
            } else {
                body
            };
            if r.rotation != Quat::IDENTITY {
                let q = r.rotation * glam::Vec3::new(n[0], n[1], n[2]);
                n.copy_from_slice(&[q.x, q.y, q.z]);
            }
        }
        out
    }

    /// The scalp's vertex positions under `head` and `body` (xyz).
    pub fn pose_scalp(&self, scalp: &PolyMesh, head: &Rigid, body: &Rigid) -> Vec<f32> {
        let mut out = Vec::with_capacity(scalp.positions().len());
        for (v, p) in scalp.positions().chunks_exact(3).enumerate() {
            let r = if self.vertex_follows_head.get(v).copied().unwrap_or(true) {
                head
            } else {
                body
            };
            if r.is_identity() {
                out.extend_from_slice(p);
                continue;
            }
            let q = r.apply(Vec3A::new(p[0], p[1], p[2]));
            out.extend([q.x, q.y, q.z]);
        }
        out
    }

    /// Puts every layer back at rest.
    pub fn reset(&mut self) {
        for l in &mut self.layers {
            l.sim.reset();
        }
    }

    /// The head and body transforms of `kind` at `t`.
    pub fn transforms(&self, kind: MotionKind, t: f32) -> (Rigid, Rigid) {
        motion::sample(kind, self.neck, t)
    }

    /// The colliders at `t` of `kind`.
    pub fn colliders(&self, head: &Rigid, body: &Rigid) -> Vec<Collider> {
        let mut out = Vec::new();
        let mv = |c: &Collider, r: &Rigid| {
            c.transformed(r.rotation, r.pivot.into(), r.translation.into())
        };
        if let Some(h) = &self.head {
            out.push(mv(h, head));
        }
        if let Some(b) = &self.body {
            out.push(mv(b, body));
        }
        out
    }

    /// One step of `dt` to time `t` of motion `kind`.
    pub fn step(&mut self, kind: MotionKind, t: f32, dt: f32) -> Result<(), SimError> {
        let (head, body) = self.transforms(kind, t);
        let cols = self.colliders(&head, &body);
        for l in &mut self.layers {
            let r = if motion::follows_head(l.scope) {
                &head
            } else {
                &body
            };
            let frames = motion::root_frames(r, &l.roots);
            l.sim.step(dt, &frames, &cols)?;
        }
        Ok(())
    }
}

/// Which scalp vertices follow the head: those of faces holding roots of
/// head, eye or face layers (a vote against body roots), else whichever
/// fitted shape is nearer.
fn vertex_follows(groom: &Groom, head: Option<Collider>, body: Option<Collider>) -> Vec<bool> {
    let scalp = &groom.scalp;
    let mut votes = vec![0i64; scalp.vertex_count()];
    for l in &groom.layers {
        let w = if motion::follows_head(l.scope) { 1 } else { -1 };
        for &t in &l.roots.triangle {
            let f = scalp.triangle_face(t as usize) as usize;
            for &v in scalp.topology().face(f) {
                votes[v as usize] += w;
            }
        }
    }
    votes
        .iter()
        .enumerate()
        .map(|(v, &n)| {
            if n != 0 {
                return n > 0;
            }
            let p = scalp.position(v as u32);
            let p = Vec3A::new(p.x as f32, p.y as f32, p.z as f32);
            match (head, body) {
                (Some(h), Some(b)) => h.distance(p).0 <= b.distance(p).0,
                (None, Some(_)) => false,
                _ => true,
            }
        })
        .collect()
}

/// The scalp with its vertices at `positions` (same topology), given in the
/// order of the file's vertices (a time sample; for a repaired scalp they are
/// carried to the working copy's vertices).
pub fn posed_scalp(scalp: &PolyMesh, positions: &[f32]) -> Result<PolyMesh, GroomError> {
    let expected = scalp.as_read().1.len();
    if positions.len() != expected {
        return Err(GroomError::LengthMismatch {
            what: "posed scalp positions (xyz per vertex)",
            expected,
            got: positions.len(),
        });
    }
    Ok(scalp.posed(positions)?)
}

/// Root frames of `roots` on a posed scalp (the rule every root's frame
/// follows, [`crate::interpolation::root_frame`]).
pub fn posed_root_frames(posed: &PolyMesh, roots: &crate::groom::RootBindings) -> Vec<Frame> {
    crate::interpolation::root_frames(posed, roots)
}

/// `frames` turned by `rotation` (bitwise the same frames for the identity).
pub fn rotate_frames(frames: &[Frame], rotation: Quat) -> Option<Vec<Frame>> {
    if rotation == Quat::IDENTITY {
        return None;
    }
    let q = DQuat::from_xyzw(
        rotation.x as f64,
        rotation.y as f64,
        rotation.z as f64,
        rotation.w as f64,
    )
    .normalize();
    Some(
        frames
            .iter()
            .map(|f| Frame {
                t1: q * f.t1,
                t2: q * f.t2,
                n: q * f.n,
            })
            .collect(),
    )
}

/// Post-simulation styling of the current simulated frame (talk §3): each
/// sim layer with style guides is tracked (the style guides follow their
/// sim guides) and the sculpt is reapplied on top, in the posed root frames.
/// `out[layer]` gets every groom layer's result (the simulation where no
/// sculpt reaches). Returns the number of sim guides the sculpt moved.
pub fn post_sim_frame(
    sim: &GroomSim,
    mover: &mut StyleMover,
    groom: &Groom,
    head: &Rigid,
    body: &Rigid,
    out: &mut [Vec<f32>],
) -> Result<usize, GroomError> {
    let mut moved = 0;
    for (i, l) in sim.layers.iter().enumerate() {
        let pts = l.sim.points();
        let dst = out.get_mut(l.layer).ok_or(GroomError::NoSuchLayer {
            index: l.layer,
            layers: groom.layers.len(),
        })?;
        match mover.layers.get_mut(l.layer).and_then(|m| m.as_mut()) {
            Some(lm) => {
                let r = sim.layer_transform(i, head, body);
                let frames = rotate_frames(lm.rest_frames(), r.rotation);
                dst.resize(pts.len(), 0.0);
                moved += lm
                    .post_frame(&pts, groom.layers[l.layer].curves.offsets(), frames, dst)?
                    .len();
            }
            None => *dst = pts,
        }
    }
    Ok(moved)
}
