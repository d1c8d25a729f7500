//! A groom's sim guides under a scalp motion: one [`StrandSim`] per sim
//! layer (each with its own parameters), a head sphere and a body capsule
//! fitted to the roots, and the demo motions applied per scope (head, eye
//! and face follow the head; body follows the body).

use glam::{DVec3, Vec3A};

use crate::groom::{Groom, Role, Scope};
use crate::motion::{self, MotionKind, Rigid};
use crate::sim::{fit_capsule, fit_sphere, Collider, SimError, SimParams, StrandSim};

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
}

fn v(p: DVec3) -> Vec3A {
    Vec3A::new(p.x as f32, p.y as f32, p.z as f32)
}

impl GroomSim {
    /// Sets up every sim layer at rest with `params` (per layer later via `layers[i].sim.params`).
    pub fn new(groom: &Groom, params: SimParams) -> Result<Self, SimError> {
        let mut layers = Vec::new();
        let (mut head_pts, mut body_pts) = (Vec::new(), Vec::new());
        for (li, l) in groom.layers.iter().enumerate() {
            if l.role != Role::Sim || l.curves.is_empty() {
                continue;
            }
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
        Ok(GroomSim {
            layers,
            head,
            body,
            neck,
        })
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
