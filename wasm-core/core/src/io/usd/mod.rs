//! USD `.usda`, `.usdc` and `.usdz` through the `openusd` crate, at the
//! layer level (one file, no composition arcs to other files).
//!
//! Reading follows the Tuft convention (README, "The Tuft USD convention")
//! and also takes foreign files: every `BasisCurves` prim becomes a layer
//! named after the prim, its scope from the nearest ancestor named head, eye,
//! face or body (else head); cubic curves (bezier, bspline, catmullRom) are
//! evaluated to points; the mesh marked `tuft:role = "scalp"`, else the mesh
//! the curve roots lie closest to, is the scalp. Transforms (`xformOp:*`) are
//! applied, so points come out in world space.
//!
//! Files: `open` (bytes to a layer, with the guards against corrupt files),
//! `values` (fields and attribute values), `xform` (transforms), `cubic`
//! (cubic curves to points), `read` (a layer to a document), `write`
//! (documents to `.usda`/`.usdc`/`.usdz`, whole or streamed).

use std::io::Cursor;

use glam::{DMat4, DQuat, DVec3};
use openusd::sdf::{self, AbstractData, ChildrenKey, FieldKey, Specifier, Value};

use super::document::{DocLayer, Document};
use super::mesh_repair::RawMesh;
use super::scalp::{pick_scalp, FoundMesh};
use super::strands::Strands;
use super::{Format, ReadError};
use crate::groom::{Role, Scope};

mod cubic;
mod emotes;
mod notes;
mod open;
mod read;
mod values;
mod xform;

pub use cubic::CUBIC_SAMPLES;
use cubic::*;
use open::*;
use values::*;
use xform::*;

pub use read::read;

mod write;
pub(crate) use write::layer_width;
pub use write::{
    identifier, write_streaming, write_usda, write_usdc, write_usdz, Deferred, DeferredLayer,
};
