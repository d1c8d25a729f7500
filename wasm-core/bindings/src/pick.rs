//! Picking bindings: a thin layer over `tuft_core::pick`.
use crate::{err, WasmGroom};
use glam::Mat4;
use tuft_core::pick::{PickRequest, PickScene, PickView};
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
            inner: PickScene::new(&self.inner, &hairs).map_err(err)?,
        })
    }
}

fn request(
    x: f32,
    y: f32,
    radius: f32,
    scalp_occludes: bool,
    pickable: &[u8],
    hairs_drawn: &[u32],
    points_per_hair: u32,
) -> Result<PickRequest, JsError> {
    if pickable.len() % 3 != 0 {
        return Err(JsError::new(&format!(
            "pickable flags: {} values; expected 3 per layer (render hairs, sim guides, style guides)",
            pickable.len()
        )));
    }
    Ok(PickRequest {
        x,
        y,
        radius,
        scalp_occludes,
        pickable: pickable
            .chunks_exact(3)
            .map(|f| [f[0] != 0, f[1] != 0, f[2] != 0])
            .collect(),
        hairs_drawn: hairs_drawn.to_vec(),
        points_per_hair,
    })
}

fn view(view_proj: &[f32], width: f32, height: f32) -> Result<PickView, JsError> {
    if view_proj.len() != 16 {
        return Err(JsError::new(&format!(
            "view-projection matrix: {} values; expected 16 (column-major)",
            view_proj.len()
        )));
    }
    Ok(PickView {
        view_proj: Mat4::from_cols_slice(view_proj),
        width,
        height,
    })
}

/// `[kind, layer, index, distance, depth]` (or empty for no hit), then
/// `[segments, hairChunks, candidates, rays, searchedRadius]`.
fn reply(r: (Option<tuft_core::pick::PickHit>, tuft_core::pick::PickStats)) -> Vec<f64> {
    let (hit, s) = r;
    let mut out = match hit {
        Some(h) => vec![
            h.kind as u8 as f64,
            h.layer as f64,
            h.index as f64,
            h.distance as f64,
            h.depth as f64,
        ],
        None => vec![-1.0, 0.0, 0.0, 0.0, 0.0],
    };
    out.extend([
        s.segments as f64,
        s.hair_chunks as f64,
        s.candidates as f64,
        s.rays as f64,
        s.searched_radius as u8 as f64,
    ]);
    out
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
    /// The curve under the cursor (see `reply` for the layout).
    #[allow(clippy::too_many_arguments)]
    pub fn pick(
        &mut self,
        view_proj: &[f32],
        width: f32,
        height: f32,
        x: f32,
        y: f32,
        radius: f32,
        scalp_occludes: bool,
        pickable: &[u8],
        hairs_drawn: &[u32],
        points_per_hair: u32,
    ) -> Result<Vec<f64>, JsError> {
        self.run(
            false,
            view_proj,
            width,
            height,
            x,
            y,
            radius,
            scalp_occludes,
            pickable,
            hairs_drawn,
            points_per_hair,
        )
    }
    /// The same pick by a scan of every drawn segment (the reference).
    #[allow(clippy::too_many_arguments)]
    #[wasm_bindgen(js_name = pickScan)]
    pub fn pick_scan(
        &mut self,
        view_proj: &[f32],
        width: f32,
        height: f32,
        x: f32,
        y: f32,
        radius: f32,
        scalp_occludes: bool,
        pickable: &[u8],
        hairs_drawn: &[u32],
        points_per_hair: u32,
    ) -> Result<Vec<f64>, JsError> {
        self.run(
            true,
            view_proj,
            width,
            height,
            x,
            y,
            radius,
            scalp_occludes,
            pickable,
            hairs_drawn,
            points_per_hair,
        )
    }
}

impl WasmPickScene {
    #[allow(clippy::too_many_arguments)]
    fn run(
        &mut self,
        scan: bool,
        view_proj: &[f32],
        width: f32,
        height: f32,
        x: f32,
        y: f32,
        radius: f32,
        scalp_occludes: bool,
        pickable: &[u8],
        hairs_drawn: &[u32],
        points_per_hair: u32,
    ) -> Result<Vec<f64>, JsError> {
        let v = view(view_proj, width, height)?;
        let r = request(
            x,
            y,
            radius,
            scalp_occludes,
            pickable,
            hairs_drawn,
            points_per_hair,
        )?;
        let out = if scan {
            self.inner.pick_scan(&v, &r)
        } else {
            self.inner.pick(&v, &r)
        };
        Ok(reply(out.map_err(err)?))
    }
}
