//! Tuft core: the geometry and numerics of a hair/fur groom, in plain Rust.
//!
//! This crate never depends on wasm-bindgen; the `tuft-wasm` crate is the only
//! place that knows about JavaScript. Data is flat (offsets + interleaved xyz),
//! so it crosses into typed arrays without reshaping.
//!
//! Data flows one way: demo generator (or a file) → [`Groom`] → style guides
//! ([`style_guides`], by [`kmeans`]) → render-hair roots scattered and bound
//! to sim guides → GPU instance buffers ([`render_hairs`]). A session edits a
//! [`StyledGroom`] through a [`GroomMover`] (the hair style mover,
//! [`style_mover`]); a timeline plays a [`Playback`] ([`sim`]).

pub mod brush;
pub mod compare;
mod curves;
pub mod demo;
pub mod emote;
mod error;
pub mod floor;
pub mod groom;
pub mod interpolation;
pub mod io;
mod kernel_interpolation;
pub mod kmeans;
pub mod mesh;
#[cfg(test)]
mod metrics;
mod operators;
pub mod pick;
pub mod progress;
pub mod render_hairs;
mod rng;
mod rotation;
mod scatter;
pub mod share;
pub mod sim;
pub mod split;
pub mod style_guides;
pub mod style_mover;
pub mod styled;

// The public surface: the modules above marked `pub` (each documents its
// own types), and these names at the root. The rest (curves, errors,
// kernel interpolation, metrics, the surface operators, the random numbers,
// the minimal-arc rotation, scattering) are the core's own workings; their
// types reach users through these re-exports and the public modules.
pub use curves::CurveSet;
pub use error::{check_range, CurveError, GroomError, MeshError};
pub use groom::{Groom, Layer, Role, RootBindings, Scope};
pub use io::Document;
pub use mesh::PolyMesh;
pub use pick::PickScene;
pub use progress::Progress;
pub use rotation::MAX_TURN_DEG;
pub use sim::{GroomSim, Playback, PlaybackError, SimParams};
pub use style_mover::{MoverOptions, StyleMover};
pub use styled::{GroomMover, StyledGroom};
