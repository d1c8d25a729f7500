//! Bindings for the strand simulation: a groom's sim layers under a named
//! scalp motion. Thin: argument checks and conversions, then the core.

use crate::{err, WasmGroom, WasmStyleMover};
use std::cell::RefCell;
use std::rc::Rc;
use tuft_core::groom::Role;
use tuft_core::io::document::GroomAnimation;
use tuft_core::mesh::PolyMesh;
use tuft_core::sim::motion::MotionKind;
use tuft_core::sim::SimParams;
use tuft_core::sim::{self, GroomSim, SimTimeline};
use tuft_core::style_mover::Mode;
use wasm_bindgen::prelude::*;

/// The simulation of a groom's sim guides (see `tuft_core::sim`).
#[wasm_bindgen]
pub struct WasmGroomSim {
    inner: GroomSim,
}

fn params_from(p: &[f32]) -> Result<SimParams, JsError> {
    match p.len() {
        0 => Ok(SimParams::default()),
        8 => Ok(SimParams {
            gravity: [p[0], p[1], p[2]],
            damping: p[3],
            bend: p[4],
            shape: p[5],
            ftl_damping: p[6],
            margin: p[7],
        }),
        n => Err(JsError::new(&format!(
            "simulation parameters: {n} values; expected none (defaults) or 8 (gravity xyz, damping, bend, shape, ftl damping, margin)"
        ))),
    }
}

fn motion(name: &str) -> Result<MotionKind, JsError> {
    MotionKind::parse(name).ok_or_else(|| {
        let names: Vec<&str> = MotionKind::ALL.iter().map(|k| k.name()).collect();
        JsError::new(&format!(
            "'{name}' is not a motion (expected {})",
            names.join(", ")
        ))
    })
}

#[wasm_bindgen]
impl WasmGroom {
    /// Sets up the simulation of every sim layer at rest; `params` as in `params_from` (empty = defaults).
    pub fn simulation(&self, params: &[f32]) -> Result<WasmGroomSim, JsError> {
        let p = params_from(params)?;
        Ok(WasmGroomSim {
            inner: GroomSim::new(&self.inner, p).map_err(err)?,
        })
    }
}

#[wasm_bindgen]
impl WasmGroomSim {
    /// Groom layer index of each simulated layer.
    #[wasm_bindgen(js_name = layerIndices)]
    pub fn layer_indices(&self) -> Vec<u32> {
        self.inner.layers.iter().map(|l| l.layer as u32).collect()
    }

    /// One step of `dt` seconds to time `t` of the motion named `motion`.
    pub fn step(&mut self, motion_name: &str, t: f32, dt: f32) -> Result<(), JsError> {
        if !t.is_finite() {
            return Err(JsError::new(&format!("simulation time {t} is not finite")));
        }
        self.inner.step(motion(motion_name)?, t, dt).map_err(err)
    }

    pub fn reset(&mut self) {
        self.inner.reset();
    }

    /// Points (xyz) of simulated layer `i` now.
    pub fn points(&self, i: usize) -> Result<Vec<f32>, JsError> {
        let l = self.inner.layers.get(i).ok_or_else(|| {
            JsError::new(&format!(
                "simulated layer {i} does not exist ({} layers)",
                self.inner.layers.len()
            ))
        })?;
        Ok(l.sim.points())
    }

    /// Sets a layer's parameters (8 values as for `simulation`).
    #[wasm_bindgen(js_name = setParams)]
    pub fn set_params(&mut self, i: usize, params: &[f32]) -> Result<(), JsError> {
        let p = params_from(params)?;
        p.validate().map_err(err)?;
        let n = self.inner.layers.len();
        let l = self.inner.layers.get_mut(i).ok_or_else(|| {
            JsError::new(&format!("simulated layer {i} does not exist ({n} layers)"))
        })?;
        l.sim.params = p;
        Ok(())
    }

    /// Largest relative segment-length error over every layer.
    #[wasm_bindgen(js_name = maxLengthError)]
    pub fn max_length_error(&self) -> f32 {
        self.inner
            .layers
            .iter()
            .map(|l| l.sim.max_length_error())
            .fold(0.0, f32::max)
    }
}

/// Length in seconds of the demo motion named `name`.
#[wasm_bindgen(js_name = motionDuration)]
pub fn motion_duration(name: &str) -> Result<f32, JsError> {
    Ok(motion(name)?.duration())
}

/// Where a playback's frames come from.
enum Source {
    /// Tuft's own solver under a named motion.
    Sim(Box<SimTimeline>),
    /// The file's time samples (a simulation cache from another tool).
    Cache { frame: usize },
}

/// Frames of a groom's sim guides over time, from the solver or from the
/// file's animation, and the styling of each frame (post-simulation mode).
#[wasm_bindgen]
pub struct WasmPlayback {
    source: Source,
    frames: usize,
    fps: f32,
    /// A file's posed scalp at the frame it was built for (one build per
    /// frame, shared by the root normals, the scalp normals and the styling).
    posed: RefCell<Option<(usize, Rc<PolyMesh>)>>,
}

#[wasm_bindgen]
impl WasmGroom {
    /// A playback of the solver: `frames` frames of the motion named
    /// `motion` at `fps`, with `params` as for `simulation`.
    pub fn playback(
        &self,
        motion_name: &str,
        fps: f32,
        frames: usize,
        params: &[f32],
    ) -> Result<WasmPlayback, JsError> {
        let p = params_from(params)?;
        let sim = GroomSim::new(&self.inner, p).map_err(err)?;
        let t = SimTimeline::new(sim, motion(motion_name)?, fps, frames).map_err(err)?;
        Ok(WasmPlayback {
            source: Source::Sim(Box::new(t)),
            frames,
            fps,
            posed: RefCell::new(None),
        })
    }

    /// A playback of the file's time samples (error when it has none).
    #[wasm_bindgen(js_name = cachePlayback)]
    pub fn cache_playback(&self) -> Result<WasmPlayback, JsError> {
        if self.animation.is_empty() {
            return Err(JsError::new(
                "this groom has no animation (a USD file with time-sampled points plays back)",
            ));
        }
        Ok(WasmPlayback {
            source: Source::Cache { frame: 0 },
            frames: self.animation.frames(),
            fps: self.animation.fps as f32,
            posed: RefCell::new(None),
        })
    }

    /// Frames of the file's animation (0 when still).
    #[wasm_bindgen(getter, js_name = animationFrames)]
    pub fn animation_frames(&self) -> usize {
        self.animation.frames()
    }
    /// Time codes per second of the file's animation.
    #[wasm_bindgen(getter, js_name = animationFps)]
    pub fn animation_fps(&self) -> f64 {
        self.animation.fps
    }
    /// Time codes of the file's animation.
    #[wasm_bindgen(js_name = animationTimes)]
    pub fn animation_times(&self) -> Vec<f64> {
        self.animation.times.clone()
    }
}

fn anim(g: &WasmGroom) -> &GroomAnimation {
    &g.animation
}

impl WasmPlayback {
    /// A file's scalp at the current frame (`None`: the scalp is still, or
    /// the frames come from the solver).
    fn posed_mesh(&self, groom: &WasmGroom) -> Result<Option<Rc<PolyMesh>>, JsError> {
        let Source::Cache { frame } = &self.source else {
            return Ok(None);
        };
        let Some(p) = anim(groom).scalp.get(*frame) else {
            return Ok(None);
        };
        if let Some((f, m)) = self.posed.borrow().as_ref() {
            if f == frame {
                return Ok(Some(m.clone()));
            }
        }
        let m = Rc::new(sim::posed_scalp(&groom.inner.scalp, p).map_err(err)?);
        *self.posed.borrow_mut() = Some((*frame, m.clone()));
        Ok(Some(m))
    }
}

#[wasm_bindgen]
impl WasmPlayback {
    #[wasm_bindgen(getter)]
    pub fn frame(&self) -> usize {
        match &self.source {
            Source::Sim(t) => t.frame(),
            Source::Cache { frame } => *frame,
        }
    }
    #[wasm_bindgen(getter, js_name = frameCount)]
    pub fn frame_count(&self) -> usize {
        self.frames
    }
    #[wasm_bindgen(getter)]
    pub fn fps(&self) -> f32 {
        self.fps
    }
    /// Whether the frames come from the file rather than the solver.
    #[wasm_bindgen(getter, js_name = isCache)]
    pub fn is_cache(&self) -> bool {
        matches!(self.source, Source::Cache { .. })
    }

    /// Goes to `frame` (clamped); returns the solver steps it took.
    pub fn seek(&mut self, frame: usize) -> Result<usize, JsError> {
        match &mut self.source {
            Source::Sim(t) => t.seek(frame).map_err(err),
            Source::Cache { frame: f } => {
                *f = frame.min(self.frames - 1);
                Ok(0)
            }
        }
    }

    /// The sim guides of groom layer `layer` at the current frame (the
    /// rest for layers that do not move).
    pub fn points(&self, groom: &WasmGroom, layer: usize) -> Result<Vec<f32>, JsError> {
        let l = groom.inner.layer(layer).map_err(err)?;
        Ok(match &self.source {
            Source::Sim(t) => match t.sim().layers.iter().find(|s| s.layer == layer) {
                Some(s) => s.sim.points(),
                None => l.curves.points().to_vec(),
            },
            Source::Cache { frame } => anim(groom)
                .layer_points(layer, *frame, l.curves.points())
                .to_vec(),
        })
    }

    /// Root normals (xyz per curve) of groom layer `layer` at the current
    /// frame: the rest normals turned with the layer's transform (solver),
    /// or the posed scalp's (a file's animation).
    #[wasm_bindgen(js_name = rootNormals)]
    pub fn root_normals(&self, groom: &WasmGroom, layer: usize) -> Result<Vec<f32>, JsError> {
        let l = groom.inner.layer(layer).map_err(err)?;
        let scalp = &groom.inner.scalp;
        let posed = self.posed_mesh(groom)?;
        let rotation = match &self.source {
            Source::Sim(t) => {
                let (h, b) = t.transforms();
                let r = if tuft_core::sim::motion::follows_head(l.scope) {
                    h
                } else {
                    b
                };
                Some(glam::DQuat::from_xyzw(
                    r.rotation.x as f64,
                    r.rotation.y as f64,
                    r.rotation.z as f64,
                    r.rotation.w as f64,
                ))
            }
            Source::Cache { .. } => None,
        };
        let mut out =
            tuft_core::render_hairs::root_normals_on(posed.as_deref().unwrap_or(scalp), l);
        if let Some(q) = rotation {
            let q = q.normalize();
            for n in out.chunks_exact_mut(3) {
                let r = q * glam::DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64);
                n.copy_from_slice(&[r.x as f32, r.y as f32, r.z as f32]);
            }
        }
        Ok(out)
    }

    /// The scalp's vertex normals at the current frame: the rest normals
    /// turned with each vertex's transform (solver), or the posed scalp's
    /// (a file's animation).
    #[wasm_bindgen(js_name = scalpNormals)]
    pub fn scalp_normals(&self, groom: &WasmGroom) -> Result<Vec<f32>, JsError> {
        Ok(match &self.source {
            Source::Sim(t) => {
                let (h, b) = t.transforms();
                t.sim().pose_scalp_normals(&groom.inner.scalp, &h, &b)
            }
            Source::Cache { .. } => match self.posed_mesh(groom)? {
                Some(m) => m.vertex_normals_f32(),
                None => groom.inner.scalp.vertex_normals_f32(),
            },
        })
    }

    /// The scalp's positions at the current frame.
    pub fn scalp(&self, groom: &WasmGroom) -> Vec<f32> {
        match &self.source {
            Source::Sim(t) => {
                let (h, b) = t.transforms();
                t.sim().pose_scalp(&groom.inner.scalp, &h, &b)
            }
            Source::Cache { frame } => anim(groom)
                .scalp
                .get(*frame)
                .cloned()
                .unwrap_or_else(|| groom.inner.scalp.positions().to_vec()),
        }
    }

    /// Pre-simulation mode: the mover's current output (the sculpted sim
    /// guides at rest) becomes the rest the solver runs from; back to frame 0.
    #[wasm_bindgen(js_name = setRest)]
    pub fn set_rest(&mut self, mover: &WasmStyleMover) -> Result<(), JsError> {
        match &mut self.source {
            Source::Sim(t) => t.set_rest_points(&mover.out).map_err(err),
            Source::Cache { .. } => Err(JsError::new(
                "a file's animation was simulated elsewhere: pre-simulation styling needs Tuft's solver",
            )),
        }
    }

    /// Sets the solver parameters of simulated layer `i` (8 values as for
    /// `simulation`) and starts over at frame 0.
    #[wasm_bindgen(js_name = setParams)]
    pub fn set_params(&mut self, i: usize, params: &[f32]) -> Result<(), JsError> {
        let p = params_from(params)?;
        match &mut self.source {
            Source::Sim(t) => t.set_params(i, p).map_err(err),
            Source::Cache { .. } => {
                Err(JsError::new("a file's animation has no solver parameters"))
            }
        }
    }

    /// Post-simulation mode: puts the current frame into `mover`: its sim
    /// guides become this frame's, the style guides track them and the
    /// sculpt is reapplied on top. Read the result with `mover.moved(layer)`;
    /// brushing afterwards edits this frame. Returns the sim guides the
    /// sculpt moved. (A pre-simulation mover is left as it is: its output is
    /// the rest the solver runs from, and the frames are `points`.)
    #[wasm_bindgen(js_name = applyTo)]
    pub fn apply_to(
        &self,
        groom: &WasmGroom,
        mover: &mut WasmStyleMover,
    ) -> Result<usize, JsError> {
        let posed = self.posed_mesh(groom)?;
        let transforms = match &self.source {
            Source::Sim(t) => Some(t.transforms()),
            Source::Cache { .. } => None,
        };
        if mover.mover.options.mode != Mode::Post {
            return Ok(0);
        }
        let mut moved = 0;
        let WasmStyleMover {
            mover: m,
            current,
            out,
            ..
        } = mover;
        for (li, layer) in groom.inner.layers.iter().enumerate() {
            if layer.role != Role::Sim {
                continue;
            }
            // This frame's sim guides, written in place (no new buffers per frame).
            let cur = &mut current[li];
            match &self.source {
                Source::Sim(t) => match t.sim().layers.iter().find(|s| s.layer == li) {
                    Some(s) => {
                        cur.resize(3 * s.sim.point_count(), 0.0);
                        s.sim.write_points(cur);
                    }
                    None => {
                        cur.clear();
                        cur.extend_from_slice(layer.curves.points());
                    }
                },
                Source::Cache { frame } => {
                    cur.clear();
                    cur.extend_from_slice(anim(groom).layer_points(
                        li,
                        *frame,
                        layer.curves.points(),
                    ));
                }
            }
            match m.layers[li].as_mut() {
                Some(lm) => {
                    let frames = match (&self.source, &transforms) {
                        (Source::Sim(t), Some((h, b))) => {
                            let i = t.sim().layers.iter().position(|s| s.layer == li);
                            i.and_then(|i| {
                                sim::rotate_frames(
                                    lm.rest_frames(),
                                    t.sim().layer_transform(i, h, b).rotation,
                                )
                            })
                        }
                        _ => posed
                            .as_deref()
                            .map(|m| sim::posed_root_frames(m, &layer.roots)),
                    };
                    out[li].resize(cur.len(), 0.0);
                    moved += lm
                        .post_frame(cur, layer.curves.offsets(), frames, &mut out[li])
                        .map_err(err)?
                        .len();
                }
                None => out[li].clone_from(cur),
            }
        }
        Ok(moved)
    }
}
