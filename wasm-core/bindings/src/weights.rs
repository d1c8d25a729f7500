//! Bindings for the mover's set-up shared by a worker pool: surface weights
//! made in one worker and set in another, and a regenerate's parts
//! (`tuft_core::styled::StyledGroom::weights_share`, `regenerate_share`).
//! Typed arrays out and in, then the core.

use tuft_core::interpolation::{c64, DomainReport, Influences, SurfaceWeights};
use wasm_bindgen::prelude::*;

/// One part of a regenerate: the style guides of the layers it picked, and
/// their weights (taken once, for `styleMoverWith`).
#[wasm_bindgen]
pub struct WasmRegenerateShare {
    pub(crate) style: Vec<Option<Vec<u32>>>,
    pub(crate) weights: Option<WasmMoverWeights>,
}

#[wasm_bindgen]
impl WasmRegenerateShare {
    /// The layers whose style guides this part picked.
    pub fn layers(&self) -> Vec<u32> {
        (0..self.style.len() as u32)
            .filter(|&l| self.style[l as usize].is_some())
            .collect()
    }
    /// The style guides the part picked on `layer` (sim-guide indices, sorted).
    #[wasm_bindgen(js_name = styleGuides)]
    pub fn style_guides(&self, layer: usize) -> Result<Vec<u32>, JsError> {
        self.style
            .get(layer)
            .and_then(Option::clone)
            .ok_or_else(|| {
                JsError::new(&format!(
                    "this part picked no style guides on layer {layer}"
                ))
            })
    }
    /// The part's mover weights (once: they are moved out).
    #[wasm_bindgen(js_name = takeWeights)]
    pub fn take_weights(&mut self) -> Result<WasmMoverWeights, JsError> {
        self.weights
            .take()
            .ok_or_else(|| JsError::new("this part's mover weights were taken already"))
    }
}

/// Some layers' surface weights (`tuft_core::interpolation::SurfaceWeights`):
/// made by `moverWeightsShare` in one worker, read out as typed arrays, and
/// set again in the worker that sculpts, for `styleMoverWith`.
#[wasm_bindgen]
pub struct WasmMoverWeights {
    pub(crate) inner: Vec<Option<SurfaceWeights>>,
}

#[wasm_bindgen]
impl WasmMoverWeights {
    /// No weights yet, for a groom of `layers` layers.
    #[wasm_bindgen(constructor)]
    pub fn new(layers: usize) -> WasmMoverWeights {
        WasmMoverWeights {
            inner: vec![None; layers],
        }
    }
    /// The layers that have weights here.
    pub fn layers(&self) -> Vec<u32> {
        (0..self.inner.len() as u32)
            .filter(|&l| self.inner[l as usize].is_some())
            .collect()
    }
    fn at(&self, layer: usize) -> Result<&SurfaceWeights, JsError> {
        self.inner
            .get(layer)
            .and_then(Option::as_ref)
            .ok_or_else(|| JsError::new(&format!("no mover weights for layer {layer}")))
    }
    /// The style guides (sim-guide indices) the layer's weights were made for.
    pub fn style(&self, layer: usize) -> Result<Vec<u32>, JsError> {
        Ok(self.at(layer)?.style.clone())
    }
    /// Row offsets over the sim roots (sim roots + 1).
    pub fn offsets(&self, layer: usize) -> Result<Vec<u32>, JsError> {
        Ok(self.at(layer)?.influences.offsets.clone())
    }
    /// Each influence's style guide (an index into `style`).
    pub fn indices(&self, layer: usize) -> Result<Vec<u32>, JsError> {
        Ok(self.at(layer)?.influences.style.clone())
    }
    /// Each influence's real weight.
    pub fn real(&self, layer: usize) -> Result<Vec<f64>, JsError> {
        Ok(self.at(layer)?.influences.w.clone())
    }
    /// Each influence's complex weight (re, im).
    pub fn complex(&self, layer: usize) -> Result<Vec<f64>, JsError> {
        let w = self.at(layer)?;
        Ok(w.influences
            .omega
            .iter()
            .flat_map(|c| [c.re, c.im])
            .collect())
    }
    /// 1 for each sim root without any influence.
    pub fn identity(&self, layer: usize) -> Result<Vec<u8>, JsError> {
        Ok(self.at(layer)?.identity.iter().map(|&b| b as u8).collect())
    }
    /// The domain's report: vertices, faces, inserted vertices, edge splits,
    /// merged duplicates, identity roots.
    pub fn report(&self, layer: usize) -> Result<Vec<f64>, JsError> {
        let r = &self.at(layer)?.report;
        Ok([
            r.vertices,
            r.faces,
            r.inserted_vertices,
            r.edge_splits,
            r.merged_duplicates,
            r.identity_roots,
        ]
        .map(|x| x as f64)
        .to_vec())
    }
    /// Sets a layer's weights from the arrays above (checked against the
    /// layer when the mover is made).
    #[allow(clippy::too_many_arguments)]
    pub fn set(
        &mut self,
        layer: usize,
        style: Vec<u32>,
        offsets: Vec<u32>,
        indices: Vec<u32>,
        real: Vec<f64>,
        complex: &[f64],
        identity: &[u8],
        report: &[f64],
    ) -> Result<(), JsError> {
        let layers = self.inner.len();
        let slot = self.inner.get_mut(layer).ok_or_else(|| {
            JsError::new(&format!(
                "layer {layer} does not exist (the weights are for {layers} layers)"
            ))
        })?;
        if complex.len() % 2 != 0 || report.len() != 6 {
            return Err(JsError::new(&format!(
                "mover weights: complex weights come in (re, im) pairs and the report has 6 figures (got {} and {})",
                complex.len(),
                report.len()
            )));
        }
        let count = |x: f64| {
            if x.is_finite() && x >= 0.0 {
                x as usize
            } else {
                0
            }
        };
        *slot = Some(SurfaceWeights {
            style,
            influences: Influences {
                offsets,
                style: indices,
                w: real,
                omega: complex
                    .chunks_exact(2)
                    .map(|p| c64::new(p[0], p[1]))
                    .collect(),
            },
            identity: identity.iter().map(|&b| b != 0).collect(),
            report: DomainReport {
                vertices: count(report[0]),
                faces: count(report[1]),
                inserted_vertices: count(report[2]),
                edge_splits: count(report[3]),
                merged_duplicates: count(report[4]),
                identity_roots: count(report[5]),
            },
        });
        Ok(())
    }
}
