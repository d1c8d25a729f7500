//! The only crate that knows wasm-bindgen. Each function converts its
//! arguments, calls `tuft-core`, and maps a core error to a JS `Error` whose
//! message names what is wrong. Nothing here panics across the boundary:
//! every fallible call returns `Result<_, JsError>`.
//!
//! Arrays cross as typed arrays: inputs are borrowed views of the caller's
//! typed arrays (`&[f32]`), outputs are one copy out of wasm memory into a
//! JS-owned typed array, which the worker then transfers without copying.

use glam::{DMat4, DVec2};
use tuft_core::brush::{Brush, BrushKind, ScreenView};
use tuft_core::demo::{self, DemoParams};
use tuft_core::groom::Groom;
use tuft_core::interpolation::kernel::KernelVariant;
use tuft_core::style_mover::{Method, Mode, MoverOptions, StyleMover};
use tuft_core::{kmeans, render_hairs, PolyMesh};
use wasm_bindgen::prelude::*;

mod files;
mod pick;
mod sim;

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

pub(crate) fn json_str(s: &str) -> String {
    let mut o = String::with_capacity(s.len() + 2);
    o.push('"');
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            c if (c as u32) < 0x20 => o.push_str(&format!("\\u{:04x}", c as u32)),
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

/// Validates a polygon mesh given as flat arrays; returns a JSON summary
/// `{vertices, faces, triangles, quads, ngons}` or throws naming the problem.
#[wasm_bindgen(js_name = meshSummary)]
pub fn mesh_summary(
    face_offsets: &[u32],
    face_vertices: &[u32],
    positions: &[f32],
) -> Result<String, JsError> {
    let m = PolyMesh::new(
        face_offsets.to_vec(),
        face_vertices.to_vec(),
        positions.to_vec(),
    )
    .map_err(err)?;
    let c = m.face_degree_counts();
    Ok(format!(
        "{{\"vertices\":{},\"faces\":{},\"triangles\":{},\"quads\":{},\"ngons\":{}}}",
        m.vertex_count(),
        m.face_count(),
        c.triangles,
        c.quads,
        c.ngons
    ))
}

/// k-means (greedy k-means++ then Lloyd, scikit-learn's rules) on `n × dim`
/// points, row-major. Returns `[inertia, iterations, label_0, label_1, …]`.
#[wasm_bindgen(js_name = kmeans)]
pub fn kmeans_points(points: &[f64], dim: usize, k: usize, seed: f64) -> Result<Vec<f64>, JsError> {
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
    let mut out = vec![km.inertia, km.iterations as f64];
    out.extend(km.labels.iter().map(|&l| l as f64));
    Ok(out)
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

/// A groom living in wasm memory.
#[wasm_bindgen]
pub struct WasmGroom {
    pub(crate) inner: Groom,
    pub(crate) style_guides: Vec<Vec<u32>>,
    /// A file's animation (time-sampled scalp and curves); empty when still.
    pub(crate) animation: tuft_core::io::document::GroomAnimation,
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
    let inner = demo::generate(&params, &mut JsProgress(progress.as_ref())).map_err(err)?;
    let style_guides = vec![Vec::new(); inner.layers.len()];
    Ok(WasmGroom {
        inner,
        style_guides,
        animation: Default::default(),
    })
}

#[wasm_bindgen]
impl WasmGroom {
    #[wasm_bindgen(js_name = layerCount)]
    pub fn layer_count(&self) -> usize {
        self.inner.layers.len()
    }

    /// JSON array of `{name, scope, role, curves, points, color, renderDensity}`.
    #[wasm_bindgen(js_name = layersJson)]
    pub fn layers_json(&self) -> String {
        let items: Vec<String> = self
            .inner
            .layers
            .iter()
            .map(|l| {
                format!(
                    "{{\"name\":{},\"scope\":\"{}\",\"role\":\"{}\",\"curves\":{},\"points\":{},\"color\":[{},{},{}],\"renderDensity\":{}}}",
                    json_str(&l.name),
                    l.scope.name(),
                    l.role.name(),
                    l.curves.len(),
                    l.curves.point_count(),
                    l.color[0],
                    l.color[1],
                    l.color[2],
                    l.render_density
                )
            })
            .collect();
        format!("[{}]", items.join(","))
    }

    /// Renames a layer (not empty, not another layer's).
    #[wasm_bindgen(js_name = renameLayer)]
    pub fn rename_layer(&mut self, layer: usize, name: &str) -> Result<(), JsError> {
        self.inner.rename_layer(layer, name).map_err(err)
    }
    /// Puts a layer under a scope: "head", "eye", "face" or "body".
    #[wasm_bindgen(js_name = setLayerScope)]
    pub fn set_layer_scope(&mut self, layer: usize, scope: &str) -> Result<(), JsError> {
        let s = tuft_core::Scope::parse(scope).ok_or_else(|| {
            JsError::new(&format!(
                "scope {scope:?} is unknown (head, eye, face or body)"
            ))
        })?;
        self.inner.set_layer_scope(layer, s).map_err(err)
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
        let (inner, split) = self.inner.split_layer(layer, curves, name).map_err(err)?;
        let offsets = self.inner.layers[layer].curves.offsets();
        let groom = WasmGroom {
            inner,
            style_guides: split.split_lists(&self.style_guides),
            animation: self.animation.split(&split, offsets),
        };
        Ok(WasmLayerSplit {
            groom: Some(groom),
            split,
        })
    }
    /// The connected scalp parts holding roots of `layer`.
    #[wasm_bindgen(js_name = layerParts)]
    pub fn layer_parts(&self, layer: usize) -> Result<Vec<WasmScalpPart>, JsError> {
        let parts = self.inner.layer_parts(layer).map_err(err)?;
        Ok(parts.into_iter().map(WasmScalpPart).collect())
    }
    /// The curves of `layer` rooted on scalp part `part`.
    #[wasm_bindgen(js_name = curvesOnPart)]
    pub fn curves_on_part(&self, layer: usize, part: u32) -> Result<Vec<u32>, JsError> {
        self.inner.curves_on_part(layer, part).map_err(err)
    }

    #[wasm_bindgen(js_name = scalpPositions)]
    pub fn scalp_positions(&self) -> Vec<f32> {
        self.inner.scalp.positions().to_vec()
    }
    #[wasm_bindgen(js_name = scalpNormals)]
    pub fn scalp_normals(&self) -> Vec<f32> {
        self.inner.scalp.vertex_normals_f32()
    }
    #[wasm_bindgen(js_name = scalpTriangles)]
    pub fn scalp_triangles(&self) -> Vec<u32> {
        self.inner.scalp.triangle_indices()
    }
    #[wasm_bindgen(js_name = scalpFaceOffsets)]
    pub fn scalp_face_offsets(&self) -> Vec<u32> {
        self.inner.scalp.topology().face_offsets().to_vec()
    }
    #[wasm_bindgen(js_name = scalpFaceVertices)]
    pub fn scalp_face_vertices(&self) -> Vec<u32> {
        self.inner.scalp.topology().face_vertices().to_vec()
    }
    /// Per scalp vertex, the layer growing there (65535 = bare).
    #[wasm_bindgen(js_name = scalpRegions)]
    pub fn scalp_regions(&self) -> Vec<u16> {
        self.inner.dominant_layer_per_vertex()
    }

    #[wasm_bindgen(js_name = layerPoints)]
    pub fn layer_points(&self, layer: usize) -> Result<Vec<f32>, JsError> {
        Ok(self
            .inner
            .layer(layer)
            .map_err(err)?
            .curves
            .points()
            .to_vec())
    }
    #[wasm_bindgen(js_name = layerOffsets)]
    pub fn layer_offsets(&self, layer: usize) -> Result<Vec<u32>, JsError> {
        Ok(self
            .inner
            .layer(layer)
            .map_err(err)?
            .curves
            .offsets()
            .to_vec())
    }
    #[wasm_bindgen(js_name = layerRootNormals)]
    pub fn layer_root_normals(&self, layer: usize) -> Result<Vec<f32>, JsError> {
        render_hairs::guide_root_normals(&self.inner, layer).map_err(err)
    }
    #[wasm_bindgen(js_name = layerRootDistances)]
    pub fn layer_root_distances(&self, layer: usize) -> Result<Vec<f32>, JsError> {
        Ok(self.inner.layer(layer).map_err(err)?.roots.distance.clone())
    }
    #[wasm_bindgen(js_name = layerDensity)]
    pub fn layer_density(&self, layer: usize) -> Result<Vec<f32>, JsError> {
        Ok(self.inner.layer(layer).map_err(err)?.density.clone())
    }

    /// Picks style guides by k-means at `percent` of each layer's sim guides.
    #[wasm_bindgen(js_name = selectStyleGuides)]
    pub fn select_style_guides(&mut self, percent: f64, seed: f64) -> Result<(), JsError> {
        self.style_guides =
            kmeans::select_style_guides(&self.inner, percent, seed_from("seed", seed)?)
                .map_err(err)?;
        Ok(())
    }
    /// Indices (into the layer's sim guides) of the layer's style guides.
    #[wasm_bindgen(js_name = styleGuides)]
    pub fn style_guides(&self, layer: usize) -> Result<Vec<u32>, JsError> {
        self.inner.layer(layer).map_err(err)?;
        Ok(self.style_guides[layer].clone())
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
        if self.style_guides.iter().all(|s| s.is_empty()) {
            return Err(JsError::new(
                "no style guides: call selectStyleGuides first",
            ));
        }
        let options = mover_options(method, mode)?;
        let mover = StyleMover::new(
            &self.inner,
            &self.style_guides,
            options,
            &mut JsProgress(progress.as_ref()),
        )
        .map_err(err)?;
        let offsets = self
            .inner
            .layers
            .iter()
            .map(|l| l.curves.offsets().to_vec())
            .collect();
        let current: Vec<Vec<f32>> = self
            .inner
            .layers
            .iter()
            .map(|l| l.curves.points().to_vec())
            .collect();
        Ok(WasmStyleMover {
            mover,
            offsets,
            out: current.clone(),
            current,
        })
    }

    /// Sets the style guides of one layer (sim-guide indices, sorted and
    /// deduplicated) without a mover, e.g. to restore a saved session; build
    /// the mover afterwards.
    #[wasm_bindgen(js_name = setStyleGuides)]
    pub fn set_style_guides(&mut self, layer: usize, indices: &[u32]) -> Result<Vec<u32>, JsError> {
        let n = self.inner.layer(layer).map_err(err)?.curves.len();
        if let Some(&s) = indices.iter().find(|&&s| s as usize >= n) {
            return Err(JsError::new(&format!(
                "style guide source {s} is not a sim guide of layer {layer} (it has {n})"
            )));
        }
        let mut v = indices.to_vec();
        v.sort_unstable();
        v.dedup();
        self.style_guides[layer] = v.clone();
        Ok(v)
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
        let set = mover
            .mover
            .set_style_guides(&self.inner, layer, indices.to_vec())
            .map_err(err)?;
        self.style_guides[layer] = set.clone();
        if mover.mover.layers[layer].is_none() {
            // No style guides left: the layer's sim guides are their rest shape.
            mover.out[layer].clone_from(&mover.current[layer]);
        }
        Ok(set)
    }

    /// One sculpting brush step on style guides `guides` (indices into the
    /// layer's style guides) of `layer`, seen through `view_proj` (world →
    /// clip, 16 numbers column-major as three.js stores them). `params`:
    /// `[width, height, centreX, centreY, deltaX, deltaY, radius, strength,
    /// falloff, bend, ignoreRadius, symmetry]` (pixels; flags 0/1). Stores the
    /// new sculpts in `mover` and moves the affected sim guides.
    #[wasm_bindgen(js_name = brushStep)]
    pub fn brush_step(
        &self,
        mover: &mut WasmStyleMover,
        layer: usize,
        guides: &[u32],
        kind: &str,
        view_proj: &[f64],
        params: &[f64],
    ) -> Result<WasmSculptStep, JsError> {
        let kind = BrushKind::parse(kind).ok_or_else(|| {
            JsError::new(&format!(
                "brush '{kind}' is unknown; expected comb, grow, puff, smooth or rotate"
            ))
        })?;
        let m: [f64; 16] = view_proj.try_into().map_err(|_| {
            JsError::new(&format!(
                "brush view matrix has {} numbers; expected 16",
                view_proj.len()
            ))
        })?;
        let p: [f64; 14] = params.try_into().map_err(|_| {
            JsError::new(&format!(
                "brush parameters have {} numbers; expected 14",
                params.len()
            ))
        })?;
        let view = ScreenView {
            view_proj: DMat4::from_cols_array(&m),
            width: p[0],
            height: p[1],
        };
        let b = Brush {
            kind,
            center: DVec2::new(p[2], p[3]),
            delta: DVec2::new(p[4], p[5]),
            radius: p[6],
            strength: p[7],
            falloff: p[8],
            bend: p[9],
            ignore_radius: p[10] != 0.0,
            symmetry: p[11] != 0.0,
            lie_flat: p[12] != 0.0,
            stroke: seed_from("brush stroke", p[13])?,
        };
        let step = mover
            .mover
            .brush_step(&self.inner, layer, guides, &view, &b)
            .map_err(err)?;
        mover.apply_rows(layer, &step.rows)?;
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
            &self.inner,
            count,
            seed_from("seed", seed)?,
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
        tuft_core::kernel_interpolation::MAX_TURN_DEG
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

/// A prefactored hair style mover over a groom's sim guides.
#[wasm_bindgen]
pub struct WasmStyleMover {
    pub(crate) mover: StyleMover,
    pub(crate) offsets: Vec<Vec<u32>>,
    /// The sim guides the sculpt applies to: the rest, or a simulated frame.
    pub(crate) current: Vec<Vec<f32>>,
    pub(crate) out: Vec<Vec<f32>>,
}

#[wasm_bindgen]
impl WasmStyleMover {
    /// Style guides of a layer (0 for layers without).
    #[wasm_bindgen(js_name = styleCount)]
    pub fn style_count(&self, layer: usize) -> usize {
        self.mover
            .layers
            .get(layer)
            .and_then(|l| l.as_ref())
            .map_or(0, |l| l.style_count())
    }
    /// Rest points of style guide `g` of `layer` (xyz).
    #[wasm_bindgen(js_name = styleRest)]
    pub fn style_rest(&self, layer: usize, g: usize) -> Result<Vec<f32>, JsError> {
        let l = self.mover.layer(layer).map_err(err)?;
        if g >= l.style_count() {
            return Err(JsError::new(&format!(
                "style guide {g} does not exist (layer {layer} has {})",
                l.style_count()
            )));
        }
        Ok(l.rest(g)
            .iter()
            .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32])
            .collect())
    }
    /// Sets a style guide's sculpt; returns the sim guides it changes.
    #[wasm_bindgen(js_name = setSculpt)]
    pub fn set_sculpt(
        &mut self,
        layer: usize,
        g: usize,
        points: &[f32],
    ) -> Result<Vec<u32>, JsError> {
        self.mover
            .layer_mut(layer)
            .map_err(err)?
            .set_sculpt(g, points)
            .map_err(err)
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
        self.mover
            .layer_mut(layer)
            .map_err(err)?
            .set_sculpts(guides, points)
            .map_err(err)
    }
    /// Sculpts every style guide of `layer` as `points` (a moved result in
    /// the layer's layout) has its source sim guide; returns the rows changed.
    #[wasm_bindgen(js_name = sculptFrom)]
    pub fn sculpt_from(&mut self, layer: usize, points: &[f32]) -> Result<Vec<u32>, JsError> {
        let offsets = self
            .offsets
            .get(layer)
            .ok_or_else(|| JsError::new("no such layer"))?;
        self.mover
            .layer_mut(layer)
            .map_err(err)?
            .sculpt_from(offsets, points)
            .map_err(err)
    }
    /// Moves all sim guides of `layer`; returns their points.
    pub fn apply(&mut self, layer: usize) -> Result<Vec<f32>, JsError> {
        self.mover
            .apply(
                layer,
                &self.offsets[layer],
                &self.current[layer],
                &mut self.out[layer],
            )
            .map_err(err)?;
        Ok(self.out[layer].clone())
    }
    /// Back to the rest pose after a playback: the sim guides are the
    /// groom's again (post-simulation: the style guides track them) and
    /// every layer is moved.
    #[wasm_bindgen(js_name = atRest)]
    pub fn at_rest(&mut self, groom: &WasmGroom) -> Result<(), JsError> {
        for (li, layer) in groom.inner.layers.iter().enumerate() {
            let Some(cur) = self.current.get_mut(li) else {
                continue;
            };
            cur.clear();
            cur.extend_from_slice(layer.curves.points());
            let post = self.mover.options.mode == tuft_core::style_mover::Mode::Post;
            match self.mover.layers[li].as_mut() {
                Some(lm) => {
                    if post {
                        lm.track(&self.current[li], &self.offsets[li], None)
                            .map_err(err)?;
                    }
                    self.mover
                        .apply(li, &self.offsets[li], &self.current[li], &mut self.out[li])
                        .map_err(err)?;
                }
                None => self.out[li].clone_from(&self.current[li]),
            }
        }
        Ok(())
    }

    /// Moves only the given sim guides of `layer` (the rest keep their last result).
    #[wasm_bindgen(js_name = applyRows)]
    pub fn apply_rows(&mut self, layer: usize, rows: &[u32]) -> Result<(), JsError> {
        let n = self.offsets[layer].len() - 1;
        if let Some(&r) = rows.iter().find(|&&r| r as usize >= n) {
            return Err(JsError::new(&format!(
                "sim guide {r} does not exist (layer {layer} has {n})"
            )));
        }
        self.mover
            .apply_rows(
                layer,
                &self.offsets[layer],
                &self.current[layer],
                &mut self.out[layer],
                rows,
            )
            .map_err(err)?;
        Ok(())
    }
    /// The last moved points of `layer`.
    pub fn moved(&self, layer: usize) -> Result<Vec<f32>, JsError> {
        self.out
            .get(layer)
            .cloned()
            .ok_or_else(|| JsError::new(&format!("layer index {layer} does not exist")))
    }
    /// Sim-guide index of each style guide of `layer`.
    #[wasm_bindgen(js_name = styleSources)]
    pub fn style_sources(&self, layer: usize) -> Vec<u32> {
        self.mover.style_set(layer)
    }
    /// Points per style guide of `layer` (0 without style guides).
    #[wasm_bindgen(js_name = pointsPerStyleGuide)]
    pub fn points_per_style_guide(&self, layer: usize) -> usize {
        self.mover
            .layers
            .get(layer)
            .and_then(|l| l.as_ref())
            .map_or(0, |l| l.points_per_style_guide())
    }
    /// Current sculpted points of style guides `guides` of `layer`, concatenated.
    pub fn sculpts(&self, layer: usize, guides: &[u32]) -> Result<Vec<f32>, JsError> {
        let l = self.mover.layer(layer).map_err(err)?;
        let mut out = Vec::with_capacity(guides.len() * 3 * l.points_per_style_guide());
        for &g in guides {
            if g as usize >= l.style_count() {
                return Err(JsError::new(&format!(
                    "style guide {g} does not exist (layer {layer} has {})",
                    l.style_count()
                )));
            }
            out.extend(
                l.sculpt(g as usize)
                    .iter()
                    .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32]),
            );
        }
        Ok(out)
    }
    /// Last moved points of sim guides `rows` of `layer`, concatenated in
    /// row order (each with the layer's point count for that curve).
    #[wasm_bindgen(js_name = movedRows)]
    pub fn moved_rows(&self, layer: usize, rows: &[u32]) -> Result<Vec<f32>, JsError> {
        let (off, out) = match (self.offsets.get(layer), self.out.get(layer)) {
            (Some(o), Some(p)) => (o, p),
            _ => return Err(JsError::new(&format!("layer index {layer} does not exist"))),
        };
        let n = off.len() - 1;
        let mut v = Vec::new();
        for &r in rows {
            let r = r as usize;
            if r >= n {
                return Err(JsError::new(&format!(
                    "sim guide {r} does not exist (layer {layer} has {n})"
                )));
            }
            v.extend_from_slice(&out[3 * off[r] as usize..3 * off[r + 1] as usize]);
        }
        Ok(v)
    }
    /// Resets every sculpt of `layer` to the rest shape.
    #[wasm_bindgen(js_name = resetSculpt)]
    pub fn reset_sculpt(&mut self, layer: usize) -> Result<(), JsError> {
        self.mover.layer_mut(layer).map_err(err)?.reset_sculpt();
        Ok(())
    }
}
