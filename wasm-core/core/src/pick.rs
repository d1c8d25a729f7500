//! The curve under the cursor, found on the CPU: sim guides, style guides
//! and render hairs, as the viewport draws them.
//!
//! The viewport never keeps render hairs as points (the vertex shader
//! blends four sim guides per hair, see `render_hairs.rs`), so picking them
//! cannot scan a vertex buffer. Instead:
//!
//! * guides (sim and style) are cut into chunks of [`SEGMENTS_PER_CHUNK`]
//!   segments, one BVH per layer over the chunks' boxes;
//! * render hairs are grouped by their root triangle (the hairs of a layer on
//!   one scalp triangle form a *cluster*) and split along the curve parameter
//!   into [`HAIR_CHUNKS`] chunks. A cluster chunk's box is exact-conservative
//!   without visiting its hairs: a hair is `x + Σ w_k Q_k d_k(t)` with
//!   `x` in the triangle, `w ≥ 0`, `Σ w = 1` and `Q_k` the minimal rotation
//!   of the guide's root normal onto the hair's, so the chunk lies in the
//!   triangle's box plus the union of its guides' chunk boxes, each grown by
//!   `θ · |d|` (`|Qd − d| ≤ θ|d|` for a rotation by `θ`, and θ is at most
//!   the largest angle between a guide's normal and the triangle's vertex
//!   normals). A refit after an edit therefore costs guides × chunks plus
//!   clusters × (their few guides), not hairs;
//! * a query is the pick square (the cursor ± radius, in pixels) as four
//!   planes in world space plus the near plane; the boxes that meet it lead
//!   to exact tests: a chunk's segments are projected and measured in pixels,
//!   render-hair points evaluated exactly as the shader does (f32).
//!
//! The rule that picks one curve among those within the radius follows the
//! GPU id pass it replaces: the nearest on screen; among the curves within
//! half a pixel of that distance, the one in front; a point behind the scalp
//! (when the scalp is shown) does not count. [`PickScene::pick_scan`] applies
//! the same rule to a linear scan of every segment: the tests' reference.

pub mod bvh;
#[cfg(test)]
mod tests;

use crate::error::GroomError;
use crate::groom::Groom;
use crate::render_hairs::RenderHairs;
use bvh::{Aabb, Bvh};
use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};

/// Segments per guide chunk (a BVH primitive).
pub const SEGMENTS_PER_CHUNK: usize = 4;
/// Chunks along each render hair's parameter.
pub const HAIR_CHUNKS: usize = 4;
/// Render hairs blend this many guides (see `render_hairs.rs`).
const K: usize = crate::kernel_interpolation::K;
/// A hair's guide slot of weight 0 (grouping key only).
const NO_GUIDE: u16 = u16::MAX;

/// What a picked curve is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum CurveKind {
    RenderHair = 0,
    SimGuide = 1,
    StyleGuide = 2,
}

impl CurveKind {
    pub const ALL: [CurveKind; 3] = [Self::RenderHair, Self::SimGuide, Self::StyleGuide];
}

/// The camera and viewport a pick is made in.
#[derive(Clone, Copy, Debug)]
pub struct PickView {
    /// World to clip space (projection × view), OpenGL conventions.
    pub view_proj: Mat4,
    /// Viewport size in the units of the cursor (CSS pixels).
    pub width: f32,
    pub height: f32,
}

impl PickView {
    /// OpenGL perspective (vertical field of view in radians) × a
    /// right-handed look-at with +y up: the matrix three.js makes for a
    /// `PerspectiveCamera` looking from `eye` at `target`.
    pub fn look_at(eye: Vec3, target: Vec3, fov_y: f32, aspect: f32, near: f32, far: f32) -> Mat4 {
        let f = 1.0 / (fov_y / 2.0).tan();
        let proj = Mat4::from_cols(
            Vec4::new(f / aspect, 0.0, 0.0, 0.0),
            Vec4::new(0.0, f, 0.0, 0.0),
            Vec4::new(0.0, 0.0, (far + near) / (near - far), -1.0),
            Vec4::new(0.0, 0.0, 2.0 * far * near / (near - far), 0.0),
        );
        let fw = (target - eye).normalize();
        let s = fw.cross(Vec3::Y).normalize();
        let u = s.cross(fw);
        let view = Mat4::from_cols(
            Vec4::new(s.x, u.x, -fw.x, 0.0),
            Vec4::new(s.y, u.y, -fw.y, 0.0),
            Vec4::new(s.z, u.z, -fw.z, 0.0),
            Vec4::new(-s.dot(eye), -u.dot(eye), fw.dot(eye), 1.0),
        );
        proj * view
    }
}

/// One pick: where, how far, and what may be picked.
#[derive(Clone, Debug)]
pub struct PickRequest {
    /// Cursor, from the viewport's top-left corner.
    pub x: f32,
    pub y: f32,
    /// Greatest distance from the cursor to a picked curve.
    pub radius: f32,
    /// Whether the scalp hides what is behind it.
    pub scalp_occludes: bool,
    /// Per layer, per [`CurveKind`]: whether that kind of curve may be picked.
    pub pickable: Vec<[bool; 3]>,
    /// Per layer: render hairs drawn (a prefix of the layer's hairs, the level of detail).
    pub hairs_drawn: Vec<u32>,
    /// Points per drawn render hair (2..=64).
    pub points_per_hair: u32,
}

/// A picked curve: for style guides `index` is the position in the layer's
/// style-guide list, for render hairs the hair's index within its layer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PickHit {
    pub kind: CurveKind,
    pub layer: u32,
    pub index: u32,
    /// Distance from the cursor on screen.
    pub distance: f32,
    /// Clip-space w (view depth for a perspective camera) at the nearest point.
    pub depth: f32,
}

/// Work done by one pick (for benchmarks and tests).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PickStats {
    /// Segments measured exactly.
    pub segments: u64,
    /// Render-hair chunks evaluated.
    pub hair_chunks: u64,
    /// Curves within the radius before the occlusion test.
    pub candidates: u64,
    /// Occlusion rays cast.
    pub rays: u64,
    /// BVH nodes visited by the front-most search.
    pub nodes: u64,
    /// Nothing covered the cursor: the nearest-curve search over the radius ran.
    pub searched_radius: bool,
}

/// Guide curves of one layer (sim guides, or style guides) with their BVH.
#[derive(Clone, Debug, Default)]
struct Curves {
    offsets: Vec<u32>,
    points: Vec<Vec3>,
    /// (curve, first point) per chunk.
    chunks: Vec<(u32, u32)>,
    bvh: Bvh,
    dirty: bool,
}

fn to_vec3(xyz: &[f32]) -> Vec<Vec3> {
    xyz.chunks_exact(3)
        .map(|p| Vec3::new(p[0], p[1], p[2]))
        .collect()
}

impl Curves {
    fn new(offsets: Vec<u32>, points: Vec<Vec3>) -> Curves {
        let mut chunks = Vec::new();
        for c in 0..offsets.len().saturating_sub(1) {
            let (s, e) = (offsets[c], offsets[c + 1]);
            let mut f = s;
            while f + 1 < e {
                chunks.push((c as u32, f));
                f += SEGMENTS_PER_CHUNK as u32;
            }
        }
        let mut out = Curves {
            offsets,
            points,
            chunks,
            bvh: Bvh::default(),
            dirty: false,
        };
        let boxes: Vec<Aabb> = (0..out.chunks.len() as u32)
            .map(|i| out.chunk_box(i))
            .collect();
        out.bvh = Bvh::build(&boxes);
        out
    }

    fn curve_count(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// Points `first..=last` of a chunk.
    fn chunk_range(&self, i: u32) -> (usize, usize) {
        let (c, f) = self.chunks[i as usize];
        let end = self.offsets[c as usize + 1] as usize;
        (f as usize, (f as usize + SEGMENTS_PER_CHUNK).min(end - 1))
    }

    fn chunk_box(&self, i: u32) -> Aabb {
        let (a, b) = self.chunk_range(i);
        let mut bx = Aabb::EMPTY;
        for p in &self.points[a..=b] {
            bx.grow(*p);
        }
        bx
    }

    fn refit(&mut self) {
        if self.dirty {
            let mut bvh = std::mem::take(&mut self.bvh);
            bvh.refit(|i| self.chunk_box(i));
            self.bvh = bvh;
            self.dirty = false;
        }
    }

    fn set_points(&mut self, points: &[f32], what: &'static str) -> Result<(), GroomError> {
        let expected = 3 * self.points.len();
        if points.len() != expected {
            return Err(GroomError::LengthMismatch {
                what,
                expected,
                got: points.len(),
            });
        }
        check_finite(points, what)?;
        for (p, q) in self.points.iter_mut().zip(points.chunks_exact(3)) {
            *p = Vec3::new(q[0], q[1], q[2]);
        }
        self.dirty = true;
        Ok(())
    }
}

fn check_finite(v: &[f32], what: &'static str) -> Result<(), GroomError> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(GroomError::InvalidParameter {
            name: what,
            value: v[i] as f64,
            expected: "finite coordinates",
        }),
    }
}

/// Render hairs of one layer that share a root triangle.
#[derive(Clone, Copy, Debug)]
struct Cluster {
    /// Range of `Hairs::order`.
    start: u32,
    end: u32,
    triangle: u32,
    /// Range of `Hairs::cluster_guides`.
    guides_start: u32,
    guides_end: u32,
}

/// Render hairs of one layer, grouped for picking.
#[derive(Clone, Debug, Default)]
struct Hairs {
    triangle: Vec<u32>,
    uv: Vec<[u16; 2]>,
    guides: Vec<[u16; K]>,
    weights: Vec<[u16; K]>,
    /// The layer-local hair id at each position (the per-hair arrays are in
    /// cluster order: by triangle, then guides, then id).
    order: Vec<u32>,
    clusters: Vec<Cluster>,
    /// K guide slots per cluster (weight range [0, 0] where no hair uses the slot).
    cluster_guides: Vec<u16>,
    /// Per slot: the least and greatest weight among the cluster's hairs.
    cluster_weights: Vec<[f32; 2]>,
    /// Per entry of `cluster_guides`: the minimal rotation of the guide's
    /// root normal onto the triangle's middle normal, and a bound on how far
    /// any hair's own rotation (onto its normal) is from it, per unit length.
    cluster_rot: Vec<(Mat3, Mat3, f32)>,
    /// Per (guide, chunk): the box of `G(t) − G(0)` over the chunk's
    /// parameter range, and the largest `|G(t) − G(0)|` there.
    guide_chunks: Vec<(Aabb, f32)>,
    /// Prim `HAIR_CHUNKS · cluster + chunk`.
    bvh: Bvh,
    /// Points per hair the boxes were made for (0: not yet).
    bounds_points: u32,
    /// Every box is stale (points of the whole layer, the scalp or the
    /// level of detail changed).
    dirty: bool,
    /// Sim guides moved since the last refit (a brush step's rows): only
    /// the clusters bound to them are refitted.
    dirty_guides: Vec<u32>,
    /// The clusters bound to each sim guide (CSR: `guide_clusters_start[g]..[g + 1]`).
    guide_clusters_start: Vec<u32>,
    guide_clusters: Vec<u32>,
    /// The scalp or the root normals changed: `cluster_rot` is stale.
    normals_dirty: bool,
}

/// The parameter range a hair chunk's segments span with `points` points
/// per hair: the segments starting in `[c/C, (c+1)/C)`, to their ends.
fn chunk_segments(c: usize, points: u32) -> (u32, u32) {
    let n = (points - 1) as f32;
    let j0 = ((c as f32 / HAIR_CHUNKS as f32) * n).ceil() as u32;
    let j1 = if c + 1 == HAIR_CHUNKS {
        points - 1
    } else {
        (((c + 1) as f32 / HAIR_CHUNKS as f32) * n).ceil() as u32
    };
    // Segments j0..j1 (exclusive), points j0..=j1.
    (j0.min(points - 1), j1.min(points - 1))
}

/// The shader's minimal rotation taking unit `a` to unit `b`, applied to `x`
/// (`rotMinArc` in RenderHairMaterial.ts, including its cut-off).
#[inline]
fn rot_min_arc(a: Vec3, b: Vec3, x: Vec3) -> Vec3 {
    let v = a.cross(b);
    let c = a.dot(b);
    if c < -0.9999 {
        return x;
    }
    x * c + v.cross(x) + v * (v.dot(x) / (1.0 + c))
}

/// [`rot_min_arc`] as a matrix (its columns are the turned axes).
#[inline]
fn min_arc_matrix(a: Vec3, b: Vec3) -> Mat3 {
    Mat3::from_cols(
        rot_min_arc(a, b, Vec3::X),
        rot_min_arc(a, b, Vec3::Y),
        rot_min_arc(a, b, Vec3::Z),
    )
}

/// cos and sin of the most a hair turns a guide's shape
/// ([`crate::kernel_interpolation::MAX_TURN_DEG`]).
fn turn_cap() -> (f32, f32) {
    let c = crate::kernel_interpolation::MAX_TURN_DEG.to_radians();
    (c.cos() as f32, c.sin() as f32)
}

/// The shader's `rotCapped` as a matrix: the minimal rotation from `a`
/// towards `b`, by at most the cap.
#[inline]
fn capped_matrix(a: Vec3, b: Vec3) -> Mat3 {
    let (cc, cs) = turn_cap();
    let c = a.dot(b);
    if c >= cc {
        return min_arc_matrix(a, b);
    }
    let u = b - a * c;
    let l = u.length();
    let u = if l > 1e-6 {
        u / l
    } else {
        a.cross(if a.x.abs() > 0.9 { Vec3::Y } else { Vec3::X })
            .normalize()
    };
    min_arc_matrix(a, a * cc + u * cs)
}

/// The scalp as drawn, for occlusion.
#[derive(Clone, Debug, Default)]
struct Scalp {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    bvh: Bvh,
    dirty: bool,
}

impl Scalp {
    fn tri_box(&self, t: u32) -> Aabb {
        let [a, b, c] = self.triangles[t as usize];
        let mut bx = Aabb::point(self.positions[a as usize]);
        bx.grow(self.positions[b as usize]);
        bx.grow(self.positions[c as usize]);
        bx
    }
    fn refit(&mut self) {
        if self.dirty {
            let mut bvh = std::mem::take(&mut self.bvh);
            bvh.refit(|t| self.tri_box(t));
            self.bvh = bvh;
            self.dirty = false;
        }
    }
    /// Whether the open segment from `o` to just short of `p` crosses a triangle.
    fn hides(&self, o: Vec3, p: Vec3) -> bool {
        // The last 0.1 % of the way is left out: a root on the scalp, or a
        // curve lying on it, is not hidden by the triangle it touches.
        let q = o + (p - o) * 0.999;
        !self.bvh.query(
            |b| b.meets_segment(o, q),
            |t| {
                let [a, b, c] = self.triangles[t as usize];
                !segment_hits_triangle(
                    o,
                    q,
                    self.positions[a as usize],
                    self.positions[b as usize],
                    self.positions[c as usize],
                )
            },
        )
    }
}

/// Möller–Trumbore on the segment `o → q`, both sides of the triangle.
fn segment_hits_triangle(o: Vec3, q: Vec3, a: Vec3, b: Vec3, c: Vec3) -> bool {
    let d = q - o;
    let e1 = b - a;
    let e2 = c - a;
    let h = d.cross(e2);
    let det = e1.dot(h);
    if det.abs() < 1e-12 {
        return false;
    }
    let f = 1.0 / det;
    let s = o - a;
    let u = f * s.dot(h);
    if !(0.0..=1.0).contains(&u) {
        return false;
    }
    let qv = s.cross(e1);
    let v = f * d.dot(qv);
    if v < 0.0 || u + v > 1.0 {
        return false;
    }
    let t = f * e2.dot(qv);
    (0.0..=1.0).contains(&t)
}

#[derive(Clone, Debug, Default)]
struct PickLayer {
    sim: Curves,
    /// Root normal per sim guide (the render-hair shader's `n_k`).
    root_normals: Vec<Vec3>,
    /// Style guides: curves of a uniform point count, in list order.
    style: Curves,
    hairs: Hairs,
}

/// A curve within the radius: its nearest point to the cursor.
#[derive(Clone, Copy, Debug)]
struct Candidate {
    kind: CurveKind,
    layer: u32,
    index: u32,
    distance: f32,
    depth: f32,
    point: Vec3,
}

/// The projection of one pick: planes of the pick square, the cursor.
struct Probe {
    m: Mat4,
    inv: Mat4,
    planes: [Vec4; 5],
    cursor: Vec2,
    radius: f32,
    size: Vec2,
}

impl Probe {
    fn new(view: &PickView, x: f32, y: f32, r: f32) -> Probe {
        let m = view.view_proj;
        let (w, h) = (view.width, view.height);
        let (r0, r1, r3) = (m.row(0), m.row(1), m.row(3));
        let ndc_x = |sx: f32| 2.0 * sx / w - 1.0;
        let ndc_y = |sy: f32| 1.0 - 2.0 * sy / h;
        let (x0, x1) = (ndc_x(x - r), ndc_x(x + r));
        let (y0, y1) = (ndc_y(y + r), ndc_y(y - r));
        Probe {
            m,
            inv: m.inverse(),
            planes: [
                r0 - x0 * r3,
                x1 * r3 - r0,
                r1 - y0 * r3,
                y1 * r3 - r1,
                m.row(2) + r3,
            ],
            cursor: Vec2::new(x, y),
            radius: r,
            size: Vec2::new(w, h),
        }
    }

    fn screen(&self, c: Vec4) -> Vec2 {
        Vec2::new(
            (c.x / c.w + 1.0) * 0.5 * self.size.x,
            (1.0 - c.y / c.w) * 0.5 * self.size.y,
        )
    }

    /// The segment's nearest point to the cursor, if within the radius:
    /// (distance, depth, world point).
    #[inline]
    fn segment(&self, a: Vec3, b: Vec3) -> Option<(f32, f32, Vec3)> {
        self.segment_clip(a, b, self.clip(a), self.clip(b))
    }

    #[inline]
    fn clip(&self, p: Vec3) -> Vec4 {
        self.m * p.extend(1.0)
    }

    /// [`Probe::segment`] with the endpoints' clip coordinates already made
    /// (consecutive segments share them).
    #[inline]
    fn segment_clip(&self, a: Vec3, b: Vec3, ca: Vec4, cb: Vec4) -> Option<(f32, f32, Vec3)> {
        let (mut ca, mut cb) = (ca, cb);
        let (mut wa, mut wb) = (a, b);
        let da = ca.z + ca.w;
        let db = cb.z + cb.w;
        if da < 0.0 && db < 0.0 {
            return None;
        }
        if da < 0.0 {
            let s = da / (da - db);
            ca = ca.lerp(cb, s);
            wa = wa.lerp(wb, s);
        } else if db < 0.0 {
            let s = db / (db - da);
            cb = cb.lerp(ca, s);
            wb = wb.lerp(wa, s);
        }
        if ca.w <= 0.0 || cb.w <= 0.0 {
            return None;
        }
        let pa = self.screen(ca);
        let pb = self.screen(cb);
        let ab = pb - pa;
        let l2 = ab.length_squared();
        let t = if l2 > 0.0 {
            ((self.cursor - pa).dot(ab) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let d = self.cursor.distance(pa + ab * t);
        if d > self.radius {
            return None;
        }
        // 1/w is linear on screen: the depth and the world point there.
        let inv = (1.0 - t) / ca.w + t / cb.w;
        let s = (t / cb.w) / inv;
        Some((d, 1.0 / inv, wa.lerp(wb, s)))
    }

    /// The point on the near plane in front of `p` on screen.
    fn near_point(&self, p: Vec3) -> Vec3 {
        let c = self.m * p.extend(1.0);
        let n = self.inv * Vec4::new(c.x / c.w, c.y / c.w, -1.0, 1.0);
        n.truncate() / n.w
    }
}

/// What a pick reads: the groom as drawn now.
#[derive(Clone, Debug, Default)]
pub struct PickScene {
    scalp: Scalp,
    layers: Vec<PickLayer>,
}

impl PickScene {
    /// The groom at rest with its render hairs (as `render_hairs::build` made them).
    pub fn new(groom: &Groom, hairs: &RenderHairs) -> Result<PickScene, GroomError> {
        if hairs.layer_start.len() != groom.layers.len() + 1 {
            return Err(GroomError::LengthMismatch {
                what: "render-hair layer starts (one per layer, plus one)",
                expected: groom.layers.len() + 1,
                got: hairs.layer_start.len(),
            });
        }
        let mesh = &groom.scalp;
        let mut scalp = Scalp {
            positions: to_vec3(mesh.positions()),
            normals: to_vec3(&mesh.vertex_normals_f32()),
            triangles: mesh.triangles().to_vec(),
            ..Scalp::default()
        };
        let boxes: Vec<Aabb> = (0..scalp.triangles.len() as u32)
            .map(|t| scalp.tri_box(t))
            .collect();
        scalp.bvh = Bvh::build(&boxes);
        let mut layers = Vec::with_capacity(groom.layers.len());
        for (li, l) in groom.layers.iter().enumerate() {
            let sim = Curves::new(l.curves.offsets().to_vec(), to_vec3(l.curves.points()));
            let root_normals = to_vec3(&crate::render_hairs::root_normals_on(mesh, l));
            let (s, e) = (
                hairs.layer_start[li] as usize,
                hairs.layer_start[li + 1] as usize,
            );
            if s > e || e > hairs.len() {
                return Err(GroomError::LengthMismatch {
                    what: "render hairs named by the layer starts",
                    expected: e,
                    got: hairs.len(),
                });
            }
            let h = build_hairs(hairs, s, e, &scalp, sim.curve_count())?;
            layers.push(PickLayer {
                sim,
                root_normals,
                style: Curves::new(vec![0], Vec::new()),
                hairs: h,
            });
        }
        Ok(PickScene { scalp, layers })
    }

    pub fn layer_count(&self) -> usize {
        self.layers.len()
    }

    fn layer_mut(&mut self, layer: usize) -> Result<&mut PickLayer, GroomError> {
        let layers = self.layers.len();
        self.layers.get_mut(layer).ok_or(GroomError::NoSuchLayer {
            index: layer,
            layers,
        })
    }

    /// Every sim-guide point of a layer, as drawn.
    pub fn set_points(&mut self, layer: usize, points: &[f32]) -> Result<(), GroomError> {
        let l = self.layer_mut(layer)?;
        l.sim
            .set_points(points, "sim-guide points (xyz per point of the layer)")?;
        l.hairs.dirty = true;
        Ok(())
    }

    /// Some sim guides' points: `rows` in any order, their points concatenated.
    pub fn set_rows(
        &mut self,
        layer: usize,
        rows: &[u32],
        points: &[f32],
    ) -> Result<(), GroomError> {
        let l = self.layer_mut(layer)?;
        let n = l.sim.curve_count();
        let mut need = 0usize;
        for &r in rows {
            if r as usize >= n {
                return Err(GroomError::InvalidParameter {
                    name: "sim-guide row",
                    value: r as f64,
                    expected: "a sim guide of the layer",
                });
            }
            need += 3 * (l.sim.offsets[r as usize + 1] - l.sim.offsets[r as usize]) as usize;
        }
        if need != points.len() {
            return Err(GroomError::LengthMismatch {
                what: "points of the changed sim guides",
                expected: need,
                got: points.len(),
            });
        }
        check_finite(points, "sim-guide points")?;
        let mut src = points.chunks_exact(3);
        for &r in rows {
            let (a, b) = (l.sim.offsets[r as usize], l.sim.offsets[r as usize + 1]);
            for p in &mut l.sim.points[a as usize..b as usize] {
                let q = src.next().expect("counted above");
                *p = Vec3::new(q[0], q[1], q[2]);
            }
        }
        if !rows.is_empty() {
            l.sim.dirty = true;
            l.hairs.dirty_guides.extend_from_slice(rows);
        }
        Ok(())
    }

    /// The root normal of every sim guide of a layer (xyz each), as the
    /// render-hair shader reads them.
    pub fn set_root_normals(&mut self, layer: usize, normals: &[f32]) -> Result<(), GroomError> {
        let l = self.layer_mut(layer)?;
        if normals.len() != 3 * l.root_normals.len() {
            return Err(GroomError::LengthMismatch {
                what: "root normals (xyz per sim guide)",
                expected: 3 * l.root_normals.len(),
                got: normals.len(),
            });
        }
        check_finite(normals, "root normals")?;
        l.root_normals = to_vec3(normals);
        l.hairs.dirty = true;
        l.hairs.normals_dirty = true;
        Ok(())
    }

    /// A layer's style guides as drawn: `count` curves of equal point count,
    /// points concatenated in list order.
    pub fn set_style(
        &mut self,
        layer: usize,
        count: usize,
        points: &[f32],
    ) -> Result<(), GroomError> {
        let l = self.layer_mut(layer)?;
        if count == 0 {
            l.style = Curves::new(vec![0], Vec::new());
            return Ok(());
        }
        if points.len() % (3 * count) != 0 || points.len() < 6 * count {
            return Err(GroomError::LengthMismatch {
                what: "style-guide points (the same number, at least 2, per style guide)",
                expected: 3 * count * (points.len() / (3 * count)).max(2),
                got: points.len(),
            });
        }
        check_finite(points, "style-guide points")?;
        let per = (points.len() / (3 * count)) as u32;
        if l.style.curve_count() == count && l.style.points.len() == points.len() / 3 {
            return l.style.set_points(points, "style-guide points");
        }
        let offsets = (0..=count as u32).map(|i| i * per).collect();
        l.style = Curves::new(offsets, to_vec3(points));
        Ok(())
    }

    /// The scalp as drawn: positions and vertex normals, xyz per vertex.
    pub fn set_scalp(&mut self, positions: &[f32], normals: &[f32]) -> Result<(), GroomError> {
        let n = 3 * self.scalp.positions.len();
        for (v, what) in [
            (positions, "scalp positions (xyz per vertex)"),
            (normals, "scalp normals (xyz per vertex)"),
        ] {
            if v.len() != n {
                return Err(GroomError::LengthMismatch {
                    what,
                    expected: n,
                    got: v.len(),
                });
            }
            check_finite(v, what)?;
        }
        self.scalp.positions = to_vec3(positions);
        self.scalp.normals = to_vec3(normals);
        self.scalp.dirty = true;
        for l in &mut self.layers {
            l.hairs.dirty = true;
            l.hairs.normals_dirty = true;
        }
        Ok(())
    }

    fn check(&self, req: &PickRequest, view: &PickView) -> Result<(), GroomError> {
        let n = self.layers.len();
        for (what, got) in [
            ("pickable flags (one set per layer)", req.pickable.len()),
            (
                "drawn render-hair counts (one per layer)",
                req.hairs_drawn.len(),
            ),
        ] {
            if got != n {
                return Err(GroomError::LengthMismatch {
                    what,
                    expected: n,
                    got,
                });
            }
        }
        if !(2..=64).contains(&req.points_per_hair) {
            return Err(GroomError::InvalidParameter {
                name: "points per hair",
                value: req.points_per_hair as f64,
                expected: "2 to 64",
            });
        }
        for (name, v) in [
            ("cursor x", req.x),
            ("cursor y", req.y),
            ("pick radius", req.radius),
        ] {
            if !v.is_finite() {
                return Err(GroomError::InvalidParameter {
                    name,
                    value: v as f64,
                    expected: "a finite number",
                });
            }
        }
        if !(view.width > 0.0 && view.height > 0.0) {
            return Err(GroomError::InvalidParameter {
                name: "viewport size",
                value: view.width.min(view.height) as f64,
                expected: "a width and height above 0",
            });
        }
        if !view.view_proj.is_finite() || view.view_proj.determinant().abs() < 1e-30 {
            return Err(GroomError::InvalidParameter {
                name: "view-projection matrix",
                value: view.view_proj.determinant() as f64,
                expected: "a finite, invertible matrix",
            });
        }
        Ok(())
    }

    /// Brings every box up to date for picks of render hairs with
    /// `points_per_hair` points: what an idle worker does after an edit, so
    /// that the next pick pays no refit.
    pub fn prepare(&mut self, points_per_hair: u32) -> Result<(), GroomError> {
        if !(2..=64).contains(&points_per_hair) {
            return Err(GroomError::InvalidParameter {
                name: "points per hair",
                value: points_per_hair as f64,
                expected: "2 to 64",
            });
        }
        let n = self.layers.len();
        self.refit(&PickRequest {
            x: 0.0,
            y: 0.0,
            radius: 0.0,
            scalp_occludes: true,
            pickable: vec![[true; 3]; n],
            hairs_drawn: vec![u32::MAX; n],
            points_per_hair,
        });
        Ok(())
    }

    /// Brings every box the request can read up to date.
    fn refit(&mut self, req: &PickRequest) {
        self.scalp.refit();
        let scalp = &self.scalp;
        for (li, l) in self.layers.iter_mut().enumerate() {
            let [hair, sim, style] = req.pickable[li];
            if sim {
                l.sim.refit();
            }
            if style {
                l.style.refit();
            }
            if hair && req.hairs_drawn[li] > 0 {
                l.sim.refit();
                l.hairs
                    .refit(&l.sim, &l.root_normals, scalp, req.points_per_hair);
            }
        }
    }

    /// The pickable curve under the cursor, or None: the front-most curve
    /// passing within [`ON_CURSOR`] pixels of the cursor, else the curve
    /// nearest the cursor within the radius (among those within half a
    /// pixel of the nearest, the one in front). What the scalp hides (when it
    /// occludes) does not count. This is what the GPU id pass gave: the
    /// front-most curve at the nearest covered pixel.
    pub fn pick(
        &mut self,
        view: &PickView,
        req: &PickRequest,
    ) -> Result<(Option<PickHit>, PickStats), GroomError> {
        self.check(req, view)?;
        self.refit(req);
        let mut stats = PickStats::default();
        let core = Probe::new(view, req.x, req.y, ON_CURSOR.min(req.radius.max(0.0)));
        if let Some(hit) = self.front_most(&core, req, &mut stats) {
            return Ok((Some(hit), stats));
        }
        stats.searched_radius = true;
        let probe = Probe::new(view, req.x, req.y, req.radius.max(0.0));
        let mut cands = Vec::new();
        let mut slot = std::collections::HashMap::new();
        let mut pts = Vec::with_capacity(req.points_per_hair as usize);
        for tree in self.trees(req) {
            self.tree_bvh(tree).query(
                |b| b.meets_planes(&probe.planes),
                |prim| {
                    if tree.1 == CurveKind::RenderHair
                        && !self.layers[tree.0 as usize]
                            .hairs
                            .chunk_box(prim, &self.scalp)
                            .meets_planes(&probe.planes)
                    {
                        return true;
                    }
                    self.prim_segments(&probe, req, tree, prim, &mut pts, &mut stats, &mut |c| {
                        push_candidate(&mut cands, &mut slot, c)
                    });
                    true
                },
            );
        }
        Ok(self.choose(&probe, req, cands, stats))
    }

    /// The BVHs a request reads: (layer, kind).
    fn trees(&self, req: &PickRequest) -> Vec<(u32, CurveKind)> {
        let mut out = Vec::new();
        for (li, l) in self.layers.iter().enumerate() {
            for kind in CurveKind::ALL {
                let on = req.pickable[li][kind as usize]
                    && match kind {
                        CurveKind::RenderHair => {
                            req.hairs_drawn[li].min(l.hairs.triangle.len() as u32) > 0
                        }
                        CurveKind::SimGuide => !l.sim.chunks.is_empty(),
                        CurveKind::StyleGuide => !l.style.chunks.is_empty(),
                    };
                if on {
                    out.push((li as u32, kind));
                }
            }
        }
        out
    }

    fn tree_bvh(&self, (li, kind): (u32, CurveKind)) -> &Bvh {
        let l = &self.layers[li as usize];
        match kind {
            CurveKind::RenderHair => &l.hairs.bvh,
            CurveKind::SimGuide => &l.sim.bvh,
            CurveKind::StyleGuide => &l.style.bvh,
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn prim_segments(
        &self,
        probe: &Probe,
        req: &PickRequest,
        (li, kind): (u32, CurveKind),
        prim: u32,
        pts: &mut Vec<Vec3>,
        stats: &mut PickStats,
        f: &mut impl FnMut(Candidate),
    ) {
        let l = &self.layers[li as usize];
        match kind {
            CurveKind::SimGuide => l.sim.prim_segments(probe, prim, kind, li, stats, f),
            CurveKind::StyleGuide => l.style.prim_segments(probe, prim, kind, li, stats, f),
            CurveKind::RenderHair => {
                let drawn = req.hairs_drawn[li as usize].min(l.hairs.triangle.len() as u32);
                l.hairs.prim_segments(
                    probe,
                    prim,
                    l,
                    &self.scalp,
                    li,
                    drawn,
                    req.points_per_hair,
                    pts,
                    stats,
                    f,
                )
            }
        }
    }

    fn hidden(
        &self,
        probe: &Probe,
        req: &PickRequest,
        c: &Candidate,
        stats: &mut PickStats,
    ) -> bool {
        if !req.scalp_occludes || self.scalp.triangles.is_empty() {
            return false;
        }
        stats.rays += 1;
        self.scalp.hides(probe.near_point(c.point), c.point)
    }

    /// The front-most visible segment within the probe's radius: best-first
    /// over every BVH by the boxes' nearest depth, stopping at the first box
    /// behind the best so far.
    fn front_most(
        &self,
        probe: &Probe,
        req: &PickRequest,
        stats: &mut PickStats,
    ) -> Option<PickHit> {
        use std::cmp::Reverse;
        use std::collections::BinaryHeap;
        let w_row = probe.m.row(3);
        let trees = self.trees(req);
        let mut heap: BinaryHeap<Reverse<(OrdF32, u32, u32)>> = BinaryHeap::new();
        let push = |heap: &mut BinaryHeap<_>, t: u32, node: u32, b: &Aabb| {
            if b.meets_planes(&probe.planes) {
                heap.push(Reverse((OrdF32(b.min_linear(w_row)), t, node)));
            }
        };
        for (t, &tree) in trees.iter().enumerate() {
            let bvh = self.tree_bvh(tree);
            if !bvh.is_empty() {
                push(&mut heap, t as u32, 0, &bvh.bounds());
            }
        }
        let mut best: Option<Candidate> = None;
        let mut pts = Vec::with_capacity(req.points_per_hair as usize);
        let mut found: Vec<Candidate> = Vec::new();
        while let Some(Reverse((OrdF32(near), t, node))) = heap.pop() {
            if best.is_some_and(|b| near > b.depth) {
                break;
            }
            let tree = trees[t as usize];
            let bvh = self.tree_bvh(tree);
            stats.nodes += 1;
            match bvh.node(node).1 {
                bvh::NodeKind::Inner(a, b) => {
                    push(&mut heap, t, a, &bvh.node(a).0);
                    push(&mut heap, t, b, &bvh.node(b).0);
                }
                bvh::NodeKind::Leaf(prims) => {
                    for &prim in prims {
                        // A render-hair leaf's prims are tested one by one
                        // (their boxes are made here, not stored): most of a
                        // leaf is off the probe or behind the best.
                        if tree.1 == CurveKind::RenderHair {
                            let b = self.layers[tree.0 as usize]
                                .hairs
                                .chunk_box(prim, &self.scalp);
                            if !b.meets_planes(&probe.planes)
                                || best.is_some_and(|c| b.min_linear(w_row) > c.depth)
                            {
                                continue;
                            }
                        }
                        found.clear();
                        self.prim_segments(probe, req, tree, prim, &mut pts, stats, &mut |c| {
                            found.push(c)
                        });
                        for c in &found {
                            stats.candidates += 1;
                            if best.is_none_or(|b| in_front(c, &b))
                                && !self.hidden(probe, req, c, stats)
                            {
                                best = Some(*c);
                            }
                        }
                    }
                }
            }
        }
        best.map(hit)
    }

    /// The same pick by a linear scan of every drawn segment: the reference
    /// the BVH pick is tested against (and timed against in benchmarks).
    pub fn pick_scan(
        &mut self,
        view: &PickView,
        req: &PickRequest,
    ) -> Result<(Option<PickHit>, PickStats), GroomError> {
        self.check(req, view)?;
        self.scalp.refit();
        let mut stats = PickStats::default();
        let core = Probe::new(view, req.x, req.y, ON_CURSOR.min(req.radius.max(0.0)));
        let mut best: Option<Candidate> = None;
        let mut on_cursor = Vec::new();
        self.scan(&core, req, &mut stats, &mut |c| on_cursor.push(c));
        for c in &on_cursor {
            if best.is_none_or(|b| in_front(c, &b)) && !self.hidden(&core, req, c, &mut stats) {
                best = Some(*c);
            }
        }
        if let Some(b) = best {
            return Ok((Some(hit(b)), stats));
        }
        let probe = Probe::new(view, req.x, req.y, req.radius.max(0.0));
        let mut cands = Vec::new();
        let mut slot = std::collections::HashMap::new();
        self.scan(&probe, req, &mut stats, &mut |c| {
            push_candidate(&mut cands, &mut slot, c)
        });
        Ok(self.choose(&probe, req, cands, stats))
    }

    /// Every drawn segment within the probe's radius, by brute force.
    fn scan(
        &self,
        probe: &Probe,
        req: &PickRequest,
        stats: &mut PickStats,
        f: &mut impl FnMut(Candidate),
    ) {
        for (li, l) in self.layers.iter().enumerate() {
            let [hair, sim, style] = req.pickable[li];
            for (on, kind, c) in [
                (sim, CurveKind::SimGuide, &l.sim),
                (style, CurveKind::StyleGuide, &l.style),
            ] {
                if !on {
                    continue;
                }
                for i in 0..c.curve_count() {
                    let (a, b) = (c.offsets[i] as usize, c.offsets[i + 1] as usize);
                    for s in a..b.saturating_sub(1) {
                        stats.segments += 1;
                        if let Some((d, depth, point)) = probe.segment(c.points[s], c.points[s + 1])
                        {
                            f(Candidate {
                                kind,
                                layer: li as u32,
                                index: i as u32,
                                distance: d,
                                depth,
                                point,
                            });
                        }
                    }
                }
            }
            if hair {
                let drawn = req.hairs_drawn[li].min(l.hairs.triangle.len() as u32);
                let p = req.points_per_hair;
                let mut pts = Vec::with_capacity(p as usize);
                for (pos, &h) in l.hairs.order.iter().enumerate() {
                    if h >= drawn {
                        continue;
                    }
                    pts.clear();
                    l.hairs
                        .points(pos as u32, 0, p - 1, p, l, &self.scalp, &mut pts);
                    for s in 0..pts.len() - 1 {
                        stats.segments += 1;
                        if let Some((d, depth, point)) = probe.segment(pts[s], pts[s + 1]) {
                            f(Candidate {
                                kind: CurveKind::RenderHair,
                                layer: li as u32,
                                index: h,
                                distance: d,
                                depth,
                                point,
                            });
                        }
                    }
                }
            }
        }
    }

    /// The nearest-curve rule over the curves within the radius (each at its nearest point).
    fn choose(
        &self,
        probe: &Probe,
        req: &PickRequest,
        mut cands: Vec<Candidate>,
        mut stats: PickStats,
    ) -> (Option<PickHit>, PickStats) {
        stats.candidates += cands.len() as u64;
        // Nearest on screen first; ties in a fixed order so the result does
        // not depend on how the candidates were found.
        cands.sort_by(|a, b| {
            a.distance
                .total_cmp(&b.distance)
                .then_with(|| key(a).cmp(&key(b)))
        });
        let Some(first) = cands
            .iter()
            .position(|c| !self.hidden(probe, req, c, &mut stats))
        else {
            return (None, stats);
        };
        let near = cands[first].distance + 0.5;
        let end = cands.partition_point(|c| c.distance <= near);
        let mut close: Vec<Candidate> = cands[first..end].to_vec();
        close.sort_by(front_order);
        let best = close
            .iter()
            .find(|c| !self.hidden(probe, req, c, &mut stats))
            .copied();
        (best.map(hit), stats)
    }
}

/// Curves this close to the cursor (pixels) cover its pixel.
pub const ON_CURSOR: f32 = 0.5;

/// A totally ordered f32 (for the best-first heap).
#[derive(Clone, Copy, Debug, PartialEq)]
struct OrdF32(f32);
impl Eq for OrdF32 {}
impl PartialOrd for OrdF32 {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for OrdF32 {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0)
    }
}

fn key(c: &Candidate) -> (CurveKind, u32, u32) {
    (c.kind, c.layer, c.index)
}

/// In front first; at equal depth the kind the GPU drew last (style over
/// sim over render hairs) wins, as the id pass did; then a fixed order.
fn front_order(a: &Candidate, b: &Candidate) -> std::cmp::Ordering {
    a.depth
        .total_cmp(&b.depth)
        .then_with(|| b.kind.cmp(&a.kind))
        .then_with(|| key(a).cmp(&key(b)))
        .then_with(|| a.distance.total_cmp(&b.distance))
}

fn in_front(a: &Candidate, b: &Candidate) -> bool {
    front_order(a, b) == std::cmp::Ordering::Less
}

fn hit(c: Candidate) -> PickHit {
    PickHit {
        kind: c.kind,
        layer: c.layer,
        index: c.index,
        distance: c.distance,
        depth: c.depth,
    }
}

fn keep_nearer(best: &mut Option<Candidate>, c: Candidate) {
    match best {
        Some(b) if b.distance < c.distance || (b.distance == c.distance && b.depth <= c.depth) => {}
        _ => *best = Some(c),
    }
}

/// Keeps the nearest candidate per curve (curve → its slot in `cands`).
fn push_candidate(
    cands: &mut Vec<Candidate>,
    slot: &mut std::collections::HashMap<(CurveKind, u32, u32), usize>,
    c: Candidate,
) {
    match slot.get(&key(&c)) {
        Some(&i) => {
            let mut b = Some(cands[i]);
            keep_nearer(&mut b, c);
            cands[i] = b.unwrap();
        }
        None => {
            slot.insert(key(&c), cands.len());
            cands.push(c);
        }
    }
}

impl Curves {
    /// Every segment of chunk `i` within the probe's radius.
    fn prim_segments(
        &self,
        probe: &Probe,
        i: u32,
        kind: CurveKind,
        layer: u32,
        stats: &mut PickStats,
        f: &mut impl FnMut(Candidate),
    ) {
        let (a, b) = self.chunk_range(i);
        let curve = self.chunks[i as usize].0;
        let mut ca = probe.clip(self.points[a]);
        for s in a..b {
            stats.segments += 1;
            let cb = probe.clip(self.points[s + 1]);
            if let Some((d, depth, point)) =
                probe.segment_clip(self.points[s], self.points[s + 1], ca, cb)
            {
                f(Candidate {
                    kind,
                    layer,
                    index: curve,
                    distance: d,
                    depth,
                    point,
                });
            }
            ca = cb;
        }
    }
}

fn build_hairs(
    rh: &RenderHairs,
    s: usize,
    e: usize,
    scalp: &Scalp,
    guides: usize,
) -> Result<Hairs, GroomError> {
    let n = e - s;
    let tris = scalp.triangles.len();
    let mut h = Hairs {
        triangle: rh.triangle[s..e].to_vec(),
        uv: (s..e).map(|i| [rh.uv[2 * i], rh.uv[2 * i + 1]]).collect(),
        guides: (s..e)
            .map(|i| std::array::from_fn(|k| rh.guides[K * i + k]))
            .collect(),
        weights: (s..e)
            .map(|i| std::array::from_fn(|k| rh.weights[K * i + k]))
            .collect(),
        dirty: true,
        normals_dirty: true,
        ..Hairs::default()
    };
    if n == 0 {
        return Ok(h);
    }
    if let Some(&t) = h.triangle.iter().find(|&&t| t as usize >= tris) {
        return Err(GroomError::InvalidParameter {
            name: "render-hair triangle",
            value: t as f64,
            expected: "a triangle of the scalp",
        });
    }
    if let Some(g) = h.guides.iter().flatten().find(|&&g| g as usize >= guides) {
        return Err(GroomError::InvalidParameter {
            name: "render-hair guide",
            value: *g as f64,
            expected: "a sim guide of the hair's layer",
        });
    }
    // Counting sort by triangle (ids ascending within a triangle).
    let mut count = vec![0u32; tris + 1];
    for &t in &h.triangle {
        count[t as usize + 1] += 1;
    }
    for i in 1..=tris {
        count[i] += count[i - 1];
    }
    let mut next = count.clone();
    h.order = vec![0; n];
    for (i, &t) in h.triangle.iter().enumerate() {
        h.order[next[t as usize] as usize] = i as u32;
        next[t as usize] += 1;
    }
    // Within a triangle, hairs bound to the same guides (slot by slot) form
    // a cluster, ids ascending; its box uses each slot's weight range.
    let slots = |i: u32| -> [u16; K] {
        std::array::from_fn(|k| {
            if h.weights[i as usize][k] > 0 {
                h.guides[i as usize][k]
            } else {
                NO_GUIDE
            }
        })
    };
    for t in 0..tris {
        let (a, b) = (count[t] as usize, count[t + 1] as usize);
        if a == b {
            continue;
        }
        let mut run: Vec<u32> = h.order[a..b].to_vec();
        run.sort_unstable_by_key(|&i| (slots(i), i));
        h.order[a..b].copy_from_slice(&run);
        let mut i = a;
        while i < b {
            let key = slots(h.order[i]);
            let mut j = i;
            let mut w = [[f32::INFINITY, f32::NEG_INFINITY]; K];
            while j < b && slots(h.order[j]) == key {
                for (k, r) in w.iter_mut().enumerate() {
                    let x = h.weights[h.order[j] as usize][k] as f32 / 65535.0;
                    r[0] = r[0].min(x);
                    r[1] = r[1].max(x);
                }
                j += 1;
            }
            let gs = h.cluster_guides.len() as u32;
            h.cluster_guides
                .extend(key.map(|g| if g == NO_GUIDE { 0 } else { g }));
            h.cluster_weights.extend_from_slice(&w);
            h.clusters.push(Cluster {
                start: i as u32,
                end: j as u32,
                triangle: t as u32,
                guides_start: gs,
                guides_end: h.cluster_guides.len() as u32,
            });
            i = j;
        }
    }
    h.cluster_rot = vec![(Mat3::IDENTITY, Mat3::IDENTITY, 0.0); h.cluster_guides.len()];
    // Guide → clusters, for partial refits.
    let mut start = vec![0u32; guides + 1];
    let used = |e: usize| h.cluster_weights[e][1] > 0.0;
    for e in 0..h.cluster_guides.len() {
        if used(e) {
            start[h.cluster_guides[e] as usize + 1] += 1;
        }
    }
    for g in 0..guides {
        start[g + 1] += start[g];
    }
    let mut fill = start.clone();
    h.guide_clusters = vec![0; start[guides] as usize];
    for (ci, c) in h.clusters.iter().enumerate() {
        for e in c.guides_start as usize..c.guides_end as usize {
            if used(e) {
                let g = h.cluster_guides[e] as usize;
                h.guide_clusters[fill[g] as usize] = ci as u32;
                fill[g] += 1;
            }
        }
    }
    h.guide_clusters_start = start;
    // The per-hair arrays in cluster order: a cluster's hairs are adjacent
    // in memory (picks visit them together); `order` maps back to ids.
    h.triangle = h.order.iter().map(|&i| h.triangle[i as usize]).collect();
    h.uv = h.order.iter().map(|&i| h.uv[i as usize]).collect();
    h.guides = h.order.iter().map(|&i| h.guides[i as usize]).collect();
    h.weights = h.order.iter().map(|&i| h.weights[i as usize]).collect();
    // Topology only: the boxes are made at the first refit.
    let placeholder: Vec<Aabb> = h
        .clusters
        .iter()
        .flat_map(|c| std::iter::repeat_n(scalp.tri_box(c.triangle), HAIR_CHUNKS))
        .collect();
    h.bvh = Bvh::build(&placeholder);
    Ok(h)
}

impl Hairs {
    fn refit(&mut self, sim: &Curves, normals: &[Vec3], scalp: &Scalp, points: u32) {
        if self.clusters.is_empty() {
            return;
        }
        let full = self.dirty || self.normals_dirty || self.bounds_points != points;
        if !full {
            if self.dirty_guides.is_empty() {
                return;
            }
            // A few sim guides moved: their chunk boxes, then the leaves of
            // the clusters bound to them.
            let mut guides = std::mem::take(&mut self.dirty_guides);
            guides.sort_unstable();
            guides.dedup();
            let mut leaves = Vec::new();
            for &g in &guides {
                self.guide_chunk_boxes(sim, g as usize, points);
                let (a, b) = (
                    self.guide_clusters_start[g as usize],
                    self.guide_clusters_start[g as usize + 1],
                );
                for &ci in &self.guide_clusters[a as usize..b as usize] {
                    for c in 0..HAIR_CHUNKS {
                        leaves.push(self.bvh.leaf_of(ci * HAIR_CHUNKS as u32 + c as u32));
                    }
                }
            }
            leaves.sort_unstable();
            leaves.dedup();
            let mut bvh = std::mem::take(&mut self.bvh);
            let me = &*self;
            bvh.refit_leaves(&leaves, |p| me.chunk_box(p, scalp));
            self.bvh = bvh;
            return;
        }
        self.dirty_guides.clear();
        // Per guide and chunk: the box of G(t) − G(0) over the chunk's parameters.
        let n = sim.curve_count();
        self.guide_chunks
            .resize(n * HAIR_CHUNKS, (Aabb::EMPTY, 0.0));
        for g in 0..n {
            self.guide_chunk_boxes(sim, g, points);
        }
        for c in self.clusters.iter().filter(|_| self.normals_dirty) {
            let [va, vb, vc] = scalp.triangles[c.triangle as usize];
            let vn = [va, vb, vc].map(|v| scalp.normals[v as usize].normalize_or_zero());
            let mid = (vn[0] + vn[1] + vn[2]).normalize_or_zero();
            // Every hair normal of the triangle is in the spherical triangle
            // of its vertex normals: within δ of the middle one.
            let delta = vn.iter().map(|v| v.distance(mid)).fold(0.0f32, f32::max) + 1e-4;
            for e in c.guides_start as usize..c.guides_end as usize {
                if self.cluster_weights[e][1] <= 0.0 {
                    continue;
                }
                let ng = normals[self.cluster_guides[e] as usize];
                let cmin = vn
                    .iter()
                    .map(|v| ng.dot(*v))
                    .fold(1.0f32, f32::min)
                    .min(ng.dot(mid));
                // Within the cap for every hair normal of the triangle: the
                // plain minimal rotation, bounded as below.
                self.cluster_rot[e] = if cmin > turn_cap().0.max(0.05) && mid != Vec3::ZERO {
                    // Q(a→b) = I + [v]× + [v]×²/(1+c), v = a×b, c = a·b; over
                    // b with a·b ≥ cmin it moves by at most
                    // (1 + 2s/(1+cmin) + s²/(1+cmin)²)·|b − b'|, s = sin θmax.
                    let sn = (1.0 - cmin * cmin).max(0.0).sqrt();
                    let k = 1.0 + 2.0 * sn / (1.0 + cmin) + (sn / (1.0 + cmin)).powi(2);
                    let r = min_arc_matrix(ng, mid);
                    let abs = Mat3::from_cols(r.x_axis.abs(), r.y_axis.abs(), r.z_axis.abs());
                    (r, abs, k * delta * 1.01 + 1e-4)
                } else {
                    // Normals beyond the cap apart: no rotation in the box,
                    // and |Qd − d| ≤ 2 sin(cap / 2)|d| for the capped turn.
                    let half = (crate::kernel_interpolation::MAX_TURN_DEG / 2.0).to_radians();
                    (
                        Mat3::IDENTITY,
                        Mat3::IDENTITY,
                        2.0 * half.sin() as f32 * 1.01 + 1e-4,
                    )
                };
            }
        }
        let mut bvh = std::mem::take(&mut self.bvh);
        let me = &*self;
        bvh.refit(|p| me.chunk_box(p, scalp));
        self.bvh = bvh;
        self.bounds_points = points;
        self.dirty = false;
        self.normals_dirty = false;
    }

    /// Guide `g`'s chunk boxes (of `G(t) − G(0)`) for hairs of `points` points.
    fn guide_chunk_boxes(&mut self, sim: &Curves, g: usize, points: u32) {
        let pm1 = (points - 1) as f32;
        let (a, b) = (sim.offsets[g] as usize, sim.offsets[g + 1] as usize);
        let len = b - a;
        let root = sim.points[a];
        for c in 0..HAIR_CHUNKS {
            let (j0, j1) = chunk_segments(c, points);
            let f0 = (j0 as f32 / pm1) * (len - 1) as f32;
            let f1 = (j1 as f32 / pm1) * (len - 1) as f32;
            // One guide point of slack each way for f32 rounding.
            let i0 = (f0.floor() as usize).saturating_sub(1);
            let i1 = (f1.ceil() as usize + 1).min(len - 1);
            let mut bx = Aabb::EMPTY;
            let mut rho = 0.0f32;
            for p in &sim.points[a + i0..=a + i1] {
                let d = *p - root;
                bx.grow(d);
                rho = rho.max(d.length());
            }
            self.guide_chunks[g * HAIR_CHUNKS + c] = (bx, rho);
        }
    }

    /// The box of every hair of a cluster over one parameter chunk.
    fn chunk_box(&self, prim: u32, scalp: &Scalp) -> Aabb {
        let ci = prim as usize / HAIR_CHUNKS;
        let chunk = prim as usize % HAIR_CHUNKS;
        let c = &self.clusters[ci];
        // x + Σ w_k Q_k d_k with w_k ∈ [lo_k, hi_k]: each term is linear in
        // w_k, so it lies between its values at the two ends of the range.
        let mut off = Aabb {
            min: Vec3::ZERO,
            max: Vec3::ZERO,
        };
        for e in c.guides_start as usize..c.guides_end as usize {
            let g = self.cluster_guides[e];
            let [w0, w1] = self.cluster_weights[e];
            if w1 <= 0.0 {
                continue;
            }
            let (b, rho) = self.guide_chunks[g as usize * HAIR_CHUNKS + chunk];
            let (r, abs, eps) = &self.cluster_rot[e];
            let centre = *r * b.centre();
            let ext = *abs * (0.5 * (b.max - b.min)) + Vec3::splat(eps * rho);
            let (lo, hi) = (centre - ext, centre + ext);
            off.min += (lo * w0).min(lo * w1);
            off.max += (hi * w0).max(hi * w1);
        }
        let tri = scalp.tri_box(c.triangle);
        let bx = Aabb {
            min: tri.min + off.min,
            max: tri.max + off.max,
        };
        // Relative slack for f32 evaluation order (the shader's and ours).
        let scale = bx.min.abs().max(bx.max.abs()).max_element();
        bx.inflated(1e-5 * scale + 1e-7)
    }

    /// Points `j0..=j1` of the hair at position `h` (see `order`) with `p`
    /// points per hair, as the shader evaluates them.
    #[allow(clippy::too_many_arguments)]
    fn points(
        &self,
        h: u32,
        j0: u32,
        j1: u32,
        p: u32,
        layer: &PickLayer,
        scalp: &Scalp,
        out: &mut Vec<Vec3>,
    ) {
        let h = h as usize;
        let [va, vb, vc] = scalp.triangles[self.triangle[h] as usize];
        let u = self.uv[h][0] as f32 / 65535.0;
        let v = self.uv[h][1] as f32 / 65535.0;
        let w0 = 1.0 - u - v;
        let (pa, pb, pc) = (
            scalp.positions[va as usize],
            scalp.positions[vb as usize],
            scalp.positions[vc as usize],
        );
        let x = w0 * pa + u * pb + v * pc;
        let n = (w0 * scalp.normals[va as usize]
            + u * scalp.normals[vb as usize]
            + v * scalp.normals[vc as usize])
            .normalize();
        let sim = &layer.sim;
        // Per guide: weight, first point, point count, and the minimal
        // rotation of its root normal towards the hair's (the shader's
        // `rotCapped`, as a matrix), made once per hair.
        let mut gs: [(f32, usize, usize, Mat3); K] = [(0.0, 0, 0, Mat3::IDENTITY); K];
        let mut used = 0;
        for k in 0..K {
            let w = self.weights[h][k] as f32 / 65535.0;
            if w <= 0.0 {
                continue;
            }
            let g = self.guides[h][k] as usize;
            let a = sim.offsets[g] as usize;
            let len = sim.offsets[g + 1] as usize - a;
            gs[used] = (w, a, len, capped_matrix(layer.root_normals[g], n));
            used += 1;
        }
        for j in j0..=j1 {
            let t = j as f32 / (p - 1) as f32;
            let mut q = x;
            for &(w, a, len, r) in &gs[..used] {
                let f = t * (len - 1) as f32;
                // f ≥ 0: truncation is the shader's floor.
                let i0 = f as usize;
                let i1 = (i0 + 1).min(len - 1);
                let root = sim.points[a];
                let gp = sim.points[a + i0].lerp(sim.points[a + i1], f - i0 as f32);
                q += w * (r * (gp - root));
            }
            out.push(q);
        }
    }

    /// Every drawn hair segment of prim (cluster chunk) `prim` within the probe's radius.
    #[allow(clippy::too_many_arguments)]
    fn prim_segments(
        &self,
        probe: &Probe,
        prim: u32,
        layer: &PickLayer,
        scalp: &Scalp,
        li: u32,
        drawn: u32,
        p: u32,
        pts: &mut Vec<Vec3>,
        stats: &mut PickStats,
        f: &mut impl FnMut(Candidate),
    ) {
        let c = &self.clusters[prim as usize / HAIR_CHUNKS];
        let (j0, j1) = chunk_segments(prim as usize % HAIR_CHUNKS, p);
        if j0 >= j1 {
            return;
        }
        for pos in c.start..c.end {
            let h = self.order[pos as usize];
            // Ids ascend within a cluster: the rest are not drawn.
            if h >= drawn {
                break;
            }
            stats.hair_chunks += 1;
            pts.clear();
            self.points(pos, j0, j1, p, layer, scalp, pts);
            let mut ca = probe.clip(pts[0]);
            for s in 0..pts.len() - 1 {
                stats.segments += 1;
                let cb = probe.clip(pts[s + 1]);
                if let Some((d, depth, point)) = probe.segment_clip(pts[s], pts[s + 1], ca, cb) {
                    f(Candidate {
                        kind: CurveKind::RenderHair,
                        layer: li,
                        index: h,
                        distance: d,
                        depth,
                        point,
                    });
                }
                ca = cb;
            }
        }
    }
}

impl PickScene {
    /// (clusters, hairs, guide entries) over every layer: for benchmarks.
    pub fn cluster_stats(&self) -> (usize, usize, usize) {
        self.layers.iter().fold((0, 0, 0), |(a, b, c), l| {
            (
                a + l.hairs.clusters.len(),
                b + l.hairs.order.len(),
                c + l.hairs.cluster_guides.len(),
            )
        })
    }
}
