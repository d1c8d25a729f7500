//! Polygon meshes with faces of any degree, stored flat.
//!
//! Connectivity ([`Topology`]: face offsets + face vertex indices) is kept
//! apart from geometry (positions, xyz interleaved `f32`). Faces are CCW
//! around the outward normal; hair grows along `+n`.
//!
//! Derived data used everywhere (fan triangulation for closest-point queries
//! and the GPU, face vector areas, vertex normals) is computed once in
//! [`PolyMesh::new`], after validation.

pub mod closest;
#[cfg(test)]
pub(crate) mod nasty;
pub mod repair;

use crate::error::MeshError;

use glam::DVec3;
use std::collections::HashMap;
use std::sync::Arc;

/// Face connectivity: face `f` owns `face_vertices[face_offsets[f]..face_offsets[f + 1]]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Topology {
    face_offsets: Vec<u32>,
    face_vertices: Vec<u32>,
    vertex_count: u32,
}

impl Topology {
    pub fn face_count(&self) -> usize {
        self.face_offsets.len() - 1
    }
    pub fn vertex_count(&self) -> usize {
        self.vertex_count as usize
    }
    pub fn face(&self, f: usize) -> &[u32] {
        &self.face_vertices[self.face_offsets[f] as usize..self.face_offsets[f + 1] as usize]
    }
    pub fn face_offsets(&self) -> &[u32] {
        &self.face_offsets
    }
    pub fn face_vertices(&self) -> &[u32] {
        &self.face_vertices
    }
}

/// A validated polygon mesh with its derived fan triangulation and normals.
#[derive(Clone, Debug)]
pub struct PolyMesh {
    topology: Topology,
    positions: Vec<f32>,
    /// Fan triangles `(v0, v_i, v_{i+1})` of every face, in face order.
    triangles: Vec<[u32; 3]>,
    /// Face of each triangle.
    triangle_face: Vec<u32>,
    /// Vector area of each face, `½ Σ x_i × x_{i+1}`.
    face_vector_areas: Vec<DVec3>,
    /// Area-weighted vertex normals (unit).
    vertex_normals: Vec<DVec3>,
    /// The mesh as its file had it, when this is Tuft's repaired working copy of it.
    source: Option<Arc<SourceMesh>>,
}

/// A mesh as a file had it, kept beside the repaired working copy: writers
/// write it, and per-vertex data of the file (time samples) is carried to
/// the working copy through `vertex_source`.
#[derive(Clone, Debug, PartialEq)]
pub struct SourceMesh {
    pub topology: Topology,
    pub positions: Vec<f32>,
    /// The file vertex each working vertex came from.
    pub vertex_source: Vec<u32>,
}

impl SourceMesh {
    /// Per-vertex xyz of the file's vertices, carried to the working copy's.
    pub fn to_working(&self, file_xyz: &[f32]) -> Vec<f32> {
        let mut out = Vec::with_capacity(3 * self.vertex_source.len());
        for &s in &self.vertex_source {
            let i = 3 * s as usize;
            out.extend_from_slice(&file_xyz[i..i + 3]);
        }
        out
    }
}

/// Union–find root with path halving (connected components of faces and
/// regions share it).
pub fn find_root(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        parent[x as usize] = parent[parent[x as usize] as usize];
        x = parent[x as usize];
    }
    x
}

/// Vector area (half the sum of edge cross products) and perimeter of a
/// polygon given by vertex indices and a position lookup.
pub fn polygon_area(face: &[u32], pos: impl Fn(u32) -> DVec3) -> (DVec3, f64) {
    let k = face.len();
    let mut a = DVec3::ZERO;
    let mut perimeter = 0.0;
    for i in 0..k {
        let (p, q) = (pos(face[i]), pos(face[(i + 1) % k]));
        a += p.cross(q);
        perimeter += (q - p).length();
    }
    (0.5 * a, perimeter)
}

/// The degenerate-face test: area at most `1e-12 · slack` of the squared
/// perimeter (a relative threshold), or no perimeter at all.
pub fn is_degenerate(area: DVec3, perimeter: f64, slack: f64) -> bool {
    area.length() <= 1e-12 * slack * perimeter * perimeter || perimeter == 0.0
}

/// Triangulates a polygon with vector area `area`: the fan from its first
/// corner when every fan triangle faces the polygon's way (convex faces,
/// and so every quad and triangle of a clean mesh), else ear clipping in
/// the polygon's plane, so a concave n-gon's triangles cover it and nothing
/// else. A polygon ear clipping cannot cut (self-intersecting in its plane)
/// keeps the fan.
pub fn triangulate(face: &[u32], area: DVec3, pos: impl Fn(u32) -> DVec3, out: &mut Vec<[u32; 3]>) {
    let k = face.len();
    let fan_ok = (1..k - 1).all(|i| {
        let (a, b, c) = (pos(face[0]), pos(face[i]), pos(face[i + 1]));
        (b - a).cross(c - a).dot(area) > 0.0
    });
    if fan_ok || k < 4 {
        out.extend((1..k - 1).map(|i| [face[0], face[i], face[i + 1]]));
        return;
    }
    let n = area.normalize_or(DVec3::Z);
    let (t, b) = n.any_orthonormal_pair();
    let p2: Vec<(f64, f64)> = face
        .iter()
        .map(|&v| {
            let p = pos(v);
            (p.dot(t), p.dot(b))
        })
        .collect();
    let cross = |o: usize, a: usize, c: usize| {
        let (ox, oy) = p2[o];
        (p2[a].0 - ox) * (p2[c].1 - oy) - (p2[a].1 - oy) * (p2[c].0 - ox)
    };
    // (t, b, n) is right-handed, so a polygon wound along n is CCW in (t, b).
    let mut ring: Vec<usize> = (0..k).collect();
    let mut tris = Vec::with_capacity(k - 2);
    while ring.len() > 3 {
        let m = ring.len();
        let ear = (0..m).find(|&i| {
            let (a, o, c) = (ring[(i + m - 1) % m], ring[i], ring[(i + 1) % m]);
            if cross(a, o, c) <= 0.0 {
                return false;
            }
            // No other corner inside (or on) the candidate triangle.
            ring.iter().all(|&q| {
                q == a
                    || q == o
                    || q == c
                    || cross(a, o, q) < 0.0
                    || cross(o, c, q) < 0.0
                    || cross(c, a, q) < 0.0
            })
        });
        let Some(i) = ear else {
            out.extend((1..k - 1).map(|i| [face[0], face[i], face[i + 1]]));
            return;
        };
        let (a, o, c) = (ring[(i + m - 1) % m], ring[i], ring[(i + 1) % m]);
        tris.push([face[a], face[o], face[c]]);
        ring.remove(i);
    }
    tris.push([face[ring[0]], face[ring[1]], face[ring[2]]]);
    out.extend(tris);
}

/// What flat mesh arrays must satisfy before anything reads them: xyz
/// positions, 32-bit counts, finite points, at least one vertex and one
/// face, offsets from 0 that never decrease and end at the corner count.
/// Returns the vertex count. Shared by [`PolyMesh::new`] and [`repair::repair`].
pub fn check_arrays(
    face_offsets: &[u32],
    face_vertices: &[u32],
    positions: &[f32],
) -> Result<usize, MeshError> {
    if positions.len() % 3 != 0 {
        return Err(MeshError::PositionsNotXyz {
            len: positions.len(),
        });
    }
    let vertex_count = positions.len() / 3;
    if vertex_count > u32::MAX as usize {
        return Err(MeshError::TooLarge {
            what: "vertices",
            count: vertex_count,
        });
    }
    if face_vertices.len() > u32::MAX as usize {
        return Err(MeshError::TooLarge {
            what: "face corners",
            count: face_vertices.len(),
        });
    }
    if vertex_count == 0 || face_offsets.len() < 2 {
        return Err(MeshError::Empty);
    }
    if face_offsets[0] != 0 {
        return Err(MeshError::BadFaceOffsets {
            reason: "the first offset must be 0",
        });
    }
    if *face_offsets.last().unwrap_or(&0) as usize != face_vertices.len() {
        return Err(MeshError::BadFaceOffsets {
            reason: "the last offset must equal the number of face vertex indices",
        });
    }
    if face_offsets.windows(2).any(|w| w[1] < w[0]) {
        return Err(MeshError::BadFaceOffsets {
            reason: "offsets must not decrease",
        });
    }
    if let Some(i) = positions.iter().position(|x| !x.is_finite()) {
        return Err(MeshError::NonFiniteVertex {
            vertex: (i / 3) as u32,
        });
    }
    Ok(vertex_count)
}

/// Counts of faces by degree, for reports ("quad-dominant").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FaceDegreeCounts {
    pub triangles: usize,
    pub quads: usize,
    pub ngons: usize,
}

impl PolyMesh {
    /// Validates and builds a mesh. Errors name the first offending element.
    pub fn new(
        face_offsets: Vec<u32>,
        face_vertices: Vec<u32>,
        positions: Vec<f32>,
    ) -> Result<Self, MeshError> {
        let vertex_count = check_arrays(&face_offsets, &face_vertices, &positions)?;
        let topology = Topology {
            face_offsets,
            face_vertices,
            vertex_count: vertex_count as u32,
        };
        let pos = |v: u32| {
            let i = v as usize * 3;
            DVec3::new(
                positions[i] as f64,
                positions[i + 1] as f64,
                positions[i + 2] as f64,
            )
        };

        let face_count = topology.face_count();
        let mut face_vector_areas = Vec::with_capacity(face_count);
        let mut triangles =
            Vec::with_capacity(topology.face_vertices.len().saturating_sub(2 * face_count));
        let mut triangle_face = Vec::with_capacity(triangles.capacity());
        // Per undirected edge (lo, hi): number of uses and number traversed lo→hi.
        let mut edges: HashMap<(u32, u32), (u32, u32)> =
            HashMap::with_capacity(topology.face_vertices.len());
        for f in 0..face_count {
            let face = topology.face(f);
            let k = face.len();
            if k < 3 {
                return Err(MeshError::FaceTooSmall {
                    face: f as u32,
                    degree: k as u32,
                });
            }
            for (i, &v) in face.iter().enumerate() {
                if v >= topology.vertex_count {
                    return Err(MeshError::IndexOutOfRange {
                        face: f as u32,
                        index: v,
                        vertex_count: topology.vertex_count,
                    });
                }
                if face[..i].contains(&v) {
                    return Err(MeshError::RepeatedIndex {
                        face: f as u32,
                        vertex: v,
                    });
                }
            }
            let (a, perimeter) = polygon_area(face, pos);
            if is_degenerate(a, perimeter, 1.0) {
                return Err(MeshError::DegenerateFace { face: f as u32 });
            }
            face_vector_areas.push(a);
            let before = triangles.len();
            triangulate(face, a, pos, &mut triangles);
            triangle_face.resize(triangle_face.len() + triangles.len() - before, f as u32);
            for i in 0..k {
                let (a, b) = (face[i], face[(i + 1) % k]);
                let e = edges.entry((a.min(b), a.max(b))).or_insert((0, 0));
                e.0 += 1;
                e.1 += (a < b) as u32;
            }
        }
        // Report the smallest offending edge so the message is deterministic.
        let mut bad_manifold: Option<(u32, u32, u32)> = None;
        let mut bad_orient: Option<(u32, u32)> = None;
        for (&(a, b), &(uses, forward)) in &edges {
            if uses > 2 && bad_manifold.is_none_or(|m| (a, b) < (m.0, m.1)) {
                bad_manifold = Some((a, b, uses));
            }
            if uses == 2 && forward != 1 && bad_orient.is_none_or(|m| (a, b) < m) {
                bad_orient = Some((a, b));
            }
        }
        if let Some((a, b, faces)) = bad_manifold {
            return Err(MeshError::NonManifoldEdge { a, b, faces });
        }
        if let Some((a, b)) = bad_orient {
            return Err(MeshError::InconsistentOrientation { a, b });
        }

        let mut vertex_normals = vec![DVec3::ZERO; vertex_count];
        for (f, a) in face_vector_areas.iter().enumerate() {
            for &v in topology.face(f) {
                vertex_normals[v as usize] += *a;
            }
        }
        for n in vertex_normals.iter_mut() {
            *n = n.try_normalize().unwrap_or(DVec3::Z);
        }
        Ok(Self {
            topology,
            positions,
            triangles,
            triangle_face,
            face_vector_areas,
            vertex_normals,
            source: None,
        })
    }

    /// Builds Tuft's working copy of a mesh as a file has it: points must be
    /// finite and indices in range (errors otherwise), and every topological
    /// defect is repaired ([`repair`]), never refused. The file's mesh is
    /// kept ([`PolyMesh::source`]) when the repair changed anything.
    pub fn repaired(
        face_offsets: Vec<u32>,
        face_vertices: Vec<u32>,
        positions: Vec<f32>,
    ) -> Result<(Self, repair::RepairReport), MeshError> {
        let r = repair::repair(&face_offsets, &face_vertices, &positions)?;
        if r.report.is_clean() {
            return Ok((Self::new(face_offsets, face_vertices, positions)?, r.report));
        }
        let mut m = Self::new(r.face_offsets, r.face_vertices, r.positions)?;
        let vertex_count = (positions.len() / 3) as u32;
        m.source = Some(Arc::new(SourceMesh {
            topology: Topology {
                face_offsets,
                face_vertices,
                vertex_count,
            },
            positions,
            vertex_source: r.vertex_source,
        }));
        Ok((m, r.report))
    }

    /// The file's mesh when this is a repaired working copy of it.
    pub fn source(&self) -> Option<&SourceMesh> {
        self.source.as_deref()
    }

    /// The mesh as it was read: the file's topology and points (the working copy's when nothing was repaired).
    pub fn as_read(&self) -> (&Topology, &[f32]) {
        match &self.source {
            Some(s) => (&s.topology, &s.positions),
            None => (&self.topology, &self.positions),
        }
    }

    /// The same working topology with the file's vertices at `file_positions`
    /// (a time sample, in the file's vertex order); the file's mesh is kept.
    pub fn posed(&self, file_positions: &[f32]) -> Result<Self, MeshError> {
        let expected = self.as_read().1.len();
        if file_positions.len() != expected {
            return Err(MeshError::PositionCount {
                expected,
                got: file_positions.len(),
            });
        }
        let working = match &self.source {
            Some(s) => s.to_working(file_positions),
            None => file_positions.to_vec(),
        };
        let mut m = Self::new(
            self.topology.face_offsets.clone(),
            self.topology.face_vertices.clone(),
            working,
        )?;
        m.source = self.source.clone();
        Ok(m)
    }

    pub fn topology(&self) -> &Topology {
        &self.topology
    }
    pub fn vertex_count(&self) -> usize {
        self.topology.vertex_count()
    }
    pub fn face_count(&self) -> usize {
        self.topology.face_count()
    }
    /// Positions, xyz interleaved.
    pub fn positions(&self) -> &[f32] {
        &self.positions
    }
    #[inline]
    pub fn position(&self, v: u32) -> DVec3 {
        let i = v as usize * 3;
        DVec3::new(
            self.positions[i] as f64,
            self.positions[i + 1] as f64,
            self.positions[i + 2] as f64,
        )
    }
    #[inline]
    pub fn vertex_normal(&self, v: u32) -> DVec3 {
        self.vertex_normals[v as usize]
    }
    pub fn vertex_normals(&self) -> &[DVec3] {
        &self.vertex_normals
    }
    /// Vertex normals as interleaved `f32` xyz (for the GPU).
    pub fn vertex_normals_f32(&self) -> Vec<f32> {
        self.vertex_normals
            .iter()
            .flat_map(|n| [n.x as f32, n.y as f32, n.z as f32])
            .collect()
    }
    pub fn face_vector_area(&self, f: usize) -> DVec3 {
        self.face_vector_areas[f]
    }
    pub fn face_area(&self, f: usize) -> f64 {
        self.face_vector_areas[f].length()
    }
    pub fn total_area(&self) -> f64 {
        self.face_vector_areas.iter().map(|a| a.length()).sum()
    }
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }
    pub fn triangle_face(&self, t: usize) -> u32 {
        self.triangle_face[t]
    }
    /// Area of fan triangle `t`.
    pub fn triangle_area(&self, t: usize) -> f64 {
        let [a, b, c] = self.triangles[t];
        let (a, b, c) = (self.position(a), self.position(b), self.position(c));
        0.5 * (b - a).cross(c - a).length()
    }
    /// The point with barycentric weights `(1 − u − v, u, v)` in triangle `t`.
    #[inline]
    pub fn triangle_point(&self, t: usize, u: f64, v: f64) -> DVec3 {
        let [a, b, c] = self.triangles[t];
        self.position(a) * (1.0 - u - v) + self.position(b) * u + self.position(c) * v
    }
    /// The interpolated (unit) vertex normal at `(u, v)` in triangle `t`.
    #[inline]
    pub fn triangle_normal(&self, t: usize, u: f64, v: f64) -> DVec3 {
        let [a, b, c] = self.triangles[t];
        let n = self.vertex_normal(a) * (1.0 - u - v)
            + self.vertex_normal(b) * u
            + self.vertex_normal(c) * v;
        n.try_normalize().unwrap_or_else(|| {
            self.face_vector_areas[self.triangle_face[t] as usize].normalize_or(DVec3::Z)
        })
    }
    /// Triangle vertex indices, flat (for the GPU and three.js).
    pub fn triangle_indices(&self) -> Vec<u32> {
        self.triangles.iter().flatten().copied().collect()
    }
    pub fn face_degree_counts(&self) -> FaceDegreeCounts {
        let mut c = FaceDegreeCounts::default();
        for f in 0..self.face_count() {
            match self.topology.face(f).len() {
                3 => c.triangles += 1,
                4 => c.quads += 1,
                _ => c.ngons += 1,
            }
        }
        c
    }
    /// Connected components (over shared vertices): a component id per face.
    pub fn face_components(&self) -> (Vec<u32>, usize) {
        let n = self.vertex_count();
        let mut parent: Vec<u32> = (0..n as u32).collect();
        for f in 0..self.face_count() {
            let face = self.topology.face(f);
            let r0 = find_root(&mut parent, face[0]);
            for &v in &face[1..] {
                let r = find_root(&mut parent, v);
                if r != r0 {
                    parent[r as usize] = r0;
                }
            }
        }
        let mut ids = HashMap::new();
        let comps: Vec<u32> = (0..self.face_count())
            .map(|f| {
                let r = find_root(&mut parent, self.topology.face(f)[0]);
                let next = ids.len() as u32;
                *ids.entry(r).or_insert(next)
            })
            .collect();
        (comps, ids.len())
    }
    /// Axis-aligned bounds `(min, max)`.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for v in 0..self.vertex_count() as u32 {
            let p = self.position(v);
            lo = lo.min(p);
            hi = hi.max(p);
        }
        (lo, hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit cube of six quads, CCW from outside.
    pub(crate) fn cube() -> (Vec<u32>, Vec<u32>, Vec<f32>) {
        let p = vec![
            0., 0., 0., 1., 0., 0., 1., 1., 0., 0., 1., 0., 0., 0., 1., 1., 0., 1., 1., 1., 1., 0.,
            1., 1.,
        ];
        let f = vec![
            0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 2, 3, 7, 6, 1, 2, 6, 5, 0, 4, 7, 3,
        ];
        (vec![0, 4, 8, 12, 16, 20, 24], f, p)
    }

    #[test]
    fn cube_is_valid_with_outward_normals() {
        let (o, f, p) = cube();
        let m = PolyMesh::new(o, f, p).unwrap();
        assert_eq!(m.face_count(), 6);
        assert_eq!(m.triangles().len(), 12);
        assert!((m.total_area() - 6.0).abs() < 1e-12);
        let c = DVec3::splat(0.5);
        for v in 0..8 {
            let out = (m.position(v) - c).normalize();
            assert!((m.vertex_normal(v).dot(out) - 1.0).abs() < 1e-12);
        }
        assert_eq!(
            m.face_degree_counts(),
            FaceDegreeCounts {
                triangles: 0,
                quads: 6,
                ngons: 0
            }
        );
        assert_eq!(m.face_components().1, 1);
    }

    #[test]
    fn pentagon_fan_area_matches_vector_area() {
        let p: Vec<f32> = (0..5)
            .flat_map(|i| {
                let a = i as f32 * std::f32::consts::TAU / 5.0;
                [a.cos(), a.sin(), 0.1 * (i as f32)]
            })
            .collect();
        let m = PolyMesh::new(vec![0, 5], vec![0, 1, 2, 3, 4], p).unwrap();
        assert_eq!(m.triangles().len(), 3);
        let fan: f64 = (0..3).map(|t| m.triangle_area(t)).sum();
        // Non-planar: fan area >= projected vector area.
        assert!(fan >= m.face_area(0) - 1e-12);
    }

    #[test]
    fn validation_names_each_error() {
        let (o, f, p) = cube();
        let mut bad = p.clone();
        bad[7] = f32::NAN;
        assert_eq!(
            PolyMesh::new(o.clone(), f.clone(), bad).unwrap_err(),
            MeshError::NonFiniteVertex { vertex: 2 }
        );
        let mut bad = f.clone();
        bad[1] = 99;
        assert_eq!(
            PolyMesh::new(o.clone(), bad, p.clone()).unwrap_err(),
            MeshError::IndexOutOfRange {
                face: 0,
                index: 99,
                vertex_count: 8
            }
        );
        let mut bad = f.clone();
        bad[1] = 0;
        assert_eq!(
            PolyMesh::new(o.clone(), bad, p.clone()).unwrap_err(),
            MeshError::RepeatedIndex { face: 0, vertex: 0 }
        );
        assert_eq!(
            PolyMesh::new(vec![0, 2], vec![0, 1], p.clone()).unwrap_err(),
            MeshError::FaceTooSmall { face: 0, degree: 2 }
        );
        assert_eq!(
            PolyMesh::new(o.clone(), f.clone(), p[..23].to_vec()).unwrap_err(),
            MeshError::PositionsNotXyz { len: 23 }
        );
        assert_eq!(
            PolyMesh::new(vec![0], vec![], p.clone()).unwrap_err(),
            MeshError::Empty
        );
        assert!(matches!(
            PolyMesh::new(vec![1, 4], vec![0, 1, 2], p.clone()).unwrap_err(),
            MeshError::BadFaceOffsets { .. }
        ));
        // Collinear triangle.
        let line = vec![0., 0., 0., 1., 0., 0., 2., 0., 0.];
        assert_eq!(
            PolyMesh::new(vec![0, 3], vec![0, 1, 2], line).unwrap_err(),
            MeshError::DegenerateFace { face: 0 }
        );
        // A flipped face repeats a directed edge.
        let mut flipped = f.clone();
        flipped[0..4].reverse();
        assert!(matches!(
            PolyMesh::new(o.clone(), flipped, p.clone()).unwrap_err(),
            MeshError::InconsistentOrientation { .. }
        ));
        // Three triangles fanning around one edge (0-1): non-manifold.
        let fin = vec![0., 0., 0., 1., 0., 0., 0., 1., 0., 0., -1., 0., 0., 0., 1.];
        let e = PolyMesh::new(vec![0, 3, 6, 9], vec![0, 1, 2, 1, 0, 3, 0, 1, 4], fin).unwrap_err();
        assert_eq!(
            e,
            MeshError::NonManifoldEdge {
                a: 0,
                b: 1,
                faces: 3
            }
        );
        assert_eq!(
            e.to_string(),
            "mesh edge 0-1 is non-manifold: shared by 3 faces"
        );
    }
}
