//! The strand solver: four strands to a SIMD lane set, one pass root to tip
//! per step (see the module doc of `sim`).
use super::colliders::Prepared;
use super::*;
use crate::curves::CurveSet;
use glam::{Quat, Vec3A};
use wide::f32x4;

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
pub(super) struct Group {
    /// First slot.
    pub(super) start: usize,
    /// Points of the longest of its strands.
    pub(super) len: usize,
    /// Its curves (`usize::MAX` in unused lanes).
    pub(super) curves: [usize; 4],
    /// All four lanes hold a strand of `len` points (no padding to mask).
    pub(super) full: bool,
}

/// Three coordinates of four points.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct V3 {
    pub(super) x: f32x4,
    pub(super) y: f32x4,
    pub(super) z: f32x4,
}

impl V3 {
    const ZERO: V3 = V3 {
        x: f32x4::ZERO,
        y: f32x4::ZERO,
        z: f32x4::ZERO,
    };

    #[inline(always)]
    pub(super) fn splat(v: Vec3A) -> V3 {
        V3 {
            x: f32x4::splat(v.x),
            y: f32x4::splat(v.y),
            z: f32x4::splat(v.z),
        }
    }
    #[inline(always)]
    pub(super) fn lane(&self, l: usize) -> Vec3A {
        Vec3A::new(
            self.x.as_array()[l],
            self.y.as_array()[l],
            self.z.as_array()[l],
        )
    }
    #[inline(always)]
    pub(super) fn set_lane(&mut self, l: usize, v: Vec3A) {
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
    pub(super) fn add(self, o: V3) -> V3 {
        V3 {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
    #[inline(always)]
    pub(super) fn sub(self, o: V3) -> V3 {
        V3 {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
    #[inline(always)]
    pub(super) fn scale(self, k: f32x4) -> V3 {
        V3 {
            x: self.x * k,
            y: self.y * k,
            z: self.z * k,
        }
    }
    #[inline(always)]
    pub(super) fn dot(self, o: V3) -> f32x4 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Lanes of `a` where `mask` is set, else of `b`.
    #[inline(always)]
    pub(super) fn select(mask: f32x4, a: V3, b: V3) -> V3 {
        V3 {
            x: mask.bitselect(a.x, b.x),
            y: mask.bitselect(a.y, b.y),
            z: mask.bitselect(a.z, b.z),
        }
    }
}

/// Four 3 × 3 rotations, column by column.
#[derive(Clone, Copy)]
pub(super) struct M3 {
    pub(super) c: [V3; 3],
}

impl M3 {
    #[inline(always)]
    pub(super) fn apply(&self, v: V3) -> V3 {
        self.c[0]
            .scale(v.x)
            .add(self.c[1].scale(v.y))
            .add(self.c[2].scale(v.z))
    }
}

pub(super) fn vec(p: &[f32], i: usize) -> Vec3A {
    Vec3A::new(p[3 * i], p[3 * i + 1], p[3 * i + 2])
}

/// A per-step stiffness given at 60 steps per second, for a step of `dt`.
pub(super) fn per_step(k: f32, dt: f32) -> f32 {
    if k >= 1.0 {
        1.0
    } else {
        1.0 - (1.0 - k).powf(dt * 60.0)
    }
}

/// Per-step constants.
pub(super) struct StepConsts {
    pub(super) g: V3,
    pub(super) keep: f32x4,
    pub(super) bend: f32x4,
    pub(super) shape: f32x4,
    pub(super) margin: f32x4,
    pub(super) ftl_damping: f32x4,
}

/// The four strands' frames at this point of the step.
pub(super) struct Frame {
    pub(super) first: bool,
    pub(super) full: bool,
    pub(super) root: V3,
    pub(super) m: M3,
    pub(super) normal: V3,
    pub(super) parent_dir: V3,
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
    pub(super) fn at(&self, c: usize, j: usize) -> (usize, usize) {
        (self.groups[c / 4].start + j, c % 4)
    }

    /// Curve and index within it of point `i` of the layout.
    pub(super) fn curve_of(&self, i: usize) -> (usize, usize) {
        let c = self.offsets.partition_point(|&o| o as usize <= i) - 1;
        (c, i - self.offsets[c] as usize)
    }

    /// Makes `points` (the strands' layout) the rest shape and puts the
    /// strands there at rest: the pre-simulation styling sets the state the
    /// simulation runs from.
    pub fn set_rest(&mut self, points: &[f32]) -> Result<(), SimError> {
        self.set_rest_shape(points, true)
    }

    /// Makes `points` the shape the strands return to; with `place`, the
    /// strands are put there at rest (as [`Self::set_rest`]), else they keep
    /// where they are and how fast they move, and the solver pulls them
    /// toward the new shape from the next step on (a rest that changes
    /// over time: a pre-simulation shot's keyed emotes).
    pub fn set_rest_shape(&mut self, points: &[f32], place: bool) -> Result<(), SimError> {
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
                if place {
                    self.x[slot].set_lane(l, p);
                }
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
        if place {
            self.prev.clone_from(&self.x);
        }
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
    pub(super) fn point_step(
        &mut self,
        s: usize,
        f: &Frame,
        k: &StepConsts,
        colliders: &[Prepared],
    ) -> V3 {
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
