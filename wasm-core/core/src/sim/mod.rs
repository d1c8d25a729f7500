//! Strand simulation: the solver (`strand`), its colliders (`colliders`),
//! the demo's scalp motions (`motion`), a whole groom under a motion
//! (`groom`: [`GroomSim`]), the frames of a playback (`timeline`:
//! [`SimTimeline`]) and what a timeline draws of them, from the solver or a
//! file's time samples (`playback`: [`Playback`]). The parameters, root frames and errors live here.
//!
//! Strand dynamics for sim guides: a position-based solver with exact
//! inextensibility (dynamic follow-the-leader, Müller et al. 2012), bending
//! and shape stiffness from the rest shape, damping, roots pinned to a moving
//! scalp, and collisions against spheres, capsules and the scalp.
//!
//! One step per strand, root to tip, in one pass:
//! 1. Verlet prediction with gravity and velocity damping (the root is set
//!    to its frame's position: pinned exactly).
//! 2. Bending: the point is pulled towards where the rest shape puts it
//!    relative to its parent segment (the rest turn between consecutive
//!    segments, carried by the parent's current direction).
//! 3. Shape (and twist): the point is pulled towards its rest position in
//!    the root's moving frame, so a twisted root twists the strand.
//! 4. Follow-the-leader: the point is put back at its rest segment length
//!    from the parent, so segment lengths hold to rounding; the correction is
//!    fed back into the parent's velocity (the "dynamic" FTL damping).
//! 5. Collisions at that length: onto the nearest point of every collider it
//!    reaches and onto the outer side of the root's tangent plane (the
//!    scalp), each at the segment's length, in turn until neither moves it.
//!
//! Stiffnesses are given per step at 60 steps per second and converted for
//! any step, so the look holds from 24 to 60 steps per second. Everything
//! is sequential f32 arithmetic: the same input gives the same bits.

mod colliders;
mod groom;
pub mod motion;
mod playback;
mod strand;
mod timeline;

pub use colliders::{fit_capsule, fit_sphere, Collider};
pub use groom::{
    posed_root_frames, posed_scalp, post_sim_frame, rotate_frames, sim_owners, GroomSim, SimLayer,
};
pub use playback::{Playback, PlaybackError};
pub use strand::StrandSim;
pub use timeline::SimTimeline;

use glam::Quat;
use std::fmt;

/// Per-layer solver settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimParams {
    /// m/s², world space.
    pub gravity: [f32; 3],
    /// Velocity damping, 1/s (0 = none).
    pub damping: f32,
    /// Pull towards the rest turn between consecutive segments, per 1/60 s, in [0, 1].
    pub bend: f32,
    /// Pull towards the rest shape in the root's frame, per 1/60 s, in [0, 1].
    pub shape: f32,
    /// Follow-the-leader velocity correction in [0, 1] (0.9 in the paper).
    pub ftl_damping: f32,
    /// Distance kept from colliders and from the scalp's tangent plane, metres.
    pub margin: f32,
}

impl Default for SimParams {
    fn default() -> Self {
        SimParams {
            gravity: [0.0, -9.81, 0.0],
            damping: 2.0,
            bend: 0.35,
            shape: 0.02,
            ftl_damping: 0.9,
            margin: 0.002,
        }
    }
}

/// Where a strand's root is this step: position and orientation relative to rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RootFrame {
    pub position: [f32; 3],
    pub rotation: Quat,
}

/// What is wrong with a simulation request.
#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    /// `root_normals` must hold xyz per curve.
    NormalsLength { expected: usize, got: usize },
    /// A parameter is out of its range or not finite.
    BadParam {
        name: &'static str,
        value: f32,
        range: &'static str,
    },
    /// The time step must be finite and in (0, 0.1] seconds.
    BadStep { dt: f32 },
    /// One root frame per curve (or none, for the rest pose).
    RootsLength { expected: usize, got: usize },
    /// A root frame or a collider has a NaN or infinite value.
    NonFinite { what: &'static str, index: usize },
    /// New rest points must match the strands' layout.
    RestLength { expected: usize, got: usize },
    /// A segment of the rest shape has zero length.
    ZeroSegment { curve: usize, point: usize },
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NormalsLength { expected, got } => {
                write!(
                    f,
                    "simulation: {got} root-normal floats; expected {expected} (xyz per curve)"
                )
            }
            Self::BadParam { name, value, range } => {
                write!(
                    f,
                    "simulation parameter {name} = {value} is outside {range}"
                )
            }
            Self::BadStep { dt } => write!(f, "simulation time step {dt} s is not in (0, 0.1]"),
            Self::RootsLength { expected, got } => {
                write!(
                    f,
                    "simulation: {got} root frames; expected {expected} (one per curve) or none"
                )
            }
            Self::NonFinite { what, index } => {
                write!(f, "simulation: {what} {index} has a NaN or infinite value")
            }
            Self::RestLength { expected, got } => {
                write!(f, "simulation: {got} rest-point floats; expected {expected} (the strands' layout)")
            }
            Self::ZeroSegment { curve, point } => {
                write!(
                    f,
                    "simulation: curve {curve} has a zero-length segment ending at point {point}"
                )
            }
        }
    }
}

impl std::error::Error for SimError {}

impl SimParams {
    pub fn validate(&self) -> Result<(), SimError> {
        let check = |name, value: f32, lo: f32, hi: f32, range| {
            if value.is_finite() && value >= lo && value <= hi {
                Ok(())
            } else {
                Err(SimError::BadParam { name, value, range })
            }
        };
        for (i, g) in self.gravity.iter().enumerate() {
            check(
                ["gravity.x", "gravity.y", "gravity.z"][i],
                *g,
                -1000.0,
                1000.0,
                "[-1000, 1000] m/s²",
            )?;
        }
        check("damping", self.damping, 0.0, 1000.0, "[0, 1000] 1/s")?;
        check("bend", self.bend, 0.0, 1.0, "[0, 1]")?;
        check("shape", self.shape, 0.0, 1.0, "[0, 1]")?;
        check("ftl_damping", self.ftl_damping, 0.0, 1.0, "[0, 1]")?;
        check("margin", self.margin, 0.0, 1.0, "[0, 1] m")
    }
}

#[cfg(test)]
mod share_tests;
#[cfg(test)]
mod simulation_tests;
#[cfg(test)]
mod tests;
