//! From a file's faces to Tuft's working copy of the mesh. Real scalps are
//! rarely clean manifolds; every topological defect is repaired with a
//! warning per kind (see [`crate::mesh::repair`]). Out-of-range indices and
//! NaN coordinates are errors, caught by the readers with the line or face.

use crate::mesh::PolyMesh;

use super::ReadError;

/// Faces as a file lists them: `face_offsets` (starting at 0) into
/// `face_vertices`, and xyz `positions`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RawMesh {
    pub face_offsets: Vec<u32>,
    pub face_vertices: Vec<u32>,
    pub positions: Vec<f32>,
}

impl RawMesh {
    /// Closes the face whose corners were pushed since the last call.
    pub fn end_face(&mut self) {
        if self.face_offsets.is_empty() {
            self.face_offsets.push(0);
        }
        self.face_offsets.push(self.face_vertices.len() as u32);
    }
}

/// Tuft's working copy of the file's mesh ([`crate::mesh::repair`]): one
/// warning per kind of repair in `warnings`; errors only for what no repair
/// can fix (non-finite points, indices out of range, malformed offsets).
pub fn build(raw: RawMesh, warnings: &mut Vec<String>) -> Result<PolyMesh, ReadError> {
    let RawMesh {
        face_offsets,
        face_vertices,
        positions,
    } = raw;
    let (mesh, report) = PolyMesh::repaired(face_offsets, face_vertices, positions)?;
    warnings.extend(report.warnings());
    Ok(mesh)
}
