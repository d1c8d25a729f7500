//! A generator of production-like broken scalps for tests: a curved head
//! (a lat-long sphere of quads) with any mix of the defects real character
//! heads have, each injected where it can be checked.

use crate::demo::lat_long_mesh;
use crate::rng::Rng;
use glam::DVec3;

/// One kind of defect.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Defect {
    /// A meridian seam whose vertices are duplicated (UV-split), faces on one side using the copies.
    SplitSeam,
    /// Vertices no face uses.
    Unreferenced,
    /// A fin triangle on an edge of the head: the edge is shared by three faces.
    Fin,
    /// A flap triangle touching the head at one vertex only (a bow-tie vertex).
    Bowtie,
    /// Some of the head's faces wound the other way.
    FlippedFaces,
    /// A separate eyeball shell poking out of the head, wound inwards.
    FlippedShell,
    /// Faces with no area: a collinear triangle and a triangle at one point.
    ZeroArea,
    /// A hole: faces removed from the head.
    Hole,
    /// A T-junction: a quad edge split on one side only (a pentagon beside a quad).
    TJunction,
    /// Concave and non-planar n-gons: runs of quads merged into L-shaped octagons, and a 10-gon.
    ConcaveNgons,
    /// A face listing one vertex twice (not next to each other), and one with a collapsed edge.
    RepeatedCorner,
    /// The whole head wound inwards (a file from a tool with the other convention).
    InvertedHead,
}

impl Defect {
    pub const ALL: [Defect; 12] = [
        Defect::SplitSeam,
        Defect::Unreferenced,
        Defect::Fin,
        Defect::Bowtie,
        Defect::FlippedFaces,
        Defect::FlippedShell,
        Defect::ZeroArea,
        Defect::Hole,
        Defect::TJunction,
        Defect::ConcaveNgons,
        Defect::RepeatedCorner,
        Defect::InvertedHead,
    ];
}

/// Raw arrays of a mesh as a file lists them.
#[derive(Clone, Debug)]
pub struct RawFaces {
    pub offsets: Vec<u32>,
    pub vertices: Vec<u32>,
    pub positions: Vec<f32>,
    /// Faces of the head (not of added shells, fins or flaps).
    pub head_faces: usize,
}

impl RawFaces {
    fn faces(&self) -> Vec<Vec<u32>> {
        self.offsets
            .windows(2)
            .map(|w| self.vertices[w[0] as usize..w[1] as usize].to_vec())
            .collect()
    }
    fn set_faces(&mut self, faces: &[Vec<u32>]) {
        self.offsets = vec![0];
        self.vertices.clear();
        for f in faces {
            self.vertices.extend(f);
            self.offsets.push(self.vertices.len() as u32);
        }
    }
    fn push_vertex(&mut self, p: DVec3) -> u32 {
        self.positions.extend([p.x as f32, p.y as f32, p.z as f32]);
        (self.positions.len() / 3 - 1) as u32
    }
    fn pos(&self, v: u32) -> DVec3 {
        let i = 3 * v as usize;
        DVec3::new(
            self.positions[i] as f64,
            self.positions[i + 1] as f64,
            self.positions[i + 2] as f64,
        )
    }
}

/// The unit-sphere head of `nu × nv` quads (outward), with the defects applied in order.
pub fn nasty_head(nu: usize, nv: usize, defects: &[Defect], seed: u64) -> RawFaces {
    let m = lat_long_mesh(nu, nv, |u, v| {
        let (th, ph) = (u * std::f64::consts::TAU, v * std::f64::consts::PI);
        DVec3::new(ph.sin() * th.cos(), ph.cos(), ph.sin() * th.sin())
    });
    let t = m.topology();
    let mut r = RawFaces {
        offsets: t.face_offsets().to_vec(),
        vertices: t.face_vertices().to_vec(),
        positions: m.positions().to_vec(),
        head_faces: t.face_count(),
    };
    let mut rng = Rng::new(seed);
    for &d in defects {
        apply(&mut r, d, &mut rng);
    }
    r
}

/// A quad of the head away from the poles and the seam, by a fraction of
/// the way round and down.
fn head_quad(faces: &[Vec<u32>], head: usize, r: &RawFaces, around: f64, down: f64) -> usize {
    let want = {
        let (th, ph) = (around * std::f64::consts::TAU, down * std::f64::consts::PI);
        DVec3::new(ph.sin() * th.cos(), ph.cos(), ph.sin() * th.sin())
    };
    (0..head)
        .filter(|&f| faces[f].len() == 4)
        .min_by(|&a, &b| {
            let c = |f: usize| faces[f].iter().map(|&v| r.pos(v)).sum::<DVec3>() / 4.0;
            c(a).distance(want).total_cmp(&c(b).distance(want))
        })
        .unwrap_or(0)
}

fn apply(r: &mut RawFaces, d: Defect, rng: &mut Rng) {
    let mut faces = r.faces();
    let head = r.head_faces.min(faces.len());
    match d {
        Defect::SplitSeam => {
            // Duplicate every vertex at x ≥ 0 on the meridian z = 0 (th = 0);
            // faces with a corner at positive z use the copies.
            let n = r.positions.len() / 3;
            let mut copy = vec![u32::MAX; n];
            for v in 0..n as u32 {
                let p = r.pos(v);
                if p.z.abs() < 1e-6 && p.x > 1e-6 {
                    copy[v as usize] = r.push_vertex(p);
                }
            }
            for face in faces.iter_mut().take(head) {
                let c = face.iter().map(|&v| r.pos(v)).sum::<DVec3>();
                if c.z > 0.0 {
                    for v in face.iter_mut() {
                        if copy[*v as usize] != u32::MAX {
                            *v = copy[*v as usize];
                        }
                    }
                }
            }
        }
        Defect::Unreferenced => {
            for _ in 0..7 {
                let p = DVec3::new(rng.range(-2.0, 2.0), rng.range(-2.0, 2.0), 3.0);
                r.push_vertex(p);
            }
        }
        Defect::Fin => {
            let f = head_quad(&faces, head, r, 0.3, 0.45);
            let (a, b) = (faces[f][0], faces[f][1]);
            let mid = (r.pos(a) + r.pos(b)) * 0.5;
            let tip = r.push_vertex(mid * 1.15);
            faces.push(vec![a, b, tip]);
        }
        Defect::Bowtie => {
            let f = head_quad(&faces, head, r, 0.6, 0.55);
            let a = faces[f][0];
            let p = r.pos(a);
            let side = p.cross(DVec3::Y).normalize_or(DVec3::X) * 0.05;
            let q1 = r.push_vertex(p * 1.1 + side);
            let q2 = r.push_vertex(p * 1.1 - side);
            faces.push(vec![a, q1, q2]);
        }
        Defect::FlippedFaces => {
            for face in faces.iter_mut().take(head) {
                if rng.uniform() < 0.1 {
                    face.reverse();
                }
            }
        }
        Defect::FlippedShell => {
            // An eyeball of radius 0.2 centred 0.95 out along +z, wound inwards.
            let eye = lat_long_mesh(12, 8, |u, v| {
                let (th, ph) = (u * std::f64::consts::TAU, v * std::f64::consts::PI);
                DVec3::new(0.0, 0.1, 0.95)
                    + 0.2 * DVec3::new(ph.sin() * th.cos(), ph.cos(), ph.sin() * th.sin())
            });
            let base = (r.positions.len() / 3) as u32;
            r.positions.extend_from_slice(eye.positions());
            let et = eye.topology();
            for f in 0..et.face_count() {
                let mut face: Vec<u32> = et.face(f).iter().map(|&v| v + base).collect();
                face.reverse();
                faces.push(face);
            }
        }
        Defect::ZeroArea => {
            let f = head_quad(&faces, head, r, 0.1, 0.6);
            let (a, b) = (faces[f][0], faces[f][1]);
            let mid = r.push_vertex((r.pos(a) + r.pos(b)) * 0.5);
            faces.push(vec![a, mid, b]);
            let p = r.pos(a);
            let (x, y) = (r.push_vertex(p), r.push_vertex(p));
            faces.push(vec![x, y, a]);
        }
        Defect::Hole => {
            let f = head_quad(&faces, head, r, 0.8, 0.35);
            let c = faces[f].iter().map(|&v| r.pos(v)).sum::<DVec3>() / 4.0;
            let mut k = 0;
            let mut i = 0;
            faces.retain(|face| {
                let keep = i >= head || {
                    let fc = face.iter().map(|&v| r.pos(v)).sum::<DVec3>() / face.len() as f64;
                    fc.distance(c) > 0.2
                };
                i += 1;
                if !keep {
                    k += 1;
                }
                keep
            });
            r.head_faces = head - k;
            r.set_faces(&faces);
            return;
        }
        Defect::TJunction => {
            let f = head_quad(&faces, head, r, 0.45, 0.4);
            let (a, b) = (faces[f][0], faces[f][1]);
            let m = r.push_vertex((r.pos(a) + r.pos(b)) * 0.5);
            faces[f].insert(1, m);
        }
        Defect::ConcaveNgons => {
            // Three quads in an L (f, its neighbour across one edge, and that
            // one's neighbour across another) merged into one concave octagon.
            let f = head_quad(&faces, head, r, 0.15, 0.3);
            if let Some(l) = merge_l(&faces, f, head) {
                let (merged, remove) = l;
                faces[f] = merged;
                let mut remove = remove;
                remove.sort_unstable_by(|a, b| b.cmp(a));
                for g in remove {
                    faces.remove(g);
                }
                r.head_faces = head - 2;
            }
            // A non-planar 10-gon cap over its own ring, lifted in a zig-zag.
            let ring: Vec<u32> = (0..10)
                .map(|i| {
                    let a = i as f64 * std::f64::consts::TAU / 10.0;
                    let lift = if i % 2 == 0 { 0.03 } else { -0.03 };
                    r.push_vertex(DVec3::new(0.1 * a.cos(), -1.2 + lift, 0.1 * a.sin()))
                })
                .collect();
            faces.push(ring);
        }
        Defect::RepeatedCorner => {
            let f = head_quad(&faces, head, r, 0.7, 0.7);
            let (a, b, c) = (faces[f][0], faces[f][1], faces[f][2]);
            let e = r.push_vertex(r.pos(a) * 1.01 + DVec3::new(0.0, 0.02, 0.0));
            faces.push(vec![a, e, b, e, c]);
            let g = head_quad(&faces, head, r, 0.25, 0.65);
            let q = faces[g].clone();
            faces.push(vec![q[0], q[1], q[1], q[2], q[3]]);
        }
        Defect::InvertedHead => {
            for face in faces.iter_mut().take(head) {
                face.reverse();
            }
        }
    }
    r.set_faces(&faces);
}

/// Merges quad `f` with its neighbour `g` across one edge and `g`'s
/// neighbour `h` across the edge at the shared corner: an L of three quads,
/// one octagon with a reflex corner (270°) where the three meet.
fn merge_l(faces: &[Vec<u32>], f: usize, head: usize) -> Option<(Vec<u32>, Vec<usize>)> {
    // Whether face `g` has the directed edge b → a.
    let shares = |g: usize, a: u32, b: u32| {
        let q = &faces[g];
        (0..q.len()).any(|i| q[i] == b && q[(i + 1) % q.len()] == a)
    };
    let q = &faces[f];
    let g = (0..head).find(|&g| g != f && faces[g].len() == 4 && shares(g, q[1], q[2]))?;
    let p = &faces[g];
    let i = (0..4).find(|&i| p[i] == q[2])?;
    // g = q2 q1 g2 g3 (CCW); f ∪ g = q0 q1 g2 g3 q2 q3.
    let (g2, g3) = (p[(i + 2) % 4], p[(i + 3) % 4]);
    // h across g's edge q1 → g2: h = g2 q1 h2 h3.
    let h = (0..head).find(|&h| h != f && h != g && faces[h].len() == 4 && shares(h, q[1], g2))?;
    let s = &faces[h];
    let j = (0..4).find(|&j| s[j] == g2)?;
    let (h2, h3) = (s[(j + 2) % 4], s[(j + 3) % 4]);
    Some((vec![q[0], q[1], h2, h3, g2, g3, q[2], q[3]], vec![g, h]))
}
