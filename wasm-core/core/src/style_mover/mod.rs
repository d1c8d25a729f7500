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
//! [`StyleMover::new`] prefactors once per style set; [`LayerMover::set_sculpt`]
//! updates only the sim roots a style guide influences; [`StyleMover::apply`]
//! writes into caller buffers. The kernel baselines (KB1–KB3) sit behind the
//! same interface ([`Method::Kernel`]).

use crate::error::GroomError;
use crate::groom::{Groom, Role};
use crate::interpolation::kernel::{KernelVariant, KernelWeights};
use crate::interpolation::{
    DomainReport, Frame, SurfaceInterpolation, SurfaceWeights, DEFAULT_INFLUENCES,
};
use crate::operators::Frames;
use crate::progress::Progress;
use crate::rotation::rotate_min_arc;
use faer::c64;
use glam::{DMat3, DVec3};

mod apply;
mod encode;
mod tracking;
mod upref;

use encode::*;
pub use tracking::warp_to_pose;
use upref::*;
pub use upref::{along_rest, resample, upref_rotation};

/// Whether layer `li` has a mover with the style guides `style`: a sim layer
/// with curves and at least one style guide.
fn sets_up(groom: &Groom, li: usize, style: &[u32]) -> bool {
    let layer = &groom.layers[li];
    layer.role == Role::Sim && !style.is_empty() && !layer.curves.is_empty()
}

/// Which part of `of` sets up each layer's mover for `style_sets` (see
/// [`crate::share::assign`]). The cost is sim guides × style guides, which the
/// Poisson solves and the weight rows grow with (the demo's layers: within
/// 3× of it per unit, where the layers' costs span 300×).
pub fn weight_owners(groom: &Groom, style_sets: &[Vec<u32>], of: usize) -> Vec<usize> {
    let costs: Vec<f64> = (0..groom.layers.len())
        .map(|li| match style_sets.get(li) {
            Some(s) if sets_up(groom, li, s) => {
                groom.layers[li].curves.len() as f64 * s.len() as f64
            }
            _ => 0.0,
        })
        .collect();
    crate::share::assign(&costs, of)
}

/// Part `share` of the mover's set-up for `style_sets` (the app's worker
/// pool): the surface weights of the layers [`weight_owners`] gives it, `None`
/// for the others (and for every layer of a kernel baseline, whose set-up is
/// cheap). [`StyleMover::with_weights`] takes the parts joined by layer.
pub fn weights_share(
    groom: &Groom,
    style_sets: &[Vec<u32>],
    options: &MoverOptions,
    share: crate::share::Share,
    progress: &mut dyn Progress,
) -> Result<Vec<Option<SurfaceWeights>>, GroomError> {
    let share = crate::share::Share::new(share.index, share.of)?;
    if style_sets.len() != groom.layers.len() {
        return Err(GroomError::LengthMismatch {
            what: "style-guide sets (one per layer)",
            expected: groom.layers.len(),
            got: style_sets.len(),
        });
    }
    let owner = weight_owners(groom, style_sets, share.of);
    let sets: Vec<Option<&[u32]>> = style_sets
        .iter()
        .enumerate()
        .map(|(li, s)| share.owns(&owner, li).then_some(s.as_slice()))
        .collect();
    weights_of(groom, &sets, options, progress)
}

/// The surface weights of the layers `sets` gives style guides for (`None`
/// for the others, for layers without a mover, and for every layer of a
/// kernel baseline): the same bits as [`StyleMover::new`] makes for them.
pub fn weights_of(
    groom: &Groom,
    sets: &[Option<&[u32]>],
    options: &MoverOptions,
    progress: &mut dyn Progress,
) -> Result<Vec<Option<SurfaceWeights>>, GroomError> {
    if sets.len() != groom.layers.len() {
        return Err(GroomError::LengthMismatch {
            what: "style-guide sets (one per layer)",
            expected: groom.layers.len(),
            got: sets.len(),
        });
    }
    let frames = Frames::of_polymesh(&groom.scalp);
    let mut out = Vec::with_capacity(groom.layers.len());
    for (li, style) in sets.iter().enumerate() {
        progress.report(
            "setting up the style mover",
            li as f32 / groom.layers.len() as f32,
        );
        out.push(match style {
            Some(style) if options.method == Method::Mover && sets_up(groom, li, style) => Some(
                SurfaceInterpolation::new(
                    &groom.scalp,
                    &frames,
                    &groom.layers[li].roots,
                    style,
                    options.max_influences,
                )?
                .into_weights(style),
            ),
            _ => None,
        });
    }
    progress.report("setting up the style mover", 1.0);
    Ok(out)
}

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
/// An encoded segment as the interpolation sums it: `f32` lanes
/// ([`encode::accumulate`]).
type Lane = [f32; 4];

/// Per-segment sculpt transform (post-simulation mode): rotation and scale in
/// the root frame.
#[derive(Clone, Copy, Debug, PartialEq)]
struct SegTransform {
    r: DMat3,
    s: f64,
}

#[allow(clippy::large_enum_variant)] // one per layer; boxing it cost the post-simulation frame ~15 % in wasm (measured)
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
    /// `rest_enc` and `sculpt_enc` as the interpolation reads them ([`Lane`]).
    rest_lanes: Vec<Lane>,
    sculpt_lanes: Vec<Lane>,
    /// Interpolated encodings at each sim root (`segs` each).
    rest_at_sim: Vec<Lane>,
    sculpt_at_sim: Vec<Lane>,
    /// Style guide → sim roots it influences.
    inverse: Vec<Vec<u32>>,
    /// Post-simulation sculpt transforms per style guide and segment.
    transforms: Vec<SegTransform>,
    /// Degenerate segments met by the last `apply`.
    pub degenerate_segments: std::cell::Cell<usize>,
    /// Post-simulation: the sim roots' frames on the posed scalp of the last
    /// tracked frame (`None`: the rest scalp).
    pose: Option<Vec<Frame>>,
    /// Post-simulation: whether the last tracked sim guides were a playback's
    /// frame (`post_frame`), not the rest (`at_rest`).
    on_frame: bool,
    /// Post-simulation: sim roots whose interpolated rest and sculpt were not
    /// refreshed by the last tracked frame because no sculpted style guide
    /// influences them (so they are the identity); refreshed on demand.
    stale: Vec<bool>,
    /// Sim roots whose interpolated sculpt a dragged stroke updated by
    /// differences ([`LayerMover::drag_sculpts`]) and [`LayerMover::settle`]
    /// has not yet refreshed in full.
    drifted: Vec<bool>,
    /// Brushing: each style guide's length when the current stroke first touched it.
    pub stroke: crate::brush::StrokeMemory,
}

/// The mover for every layer of a groom.
pub struct StyleMover {
    pub layers: Vec<Option<LayerMover>>,
    pub options: MoverOptions,
    /// The scalp as the floor of the brushes and of the mover's output
    /// (built the first time it is needed; shared with other movers of the
    /// same groom).
    floor: std::sync::Arc<crate::floor::LazyFloor>,
    /// Per layer: the floor's anchors (the rest sim guides at first; they
    /// hold for any style-guide set, the floor being the same scalp).
    anchors: Vec<crate::floor::Anchors>,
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
        let floor = std::sync::Arc::new(crate::floor::LazyFloor::for_groom(groom));
        Self::with_floor(groom, style_sets, options, floor, progress)
    }

    /// [`Self::new`] with `floor` as the scalp's floor: it must be `groom`'s
    /// ([`crate::floor::LazyFloor::serves`]; checked, a new one is made if not).
    pub fn with_floor(
        groom: &Groom,
        style_sets: &[Vec<u32>],
        options: MoverOptions,
        floor: std::sync::Arc<crate::floor::LazyFloor>,
        progress: &mut dyn Progress,
    ) -> Result<Self, GroomError> {
        Self::with_weights(groom, style_sets, options, floor, Vec::new(), progress)
    }

    /// [`Self::with_floor`] with some layers' surface weights made already
    /// (by [`weights_share`], in other workers): `given[l]`, where present,
    /// takes the place of layer `l`'s Poisson solves (the same bits; checked
    /// against the layer's style guides). Layers without given weights, and
    /// every layer of a kernel baseline, are set up here.
    pub fn with_weights(
        groom: &Groom,
        style_sets: &[Vec<u32>],
        options: MoverOptions,
        floor: std::sync::Arc<crate::floor::LazyFloor>,
        mut given: Vec<Option<SurfaceWeights>>,
        progress: &mut dyn Progress,
    ) -> Result<Self, GroomError> {
        let floor = if floor.serves(groom) {
            floor
        } else {
            std::sync::Arc::new(crate::floor::LazyFloor::for_groom(groom))
        };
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
            let made = given.get_mut(li).and_then(Option::take);
            layers.push(LayerMover::build(
                groom,
                li,
                &style_sets[li],
                &options,
                &frames,
                made,
            )?);
        }
        progress.report("setting up the style mover", 1.0);
        Ok(Self {
            layers,
            options,
            floor,
            anchors: groom
                .layers
                .iter()
                .map(|l| crate::floor::Anchors::new(l.curves.points()))
                .collect(),
        })
    }

    /// The surface weights of every layer this mover solved for, as
    /// [`Self::with_weights`] takes them: a mover of another mode (or one
    /// after a kernel baseline) on the same groom and style guides is made
    /// from them without the Poisson solves, the same bits. `None` for the
    /// layers of a kernel baseline and for layers without a mover.
    pub fn surface_weights(&self) -> Vec<Option<SurfaceWeights>> {
        (0..self.layers.len())
            .map(|l| self.layer_surface_weights(l))
            .collect()
    }

    /// Layer `l`'s part of [`Self::surface_weights`].
    pub fn layer_surface_weights(&self, l: usize) -> Option<SurfaceWeights> {
        match self.layers.get(l)? {
            Some(LayerMover {
                weights: Weights::Surface(s),
                style,
                ..
            }) => Some(SurfaceWeights {
                style: style.clone(),
                influences: s.influences.clone(),
                identity: s.identity.clone(),
                report: s.report.clone(),
            }),
            _ => None,
        }
    }

    /// Replaces the style guides of one layer (manual add and remove): only
    /// that layer is refactored; style guides kept from the old set keep
    /// their sculpts. Returns the layer's new style-guide list.
    pub fn set_style_guides(
        &mut self,
        groom: &Groom,
        layer: usize,
        style: Vec<u32>,
    ) -> Result<Vec<u32>, GroomError> {
        self.set_style_guides_with(groom, layer, style, None)
    }

    /// [`Self::set_style_guides`] with the layer's surface weights for the
    /// new set made already (`given`: the same bits as its Poisson solves,
    /// checked against the set), as [`Self::with_weights`] takes them.
    pub fn set_style_guides_with(
        &mut self,
        groom: &Groom,
        layer: usize,
        mut style: Vec<u32>,
        given: Option<SurfaceWeights>,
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
        let mut fresh = LayerMover::build(groom, layer, &style, &self.options, &frames, given)?;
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
        crate::brush::sculpt(groom, l, layer, guides, view, brush, Some(self.floor.get()))
    }

    /// The scalp as a floor (brushes and the mover's output).
    pub fn floor(&self) -> &crate::floor::Floor {
        self.floor.get()
    }

    /// The floor as shared with other movers of the same groom (built or not).
    pub fn shared_floor(&self) -> std::sync::Arc<crate::floor::LazyFloor> {
        self.floor.clone()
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
        let layer = self.layer(l)?;
        layer.apply_rows(offsets, current, out, rows)?;
        // On a post-simulation frame the rows are as styling the frame leaves them
        // (`post_frame`, which has no floor: the solver keeps the hair off its colliders, and the
        // rest scalp is not where a moved one is), so an edit on the frame and the frame styled
        // again are the same.
        if layer.on_frame {
            return Ok(crate::floor::FloorReport::default());
        }
        // The floor leaves a row the mover left where it was as it is (its
        // contract: where it was, or above), so until the floor is built,
        // rows that did not move do not build it: an unsculpted groom never
        // does. Once built, it takes every row (the same answer, no scan).
        if !self.floor.is_built() {
            let unmoved = |r: u32| {
                let (Some(&s), Some(&e)) = (offsets.get(r as usize), offsets.get(r as usize + 1))
                else {
                    return true;
                };
                let x = 3 * s as usize..3 * e as usize;
                x.end > current.len().min(out.len()) || out[x.clone()] == current[x]
            };
            if rows.iter().all(|&r| unmoved(r)) {
                return Ok(crate::floor::FloorReport::default());
            }
        }
        Ok(self
            .floor
            .get()
            .keep_rows_above(offsets, current, out, rows, self.anchors.get(l)))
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
        given: Option<SurfaceWeights>,
    ) -> Result<Option<Self>, GroomError> {
        let layer = &groom.layers[li];
        if !sets_up(groom, li, style) {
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
            Method::Mover => Weights::Surface(match given {
                Some(w) => {
                    SurfaceInterpolation::from_weights(&groom.scalp, &layer.roots, style, w)?
                }
                None => SurfaceInterpolation::new(
                    &groom.scalp,
                    frames,
                    &layer.roots,
                    style,
                    options.max_influences,
                )?,
            }),
            Method::Kernel(variant) => {
                let sim_frames = crate::interpolation::root_frames(&groom.scalp, &layer.roots);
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
        let rest_pts = rest_style_points(&layer.curves, style);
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
            rest_lanes: Vec::new(),
            sculpt_lanes: Vec::new(),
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
            on_frame: false,
            stale: vec![false; n],
            drifted: vec![false; n],
            stroke: Default::default(),
        };
        lm.build_inverse(n);
        lm.rest_enc = lm.encode_all(&lm.rest_pts);
        lm.sculpt_enc = unsculpted(&lm.rest_enc);
        lm.rest_lanes = lm.rest_enc.iter().map(encode::lane).collect();
        lm.sculpt_lanes = lm.sculpt_enc.iter().map(encode::lane).collect();
        lm.rest_at_sim = lm.interpolate_all(&lm.rest_lanes);
        lm.sculpt_at_sim = unsculpted(&lm.rest_at_sim);
        Ok(Some(lm))
    }
}

/// The sculpt encoding of an unsculpted rest encoding: the same vectors,
/// log length ratio 0.
fn unsculpted<T: Copy + Default>(rest: &[[T; 4]]) -> Vec<[T; 4]> {
    rest.iter()
        .map(|e| [e[0], e[1], e[2], T::default()])
        .collect()
}

/// The rest points of style guides `style` (sim-guide indices) of a layer
/// with sim guides `curves`, as a mover holds them before any sculpt: each
/// resampled to the layer's most points per curve, concatenated.
pub fn rest_style_points(curves: &crate::curves::CurveSet, style: &[u32]) -> Vec<DVec3> {
    let points = curves.max_points();
    let mut out = Vec::with_capacity(style.len() * points);
    for &s in style {
        out.extend(resample(&curve_points(curves, s as usize), points));
    }
    out
}

fn curve_points(c: &crate::curves::CurveSet, i: usize) -> Vec<DVec3> {
    (0..c.curve_len(i)).map(|k| c.point(i, k)).collect()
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

    pub fn sculpt(&self, g: usize) -> &[DVec3] {
        &self.sculpt_pts[g * self.points..(g + 1) * self.points]
    }
    pub fn rest(&self, g: usize) -> &[DVec3] {
        &self.rest_pts[g * self.points..(g + 1) * self.points]
    }
}

/// An interpolated direction shorter than this fraction of the weighted
/// lengths it was summed from is where neighbouring influences cancel (for
/// example two style guides combed in opposite directions): its direction is
/// noise, so the segment borrows the nearest usable one.
pub const CANCELLATION: f64 = 0.1;

#[cfg(test)]
mod drag_tests;
#[cfg(test)]
mod nasty_tests;
#[cfg(test)]
mod protocol;
#[cfg(test)]
pub(crate) mod share_tests;
#[cfg(test)]
pub(crate) mod tests;
#[cfg(test)]
mod well_posed_tests;
