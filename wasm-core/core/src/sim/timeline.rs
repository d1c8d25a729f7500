//! A simulation laid out on the frames of one motion, with snapshots so
//! that seeking is cheap and bitwise the frames playing gives.
use super::GroomSim;
use crate::sim::motion::{MotionKind, Rigid};
use crate::sim::{SimError, SimParams};

/// A simulation laid out on frames `0..frames` of one motion at `fps`, with
/// snapshots every `every` frames so that scrubbing back costs at most
/// `every` steps and playing on costs one. Deterministic: a frame reached by
/// seeking is bitwise the frame reached by playing.
#[derive(Clone, Debug)]
pub struct SimTimeline {
    pub kind: MotionKind,
    pub fps: f32,
    pub frames: usize,
    pub every: usize,
    sim: GroomSim,
    frame: usize,
    snapshots: Vec<(usize, GroomSim)>,
}

impl SimTimeline {
    /// `sim` at rest is frame 0.
    pub fn new(sim: GroomSim, kind: MotionKind, fps: f32, frames: usize) -> Result<Self, SimError> {
        if !(fps.is_finite() && (10.0..=480.0).contains(&fps)) {
            return Err(SimError::BadParam {
                name: "frame rate",
                value: fps,
                range: "[10, 480] frames per second",
            });
        }
        if frames == 0 || frames > 100_000 {
            return Err(SimError::BadParam {
                name: "frame count",
                value: frames as f32,
                range: "[1, 100000] frames",
            });
        }
        Ok(Self {
            kind,
            fps,
            frames,
            every: 8,
            snapshots: vec![(0, sim.clone())],
            sim,
            frame: 0,
        })
    }

    pub fn frame(&self) -> usize {
        self.frame
    }
    pub fn sim(&self) -> &GroomSim {
        &self.sim
    }
    /// Time of frame `f` in seconds.
    pub fn time(&self, f: usize) -> f32 {
        f as f32 / self.fps
    }
    /// Head and body transforms at the current frame.
    pub fn transforms(&self) -> (Rigid, Rigid) {
        self.sim.transforms(self.kind, self.time(self.frame))
    }

    /// Pre-simulation: makes `points` (per groom layer) the rest every sim
    /// layer runs from, and starts over at frame 0.
    pub fn set_rest_points(&mut self, points: &[Vec<f32>]) -> Result<(), SimError> {
        let mut start = self.snapshots[0].1.clone();
        start.set_rest_points(points)?;
        self.sim = start.clone();
        self.snapshots = vec![(0, start)];
        self.frame = 0;
        Ok(())
    }

    /// A rest that changes over time: from the next step on the solver
    /// pulls the strands toward `points` (per groom layer) from where they
    /// are; the frame and the snapshots stay (each holds the rest it was
    /// made with, so seeking back replays the rest as it was then, not as
    /// it changed: a caller that changes the rest per frame starts over
    /// with [`Self::set_rest_points`] to go back).
    pub fn restyle(&mut self, points: &[Vec<f32>]) -> Result<(), SimError> {
        self.sim.set_rest_shapes(points, false)
    }

    /// Sets a layer's solver parameters and starts over at frame 0.
    pub fn set_params(&mut self, layer: usize, params: SimParams) -> Result<(), SimError> {
        params.validate()?;
        let mut start = self.snapshots[0].1.clone();
        if let Some(l) = start.layers.get_mut(layer) {
            l.sim.params = params;
        }
        self.sim = start.clone();
        self.snapshots = vec![(0, start)];
        self.frame = 0;
        Ok(())
    }

    /// Goes to frame `f` (clamped to the range); returns the steps it took.
    pub fn seek(&mut self, f: usize) -> Result<usize, SimError> {
        let f = f.min(self.frames - 1);
        // The nearest kept state at or before `f`: a snapshot, or where we are.
        let (k, s) = self
            .snapshots
            .iter()
            .rev()
            .find(|(k, _)| *k <= f)
            .expect("frame 0 is always kept");
        if f < self.frame || *k > self.frame {
            self.frame = *k;
            self.sim = s.clone();
        }
        let mut steps = 0;
        let dt = 1.0 / self.fps;
        while self.frame < f {
            let next = self.frame + 1;
            self.sim.step(self.kind, self.time(next), dt)?;
            self.frame = next;
            steps += 1;
            if next % self.every == 0 && self.snapshots.iter().all(|(k, _)| *k != next) {
                let at = self.snapshots.partition_point(|(k, _)| *k < next);
                self.snapshots.insert(at, (next, self.sim.clone()));
            }
        }
        Ok(steps)
    }
}
