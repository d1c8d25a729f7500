//! The hair style mover (talk §3; algorithms.md §5): carries sculpts of style
//! guides back to the sim guides.
//!
//! Rest and sculpted style guides are encoded per segment in their root
//! frames (`ζ = t1·e + i t2·e`, `η = n·e`, `ℓ = |e|`), interpolated to every
//! sim root with the surface weights (`ζ_r = Σ Ω_rg ζ_g`, `η_r = Σ W_rg η_g`,
//! `ℓ_r = Σ W_rg ℓ_g`), and for each segment the rotation (minimal arc plus
//! the scalp-up twist, "UpRef") and scale `s = |b|/|a|` between the two
//! interpolated curves are applied to the current sim guide in its root
//! frame. Points are rebuilt by accumulating displacements, so an unchanged
//! sculpt leaves the sim guides bitwise unchanged.
//!
//! [`StyleMover::new`] prefactors once per style set; [`StyleMover::set_sculpt`]
//! updates only the sim roots a style guide influences; [`StyleMover::apply`]
//! writes into caller buffers. The kernel baselines (KB1–KB3) sit behind the
//! same interface ([`Method::Kernel`]).

use crate::error::GroomError;
use crate::groom::{Groom, Role};
use crate::interpolation::kernel::{KernelVariant, KernelWeights};
use crate::interpolation::{DomainReport, Frame, SurfaceInterpolation, DEFAULT_INFLUENCES};
use crate::kernel_interpolation::rotate_min_arc;
use crate::operators::Frames;
use crate::progress::Progress;
use faer::c64;
use glam::{DMat3, DVec3};

/// How sculpts travel from style guides to sim guides.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The surface-aware hair style mover.
    Mover,
    /// A kernel-interpolation baseline.
    Kernel(KernelVariant),
}

/// Pre-simulation (sculpts set the rest/target state) or post-simulation
/// (sculpts ride on the simulated sim guides).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Pre,
    Post,
}

/// Options of [`StyleMover::new`].
#[derive(Clone, Debug)]
pub struct MoverOptions {
    pub method: Method,
    pub mode: Mode,
    /// Influences kept per sim root (`usize::MAX`: all).
    pub max_influences: usize,
    /// The length channel (§4.2 channel 3).
    pub length_channel: bool,
}

impl Default for MoverOptions {
    fn default() -> Self {
        Self {
            method: Method::Mover,
            mode: Mode::Pre,
            max_influences: DEFAULT_INFLUENCES,
            length_channel: true,
        }
    }
}

/// One encoded segment: `(Re ζ, Im ζ, η, ℓ)`.
type Enc = [f64; 4];

/// Per-segment sculpt transform (post-simulation mode): rotation and scale in
/// the root frame.
#[derive(Clone, Copy, Debug, PartialEq)]
struct SegTransform {
    r: DMat3,
    s: f64,
}

enum Weights {
    Surface(SurfaceInterpolation),
    Kernel {
        variant: KernelVariant,
        weights: KernelWeights,
        sim_frames: Vec<Frame>,
        style_frames: Vec<Frame>,
    },
}

/// The mover of one layer.
pub struct LayerMover {
    weights: Weights,
    /// Sim-guide index of each style guide.
    pub style: Vec<u32>,
    points: usize,
    segs: usize,
    /// Mean segment length of the layer's sim guides (relative thresholds).
    mean_seg: f64,
    length_channel: bool,
    mode: Mode,
    /// Style guides in world space: rest and sculpt, `points` each.
    rest_pts: Vec<DVec3>,
    sculpt_pts: Vec<DVec3>,
    rest_enc: Vec<Enc>,
    sculpt_enc: Vec<Enc>,
    /// Interpolated encodings at each sim root (`segs` each).
    rest_at_sim: Vec<Enc>,
    sculpt_at_sim: Vec<Enc>,
    /// Style guide → sim roots it influences.
    inverse: Vec<Vec<u32>>,
    /// Post-simulation sculpt transforms per style guide and segment.
    transforms: Vec<SegTransform>,
    /// Degenerate segments met by the last `apply`.
    pub degenerate_segments: std::cell::Cell<usize>,
    /// Post-simulation: the sim roots' frames on the posed scalp of the last
    /// tracked frame (`None`: the rest scalp).
    pose: Option<Vec<Frame>>,
    /// Post-simulation: sim roots whose interpolated rest and sculpt were not
    /// refreshed by the last tracked frame because no sculpted style guide
    /// influences them (so they are the identity); refreshed on demand.
    stale: Vec<bool>,
    /// Brushing: each style guide's length when the current stroke first touched it.
    pub stroke: crate::brush::StrokeMemory,
}

/// The mover for every layer of a groom.
pub struct StyleMover {
    pub layers: Vec<Option<LayerMover>>,
    pub options: MoverOptions,
    /// The scalp as the floor of the brushes and of the mover's output.
    floor: crate::floor::Floor,
}

impl StyleMover {
    /// Prefactors the mover for `style_sets` (per layer, sim-guide indices),
    /// with the layers' current sim guides as the rest shape of the style guides.
    pub fn new(
        groom: &Groom,
        style_sets: &[Vec<u32>],
        options: MoverOptions,
        progress: &mut dyn Progress,
    ) -> Result<Self, GroomError> {
        if style_sets.len() != groom.layers.len() {
            return Err(GroomError::LengthMismatch {
                what: "style-guide sets (one per layer)",
                expected: groom.layers.len(),
                got: style_sets.len(),
            });
        }
        let frames = Frames::of_polymesh(&groom.scalp);
        let mut layers = Vec::with_capacity(groom.layers.len());
        for li in 0..groom.layers.len() {
            progress.report(
                "setting up the style mover",
                li as f32 / groom.layers.len() as f32,
            );
            layers.push(LayerMover::build(
                groom,
                li,
                &style_sets[li],
                &options,
                &frames,
            )?);
        }
        progress.report("setting up the style mover", 1.0);
        Ok(Self {
            layers,
            options,
            floor: crate::floor::Floor::for_groom(groom),
        })
    }

    /// Replaces the style guides of one layer (manual add and remove): only
    /// that layer is refactored; style guides kept from the old set keep
    /// their sculpts. Returns the layer's new style-guide list.
    pub fn set_style_guides(
        &mut self,
        groom: &Groom,
        layer: usize,
        mut style: Vec<u32>,
    ) -> Result<Vec<u32>, GroomError> {
        let l = groom.layer(layer)?;
        if let Some(&s) = style.iter().find(|&&s| s as usize >= l.curves.len()) {
            return Err(GroomError::InvalidParameter {
                name: "style guide source",
                value: s as f64,
                expected: "an index of a sim guide of the layer",
            });
        }
        style.sort_unstable();
        style.dedup();
        let frames = Frames::of_polymesh(&groom.scalp);
        let mut fresh = LayerMover::build(groom, layer, &style, &self.options, &frames)?;
        if let (Some(new), Some(old)) = (fresh.as_mut(), self.layers[layer].as_ref()) {
            let mut keep = Vec::new();
            let mut pts = Vec::new();
            for (g, s) in new.style.iter().enumerate() {
                if let Ok(k) = old.style.binary_search(s) {
                    if old.sculpt(k) != old.rest(k) {
                        keep.push(g as u32);
                        pts.extend(
                            old.sculpt(k)
                                .iter()
                                .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32]),
                        );
                    }
                }
            }
            if !keep.is_empty() {
                new.set_sculpts(&keep, &pts)?;
            }
        }
        self.layers[layer] = fresh;
        Ok(style)
    }

    /// The style guides (source sim guides) of `layer`; empty without any.
    pub fn style_set(&self, layer: usize) -> Vec<u32> {
        self.layers
            .get(layer)
            .and_then(|l| l.as_ref())
            .map(|l| l.style.clone())
            .unwrap_or_default()
    }

    /// Adds sim guide `sim` of `layer` as a style guide.
    pub fn add_style_guide(
        &mut self,
        groom: &Groom,
        layer: usize,
        sim: u32,
    ) -> Result<Vec<u32>, GroomError> {
        let mut s = self.style_set(layer);
        s.push(sim);
        self.set_style_guides(groom, layer, s)
    }

    /// Removes the style guide made from sim guide `sim` of `layer`.
    pub fn remove_style_guide(
        &mut self,
        groom: &Groom,
        layer: usize,
        sim: u32,
    ) -> Result<Vec<u32>, GroomError> {
        let mut s = self.style_set(layer);
        s.retain(|&x| x != sim);
        self.set_style_guides(groom, layer, s)
    }

    pub fn layer(&self, l: usize) -> Result<&LayerMover, GroomError> {
        self.layers
            .get(l)
            .and_then(|x| x.as_ref())
            .ok_or(GroomError::NoSuchLayer {
                index: l,
                layers: self.layers.len(),
            })
    }

    /// One brush step on layer `l`'s style guides `guides` ([`crate::brush::sculpt`]),
    /// with `groom`'s scalp as the floor.
    pub fn brush_step(
        &mut self,
        groom: &Groom,
        l: usize,
        guides: &[u32],
        view: &crate::brush::ScreenView,
        brush: &crate::brush::Brush,
    ) -> Result<crate::brush::SculptStep, GroomError> {
        let layer = slot(&mut self.layers, l)?;
        crate::brush::sculpt(groom, l, layer, guides, view, brush, Some(&self.floor))
    }

    /// The scalp as a floor (brushes and the mover's output).
    pub fn floor(&self) -> &crate::floor::Floor {
        &self.floor
    }

    /// Moves every sim guide of layer `l` ([`LayerMover::apply`]) and keeps
    /// the moved points above the scalp ([`crate::floor::Floor::keep_rows_above`]).
    pub fn apply(
        &self,
        l: usize,
        offsets: &[u32],
        current: &[f32],
        out: &mut [f32],
    ) -> Result<crate::floor::FloorReport, GroomError> {
        let rows: Vec<u32> = (0..offsets.len().saturating_sub(1) as u32).collect();
        self.apply_rows(l, offsets, current, out, &rows)
    }

    /// [`Self::apply`] for the sim guides `rows` only.
    pub fn apply_rows(
        &self,
        l: usize,
        offsets: &[u32],
        current: &[f32],
        out: &mut [f32],
        rows: &[u32],
    ) -> Result<crate::floor::FloorReport, GroomError> {
        self.layer(l)?.apply_rows(offsets, current, out, rows)?;
        Ok(self.floor.keep_rows_above(offsets, current, out, rows))
    }

    pub fn layer_mut(&mut self, l: usize) -> Result<&mut LayerMover, GroomError> {
        slot(&mut self.layers, l)
    }
}

/// Layer `l`'s mover (borrowing only the layers, so a caller can hold
/// another field of the [`StyleMover`] beside it).
fn slot(layers: &mut [Option<LayerMover>], l: usize) -> Result<&mut LayerMover, GroomError> {
    let n = layers.len();
    layers
        .get_mut(l)
        .and_then(|x| x.as_mut())
        .ok_or(GroomError::NoSuchLayer {
            index: l,
            layers: n,
        })
}

impl LayerMover {
    /// Prefactors the mover of layer `li` for the style guides `style`
    /// (sim-guide indices); `None` for layers without sim guides or style guides.
    fn build(
        groom: &Groom,
        li: usize,
        style: &[u32],
        options: &MoverOptions,
        frames: &Frames,
    ) -> Result<Option<Self>, GroomError> {
        let layer = &groom.layers[li];
        if layer.role != Role::Sim || style.is_empty() || layer.curves.is_empty() {
            return Ok(None);
        }
        let points = layer.curves.max_points();
        let segs = points - 1;
        let n = layer.curves.len();
        let mut total = 0.0;
        let mut count = 0usize;
        for c in 0..n {
            total += layer.curves.length(c);
            count += layer.curves.curve_len(c) - 1;
        }
        let mean_seg = (total / count.max(1) as f64).max(f64::MIN_POSITIVE);
        let weights = match options.method {
            Method::Mover => Weights::Surface(SurfaceInterpolation::new(
                &groom.scalp,
                frames,
                &layer.roots,
                style,
                options.max_influences,
            )?),
            Method::Kernel(variant) => {
                let sim_frames: Vec<Frame> = (0..n)
                    .map(|i| {
                        crate::interpolation::root_frame(
                            &groom.scalp,
                            layer.roots.triangle[i] as usize,
                            layer.roots.uv[2 * i] as f64,
                            layer.roots.uv[2 * i + 1] as f64,
                        )
                    })
                    .collect();
                let style_frames = style.iter().map(|&s| sim_frames[s as usize]).collect();
                let sim_roots: Vec<DVec3> = (0..n).map(|c| layer.curves.root(c)).collect();
                let weights = KernelWeights::new(
                    &sim_roots,
                    style.iter().map(|&s| sim_roots[s as usize]).collect(),
                );
                Weights::Kernel {
                    variant,
                    weights,
                    sim_frames,
                    style_frames,
                }
            }
        };
        let m = style.len();
        let mut rest_pts = Vec::with_capacity(m * points);
        for &s in style {
            rest_pts.extend(resample(&curve_points(&layer.curves, s as usize), points));
        }
        let mut lm = LayerMover {
            weights,
            style: style.to_vec(),
            points,
            segs,
            mean_seg,
            length_channel: options.length_channel,
            mode: options.mode,
            sculpt_pts: rest_pts.clone(),
            rest_pts,
            rest_enc: Vec::new(),
            sculpt_enc: Vec::new(),
            rest_at_sim: Vec::new(),
            sculpt_at_sim: Vec::new(),
            inverse: vec![Vec::new(); m],
            transforms: vec![
                SegTransform {
                    r: DMat3::IDENTITY,
                    s: 1.0
                };
                m * segs
            ],
            degenerate_segments: std::cell::Cell::new(0),
            pose: None,
            stale: vec![false; n],
            stroke: Default::default(),
        };
        lm.build_inverse(n);
        lm.rest_enc = lm.encode_all(&lm.rest_pts);
        lm.sculpt_enc = unsculpted(&lm.rest_enc);
        lm.rest_at_sim = lm.interpolate_all(&lm.rest_enc);
        lm.sculpt_at_sim = unsculpted(&lm.rest_at_sim);
        Ok(Some(lm))
    }
}

/// The sculpt encoding of an unsculpted rest encoding: the same vectors,
/// log length ratio 0.
fn unsculpted(rest: &[Enc]) -> Vec<Enc> {
    rest.iter().map(|e| [e[0], e[1], e[2], 0.0]).collect()
}

fn curve_points(c: &crate::curves::CurveSet, i: usize) -> Vec<DVec3> {
    (0..c.curve_len(i)).map(|k| c.point(i, k)).collect()
}

/// Resamples a curve to `n` points uniformly in arc length (no-op when it
/// already has `n` points).
pub fn resample(p: &[DVec3], n: usize) -> Vec<DVec3> {
    if p.len() == n || p.len() < 2 {
        return p.to_vec();
    }
    let mut cum = vec![0.0; p.len()];
    for i in 1..p.len() {
        cum[i] = cum[i - 1] + p[i].distance(p[i - 1]);
    }
    let total = cum[p.len() - 1];
    (0..n)
        .map(|k| {
            let s = total * k as f64 / (n - 1) as f64;
            let j = cum.partition_point(|&c| c <= s).clamp(1, p.len() - 1);
            let t = if cum[j] > cum[j - 1] {
                (s - cum[j - 1]) / (cum[j] - cum[j - 1])
            } else {
                0.0
            };
            p[j - 1].lerp(p[j], t.clamp(0.0, 1.0))
        })
        .collect()
}

/// The sculpt re-parametrised to the rest's spacing: its points at the
/// rest's fractions of arc length (`sculpt` itself when it already has them,
/// bitwise when it is the rest). The mover encodes sculpts through it, so a
/// sculpt that only re-spaces points along the rest curve encodes as the
/// rest, and segment `j` of rest and sculpt is always the same part of the
/// strand, whatever the spacing of the points given.
pub fn along_rest(rest: &[DVec3], sculpt: &[DVec3]) -> Vec<DVec3> {
    let n = rest.len();
    if sculpt == rest || n < 3 || sculpt.len() != n {
        return sculpt.to_vec();
    }
    let cum = |p: &[DVec3]| {
        let mut c = vec![0.0; p.len()];
        for i in 1..p.len() {
            c[i] = c[i - 1] + p[i].distance(p[i - 1]);
        }
        c
    };
    let (cr, cs) = (cum(rest), cum(sculpt));
    let (lr, ls) = (cr[n - 1], cs[n - 1]);
    if !(lr > 0.0) || !(ls > 0.0) {
        return sculpt.to_vec();
    }
    // Already at the rest's fractions (to rounding): keep the points given.
    if (1..n - 1).all(|k| (cs[k] / ls - cr[k] / lr).abs() <= 1e-12) {
        return sculpt.to_vec();
    }
    let mut out = Vec::with_capacity(n);
    out.push(sculpt[0]);
    let mut j = 1;
    for k in 1..n - 1 {
        let target = cr[k] / lr * ls;
        while j < n - 1 && cs[j] < target {
            j += 1;
        }
        let span = cs[j] - cs[j - 1];
        let t = if span > 0.0 {
            ((target - cs[j - 1]) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        out.push(sculpt[j - 1].lerp(sculpt[j], t));
    }
    out.push(sculpt[n - 1]);
    out
}

/// `R = Rot(b̂, c·ψ) · Q(â → b̂)`: minimal arc plus the scalp-up twist
/// (algorithms.md §5.2, "UpRef"); local coordinates, `z` = the root normal.
pub fn upref_rotation(a: DVec3, b: DVec3) -> DMat3 {
    let r0 = min_arc_matrix(a, b);
    let z = DVec3::Z;
    let ua = z - a * z.dot(a);
    let ub = z - b * z.dot(b);
    let (sa, sb) = (ua.length(), ub.length());
    let lo = 5f64.to_radians().sin();
    let hi = 20f64.to_radians().sin();
    let x = ((sa.min(sb) - lo) / (hi - lo)).clamp(0.0, 1.0);
    let c = x * x * (3.0 - 2.0 * x);
    if c == 0.0 {
        return r0;
    }
    let w = r0 * (ua / sa);
    let ubn = ub / sb;
    let psi = b.dot(w.cross(ubn)).atan2(w.dot(ubn));
    axis_angle(b, c * psi) * r0
}

/// A per-segment transform `e ↦ s R e`, in the cheapest exact form.
#[derive(Clone, Copy, Debug, PartialEq)]
enum SegXf {
    /// Rest and sculpt agree: exactly the identity.
    Identity,
    /// `R = F_b F_aᵀ` with `F_x = [x̂, û_x, x̂ × û_x]` (the UpRef rotation when
    /// the twist weight is 1): no trigonometry.
    LookAt {
        a: [DVec3; 3],
        b: [DVec3; 3],
        s: f64,
    },
    /// The general UpRef rotation (twist faded near the normal).
    Matrix { r: DMat3, s: f64 },
}

impl SegXf {
    #[inline]
    fn apply(&self, e: DVec3) -> DVec3 {
        match self {
            SegXf::Identity => e,
            SegXf::LookAt { a, b, s } => {
                (b[0] * a[0].dot(e) + b[1] * a[1].dot(e) + b[2] * a[2].dot(e)) * *s
            }
            SegXf::Matrix { r, s } => (*r * e) * *s,
        }
    }
}

/// The look-at frame `[x̂, û, x̂ × û]` of a unit segment direction (up = local z).
#[inline]
fn look_at(x: DVec3) -> Option<[DVec3; 3]> {
    let u = DVec3::Z - x * x.z;
    let su = u.length();
    if su < 20f64.to_radians().sin() {
        return None;
    }
    let u = u / su;
    Some([x, u, x.cross(u)])
}

/// [`upref_rotation`] as a [`SegXf`] with scale `s`.
fn upref_xf(a: DVec3, b: DVec3, s: f64) -> SegXf {
    match (look_at(a), look_at(b)) {
        (Some(fa), Some(fb)) => SegXf::LookAt { a: fa, b: fb, s },
        _ => SegXf::Matrix {
            r: upref_rotation(a, b),
            s,
        },
    }
}

/// Rodrigues `I + sin ψ [b]× + (1 − cos ψ)[b]×²`; exactly `I` for `ψ = 0`.
fn axis_angle(b: DVec3, psi: f64) -> DMat3 {
    if psi == 0.0 {
        return DMat3::IDENTITY;
    }
    let k = skew(b);
    DMat3::IDENTITY + k * psi.sin() + (k * k) * (1.0 - psi.cos())
}

fn skew(v: DVec3) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(0.0, v.z, -v.y),
        DVec3::new(-v.z, 0.0, v.x),
        DVec3::new(v.y, -v.x, 0.0),
    )
}

/// Minimal rotation matrix taking unit `a` to unit `b` (exactly `I` when `a = b`).
fn min_arc_matrix(a: DVec3, b: DVec3) -> DMat3 {
    if a == b {
        return DMat3::IDENTITY;
    }
    DMat3::from_cols(
        rotate_min_arc(a, b, DVec3::X),
        rotate_min_arc(a, b, DVec3::Y),
        rotate_min_arc(a, b, DVec3::Z),
    )
}

impl LayerMover {
    pub fn style_count(&self) -> usize {
        self.style.len()
    }
    pub fn points_per_style_guide(&self) -> usize {
        self.points
    }
    pub fn report(&self) -> Option<&DomainReport> {
        match &self.weights {
            Weights::Surface(s) => Some(&s.report),
            Weights::Kernel { .. } => None,
        }
    }
    /// The surface interpolation weights (mover only).
    pub fn surface(&self) -> Option<&SurfaceInterpolation> {
        match &self.weights {
            Weights::Surface(s) => Some(s),
            Weights::Kernel { .. } => None,
        }
    }
    fn sim_count(&self) -> usize {
        match &self.weights {
            Weights::Surface(s) => s.sim_frames.len(),
            Weights::Kernel { sim_frames, .. } => sim_frames.len(),
        }
    }
    fn style_frame(&self, g: usize) -> Frame {
        if let Some(p) = &self.pose {
            return p[self.style[g] as usize];
        }
        match &self.weights {
            Weights::Surface(s) => s.style_frames[g],
            Weights::Kernel { style_frames, .. } => style_frames[g],
        }
    }
    fn sim_frame(&self, r: usize) -> Frame {
        if let Some(p) = &self.pose {
            return p[r];
        }
        self.rest_frames()[r]
    }

    /// The sim roots' frames on the rest scalp.
    pub fn rest_frames(&self) -> &[Frame] {
        match &self.weights {
            Weights::Surface(s) => &s.sim_frames,
            Weights::Kernel { sim_frames, .. } => sim_frames,
        }
    }

    fn build_inverse(&mut self, n: usize) {
        for r in 0..n {
            match &self.weights {
                Weights::Surface(s) => {
                    for k in s.influences.row(r) {
                        self.inverse[s.influences.style[k] as usize].push(r as u32);
                    }
                }
                Weights::Kernel { weights, .. } => {
                    let b = &weights.bindings[r];
                    for k in 0..b.guides.len() {
                        if b.weights[k] != 0.0 {
                            let list = &mut self.inverse[b.guides[k] as usize];
                            if list.last() != Some(&(r as u32)) {
                                list.push(r as u32);
                            }
                        }
                    }
                }
            }
        }
    }

    fn encode_curve(&self, g: usize, pts: &[DVec3], out: &mut [Enc]) {
        let f = self.style_frame(g);
        for j in 0..self.segs {
            let e = pts[j + 1] - pts[j];
            let l = f.to_local(e);
            out[j] = [l.x, l.y, l.z, e.length()];
        }
    }

    fn encode_all(&self, pts: &[DVec3]) -> Vec<Enc> {
        let mut out = vec![[0.0; 4]; self.style.len() * self.segs];
        for g in 0..self.style.len() {
            let (s, e) = (g * self.points, (g + 1) * self.points);
            self.encode_curve(g, &pts[s..e], &mut out[g * self.segs..(g + 1) * self.segs]);
        }
        out
    }

    /// Interpolated encoding at sim root `r` (surface weights only).
    fn interpolate_row(&self, enc: &[Enc], r: usize, out: &mut [Enc]) {
        out.iter_mut().for_each(|x| *x = [0.0; 4]);
        if let Weights::Surface(s) = &self.weights {
            let inf = &s.influences;
            for k in inf.row(r) {
                let g = inf.style[k] as usize;
                let (w, or, oi) = (inf.w[k], inf.omega[k].re, inf.omega[k].im);
                let src = &enc[g * self.segs..(g + 1) * self.segs];
                accumulate(out, src, or, oi, w);
            }
        }
    }

    fn interpolate_all(&self, enc: &[Enc]) -> Vec<Enc> {
        let n = self.sim_count();
        let mut out = vec![[0.0; 4]; n * self.segs];
        for r in 0..n {
            self.interpolate_row(enc, r, &mut out[r * self.segs..(r + 1) * self.segs]);
        }
        out
    }

    /// Sets the sculpts of several style guides at once (`points`: their xyz
    /// points concatenated, `points_per_style_guide()` each) and refreshes
    /// each affected sim root once. Returns the affected sim roots (sorted).
    pub fn set_sculpts(&mut self, guides: &[u32], points: &[f32]) -> Result<Vec<u32>, GroomError> {
        let per = 3 * self.points;
        if points.len() != guides.len() * per {
            return Err(GroomError::LengthMismatch {
                what: "sculpt points (xyz per point of each style guide)",
                expected: guides.len() * per,
                got: points.len(),
            });
        }
        let mut hit = vec![false; self.sim_count()];
        for (k, &g) in guides.iter().enumerate() {
            if g as usize >= self.style.len() {
                return Err(GroomError::InvalidParameter {
                    name: "style guide",
                    value: g as f64,
                    expected: "an index of the layer's style guides",
                });
            }
            self.store_sculpt(g as usize, &points[k * per..(k + 1) * per])?;
            for &r in &self.inverse[g as usize] {
                hit[r as usize] = true;
            }
        }
        let rows: Vec<u32> = (0..hit.len() as u32).filter(|&r| hit[r as usize]).collect();
        self.refresh_rows(&rows);
        Ok(rows)
    }

    /// Sets the sculpted shape of style guide `g` (`points` xyz, world space).
    /// Returns the sim roots whose result changes (sorted).
    pub fn set_sculpt(&mut self, g: usize, points: &[f32]) -> Result<Vec<u32>, GroomError> {
        self.store_sculpt(g, points)?;
        let rows = self.inverse[g].clone();
        self.refresh_rows(&rows);
        Ok(rows)
    }

    /// Validates, resamples and encodes one sculpt without refreshing the sim roots.
    fn store_sculpt(&mut self, g: usize, points: &[f32]) -> Result<(), GroomError> {
        if g >= self.style.len() {
            return Err(GroomError::InvalidParameter {
                name: "style guide",
                value: g as f64,
                expected: "an index of the layer's style guides",
            });
        }
        if points.len() % 3 != 0 || points.len() / 3 < 2 || points.iter().any(|x| !x.is_finite()) {
            return Err(GroomError::InvalidParameter {
                name: "sculpt points",
                value: points.len() as f64,
                expected: "at least 2 finite xyz points",
            });
        }
        let pts: Vec<DVec3> = points
            .chunks_exact(3)
            .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
            .collect();
        // A sculpt given with another point count is resampled by arc length
        // (a no-op when the count matches, §5.1 step 1).
        let pts = resample(&pts, self.points);
        self.sculpt_pts[g * self.points..(g + 1) * self.points].copy_from_slice(&pts);
        if self.mode == Mode::Post {
            self.capture_transform(g);
        }
        self.encode_sculpt(g);
        Ok(())
    }

    /// Encodes style guide `g`'s sculpt re-parametrised to its rest's
    /// spacing ([`along_rest`]). Channel 3 of a sculpt encoding holds the
    /// segment's log length ratio `ln(ℓ_sculpt / ℓ_rest)` (0 where unchanged),
    /// the length channel; a rest encoding's holds `ℓ_rest`.
    fn encode_sculpt(&mut self, g: usize) {
        let range = g * self.points..(g + 1) * self.points;
        let q = along_rest(&self.rest_pts[range.clone()], &self.sculpt_pts[range]);
        let mut enc = vec![[0.0; 4]; self.segs];
        self.encode_curve(g, &q, &mut enc);
        let rest = &self.rest_enc[g * self.segs..(g + 1) * self.segs];
        for (e, a) in enc.iter_mut().zip(rest) {
            e[3] = if e[3] == a[3] || !(e[3] > 0.0 && a[3] > 0.0) {
                0.0
            } else {
                (e[3] / a[3]).ln()
            };
        }
        self.sculpt_enc[g * self.segs..(g + 1) * self.segs].copy_from_slice(&enc);
    }

    /// Recomputes the interpolated sculpt at the given sim roots from all
    /// their influences (same order as the rest: identical data ⇒ identical bits).
    fn refresh_rows(&mut self, rows: &[u32]) {
        let mut buf = vec![[0.0; 4]; self.segs];
        for &r in rows {
            let r = r as usize;
            if self.stale[r] {
                self.interpolate_row(&self.rest_enc, r, &mut buf);
                self.rest_at_sim[r * self.segs..(r + 1) * self.segs].copy_from_slice(&buf);
                self.stale[r] = false;
            }
            self.interpolate_row(&self.sculpt_enc, r, &mut buf);
            self.sculpt_at_sim[r * self.segs..(r + 1) * self.segs].copy_from_slice(&buf);
        }
    }

    /// Post-simulation mode: stores style guide `g`'s sculpt as per-segment
    /// rotation and scale relative to its rest (in its root frame).
    fn capture_transform(&mut self, g: usize) {
        let f = self.style_frame(g);
        // Point by point as given: tracking re-derives the style guide's own
        // points exactly (the mover reads them along the rest's spacing).
        for j in 0..self.segs {
            let a = f.to_local(
                self.rest_pts[g * self.points + j + 1] - self.rest_pts[g * self.points + j],
            );
            let b = f.to_local(
                self.sculpt_pts[g * self.points + j + 1] - self.sculpt_pts[g * self.points + j],
            );
            let (la, lb) = (a.length(), b.length());
            self.transforms[g * self.segs + j] =
                if la > 1e-6 * self.mean_seg && lb > 1e-6 * self.mean_seg {
                    SegTransform {
                        r: upref_rotation(a / la, b / lb),
                        s: lb / la,
                    }
                } else {
                    SegTransform {
                        r: DMat3::IDENTITY,
                        s: 1.0,
                    }
                };
        }
    }

    /// Whether style guide `g` carries a post-simulation sculpt (a stored
    /// transform other than the identity).
    fn is_sculpted(&self, g: usize) -> bool {
        self.transforms[g * self.segs..(g + 1) * self.segs]
            .iter()
            .any(|t| t.s != 1.0 || t.r != DMat3::IDENTITY)
    }

    /// Post-simulation tracking deformer, one frame (algorithms.md §5.6): each
    /// style guide's rest becomes an exact copy of its source sim guide in
    /// `sim_points` (the layer's curve layout), its sculpt is re-derived by
    /// applying its stored per-segment transforms in its root frame, and the
    /// interpolations are recomputed at the sim roots a sculpted style guide
    /// influences. `frames`: the sim roots' frames on the posed scalp of this
    /// frame (`None`: the rest scalp). Returns the sim roots whose result can
    /// differ from the simulation (sorted); every other sim guide is the
    /// simulation exactly. Only a per-style-guide encoding is redone for the
    /// rest, so the cost follows the sculpted area, not the layer.
    pub fn track(
        &mut self,
        sim_points: &[f32],
        offsets: &[u32],
        frames: Option<Vec<Frame>>,
    ) -> Result<Vec<u32>, GroomError> {
        let n = self.sim_count();
        if offsets.len() != n + 1 || sim_points.len() < 3 * *offsets.last().unwrap_or(&0) as usize {
            return Err(GroomError::LengthMismatch {
                what: "simulated sim-guide points of the layer",
                expected: 3 * *offsets.last().unwrap_or(&0) as usize,
                got: sim_points.len(),
            });
        }
        if let Some(f) = &frames {
            if f.len() != n {
                return Err(GroomError::LengthMismatch {
                    what: "posed root frames of the layer (one per sim guide)",
                    expected: n,
                    got: f.len(),
                });
            }
        }
        if let Some(k) = sim_points.iter().position(|x| !x.is_finite()) {
            return Err(GroomError::InvalidParameter {
                name: "simulated point",
                value: k as f64 / 3.0,
                expected: "finite coordinates",
            });
        }
        self.pose = frames;
        let mut rest = Vec::with_capacity(self.points);
        let mut hit = vec![false; n];
        for g in 0..self.style.len() {
            let s = self.style[g] as usize;
            rest.clear();
            rest.extend((offsets[s] as usize..offsets[s + 1] as usize).map(|k| {
                DVec3::new(
                    sim_points[3 * k] as f64,
                    sim_points[3 * k + 1] as f64,
                    sim_points[3 * k + 2] as f64,
                )
            }));
            let rest = resample(&rest, self.points);
            let f = self.style_frame(g);
            let base = g * self.points;
            let sculpted = self.is_sculpted(g);
            self.sculpt_pts[base] = rest[0];
            let mut disp = DVec3::ZERO;
            for j in 0..self.segs {
                let q = if sculpted {
                    let t = self.transforms[g * self.segs + j];
                    let e = f.to_local(rest[j + 1] - rest[j]);
                    disp += f.to_world((t.r * e) * t.s - e);
                    if disp == DVec3::ZERO {
                        rest[j + 1]
                    } else {
                        rest[j + 1] + disp
                    }
                } else {
                    rest[j + 1]
                };
                self.sculpt_pts[base + j + 1] = q;
            }
            self.rest_pts[base..base + self.points].copy_from_slice(&rest);
            let (a, b) = (g * self.segs, (g + 1) * self.segs);
            let mut enc = vec![[0.0; 4]; self.segs];
            self.encode_curve(g, &rest, &mut enc);
            self.rest_enc[a..b].copy_from_slice(&enc);
            if sculpted {
                self.encode_sculpt(g);
                for &r in &self.inverse[g] {
                    hit[r as usize] = true;
                }
            } else {
                self.sculpt_enc[a..b].copy_from_slice(&unsculpted(&enc));
            }
        }
        let rows: Vec<u32> = (0..n as u32).filter(|&r| hit[r as usize]).collect();
        // Every row is out of date; the hit rows are brought up to date (the
        // others are the identity, and refresh on demand).
        self.stale.iter_mut().for_each(|s| *s = true);
        self.refresh_tracked(&rows);
        Ok(rows)
    }

    /// The interpolated rest and sculpt at tracked sim roots: the rest in
    /// full, the sculpt as the rest plus the sculpted style guides' part
    /// (`Σ Ω (sculpt − rest)` over sculpted influences only), so a local
    /// sculpt costs one interpolation, not two.
    fn refresh_tracked(&mut self, rows: &[u32]) {
        let Weights::Surface(s) = &self.weights else {
            // Kernel weights read the style guides' points directly.
            for &r in rows {
                self.stale[r as usize] = false;
            }
            return;
        };
        let segs = self.segs;
        // Sculpt − rest of each sculpted style guide.
        let mut delta_at = vec![u32::MAX; self.style.len()];
        let mut delta: Vec<Enc> = Vec::new();
        for (g, at) in delta_at.iter_mut().enumerate() {
            let (a, b) = (
                &self.rest_enc[g * segs..(g + 1) * segs],
                &self.sculpt_enc[g * segs..(g + 1) * segs],
            );
            if a.iter()
                .zip(b)
                .any(|(x, y)| x[..3] != y[..3] || y[3] != 0.0)
            {
                *at = (delta.len() / segs) as u32;
                // Channel 3 of a sculpt is its log length ratio, added whole.
                delta.extend(
                    a.iter()
                        .zip(b)
                        .map(|(x, y)| [y[0] - x[0], y[1] - x[1], y[2] - x[2], y[3]]),
                );
            }
        }
        let inf = &s.influences;
        let mut ra = vec![[0.0; 4]; segs];
        for &r in rows {
            let r = r as usize;
            ra.iter_mut().for_each(|x| *x = [0.0; 4]);
            for k in inf.row(r) {
                let g = inf.style[k] as usize;
                let src = &self.rest_enc[g * segs..(g + 1) * segs];
                accumulate(&mut ra, src, inf.omega[k].re, inf.omega[k].im, inf.w[k]);
            }
            let rb = &mut self.sculpt_at_sim[r * segs..(r + 1) * segs];
            for (b, a) in rb.iter_mut().zip(&ra) {
                *b = [a[0], a[1], a[2], 0.0];
            }
            for k in inf.row(r) {
                let d = delta_at[inf.style[k] as usize];
                if d != u32::MAX {
                    let src = &delta[d as usize * segs..(d as usize + 1) * segs];
                    accumulate(rb, src, inf.omega[k].re, inf.omega[k].im, inf.w[k]);
                }
            }
            self.rest_at_sim[r * segs..(r + 1) * segs].copy_from_slice(&ra);
            self.stale[r] = false;
        }
    }

    /// One post-simulation frame: [`Self::track`] then the mover on the
    /// tracked rows; `out` (the layer's curve layout) gets the simulation
    /// with the sculpt ridden on it. Returns the rows that the sculpt moved.
    pub fn post_frame(
        &mut self,
        sim_points: &[f32],
        offsets: &[u32],
        frames: Option<Vec<Frame>>,
        out: &mut [f32],
    ) -> Result<Vec<u32>, GroomError> {
        let rows = self.track(sim_points, offsets, frames)?;
        if out.len() != sim_points.len() {
            return Err(GroomError::LengthMismatch {
                what: "post-simulation output buffer",
                expected: sim_points.len(),
                got: out.len(),
            });
        }
        out.copy_from_slice(sim_points);
        self.apply_in_frames(offsets, sim_points, out, &rows, self.pose.as_deref())?;
        Ok(rows)
    }

    /// Resets every sculpt to the rest shape.
    pub fn reset_sculpt(&mut self) {
        self.sculpt_pts.copy_from_slice(&self.rest_pts);
        self.sculpt_enc = unsculpted(&self.rest_enc);
        self.sculpt_at_sim = unsculpted(&self.rest_at_sim);
        self.transforms.iter_mut().for_each(|t| {
            *t = SegTransform {
                r: DMat3::IDENTITY,
                s: 1.0,
            }
        });
    }

    /// Decodes the interpolated rest and sculpted curves at any scalp point
    /// `(fan triangle, u, v)` (surface mover only; `None` outside the layer's
    /// domain): per segment `d = Re ζ t1 + Im ζ t2 + η n`, rescaled to the
    /// interpolated length, accumulated from the point.
    pub fn interpolated_at(
        &self,
        scalp: &crate::mesh::PolyMesh,
        triangle: usize,
        u: f64,
        v: f64,
    ) -> Option<(Vec<DVec3>, Vec<DVec3>)> {
        let Weights::Surface(s) = &self.weights else {
            return None;
        };
        let (fr, w) = s.weights_at(scalp, triangle, u, v)?;
        let p0 = scalp.triangle_point(triangle, u, v);
        let decode = |enc: &[Enc], sculpt: bool| {
            let mut pts = vec![p0];
            for j in 0..self.segs {
                let mut acc = [0.0f64; 4];
                for &(g, wg, om) in &w {
                    let k = g as usize * self.segs + j;
                    let e = enc[k];
                    let z = om * c64::new(e[0], e[1]);
                    acc[0] += z.re;
                    acc[1] += z.im;
                    acc[2] += wg * e[2];
                    // A sculpt's channel 3 is its log length ratio to the rest.
                    let len = if sculpt {
                        self.rest_enc[k][3] * e[3].exp()
                    } else {
                        e[3]
                    };
                    acc[3] += wg * len;
                }
                let mut d = fr.to_world(DVec3::new(acc[0], acc[1], acc[2]));
                let l = d.length();
                if self.length_channel && l > 1e-12 * acc[3].abs().max(f64::MIN_POSITIVE) {
                    d *= acc[3].max(0.0) / l;
                }
                let last = pts[pts.len() - 1];
                pts.push(last + d);
            }
            pts
        };
        Some((
            decode(&self.rest_enc, false),
            decode(&self.sculpt_enc, true),
        ))
    }

    /// The sculpted points of style guide `g`.
    /// Sculpts every style guide as the shape `points` gives its source sim
    /// guide (a moved result in the layer's curve layout `offsets`),
    /// resampled to the style guides' point count; returns the sim guides
    /// to refresh. Carries a sculpt to a new style-guide set: the old
    /// mover's result at the new style guides' roots is its own field there
    /// (invariant I2 makes the result at a style guide its sculpt).
    pub fn sculpt_from(&mut self, offsets: &[u32], points: &[f32]) -> Result<Vec<u32>, GroomError> {
        let n = offsets.len().saturating_sub(1);
        let end = offsets.last().copied().unwrap_or(0) as usize;
        if points.len() != 3 * end {
            return Err(GroomError::LengthMismatch {
                what: "moved points (the layer's curve layout)",
                expected: 3 * end,
                got: points.len(),
            });
        }
        let mut flat = Vec::with_capacity(3 * self.points * self.style.len());
        for &s in &self.style {
            let s = s as usize;
            if s >= n {
                return Err(GroomError::InvalidParameter {
                    name: "style guide source",
                    value: s as f64,
                    expected: "a sim guide of the layer",
                });
            }
            let (a, b) = (offsets[s] as usize, offsets[s + 1] as usize);
            let curve: Vec<DVec3> = points[3 * a..3 * b]
                .chunks_exact(3)
                .map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64))
                .collect();
            for q in resample(&curve, self.points) {
                flat.extend([q.x as f32, q.y as f32, q.z as f32]);
            }
        }
        let all: Vec<u32> = (0..self.style.len() as u32).collect();
        self.set_sculpts(&all, &flat)
    }

    pub fn sculpt(&self, g: usize) -> &[DVec3] {
        &self.sculpt_pts[g * self.points..(g + 1) * self.points]
    }
    pub fn rest(&self, g: usize) -> &[DVec3] {
        &self.rest_pts[g * self.points..(g + 1) * self.points]
    }

    /// Applies the sculpt to the current sim guides of the layer
    /// (`current`/`out`: xyz points in the layer's curve layout).
    pub fn apply(
        &self,
        offsets: &[u32],
        current: &[f32],
        out: &mut [f32],
    ) -> Result<(), GroomError> {
        let n = self.sim_count();
        self.apply_rows(
            offsets,
            current,
            out,
            (0..n as u32).collect::<Vec<_>>().as_slice(),
        )
    }

    /// [`Self::apply`] for a subset of sim guides (e.g. those a brush touched).
    pub fn apply_rows(
        &self,
        offsets: &[u32],
        current: &[f32],
        out: &mut [f32],
        rows: &[u32],
    ) -> Result<(), GroomError> {
        self.apply_in_frames(offsets, current, out, rows, None)
    }

    /// Pre-simulation on a posed scalp (algorithms.md §5.6): the interpolated
    /// local curves are pose-independent, so only the sim roots' frames are
    /// re-evaluated on `posed` (same topology as the rest scalp, same root
    /// bindings). `current` are the sim guides warped to the pose
    /// ([`warp_to_pose`]).
    pub fn apply_posed(
        &self,
        posed: &crate::mesh::PolyMesh,
        roots: &crate::groom::RootBindings,
        offsets: &[u32],
        current: &[f32],
        out: &mut [f32],
    ) -> Result<(), GroomError> {
        if roots.len() != self.sim_count() {
            return Err(GroomError::LengthMismatch {
                what: "root bindings of the posed layer",
                expected: self.sim_count(),
                got: roots.len(),
            });
        }
        if let Some(&t) = roots
            .triangle
            .iter()
            .find(|&&t| t as usize >= posed.triangles().len())
        {
            return Err(GroomError::InvalidParameter {
                name: "root triangle",
                value: t as f64,
                expected: "a triangle of the posed scalp",
            });
        }
        let frames = crate::interpolation::root_frames(posed, roots);
        let rows: Vec<u32> = (0..self.sim_count() as u32).collect();
        self.apply_in_frames(offsets, current, out, &rows, Some(&frames))
    }

    fn apply_in_frames(
        &self,
        offsets: &[u32],
        current: &[f32],
        out: &mut [f32],
        rows: &[u32],
        posed: Option<&[Frame]>,
    ) -> Result<(), GroomError> {
        if offsets.len() != self.sim_count() + 1
            || current.len() != out.len()
            || current.len() < 3 * *offsets.last().unwrap_or(&0) as usize
        {
            return Err(GroomError::LengthMismatch {
                what: "sim-guide buffers of the layer",
                expected: 3 * *offsets.last().unwrap_or(&0) as usize,
                got: current.len().min(out.len()),
            });
        }
        let mut degenerate = 0usize;
        let mut seg_map = Vec::new();
        let mut valid: Vec<bool> = Vec::with_capacity(self.segs);
        let mut scales: Vec<f64> = Vec::with_capacity(self.segs);
        let mut source: Vec<u32> = Vec::with_capacity(self.segs);
        for &r in rows {
            let r = r as usize;
            let (s, e) = (offsets[r] as usize, offsets[r + 1] as usize);
            out[3 * s..3 * e].copy_from_slice(&current[3 * s..3 * e]);
            let p = |k: usize| {
                DVec3::new(
                    current[3 * k] as f64,
                    current[3 * k + 1] as f64,
                    current[3 * k + 2] as f64,
                )
            };
            let nseg = e - s - 1;
            segment_map(nseg, self.segs, &mut seg_map, (s..e).map(p));
            match &self.weights {
                Weights::Surface(_) => {
                    if self.sim_rows_identity(r) || self.stale[r] {
                        continue;
                    }
                    let f = posed.map_or_else(|| self.sim_frame(r), |fr| fr[r]);
                    let ra = &self.rest_at_sim[r * self.segs..(r + 1) * self.segs];
                    let rb = &self.sculpt_at_sim[r * self.segs..(r + 1) * self.segs];
                    let wsum = self.row_weight(r);
                    scales.clear();
                    scales.extend(rb.iter().map(|b| Self::segment_scale(*b, wsum)));
                    // Which interpolated segments are usable (long enough, and
                    // not where the influences cancel); a degenerate one
                    // borrows the nearest valid segment (prefer j−1).
                    valid.clear();
                    valid.extend(
                        (0..self.segs).map(|j| self.segment_valid(ra[j], rb[j], scales[j])),
                    );
                    source.clear();
                    for j in 0..self.segs {
                        if valid[j] {
                            source.push(j as u32);
                        } else {
                            degenerate += 1;
                            let k = (0..self.segs)
                                .filter(|&k| valid[k])
                                .min_by_key(|&k| k.abs_diff(j) * 2 + (k > j) as usize);
                            source.push(k.map_or(u32::MAX, |k| k as u32));
                        }
                    }
                    let mut disp = DVec3::ZERO;
                    for i in 0..nseg {
                        let j = source[seg_map[i]];
                        let sj = scales[seg_map[i]];
                        let xf = if j == u32::MAX {
                            // No usable direction anywhere on the row: the
                            // length channel alone.
                            if sj == 1.0 {
                                SegXf::Identity
                            } else {
                                SegXf::Matrix {
                                    r: DMat3::IDENTITY,
                                    s: sj,
                                }
                            }
                        } else {
                            self.segment_transform(ra[j as usize], rb[j as usize], sj)
                        };
                        if xf == SegXf::Identity {
                            if disp != DVec3::ZERO {
                                let q = p(s + i + 1) + disp;
                                out[3 * (s + i + 1)..3 * (s + i + 2)]
                                    .copy_from_slice(&[q.x as f32, q.y as f32, q.z as f32]);
                            }
                            continue;
                        }
                        let ei = f.to_local(p(s + i + 1) - p(s + i));
                        let d = f.to_world(xf.apply(ei) - ei);
                        disp += d;
                        if disp != DVec3::ZERO {
                            let q = p(s + i + 1) + disp;
                            out[3 * (s + i + 1)..3 * (s + i + 2)]
                                .copy_from_slice(&[q.x as f32, q.y as f32, q.z as f32]);
                        }
                    }
                }
                Weights::Kernel {
                    variant,
                    weights,
                    sim_frames,
                    style_frames,
                } => {
                    let b = &weights.bindings[r];
                    let frame_of = |k: usize| posed.map_or(sim_frames[k], |fr| fr[k]);
                    let nr = frame_of(r).n;
                    let mut w = b.weights;
                    if let KernelVariant::RotatedDelta { gate: true } = variant {
                        for k in 0..w.len() {
                            w[k] *= nr
                                .dot(
                                    posed
                                        .map_or(style_frames[b.guides[k] as usize], |fr| {
                                            fr[self.style[b.guides[k] as usize] as usize]
                                        })
                                        .n,
                                )
                                .max(0.0);
                        }
                        let sum: f64 = w.iter().sum();
                        if sum > 0.0 {
                            w.iter_mut().for_each(|x| *x /= sum);
                        }
                    }
                    let x0 = p(s);
                    for i in 1..e - s {
                        let j = (i * (self.points - 1) + (nseg / 2)) / nseg.max(1);
                        let j = j.min(self.points - 1);
                        let mut acc = DVec3::ZERO;
                        for k in 0..b.guides.len() {
                            if w[k] == 0.0 {
                                continue;
                            }
                            let g = b.guides[k] as usize;
                            let rest = self.rest(g);
                            let sc = self.sculpt(g);
                            let ng = posed
                                .map_or(style_frames[g], |fr| fr[self.style[g] as usize])
                                .n;
                            acc += w[k]
                                * match variant {
                                    KernelVariant::WorldDelta => {
                                        (sc[j] - sc[0]) - (rest[j] - rest[0])
                                    }
                                    KernelVariant::RotatedDelta { .. } => rotate_min_arc(
                                        ng,
                                        nr,
                                        (sc[j] - sc[0]) - (rest[j] - rest[0]),
                                    ),
                                    KernelVariant::Shape => rotate_min_arc(ng, nr, sc[j] - sc[0]),
                                };
                        }
                        let q = match variant {
                            KernelVariant::Shape => x0 + acc,
                            _ => p(s + i) + acc,
                        };
                        if acc != DVec3::ZERO {
                            out[3 * (s + i)..3 * (s + i + 1)]
                                .copy_from_slice(&[q.x as f32, q.y as f32, q.z as f32]);
                        }
                    }
                }
            }
        }
        self.degenerate_segments.set(degenerate);
        Ok(())
    }

    fn sim_rows_identity(&self, r: usize) -> bool {
        match &self.weights {
            Weights::Surface(s) => s.identity[r],
            Weights::Kernel { .. } => false,
        }
    }

    /// `Σ |W|` of sim root `r`'s influences (surface weights).
    fn row_weight(&self, r: usize) -> f64 {
        match &self.weights {
            Weights::Surface(s) => s.influences.row(r).map(|k| s.influences.w[k].abs()).sum(),
            Weights::Kernel { .. } => 1.0,
        }
    }

    /// Whether both interpolated segments define a direction: long enough,
    /// and not where neighbouring influences cancel: the interpolated vector
    /// below [`CANCELLATION`] of the weighted rest lengths it was summed
    /// from (`Σ |W| ℓ`, channel 3 of the interpolated rest; scaled by the
    /// length channel `s` for the sculpt).
    #[inline]
    fn segment_valid(&self, a: Enc, b: Enc, s: f64) -> bool {
        let eps2 = (1e-6 * self.mean_seg).powi(2);
        let (na, nb) = (
            a[0] * a[0] + a[1] * a[1] + a[2] * a[2],
            b[0] * b[0] + b[1] * b[1] + b[2] * b[2],
        );
        let m = CANCELLATION * a[3];
        na >= eps2 && nb >= eps2 && na >= m * m && nb >= (m * s).powi(2)
    }

    /// The length channel of one interpolated segment: the geometric mean of
    /// the influencing style guides' length ratios with weights `|W|`,
    /// `exp(Σ |W| ln ρ / Σ |W|)` — always between the smallest and the
    /// largest ratio of the style guides that influence it (never a ratio of
    /// two interpolated lengths, which cancel towards zero where weights
    /// change sign).
    #[inline]
    fn segment_scale(b: Enc, wsum: f64) -> f64 {
        if b[3] == 0.0 || !(wsum > 0.0) {
            1.0
        } else {
            (b[3] / wsum).exp()
        }
    }

    /// `e ↦ s R e` between interpolated rest `a` and sculpt `b` (both valid).
    #[inline]
    fn segment_transform(&self, a: Enc, b: Enc, s: f64) -> SegXf {
        if a[..3] == b[..3] && s == 1.0 {
            return SegXf::Identity;
        }
        let va = DVec3::new(a[0], a[1], a[2]);
        let vb = DVec3::new(b[0], b[1], b[2]);
        let (la, lb) = (va.length(), vb.length());
        let (ah, bh) = (va / la, vb / lb);
        let s = if self.length_channel {
            s
        } else {
            // The interpolated vectors' ratio, held within a factor 2.
            (lb / la).clamp(0.5, 2.0)
        };
        upref_xf(ah, bh, s)
    }
}

/// An interpolated direction shorter than this fraction of the weighted
/// lengths it was summed from is where neighbouring influences cancel (for
/// example two style guides combed in opposite directions): its direction is
/// noise, so the segment borrows the nearest usable one.
pub const CANCELLATION: f64 = 0.1;

/// Warps curves bound to the rest scalp onto a posed scalp of the same
/// topology: `p_pose = x_pose + F_pose F_restᵀ (p − x_rest)` with each root's
/// frame from [`crate::interpolation::root_frame`] on either mesh.
pub fn warp_to_pose(
    rest: &crate::mesh::PolyMesh,
    posed: &crate::mesh::PolyMesh,
    roots: &crate::groom::RootBindings,
    curves: &crate::curves::CurveSet,
) -> Result<Vec<f32>, GroomError> {
    if rest.topology() != posed.topology() {
        return Err(GroomError::InvalidParameter {
            name: "posed scalp",
            value: posed.face_count() as f64,
            expected: "the rest scalp's topology (same faces, same vertex count)",
        });
    }
    if roots.len() != curves.len() {
        return Err(GroomError::LengthMismatch {
            what: "root bindings (one per curve)",
            expected: curves.len(),
            got: roots.len(),
        });
    }
    let mut out = Vec::with_capacity(curves.points().len());
    for c in 0..curves.len() {
        let (t, u, v) = (
            roots.triangle[c] as usize,
            roots.uv[2 * c] as f64,
            roots.uv[2 * c + 1] as f64,
        );
        let (fa, fb) = (
            crate::interpolation::root_frame(rest, t, u, v),
            crate::interpolation::root_frame(posed, t, u, v),
        );
        let (xa, xb) = (rest.triangle_point(t, u, v), posed.triangle_point(t, u, v));
        for i in 0..curves.curve_len(c) {
            let q = xb + fb.to_world(fa.to_local(curves.point(c, i) - xa));
            out.extend([q.x as f32, q.y as f32, q.z as f32]);
        }
    }
    Ok(out)
}

/// `out[j] += (Ω·ζ_j, W η_j, |W| ℓ_j)` for one influence, `Ω = or + i·oi`.
/// Channel 3 sums lengths with `|W|`: the size the interpolated vector would
/// have if no influence cancelled another (the cancellation test).
#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
#[inline(always)]
fn accumulate(out: &mut [Enc], src: &[Enc], or: f64, oi: f64, w: f64) {
    for (o, e) in out.iter_mut().zip(src) {
        o[0] += or * e[0] - oi * e[1];
        o[1] += or * e[1] + oi * e[0];
        o[2] += w * e[2];
        o[3] += w.abs() * e[3];
    }
}

/// The same with wasm `simd128`: two f64x2 lanes per segment. Identical
/// arithmetic to the scalar version (same products and sums, no FMA).
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
#[inline(always)]
fn accumulate(out: &mut [Enc], src: &[Enc], or: f64, oi: f64, w: f64) {
    use core::arch::wasm32::*;
    let vor = f64x2_splat(or);
    let voi = f64x2(-oi, oi);
    let vw = f64x2(w, w.abs());
    for (o, e) in out.iter_mut().zip(src) {
        let z = f64x2(e[0], e[1]);
        let zs = f64x2(e[1], e[0]);
        let h = f64x2(e[2], e[3]);
        let acc01 = f64x2(o[0], o[1]);
        let acc23 = f64x2(o[2], o[3]);
        let r01 = f64x2_add(acc01, f64x2_add(f64x2_mul(vor, z), f64x2_mul(voi, zs)));
        let r23 = f64x2_add(acc23, f64x2_mul(vw, h));
        o[0] = f64x2_extract_lane::<0>(r01);
        o[1] = f64x2_extract_lane::<1>(r01);
        o[2] = f64x2_extract_lane::<0>(r23);
        o[3] = f64x2_extract_lane::<1>(r23);
    }
}

/// Maps sim-guide segment `i` (of `nseg`) to interpolated segment
/// `j = min(J−1, ⌊u_i J⌋)` by normalised arc-length midpoint; identity when
/// the counts agree.
fn segment_map(nseg: usize, segs: usize, out: &mut Vec<usize>, pts: impl Iterator<Item = DVec3>) {
    out.clear();
    if nseg == segs {
        out.extend(0..segs);
        return;
    }
    let p: Vec<DVec3> = pts.collect();
    let lens: Vec<f64> = p.windows(2).map(|w| w[1].distance(w[0])).collect();
    let total: f64 = lens.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    let mut acc = 0.0;
    for l in &lens {
        let mid = (acc + 0.5 * l) / total;
        acc += l;
        out.push(((mid * segs as f64) as usize).min(segs - 1));
    }
}

#[cfg(test)]
mod nasty_tests;
#[cfg(test)]
mod protocol;
#[cfg(test)]
pub(crate) mod tests;
#[cfg(test)]
mod well_posed_tests;
