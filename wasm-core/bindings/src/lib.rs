//! The only crate that knows wasm-bindgen. Each function converts its
//! arguments, calls `tuft-core`, and maps a core error to a JS `Error` whose
//! message names what is wrong. Nothing here panics across the boundary:
//! every fallible call returns `Result<_, JsError>`.
//!
//! Arrays cross as typed arrays: inputs are borrowed views of the caller's
//! typed arrays (`&[f32]`), outputs are one copy out of wasm memory into a
//! JS-owned typed array, which the worker then transfers without copying.

use params::{WasmBrush, WasmView};
use tuft_core::demo::{self, DemoParams};
use tuft_core::groom::Groom;
use tuft_core::interpolation::kernel::KernelVariant;
use tuft_core::render_hairs;
use tuft_core::style_mover::{Method, Mode, MoverOptions};
use tuft_core::styled::{GroomMover, StyledGroom};
use wasm_bindgen::prelude::*;

mod compare;
mod emotes;
mod files;
mod info;
mod params;
mod pick;
mod sim;
mod weights;

pub use weights::{WasmMoverWeights, WasmRegenerateShare};

pub(crate) fn err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

/// Converts a JS number to a seed: a non-negative integer up to 2^53.
pub(crate) fn seed_from(name: &str, x: f64) -> Result<u64, JsError> {
    if x.is_finite() && x >= 0.0 && x.fract() == 0.0 && x <= 9_007_199_254_740_992.0 {
        Ok(x as u64)
    } else {
        Err(JsError::new(&format!(
            "parameter '{name}' is {x}; expected an integer from 0 to 2^53"
        )))
    }
}

/// Forwards core progress to an optional JS callback `(stage, fraction)`.
pub(crate) struct JsProgress<'a>(Option<&'a js_sys::Function>);

impl tuft_core::Progress for JsProgress<'_> {
    fn report(&mut self, stage: &str, fraction: f32) {
        if let Some(f) = self.0 {
            // A throwing callback must not abort the work.
            let _ = f.call2(
                &JsValue::NULL,
                &JsValue::from_str(stage),
                &JsValue::from_f64(fraction as f64),
            );
        }
    }
}

/// Parses the mover's `method` ("mover", "kernel-world" (KB1),
/// "kernel-rotated" (KB2), "kernel-gated" (KB2 + normal gate),
/// "kernel-shape" (KB3)) and `mode` ("pre" or "post").
pub(crate) fn mover_options(method: &str, mode: &str) -> Result<MoverOptions, JsError> {
    let method = match method {
        "mover" => Method::Mover,
        "kernel" | "kernel-rotated" => Method::Kernel(KernelVariant::RotatedDelta { gate: false }),
        "kernel-world" => Method::Kernel(KernelVariant::WorldDelta),
        "kernel-gated" => Method::Kernel(KernelVariant::RotatedDelta { gate: true }),
        "kernel-shape" => Method::Kernel(KernelVariant::Shape),
        other => {
            return Err(JsError::new(&format!(
                "method '{other}' is unknown; expected mover, kernel, kernel-world, kernel-rotated, kernel-gated or kernel-shape"
            )))
        }
    };
    let mode = match mode {
        "pre" => Mode::Pre,
        "post" => Mode::Post,
        other => {
            return Err(JsError::new(&format!(
                "mode '{other}' is unknown; expected pre or post"
            )))
        }
    };
    Ok(MoverOptions {
        method,
        mode,
        ..MoverOptions::default()
    })
}

/// A split layer: the new groom (taken once) and where the curves went.
#[wasm_bindgen]
pub struct WasmLayerSplit {
    groom: Option<WasmGroom>,
    split: tuft_core::split::LayerSplit,
}

#[wasm_bindgen]
impl WasmLayerSplit {
    /// The split groom; `undefined` once taken.
    #[wasm_bindgen(js_name = takeGroom)]
    pub fn take_groom(&mut self) -> Option<WasmGroom> {
        self.groom.take()
    }
    #[wasm_bindgen(getter)]
    pub fn layer(&self) -> usize {
        self.split.layer
    }
    /// The split layer's curves that stay, in order.
    #[wasm_bindgen(getter)]
    pub fn kept(&self) -> Vec<u32> {
        self.split.kept.clone()
    }
    /// The curves now in the new layer, in order.
    #[wasm_bindgen(getter)]
    pub fn moved(&self) -> Vec<u32> {
        self.split.moved.clone()
    }
}

/// What a groom's memo of surface weights holds (`StyledGroom::memo`).
#[wasm_bindgen]
pub struct WasmWeightsMemo {
    held: (usize, usize),
    hits: usize,
}

#[wasm_bindgen]
impl WasmWeightsMemo {
    #[wasm_bindgen(getter)]
    pub fn bytes(&self) -> usize {
        self.held.0
    }
    /// Layers' weights kept.
    #[wasm_bindgen(getter)]
    pub fn layers(&self) -> usize {
        self.held.1
    }
    /// Set-ups of a layer it spared, since the groom was made.
    #[wasm_bindgen(getter)]
    pub fn hits(&self) -> usize {
        self.hits
    }
}

/// A connected part of the scalp holding roots of a layer.
#[wasm_bindgen]
pub struct WasmScalpPart(tuft_core::split::ScalpPart);

#[wasm_bindgen]
impl WasmScalpPart {
    #[wasm_bindgen(getter)]
    pub fn part(&self) -> u32 {
        self.0.part
    }
    /// The layer's curves rooted on it.
    #[wasm_bindgen(getter)]
    pub fn curves(&self) -> u32 {
        self.0.curves
    }
    #[wasm_bindgen(getter)]
    pub fn faces(&self) -> u32 {
        self.0.faces
    }
}

/// A groom living in wasm memory, with its style guides and its file's
/// animation (`tuft_core::styled::StyledGroom`).
#[wasm_bindgen]
pub struct WasmGroom {
    pub(crate) styled: StyledGroom,
}

impl WasmGroom {
    pub(crate) fn groom(&self) -> &Groom {
        &self.styled.groom
    }
}

/// Generates the built-in demo creature at `size` ∈ (0, 1] of production scale.
#[wasm_bindgen(js_name = demoGroom)]
pub fn demo_groom(
    size: f64,
    seed: f64,
    progress: Option<js_sys::Function>,
) -> Result<WasmGroom, JsError> {
    let params = DemoParams {
        size,
        seed: seed_from("seed", seed)?,
        ..DemoParams::default()
    };
    let groom = demo::generate(&params, &mut JsProgress(progress.as_ref())).map_err(err)?;
    Ok(WasmGroom {
        styled: StyledGroom::new(groom),
    })
}

#[wasm_bindgen]
impl WasmGroom {
    #[wasm_bindgen(js_name = layerCount)]
    pub fn layer_count(&self) -> usize {
        self.styled.groom.layers.len()
    }

    /// Renames a layer (not empty, not another layer's).
    #[wasm_bindgen(js_name = renameLayer)]
    pub fn rename_layer(&mut self, layer: usize, name: &str) -> Result<(), JsError> {
        self.styled.groom.rename_layer(layer, name).map_err(err)
    }
    /// Puts a layer under a scope: "head", "eye", "face" or "body".
    #[wasm_bindgen(js_name = setLayerScope)]
    pub fn set_layer_scope(&mut self, layer: usize, scope: &str) -> Result<(), JsError> {
        let s = tuft_core::Scope::parse(scope).ok_or_else(|| {
            JsError::new(&format!(
                "scope {scope:?} is unknown (head, eye, face or body)"
            ))
        })?;
        self.styled.groom.set_layer_scope(layer, s).map_err(err)
    }

    /// The groom with `curves` of sim layer `layer` moved to a new layer
    /// `name` right after it (its file style guides and animation follow).
    #[wasm_bindgen(js_name = splitLayer)]
    pub fn split_layer(
        &self,
        layer: usize,
        curves: &[u32],
        name: &str,
    ) -> Result<WasmLayerSplit, JsError> {
        let (styled, split) = self.styled.split_layer(layer, curves, name).map_err(err)?;
        Ok(WasmLayerSplit {
            groom: Some(WasmGroom { styled }),
            split,
        })
    }
    /// The connected scalp parts holding roots of `layer`.
    #[wasm_bindgen(js_name = layerParts)]
    pub fn layer_parts(&self, layer: usize) -> Result<Vec<WasmScalpPart>, JsError> {
        let parts = self.styled.groom.layer_parts(layer).map_err(err)?;
        Ok(parts.into_iter().map(WasmScalpPart).collect())
    }
    /// The curves of `layer` rooted on scalp part `part`.
    #[wasm_bindgen(js_name = curvesOnPart)]
    pub fn curves_on_part(&self, layer: usize, part: u32) -> Result<Vec<u32>, JsError> {
        self.styled.groom.curves_on_part(layer, part).map_err(err)
    }

    #[wasm_bindgen(js_name = scalpPositions)]
    pub fn scalp_positions(&self) -> Vec<f32> {
        self.styled.groom.scalp.positions().to_vec()
    }
    #[wasm_bindgen(js_name = scalpNormals)]
    pub fn scalp_normals(&self) -> Vec<f32> {
        self.styled.groom.scalp.vertex_normals_f32()
    }
    #[wasm_bindgen(js_name = scalpTriangles)]
    pub fn scalp_triangles(&self) -> Vec<u32> {
        self.styled.groom.scalp.triangle_indices()
    }
    #[wasm_bindgen(js_name = scalpFaceOffsets)]
    pub fn scalp_face_offsets(&self) -> Vec<u32> {
        self.styled.groom.scalp.topology().face_offsets().to_vec()
    }
    #[wasm_bindgen(js_name = scalpFaceVertices)]
    pub fn scalp_face_vertices(&self) -> Vec<u32> {
        self.styled.groom.scalp.topology().face_vertices().to_vec()
    }
    /// Per scalp vertex, the layer growing there (65535 = bare).
    #[wasm_bindgen(js_name = scalpRegions)]
    pub fn scalp_regions(&self) -> Vec<u16> {
        self.styled.groom.dominant_layer_per_vertex()
    }

    #[wasm_bindgen(js_name = layerPoints)]
    pub fn layer_points(&self, layer: usize) -> Result<Vec<f32>, JsError> {
        Ok(self
            .groom()
            .layer(layer)
            .map_err(err)?
            .curves
            .points()
            .to_vec())
    }
    #[wasm_bindgen(js_name = layerOffsets)]
    pub fn layer_offsets(&self, layer: usize) -> Result<Vec<u32>, JsError> {
        Ok(self
            .groom()
            .layer(layer)
            .map_err(err)?
            .curves
            .offsets()
            .to_vec())
    }
    #[wasm_bindgen(js_name = layerRootNormals)]
    pub fn layer_root_normals(&self, layer: usize) -> Result<Vec<f32>, JsError> {
        render_hairs::guide_root_normals(self.groom(), layer).map_err(err)
    }
    #[wasm_bindgen(js_name = layerRootDistances)]
    pub fn layer_root_distances(&self, layer: usize) -> Result<Vec<f32>, JsError> {
        Ok(self
            .styled
            .groom
            .layer(layer)
            .map_err(err)?
            .roots
            .distance
            .clone())
    }
    #[wasm_bindgen(js_name = layerDensity)]
    pub fn layer_density(&self, layer: usize) -> Result<Vec<f32>, JsError> {
        Ok(self.styled.groom.layer(layer).map_err(err)?.density.clone())
    }

    /// Picks style guides by k-means at `percent` of each layer's sim guides.
    #[wasm_bindgen(js_name = selectStyleGuides)]
    pub fn select_style_guides(&mut self, percent: f64, seed: f64) -> Result<(), JsError> {
        let seed = seed_from("seed", seed)?;
        self.styled.select_style_guides(percent, seed).map_err(err)
    }
    /// Indices (into the layer's sim guides) of the layer's style guides.
    #[wasm_bindgen(js_name = styleGuides)]
    pub fn style_guides(&self, layer: usize) -> Result<Vec<u32>, JsError> {
        Ok(self.styled.style_guides(layer).map_err(err)?.to_vec())
    }

    /// A layer's style guides at rest, as a new mover holds them (xyz,
    /// concatenated; empty without style guides): drawn before the mover is set up.
    #[wasm_bindgen(js_name = restStylePoints)]
    pub fn rest_style_points(&self, layer: usize) -> Result<Vec<f32>, JsError> {
        self.styled.rest_style_points(layer).map_err(err)
    }

    /// Prefactors the hair style mover for the current style guides.
    /// `method`: "mover", "kernel-world" (KB1), "kernel-rotated" (KB2),
    /// "kernel-gated" (KB2 + normal gate), "kernel-shape" (KB3);
    /// `mode`: "pre" or "post".
    #[wasm_bindgen(js_name = styleMover)]
    pub fn style_mover(
        &self,
        method: &str,
        mode: &str,
        progress: Option<js_sys::Function>,
    ) -> Result<WasmStyleMover, JsError> {
        let options = mover_options(method, mode)?;
        let inner = self
            .styled
            .mover(options, &mut JsProgress(progress.as_ref()))
            .map_err(err)?;
        Ok(WasmStyleMover { inner })
    }

    /// [`Self::style_mover`] with some layers' surface weights made already
    /// (by `moverWeightsShare` in other workers; the rest are set up here).
    #[wasm_bindgen(js_name = styleMoverWith)]
    pub fn style_mover_with(
        &self,
        method: &str,
        mode: &str,
        weights: WasmMoverWeights,
        progress: Option<js_sys::Function>,
    ) -> Result<WasmStyleMover, JsError> {
        let options = mover_options(method, mode)?;
        let inner = self
            .styled
            .mover_with(options, weights.inner, &mut JsProgress(progress.as_ref()))
            .map_err(err)?;
        Ok(WasmStyleMover { inner })
    }

    /// `styleMover`, reusing the surface weights `from` (a mover of this
    /// groom) solved for layers whose style guides are the same: a mode
    /// switch, or the mover again after a kernel baseline, without the
    /// Poisson solves (the same bits).
    #[wasm_bindgen(js_name = styleMoverFrom)]
    pub fn style_mover_from(
        &self,
        method: &str,
        mode: &str,
        from: &WasmStyleMover,
        progress: Option<js_sys::Function>,
    ) -> Result<WasmStyleMover, JsError> {
        let options = mover_options(method, mode)?;
        let inner = self
            .styled
            .mover_from(options, &from.inner, &mut JsProgress(progress.as_ref()))
            .map_err(err)?;
        Ok(WasmStyleMover { inner })
    }

    /// Part `index` of `of` of the mover's set-up for the current style
    /// guides and `method`: the surface weights of the layers it owns.
    #[wasm_bindgen(js_name = moverWeightsShare)]
    pub fn mover_weights_share(
        &self,
        method: &str,
        index: usize,
        of: usize,
        progress: Option<js_sys::Function>,
    ) -> Result<WasmMoverWeights, JsError> {
        let options = mover_options(method, "pre")?;
        let share = tuft_core::share::Share { index, of };
        let inner = self
            .styled
            .weights_share(&options, share, &mut JsProgress(progress.as_ref()))
            .map_err(err)?;
        Ok(WasmMoverWeights { inner })
    }

    /// Part `index` of `of` of a regenerate at `percent` % with `method`
    /// (the worker pool's): the style guides k-means picks on the layers the
    /// part owns and their mover's surface weights. This groom's own style
    /// guides do not change.
    #[wasm_bindgen(js_name = regenerateShare)]
    pub fn regenerate_share(
        &self,
        percent: f64,
        seed: f64,
        method: &str,
        index: usize,
        of: usize,
        progress: Option<js_sys::Function>,
    ) -> Result<WasmRegenerateShare, JsError> {
        let seed = seed_from("seed", seed)?;
        let options = mover_options(method, "pre")?;
        let share = tuft_core::share::Share { index, of };
        let r = self
            .styled
            .regenerate_share(
                percent,
                seed,
                &options,
                share,
                &mut JsProgress(progress.as_ref()),
            )
            .map_err(err)?;
        Ok(WasmRegenerateShare {
            style: r.style,
            weights: Some(WasmMoverWeights { inner: r.weights }),
        })
    }

    /// Sets the style guides of one layer (sim-guide indices, sorted and
    /// deduplicated) without a mover, e.g. to restore a saved session; build
    /// the mover afterwards.
    #[wasm_bindgen(js_name = setStyleGuides)]
    pub fn set_style_guides(&mut self, layer: usize, indices: &[u32]) -> Result<Vec<u32>, JsError> {
        self.styled.set_style_guides(layer, indices).map_err(err)
    }

    /// What the memo of surface weights the groom's movers share holds.
    #[wasm_bindgen(js_name = weightsMemo)]
    pub fn weights_memo(&self) -> WasmWeightsMemo {
        let memo = self.styled.memo();
        WasmWeightsMemo {
            held: memo.held(),
            hits: memo.hits(),
        }
    }

    /// Forgets the memo's weights (a benchmark's set-up solving again).
    #[wasm_bindgen(js_name = clearWeightsMemo)]
    pub fn clear_weights_memo(&self) {
        self.styled.memo().clear();
    }

    /// Manual add/remove: sets the style guides of one layer (sim-guide
    /// indices) and updates `mover` for that layer only, keeping the sculpts
    /// of style guides that stay. Returns the layer's new style-guide list.
    #[wasm_bindgen(js_name = setLayerStyleGuides)]
    pub fn set_layer_style_guides(
        &mut self,
        mover: &mut WasmStyleMover,
        layer: usize,
        indices: &[u32],
    ) -> Result<Vec<u32>, JsError> {
        self.styled
            .set_layer_style_guides(&mut mover.inner, layer, indices)
            .map_err(err)
    }

    /// One sculpting brush step on style guides `guides` (indices into the
    /// layer's style guides) of `layer`, seen through `view`. Stores the new
    /// sculpts in `mover` and moves the affected sim guides.
    #[wasm_bindgen(js_name = brushStep)]
    pub fn brush_step(
        &self,
        mover: &mut WasmStyleMover,
        layer: usize,
        guides: &[u32],
        view: &WasmView,
        brush: &WasmBrush,
    ) -> Result<WasmSculptStep, JsError> {
        let step = self
            .styled
            .brush_step(
                &mut mover.inner,
                layer,
                guides,
                &view.screen()?,
                &brush.brush()?,
            )
            .map_err(err)?;
        Ok(WasmSculptStep {
            style: step.style,
            rows: step.rows,
        })
    }

    /// Scatters about `count` render hairs and binds them to the sim guides.
    #[wasm_bindgen(js_name = renderHairs)]
    pub fn render_hairs(
        &self,
        count: f64,
        seed: f64,
        progress: Option<js_sys::Function>,
    ) -> Result<WasmRenderHairs, JsError> {
        let count = seed_from("count", count)?;
        let inner = render_hairs::build(
            self.groom(),
            count,
            seed_from("seed", seed)?,
            &mut JsProgress(progress.as_ref()),
        )
        .map_err(err)?;
        Ok(WasmRenderHairs { inner })
    }

    /// Part `index` of `of` of [`Self::render_hairs`]: the layers it owns, the others empty.
    #[wasm_bindgen(js_name = renderHairsShare)]
    pub fn render_hairs_share(
        &self,
        count: f64,
        seed: f64,
        index: usize,
        of: usize,
        progress: Option<js_sys::Function>,
    ) -> Result<WasmRenderHairs, JsError> {
        // `build_share` refuses a part outside its parts.
        let inner = render_hairs::build_share(
            self.groom(),
            seed_from("count", count)?,
            seed_from("seed", seed)?,
            tuft_core::share::Share { index, of },
            &mut JsProgress(progress.as_ref()),
        )
        .map_err(err)?;
        Ok(WasmRenderHairs { inner })
    }
}

/// Packed render-hair instance data (24 bytes per hair).
#[wasm_bindgen]
pub struct WasmRenderHairs {
    inner: render_hairs::RenderHairs,
}

#[wasm_bindgen]
impl WasmRenderHairs {
    #[wasm_bindgen(getter)]
    pub fn count(&self) -> usize {
        self.inner.len()
    }
    /// The most a render hair turns a guide's shape towards its own root normal (degrees).
    #[wasm_bindgen(getter, js_name = maxTurnDeg)]
    pub fn max_turn_deg(&self) -> f64 {
        tuft_core::MAX_TURN_DEG
    }
    /// Scattered roots with no guide facing their way (not drawn).
    #[wasm_bindgen(getter)]
    pub fn dropped(&self) -> usize {
        self.inner.dropped
    }
    #[wasm_bindgen(getter, js_name = bytesPerHair)]
    pub fn bytes_per_hair(&self) -> usize {
        render_hairs::BYTES_PER_HAIR
    }
    #[wasm_bindgen(js_name = layerStart)]
    pub fn layer_start(&self) -> Vec<u32> {
        self.inner.layer_start.clone()
    }
    pub fn triangle(&self) -> Vec<u32> {
        self.inner.triangle.clone()
    }
    pub fn uv(&self) -> Vec<u16> {
        self.inner.uv.clone()
    }
    pub fn guides(&self) -> Vec<u16> {
        self.inner.guides.clone()
    }
    pub fn weights(&self) -> Vec<u16> {
        self.inner.weights.clone()
    }
}

/// What one brush step changed.
#[wasm_bindgen]
pub struct WasmSculptStep {
    style: Vec<u32>,
    rows: Vec<u32>,
}

#[wasm_bindgen]
impl WasmSculptStep {
    /// Style guides whose sculpt changed (indices into the layer's style guides).
    #[wasm_bindgen(getter)]
    pub fn style(&self) -> Vec<u32> {
        self.style.clone()
    }
    /// Sim guides that moved.
    #[wasm_bindgen(getter)]
    pub fn rows(&self) -> Vec<u32> {
        self.rows.clone()
    }
}

/// A prefactored hair style mover over a groom's sim guides, with the sim
/// guides it applies to and its output (`tuft_core::styled::GroomMover`).
#[wasm_bindgen]
pub struct WasmStyleMover {
    pub(crate) inner: GroomMover,
}

#[wasm_bindgen]
impl WasmStyleMover {
    /// Builds the scalp's floor now, if no edit has yet (the mover builds it
    /// the first time a brush or a sculpt needs it): idle work after load.
    #[wasm_bindgen(js_name = prepareFloor)]
    pub fn prepare_floor(&self) {
        self.inner.mover.floor();
    }
    /// The surface weights of every layer this mover set up (none for a
    /// kernel baseline's layers): what `styleMoverWith` takes in another
    /// worker holding the same groom, instead of solving them again.
    #[wasm_bindgen(js_name = surfaceWeights)]
    pub fn surface_weights(&self) -> WasmMoverWeights {
        WasmMoverWeights {
            inner: self.inner.mover.surface_weights(),
        }
    }
    /// Style guides of a layer (0 for layers without).
    #[wasm_bindgen(js_name = styleCount)]
    pub fn style_count(&self, layer: usize) -> usize {
        self.inner.style_count(layer)
    }
    /// Rest points of style guide `g` of `layer` (xyz).
    #[wasm_bindgen(js_name = styleRest)]
    pub fn style_rest(&self, layer: usize, g: usize) -> Result<Vec<f32>, JsError> {
        self.inner.style_rest(layer, g).map_err(err)
    }
    /// Sets a style guide's sculpt; returns the sim guides it changes.
    #[wasm_bindgen(js_name = setSculpt)]
    pub fn set_sculpt(
        &mut self,
        layer: usize,
        g: usize,
        points: &[f32],
    ) -> Result<Vec<u32>, JsError> {
        let l = self.inner.mover.layer_mut(layer).map_err(err)?;
        l.set_sculpt(g, points).map_err(err)
    }
    /// Sets the sculpts of several style guides (points concatenated); returns
    /// the sim guides they change, each refreshed once.
    #[wasm_bindgen(js_name = setSculpts)]
    pub fn set_sculpts(
        &mut self,
        layer: usize,
        guides: &[u32],
        points: &[f32],
    ) -> Result<Vec<u32>, JsError> {
        let l = self.inner.mover.layer_mut(layer).map_err(err)?;
        l.set_sculpts(guides, points).map_err(err)
    }
    /// `setSculpts` for a step of a stroke still being dragged: the sim guides
    /// get only these style guides' change, exact after `settle`.
    #[wasm_bindgen(js_name = dragSculpts)]
    pub fn drag_sculpts(
        &mut self,
        layer: usize,
        guides: &[u32],
        points: &[f32],
    ) -> Result<Vec<u32>, JsError> {
        let l = self.inner.mover.layer_mut(layer).map_err(err)?;
        l.drag_sculpts(guides, points).map_err(err)
    }
    /// Sculpts every style guide of `layer` as `points` (a moved result in
    /// the layer's layout) has its source sim guide; returns the rows changed.
    #[wasm_bindgen(js_name = sculptFrom)]
    pub fn sculpt_from(&mut self, layer: usize, points: &[f32]) -> Result<Vec<u32>, JsError> {
        self.inner.sculpt_from(layer, points).map_err(err)
    }
    /// Moves all sim guides of `layer`; returns their points.
    pub fn apply(&mut self, layer: usize) -> Result<Vec<f32>, JsError> {
        Ok(self.inner.apply(layer).map_err(err)?.to_vec())
    }
    /// Back to the rest pose after a playback (see `GroomMover::at_rest`).
    #[wasm_bindgen(js_name = atRest)]
    pub fn at_rest(&mut self, groom: &WasmGroom) -> Result<(), JsError> {
        self.inner.at_rest(groom.groom()).map_err(err)
    }
    /// Moves only the given sim guides of `layer` (the rest keep their last result).
    #[wasm_bindgen(js_name = applyRows)]
    pub fn apply_rows(&mut self, layer: usize, rows: &[u32]) -> Result<(), JsError> {
        self.inner.apply_rows(layer, rows).map_err(err)
    }
    /// Ends a dragged stroke on `layer` (brush steps with `drag`): the sim
    /// guides it left off the exact interpolation are refreshed; returns
    /// those that changed by it, moved again.
    pub fn settle(&mut self, layer: usize) -> Result<Vec<u32>, JsError> {
        self.inner.settle(layer).map_err(err)
    }
    /// The last moved points of `layer`.
    pub fn moved(&self, layer: usize) -> Result<Vec<f32>, JsError> {
        Ok(self.inner.moved(layer).map_err(err)?.to_vec())
    }
    /// Sim-guide index of each style guide of `layer`.
    #[wasm_bindgen(js_name = styleSources)]
    pub fn style_sources(&self, layer: usize) -> Vec<u32> {
        self.inner.style_sources(layer)
    }
    /// Points per style guide of `layer` (0 without style guides).
    #[wasm_bindgen(js_name = pointsPerStyleGuide)]
    pub fn points_per_style_guide(&self, layer: usize) -> usize {
        self.inner.points_per_style_guide(layer)
    }
    /// Current sculpted points of style guides `guides` of `layer`, concatenated.
    pub fn sculpts(&self, layer: usize, guides: &[u32]) -> Result<Vec<f32>, JsError> {
        self.inner.sculpts(layer, guides).map_err(err)
    }
    /// Last moved points of sim guides `rows` of `layer`, concatenated in row order.
    #[wasm_bindgen(js_name = movedRows)]
    pub fn moved_rows(&self, layer: usize, rows: &[u32]) -> Result<Vec<f32>, JsError> {
        self.inner.moved_rows(layer, rows).map_err(err)
    }
    /// Resets every sculpt of `layer` to the rest shape.
    #[wasm_bindgen(js_name = resetSculpt)]
    pub fn reset_sculpt(&mut self, layer: usize) -> Result<(), JsError> {
        self.inner.reset_sculpt(layer).map_err(err)
    }
}
