//! Bindings for the strand simulation and playback: a groom's sim layers
//! under a named scalp motion, and the frames a timeline seeks
//! (`tuft_core::sim::Playback`). Argument conversions, then the core.

use crate::params::WasmSimParams;
use crate::{err, WasmGroom, WasmStyleMover};
use tuft_core::share::Share;
use tuft_core::sim::motion::MotionKind;
use tuft_core::sim::{GroomSim, Playback};
use wasm_bindgen::prelude::*;

/// The simulation of a groom's sim guides (see `tuft_core::sim`).
#[wasm_bindgen]
pub struct WasmGroomSim {
    inner: GroomSim,
}

fn params_of(p: Option<WasmSimParams>) -> tuft_core::sim::SimParams {
    p.map(|p| p.0).unwrap_or_default()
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
    /// Sets up the simulation of every sim layer at rest (`params`: the core's defaults when absent).
    pub fn simulation(&self, params: Option<WasmSimParams>) -> Result<WasmGroomSim, JsError> {
        Ok(WasmGroomSim {
            inner: GroomSim::new(self.groom(), params_of(params)).map_err(err)?,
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

    /// Sets a layer's parameters.
    #[wasm_bindgen(js_name = setParams)]
    pub fn set_params(&mut self, i: usize, params: &WasmSimParams) -> Result<(), JsError> {
        let p = params.0;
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

/// Frames of a groom's sim guides over time (`tuft_core::sim::Playback`).
#[wasm_bindgen]
pub struct WasmPlayback {
    inner: Playback,
}

#[wasm_bindgen]
impl WasmGroom {
    /// A playback of the solver: `frames` frames of the motion named
    /// `motion` at `fps` (`params`: the core's defaults when absent).
    pub fn playback(
        &self,
        motion_name: &str,
        fps: f32,
        frames: usize,
        params: Option<WasmSimParams>,
    ) -> Result<WasmPlayback, JsError> {
        let inner = Playback::solver(
            &self.styled,
            motion(motion_name)?,
            fps,
            frames,
            params_of(params),
        )
        .map_err(err)?;
        Ok(WasmPlayback { inner })
    }

    /// Part `index` of `of` of [`Self::playback`]: the sim layers that part
    /// plays (`tuft_core::sim::Playback::solver_share`).
    #[wasm_bindgen(js_name = playbackShare)]
    pub fn playback_share(
        &self,
        motion_name: &str,
        fps: f32,
        frames: usize,
        params: Option<WasmSimParams>,
        index: usize,
        of: usize,
    ) -> Result<WasmPlayback, JsError> {
        let share = Share::new(index, of).map_err(err)?;
        let (motion, params) = (motion(motion_name)?, params_of(params));
        let inner = Playback::solver_share(&self.styled, motion, fps, frames, params, share);
        Ok(WasmPlayback {
            inner: inner.map_err(err)?,
        })
    }

    /// A playback of the file's time samples (error when it has none).
    #[wasm_bindgen(js_name = cachePlayback)]
    pub fn cache_playback(&self) -> Result<WasmPlayback, JsError> {
        Ok(WasmPlayback {
            inner: Playback::cache(&self.styled).map_err(err)?,
        })
    }

    /// Part `index` of `of` of [`Self::cache_playback`].
    #[wasm_bindgen(js_name = cachePlaybackShare)]
    pub fn cache_playback_share(&self, index: usize, of: usize) -> Result<WasmPlayback, JsError> {
        let share = Share::new(index, of).map_err(err)?;
        Ok(WasmPlayback {
            inner: Playback::cache_share(&self.styled, share).map_err(err)?,
        })
    }

    /// Frames of the file's animation (0 when still).
    #[wasm_bindgen(getter, js_name = animationFrames)]
    pub fn animation_frames(&self) -> usize {
        self.styled.animation.frames()
    }
    /// Time codes per second of the file's animation.
    #[wasm_bindgen(getter, js_name = animationFps)]
    pub fn animation_fps(&self) -> f64 {
        self.styled.animation.fps
    }
    /// Time codes of the file's animation.
    #[wasm_bindgen(js_name = animationTimes)]
    pub fn animation_times(&self) -> Vec<f64> {
        self.styled.animation.times.clone()
    }
}

#[wasm_bindgen]
impl WasmPlayback {
    #[wasm_bindgen(getter)]
    pub fn frame(&self) -> usize {
        self.inner.frame()
    }
    #[wasm_bindgen(getter, js_name = frameCount)]
    pub fn frame_count(&self) -> usize {
        self.inner.frame_count()
    }
    #[wasm_bindgen(getter)]
    pub fn fps(&self) -> f32 {
        self.inner.fps()
    }
    /// Whether the frames come from the file rather than the solver.
    #[wasm_bindgen(getter, js_name = isCache)]
    pub fn is_cache(&self) -> bool {
        self.inner.is_cache()
    }
    /// The groom layers this playback plays (every sim layer, or a share's).
    pub fn layers(&self) -> Vec<u32> {
        self.inner.layers().into_iter().map(|l| l as u32).collect()
    }
    /// Goes to `frame` (clamped); returns the solver steps it took.
    pub fn seek(&mut self, frame: usize) -> Result<usize, JsError> {
        self.inner.seek(frame).map_err(err)
    }
    /// The sim guides of groom layer `layer` at the current frame.
    pub fn points(&self, groom: &WasmGroom, layer: usize) -> Result<Vec<f32>, JsError> {
        self.inner.points(&groom.styled, layer).map_err(err)
    }
    /// The style guides of groom layer `layer` at the current frame as `mover` styles it
    /// (`Playback::style_points`).
    #[wasm_bindgen(js_name = stylePoints)]
    pub fn style_points(
        &self,
        groom: &WasmGroom,
        mover: &WasmStyleMover,
        layer: usize,
    ) -> Result<Vec<f32>, JsError> {
        let r = self.inner.style_points(&groom.styled, &mover.inner, layer);
        r.map_err(err)
    }
    /// Root normals (xyz per curve) of groom layer `layer` at the current frame.
    #[wasm_bindgen(js_name = rootNormals)]
    pub fn root_normals(&self, groom: &WasmGroom, layer: usize) -> Result<Vec<f32>, JsError> {
        self.inner.root_normals(&groom.styled, layer).map_err(err)
    }
    /// The scalp's vertex normals at the current frame.
    #[wasm_bindgen(js_name = scalpNormals)]
    pub fn scalp_normals(&self, groom: &WasmGroom) -> Result<Vec<f32>, JsError> {
        self.inner.scalp_normals(&groom.styled).map_err(err)
    }
    /// The scalp's positions at the current frame.
    pub fn scalp(&self, groom: &WasmGroom) -> Vec<f32> {
        self.inner.scalp(&groom.styled)
    }
    /// Pre-simulation mode: the mover's output becomes the rest the solver runs from; back to frame 0.
    #[wasm_bindgen(js_name = setRest)]
    pub fn set_rest(&mut self, mover: &WasmStyleMover) -> Result<(), JsError> {
        self.inner.set_rest(&mover.inner).map_err(err)
    }
    /// Pre-simulation mode: the mover's output becomes the rest the solver pulls toward from the next step on; the frame stays.
    pub fn restyle(&mut self, mover: &WasmStyleMover) -> Result<(), JsError> {
        self.inner.restyle(&mover.inner).map_err(err)
    }
    /// Sets the solver parameters of simulated layer `i` and starts over at frame 0.
    #[wasm_bindgen(js_name = setParams)]
    pub fn set_params(
        &mut self,
        groom: &WasmGroom,
        i: usize,
        params: &WasmSimParams,
    ) -> Result<(), JsError> {
        let r = self.inner.set_params(&groom.styled, i, params.0);
        r.map_err(err)
    }
    /// Post-simulation mode: styles the current frame into `mover` (see
    /// `Playback::apply_to`); returns how many sim guides the sculpt moved.
    #[wasm_bindgen(js_name = applyTo)]
    pub fn apply_to(
        &self,
        groom: &WasmGroom,
        mover: &mut WasmStyleMover,
    ) -> Result<usize, JsError> {
        self.inner
            .apply_to(&groom.styled, &mut mover.inner)
            .map_err(err)
    }
    /// Post-simulation mode: styles sim layer `layer`, which another part of
    /// a shared playback plays, from its `points` at this frame (see
    /// `Playback::apply_given`); returns how many sim guides the sculpt moved.
    #[wasm_bindgen(js_name = applyGiven)]
    pub fn apply_given(
        &self,
        groom: &WasmGroom,
        mover: &mut WasmStyleMover,
        layer: usize,
        points: &[f32],
    ) -> Result<usize, JsError> {
        self.inner
            .apply_given(&groom.styled, &mut mover.inner, layer, points)
            .map_err(err)
    }
}
