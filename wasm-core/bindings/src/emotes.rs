//! Emotes and shots of a document: thin wrappers over `tuft_core::io::emotes`.

use crate::files::{WasmDocument, WasmMoveResult};
use crate::{err, mover_options, seed_from, JsProgress, WasmGroom};
use tuft_core::emote::Ease;
use tuft_core::io::emotes::{self, mode_name, parse_mode, Motion, SetChoice};
use wasm_bindgen::prelude::*;

/// An emote as `tuft emote list` shows it.
#[wasm_bindgen(getter_with_clone)]
pub struct WasmEmoteInfo {
    #[wasm_bindgen(readonly)]
    pub name: String,
    /// The sim layers it sculpts.
    #[wasm_bindgen(readonly)]
    pub layers: Vec<String>,
    #[wasm_bindgen(readonly, js_name = styleGuides)]
    pub style_guides: usize,
}

/// A key of a shot: the emotes it names and their weights, in one order.
#[wasm_bindgen(getter_with_clone)]
#[derive(Clone)]
pub struct WasmKeyInfo {
    #[wasm_bindgen(readonly)]
    pub frame: f64,
    #[wasm_bindgen(readonly)]
    pub emotes: Vec<String>,
    #[wasm_bindgen(readonly)]
    pub weights: Vec<f64>,
    #[wasm_bindgen(readonly)]
    pub ease: String,
}

/// A shot as `tuft shot list` shows it (`percent`/`seed` only for an
/// on-demand style-guide set).
#[wasm_bindgen(getter_with_clone)]
pub struct WasmShotInfo {
    #[wasm_bindgen(readonly)]
    pub name: String,
    #[wasm_bindgen(readonly)]
    pub start: f64,
    #[wasm_bindgen(readonly)]
    pub end: f64,
    #[wasm_bindgen(readonly)]
    pub mode: String,
    #[wasm_bindgen(readonly)]
    pub motion: String,
    #[wasm_bindgen(readonly)]
    pub percent: Option<f64>,
    #[wasm_bindgen(readonly)]
    pub seed: Option<f64>,
    #[wasm_bindgen(readonly)]
    pub keys: Vec<WasmKeyInfo>,
}

fn weights(names: Vec<String>, values: Vec<f64>) -> Result<Vec<(String, f64)>, JsError> {
    if names.len() != values.len() {
        return Err(JsError::new(&format!(
            "{} emote names for {} weights",
            names.len(),
            values.len()
        )));
    }
    Ok(names.into_iter().zip(values).collect())
}

fn wrap(inner: tuft_core::io::Document) -> WasmDocument {
    WasmDocument { inner }
}

#[wasm_bindgen]
impl WasmDocument {
    pub fn emotes(&self) -> Vec<WasmEmoteInfo> {
        self.inner
            .emotes
            .iter()
            .map(|e| WasmEmoteInfo {
                name: e.name.clone(),
                layers: e.sim_layers(),
                style_guides: e.style_guides(),
            })
            .collect()
    }

    pub fn shots(&self) -> Vec<WasmShotInfo> {
        self.inner
            .shots
            .iter()
            .map(|s| WasmShotInfo {
                name: s.name.clone(),
                start: s.start,
                end: s.end,
                mode: mode_name(s.mode).into(),
                motion: s.motion.name().into(),
                percent: s.set.map(|c| c.percent),
                seed: s.set.map(|c| c.seed as f64),
                keys: s
                    .keys
                    .iter()
                    .map(|k| WasmKeyInfo {
                        frame: k.frame,
                        emotes: k.weights.iter().map(|(n, _)| n.clone()).collect(),
                        weights: k.weights.iter().map(|&(_, w)| w).collect(),
                        ease: k.ease.name().into(),
                    })
                    .collect(),
            })
            .collect()
    }

    /// The review notes the file holds (the app's JSON text), if any.
    #[wasm_bindgen(getter)]
    pub fn notes(&self) -> Option<String> {
        self.inner.notes.clone()
    }

    /// Sets the review notes (the app's JSON text) written with the document.
    #[wasm_bindgen(js_name = setNotes)]
    pub fn set_notes(&mut self, notes: Option<String>) {
        self.inner.notes = notes;
    }

    /// Adds a session's emote layer: sim layer `simLayer`'s style guides
    /// (`sources`) and their sculpted points.
    #[wasm_bindgen(js_name = addEmoteLayer)]
    pub fn add_emote_layer(
        &mut self,
        emote: &str,
        sim_layer: &str,
        sources: Vec<u32>,
        points: Vec<f32>,
    ) -> Result<(), JsError> {
        self.inner
            .add_emote_layer(emote, sim_layer, sources, points)
            .map_err(err)
    }

    /// The document with emote `name` made from `sculpt` (its style layers).
    #[wasm_bindgen(js_name = withEmote)]
    pub fn with_emote(&self, sculpt: &WasmDocument, name: &str) -> Result<WasmDocument, JsError> {
        emotes::add_emote(self.inner.clone(), &sculpt.inner, name)
            .map(wrap)
            .map_err(err)
    }

    #[wasm_bindgen(js_name = withoutEmote)]
    pub fn without_emote(&self, name: &str) -> Result<WasmDocument, JsError> {
        emotes::remove_emote(self.inner.clone(), name)
            .map(wrap)
            .map_err(err)
    }

    /// The blend of the named emotes at `values` carried to the sim guides.
    #[wasm_bindgen(js_name = movedWithEmotes)]
    pub fn moved_with_emotes(
        &self,
        names: Vec<String>,
        values: Vec<f64>,
        method: &str,
        mode: &str,
        progress: Option<js_sys::Function>,
    ) -> Result<WasmMoveResult, JsError> {
        let (doc, report) = emotes::move_with_emotes(
            self.inner.clone(),
            &weights(names, values)?,
            None,
            mover_options(method, mode)?,
            &mut JsProgress(progress.as_ref()),
        )
        .map_err(err)?;
        Ok(WasmMoveResult::new(wrap(doc), &report))
    }

    /// The document with shot `name` over frames `start..=end`; `percent`
    /// (with `seed`) picks an on-demand style-guide set, else the rig's.
    #[wasm_bindgen(js_name = withShot)]
    pub fn with_shot(
        &self,
        name: &str,
        start: f64,
        end: f64,
        percent: Option<f64>,
        seed: f64,
        mode: &str,
    ) -> Result<WasmDocument, JsError> {
        let set = match percent {
            Some(percent) => Some(SetChoice {
                percent,
                seed: seed_from("seed", seed)?,
            }),
            None => None,
        };
        let mode = parse_mode(mode).ok_or_else(|| {
            JsError::new(&format!("mode '{mode}' is unknown; expected pre or post"))
        })?;
        emotes::add_shot(self.inner.clone(), name, (start, end), set, mode)
            .map(wrap)
            .map_err(err)
    }

    /// The document with shot `shot`'s style guides on sim layer `simLayer`
    /// hand-picked: these sim guides replace the set's there.
    #[wasm_bindgen(js_name = withShotStyleGuides)]
    pub fn with_shot_style_guides(
        &self,
        shot: &str,
        sim_layer: &str,
        sources: &[u32],
    ) -> Result<WasmDocument, JsError> {
        emotes::pick_shot_style_guides(self.inner.clone(), shot, sim_layer, sources)
            .map(wrap)
            .map_err(err)
    }

    /// The document with shot `shot` moving with `motion` (`none`, `file`
    /// or a demo motion's name).
    #[wasm_bindgen(js_name = withShotMotion)]
    pub fn with_shot_motion(&self, shot: &str, motion: &str) -> Result<WasmDocument, JsError> {
        let m = Motion::parse(motion).ok_or_else(|| {
            JsError::new(&format!(
                "motion '{motion}' is unknown; expected none, file, head-turn, nod, shake, jump or still"
            ))
        })?;
        emotes::set_shot_motion(self.inner.clone(), shot, m)
            .map(wrap)
            .map_err(err)
    }

    /// The document with a key on shot `shot` at `frame`; `ease` is
    /// `linear`, `smooth` or empty (keep the key's).
    #[wasm_bindgen(js_name = withKey)]
    pub fn with_key(
        &self,
        shot: &str,
        frame: f64,
        names: Vec<String>,
        values: Vec<f64>,
        ease: &str,
    ) -> Result<WasmDocument, JsError> {
        let ease = match ease {
            "" => None,
            e => Some(Ease::parse(e).ok_or_else(|| {
                JsError::new(&format!("ease '{e}' is unknown; expected linear or smooth"))
            })?),
        };
        emotes::key_shot(
            self.inner.clone(),
            shot,
            frame,
            &weights(names, values)?,
            ease,
        )
        .map(wrap)
        .map_err(err)
    }

    /// Shot `shot` played into time samples of the sim (and style) guides.
    #[wasm_bindgen(js_name = movedShot)]
    pub fn moved_shot(
        &self,
        shot: &str,
        method: &str,
        progress: Option<js_sys::Function>,
    ) -> Result<WasmMoveResult, JsError> {
        let options = mover_options(method, "pre")?;
        let (doc, report) = emotes::move_shot(
            self.inner.clone(),
            shot,
            None,
            options.method,
            &mut JsProgress(progress.as_ref()),
        )
        .map_err(err)?;
        Ok(WasmMoveResult::new(wrap(doc), &report))
    }
}

/// The blend of emotes on style guides: `rest` their rest points (xyz,
/// `per` points each), `parts` one such array per weight, concatenated.
#[wasm_bindgen(js_name = blendSculpts)]
pub fn blend_sculpts(
    rest: &[f32],
    per: usize,
    parts: &[f32],
    weights: &[f64],
) -> Result<Vec<f32>, JsError> {
    tuft_core::emote::blend_flat(rest, per, parts, weights).map_err(err)
}

/// The correction that, blended at weight 1 with `parts`, gives `target`.
#[wasm_bindgen(js_name = unblendSculpts)]
pub fn unblend_sculpts(
    rest: &[f32],
    per: usize,
    target: &[f32],
    parts: &[f32],
    weights: &[f64],
) -> Result<Vec<f32>, JsError> {
    tuft_core::emote::unblend_flat(rest, per, target, parts, weights).map_err(err)
}

/// The emote weights keyed at `frame` (see `tuft_core::emote::weights_at`):
/// keys at `frames` (sorted) with their `eases` (`linear` or `smooth`), each
/// giving a weight to every one of `names` (`weights` row by row, key by
/// key). Returns one weight per name.
#[wasm_bindgen(js_name = keyedWeights)]
pub fn keyed_weights(
    frames: &[f64],
    eases: Vec<String>,
    names: Vec<String>,
    weights: &[f64],
    frame: f64,
) -> Result<Vec<f64>, JsError> {
    let n = names.len();
    if eases.len() != frames.len() || weights.len() != n * frames.len() {
        return Err(JsError::new(&format!(
            "{} keys with {} eases and {} weights for {n} emotes",
            frames.len(),
            eases.len(),
            weights.len()
        )));
    }
    let mut keys = Vec::with_capacity(frames.len());
    for (k, (&f, e)) in frames.iter().zip(&eases).enumerate() {
        let ease = Ease::parse(e).ok_or_else(|| {
            JsError::new(&format!("ease '{e}' is unknown; expected linear or smooth"))
        })?;
        let row = &weights[k * n..(k + 1) * n];
        keys.push(tuft_core::emote::Key {
            frame: f,
            weights: names.iter().cloned().zip(row.iter().copied()).collect(),
            ease,
        });
    }
    if keys.windows(2).any(|w| !(w[0].frame < w[1].frame)) {
        return Err(JsError::new(
            "key frames must be numbers in increasing order",
        ));
    }
    let at = tuft_core::emote::weights_at(&keys, frame);
    Ok(names
        .iter()
        .map(|name| at.iter().find(|(m, _)| m == name).map_or(0.0, |&(_, w)| w))
        .collect())
}

#[wasm_bindgen]
impl WasmGroom {
    /// Layer `layer`'s sculpt on style guides `from` (`points`: xyz, `per`
    /// points each) carried to the style guides `to` (`per_out` points
    /// each): the mover's field on `from` read at `to`'s sim guides.
    #[wasm_bindgen(js_name = carrySculpt)]
    pub fn carry_sculpt(
        &self,
        layer: usize,
        from: &[u32],
        points: &[f32],
        per: usize,
        to: &[u32],
        per_out: usize,
    ) -> Result<Vec<f32>, JsError> {
        emotes::carry_layer(self.groom(), layer, (from, points, per), to, per_out).map_err(err)
    }

    /// A set that nests `coarse`: `fine` with each of `coarse`'s guides
    /// swapped in for the nearest fine guide (so levels of detail round-trip).
    #[wasm_bindgen(js_name = nestedStyleGuides)]
    pub fn nested_style_guides(&self, layer: usize, fine: &[u32], coarse: &[u32]) -> Vec<u32> {
        emotes::nested_layer(self.groom(), layer, fine, coarse)
    }
}
