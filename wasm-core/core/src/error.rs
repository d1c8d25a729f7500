//! Typed errors. Each variant carries the data that names what is wrong, and
//! `Display` turns it into one line a user can act on.

use std::fmt;

/// What is wrong with a polygon mesh.
#[derive(Debug, Clone, PartialEq)]
pub enum MeshError {
    /// `positions.len()` is not a multiple of 3.
    PositionsNotXyz { len: usize },
    /// The mesh has no vertices or no faces.
    Empty,
    /// `face_offsets` must start at 0, never decrease and end at `face_vertices.len()`.
    BadFaceOffsets { reason: &'static str },
    /// A vertex coordinate is NaN or infinite.
    NonFiniteVertex { vertex: u32 },
    /// A face has fewer than three corners.
    FaceTooSmall { face: u32, degree: u32 },
    /// A face refers to a vertex that does not exist.
    IndexOutOfRange {
        face: u32,
        index: u32,
        vertex_count: u32,
    },
    /// A face lists the same vertex twice.
    RepeatedIndex { face: u32, vertex: u32 },
    /// A face has (numerically) zero area.
    DegenerateFace { face: u32 },
    /// An edge is shared by more than two faces.
    NonManifoldEdge { a: u32, b: u32, faces: u32 },
    /// Two faces traverse an edge in the same direction (flipped orientation).
    InconsistentOrientation { a: u32, b: u32 },
    /// More elements than the 32-bit indices of the format allow.
    TooLarge { what: &'static str, count: usize },
    /// Points for the mesh's vertices (a pose) of the wrong length.
    PositionCount { expected: usize, got: usize },
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::PositionsNotXyz { len } => {
                write!(f, "mesh positions: {len} floats is not a multiple of 3 (x, y, z per vertex)")
            }
            Self::Empty => write!(f, "mesh is empty (no vertices or no faces)"),
            Self::BadFaceOffsets { reason } => write!(f, "mesh face offsets: {reason}"),
            Self::NonFiniteVertex { vertex } => write!(f, "mesh vertex {vertex} has a NaN or infinite coordinate"),
            Self::FaceTooSmall { face, degree } => {
                write!(f, "mesh face {face} has {degree} corners; a face needs at least 3")
            }
            Self::IndexOutOfRange { face, index, vertex_count } => write!(
                f,
                "mesh face {face} refers to vertex {index}, but the mesh has {vertex_count} vertices"
            ),
            Self::RepeatedIndex { face, vertex } => write!(f, "mesh face {face} lists vertex {vertex} twice"),
            Self::DegenerateFace { face } => write!(f, "mesh face {face} is degenerate (zero area)"),
            Self::NonManifoldEdge { a, b, faces } => {
                write!(f, "mesh edge {a}-{b} is non-manifold: shared by {faces} faces")
            }
            Self::InconsistentOrientation { a, b } => write!(
                f,
                "mesh edge {a}-{b} is traversed in the same direction by two faces (inconsistent orientation)"
            ),
            Self::TooLarge { what, count } => write!(f, "mesh has {count} {what}, more than 32-bit indices allow"),
            Self::PositionCount { expected, got } => {
                write!(f, "mesh pose has {got} coordinates; the mesh's vertices need {expected}")
            }
        }
    }
}

impl std::error::Error for MeshError {}

/// What is wrong with a curve set.
#[derive(Debug, Clone, PartialEq)]
pub enum CurveError {
    PointsNotXyz { len: usize },
    BadOffsets { reason: &'static str },
    NonFinitePoint { curve: u32, point: u32 },
    TooFewPoints { curve: u32, points: u32 },
}

impl fmt::Display for CurveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::PointsNotXyz { len } => {
                write!(f, "curve points: {len} floats is not a multiple of 3")
            }
            Self::BadOffsets { reason } => write!(f, "curve offsets: {reason}"),
            Self::NonFinitePoint { curve, point } => {
                write!(
                    f,
                    "curve {curve} point {point} has a NaN or infinite coordinate"
                )
            }
            Self::TooFewPoints { curve, points } => {
                write!(
                    f,
                    "curve {curve} has {points} point(s); a curve needs at least 2"
                )
            }
        }
    }
}

impl std::error::Error for CurveError {}

/// Errors of groom-level operations.
#[derive(Debug, Clone, PartialEq)]
pub enum GroomError {
    Mesh(MeshError),
    Curves {
        layer: String,
        error: CurveError,
    },
    /// A parameter is outside its documented range.
    InvalidParameter {
        name: &'static str,
        value: f64,
        expected: &'static str,
    },
    /// A layer has no curves where curves are required.
    EmptyLayer {
        layer: String,
    },
    /// A layer index does not exist.
    NoSuchLayer {
        index: usize,
        layers: usize,
    },
    /// A per-vertex array does not match the scalp.
    LengthMismatch {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    /// Too many elements for a 16-bit guide index or a sane memory budget.
    TooMany {
        what: &'static str,
        count: u64,
        limit: u64,
    },
    /// A layer name that cannot be used (empty, or another layer's).
    LayerName {
        name: String,
        why: &'static str,
    },
    /// A layer split that cannot be made (what was chosen, or the layer).
    Split {
        layer: String,
        why: String,
    },
    /// A curve index (a sim guide, a style guide) that the layer does not have.
    NoSuchCurve {
        what: &'static str,
        index: usize,
        layer: usize,
        count: usize,
    },
    /// A mover was asked for before any style guide was chosen.
    NoStyleGuides,
}

impl fmt::Display for GroomError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Mesh(e) => write!(f, "scalp: {e}"),
            Self::Curves { layer, error } => write!(f, "layer '{layer}': {error}"),
            Self::InvalidParameter {
                name,
                value,
                expected,
            } => {
                write!(f, "parameter '{name}' is {value}; expected {expected}")
            }
            Self::EmptyLayer { layer } => write!(f, "layer '{layer}' has no curves"),
            Self::NoSuchLayer { index, layers } => {
                write!(
                    f,
                    "layer index {index} does not exist (the groom has {layers} layers)"
                )
            }
            Self::LengthMismatch {
                what,
                expected,
                got,
            } => {
                write!(f, "{what}: expected {expected} values, got {got}")
            }
            Self::TooMany { what, count, limit } => {
                write!(f, "{count} {what} is more than the limit of {limit}")
            }
            Self::LayerName { name, why } => write!(f, "layer name {name:?}: {why}"),
            Self::Split { layer, why } => write!(f, "cannot split layer '{layer}': {why}"),
            Self::NoSuchCurve {
                what,
                index,
                layer,
                count,
            } => write!(
                f,
                "{what} {index} does not exist (layer {layer} has {count})"
            ),
            Self::NoStyleGuides => write!(
                f,
                "no style guides: choose them first (selectStyleGuides, or a file's own)"
            ),
        }
    }
}

impl std::error::Error for GroomError {}

impl From<MeshError> for GroomError {
    fn from(e: MeshError) -> Self {
        Self::Mesh(e)
    }
}

/// Checks that a float parameter is finite and within `[lo, hi]`.
pub fn check_range(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    expected: &'static str,
) -> Result<(), GroomError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(GroomError::InvalidParameter {
            name,
            value,
            expected,
        })
    }
}
