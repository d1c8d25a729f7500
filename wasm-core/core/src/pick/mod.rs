//! The curve under the cursor, found on the CPU: sim guides, style guides
//! and render hairs, as the viewport draws them.
//!
//! The viewport never keeps render hairs as points (the vertex shader
//! blends four sim guides per hair, see `render_hairs.rs`), so picking them
//! cannot scan a vertex buffer. Instead:
//!
//! * guides (sim and style) are cut into chunks of [`SEGMENTS_PER_CHUNK`]
//!   segments, one BVH per layer over the chunks' boxes (`guides`);
//! * render hairs are grouped by their root triangle (the hairs of a layer on
//!   one scalp triangle bound to the same guides form a *cluster*) and split
//!   along the curve parameter into [`HAIR_CHUNKS`] chunks (`hairs`). A
//!   hair is `x + Σ w_k Q_k d_k(t)` with `x` in the triangle, `w_k` within
//!   the cluster's range for slot `k`, and `Q_k` the guide's shape turned
//!   towards the hair's normal by at most [`crate::rotation::MAX_TURN_DEG`]
//!   (the shader's `rotCapped`). A chunk's box is the triangle's box plus,
//!   per slot, the guide chunk's box turned by the rotation onto the
//!   triangle's middle normal and grown by how far any hair's own rotation
//!   can be from that one (per unit length, times the chunk's reach): exact
//!   conservative without visiting the hairs, so a refit after an edit costs
//!   guides × chunks plus clusters × their few guides, not hairs;
//! * a query (`query`) is the pick square (the cursor ± radius, in pixels)
//!   as four planes in world space plus the near plane; the boxes that meet
//!   it lead to exact tests: a chunk's segments are projected and measured
//!   in pixels, render-hair points evaluated exactly as the shader does (f32).
//!
//! The rule follows the GPU id pass it replaced: the front-most curve passing
//! within [`ON_CURSOR`] pixels of the cursor (a best-first search by depth);
//! else, the curve nearest the cursor within the radius, and among those
//! within half a pixel of the nearest, the one in front. A point behind the
//! scalp (`occluder`, when the scalp is shown) does not count.
//! [`PickScene::pick_scan`] applies the same rule to a linear scan of every
//! segment: the tests' reference.
pub mod bvh;
#[cfg(test)]
mod tests;

mod guides;
mod hairs;
mod occluder;
mod query;

use crate::error::GroomError;
use crate::groom::Groom;
use crate::render_hairs::RenderHairs;
use bvh::{Aabb, Bvh};
use glam::{Mat4, Vec3, Vec4};
use guides::*;
use hairs::*;
use occluder::*;
pub use query::ON_CURSOR;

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

#[derive(Clone, Debug, Default)]
struct PickLayer {
    sim: Curves,
    /// Root normal per sim guide (the render-hair shader's `n_k`).
    root_normals: Vec<Vec3>,
    /// Style guides: curves of a uniform point count, in list order.
    style: Curves,
    hairs: Hairs,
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
        let moved_by = &mut l.hairs.moved_by;
        moved_by.resize(n, 0.0);
        for &r in rows {
            let (a, b) = (l.sim.offsets[r as usize], l.sim.offsets[r as usize + 1]);
            let guide = &mut l.sim.points[a as usize..b as usize];
            let new: Vec<Vec3> = guide
                .iter()
                .map(|_| {
                    let q = src.next().expect("counted above");
                    Vec3::new(q[0], q[1], q[2])
                })
                .collect();
            // How far the guide moved relative to its root (what the hairs' boxes must allow).
            if let (Some(&r0), Some(&r1)) = (guide.first(), new.first()) {
                let d = guide
                    .iter()
                    .zip(&new)
                    .map(|(p, q)| ((*q - r1) - (*p - r0)).length())
                    .fold(0.0f32, f32::max);
                moved_by[r as usize] += d;
            }
            guide.copy_from_slice(&new);
        }
        if !rows.is_empty() {
            l.sim.dirty_rows.extend_from_slice(rows);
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
        self.refit(
            &PickRequest {
                x: 0.0,
                y: 0.0,
                radius: 0.0,
                scalp_occludes: true,
                pickable: vec![[true; 3]; n],
                hairs_drawn: vec![u32::MAX; n],
                points_per_hair,
            },
            true,
        );
        Ok(())
    }

    /// Brings every box the request can read up to date: `exact`ly, or
    /// after a brush step only grown to hold what moved (see `Hairs::refit`).
    fn refit(&mut self, req: &PickRequest, exact: bool) {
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
                    .refit(&l.sim, &l.root_normals, scalp, req.points_per_hair, exact);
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
