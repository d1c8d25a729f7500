//! Picking bindings: a thin layer over `tuft_core::pick`.
use crate::params::{WasmPickReply, WasmPickRequest, WasmView};
use crate::{err, WasmGroom};
use tuft_core::pick::PickScene;
use tuft_core::render_hairs::RenderHairs;
use wasm_bindgen::prelude::*;

/// What the viewport draws, for picking the curve under the cursor on the
/// CPU (see `tuft_core::pick`).
#[wasm_bindgen]
pub struct WasmPickScene {
    inner: PickScene,
}

#[wasm_bindgen]
impl WasmGroom {
    /// A pick scene for this groom at rest with its render hairs (the arrays
    /// `renderHairs` returned: layer starts, triangles, uv, guides, weights).
    #[wasm_bindgen(js_name = pickScene)]
    pub fn pick_scene(
        &self,
        layer_start: Vec<u32>,
        triangle: Vec<u32>,
        uv: Vec<u16>,
        guides: Vec<u16>,
        weights: Vec<u16>,
    ) -> Result<WasmPickScene, JsError> {
        let n = triangle.len();
        for (what, len, per) in [
            ("uv", uv.len(), 2),
            ("guides", guides.len(), 4),
            ("weights", weights.len(), 4),
        ] {
            if len != per * n {
                return Err(JsError::new(&format!(
                    "render hairs: {what} has {len} values; expected {} ({per} per hair)",
                    per * n
                )));
            }
        }
        let hairs = RenderHairs {
            layer_start,
            triangle,
            uv,
            guides,
            weights,
            dropped: 0,
        };
        Ok(WasmPickScene {
            inner: PickScene::new(self.groom(), &hairs).map_err(err)?,
        })
    }
}

#[wasm_bindgen]
impl WasmPickScene {
    /// Every sim-guide point of a layer, as drawn.
    #[wasm_bindgen(js_name = setPoints)]
    pub fn set_points(&mut self, layer: usize, points: &[f32]) -> Result<(), JsError> {
        self.inner.set_points(layer, points).map_err(err)
    }
    /// Some sim guides of a layer: rows and their points, concatenated.
    #[wasm_bindgen(js_name = setRows)]
    pub fn set_rows(&mut self, layer: usize, rows: &[u32], points: &[f32]) -> Result<(), JsError> {
        self.inner.set_rows(layer, rows, points).map_err(err)
    }
    /// Root normals of a layer's sim guides (xyz each).
    #[wasm_bindgen(js_name = setRootNormals)]
    pub fn set_root_normals(&mut self, layer: usize, normals: &[f32]) -> Result<(), JsError> {
        self.inner.set_root_normals(layer, normals).map_err(err)
    }
    /// A layer's style guides as drawn, in list order.
    #[wasm_bindgen(js_name = setStyle)]
    pub fn set_style(&mut self, layer: usize, count: usize, points: &[f32]) -> Result<(), JsError> {
        self.inner.set_style(layer, count, points).map_err(err)
    }
    /// The scalp as drawn: positions and vertex normals.
    #[wasm_bindgen(js_name = setScalp)]
    pub fn set_scalp(&mut self, positions: &[f32], normals: &[f32]) -> Result<(), JsError> {
        self.inner.set_scalp(positions, normals).map_err(err)
    }
    /// Refits every box now (for render hairs of `points_per_hair` points),
    /// so the next pick does not.
    pub fn prepare(&mut self, points_per_hair: u32) -> Result<(), JsError> {
        self.inner.prepare(points_per_hair).map_err(err)
    }
    /// The curve under the cursor, seen through `view`.
    pub fn pick(
        &mut self,
        view: &WasmView,
        request: &WasmPickRequest,
    ) -> Result<WasmPickReply, JsError> {
        let r = self
            .inner
            .pick(&view.pick(), &request.request())
            .map_err(err)?;
        Ok(WasmPickReply::new(r))
    }
    /// The same pick by a scan of every drawn segment (the reference).
    #[wasm_bindgen(js_name = pickScan)]
    pub fn pick_scan(
        &mut self,
        view: &WasmView,
        request: &WasmPickRequest,
    ) -> Result<WasmPickReply, JsError> {
        let r = self
            .inner
            .pick_scan(&view.pick(), &request.request())
            .map_err(err)?;
        Ok(WasmPickReply::new(r))
    }
}
