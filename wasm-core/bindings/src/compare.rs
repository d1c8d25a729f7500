//! A/B comparison of two states of a groom's sim guides: a thin wrapper over
//! `tuft_core::compare`.

use crate::err;
use tuft_core::compare::Comparison;
use wasm_bindgen::prelude::*;

/// The figures of a comparison (see `tuft_core::compare` for their definitions).
#[wasm_bindgen]
pub struct WasmCompareFigures {
    #[wasm_bindgen(readonly, js_name = maxDisplacement)]
    pub max_displacement: f64,
    #[wasm_bindgen(readonly, js_name = meanDisplacement)]
    pub mean_displacement: f64,
    #[wasm_bindgen(readonly, js_name = p95Displacement)]
    pub p95_displacement: f64,
    #[wasm_bindgen(readonly, js_name = lengthChangeMax)]
    pub length_change_max: f64,
    #[wasm_bindgen(readonly, js_name = guidesMoved)]
    pub guides_moved: usize,
    #[wasm_bindgen(readonly)]
    pub guides: usize,
}

/// Two states of one groom's sim guides, compared layer by layer.
#[wasm_bindgen]
#[derive(Default)]
pub struct WasmComparison(Comparison);

#[wasm_bindgen]
impl WasmComparison {
    #[wasm_bindgen(constructor)]
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds groom layer `layer`: its curves (`offsets`) in states `a` and
    /// `b`. Returns each guide's displacement (scene units).
    #[wasm_bindgen(js_name = addLayer)]
    pub fn add_layer(
        &mut self,
        layer: usize,
        a: &[f32],
        b: &[f32],
        offsets: &[u32],
    ) -> Result<Vec<f32>, JsError> {
        let d = self.0.add_layer(layer, a, b, offsets).map_err(err)?;
        Ok(d.iter().map(|g| g.displacement as f32).collect())
    }

    pub fn figures(&self) -> WasmCompareFigures {
        let f = self.0.figures();
        WasmCompareFigures {
            max_displacement: f.max_displacement,
            mean_displacement: f.mean_displacement,
            p95_displacement: f.p95_displacement,
            length_change_max: f.length_change_max,
            guides_moved: f.guides_moved,
            guides: f.guides,
        }
    }

    /// The `k` guides that moved most: (layer, guide, displacement) triples, largest first.
    pub fn largest(&self, k: usize) -> Vec<f64> {
        self.0
            .largest(k)
            .iter()
            .flat_map(|r| [r.layer as f64, r.guide as f64, r.displacement])
            .collect()
    }

    /// The difference map per scalp vertex (`positions` xyz, `regions` the
    /// layer growing at each; NaN where bare).
    #[wasm_bindgen(js_name = scalpMap)]
    pub fn scalp_map(&self, positions: &[f32], regions: &[u16]) -> Vec<f32> {
        self.0.scalp_map(positions, regions)
    }
}
