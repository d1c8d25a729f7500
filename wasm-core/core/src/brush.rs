//! Screen-space sculpting brushes for style guides.
//!
//! A brush step acts on curves (world-space points, root first) seen through
//! a camera: each point's weight comes from its distance to the brush centre
//! in pixels, `strength · falloff(d / radius)`. The kinds:
//!
//! - **comb**: the curve bends from its root towards the drag: each point
//!   follows the drag (the pixel delta turned into a world displacement at
//!   its depth) in proportion to its arc-length fraction and the curve's
//!   brush weight, then segment lengths are restored from the root outwards
//!   (follow-the-leader), so combing never stretches and never kinks a
//!   strand the brush only partly covers;
//! - **grow** (strength > 0) / shrink (< 0): every segment scaled by
//!   `1 + GROW_STEP · strength · w`, directions kept, so a step changes a
//!   length by at most [`GROW_STEP`] × |strength|; within a stroke a guide
//!   never grows past [`GROW_MAX`] × its length at the stroke's start, and
//!   never shrinks below [`SHRINK_MIN`] × its rest length;
//! - **puff**: the strand turns rigidly about its root so its root-to-tip
//!   chord rises towards the root normal (the hair stands up from the
//!   scalp), by [`PUFF_STEP`] × strength of the way a step: every point
//!   ahead of the root lifts and the strand keeps its shape, so no turning
//!   angle between consecutive segments grows (the floor may bend a strand
//!   that would swing into the scalp, by at most [`PUFF_MAX_KINK_DEG`] a
//!   stroke in the tests);
//! - **smooth**: Laplacian smoothing of the points, lengths restored;
//! - **rotate**: rigid rotation about the root towards the drag; with `bend`
//!   = 1 the angle grows along the curve instead (a bend).
//!
//! Brushes act on strands whose root faces the camera only (never through
//! the head), except on a selection (`ignore_radius`). Roots never move.
//! **The scalp is a floor** ([`Floor`]): after every step
//! each moved point lies at least [`FLOOR_CLEARANCE`] × its strand's length
//! above the surface (on it with `lie_flat`), found by a closest-point query
//! on the scalp (`crate::floor`: a grid near it, its R*-tree elsewhere) and
//! signed by the surface normal there; lengths
//! are kept while a point is pushed out (it turns about the previous point).
//! A point that was already below the surface (as imported) is never pushed
//! deeper. Depths within [`FLOOR_TOLERANCE`] × the scalp's size count as on
//! the surface. With symmetry, the step is applied a second time to the
//! mirror image of every curve (mirror plane `x = 0`) and mirrored back, which
//! is exactly the mirrored stroke: `P · M` projects the mirror image of a
//! point where `P` projects the point.

use glam::{DMat3, DMat4, DVec2, DVec3, DVec4};

use crate::error::GroomError;
use crate::floor::Depth;

/// Grow/shrink: the most a step changes a length, × |strength|.
pub const GROW_STEP: f64 = 0.04;
/// Grow: the most a stroke lengthens a guide, × its length at the stroke's start.
pub const GROW_MAX: f64 = 2.0;
/// Shrink: the shortest a guide gets, × its rest (unsculpted) length.
pub const SHRINK_MIN: f64 = 0.05;
/// Puff: the fraction of the way to the normal a step turns the strand's chord, × strength.
pub const PUFF_STEP: f64 = 0.25;
/// Puff: the most a stroke grows a turning angle between consecutive segments (tested).
pub const PUFF_MAX_KINK_DEG: f64 = 15.0;
pub use crate::floor::{Floor, FLOOR_CLEARANCE, FLOOR_TOLERANCE};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BrushKind {
    Comb,
    Grow,
    Puff,
    Smooth,
    Rotate,
}

impl BrushKind {
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "comb" => Self::Comb,
            "grow" => Self::Grow,
            "puff" => Self::Puff,
            "smooth" => Self::Smooth,
            "rotate" => Self::Rotate,
            _ => return None,
        })
    }
    pub fn name(self) -> &'static str {
        match self {
            Self::Comb => "comb",
            Self::Grow => "grow",
            Self::Puff => "puff",
            Self::Smooth => "smooth",
            Self::Rotate => "rotate",
        }
    }
}

/// The camera a stroke is drawn through.
#[derive(Clone, Copy, Debug)]
pub struct ScreenView {
    /// World → clip space.
    pub view_proj: DMat4,
    /// Viewport size in pixels (y down, origin top left).
    pub width: f64,
    pub height: f64,
}

impl ScreenView {
    /// A perspective camera at `eye` looking at `target` (y up; OpenGL's
    /// conventions, as three.js), vertical field of view `fov_deg`, a
    /// `width` × `height` viewport, clipping at `near` and `far`.
    pub fn look_at(
        eye: DVec3,
        target: DVec3,
        fov_deg: f64,
        (width, height): (f64, f64),
        (near, far): (f64, f64),
    ) -> Self {
        let f = 1.0 / (fov_deg.to_radians() / 2.0).tan();
        let proj = DMat4::from_cols(
            DVec4::new(f / (width / height), 0.0, 0.0, 0.0),
            DVec4::new(0.0, f, 0.0, 0.0),
            DVec4::new(0.0, 0.0, (far + near) / (near - far), -1.0),
            DVec4::new(0.0, 0.0, 2.0 * far * near / (near - far), 0.0),
        );
        let fw = (target - eye).normalize();
        let side = fw.cross(DVec3::Y).normalize_or(DVec3::X);
        let up = side.cross(fw);
        let look = DMat4::from_cols(
            DVec4::new(side.x, up.x, -fw.x, 0.0),
            DVec4::new(side.y, up.y, -fw.y, 0.0),
            DVec4::new(side.z, up.z, -fw.z, 0.0),
            DVec4::new(-side.dot(eye), -up.dot(eye), fw.dot(eye), 1.0),
        );
        Self {
            view_proj: proj * look,
            width,
            height,
        }
    }

    /// Pixel position and NDC depth of a world point; `None` behind the camera.
    pub fn project(&self, p: DVec3) -> Option<(DVec2, f64)> {
        let c = self.view_proj * p.extend(1.0);
        if c.w <= 1e-12 {
            return None;
        }
        let n = c.truncate() / c.w;
        Some((
            DVec2::new(
                (n.x + 1.0) * 0.5 * self.width,
                (1.0 - n.y) * 0.5 * self.height,
            ),
            n.z,
        ))
    }

    /// The world point at a pixel position and NDC depth.
    pub fn unproject(&self, px: DVec2, depth: f64, inverse: &DMat4) -> DVec3 {
        let n = DVec4::new(
            px.x / self.width * 2.0 - 1.0,
            1.0 - px.y / self.height * 2.0,
            depth,
            1.0,
        );
        let w = *inverse * n;
        w.truncate() / w.w
    }
}

/// One brush step.
#[derive(Clone, Copy, Debug)]
pub struct Brush {
    pub kind: BrushKind,
    /// Brush centre in pixels (the pointer at the start of the step).
    pub center: DVec2,
    /// Pointer movement of this step in pixels (comb and rotate).
    pub delta: DVec2,
    pub radius: f64,
    /// Signed for grow (negative shrinks); otherwise in [0, 1].
    pub strength: f64,
    /// 0: a hard edge (full weight inside the radius); 1: a smooth bell.
    pub falloff: f64,
    /// Rotate only: 0 rigid rotation, 1 a bend growing along the curve.
    pub bend: f64,
    /// Every curve gets the full strength (acting on a selection).
    pub ignore_radius: bool,
    pub symmetry: bool,
    /// Points stopped by the scalp lie on it instead of [`FLOOR_CLEARANCE`] above.
    pub lie_flat: bool,
    /// The stroke this step belongs to (grow's bounds are per stroke); 0: none.
    pub stroke: u64,
    /// A step of a stroke still being dragged: the sim roots get only the
    /// brushed style guides' change ([`crate::style_mover::LayerMover::drag_sculpts`]),
    /// exact once the stroke is settled ([`crate::style_mover::LayerMover::settle`]).
    pub drag: bool,
}

impl Brush {
    pub fn validate(&self) -> Result<(), GroomError> {
        let bad = |name: &'static str, value: f64, expected: &'static str| {
            Err(GroomError::InvalidParameter {
                name,
                value,
                expected,
            })
        };
        for (name, v) in [
            ("brush centre x", self.center.x),
            ("brush centre y", self.center.y),
            ("brush delta x", self.delta.x),
            ("brush delta y", self.delta.y),
        ] {
            if !v.is_finite() {
                return bad(name, v, "a finite number of pixels");
            }
        }
        if !(self.radius.is_finite() && self.radius > 0.0) {
            return bad("brush radius", self.radius, "a positive number of pixels");
        }
        if !(self.strength.is_finite() && self.strength.abs() <= 1.0) {
            return bad("brush strength", self.strength, "a number in [-1, 1]");
        }
        if !(0.0..=1.0).contains(&self.falloff) {
            return bad("brush falloff", self.falloff, "a number in [0, 1]");
        }
        if !(0.0..=1.0).contains(&self.bend) {
            return bad("brush bend", self.bend, "a number in [0, 1]");
        }
        Ok(())
    }

    /// Weight of a point `d` pixels from the centre (before strength).
    pub fn falloff_weight(&self, d: f64) -> f64 {
        if self.ignore_radius {
            return 1.0;
        }
        let x = d / self.radius;
        if x >= 1.0 {
            return 0.0;
        }
        let bell = (1.0 - x * x) * (1.0 - x * x);
        1.0 + (bell - 1.0) * self.falloff
    }
}

/// Curves a brush acts on: `n` curves of `points` points each (world xyz),
/// with one root normal per curve.
pub struct BrushCurves<'a> {
    pub points: &'a mut [DVec3],
    pub per_curve: usize,
    pub root_normals: &'a [DVec3],
    /// Per curve, grow's bounds: its length at the stroke's start and its
    /// rest length (empty: the current length for both).
    pub stroke_start: &'a [f64],
    pub rest_length: &'a [f64],
    pub floor: Option<&'a Floor>,
}

impl<'a> BrushCurves<'a> {
    /// Curves with no floor and grow bounded from their current lengths.
    pub fn new(points: &'a mut [DVec3], per_curve: usize, root_normals: &'a [DVec3]) -> Self {
        Self {
            points,
            per_curve,
            root_normals,
            stroke_start: &[],
            rest_length: &[],
            floor: None,
        }
    }
}

/// Applies one brush step; returns the indices of the curves that changed.
pub fn apply(
    curves: &mut BrushCurves,
    view: &ScreenView,
    brush: &Brush,
) -> Result<Vec<u32>, GroomError> {
    brush.validate()?;
    let n = curves.per_curve;
    if n < 2 || curves.points.len() % n != 0 || curves.points.len() / n != curves.root_normals.len()
    {
        return Err(GroomError::LengthMismatch {
            what: "brush curves (points per curve × curves, one root normal each)",
            expected: curves.root_normals.len() * n.max(2),
            got: curves.points.len(),
        });
    }
    if !(view.width > 0.0 && view.height > 0.0 && view.view_proj.is_finite()) {
        return Err(GroomError::InvalidParameter {
            name: "brush view",
            value: view.width.min(view.height),
            expected: "a finite camera matrix and a positive viewport size",
        });
    }
    if brush.strength == 0.0 {
        return Ok(Vec::new());
    }
    let inverse = view.view_proj.inverse();
    let mut changed = vec![false; curves.root_normals.len()];
    step(curves, view, &inverse, brush, &mut changed, false);
    if brush.symmetry {
        step(curves, view, &inverse, brush, &mut changed, true);
    }
    Ok((0..changed.len() as u32)
        .filter(|&i| changed[i as usize])
        .collect())
}

const MIRROR: DVec3 = DVec3::new(-1.0, 1.0, 1.0);

fn step(
    curves: &mut BrushCurves,
    view: &ScreenView,
    inverse: &DMat4,
    brush: &Brush,
    changed: &mut [bool],
    mirror: bool,
) {
    let n = curves.per_curve;
    let m = |p: DVec3| if mirror { p * MIRROR } else { p };
    let mut buf = vec![DVec3::ZERO; n];
    let mut w = vec![0.0; n];
    for (c, flag) in changed.iter_mut().enumerate() {
        let pts = &mut curves.points[c * n..(c + 1) * n];
        for (b, p) in buf.iter_mut().zip(pts.iter()) {
            *b = m(*p);
        }
        // Point weights from screen distance.
        let mut any = false;
        for (wi, p) in w.iter_mut().zip(&buf) {
            *wi = match view.project(*p) {
                Some((px, _)) => brush.falloff_weight(px.distance(brush.center)),
                None => 0.0,
            };
            any |= *wi > 0.0;
        }
        if !any {
            continue;
        }
        let normal = m(curves.root_normals[c]).normalize_or_zero();
        // Front-facing only: a strand whose root faces away from the camera
        // is on the far side of the head, and a brush never reaches through.
        if !brush.ignore_radius && !faces_camera(view, inverse, buf[0], normal) {
            continue;
        }
        let before = buf.clone();
        let len = lengths(&buf);
        let total: f64 = len.iter().sum();
        // The lengths the step keeps (grow: scaled within the stroke's bounds).
        let mut keep = len.clone();
        match brush.kind {
            BrushKind::Comb => comb(&mut buf, &w, view, inverse, brush),
            BrushKind::Grow => {
                let wc = w.iter().cloned().fold(0.0, f64::max) * brush.strength;
                let start = curves.stroke_start.get(c).copied().unwrap_or(total);
                let rest = curves.rest_length.get(c).copied().unwrap_or(total);
                let lo = SHRINK_MIN * rest;
                let hi = (GROW_MAX * start).max(lo);
                // Never past the bounds (a guide already past one is not moved further).
                let target = (total * (1.0 + GROW_STEP * wc))
                    .max(lo.min(total))
                    .min(hi.max(total));
                let k = if total > 0.0 { target / total } else { 1.0 };
                for l in &mut keep {
                    *l *= k;
                }
            }
            BrushKind::Puff => {
                // A rigid turn that would swing part of the strand into the
                // scalp is shortened (halved until clear) rather than bent.
                let floor = curves.floor.map(|f| FloorMirror { f, mirror });
                let clearance = if brush.lie_flat {
                    0.0
                } else {
                    FLOOR_CLEARANCE * total
                };
                let mut strength = brush.strength;
                for _ in 0..7 {
                    buf.copy_from_slice(&before);
                    puff(&mut buf, &w, normal, strength);
                    if floor.is_none_or(|f| !sinks(&buf, &before, f, clearance)) {
                        break;
                    }
                    strength *= 0.5;
                    if strength < brush.strength / 64.0 {
                        buf.copy_from_slice(&before);
                    }
                }
            }
            BrushKind::Smooth => smooth(&mut buf, &w, brush.strength),
            BrushKind::Rotate => rotate(&mut buf, &w, view, inverse, brush),
        }
        let floor = curves.floor.map(|f| FloorMirror { f, mirror });
        // Grow keeps each segment's direction; the others pull each point
        // towards where the brush put it (follow-the-leader).
        settle(
            &mut buf,
            &before,
            &keep,
            floor,
            brush,
            total,
            brush.kind != BrushKind::Grow,
        );
        if buf != before {
            *flag = true;
            for (p, b) in pts.iter_mut().zip(&buf) {
                *p = m(*b);
            }
        }
    }
}

/// The depth a point that was at `before` must keep, and the slack allowed
/// ([`Floor::keep`]).
fn floor_for(f: FloorMirror, before: DVec3, clearance: f64) -> Option<(f64, f64)> {
    let d0 = f.probe(before)?.depth;
    Some(f.f.keep(d0, clearance))
}

/// Whether any point of `p` (moved from `before`) ends below its floor.
fn sinks(p: &[DVec3], before: &[DVec3], f: FloorMirror, clearance: f64) -> bool {
    p.iter().zip(before).skip(1).any(|(q, b)| {
        q != b
            && !f.above(*q, clearance - f.f.tolerance)
            && f.probe(*q).is_some_and(|d| {
                floor_for(f, *b, clearance).is_some_and(|(want, slack)| d.depth < want - slack)
            })
    })
}

/// Whether a root with this normal faces the camera (the ray through its
/// pixel meets the surface from the front); a zero normal counts as facing.
fn faces_camera(view: &ScreenView, inverse: &DMat4, root: DVec3, normal: DVec3) -> bool {
    if normal == DVec3::ZERO {
        return true;
    }
    let Some((px, _)) = view.project(root) else {
        return false;
    };
    let near = view.unproject(px, -1.0, inverse);
    let far = view.unproject(px, 1.0, inverse);
    (far - near).dot(normal) < 0.0
}

/// The floor seen from a (possibly mirrored) copy of the curves.
#[derive(Clone, Copy)]
struct FloorMirror<'a> {
    f: &'a Floor,
    mirror: bool,
}

impl FloorMirror<'_> {
    fn at(&self, p: DVec3) -> DVec3 {
        if self.mirror {
            p * MIRROR
        } else {
            p
        }
    }
    fn probe(&self, p: DVec3) -> Option<Depth> {
        let d = self.f.probe(self.at(p))?;
        Some(Depth {
            depth: d.depth,
            normal: self.at(d.normal),
        })
    }
    fn above(&self, p: DVec3, height: f64) -> bool {
        self.f.above(self.at(p), height)
    }
}

/// Follow-the-leader from the root with segment lengths `len` along the
/// directions the brush gave the points, keeping every point above the
/// floor: a point that would end below is pushed out along the surface
/// normal and turned about the previous point back to its length. Points
/// the step did not move and that did not move downstream stay exactly.
fn settle(
    p: &mut [DVec3],
    before: &[DVec3],
    len: &[f64],
    floor: Option<FloorMirror>,
    brush: &Brush,
    strand: f64,
    follow: bool,
) {
    let fallback = directions(before);
    let segments = directions(p);
    let clearance = if brush.lie_flat {
        0.0
    } else {
        FLOOR_CLEARANCE * strand
    };
    for i in 1..p.len() {
        let d = if follow {
            p[i] - p[i - 1]
        } else {
            segments[i - 1]
        };
        let dir = d
            .try_normalize()
            .or_else(|| fallback[i - 1].try_normalize())
            .unwrap_or(DVec3::Y);
        p[i] = p[i - 1] + dir * len[i - 1];
        let Some(f) = floor else { continue };
        let moved = p[i].distance(before[i]);
        if moved == 0.0 {
            continue;
        }
        // Clear of the floor where it is now (the grid answers most points)?
        if f.above(p[i], clearance - f.f.tolerance) {
            continue;
        }
        let Some((want, slack)) = floor_for(f, before[i], clearance) else {
            continue;
        };
        // Turn the segment about the previous point, as little as needed.
        // Where no turn clears it (a crease between shells, a surface curving
        // up faster than the segment can reach), the strand keeps its place
        // this step: neither the floor nor a length gives way.
        let prev = p[i - 1];
        if !Floor::lift(|q| f.probe(q), prev, &mut p[i], len[i - 1], want, slack) {
            p.copy_from_slice(before);
            return;
        }
    }
}

fn lengths(p: &[DVec3]) -> Vec<f64> {
    p.windows(2).map(|s| s[1].distance(s[0])).collect()
}

fn directions(p: &[DVec3]) -> Vec<DVec3> {
    p.windows(2).map(|s| s[1] - s[0]).collect()
}

fn comb(p: &mut [DVec3], w: &[f64], view: &ScreenView, inverse: &DMat4, brush: &Brush) {
    // The curve's weight (the most any point has) and each point's share by
    // arc length: the strand bends smoothly from the root, the tip the most.
    let wc = w.iter().cloned().fold(0.0, f64::max) * brush.strength;
    let len = lengths(p);
    let total: f64 = len.iter().sum();
    if wc == 0.0 || total <= 0.0 {
        return;
    }
    let mut arc = 0.0;
    let orig = p.to_vec();
    for i in 1..p.len() {
        arc += len[i - 1];
        let s = wc * arc / total;
        let Some((px, depth)) = view.project(orig[i]) else {
            continue;
        };
        let target = view.unproject(px + brush.delta, depth, inverse);
        p[i] = orig[i] + (target - orig[i]) * s;
    }
}

fn puff(p: &mut [DVec3], w: &[f64], normal: DVec3, strength: f64) {
    if normal == DVec3::ZERO || p.len() < 2 {
        return;
    }
    let wc = (w.iter().cloned().fold(0.0, f64::max) * strength).clamp(0.0, 1.0);
    let root = p[0];
    let Some(chord) = (p[p.len() - 1] - root).try_normalize() else {
        return;
    };
    let to_normal = chord.dot(normal).clamp(-1.0, 1.0).acos();
    let theta = PUFF_STEP * wc * to_normal;
    if theta < 1e-12 {
        return;
    }
    // The whole strand turns about its root so its root-to-tip chord rises
    // towards the normal: every point ahead of the root along the chord
    // lifts, and the strand's shape (every turning angle) is kept exactly.
    let axis = chord
        .cross(normal)
        .try_normalize()
        .unwrap_or_else(|| chord.any_orthonormal_vector());
    let r = DMat3::from_axis_angle(axis, theta);
    for q in p.iter_mut().skip(1) {
        *q = root + r * (*q - root);
    }
}

fn smooth(p: &mut [DVec3], w: &[f64], strength: f64) {
    let orig = p.to_vec();
    let last = p.len() - 1;
    for i in 1..p.len() {
        let s = (w[i] * strength).clamp(0.0, 1.0) * 0.5;
        // The tip is pulled towards the continuation of the previous segment.
        let target = if i < last {
            (orig[i - 1] + orig[i + 1]) * 0.5
        } else {
            orig[i - 1] + (orig[i - 1] - orig[i - 2.min(i)])
        };
        p[i] = orig[i] + (target - orig[i]) * s;
    }
}

fn rotate(p: &mut [DVec3], w: &[f64], view: &ScreenView, inverse: &DMat4, brush: &Brush) {
    let root = p[0];
    let tip_dir = (p[p.len() - 1] - root).normalize_or_zero();
    let Some((px, depth)) = view.project(root) else {
        return;
    };
    let drag = view.unproject(px + brush.delta, depth, inverse) - root;
    let axis = tip_dir.cross(drag);
    let Some(axis) = axis.try_normalize() else {
        return;
    };
    let wc = w.iter().cloned().fold(0.0, f64::max);
    // A drag of one brush radius turns the curve by strength × 90°.
    let angle = wc
        * brush.strength
        * (brush.delta.length() / brush.radius.max(1.0))
        * std::f64::consts::FRAC_PI_2;
    if angle == 0.0 {
        return;
    }
    let dirs = directions(p);
    let segs = dirs.len() as f64;
    for i in 1..p.len() {
        // Rigid: every segment turns by the full angle; bend: the turn grows along the curve.
        let t = (1.0 - brush.bend) + brush.bend * (i as f64 / segs);
        p[i] = p[i - 1] + DMat3::from_axis_angle(axis, angle * t) * dirs[i - 1];
    }
}

#[cfg(test)]
pub(crate) mod tests;

/// What a brush step on a layer's style guides changed.
#[derive(Debug, Default, PartialEq)]
pub struct SculptStep {
    /// Style guides (indices into the layer's style-guide list) whose sculpt changed.
    pub style: Vec<u32>,
    /// Sim guides whose moved result must be refreshed.
    pub rows: Vec<u32>,
}

/// Per style guide, its length when the current stroke first touched it
/// (grow's per-stroke bound).
#[derive(Clone, Debug, Default)]
pub struct StrokeMemory {
    stroke: u64,
    start: std::collections::HashMap<u32, f64>,
}

impl StrokeMemory {
    /// The stroke-start length of style guide `g` (now `current`), remembered
    /// from its first touch in `stroke`; a step outside a stroke (0) starts fresh.
    fn start(&mut self, stroke: u64, g: u32, current: f64) -> f64 {
        if stroke == 0 {
            return current;
        }
        if stroke != self.stroke {
            self.stroke = stroke;
            self.start.clear();
        }
        *self.start.entry(g).or_insert(current)
    }
}

fn polyline_length(p: &[DVec3]) -> f64 {
    p.windows(2).map(|s| s[1].distance(s[0])).sum()
}

/// One brush step on style guides `guides` of a layer's mover: reads their
/// sculpts, applies the brush and stores the new sculpts (refreshing the
/// interpolation at the sim roots they influence). `groom` gives the scalp
/// normal at each brushed style guide's root (layer `layer_index`); `floor`
/// (the groom's scalp) keeps the sculpts above it.
pub fn sculpt(
    groom: &crate::groom::Groom,
    layer_index: usize,
    layer: &mut crate::style_mover::LayerMover,
    guides: &[u32],
    view: &ScreenView,
    brush: &Brush,
    floor: Option<&Floor>,
) -> Result<SculptStep, GroomError> {
    let roots = &groom.layer(layer_index)?.roots;
    let per = layer.points_per_style_guide();
    let count = layer.style_count();
    let mut points = Vec::with_capacity(guides.len() * per);
    let mut normals = Vec::with_capacity(guides.len());
    let mut start = Vec::with_capacity(guides.len());
    let mut rest = Vec::with_capacity(guides.len());
    for &g in guides {
        if g as usize >= count {
            return Err(GroomError::InvalidParameter {
                name: "style guide",
                value: g as f64,
                expected: "an index of the layer's style guides",
            });
        }
        let sculpt = layer.sculpt(g as usize);
        points.extend_from_slice(sculpt);
        let now = polyline_length(sculpt);
        rest.push(polyline_length(layer.rest(g as usize)));
        start.push(layer.stroke.start(brush.stroke, g, now));
        // Only the brushed guides' root normals, not the whole layer's.
        let s = layer.style[g as usize] as usize;
        normals.push(groom.scalp.triangle_normal(
            roots.triangle[s] as usize,
            roots.uv[2 * s] as f64,
            roots.uv[2 * s + 1] as f64,
        ));
    }
    let changed = apply(
        &mut BrushCurves {
            points: &mut points,
            per_curve: per,
            root_normals: &normals,
            stroke_start: &start,
            rest_length: &rest,
            floor,
        },
        view,
        brush,
    )?;
    if changed.is_empty() {
        return Ok(SculptStep::default());
    }
    let style: Vec<u32> = changed.iter().map(|&k| guides[k as usize]).collect();
    let flat: Vec<f32> = changed
        .iter()
        .flat_map(|&k| &points[k as usize * per..(k as usize + 1) * per])
        .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32])
        .collect();
    let rows = if brush.drag {
        layer.drag_sculpts(&style, &flat)?
    } else {
        layer.set_sculpts(&style, &flat)?
    };
    Ok(SculptStep { style, rows })
}

#[cfg(test)]
pub(crate) mod bounds_tests;
