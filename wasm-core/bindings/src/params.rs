//! The typed values that cross the boundary in place of positional number
//! arrays: the camera a brush or a pick sees through, a brush step, the
//! solver's parameters, a pick request and its reply. Each has named fields
//! (getters and setters on the JS side) and is checked once, here, when it
//! is turned into the core's type.

use crate::seed_from;
use glam::{DMat4, DVec2, Mat4};
use tuft_core::brush::{Brush, BrushKind, ScreenView};
use tuft_core::pick::{PickHit, PickRequest, PickStats, PickView};
use tuft_core::sim::SimParams;
use wasm_bindgen::prelude::*;

/// A camera: world → clip (16 numbers, column-major as three.js stores
/// them) and the viewport's size in CSS pixels.
#[wasm_bindgen]
pub struct WasmView {
    view_proj: [f64; 16],
    width: f64,
    height: f64,
}

#[wasm_bindgen]
impl WasmView {
    #[wasm_bindgen(constructor)]
    pub fn new(view_proj: &[f64], width: f64, height: f64) -> Result<WasmView, JsError> {
        let m: [f64; 16] = view_proj.try_into().map_err(|_| {
            JsError::new(&format!(
                "view-projection matrix: {} values; expected 16 (column-major)",
                view_proj.len()
            ))
        })?;
        Ok(WasmView {
            view_proj: m,
            width,
            height,
        })
    }
}

impl WasmView {
    pub(crate) fn screen(&self) -> Result<ScreenView, JsError> {
        Ok(ScreenView {
            view_proj: DMat4::from_cols_array(&self.view_proj),
            width: self.width,
            height: self.height,
        })
    }
    pub(crate) fn pick(&self) -> PickView {
        PickView {
            view_proj: Mat4::from_cols_array(&self.view_proj.map(|x| x as f32)),
            width: self.width as f32,
            height: self.height as f32,
        }
    }
}

/// One brush step (see `tuft_core::brush::Brush`): pixels for positions and
/// the radius; the rest as the core documents them.
#[wasm_bindgen]
pub struct WasmBrush {
    kind: BrushKind,
    #[wasm_bindgen(js_name = centerX)]
    pub center_x: f64,
    #[wasm_bindgen(js_name = centerY)]
    pub center_y: f64,
    #[wasm_bindgen(js_name = deltaX)]
    pub delta_x: f64,
    #[wasm_bindgen(js_name = deltaY)]
    pub delta_y: f64,
    pub radius: f64,
    pub strength: f64,
    pub falloff: f64,
    pub bend: f64,
    #[wasm_bindgen(js_name = ignoreRadius)]
    pub ignore_radius: bool,
    pub symmetry: bool,
    #[wasm_bindgen(js_name = lieFlat)]
    pub lie_flat: bool,
    /// The stroke this step belongs to (an integer from 0 to 2^53).
    pub stroke: f64,
    /// A step of a stroke still being dragged (settled at its end: `settle`).
    pub drag: bool,
}

#[wasm_bindgen]
impl WasmBrush {
    /// A brush of `kind` (comb, grow, puff, smooth or rotate) with the core's defaults.
    #[wasm_bindgen(constructor)]
    pub fn new(kind: &str) -> Result<WasmBrush, JsError> {
        let kind = BrushKind::parse(kind).ok_or_else(|| {
            JsError::new(&format!(
                "brush '{kind}' is unknown; expected comb, grow, puff, smooth or rotate"
            ))
        })?;
        Ok(WasmBrush {
            kind,
            center_x: 0.0,
            center_y: 0.0,
            delta_x: 0.0,
            delta_y: 0.0,
            radius: 50.0,
            strength: 0.5,
            falloff: 0.5,
            bend: 0.0,
            ignore_radius: false,
            symmetry: false,
            lie_flat: false,
            drag: false,
            stroke: 0.0,
        })
    }
}

impl WasmBrush {
    pub(crate) fn brush(&self) -> Result<Brush, JsError> {
        Ok(Brush {
            kind: self.kind,
            center: DVec2::new(self.center_x, self.center_y),
            delta: DVec2::new(self.delta_x, self.delta_y),
            radius: self.radius,
            strength: self.strength,
            falloff: self.falloff,
            bend: self.bend,
            ignore_radius: self.ignore_radius,
            symmetry: self.symmetry,
            lie_flat: self.lie_flat,
            drag: self.drag,
            stroke: seed_from("brush stroke", self.stroke)?,
        })
    }
}

/// The strand solver's parameters per layer (see `tuft_core::sim::SimParams`),
/// starting at the core's defaults.
#[wasm_bindgen]
#[derive(Clone, Copy)]
pub struct WasmSimParams(pub(crate) SimParams);

#[wasm_bindgen]
impl WasmSimParams {
    #[wasm_bindgen(constructor)]
    pub fn new() -> WasmSimParams {
        WasmSimParams(SimParams::default())
    }
    /// Gravity (m/s², xyz).
    #[wasm_bindgen(js_name = setGravity)]
    pub fn set_gravity(&mut self, x: f32, y: f32, z: f32) {
        self.0.gravity = [x, y, z];
    }
    #[wasm_bindgen(setter)]
    pub fn set_damping(&mut self, v: f32) {
        self.0.damping = v;
    }
    #[wasm_bindgen(setter)]
    pub fn set_bend(&mut self, v: f32) {
        self.0.bend = v;
    }
    #[wasm_bindgen(setter)]
    pub fn set_shape(&mut self, v: f32) {
        self.0.shape = v;
    }
    #[wasm_bindgen(setter = ftlDamping)]
    pub fn set_ftl_damping(&mut self, v: f32) {
        self.0.ftl_damping = v;
    }
    #[wasm_bindgen(setter)]
    pub fn set_margin(&mut self, v: f32) {
        self.0.margin = v;
    }
}

impl Default for WasmSimParams {
    fn default() -> Self {
        Self::new()
    }
}

/// A pick: the cursor, the search radius (pixels) and what can be picked.
#[wasm_bindgen]
pub struct WasmPickRequest {
    pub x: f32,
    pub y: f32,
    pub radius: f32,
    #[wasm_bindgen(js_name = scalpOccludes)]
    pub scalp_occludes: bool,
    #[wasm_bindgen(js_name = pointsPerHair)]
    pub points_per_hair: u32,
    pickable: Vec<[bool; 3]>,
    hairs_drawn: Vec<u32>,
}

#[wasm_bindgen]
impl WasmPickRequest {
    #[wasm_bindgen(constructor)]
    pub fn new(x: f32, y: f32) -> WasmPickRequest {
        WasmPickRequest {
            x,
            y,
            radius: 8.0,
            scalp_occludes: true,
            points_per_hair: 16,
            pickable: Vec::new(),
            hairs_drawn: Vec::new(),
        }
    }
    /// Whether layer `layer`'s render hairs, sim guides and style guides can be picked.
    #[wasm_bindgen(js_name = setPickable)]
    pub fn set_pickable(
        &mut self,
        layer: usize,
        render_hairs: bool,
        sim_guides: bool,
        style_guides: bool,
    ) {
        if self.pickable.len() <= layer {
            self.pickable.resize(layer + 1, [false; 3]);
        }
        self.pickable[layer] = [render_hairs, sim_guides, style_guides];
    }
    /// Render hairs drawn per layer (the level of detail).
    #[wasm_bindgen(js_name = setHairsDrawn)]
    pub fn set_hairs_drawn(&mut self, drawn: &[u32]) {
        self.hairs_drawn = drawn.to_vec();
    }
}

impl WasmPickRequest {
    pub(crate) fn request(&self) -> PickRequest {
        PickRequest {
            x: self.x,
            y: self.y,
            radius: self.radius,
            scalp_occludes: self.scalp_occludes,
            pickable: self.pickable.clone(),
            hairs_drawn: self.hairs_drawn.clone(),
            points_per_hair: self.points_per_hair,
        }
    }
}

/// What a pick found (`hit` false: nothing) and the work it did.
#[wasm_bindgen]
pub struct WasmPickReply {
    hit: Option<PickHit>,
    stats: PickStats,
}

#[wasm_bindgen]
impl WasmPickReply {
    #[wasm_bindgen(getter)]
    pub fn hit(&self) -> bool {
        self.hit.is_some()
    }
    /// 0 render hair, 1 sim guide, 2 style guide.
    #[wasm_bindgen(getter)]
    pub fn kind(&self) -> u8 {
        self.hit.as_ref().map_or(0, |h| h.kind as u8)
    }
    #[wasm_bindgen(getter)]
    pub fn layer(&self) -> u32 {
        self.hit.as_ref().map_or(0, |h| h.layer)
    }
    #[wasm_bindgen(getter)]
    pub fn index(&self) -> u32 {
        self.hit.as_ref().map_or(0, |h| h.index)
    }
    #[wasm_bindgen(getter)]
    pub fn distance(&self) -> f32 {
        self.hit.as_ref().map_or(0.0, |h| h.distance)
    }
    #[wasm_bindgen(getter)]
    pub fn depth(&self) -> f32 {
        self.hit.as_ref().map_or(0.0, |h| h.depth)
    }
    #[wasm_bindgen(getter)]
    pub fn segments(&self) -> f64 {
        self.stats.segments as f64
    }
    #[wasm_bindgen(getter, js_name = hairChunks)]
    pub fn hair_chunks(&self) -> f64 {
        self.stats.hair_chunks as f64
    }
    #[wasm_bindgen(getter)]
    pub fn candidates(&self) -> f64 {
        self.stats.candidates as f64
    }
    #[wasm_bindgen(getter)]
    pub fn rays(&self) -> f64 {
        self.stats.rays as f64
    }
    #[wasm_bindgen(getter, js_name = searchedRadius)]
    pub fn searched_radius(&self) -> bool {
        self.stats.searched_radius
    }
}

impl WasmPickReply {
    pub(crate) fn new((hit, stats): (Option<PickHit>, PickStats)) -> Self {
        Self { hit, stats }
    }
}
