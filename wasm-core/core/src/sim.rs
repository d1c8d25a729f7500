//! Strand dynamics for sim guides: a position-based solver with exact
//! inextensibility (dynamic follow-the-leader, Müller et al. 2012), bending
//! and shape stiffness from the rest shape, damping, roots pinned to a moving
//! scalp, and collisions against spheres, capsules and the scalp.
//!
//! One step per strand, root to tip, in one pass:
//! 1. Verlet prediction with gravity and velocity damping (the root is set
//!    to its frame's position: pinned exactly).
//! 2. Bending: the point is pulled towards where the rest shape puts it
//!    relative to its parent segment (the rest turn between consecutive
//!    segments, carried by the parent's current direction).
//! 3. Shape (and twist): the point is pulled towards its rest position in
//!    the root's moving frame, so a twisted root twists the strand.
//! 4. Collisions: pushed out of every collider and onto the outer side of
//!    the root's tangent plane (the scalp).
//! 5. Follow-the-leader: the point is put back at its rest segment length
//!    from the parent, so segment lengths hold to rounding; the correction is
//!    fed back into the parent's velocity (the "dynamic" FTL damping).
//!
//! Stiffnesses are given per step at 60 steps per second and converted for
//! any step, so the look holds from 24 to 60 steps per second. Everything
//! is sequential f32 arithmetic: the same input gives the same bits.

use glam::{Quat, Vec3A};
use std::fmt;

use crate::curves::CurveSet;

/// Per-layer solver settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimParams {
    /// m/s², world space.
    pub gravity: [f32; 3],
    /// Velocity damping, 1/s (0 = none).
    pub damping: f32,
    /// Pull towards the rest turn between consecutive segments, per 1/60 s, in [0, 1].
    pub bend: f32,
    /// Pull towards the rest shape in the root's frame, per 1/60 s, in [0, 1].
    pub shape: f32,
    /// Follow-the-leader velocity correction in [0, 1] (0.9 in the paper).
    pub ftl_damping: f32,
    /// Distance kept from colliders and from the scalp's tangent plane, metres.
    pub margin: f32,
}

impl Default for SimParams {
    fn default() -> Self {
        SimParams {
            gravity: [0.0, -9.81, 0.0],
            damping: 2.0,
            bend: 0.35,
            shape: 0.02,
            ftl_damping: 0.9,
            margin: 0.002,
        }
    }
}

/// A collision shape in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Collider {
    Sphere {
        center: [f32; 3],
        radius: f32,
    },
    Capsule {
        a: [f32; 3],
        b: [f32; 3],
        radius: f32,
    },
}

impl Collider {
    /// Signed distance from `p` to the surface (negative inside) and the outward normal.
    pub fn distance(&self, p: Vec3A) -> (f32, Vec3A) {
        let (c, r) = match *self {
            Collider::Sphere { center, radius } => (Vec3A::from(center), radius),
            Collider::Capsule { a, b, radius } => {
                let (a, b) = (Vec3A::from(a), Vec3A::from(b));
                let ab = b - a;
                let t =
                    ((p - a).dot(ab) / ab.length_squared().max(f32::MIN_POSITIVE)).clamp(0.0, 1.0);
                (a + ab * t, radius)
            }
        };
        let d = p - c;
        let len = d.length();
        let n = if len > 0.0 { d / len } else { Vec3A::Y };
        (len - r, n)
    }

    /// The same shape moved by a rigid transform (rotation about `pivot`, then translation).
    pub fn transformed(&self, rotation: Quat, pivot: [f32; 3], translation: [f32; 3]) -> Collider {
        let (pv, t) = (Vec3A::from(pivot), Vec3A::from(translation));
        let f = |x: [f32; 3]| -> [f32; 3] { (rotation * (Vec3A::from(x) - pv) + pv + t).into() };
        match *self {
            Collider::Sphere { center, radius } => Collider::Sphere {
                center: f(center),
                radius,
            },
            Collider::Capsule { a, b, radius } => Collider::Capsule {
                a: f(a),
                b: f(b),
                radius,
            },
        }
    }
}

/// Where a strand's root is this step: position and orientation relative to rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RootFrame {
    pub position: [f32; 3],
    pub rotation: Quat,
}

/// What is wrong with a simulation request.
#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    /// `root_normals` must hold xyz per curve.
    NormalsLength { expected: usize, got: usize },
    /// A parameter is out of its range or not finite.
    BadParam {
        name: &'static str,
        value: f32,
        range: &'static str,
    },
    /// The time step must be finite and in (0, 0.1] seconds.
    BadStep { dt: f32 },
    /// One root frame per curve (or none, for the rest pose).
    RootsLength { expected: usize, got: usize },
    /// A root frame or a collider has a NaN or infinite value.
    NonFinite { what: &'static str, index: usize },
    /// New rest points must match the strands' layout.
    RestLength { expected: usize, got: usize },
    /// A segment of the rest shape has zero length.
    ZeroSegment { curve: usize, point: usize },
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NormalsLength { expected, got } => {
                write!(
                    f,
                    "simulation: {got} root-normal floats; expected {expected} (xyz per curve)"
                )
            }
            Self::BadParam { name, value, range } => {
                write!(
                    f,
                    "simulation parameter {name} = {value} is outside {range}"
                )
            }
            Self::BadStep { dt } => write!(f, "simulation time step {dt} s is not in (0, 0.1]"),
            Self::RootsLength { expected, got } => {
                write!(
                    f,
                    "simulation: {got} root frames; expected {expected} (one per curve) or none"
                )
            }
            Self::NonFinite { what, index } => {
                write!(f, "simulation: {what} {index} has a NaN or infinite value")
            }
            Self::RestLength { expected, got } => {
                write!(f, "simulation: {got} rest-point floats; expected {expected} (the strands' layout)")
            }
            Self::ZeroSegment { curve, point } => {
                write!(
                    f,
                    "simulation: curve {curve} has a zero-length segment ending at point {point}"
                )
            }
        }
    }
}

impl std::error::Error for SimError {}

impl SimParams {
    pub fn validate(&self) -> Result<(), SimError> {
        let check = |name, value: f32, lo: f32, hi: f32, range| {
            if value.is_finite() && value >= lo && value <= hi {
                Ok(())
            } else {
                Err(SimError::BadParam { name, value, range })
            }
        };
        for (i, g) in self.gravity.iter().enumerate() {
            check(
                ["gravity.x", "gravity.y", "gravity.z"][i],
                *g,
                -1000.0,
                1000.0,
                "[-1000, 1000] m/s²",
            )?;
        }
        check("damping", self.damping, 0.0, 1000.0, "[0, 1000] 1/s")?;
        check("bend", self.bend, 0.0, 1.0, "[0, 1]")?;
        check("shape", self.shape, 0.0, 1.0, "[0, 1]")?;
        check("ftl_damping", self.ftl_damping, 0.0, 1.0, "[0, 1]")?;
        check("margin", self.margin, 0.0, 1.0, "[0, 1] m")
    }
}

/// The strands of one layer and their state.
#[derive(Clone, Debug)]
pub struct StrandSim {
    pub params: SimParams,
    offsets: Vec<u32>,
    /// Rest points relative to their root (root-frame coordinates).
    rest_local: Vec<Vec3A>,
    /// Rest length of the segment ending at each point (0 at roots).
    rest_len: Vec<f32>,
    /// Bending reference (root frame): for a root's first segment its rest
    /// direction; further out, the change of rest direction from the parent
    /// segment (the rest turn, as a difference of unit vectors).
    bend_ref: Vec<Vec3A>,
    /// 1 / rest_len (0 at roots).
    inv_len: Vec<f32>,
    /// Root normals at rest.
    normals: Vec<Vec3A>,
    /// Rest root positions.
    roots: Vec<Vec3A>,
    x: Vec<Vec3A>,
    prev: Vec<Vec3A>,
    /// Follow-the-leader correction of each point this step (scratch).
    corr: Vec<Vec3A>,
}

fn vec(p: &[f32], i: usize) -> Vec3A {
    Vec3A::new(p[3 * i], p[3 * i + 1], p[3 * i + 2])
}

/// A per-step stiffness given at 60 steps per second, for a step of `dt`.
fn per_step(k: f32, dt: f32) -> f32 {
    if k >= 1.0 {
        1.0
    } else {
        1.0 - (1.0 - k).powf(dt * 60.0)
    }
}

/// Per-step constants.
struct StepConsts {
    g: Vec3A,
    keep: f32,
    bend: f32,
    shape: f32,
    margin: f32,
}

/// A strand's frame this step, and its last segment's direction.
#[derive(Clone, Copy, Default)]
struct Strand {
    start: usize,
    len: usize,
    root: Vec3A,
    m: glam::Mat3A,
    normal: Vec3A,
    parent_dir: Vec3A,
}

/// A collider with what its distance test needs precomputed.
struct Prepared {
    a: Vec3A,
    ab: Vec3A,
    inv_ab2: f32,
    reach: f32,
}

impl Prepared {
    fn new(c: &Collider) -> Self {
        let (a, b, r) = match *c {
            Collider::Sphere { center, radius } => {
                (Vec3A::from(center), Vec3A::from(center), radius)
            }
            Collider::Capsule { a, b, radius } => (Vec3A::from(a), Vec3A::from(b), radius),
        };
        let ab = b - a;
        let l2 = ab.length_squared();
        Prepared {
            a,
            ab,
            inv_ab2: if l2 > 0.0 { 1.0 / l2 } else { 0.0 },
            reach: r,
        }
    }

    /// How far to move `p` to be `margin` outside; None when it already is (no square root then).
    #[inline(always)]
    fn push_out(&self, p: Vec3A, margin: f32) -> Option<Vec3A> {
        let t = ((p - self.a).dot(self.ab) * self.inv_ab2).clamp(0.0, 1.0);
        let d = p - (self.a + self.ab * t);
        let reach = self.reach + margin;
        let l2 = d.length_squared();
        if l2 >= reach * reach {
            return None;
        }
        let l = l2.sqrt();
        let n = if l > 0.0 { d / l } else { Vec3A::Y };
        Some(n * (reach - l))
    }
}

impl StrandSim {
    /// Starts at rest on `curves` (their points are the rest shape) with the
    /// scalp normal at each root (xyz per curve).
    pub fn new(
        curves: &CurveSet,
        root_normals: &[f32],
        params: SimParams,
    ) -> Result<Self, SimError> {
        params.validate()?;
        if root_normals.len() != 3 * curves.len() {
            return Err(SimError::NormalsLength {
                expected: 3 * curves.len(),
                got: root_normals.len(),
            });
        }
        let n = curves.point_count();
        let mut s = StrandSim {
            params,
            offsets: curves.offsets().to_vec(),
            rest_local: vec![Vec3A::ZERO; n],
            rest_len: vec![0.0; n],
            bend_ref: vec![Vec3A::ZERO; n],
            inv_len: vec![0.0; n],
            normals: (0..curves.len())
                .map(|c| vec(root_normals, c).normalize_or(Vec3A::Y))
                .collect(),
            roots: vec![Vec3A::ZERO; curves.len()],
            x: (0..n).map(|i| vec(curves.points(), i)).collect(),
            prev: Vec::new(),
            corr: vec![Vec3A::ZERO; n],
        };
        s.set_rest(curves.points())?;
        Ok(s)
    }

    pub fn curve_count(&self) -> usize {
        self.offsets.len() - 1
    }

    pub fn offsets(&self) -> &[u32] {
        &self.offsets
    }

    /// Makes `points` (the strands' layout) the rest shape and puts the
    /// strands there at rest: the pre-simulation styling sets the state the
    /// simulation runs from.
    pub fn set_rest(&mut self, points: &[f32]) -> Result<(), SimError> {
        let n = self.x.len();
        if points.len() != 3 * n {
            return Err(SimError::RestLength {
                expected: 3 * n,
                got: points.len(),
            });
        }
        for c in 0..self.curve_count() {
            let (a, b) = (self.offsets[c] as usize, self.offsets[c + 1] as usize);
            let root = vec(points, a);
            if !root.is_finite() {
                return Err(SimError::NonFinite {
                    what: "rest point",
                    index: a,
                });
            }
            self.roots[c] = root;
            for i in a..b {
                let p = vec(points, i);
                if !p.is_finite() {
                    return Err(SimError::NonFinite {
                        what: "rest point",
                        index: i,
                    });
                }
                self.rest_local[i] = p - root;
                self.rest_len[i] = if i == a {
                    0.0
                } else {
                    p.distance(vec(points, i - 1))
                };
                if i > a && self.rest_len[i] <= 0.0 {
                    return Err(SimError::ZeroSegment {
                        curve: c,
                        point: i - a,
                    });
                }
                self.x[i] = p;
            }
            for i in a + 1..b {
                self.inv_len[i] = 1.0 / self.rest_len[i];
                let dir = (self.rest_local[i] - self.rest_local[i - 1]) / self.rest_len[i];
                self.bend_ref[i] = if i == a + 1 {
                    dir
                } else {
                    dir - (self.rest_local[i - 1] - self.rest_local[i - 2]) / self.rest_len[i - 1]
                };
            }
        }
        self.prev = self.x.clone();
        Ok(())
    }

    /// Back to the rest shape, at rest.
    pub fn reset(&mut self) {
        for c in 0..self.curve_count() {
            for i in self.offsets[c] as usize..self.offsets[c + 1] as usize {
                self.x[i] = self.roots[c] + self.rest_local[i];
            }
        }
        self.prev.clone_from(&self.x);
    }

    /// Current points, xyz interleaved, in the strands' layout.
    pub fn points(&self) -> Vec<f32> {
        let mut out = vec![0.0; 3 * self.x.len()];
        self.write_points(&mut out);
        out
    }

    pub fn write_points(&self, out: &mut [f32]) {
        for (i, p) in self.x.iter().enumerate() {
            out[3 * i..3 * i + 3].copy_from_slice(&p.to_array());
        }
    }

    /// Point `i` now.
    pub fn point(&self, i: usize) -> Vec3A {
        self.x[i]
    }

    /// Advances by `dt` seconds. `roots` gives each curve's root frame this
    /// step (empty: roots at rest); `colliders` are in world space.
    pub fn step(
        &mut self,
        dt: f32,
        roots: &[RootFrame],
        colliders: &[Collider],
    ) -> Result<(), SimError> {
        if !(dt.is_finite() && dt > 0.0 && dt <= 0.1) {
            return Err(SimError::BadStep { dt });
        }
        let curves = self.curve_count();
        if !roots.is_empty() && roots.len() != curves {
            return Err(SimError::RootsLength {
                expected: curves,
                got: roots.len(),
            });
        }
        for (i, r) in roots.iter().enumerate() {
            if !(Vec3A::from(r.position).is_finite() && r.rotation.is_finite()) {
                return Err(SimError::NonFinite {
                    what: "root frame",
                    index: i,
                });
            }
        }
        for (i, c) in colliders.iter().enumerate() {
            let ok = match *c {
                Collider::Sphere { center, radius } => {
                    Vec3A::from(center).is_finite() && radius.is_finite()
                }
                Collider::Capsule { a, b, radius } => {
                    Vec3A::from(a).is_finite() && Vec3A::from(b).is_finite() && radius.is_finite()
                }
            };
            if !ok {
                return Err(SimError::NonFinite {
                    what: "collider",
                    index: i,
                });
            }
        }
        let p = self.params;
        let k = StepConsts {
            g: Vec3A::from(p.gravity) * (dt * dt),
            keep: (1.0 - p.damping * dt).max(0.0),
            bend: per_step(p.bend, dt),
            shape: per_step(p.shape, dt),
            margin: p.margin,
        };
        let colliders: Vec<Prepared> = colliders.iter().map(Prepared::new).collect();
        // Strands advance in groups, point by point across the group: each strand is one long
        // chain of dependent operations (a point needs its parent's final position), and
        // interleaving several keeps the processor busy while each chain waits.
        const GROUP: usize = 8;
        let mut c0 = 0;
        while c0 < curves {
            let c1 = (c0 + GROUP).min(curves);
            let mut st = [Strand::default(); GROUP];
            let mut longest = 0;
            for c in c0..c1 {
                let (a, b) = (self.offsets[c] as usize, self.offsets[c + 1] as usize);
                let (root, q) = match roots.get(c) {
                    Some(r) => (Vec3A::from(r.position), r.rotation),
                    None => (self.roots[c], Quat::IDENTITY),
                };
                let m = glam::Mat3A::from_quat(q);
                st[c - c0] = Strand {
                    start: a,
                    len: b - a,
                    root,
                    m,
                    normal: m * self.normals[c],
                    parent_dir: Vec3A::ZERO,
                };
                self.x[a] = root;
                self.prev[a] = root;
                self.corr[a] = Vec3A::ZERO;
                longest = longest.max(b - a);
            }
            for j in 1..longest {
                for s in st[..c1 - c0].iter_mut() {
                    if j < s.len {
                        self.point_step(s.start + j, j == 1, s, &k, &colliders);
                    }
                }
            }
            // Dynamic follow-the-leader: each point's velocity takes back part of its child's correction.
            for s in &st[..c1 - c0] {
                for i in s.start + 1..(s.start + s.len).saturating_sub(1) {
                    self.prev[i] += self.corr[i + 1] * p.ftl_damping;
                }
            }
            c0 = c1;
        }
        Ok(())
    }

    #[inline(always)]
    fn point_step(
        &mut self,
        i: usize,
        first: bool,
        s: &mut Strand,
        k: &StepConsts,
        colliders: &[Prepared],
    ) {
        let (root, m, normal, parent_dir) = (s.root, s.m, s.normal, s.parent_dir);
        let (g, keep, bend, shape) = (k.g, k.keep, k.bend, k.shape);
        // 1. Prediction.
        let xo = self.x[i];
        let mut xi = xo + (xo - self.prev[i]) * keep + g;
        self.prev[i] = xo;
        let parent = self.x[i - 1];
        let len = self.rest_len[i];
        // 2. Bending: the parent's current direction turned by the rest turn.
        let reference = m * self.bend_ref[i];
        // Not normalised: the length projection below restores the length, and the pull only
        // needs the direction to first order (saves a square root and a division per point).
        let goal_dir = if first {
            reference
        } else {
            parent_dir + reference
        };
        xi += (parent + goal_dir * len - xi) * bend;
        // 3. Shape and twist: the rest pose in the root's frame.
        xi += (root + m * self.rest_local[i] - xi) * shape;
        // 4 and 5: the exact segment length, then collisions. Where a collider moves the
        // point: the length once more and the collider again, which has the last word (a
        // point never stays inside; its segment is off by the second-order remainder, only
        // where it touches). The scalp's tangent plane is met exactly, at the right length.
        let predicted = xi;
        let ftl = |x: Vec3A| {
            let d = x - parent;
            let l2 = d.length_squared();
            if l2 > 0.0 {
                parent + d * (len / l2.sqrt())
            } else {
                parent + goal_dir * len
            }
        };
        xi = ftl(xi);
        const PASSES: usize = 4;
        for pass in 0..PASSES {
            let mut pushed = false;
            for col in colliders {
                if let Some(push) = col.push_out(xi, k.margin) {
                    xi += push;
                    pushed = true;
                }
            }
            if !pushed {
                break;
            }
            if pass + 1 < PASSES {
                xi = ftl(xi);
            }
        }
        if (xi - root).dot(normal) < k.margin {
            // On the plane at height `margin` (or as low as the segment reaches), length kept.
            let d = xi - parent;
            let hp = ((parent - root).dot(normal) - k.margin).max(0.0);
            let down = hp.min(len);
            let tang = d - normal * d.dot(normal);
            let tl = tang.length();
            let tdir = if tl > 1e-12 {
                tang / tl
            } else {
                (goal_dir - normal * goal_dir.dot(normal))
                    .normalize_or(normal.any_orthonormal_vector())
            };
            xi = parent - normal * down + tdir * (len * len - down * down).max(0.0).sqrt();
        }
        s.parent_dir = (xi - parent) * self.inv_len[i];
        self.corr[i] = xi - predicted;
        self.x[i] = xi;
    }

    /// Largest |segment length − rest length| / rest length over all segments.
    pub fn max_length_error(&self) -> f32 {
        let mut e = 0.0f32;
        for c in 0..self.curve_count() {
            for i in self.offsets[c] as usize + 1..self.offsets[c + 1] as usize {
                let l = self.x[i].distance(self.x[i - 1]);
                e = e.max((l - self.rest_len[i]).abs() / self.rest_len[i]);
            }
        }
        e
    }

    /// Kinetic energy (velocities from the last step of `dt`) plus potential
    /// energy in gravity, per unit mass per point, summed (joules per kg).
    pub fn energy(&self, dt: f32) -> f64 {
        let g = Vec3A::from(self.params.gravity);
        let mut e = 0.0f64;
        for (x, pv) in self.x.iter().zip(&self.prev) {
            let v = (*x - *pv) / dt;
            e += 0.5 * v.length_squared() as f64 - g.dot(*x) as f64;
        }
        e
    }
}

/// A sphere inside a cloud of surface points: at their centroid, with the
/// radius of the `fraction` quantile of their distances (0.5: the median).
pub fn fit_sphere(points: &[Vec3A], fraction: f32) -> Option<Collider> {
    if points.is_empty() {
        return None;
    }
    let c = points.iter().fold(Vec3A::ZERO, |s, p| s + *p) / points.len() as f32;
    let mut d: Vec<f32> = points.iter().map(|p| p.distance(c)).collect();
    d.sort_by(f32::total_cmp);
    let r = d[((d.len() - 1) as f32 * fraction.clamp(0.0, 1.0)) as usize];
    Some(Collider::Sphere {
        center: c.into(),
        radius: r,
    })
}

/// A capsule inside a cloud of surface points: its axis is their principal
/// direction (power iteration on the covariance), its ends the extent of the
/// points along it less the radius, its radius the `fraction` quantile of
/// their distances from the axis.
pub fn fit_capsule(points: &[Vec3A], fraction: f32) -> Option<Collider> {
    if points.len() < 3 {
        return fit_sphere(points, fraction);
    }
    let n = points.len() as f32;
    let c = points.iter().fold(Vec3A::ZERO, |s, p| s + *p) / n;
    let cov = points.iter().fold(glam::Mat3A::ZERO, |m, p| {
        let d = *p - c;
        m + glam::Mat3A::from_cols(d * d.x, d * d.y, d * d.z)
    });
    let mut axis = Vec3A::new(0.577, 0.577, 0.577);
    for _ in 0..50 {
        axis = (cov * axis).normalize_or(Vec3A::Y);
    }
    let (mut lo, mut hi) = (f32::MAX, f32::MIN);
    let mut radial: Vec<f32> = Vec::with_capacity(points.len());
    for p in points {
        let d = *p - c;
        let t = d.dot(axis);
        lo = lo.min(t);
        hi = hi.max(t);
        radial.push((d - axis * t).length());
    }
    radial.sort_by(f32::total_cmp);
    let r = radial[((radial.len() - 1) as f32 * fraction.clamp(0.0, 1.0)) as usize];
    let (t0, t1) = if hi - lo > 2.0 * r {
        (lo + r, hi - r)
    } else {
        ((lo + hi) / 2.0, (lo + hi) / 2.0)
    };
    Some(Collider::Capsule {
        a: (c + axis * t0).into(),
        b: (c + axis * t1).into(),
        radius: r,
    })
}

#[cfg(test)]
mod tests;
