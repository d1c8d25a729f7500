//! Bindings for the strand simulation: a groom's sim layers under a named
//! scalp motion. Thin: argument checks and conversions, then the core.

use crate::{err, WasmGroom};
use tuft_core::motion::MotionKind;
use tuft_core::sim::SimParams;
use tuft_core::simulation::GroomSim;
use wasm_bindgen::prelude::*;

/// The simulation of a groom's sim guides (see `tuft_core::simulation`).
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
