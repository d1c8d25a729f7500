//! Read-only summaries that cross the boundary as typed structs (named
//! getters), in place of hand-written JSON: a layer, a document, a mesh,
//! a k-means result.

use crate::{err, seed_from, WasmGroom};
use tuft_core::{kmeans, PolyMesh};
use wasm_bindgen::prelude::*;

/// A layer as the app lists it (`color` and `renderDensity` only for a groom's layers).
#[wasm_bindgen(getter_with_clone)]
pub struct WasmLayerInfo {
    #[wasm_bindgen(readonly)]
    pub name: String,
    #[wasm_bindgen(readonly)]
    pub scope: String,
    #[wasm_bindgen(readonly)]
    pub role: String,
    #[wasm_bindgen(readonly)]
    pub curves: usize,
    #[wasm_bindgen(readonly)]
    pub points: usize,
    /// Display colour, linear RGB in [0, 1].
    #[wasm_bindgen(readonly)]
    pub color: Vec<f32>,
    /// The strands' tip colour where the file gives colours (`color` is then the root's).
    #[wasm_bindgen(readonly, js_name = tipColor)]
    pub tip_color: Option<Vec<f32>>,
    #[wasm_bindgen(readonly, js_name = renderDensity)]
    pub render_density: f64,
}

impl WasmLayerInfo {
    fn new(
        name: &str,
        scope: tuft_core::Scope,
        role: tuft_core::Role,
        curves: &tuft_core::CurveSet,
    ) -> Self {
        WasmLayerInfo {
            name: name.into(),
            scope: scope.name().into(),
            role: role.name().into(),
            curves: curves.len(),
            points: curves.point_count(),
            color: Vec::new(),
            tip_color: None,
            render_density: 0.0,
        }
    }
}

#[wasm_bindgen]
impl WasmGroom {
    /// Every layer's name, scope, role, counts, colour and render density.
    pub fn layers(&self) -> Vec<WasmLayerInfo> {
        self.groom()
            .layers
            .iter()
            .map(|l| WasmLayerInfo {
                color: l.color.to_vec(),
                tip_color: l.tip_color.map(|c| c.to_vec()),
                render_density: l.render_density as f64,
                ..WasmLayerInfo::new(&l.name, l.scope, l.role, &l.curves)
            })
            .collect()
    }
}

pub(crate) fn doc_layers(d: &tuft_core::io::Document) -> Vec<WasmLayerInfo> {
    d.layers
        .iter()
        .map(|l| WasmLayerInfo::new(&l.name, l.scope, l.role, &l.curves))
        .collect()
}

/// A valid polygon mesh's counts.
#[wasm_bindgen]
pub struct WasmMeshSummary {
    #[wasm_bindgen(readonly)]
    pub vertices: usize,
    #[wasm_bindgen(readonly)]
    pub faces: usize,
    #[wasm_bindgen(readonly)]
    pub triangles: usize,
    #[wasm_bindgen(readonly)]
    pub quads: usize,
    #[wasm_bindgen(readonly)]
    pub ngons: usize,
}

/// Validates a polygon mesh given as flat arrays; its counts, or an error naming the problem.
#[wasm_bindgen(js_name = meshSummary)]
pub fn mesh_summary(
    face_offsets: &[u32],
    face_vertices: &[u32],
    positions: &[f32],
) -> Result<WasmMeshSummary, JsError> {
    let m = PolyMesh::new(
        face_offsets.to_vec(),
        face_vertices.to_vec(),
        positions.to_vec(),
    )
    .map_err(err)?;
    let c = m.face_degree_counts();
    Ok(WasmMeshSummary {
        vertices: m.vertex_count(),
        faces: m.face_count(),
        triangles: c.triangles,
        quads: c.quads,
        ngons: c.ngons,
    })
}

/// A k-means result: the inertia, the Lloyd iterations and each point's cluster.
#[wasm_bindgen]
pub struct WasmKMeans {
    #[wasm_bindgen(readonly)]
    pub inertia: f64,
    #[wasm_bindgen(readonly)]
    pub iterations: usize,
    labels: Vec<u32>,
}

#[wasm_bindgen]
impl WasmKMeans {
    pub fn labels(&self) -> Vec<u32> {
        self.labels.clone()
    }
}

/// k-means (greedy k-means++ then Lloyd, scikit-learn's rules) on `n × dim` points, row-major.
#[wasm_bindgen(js_name = kmeans)]
pub fn kmeans_points(
    points: &[f64],
    dim: usize,
    k: usize,
    seed: f64,
) -> Result<WasmKMeans, JsError> {
    if dim == 0 || points.len() % dim != 0 || points.is_empty() {
        return Err(JsError::new(&format!(
            "k-means points: {} values do not form rows of {dim}",
            points.len()
        )));
    }
    if let Some(i) = points.iter().position(|x| !x.is_finite()) {
        return Err(JsError::new(&format!(
            "k-means points: value {i} is NaN or infinite"
        )));
    }
    let n = points.len() / dim;
    if k == 0 || k > n {
        return Err(JsError::new(&format!(
            "k-means: k = {k} must be between 1 and the {n} points"
        )));
    }
    let x = kmeans::Points::new(points.to_vec(), dim);
    let km = kmeans::kmeans(&x, k, seed_from("seed", seed)?);
    Ok(WasmKMeans {
        inertia: km.inertia,
        iterations: km.iterations,
        labels: km.labels,
    })
}
