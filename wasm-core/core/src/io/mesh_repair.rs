//! From a file's faces to a validated [`PolyMesh`]. Real scalps carry faces
//! that name a vertex twice or have no area; those are dropped with a
//! warning (the rest of the mesh is usable). Out-of-range indices and NaN
//! coordinates are errors, caught by the readers with the line or face.

use crate::mesh::PolyMesh;
use glam::DVec3;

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

/// Drops faces with repeated corners or no area (counted in `warnings`),
/// then validates the rest as a [`PolyMesh`].
pub fn build(raw: RawMesh, warnings: &mut Vec<String>) -> Result<PolyMesh, ReadError> {
    let RawMesh {
        face_offsets,
        face_vertices,
        positions,
    } = raw;
    if positions.len() % 3 != 0 {
        return Err(ReadError::Mesh(crate::MeshError::PositionsNotXyz {
            len: positions.len(),
        }));
    }
    let vc = positions.len() / 3;
    let pos = |v: u32| {
        let i = v as usize * 3;
        DVec3::new(
            positions[i] as f64,
            positions[i + 1] as f64,
            positions[i + 2] as f64,
        )
    };
    let mut offsets = Vec::with_capacity(face_offsets.len().max(1));
    offsets.push(0u32);
    let mut verts = Vec::with_capacity(face_vertices.len());
    let (mut repeated, mut small, mut degenerate) = (0usize, 0usize, 0usize);
    let mut face: Vec<u32> = Vec::new();
    for (f, w) in face_offsets.windows(2).enumerate() {
        let (a, b) = (w[0] as usize, w[1] as usize);
        if a > b || b > face_vertices.len() {
            return Err(ReadError::Invalid {
                what: format!(
                    "face {f}: corner range {a}..{b} is outside the {} corners",
                    face_vertices.len()
                ),
            });
        }
        face.clear();
        for &v in &face_vertices[a..b] {
            if v as usize >= vc {
                return Err(ReadError::Mesh(crate::MeshError::IndexOutOfRange {
                    face: f as u32,
                    index: v,
                    vertex_count: vc as u32,
                }));
            }
            // Consecutive repeats (a collapsed edge) are merged silently.
            if face.last() != Some(&v) {
                face.push(v);
            }
        }
        while face.len() > 1 && face.first() == face.last() {
            face.pop();
        }
        if face.len() < 3 {
            small += 1;
            continue;
        }
        if (1..face.len()).any(|i| face[..i].contains(&face[i])) {
            repeated += 1;
            continue;
        }
        let (area, perimeter) = crate::mesh::polygon_area(&face, pos);
        // Twice PolyMesh's own relative threshold, so no kept face trips it.
        if crate::mesh::is_degenerate(area, perimeter, 2.0) {
            degenerate += 1;
            continue;
        }
        verts.extend_from_slice(&face);
        offsets.push(verts.len() as u32);
    }
    for (n, what) in [
        (small, "with fewer than 3 distinct corners"),
        (repeated, "listing a vertex twice"),
        (degenerate, "with zero area"),
    ] {
        if n > 0 {
            warnings.push(format!("scalp: {n} face(s) {what} dropped"));
        }
    }
    Ok(PolyMesh::new(offsets, verts, positions)?)
}
