//! The per-layer interpolation domain with style roots inserted as vertices
//! (algorithms.md §4.3–4.4, option A).
//!
//! Faces holding a layer root, dilated by two face rings, restricted to the
//! connected components that hold a style root. Each style root becomes a
//! vertex: an existing vertex within `1e-9` (barycentric) is reused, a root on
//! a polygon edge splits the edge (and the neighbouring face gains the new
//! corner), any other root splits its face into a triangle fan. Roots are
//! inserted one by one; a later root is located among the sub-faces of its
//! original face. Sim roots are located the same way (closest point), except
//! the source sim guide of a style guide, which binds to its vertex exactly.

use super::{DomainReport, Frame};
use crate::error::GroomError;
use crate::groom::RootBindings;
use crate::mesh::{find_root as find, PolyMesh};
use crate::operators::{Frames, Surface};
use glam::DVec3;
use std::collections::HashMap;

const SNAP: f64 = 1e-9;

pub struct Domain {
    positions: Vec<DVec3>,
    faces: Vec<Vec<u32>>,
    /// Original scalp face of each domain face.
    orig_face: Vec<u32>,
    /// Domain faces that an original face has been split into.
    children: HashMap<u32, Vec<u32>>,
    /// Directed edge → face.
    edges: HashMap<(u32, u32), u32>,
    /// Planar chart of each original face: origin and in-plane axes.
    charts: HashMap<u32, (DVec3, DVec3, DVec3)>,
    pub frames: Frames,
    /// Vertex of each style guide (`None`: merged with a coincident one).
    pub style_vertex: Vec<Option<u32>>,
    /// Per sim root: `(vertex, weight)` corners; empty = outside the domain.
    pub sim_corners: Vec<Vec<(u32, f64)>>,
    pub report: DomainReport,
}

impl Surface for Domain {
    fn vertex_count(&self) -> usize {
        self.positions.len()
    }
    fn face_count(&self) -> usize {
        self.faces.len()
    }
    fn face(&self, f: usize) -> &[u32] {
        &self.faces[f]
    }
    fn position(&self, v: u32) -> DVec3 {
        self.positions[v as usize]
    }
}

/// Where a point lies in the domain: face, fan triangle `(0, a, a+1)`, `(u, v)`.
struct Location {
    face: u32,
    a: usize,
    u: f64,
    v: f64,
}

impl Domain {
    pub fn build(
        scalp: &PolyMesh,
        scalp_frames: &Frames,
        roots: &RootBindings,
        style: &[u32],
        style_frames: &[Frame],
    ) -> Result<Self, GroomError> {
        let topo = scalp.topology();
        let nf = scalp.face_count();
        let root_face: Vec<u32> = roots
            .triangle
            .iter()
            .map(|&t| scalp.triangle_face(t as usize))
            .collect();
        // Vertex → faces adjacency.
        let mut vf_off = vec![0u32; scalp.vertex_count() + 1];
        for &v in topo.face_vertices() {
            vf_off[v as usize + 1] += 1;
        }
        for i in 1..vf_off.len() {
            vf_off[i] += vf_off[i - 1];
        }
        let mut fill = vf_off.clone();
        let mut vf = vec![0u32; topo.face_vertices().len()];
        for f in 0..nf {
            for &v in topo.face(f) {
                vf[fill[v as usize] as usize] = f as u32;
                fill[v as usize] += 1;
            }
        }
        // Seed faces, then two rings.
        let mut in_domain = vec![false; nf];
        let mut frontier: Vec<u32> = Vec::new();
        for &f in &root_face {
            if !in_domain[f as usize] {
                in_domain[f as usize] = true;
                frontier.push(f);
            }
        }
        for _ in 0..2 {
            let mut next = Vec::new();
            for &f in &frontier {
                for &v in topo.face(f as usize) {
                    for &g in &vf[vf_off[v as usize] as usize..vf_off[v as usize + 1] as usize] {
                        if !in_domain[g as usize] {
                            in_domain[g as usize] = true;
                            next.push(g);
                        }
                    }
                }
            }
            frontier = next;
        }
        // Components (over shared vertices) that hold a style root.
        let mut parent: Vec<u32> = (0..nf as u32).collect();
        for v in 0..scalp.vertex_count() {
            let fs = &vf[vf_off[v] as usize..vf_off[v + 1] as usize];
            let mut first = None;
            for &f in fs.iter().filter(|&&f| in_domain[f as usize]) {
                match first {
                    None => first = Some(f),
                    Some(f0) => {
                        let (a, b) = (find(&mut parent, f0), find(&mut parent, f));
                        if a != b {
                            parent[b as usize] = a;
                        }
                    }
                }
            }
        }
        let mut styled = vec![false; nf];
        for &s in style {
            let r = find(&mut parent, root_face[s as usize]);
            styled[r as usize] = true;
        }
        let mut d = Domain {
            positions: Vec::new(),
            faces: Vec::new(),
            orig_face: Vec::new(),
            children: HashMap::new(),
            edges: HashMap::new(),
            charts: HashMap::new(),
            frames: Frames::default(),
            style_vertex: vec![None; style.len()],
            sim_corners: vec![Vec::new(); roots.len()],
            report: DomainReport::default(),
        };
        let mut local = vec![u32::MAX; scalp.vertex_count()];
        for f in 0..nf {
            if !in_domain[f] || !styled[find(&mut parent, f as u32) as usize] {
                continue;
            }
            let face: Vec<u32> = topo
                .face(f)
                .iter()
                .map(|&v| {
                    if local[v as usize] == u32::MAX {
                        local[v as usize] = d.positions.len() as u32;
                        d.positions.push(scalp.position(v));
                        d.frames.normal.push(scalp_frames.normal[v as usize]);
                        d.frames.t1.push(scalp_frames.t1[v as usize]);
                        d.frames.t2.push(scalp_frames.t2[v as usize]);
                    }
                    local[v as usize]
                })
                .collect();
            let a = scalp.face_vector_area(f);
            let n = a.normalize();
            let e1 = crate::operators::frames::tangent_from(
                n,
                scalp.position(topo.face(f)[1]) - scalp.position(topo.face(f)[0]),
            );
            let centre = topo
                .face(f)
                .iter()
                .map(|&v| scalp.position(v))
                .sum::<DVec3>()
                / topo.face(f).len() as f64;
            d.charts.insert(f as u32, (centre, e1, n.cross(e1)));
            d.add_face(face, f as u32);
        }

        // Insert style roots.
        let mut style_of_vertex: HashMap<u32, usize> = HashMap::new();
        // Canonical insertion order (by source sim guide), so the remeshed
        // domain, and so the result, does not depend on the style guides' order.
        let mut order: Vec<usize> = (0..style.len()).collect();
        order.sort_by_key(|&g| (style[g], g));
        for g in order {
            let s = style[g] as usize;
            let p = scalp.triangle_point(
                roots.triangle[s] as usize,
                roots.uv[2 * s] as f64,
                roots.uv[2 * s + 1] as f64,
            );
            let loc = d
                .locate(root_face[s], p)
                .ok_or(GroomError::InvalidParameter {
                    name: "style root",
                    value: g as f64,
                    expected: "a root inside the layer's domain",
                })?;
            let face = d.faces[loc.face as usize].clone();
            let k = face.len();
            let w = [
                (0usize, 1.0 - loc.u - loc.v),
                (loc.a, loc.u),
                (loc.a + 1, loc.v),
            ];
            let vertex = if let Some(&(c, _)) = w.iter().find(|(_, x)| *x >= 1.0 - SNAP) {
                Some(face[c])
            } else {
                None
            };
            let v = match vertex {
                Some(v) => v,
                None => {
                    // On a polygon edge?
                    let edge = if w[0].1 < SNAP {
                        Some((loc.a, loc.a + 1))
                    } else if loc.v < SNAP && loc.a == 1 {
                        Some((0, 1))
                    } else if loc.u < SNAP && loc.a + 1 == k - 1 {
                        Some((k - 1, 0))
                    } else {
                        None
                    };
                    match edge {
                        Some((i, j)) => {
                            let (x, y) = (face[i], face[j]);
                            let (px, py) = (d.positions[x as usize], d.positions[y as usize]);
                            let t = ((p - px).dot(py - px) / (py - px).length_squared())
                                .clamp(0.0, 1.0);
                            let q = d.new_vertex(px + (py - px) * t, &style_frames[g]);
                            d.split_edge(loc.face, x, y, q);
                            d.report.edge_splits += 1;
                            q
                        }
                        None => {
                            let q = d.new_vertex(p, &style_frames[g]);
                            d.split_face(loc.face, q);
                            q
                        }
                    }
                }
            };
            if style_of_vertex.contains_key(&v) {
                d.report.merged_duplicates += 1;
                continue;
            }
            style_of_vertex.insert(v, g);
            // The style vertex carries the style root's frame exactly.
            d.frames.normal[v as usize] = style_frames[g].n;
            d.frames.t1[v as usize] = style_frames[g].t1;
            d.frames.t2[v as usize] = style_frames[g].t2;
            d.style_vertex[g] = Some(v);
        }
        d.report.inserted_vertices =
            d.positions.len() - local.iter().filter(|&&l| l != u32::MAX).count();

        // Locate sim roots.
        let mut source_of: HashMap<usize, u32> = HashMap::new();
        for (g, &s) in style.iter().enumerate() {
            if let Some(v) = d.style_vertex[g] {
                source_of.entry(s as usize).or_insert(v);
            }
        }
        for i in 0..roots.len() {
            if let Some(&v) = source_of.get(&i) {
                d.sim_corners[i] = vec![(v, 1.0)];
                continue;
            }
            let p = scalp.triangle_point(
                roots.triangle[i] as usize,
                roots.uv[2 * i] as f64,
                roots.uv[2 * i + 1] as f64,
            );
            match d.locate(root_face[i], p) {
                Some(loc) => {
                    let f = &d.faces[loc.face as usize];
                    d.sim_corners[i] = vec![
                        (f[0], 1.0 - loc.u - loc.v),
                        (f[loc.a], loc.u),
                        (f[loc.a + 1], loc.v),
                    ];
                }
                None => d.report.identity_roots += 1,
            }
        }
        d.report.vertices = d.positions.len();
        d.report.faces = d.faces.len();
        Ok(d)
    }

    /// The `(vertex, weight)` corners of a point of original face `orig`.
    pub fn corners_of(&self, orig: u32, p: DVec3) -> Option<Vec<(u32, f64)>> {
        let loc = self.locate(orig, p)?;
        let f = &self.faces[loc.face as usize];
        Some(vec![
            (f[0], 1.0 - loc.u - loc.v),
            (f[loc.a], loc.u),
            (f[loc.a + 1], loc.v),
        ])
    }

    fn new_vertex(&mut self, p: DVec3, frame: &Frame) -> u32 {
        self.positions.push(p);
        self.frames.normal.push(frame.n);
        self.frames.t1.push(frame.t1);
        self.frames.t2.push(frame.t2);
        (self.positions.len() - 1) as u32
    }

    fn add_face(&mut self, face: Vec<u32>, orig: u32) -> u32 {
        let id = self.faces.len() as u32;
        let k = face.len();
        for i in 0..k {
            self.edges.insert((face[i], face[(i + 1) % k]), id);
        }
        self.faces.push(face);
        self.orig_face.push(orig);
        self.children.entry(orig).or_default().push(id);
        id
    }

    /// Replaces face `f` by the given faces (the first reuses the id).
    fn replace_face(&mut self, f: u32, mut new_faces: Vec<Vec<u32>>) {
        let old = std::mem::take(&mut self.faces[f as usize]);
        let k = old.len();
        for i in 0..k {
            self.edges.remove(&(old[i], old[(i + 1) % k]));
        }
        let orig = self.orig_face[f as usize];
        let first = new_faces.remove(0);
        let kf = first.len();
        for i in 0..kf {
            self.edges.insert((first[i], first[(i + 1) % kf]), f);
        }
        self.faces[f as usize] = first;
        for nf in new_faces {
            self.add_face(nf, orig);
        }
    }

    /// Fan-splits face `f` around the new vertex `q` inside it.
    fn split_face(&mut self, f: u32, q: u32) {
        let c = self.faces[f as usize].clone();
        let k = c.len();
        let tris = (0..k).map(|i| vec![q, c[i], c[(i + 1) % k]]).collect();
        self.replace_face(f, tris);
    }

    /// Splits edge `x → y` of face `f` at the new vertex `q`: the neighbouring
    /// face gains `q` as a corner, face `f` becomes a fan around `q`.
    fn split_edge(&mut self, f: u32, x: u32, y: u32, q: u32) {
        if let Some(&g) = self.edges.get(&(y, x)) {
            let mut c = self.faces[g as usize].clone();
            if let Some(pos) = c.iter().position(|&v| v == y) {
                c.insert(pos + 1, q);
                self.replace_face(g, vec![c]);
            }
        }
        let c = self.faces[f as usize].clone();
        let k = c.len();
        let start = c.iter().position(|&v| v == y).unwrap_or(0);
        // Cycle from y around to x (all corners of f), fanned from q.
        let cyc: Vec<u32> = (0..k).map(|i| c[(start + i) % k]).collect();
        let tris = (0..k - 1).map(|i| vec![q, cyc[i], cyc[i + 1]]).collect();
        self.replace_face(f, tris);
    }

    /// Locates `p` among the current sub-faces of original face `orig`, by
    /// barycentric coordinates in the original face's planar chart (the plane
    /// ⟂ its vector area): sub-faces of a non-planar polygon tile its chart
    /// even where they do not tile its surface, so location and the
    /// vertex/edge/interior decision stay exact.
    fn locate(&self, orig: u32, p: DVec3) -> Option<Location> {
        let kids = self.children.get(&orig)?;
        let (c0, e1, e2) = self.charts.get(&orig).copied()?;
        let chart = |q: DVec3| ((q - c0).dot(e1), (q - c0).dot(e2));
        let x = chart(p);
        let mut best: Option<(f64, Location)> = None;
        for &f in kids {
            let c = &self.faces[f as usize];
            for a in 1..c.len() - 1 {
                let (ax, ay) = chart(self.positions[c[0] as usize]);
                let (bx, by) = chart(self.positions[c[a] as usize]);
                let (cx, cy) = chart(self.positions[c[a + 1] as usize]);
                let det = (bx - ax) * (cy - ay) - (cx - ax) * (by - ay);
                if det.abs() < 1e-300 {
                    continue;
                }
                let u = ((x.0 - ax) * (cy - ay) - (cx - ax) * (x.1 - ay)) / det;
                let v = ((bx - ax) * (x.1 - ay) - (x.0 - ax) * (by - ay)) / det;
                let score = u.min(v).min(1.0 - u - v);
                if best.as_ref().is_none_or(|(bs, _)| score > *bs) {
                    best = Some((score, Location { face: f, a, u, v }));
                }
            }
        }
        best.map(|(_, mut l)| {
            // Clamp into the triangle (points a hair outside from rounding).
            l.u = l.u.max(0.0);
            l.v = l.v.max(0.0);
            let s = l.u + l.v;
            if s > 1.0 {
                l.u /= s;
                l.v /= s;
            }
            l
        })
    }
}
