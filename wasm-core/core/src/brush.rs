//! Screen-space sculpting brushes for style guides.
//!
//! A brush step acts on curves (world-space points, root first) seen through
//! a camera: each point's weight comes from its distance to the brush centre
//! in pixels, `strength · falloff(d / radius)`. The kinds:
//!
//! - **comb**: points follow the drag (the pixel delta turned into a world
//!   displacement at each point's depth), then segment lengths are restored
//!   from the root outwards (follow-the-leader), so combing never stretches;
//! - **grow** (strength > 0) / shrink (< 0): every segment scaled by
//!   `1 + strength · w`, directions kept;
//! - **puff**: segments turned towards the root normal (lift from the scalp);
//! - **smooth**: Laplacian smoothing of the points, lengths restored;
//! - **rotate**: rigid rotation about the root towards the drag; with `bend`
//!   = 1 the angle grows along the curve instead (a bend).
//!
//! Roots never move. With symmetry, the step is applied a second time to the
//! mirror image of every curve (mirror plane `x = 0`) and mirrored back, which
//! is exactly the mirrored stroke: `P · M` projects the mirror image of a
//! point where `P` projects the point.

use glam::{DMat3, DMat4, DVec2, DVec3, DVec4};

use crate::error::GroomError;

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
    if !(view.width > 0.0 && view.height > 0.0) || !view.view_proj.is_finite() {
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
        let before = buf.clone();
        match brush.kind {
            BrushKind::Comb => comb(&mut buf, &w, view, inverse, brush),
            BrushKind::Grow => {
                let wc = w.iter().cloned().fold(0.0, f64::max) * brush.strength;
                scale_segments(&mut buf, (1.0 + wc).max(0.05));
            }
            BrushKind::Puff => puff(&mut buf, &w, normal, brush.strength),
            BrushKind::Smooth => smooth(&mut buf, &w, brush.strength),
            BrushKind::Rotate => rotate(&mut buf, &w, view, inverse, brush),
        }
        if buf != before {
            *flag = true;
            for (p, b) in pts.iter_mut().zip(&buf) {
                *p = m(*b);
            }
        }
    }
}

fn lengths(p: &[DVec3]) -> Vec<f64> {
    p.windows(2).map(|s| s[1].distance(s[0])).collect()
}

/// Follow-the-leader: rebuilds points from the root with the given segment
/// lengths along the directions of the moved points.
fn restore_lengths(p: &mut [DVec3], len: &[f64], fallback: &[DVec3]) {
    for i in 1..p.len() {
        let d = p[i] - p[i - 1];
        let dir = d
            .try_normalize()
            .or_else(|| fallback[i - 1].try_normalize())
            .unwrap_or(DVec3::Y);
        p[i] = p[i - 1] + dir * len[i - 1];
    }
}

fn directions(p: &[DVec3]) -> Vec<DVec3> {
    p.windows(2).map(|s| s[1] - s[0]).collect()
}

fn comb(p: &mut [DVec3], w: &[f64], view: &ScreenView, inverse: &DMat4, brush: &Brush) {
    let len = lengths(p);
    let dirs = directions(p);
    for i in 1..p.len() {
        let s = w[i] * brush.strength;
        if s == 0.0 {
            continue;
        }
        let Some((px, depth)) = view.project(p[i]) else {
            continue;
        };
        let target = view.unproject(px + brush.delta, depth, inverse);
        p[i] += (target - p[i]) * s;
    }
    restore_lengths(p, &len, &dirs);
}

fn scale_segments(p: &mut [DVec3], k: f64) {
    let dirs = directions(p);
    for i in 1..p.len() {
        p[i] = p[i - 1] + dirs[i - 1] * k;
    }
}

fn puff(p: &mut [DVec3], w: &[f64], normal: DVec3, strength: f64) {
    if normal == DVec3::ZERO {
        return;
    }
    let dirs = directions(p);
    for i in 1..p.len() {
        let d = dirs[i - 1];
        let l = d.length();
        let s = (w[i] * strength).clamp(0.0, 1.0);
        let nd = match d.try_normalize() {
            Some(u) if s > 0.0 => slerp(u, normal, s) * l,
            _ => d,
        };
        p[i] = p[i - 1] + nd;
    }
}

/// Spherical interpolation between unit vectors.
fn slerp(a: DVec3, b: DVec3, t: f64) -> DVec3 {
    let c = a.dot(b).clamp(-1.0, 1.0);
    let theta = c.acos();
    if theta < 1e-9 {
        return a;
    }
    let axis = a
        .cross(b)
        .try_normalize()
        .unwrap_or_else(|| a.any_orthonormal_vector());
    DMat3::from_axis_angle(axis, theta * t) * a
}

fn smooth(p: &mut [DVec3], w: &[f64], strength: f64) {
    let len = lengths(p);
    let dirs = directions(p);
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
    restore_lengths(p, &len, &dirs);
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
mod tests;

/// What a brush step on a layer's style guides changed.
#[derive(Debug, Default, PartialEq)]
pub struct SculptStep {
    /// Style guides (indices into the layer's style-guide list) whose sculpt changed.
    pub style: Vec<u32>,
    /// Sim guides whose moved result must be refreshed.
    pub rows: Vec<u32>,
}

/// One brush step on style guides `guides` of a layer's mover: reads their
/// sculpts, applies the brush and stores the new sculpts (refreshing the
/// interpolation at the sim roots they influence). `groom` gives the scalp
/// normal at each brushed style guide's root (layer `layer_index`).
pub fn sculpt(
    groom: &crate::groom::Groom,
    layer_index: usize,
    layer: &mut crate::style_mover::LayerMover,
    guides: &[u32],
    view: &ScreenView,
    brush: &Brush,
) -> Result<SculptStep, GroomError> {
    let roots = &groom.layer(layer_index)?.roots;
    let per = layer.points_per_style_guide();
    let count = layer.style_count();
    let mut points = Vec::with_capacity(guides.len() * per);
    let mut normals = Vec::with_capacity(guides.len());
    for &g in guides {
        if g as usize >= count {
            return Err(GroomError::InvalidParameter {
                name: "style guide",
                value: g as f64,
                expected: "an index of the layer's style guides",
            });
        }
        points.extend_from_slice(layer.sculpt(g as usize));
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
    let rows = layer.set_sculpts(&style, &flat)?;
    Ok(SculptStep { style, rows })
}
