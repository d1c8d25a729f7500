//! Vertex and face tangent frames and discrete Levi-Civita transport
//! (algorithms.md §3.2).
//!
//! A frame is `[t1 t2 n]`, right-handed (`t2 = n × t1`). A tangent vector `d`
//! is the complex number `t1·d + i t2·d`. Transport from a vertex to a face is
//! the rotation `Q(n_v → n_f)` (minimal arc) read in the two frames, a unit
//! complex number `ρ`.

use crate::rotation::rotate_min_arc;
use faer::c64;
use glam::DVec3;

/// Per-vertex normals and tangent frames.
#[derive(Clone, Debug, Default)]
pub struct Frames {
    pub normal: Vec<DVec3>,
    pub t1: Vec<DVec3>,
    pub t2: Vec<DVec3>,
}

/// `t1` = `hint` projected on the plane ⟂ `n` (normalised); falls back to a
/// projected world axis when `hint` is (nearly) parallel to `n`.
pub fn face_tangents(n: DVec3, hint: DVec3) -> (DVec3, DVec3) {
    let t = tangent_from(n, hint);
    (t, n.cross(t))
}

pub fn tangent_from(n: DVec3, hint: DVec3) -> DVec3 {
    let p = hint - n * n.dot(hint);
    if p.length_squared() > 1e-24 * hint.length_squared().max(1e-300) && p.length_squared() > 0.0 {
        return p.normalize();
    }
    let axis = if n.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    (axis - n * n.dot(axis)).normalize()
}

impl Frames {
    /// Frames from normals and, per vertex, a tangent hint (e.g. an outgoing edge).
    pub fn from_normals_and_hints(normal: Vec<DVec3>, hints: &[DVec3]) -> Self {
        let t1: Vec<DVec3> = normal
            .iter()
            .zip(hints)
            .map(|(&n, &h)| tangent_from(n, h))
            .collect();
        let t2 = normal.iter().zip(&t1).map(|(n, t)| n.cross(*t)).collect();
        Self { normal, t1, t2 }
    }

    /// Frames of a surface: vector-area normals and the first outgoing edge
    /// (the next vertex in the first face that lists the vertex).
    pub fn of_surface<S: super::Surface>(s: &S) -> Self {
        let n = s.vertex_count();
        let mut normal = vec![DVec3::ZERO; n];
        let mut hint = vec![DVec3::ZERO; n];
        let mut seen = vec![false; n];
        for f in 0..s.face_count() {
            let vs = s.face(f);
            let k = vs.len();
            let mut a = DVec3::ZERO;
            for i in 0..k {
                a += s.position(vs[i]).cross(s.position(vs[(i + 1) % k]));
            }
            for i in 0..k {
                let v = vs[i] as usize;
                normal[v] += 0.5 * a;
                if !seen[v] {
                    seen[v] = true;
                    hint[v] = s.position(vs[(i + 1) % k]) - s.position(vs[i]);
                }
            }
        }
        for x in &mut normal {
            *x = x.try_normalize().unwrap_or(DVec3::Z);
        }
        Self::from_normals_and_hints(normal, &hint)
    }
}

/// Transport `ρ` from the frame `(n_v, t1_v)` to the frame `(n_f, t1_f, t2_f)`:
/// multiplying tangent coordinates in the first frame by `ρ` gives the
/// coordinates of the transported vector in the second.
pub fn transport(n_v: DVec3, t1_v: DVec3, n_f: DVec3, t1_f: DVec3, t2_f: DVec3) -> c64 {
    let w = rotate_min_arc(n_v, n_f, t1_v);
    c64::new(w.dot(t1_f), w.dot(t2_f))
}

/// Complex tangent coordinates of `d` in the frame `(t1, t2)`.
#[inline]
#[cfg(test)]
pub fn to_complex(d: DVec3, t1: DVec3, t2: DVec3) -> c64 {
    c64::new(t1.dot(d), t2.dot(d))
}

impl Frames {
    /// Frames of a validated mesh, using its own (area-weighted) vertex normals,
    /// so they agree bitwise with [`crate::mesh::PolyMesh::triangle_normal`].
    pub fn of_polymesh(mesh: &crate::mesh::PolyMesh) -> Self {
        let n = mesh.vertex_count();
        let mut hint = vec![DVec3::X; n];
        let mut seen = vec![false; n];
        for f in 0..mesh.face_count() {
            let vs = mesh.topology().face(f);
            for i in 0..vs.len() {
                let v = vs[i] as usize;
                if !seen[v] {
                    seen[v] = true;
                    hint[v] = mesh.position(vs[(i + 1) % vs.len()]) - mesh.position(vs[i]);
                }
            }
        }
        Self::from_normals_and_hints(mesh.vertex_normals().to_vec(), &hint)
    }
}
