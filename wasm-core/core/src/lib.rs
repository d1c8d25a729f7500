//! Tuft core: the geometry and numerics of a hair/fur groom, in plain Rust.
//!
//! This crate never depends on wasm-bindgen; the `tuft-wasm` crate is the only
//! place that knows about JavaScript. Data is flat (offsets + interleaved xyz),
//! so it crosses into typed arrays without reshaping.
//!
//! Data flows one way: demo generator (or a file) → [`groom::Groom`] →
//! style guides ([`kmeans`]) → render-hair roots ([`scatter`]) bound to sim
//! guides ([`kernel_interpolation`]) → GPU instance buffers ([`render_hairs`]).

pub mod brush;
pub mod curves;
pub mod demo;
pub mod error;
pub mod floor;
pub mod groom;
pub mod interpolation;
pub mod io;
pub mod kernel_interpolation;
pub mod kmeans;
pub mod mesh;
pub mod metrics;
pub mod operators;
pub mod pick;
pub mod progress;
pub mod render_hairs;
pub mod rng;
pub mod scatter;
pub mod sim;
pub mod split;
pub mod style_mover;

pub use curves::CurveSet;
pub use error::{CurveError, GroomError, MeshError};
pub use groom::{Groom, Layer, Role, RootBindings, Scope};
pub use mesh::PolyMesh;
pub use progress::Progress;
