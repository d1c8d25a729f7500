//! Tuft's working copy of a scalp as production files have them.
//!
//! A character head from a game or a studio is rarely a clean 2-manifold:
//! eyeball, teeth and lash shells, fins and flaps sharing an edge with the
//! skin (non-manifold edges), bow-tie vertices, faces or whole shells wound
//! the other way, UV seams that split vertices at the same place, unused
//! vertices, and faces with no area. The operators (the Poisson mover,
//! regions, scatter, picking, the solver's collider) need an oriented
//! manifold with boundary, so [`repair`] makes one, never refusing for
//! topology:
//!
//! 1. **weld** vertices at exactly the same position (a split seam becomes
//!    one surface again; a weld that joins separate sheets is undone by 4);
//! 2. **drop** faces with fewer than three distinct corners, faces that
//!    list a vertex twice, and faces with no area;
//! 3. **pair** faces across each edge: an edge used by two faces joins
//!    them; an edge used by more than two (a fin) joins pairs wound in
//!    opposite directions and leaves the rest as boundary;
//! 4. **orient** every connected sheet consistently by a walk over the
//!    pairs (a pair that would make the sheet non-orientable is cut); a
//!    sheet that needed turning faces faces outwards (signed volume) where
//!    that is clear, else keeps the winding of most of its area;
//! 5. **split** every vertex whose faces form more than one fan across the
//!    kept pairs (bow-ties, and the endpoints of cut or non-manifold
//!    edges) into one vertex per fan, and detach the rare face that still
//!    shares an edge it was not paired across;
//! 6. **compact** away vertices no face uses.
//!
//! T-junctions (a vertex lying on another face's edge) are left as they
//! are: the surface has a crack there, which the operators treat as
//! boundary. Concave and non-planar n-gons are kept (their triangulation
//! is [`crate::mesh::PolyMesh`]'s job).
//!
//! The result maps every working vertex to the vertex of the file it came
//! from ([`Repair::vertex_source`]), so time samples and per-vertex data of
//! the file carry over, and writers can write the mesh as it was read.

use super::{find_root, is_degenerate, polygon_area};
use crate::error::MeshError;
use glam::DVec3;
use std::collections::HashMap;

/// Faces of a file are `f32`: a face whose height is within rounding of
/// zero (a collinear triangle written in `f32`, ~1e-7 of its length) has no
/// area. `area ≤ 1e-12 · slack · perimeter²` with this slack is a height
/// below ~8e-7 of the length: far above PolyMesh's own threshold, so no kept
/// face trips it, and far below any face a modeller means.
pub const ZERO_AREA_SLACK: f64 = 1e5;

/// What [`repair`] changed, by kind: a count and up to a few examples.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RepairReport {
    /// Vertices merged into another at exactly the same position.
    pub welded: Fixes,
    /// Faces with fewer than 3 distinct corners.
    pub small_faces: Fixes,
    /// Faces listing one vertex twice (not next to each other).
    pub repeated_corners: Fixes,
    /// Faces with (numerically) zero area.
    pub zero_area: Fixes,
    /// Edges shared by more than two faces (examples: `[a, b]` file vertices).
    pub non_manifold_edges: Fixes,
    /// Faces turned round so their sheet is consistently oriented.
    pub flipped_faces: Fixes,
    /// Pairs cut because keeping them would make a sheet non-orientable.
    pub orientation_cuts: Fixes,
    /// Vertices split into one vertex per fan (file vertex numbers).
    pub split_vertices: Fixes,
    /// Faces detached from an edge they still shared after the splits.
    pub detached_faces: Fixes,
    /// Vertices no face uses, left out of the working copy.
    pub unreferenced: Fixes,
}

/// A count of one kind of fix and its first few examples.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Fixes {
    pub count: usize,
    pub examples: Vec<[u32; 2]>,
}

impl Fixes {
    const EXAMPLES: usize = 4;
    fn add(&mut self, a: u32, b: u32) {
        self.count += 1;
        if self.examples.len() < Self::EXAMPLES {
            self.examples.push([a, b]);
        }
    }
}

impl RepairReport {
    /// True when the working copy is the file's mesh as it is.
    pub fn is_clean(&self) -> bool {
        self.kinds().iter().all(|(f, _, _)| f.count == 0)
    }

    /// Each kind: its fixes, what was done, and what its examples number.
    fn kinds(&self) -> [(&Fixes, &'static str, Example); 10] {
        use Example::*;
        [
            (&self.welded, "coincident vertices welded", Welded),
            (
                &self.small_faces,
                "faces with fewer than 3 distinct corners dropped",
                Face,
            ),
            (
                &self.repeated_corners,
                "faces listing a vertex twice dropped",
                Face,
            ),
            (&self.zero_area, "faces with zero area dropped", Face),
            (
                &self.non_manifold_edges,
                "non-manifold edges (shared by 3 or more faces) split into manifold sheets",
                Edge,
            ),
            (
                &self.flipped_faces,
                "faces turned round so that each sheet is consistently oriented",
                Face,
            ),
            (
                &self.orientation_cuts,
                "edges cut where a sheet could not be oriented (non-orientable)",
                Edge,
            ),
            (
                &self.split_vertices,
                "non-manifold vertices split, one per fan of faces",
                Vertex,
            ),
            (
                &self.detached_faces,
                "faces detached from an edge they shared with two others",
                Face,
            ),
            (
                &self.unreferenced,
                "vertices used by no face left out",
                Vertex,
            ),
        ]
    }

    /// One warning per kind of fix: how many, and where (the file's face or vertex numbers).
    pub fn warnings(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (f, what, unit) in self.kinds() {
            if f.count == 0 {
                continue;
            }
            let ex: Vec<String> = f
                .examples
                .iter()
                .map(|&[a, b]| match unit {
                    Example::Welded => format!("{a} onto {b}"),
                    Example::Edge => format!("{a}-{b}"),
                    Example::Face | Example::Vertex => format!("{a}"),
                })
                .collect();
            let more = if f.count > ex.len() { ", …" } else { "" };
            let unit = match unit {
                Example::Welded | Example::Vertex => "vertex",
                Example::Edge => "edge",
                Example::Face => "face",
            };
            out.push(format!(
                "scalp: {} {what} (at {unit} {}{more}); Tuft works on a repaired copy, exported files keep the mesh as read",
                f.count,
                ex.join(", ")
            ));
        }
        out
    }
}

#[derive(Clone, Copy)]
enum Example {
    Welded,
    Face,
    Edge,
    Vertex,
}

/// The repaired working copy of a mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Repair {
    pub face_offsets: Vec<u32>,
    pub face_vertices: Vec<u32>,
    pub positions: Vec<f32>,
    /// The file vertex each working vertex came from.
    pub vertex_source: Vec<u32>,
    pub report: RepairReport,
}

/// Checks what must hold for any use (finite points, indices in range,
/// well-formed offsets), then repairs the topology (module doc).
pub fn repair(
    face_offsets: &[u32],
    face_vertices: &[u32],
    positions: &[f32],
) -> Result<Repair, MeshError> {
    let vc = super::check_arrays(face_offsets, face_vertices, positions)?;
    // Splits add vertices: keep room for them in 32-bit indices.
    if vc > u32::MAX as usize / 2 || face_vertices.len() > u32::MAX as usize / 2 {
        return Err(MeshError::TooLarge {
            what: "vertices or face corners",
            count: vc.max(face_vertices.len()),
        });
    }
    for (f, w) in face_offsets.windows(2).enumerate() {
        for &v in &face_vertices[w[0] as usize..w[1] as usize] {
            if v as usize >= vc {
                return Err(MeshError::IndexOutOfRange {
                    face: f as u32,
                    index: v,
                    vertex_count: vc as u32,
                });
            }
        }
    }
    let mut report = RepairReport::default();
    let pos = |v: u32| {
        let i = v as usize * 3;
        DVec3::new(
            positions[i] as f64,
            positions[i + 1] as f64,
            positions[i + 2] as f64,
        )
    };

    // 1. Weld exactly coincident vertices (−0 and +0 are the same place).
    let key = |v: usize| {
        let k = |x: f32| if x == 0.0 { 0u32 } else { x.to_bits() };
        [
            k(positions[3 * v]),
            k(positions[3 * v + 1]),
            k(positions[3 * v + 2]),
        ]
    };
    let mut weld: Vec<u32> = (0..vc as u32).collect();
    {
        let mut first: HashMap<[u32; 3], u32> = HashMap::with_capacity(vc);
        for v in 0..vc {
            let r = *first.entry(key(v)).or_insert(v as u32);
            if r != v as u32 {
                weld[v] = r;
                report.welded.add(v as u32, r);
            }
        }
    }

    // 2. Faces on the welded vertices; drop the unusable ones.
    let mut faces: Vec<Vec<u32>> = Vec::with_capacity(face_offsets.len() - 1);
    let mut face_source: Vec<u32> = Vec::with_capacity(face_offsets.len() - 1);
    for (f, w) in face_offsets.windows(2).enumerate() {
        let mut face: Vec<u32> = Vec::with_capacity((w[1] - w[0]) as usize);
        for &v in &face_vertices[w[0] as usize..w[1] as usize] {
            let v = weld[v as usize];
            if face.last() != Some(&v) {
                face.push(v);
            }
        }
        while face.len() > 1 && face.first() == face.last() {
            face.pop();
        }
        if face.len() < 3 {
            report.small_faces.add(f as u32, 0);
            continue;
        }
        if (1..face.len()).any(|i| face[..i].contains(&face[i])) {
            report.repeated_corners.add(f as u32, 0);
            continue;
        }
        let (a, perimeter) = polygon_area(&face, pos);
        if is_degenerate(a, perimeter, ZERO_AREA_SLACK) {
            report.zero_area.add(f as u32, 0);
            continue;
        }
        faces.push(face);
        face_source.push(f as u32);
    }
    if faces.is_empty() {
        return Err(MeshError::Empty);
    }
    let nf = faces.len();

    // 3. Pair faces across edges. Uses of each undirected edge: (face, forward).
    let mut uses: HashMap<(u32, u32), Vec<(u32, bool)>> = HashMap::with_capacity(3 * nf);
    for (f, face) in faces.iter().enumerate() {
        let k = face.len();
        for i in 0..k {
            let (a, b) = (face[i], face[(i + 1) % k]);
            uses.entry((a.min(b), a.max(b)))
                .or_default()
                .push((f as u32, a < b));
        }
    }
    // Deterministic order of edges for the walk and the examples.
    let mut edge_keys: Vec<(u32, u32)> = uses.keys().copied().collect();
    edge_keys.sort_unstable();
    // Pairs: (f, g, edge, same direction).
    let mut pairs: Vec<(u32, u32, (u32, u32), bool)> = Vec::new();
    for &e in &edge_keys {
        let u = &uses[&e];
        match u.len() {
            0 | 1 => {}
            2 => pairs.push((u[0].0, u[1].0, e, u[0].1 == u[1].1)),
            _ => {
                report.non_manifold_edges.add(e.0, e.1);
                // Pair opposite windings in order; what is left is boundary.
                let mut taken = vec![false; u.len()];
                for i in 0..u.len() {
                    if taken[i] {
                        continue;
                    }
                    if let Some(j) = (i + 1..u.len()).find(|&j| !taken[j] && u[j].1 != u[i].1) {
                        taken[i] = true;
                        taken[j] = true;
                        pairs.push((u[i].0, u[j].0, e, false));
                    }
                }
            }
        }
    }

    // 4. Orient: walk the pairs from each unvisited face (breadth first).
    let mut adj: Vec<Vec<(u32, usize)>> = vec![Vec::new(); nf];
    for (p, &(f, g, _, _)) in pairs.iter().enumerate() {
        adj[f as usize].push((g, p));
        adj[g as usize].push((f, p));
    }
    let mut flip: Vec<Option<bool>> = vec![None; nf];
    let mut cut = vec![false; pairs.len()];
    let area = |f: usize| polygon_area(&faces[f], pos).0.length();
    let mut queue = std::collections::VecDeque::new();
    for seed in 0..nf {
        if flip[seed].is_some() {
            continue;
        }
        flip[seed] = Some(false);
        queue.push_back(seed);
        let mut sheet = Vec::new();
        while let Some(f) = queue.pop_front() {
            sheet.push(f);
            let ff = flip[f].unwrap_or(false);
            for &(g, p) in &adj[f] {
                if cut[p] {
                    continue;
                }
                let want = ff ^ pairs[p].3;
                match flip[g as usize] {
                    None => {
                        flip[g as usize] = Some(want);
                        queue.push_back(g as usize);
                    }
                    Some(x) if x != want => {
                        cut[p] = true;
                        let e = pairs[p].2;
                        report.orientation_cuts.add(e.0, e.1);
                    }
                    _ => {}
                }
            }
        }
        // A sheet that needed turning faces keeps the winding that faces
        // outwards (positive signed volume about its centroid) when that is
        // clear, else the winding of most of its area. A sheet that needed
        // nothing is left as the file has it.
        if sheet.iter().any(|&f| flip[f] == Some(true)) {
            let (mut kept, mut turned) = (0.0, 0.0);
            let mut centroid = DVec3::ZERO;
            let mut corners = 0.0;
            for &f in &sheet {
                if flip[f] == Some(true) {
                    turned += area(f);
                } else {
                    kept += area(f);
                }
                for &v in &faces[f] {
                    centroid += pos(v);
                    corners += 1.0;
                }
            }
            centroid /= corners;
            let mut volume = 0.0;
            for &f in &sheet {
                let (a, _) = polygon_area(&faces[f], pos);
                let c = faces[f].iter().map(|&v| pos(v)).sum::<DVec3>() / faces[f].len() as f64;
                let sign = if flip[f] == Some(true) { -1.0 } else { 1.0 };
                volume += sign * (c - centroid).dot(a) / 3.0;
            }
            let total = kept + turned;
            let decisive = volume.abs() > 0.05 * total * total.sqrt();
            if (decisive && volume < 0.0) || (!decisive && turned > kept) {
                for &f in &sheet {
                    flip[f] = flip[f].map(|x| !x);
                }
            }
        }
    }
    for (f, face) in faces.iter_mut().enumerate() {
        if flip[f] == Some(true) {
            face.reverse();
            report.flipped_faces.add(face_source[f], 0);
        }
    }

    // 5. Split vertices into fans: union–find over corners, joined across kept pairs.
    let mut corner_start = Vec::with_capacity(nf + 1);
    corner_start.push(0usize);
    for face in &faces {
        corner_start.push(corner_start.last().copied().unwrap_or(0) + face.len());
    }
    let corner = |f: u32, v: u32, faces: &[Vec<u32>]| -> u32 {
        let face = &faces[f as usize];
        let i = face.iter().position(|&x| x == v).unwrap_or(0);
        (corner_start[f as usize] + i) as u32
    };
    let nc = corner_start[nf];
    let mut parent: Vec<u32> = (0..nc as u32).collect();
    for (p, &(f, g, (a, b), _)) in pairs.iter().enumerate() {
        if cut[p] {
            continue;
        }
        for v in [a, b] {
            let (x, y) = (corner(f, v, &faces), corner(g, v, &faces));
            let (rx, ry) = (find_root(&mut parent, x), find_root(&mut parent, y));
            if rx != ry {
                parent[rx.max(ry) as usize] = rx.min(ry);
            }
        }
    }
    // The first fan of each vertex (by lowest corner) keeps it; others get new vertices.
    let mut fan_vertex: HashMap<u32, u32> = HashMap::new();
    let mut owner: Vec<Option<u32>> = vec![None; vc];
    let mut source: Vec<u32> = (0..vc as u32).collect();
    let mut split_seen = vec![false; vc];
    for f in 0..nf {
        for i in 0..faces[f].len() {
            let c = (corner_start[f] + i) as u32;
            let r = find_root(&mut parent, c);
            let v = faces[f][i];
            let nv = match fan_vertex.get(&r) {
                Some(&nv) => nv,
                None => {
                    let nv = match owner[v as usize] {
                        None => {
                            owner[v as usize] = Some(r);
                            v
                        }
                        Some(_) => {
                            if !split_seen[v as usize] {
                                split_seen[v as usize] = true;
                                report.split_vertices.add(v, 0);
                            }
                            source.push(source[v as usize]);
                            (source.len() - 1) as u32
                        }
                    };
                    fan_vertex.insert(r, nv);
                    nv
                }
            };
            faces[f][i] = nv;
        }
    }

    // Detach any face still on an edge it was not paired across (rare: a
    // fin whose fans join around both ends, a cut of a non-orientable sheet).
    let mut edge_faces: HashMap<(u32, u32), Vec<(u32, bool)>> = HashMap::with_capacity(3 * nf);
    for (f, face) in faces.iter().enumerate() {
        let k = face.len();
        for i in 0..k {
            let (a, b) = (face[i], face[(i + 1) % k]);
            edge_faces
                .entry((a.min(b), a.max(b)))
                .or_default()
                .push((f as u32, a < b));
        }
    }
    let mut detach = vec![false; nf];
    let mut keys: Vec<(u32, u32)> = edge_faces.keys().copied().collect();
    keys.sort_unstable();
    for e in keys {
        let u = &edge_faces[&e];
        let ok = u.len() == 1 || (u.len() == 2 && u[0].1 != u[1].1);
        if ok {
            continue;
        }
        // Keep the first opposite pair, if any; detach the rest.
        let keep: Vec<usize> = match (1..u.len()).find(|&j| u[j].1 != u[0].1) {
            Some(j) => vec![0, j],
            None => vec![0],
        };
        for (i, &(f, _)) in u.iter().enumerate() {
            if !keep.contains(&i) && !detach[f as usize] {
                detach[f as usize] = true;
                report.detached_faces.add(face_source[f as usize], 0);
            }
        }
    }
    for (f, face) in faces.iter_mut().enumerate() {
        if detach[f] {
            for v in face.iter_mut() {
                source.push(source[*v as usize]);
                *v = (source.len() - 1) as u32;
            }
        }
    }

    // 6. Compact: keep used vertices, in order.
    let mut used = vec![false; source.len()];
    for face in &faces {
        for &v in face {
            used[v as usize] = true;
        }
    }
    let mut new_index = vec![u32::MAX; source.len()];
    let mut vertex_source = Vec::with_capacity(source.len());
    for (v, &u) in used.iter().enumerate() {
        if u {
            new_index[v] = vertex_source.len() as u32;
            vertex_source.push(source[v]);
        }
    }
    // File vertices with no working copy that were not welded onto another:
    // unused in the file, or used only by dropped faces.
    let mut has_copy = vec![false; vc];
    for &s in &vertex_source {
        has_copy[s as usize] = true;
    }
    for v in 0..vc {
        if !has_copy[v] && weld[v] == v as u32 {
            report.unreferenced.add(v as u32, 0);
        }
    }
    let mut out_offsets = Vec::with_capacity(nf + 1);
    out_offsets.push(0u32);
    let mut out_vertices = Vec::with_capacity(corner_start[nf]);
    for face in &faces {
        out_vertices.extend(face.iter().map(|&v| new_index[v as usize]));
        out_offsets.push(out_vertices.len() as u32);
    }
    let mut out_positions = Vec::with_capacity(3 * vertex_source.len());
    for &s in &vertex_source {
        let i = 3 * s as usize;
        out_positions.extend_from_slice(&positions[i..i + 3]);
    }
    Ok(Repair {
        face_offsets: out_offsets,
        face_vertices: out_vertices,
        positions: out_positions,
        vertex_source,
        report,
    })
}

#[cfg(test)]
mod tests;
