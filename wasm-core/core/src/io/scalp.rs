//! Which of a file's meshes is the scalp (shared by the USD and Alembic
//! readers, which both meet files with several meshes).

use super::document::DocLayer;
use super::mesh_repair::{self, RawMesh};
use super::ReadError;
use crate::mesh::closest::ClosestPoint;

/// A mesh a reader found: its path in the file, its faces as read, whether
/// the file marks it as the scalp, and its positions at each time code
/// (empty: not animated).
pub(super) struct FoundMesh {
    pub(super) path: String,
    pub(super) raw: RawMesh,
    pub(super) marked: bool,
    pub(super) samples: Vec<Vec<f32>>,
}

/// A scalp mesh and each layer's per-vertex density on it.
type ScalpAndDensities = (crate::PolyMesh, Vec<Vec<f32>>);

/// The scalp: the mesh marked `tuft:role = "scalp"`, else the mesh closest to
/// the curve roots (mean distance), else the only mesh.
pub(super) fn pick_scalp(
    meshes: Vec<FoundMesh>,
    layers: &[DocLayer],
    warnings: &mut Vec<String>,
) -> Result<Option<ScalpAndDensities>, ReadError> {
    if meshes.is_empty() {
        return Ok(None);
    }
    if let Some(i) = meshes.iter().position(|m| m.marked) {
        let Some(m) = meshes.into_iter().nth(i) else {
            return Ok(None);
        };
        return Ok(Some((mesh_repair::build(m.raw, warnings)?, m.samples)));
    }
    let mut best: Option<(f64, crate::PolyMesh, String, Vec<Vec<f32>>)> = None;
    let many = meshes.len() > 1;
    for m in meshes {
        let mut w = Vec::new();
        let Ok(mesh) = mesh_repair::build(m.raw.clone(), &mut w) else {
            if !many {
                return Ok(Some((mesh_repair::build(m.raw, warnings)?, m.samples)));
            }
            warnings.push(format!(
                "{}: mesh is not usable as a scalp; skipped",
                m.path
            ));
            continue;
        };
        let cp = ClosestPoint::new(&mesh);
        let mut sum = 0.0;
        let mut n = 0usize;
        for l in layers {
            for c in (0..l.curves.len()).step_by((l.curves.len() / 256).max(1)) {
                if let Some(s) = cp.project(l.curves.root(c)) {
                    sum += s.distance;
                    n += 1;
                }
            }
        }
        let d = if n == 0 { 0.0 } else { sum / n as f64 };
        if best.as_ref().is_none_or(|b| d < b.0) {
            warnings.extend(w);
            best = Some((d, mesh, m.path, m.samples));
        }
    }
    if let Some((_, mesh, path, samples)) = best {
        if many {
            warnings.push(format!("scalp: {path} (the mesh the roots lie closest to)"));
        }
        return Ok(Some((mesh, samples)));
    }
    Ok(None)
}
