//! Reading and writing grooms: thin wrappers over `tuft_core::io`.

use crate::{err, mover_options, seed_from, JsProgress, WasmGroom, WasmStyleMover};
use tuft_core::io::{self, ops, Document};
use tuft_core::styled::StyledGroom;
use tuft_core::PolyMesh;
use wasm_bindgen::prelude::*;

/// A file's content: scalp (if any), layers and warnings.
#[wasm_bindgen]
pub struct WasmDocument {
    pub(crate) inner: Document,
}

/// Reads any supported groom or mesh file; `name` is its file name (the
/// extension helps formats without a magic number).
#[wasm_bindgen(js_name = readDocument)]
pub fn read_document(bytes: &[u8], name: &str) -> Result<WasmDocument, JsError> {
    Ok(WasmDocument {
        inner: io::read(bytes, name).map_err(err)?,
    })
}

impl WasmDocument {
    fn layer(&self, i: usize) -> Result<&io::DocLayer, JsError> {
        self.inner.layers.get(i).ok_or_else(|| {
            JsError::new(&format!(
                "layer index {i} does not exist (the document has {} layers)",
                self.inner.layers.len()
            ))
        })
    }
}

#[wasm_bindgen]
impl WasmDocument {
    /// The file's format name.
    #[wasm_bindgen(getter)]
    pub fn format(&self) -> String {
        self.inner.format.name().into()
    }
    /// The scalp's vertex count (undefined: no scalp).
    #[wasm_bindgen(getter, js_name = scalpVertices)]
    pub fn scalp_vertices(&self) -> Option<usize> {
        self.inner.scalp.as_ref().map(|m| m.vertex_count())
    }
    /// The scalp's face count (undefined: no scalp).
    #[wasm_bindgen(getter, js_name = scalpFaces)]
    pub fn scalp_faces(&self) -> Option<usize> {
        self.inner.scalp.as_ref().map(|m| m.face_count())
    }
    /// Every layer's name, scope, role and counts.
    pub fn layers(&self) -> Vec<crate::info::WasmLayerInfo> {
        crate::info::doc_layers(&self.inner)
    }
    /// What reading the file warned about.
    pub fn warnings(&self) -> Vec<String> {
        self.inner.warnings.clone()
    }

    /// Points (xyz) of layer `i`.
    #[wasm_bindgen(js_name = layerPoints)]
    pub fn layer_points(&self, i: usize) -> Result<Vec<f32>, JsError> {
        Ok(self.layer(i)?.curves.points().to_vec())
    }
    /// Curve offsets of layer `i` (curve c owns points offsets[c]..offsets[c+1]).
    #[wasm_bindgen(js_name = layerOffsets)]
    pub fn layer_offsets(&self, i: usize) -> Result<Vec<u32>, JsError> {
        Ok(self.layer(i)?.curves.offsets().to_vec())
    }
    /// Style layers: the source sim guide of each curve (empty otherwise).
    #[wasm_bindgen(js_name = layerSource)]
    pub fn layer_source(&self, i: usize) -> Result<Vec<u32>, JsError> {
        Ok(self.layer(i)?.source.clone().unwrap_or_default())
    }

    /// Replaces the scalp with the mesh in `bytes` (any mesh file, or the
    /// scalp of a USD groom).
    #[wasm_bindgen(js_name = setScalpFile)]
    pub fn set_scalp_file(&mut self, bytes: &[u8], name: &str) -> Result<(), JsError> {
        let (mesh, warnings) = io::read_mesh(bytes, name).map_err(err)?;
        self.inner.scalp = Some(mesh);
        self.inner.warnings.extend(warnings);
        Ok(())
    }

    /// Replaces the scalp with a mesh given as flat arrays (a glTF mesh read
    /// by three.js in the browser).
    #[wasm_bindgen(js_name = setScalpMesh)]
    pub fn set_scalp_mesh(
        &mut self,
        face_offsets: &[u32],
        face_vertices: &[u32],
        positions: &[f32],
    ) -> Result<(), JsError> {
        let raw = io::mesh_repair::RawMesh {
            face_offsets: face_offsets.to_vec(),
            face_vertices: face_vertices.to_vec(),
            positions: positions.to_vec(),
        };
        let mesh: PolyMesh = io::mesh_repair::build(raw, &mut self.inner.warnings).map_err(err)?;
        self.inner.scalp = Some(mesh);
        Ok(())
    }

    #[wasm_bindgen(js_name = toUsda)]
    pub fn to_usda(&self) -> Result<String, JsError> {
        io::usd::write_usda(&self.inner).map_err(err)
    }
    #[wasm_bindgen(js_name = toUsdc)]
    pub fn to_usdc(&self) -> Result<Vec<u8>, JsError> {
        io::usd::write_usdc(&self.inner).map_err(err)
    }
    #[wasm_bindgen(js_name = toAbc)]
    pub fn to_abc(&self) -> Result<Vec<u8>, JsError> {
        io::alembic::write(&self.inner).map_err(err)
    }
    #[wasm_bindgen(js_name = toUsdz)]
    pub fn to_usdz(&self) -> Result<Vec<u8>, JsError> {
        io::usd::write_usdz(&self.inner).map_err(err)
    }

    /// Style guides at `percent` % of each sim layer (k-means, seeded).
    #[wasm_bindgen(js_name = withStyleGuides)]
    pub fn with_style_guides(&self, percent: f64, seed: f64) -> Result<WasmDocument, JsError> {
        Ok(WasmDocument {
            inner: ops::select_style_guides(
                self.inner.clone(),
                None,
                percent,
                seed_from("seed", seed)?,
            )
            .map_err(err)?,
        })
    }

    /// Carries the sculpt (a document with the style layers' new points) to
    /// the sim guides. The report is on [`Self::report_json`] of the result.
    #[wasm_bindgen(js_name = moved)]
    pub fn moved(
        &self,
        sculpt: &WasmDocument,
        method: &str,
        mode: &str,
        progress: Option<js_sys::Function>,
    ) -> Result<WasmMoveResult, JsError> {
        let (doc, report) = ops::move_groom(
            self.inner.clone(),
            &sculpt.inner,
            None,
            mover_options(method, mode)?,
            &mut JsProgress(progress.as_ref()),
        )
        .map_err(err)?;
        Ok(WasmMoveResult::new(WasmDocument { inner: doc }, &report))
    }

    /// The groom plus explicit render-hair layers (about `count` hairs).
    #[wasm_bindgen(js_name = withRenderHairs)]
    pub fn with_render_hairs(
        &self,
        count: f64,
        seed: f64,
        progress: Option<js_sys::Function>,
    ) -> Result<WasmDocument, JsError> {
        Ok(WasmDocument {
            inner: ops::render_hairs(
                self.inner.clone(),
                None,
                seed_from("count", count)?,
                seed_from("seed", seed)?,
                &mut JsProgress(progress.as_ref()),
            )
            .map_err(err)?,
        })
    }

    /// The groom plus about `count` render hairs written straight to
    /// `on_chunk(offset, bytes)` as `usda` or `usdc`, one render layer at a
    /// time (a file of millions of hairs is never held whole).
    #[wasm_bindgen(js_name = writeRenderHairs)]
    pub fn write_render_hairs(
        &self,
        count: f64,
        seed: f64,
        format: &str,
        on_chunk: js_sys::Function,
        progress: Option<js_sys::Function>,
    ) -> Result<WasmRenderHairsWritten, JsError> {
        let format = match format {
            "usda" => io::Format::Usda,
            "usdc" => io::Format::Usdc,
            f => {
                return Err(JsError::new(&format!(
                    "render hairs stream as usda or usdc, not '{f}'"
                )))
            }
        };
        let mut sink = io::sink::ChunkSink::new(|at: u64, bytes: &[u8]| {
            // A view of wasm memory, not a copy (no JS garbage of the file's
            // size): valid for the synchronous call, which allocates nothing in wasm.
            let view = unsafe { js_sys::Uint8Array::view(bytes) };
            on_chunk
                .call2(&JsValue::NULL, &JsValue::from_f64(at as f64), &view)
                .map(|_| ())
                .map_err(|e| std::io::Error::other(thrown(&e)))
        });
        let r = ops::write_render_hairs(
            self.inner.clone(),
            None,
            seed_from("count", count)?,
            seed_from("seed", seed)?,
            format,
            &mut sink,
            &mut JsProgress(progress.as_ref()),
        )
        .map_err(err)?;
        sink.finish().map_err(err)?;
        Ok(WasmRenderHairsWritten {
            hairs: r.hairs,
            layers: r.layers,
            warnings: r.warnings,
        })
    }

    /// Binds the layers to the scalp and makes a groom for the viewport
    /// (style layers become its style guides), with the warnings of binding it.
    #[wasm_bindgen(js_name = toGroom)]
    pub fn to_groom(&self) -> Result<WasmLoaded, JsError> {
        // The document's own warnings come back in the loaded groom's, once.
        let loaded = self.inner.clone().into_groom(None).map_err(err)?;
        let warnings = loaded.warnings;
        Ok(WasmLoaded {
            groom: Some(WasmGroom {
                styled: StyledGroom::with(loaded.groom, loaded.style_guides, loaded.animation),
            }),
            warnings,
        })
    }
}

/// The message of what a JavaScript callback threw.
fn thrown(e: &JsValue) -> String {
    e.dyn_ref::<js_sys::Error>()
        .map(|x| String::from(x.message()))
        .or_else(|| e.as_string())
        .unwrap_or_else(|| "the output callback failed".into())
}

/// What [`WasmDocument::write_render_hairs`] wrote.
#[wasm_bindgen]
pub struct WasmRenderHairsWritten {
    #[wasm_bindgen(readonly)]
    pub hairs: usize,
    #[wasm_bindgen(readonly)]
    pub layers: usize,
    warnings: Vec<String>,
}

#[wasm_bindgen]
impl WasmRenderHairsWritten {
    /// What the work warned about.
    #[wasm_bindgen(getter)]
    pub fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }
}

/// The result of [`WasmDocument::moved`].
#[wasm_bindgen]
pub struct WasmMoveResult {
    doc: Option<WasmDocument>,
    /// Style curves whose sculpt differs from rest.
    #[wasm_bindgen(readonly)]
    pub sculpted: usize,
    /// Sim guides whose points changed.
    #[wasm_bindgen(readonly)]
    pub moved: usize,
    /// Time samples written (post-simulation mode on an animated groom).
    #[wasm_bindgen(readonly)]
    pub frames: usize,
}

impl WasmMoveResult {
    pub(crate) fn new(doc: WasmDocument, report: &ops::MoveReport) -> Self {
        Self {
            doc: Some(doc),
            sculpted: report.sculpted,
            moved: report.moved,
            frames: report.frames,
        }
    }
}

#[wasm_bindgen]
impl WasmMoveResult {
    /// Takes the moved document (once).
    #[wasm_bindgen(js_name = takeDocument)]
    pub fn take_document(&mut self) -> Result<WasmDocument, JsError> {
        self.doc
            .take()
            .ok_or_else(|| JsError::new("the moved document was already taken"))
    }
}

/// A groom made from a document, with the warnings of binding it.
#[wasm_bindgen]
pub struct WasmLoaded {
    groom: Option<WasmGroom>,
    warnings: Vec<String>,
}

#[wasm_bindgen]
impl WasmLoaded {
    /// What the work warned about.
    #[wasm_bindgen(getter)]
    pub fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }
    #[wasm_bindgen(js_name = takeGroom)]
    pub fn take_groom(&mut self) -> Result<WasmGroom, JsError> {
        self.groom
            .take()
            .ok_or_else(|| JsError::new("the groom was already taken"))
    }
}

#[wasm_bindgen]
impl WasmGroom {
    /// The groom as a document for export, its style guides as style layers.
    #[wasm_bindgen(js_name = toDocument)]
    pub fn to_document(&self) -> Result<WasmDocument, JsError> {
        Ok(WasmDocument {
            inner: Document::from_groom(self.groom(), self.styled.style_sets(), None)
                .map_err(err)?,
        })
    }
}

#[wasm_bindgen]
impl WasmStyleMover {
    /// `groom` as a document for export, with the sim guides as this mover
    /// last moved them (and the style layers, which equal them at their
    /// sources, sculpted).
    #[wasm_bindgen(js_name = toDocument)]
    pub fn to_document(&self, groom: &WasmGroom) -> Result<WasmDocument, JsError> {
        Ok(WasmDocument {
            inner: Document::from_groom(
                groom.groom(),
                groom.styled.style_sets(),
                Some(self.inner.output()),
            )
            .map_err(err)?,
        })
    }
}
