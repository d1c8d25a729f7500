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
use wide::f32x4;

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
///
/// Stored four strands to a SIMD lane set (structure of arrays): slot
/// `group.start + j` holds point `j` of the group's four strands, one per
/// lane, so one step runs four strands' dependent chains at once.
#[derive(Clone, Debug)]
pub struct StrandSim {
    pub params: SimParams,
    offsets: Vec<u32>,
    /// Root normals at rest, per curve.
    normals: Vec<Vec3A>,
    /// Rest root positions, per curve.
    roots: Vec<Vec3A>,
    groups: Vec<Group>,
    /// Per slot: rest point relative to its root (root frame).
    rest_local: Vec<V3>,
    /// Per slot: bending reference (root frame): the first segment's rest
    /// direction, further out the change of rest direction from the parent.
    bend_ref: Vec<V3>,
    /// Per slot: rest length of the segment ending there, and its inverse (0 where unused).
    rest_len: Vec<f32x4>,
    inv_len: Vec<f32x4>,
    /// Per slot: lanes holding a point (all bits set) or padding (zero).
    active: Vec<f32x4>,
    x: Vec<V3>,
    prev: Vec<V3>,
}

/// Four strands stepped together.
#[derive(Clone, Copy, Debug)]
struct Group {
    /// First slot.
    start: usize,
    /// Points of the longest of its strands.
    len: usize,
    /// Its curves (`usize::MAX` in unused lanes).
    curves: [usize; 4],
    /// All four lanes hold a strand of `len` points (no padding to mask).
    full: bool,
}

/// Three coordinates of four points.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct V3 {
    x: f32x4,
    y: f32x4,
    z: f32x4,
}

impl V3 {
    const ZERO: V3 = V3 {
        x: f32x4::ZERO,
        y: f32x4::ZERO,
        z: f32x4::ZERO,
    };

    #[inline(always)]
    fn splat(v: Vec3A) -> V3 {
        V3 {
            x: f32x4::splat(v.x),
            y: f32x4::splat(v.y),
            z: f32x4::splat(v.z),
        }
    }
    #[inline(always)]
    fn lane(&self, l: usize) -> Vec3A {
        Vec3A::new(
            self.x.as_array()[l],
            self.y.as_array()[l],
            self.z.as_array()[l],
        )
    }
    #[inline(always)]
    fn set_lane(&mut self, l: usize, v: Vec3A) {
        let (mut x, mut y, mut z) = (self.x.to_array(), self.y.to_array(), self.z.to_array());
        x[l] = v.x;
        y[l] = v.y;
        z[l] = v.z;
        *self = V3 {
            x: x.into(),
            y: y.into(),
            z: z.into(),
        };
    }
    #[inline(always)]
    fn add(self, o: V3) -> V3 {
        V3 {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
    #[inline(always)]
    fn sub(self, o: V3) -> V3 {
        V3 {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
    #[inline(always)]
    fn scale(self, k: f32x4) -> V3 {
        V3 {
            x: self.x * k,
            y: self.y * k,
            z: self.z * k,
        }
    }
    #[inline(always)]
    fn dot(self, o: V3) -> f32x4 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Lanes of `a` where `mask` is set, else of `b`.
    #[inline(always)]
    fn select(mask: f32x4, a: V3, b: V3) -> V3 {
        V3 {
            x: mask.bitselect(a.x, b.x),
            y: mask.bitselect(a.y, b.y),
            z: mask.bitselect(a.z, b.z),
        }
    }
}

/// Four 3 × 3 rotations, column by column.
#[derive(Clone, Copy)]
struct M3 {
    c: [V3; 3],
}

impl M3 {
    #[inline(always)]
    fn apply(&self, v: V3) -> V3 {
        self.c[0]
            .scale(v.x)
            .add(self.c[1].scale(v.y))
            .add(self.c[2].scale(v.z))
    }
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

/// A collider with what its distance test needs precomputed.
struct Prepared {
    sphere: bool,
    a: V3,
    ab: V3,
    inv_ab2: f32x4,
    reach: f32x4,
}

impl Prepared {
    fn new(c: &Collider, margin: f32) -> Self {
        let (a, b, r) = match *c {
            Collider::Sphere { center, radius } => {
                (Vec3A::from(center), Vec3A::from(center), radius)
            }
            Collider::Capsule { a, b, radius } => (Vec3A::from(a), Vec3A::from(b), radius),
        };
        let ab = b - a;
        let l2 = ab.length_squared();
        Prepared {
            sphere: l2 == 0.0,
            a: V3::splat(a),
            ab: V3::splat(ab),
            inv_ab2: f32x4::splat(if l2 > 0.0 { 1.0 / l2 } else { 0.0 }),
            reach: f32x4::splat(r + margin),
        }
    }

    /// The nearest point of the collider's core (the sphere's centre, the capsule's axis) to `p`.
    #[inline(always)]
    fn core_point(&self, p: V3) -> V3 {
        if self.sphere {
            self.a
        } else {
            let t = (p.sub(self.a).dot(self.ab) * self.inv_ab2)
                .max(f32x4::ZERO)
                .min(f32x4::ONE);
            self.a.add(self.ab.scale(t))
        }
    }

    /// Moves the lanes of `p` closer than the margin to the surface out to it while keeping
    /// them at `len` from `parent`: the nearest point of the circle where the sphere of
    /// radius `len` about the parent meets the collider's reach (about the core point
    /// nearest `p`; exact for a sphere, and for a capsule wherever that core point holds).
    /// A parent inside the reach lowers it to the parent's own distance. Returns (lanes
    /// moved, lanes where no such circle exists — the parent on the core, or a segment
    /// longer than the circle's diameter — which were pushed straight out, their length off).
    #[inline(always)]
    fn push_out_at_length(&self, p: &mut V3, parent: V3, len: f32x4) -> (f32x4, f32x4) {
        let c = self.core_point(*p);
        let d = p.sub(c);
        let d2 = d.dot(d);
        if !d2.simd_lt(self.reach * self.reach).any() {
            return (f32x4::ZERO, f32x4::ZERO);
        }
        let u = parent.sub(c);
        let du2 = u.dot(u);
        let du = du2.sqrt();
        // A parent within the reach (a root on the margin, a point the root's plane holds):
        // the child is kept no deeper than the parent, never pulled in.
        let r = self.reach.min(du);
        let inside = d2.simd_lt(r * r);
        if !inside.any() {
            return (inside, inside);
        }
        let tiny = f32x4::splat(1e-12);
        let inv_du = f32x4::ONE / du.max(tiny);
        let uh = u.scale(inv_du);
        // The circle's plane lies `a` from the core point along `uh`; its radius is `h`.
        let a = (du2 + r * r - len * len) * f32x4::splat(0.5) * inv_du;
        let h2 = r * r - a * a;
        let w = d.sub(uh.scale(d.dot(uh)));
        let wl = w.dot(w).sqrt();
        let ok = h2.simd_gt(f32x4::ZERO) & wl.simd_gt(tiny);
        let on_circle = c
            .add(uh.scale(a))
            .add(w.scale(h2.max(f32x4::ZERO).sqrt() / wl.max(tiny)));
        let exact = inside & ok;
        let mut straight = *p;
        let fell_back = inside & !ok;
        if fell_back.any() {
            self.push_out(&mut straight);
        }
        *p = V3::select(exact, on_circle, V3::select(fell_back, straight, *p));
        (inside, fell_back)
    }

    /// Moves the lanes of `p` that are closer than `margin` to the surface out to it; returns
    /// the mask of lanes moved (no square root when none is).
    #[inline(always)]
    fn push_out(&self, p: &mut V3) -> f32x4 {
        let d = p.sub(self.core_point(*p));
        let l2 = d.dot(d);
        let inside = l2.simd_lt(self.reach * self.reach);
        if !inside.any() {
            return inside;
        }
        let l = l2.sqrt();
        // A point exactly on the axis goes out along +y.
        let safe = l.simd_gt(f32x4::ZERO);
        let inv = safe.bitselect(f32x4::ONE / l, f32x4::ZERO);
        let n = V3 {
            x: d.x * inv,
            y: safe.bitselect(d.y * inv, f32x4::ONE),
            z: d.z * inv,
        };
        *p = V3::select(inside, p.add(n.scale(self.reach - l)), *p);
        inside
    }
}

/// Per-step constants.
struct StepConsts {
    g: V3,
    keep: f32x4,
    bend: f32x4,
    shape: f32x4,
    margin: f32x4,
    ftl_damping: f32x4,
}

/// The four strands' frames at this point of the step.
struct Frame {
    first: bool,
    full: bool,
    root: V3,
    m: M3,
    normal: V3,
    parent_dir: V3,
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
        let mut groups = Vec::new();
        let mut slots = 0;
        for g0 in (0..curves.len()).step_by(4) {
            let mut cs = [usize::MAX; 4];
            let mut len = 0;
            let mut lens = [0; 4];
            for (l, c) in (g0..(g0 + 4).min(curves.len())).enumerate() {
                cs[l] = c;
                lens[l] = curves.curve_len(c);
                len = len.max(lens[l]);
            }
            let full = lens.iter().all(|&n| n == len);
            groups.push(Group {
                start: slots,
                len,
                curves: cs,
                full,
            });
            slots += len;
        }
        let mut s = StrandSim {
            params,
            offsets: curves.offsets().to_vec(),
            normals: (0..curves.len())
                .map(|c| vec(root_normals, c).normalize_or(Vec3A::Y))
                .collect(),
            roots: vec![Vec3A::ZERO; curves.len()],
            groups,
            rest_local: vec![V3::ZERO; slots],
            bend_ref: vec![V3::ZERO; slots],
            rest_len: vec![f32x4::ZERO; slots],
            inv_len: vec![f32x4::ZERO; slots],
            active: vec![f32x4::ZERO; slots],
            x: vec![V3::ZERO; slots],
            prev: vec![V3::ZERO; slots],
        };
        s.set_rest(curves.points())?;
        Ok(s)
    }

    pub fn curve_count(&self) -> usize {
        self.offsets.len() - 1
    }

    pub fn point_count(&self) -> usize {
        *self.offsets.last().unwrap_or(&0) as usize
    }

    pub fn offsets(&self) -> &[u32] {
        &self.offsets
    }

    /// Slot and lane of point `j` of curve `c`.
    fn at(&self, c: usize, j: usize) -> (usize, usize) {
        (self.groups[c / 4].start + j, c % 4)
    }

    /// Curve and index within it of point `i` of the layout.
    fn curve_of(&self, i: usize) -> (usize, usize) {
        let c = self.offsets.partition_point(|&o| o as usize <= i) - 1;
        (c, i - self.offsets[c] as usize)
    }

    /// Makes `points` (the strands' layout) the rest shape and puts the
    /// strands there at rest: the pre-simulation styling sets the state the
    /// simulation runs from.
    pub fn set_rest(&mut self, points: &[f32]) -> Result<(), SimError> {
        let n = self.point_count();
        if points.len() != 3 * n {
            return Err(SimError::RestLength {
                expected: 3 * n,
                got: points.len(),
            });
        }
        if let Some(i) = points.iter().position(|v| !v.is_finite()) {
            return Err(SimError::NonFinite {
                what: "rest point",
                index: i / 3,
            });
        }
        for c in 0..self.curve_count() {
            let a = self.offsets[c] as usize;
            let len = self.offsets[c + 1] as usize - a;
            for j in 1..len {
                if vec(points, a + j) == vec(points, a + j - 1) {
                    return Err(SimError::ZeroSegment { curve: c, point: j });
                }
            }
        }
        for c in 0..self.curve_count() {
            let a = self.offsets[c] as usize;
            let len = self.offsets[c + 1] as usize - a;
            let root = vec(points, a);
            self.roots[c] = root;
            let mut prev_dir = Vec3A::ZERO;
            for j in 0..len {
                let (slot, l) = self.at(c, j);
                let p = vec(points, a + j);
                let local = p - root;
                self.rest_local[slot].set_lane(l, local);
                self.x[slot].set_lane(l, p);
                let mut active = self.active[slot].to_array();
                active[l] = f32::from_bits(u32::MAX);
                self.active[slot] = active.into();
                if j > 0 {
                    let seg = p - vec(points, a + j - 1);
                    let rl = seg.length();
                    let dir = seg / rl;
                    let mut lens = (
                        self.rest_len[slot].to_array(),
                        self.inv_len[slot].to_array(),
                    );
                    lens.0[l] = rl;
                    lens.1[l] = 1.0 / rl;
                    self.rest_len[slot] = lens.0.into();
                    self.inv_len[slot] = lens.1.into();
                    self.bend_ref[slot].set_lane(l, if j == 1 { dir } else { dir - prev_dir });
                    prev_dir = dir;
                }
            }
        }
        self.prev.clone_from(&self.x);
        Ok(())
    }

    /// Back to the rest shape, at rest.
    pub fn reset(&mut self) {
        for g in &self.groups {
            let roots = V3 {
                x: std::array::from_fn(|l| self.roots.get(g.curves[l]).map_or(0.0, |r| r.x)).into(),
                y: std::array::from_fn(|l| self.roots.get(g.curves[l]).map_or(0.0, |r| r.y)).into(),
                z: std::array::from_fn(|l| self.roots.get(g.curves[l]).map_or(0.0, |r| r.z)).into(),
            };
            for j in 0..g.len {
                let s = g.start + j;
                self.x[s] = V3::select(self.active[s], roots.add(self.rest_local[s]), V3::ZERO);
            }
        }
        self.prev.clone_from(&self.x);
    }

    /// Current points, xyz interleaved, in the strands' layout.
    pub fn points(&self) -> Vec<f32> {
        let mut out = vec![0.0; 3 * self.point_count()];
        self.write_points(&mut out);
        out
    }

    pub fn write_points(&self, out: &mut [f32]) {
        for c in 0..self.curve_count() {
            let a = self.offsets[c] as usize;
            for j in 0..self.offsets[c + 1] as usize - a {
                let (s, l) = self.at(c, j);
                out[3 * (a + j)..3 * (a + j) + 3].copy_from_slice(&self.x[s].lane(l).to_array());
            }
        }
    }

    /// Point `i` of the layout now.
    pub fn point(&self, i: usize) -> Vec3A {
        let (c, j) = self.curve_of(i);
        let (s, l) = self.at(c, j);
        self.x[s].lane(l)
    }

    /// Speed of point `i` over the last step of `dt`, m/s.
    pub fn speed(&self, i: usize, dt: f32) -> f32 {
        let (c, j) = self.curve_of(i);
        let (s, l) = self.at(c, j);
        (self.x[s].lane(l) - self.prev[s].lane(l)).length() / dt
    }

    /// Displaces point `i` (for tests and interactive tugs); its velocity is kept.
    pub fn nudge(&mut self, i: usize, by: Vec3A) {
        let (c, j) = self.curve_of(i);
        let (s, l) = self.at(c, j);
        let (x, p) = (self.x[s].lane(l), self.prev[s].lane(l));
        self.x[s].set_lane(l, x + by);
        self.prev[s].set_lane(l, p + by);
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
            g: V3::splat(Vec3A::from(p.gravity) * (dt * dt)),
            keep: f32x4::splat((1.0 - p.damping * dt).max(0.0)),
            bend: f32x4::splat(per_step(p.bend, dt)),
            shape: f32x4::splat(per_step(p.shape, dt)),
            margin: f32x4::splat(p.margin),
            ftl_damping: f32x4::splat(p.ftl_damping),
        };
        let colliders: Vec<Prepared> = colliders
            .iter()
            .map(|c| Prepared::new(c, p.margin))
            .collect();
        for gi in 0..self.groups.len() {
            let g = self.groups[gi];
            // The four root frames, as lanes (gathered as plain arrays, then loaded once).
            let mut lanes = [[0.0f32; 4]; 15];
            for (l, &c) in g.curves.iter().enumerate() {
                if c == usize::MAX {
                    continue;
                }
                let (r, q) = match roots.get(c) {
                    Some(r) => (Vec3A::from(r.position), r.rotation),
                    None => (self.roots[c], Quat::IDENTITY),
                };
                let mat = glam::Mat3A::from_quat(q);
                let n = mat * self.normals[c];
                let vals = [r, n, mat.x_axis, mat.y_axis, mat.z_axis];
                for (v, val) in vals.iter().enumerate() {
                    lanes[3 * v][l] = val.x;
                    lanes[3 * v + 1][l] = val.y;
                    lanes[3 * v + 2][l] = val.z;
                }
            }
            let v3 = |v: usize| V3 {
                x: lanes[3 * v].into(),
                y: lanes[3 * v + 1].into(),
                z: lanes[3 * v + 2].into(),
            };
            let (root, normal) = (v3(0), v3(1));
            let m = M3 {
                c: [v3(2), v3(3), v3(4)],
            };
            let s0 = g.start;
            self.x[s0] = V3::select(self.active[s0], root, V3::ZERO);
            self.prev[s0] = self.x[s0];
            let mut parent_dir = V3::ZERO;
            for j in 1..g.len {
                let f = Frame {
                    first: j == 1,
                    full: g.full,
                    root,
                    m,
                    normal,
                    parent_dir,
                };
                parent_dir = self.point_step(s0 + j, &f, &k, &colliders);
            }
        }
        Ok(())
    }

    /// One point of four strands; returns the new direction of the segment ending there.
    #[inline(always)]
    fn point_step(&mut self, s: usize, f: &Frame, k: &StepConsts, colliders: &[Prepared]) -> V3 {
        let (first, root, m, normal, parent_dir) = (f.first, f.root, &f.m, f.normal, f.parent_dir);
        // 1. Prediction.
        let xo = self.x[s];
        let mut xi = xo.add(xo.sub(self.prev[s]).scale(k.keep)).add(k.g);
        let parent = self.x[s - 1];
        let len = self.rest_len[s];
        // 2. Bending: the parent's current direction turned by the rest turn. Not normalised: the
        // length projection below restores the length, and the pull only needs the direction to
        // first order.
        let reference = m.apply(self.bend_ref[s]);
        let goal_dir = if first {
            reference
        } else {
            parent_dir.add(reference)
        };
        xi = xi.add(parent.add(goal_dir.scale(len)).sub(xi).scale(k.bend));
        // 3. Shape and twist: the rest pose in the root's frame.
        xi = xi.add(root.add(m.apply(self.rest_local[s])).sub(xi).scale(k.shape));
        // 4 and 5: the exact segment length, then collisions: a point a collider reaches goes to
        // the nearest point on it at the segment's length (exact for a sphere; a capsule's core
        // point may shift). A parent within the reach lowers it to the parent's own depth, so a
        // child is never pulled in. Where no such point exists the collider pushes straight
        // out and the length is restored. Then the root's tangent plane, met exactly at the
        // right length; colliders and plane in turn until neither moves the point. The plane
        // has the last word: where it passes through a collider (an ear's plane through the
        // head's sphere) a strand lying on it may end a little inside.
        let predicted = xi;
        // (A point exactly on its parent, which the pulls never produce, stays there a step.)
        let ftl = |x: V3| {
            let d = x.sub(parent);
            parent.add(d.scale(len / d.dot(d).sqrt().max(f32x4::splat(f32::MIN_POSITIVE))))
        };
        xi = ftl(xi);
        // On the root's tangent plane at height `margin` (or as low as the segment reaches),
        // length kept; returns the lanes moved.
        let onto_plane = |xi: &mut V3| {
            let below = xi.sub(root).dot(normal).simd_lt(k.margin);
            if below.any() {
                let d = xi.sub(parent);
                let hp = (parent.sub(root).dot(normal) - k.margin).max(f32x4::ZERO);
                let down = hp.min(len);
                let tang = d.sub(normal.scale(d.dot(normal)));
                let tl = tang.dot(tang).sqrt();
                let ok = tl.simd_gt(f32x4::splat(1e-12));
                let gt = goal_dir.sub(normal.scale(goal_dir.dot(normal)));
                let gl = gt.dot(gt).sqrt().max(f32x4::splat(1e-20));
                let tdir = V3::select(ok, tang.scale(f32x4::ONE / tl), gt.scale(f32x4::ONE / gl));
                let up = (len * len - down * down).max(f32x4::ZERO).sqrt();
                *xi = V3::select(
                    below,
                    parent.sub(normal.scale(down)).add(tdir.scale(up)),
                    *xi,
                );
            }
            below
        };
        // The colliders and the plane in turn until none moves the point (they meet where
        // the head's sphere and an ear's plane make a wedge); the plane has the last word.
        const PASSES: usize = 4;
        for pass in 0..PASSES {
            let (mut pushed, mut broke) = (f32x4::ZERO, f32x4::ZERO);
            for col in colliders {
                let (p, b) = col.push_out_at_length(&mut xi, parent, len);
                pushed |= p;
                broke |= b;
            }
            if broke.any() {
                xi = V3::select(broke, ftl(xi), xi);
            }
            // Settled once the colliders leave what the plane did alone.
            if pass > 0 && !pushed.any() {
                break;
            }
            if !onto_plane(&mut xi).any() {
                break;
            }
        }
        let new_dir = xi.sub(parent).scale(self.inv_len[s]);
        // Dynamic follow-the-leader: the parent's velocity takes back part of this correction
        // (the parent's own update is done, so this equals a second pass).
        let mut corr = xi.sub(predicted).scale(k.ftl_damping);
        if f.full {
            self.prev[s] = xo;
            self.x[s] = xi;
        } else {
            let active = self.active[s];
            corr = V3::select(active, corr, V3::ZERO);
            self.prev[s] = V3::select(active, xo, self.prev[s]);
            self.x[s] = V3::select(active, xi, xo);
        }
        if !first {
            self.prev[s - 1] = self.prev[s - 1].add(corr);
        }
        new_dir
    }

    /// Largest |segment length − rest length| / rest length over all segments.
    pub fn max_length_error(&self) -> f32 {
        let mut e = 0.0f32;
        for c in 0..self.curve_count() {
            let n = self.offsets[c + 1] as usize - self.offsets[c] as usize;
            for j in 1..n {
                let (s, l) = self.at(c, j);
                let len = self.x[s].lane(l).distance(self.x[s - 1].lane(l));
                let rest = self.rest_len[s].as_array()[l];
                e = e.max((len - rest).abs() / rest);
            }
        }
        e
    }

    /// Kinetic energy (velocities from the last step of `dt`) plus potential
    /// energy in gravity, per unit mass per point, summed (joules per kg).
    pub fn energy(&self, dt: f32) -> f64 {
        let g = Vec3A::from(self.params.gravity);
        let mut e = 0.0f64;
        for c in 0..self.curve_count() {
            let n = self.offsets[c + 1] as usize - self.offsets[c] as usize;
            for j in 0..n {
                let (s, l) = self.at(c, j);
                let (x, pv) = (self.x[s].lane(l), self.prev[s].lane(l));
                let v = (x - pv) / dt;
                e += 0.5 * v.length_squared() as f64 - g.dot(x) as f64;
            }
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
