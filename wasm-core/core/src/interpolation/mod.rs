//! Surface-aware interpolation of style-guide data over the scalp (the
//! de Goes 2020 grooming technique as used by the hair style mover,
//! algorithms.md §4), and the kernel baseline it replaced (§6.3).
//!
//! Per layer, the domain `Ω_ℓ` is the faces holding the layer's roots,
//! dilated by two rings, restricted to components with a style root. Style
//! roots are inserted as mesh vertices (option A of §4.4) and constrained
//! exactly; the tangential parts of segments solve the connection Laplacian
//! `L∇_UU z_U = −L∇_UC z_C` (complex Hermitian) and the normal parts and
//! lengths the scalar `L_UU h_U = −L_UC h_C`, both by faer's sparse
//! Cholesky (one symbolic analysis, shared by the two). Because the solves
//! are linear in the data, what is stored is the linear-weight form (§4.6):
//! for each sim root `r` and style guide `g`, a complex `Ω_rg` and a real
//! `W_rg`, truncated to the largest influences per sim root.

pub mod domain;
pub mod kernel;

use crate::error::GroomError;
use crate::groom::RootBindings;
use crate::mesh::PolyMesh;
use crate::operators::frames::{tangent_from, transport, Frames};
use crate::operators::{connection_laplacian, scalar_laplacian, Surface};
use domain::Domain;
/// The complex weights' type (faer's), for callers that build [`Influences`].
pub use faer::c64;

/// One style vertex's influence on a point: its index, real weight `W` and complex weight `Ω`.
pub type Influence = (u32, f64, c64);

/// The vertex responses to unit data at each style vertex (real, complex) and the factorisation kept for re-solves.
type Responses = (Mat<f64>, Mat<c64>, Option<Solver>);
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, Side};
use glam::DVec3;

/// Default number of influences kept per sim root (algorithms.md §4.6).
pub const DEFAULT_INFLUENCES: usize = 32;

/// A root frame `[t1, t2, n]` (right-handed, `n` the smooth surface normal).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub t1: DVec3,
    pub t2: DVec3,
    pub n: DVec3,
}

impl Frame {
    /// World vector → local coordinates `(t1·d, t2·d, n·d)`.
    #[inline]
    pub fn to_local(&self, d: DVec3) -> DVec3 {
        DVec3::new(self.t1.dot(d), self.t2.dot(d), self.n.dot(d))
    }
    /// Local coordinates → world vector.
    #[inline]
    pub fn to_world(&self, l: DVec3) -> DVec3 {
        self.t1 * l.x + self.t2 * l.y + self.n * l.z
    }
}

/// The frame at a surface point `(fan triangle, u, v)` of the scalp: the
/// interpolated vertex normal, and `t1` = the polygon face's first edge
/// projected on the normal's plane. Every root (sim and style) gets its
/// frame from this one rule, so a style guide and its source sim guide share
/// a frame exactly.
pub fn root_frame(scalp: &PolyMesh, triangle: usize, u: f64, v: f64) -> Frame {
    let n = scalp.triangle_normal(triangle, u, v);
    let face = scalp
        .topology()
        .face(scalp.triangle_face(triangle) as usize);
    let t1 = tangent_from(n, scalp.position(face[1]) - scalp.position(face[0]));
    Frame {
        t1,
        t2: n.cross(t1),
        n,
    }
}

/// The frames of every root of `roots` on `scalp` (the rest scalp or a
/// posed copy of it), by [`root_frame`].
pub fn root_frames(scalp: &PolyMesh, roots: &crate::groom::RootBindings) -> Vec<Frame> {
    (0..roots.len())
        .map(|i| {
            root_frame(
                scalp,
                roots.triangle[i] as usize,
                roots.uv[2 * i] as f64,
                roots.uv[2 * i + 1] as f64,
            )
        })
        .collect()
}

/// Linear interpolation weights from a layer's style guides to its sim roots,
/// as a CSR matrix over sim roots.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Influences {
    pub offsets: Vec<u32>,
    /// Index into the layer's style-guide list.
    pub style: Vec<u32>,
    /// Real weight (normal parts and lengths).
    pub w: Vec<f64>,
    /// Complex weight (tangential parts), in the sim root's frame.
    pub omega: Vec<c64>,
}

impl Influences {
    pub fn row(&self, r: usize) -> std::ops::Range<usize> {
        self.offsets[r] as usize..self.offsets[r + 1] as usize
    }
    pub fn sim_count(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }
}

/// What the domain construction did, for reports and the confidence map.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DomainReport {
    pub vertices: usize,
    pub faces: usize,
    pub inserted_vertices: usize,
    pub edge_splits: usize,
    /// Style guides dropped because another style root coincides with theirs.
    pub merged_duplicates: usize,
    /// Sim roots in components without a style root (moved by identity).
    pub identity_roots: usize,
}

/// What [`SurfaceInterpolation::new`] solves for, without the domain and
/// factors it solved with: one layer's weights made in another wasm instance
/// (a worker of the app's pool) and handed to the one that sculpts.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SurfaceWeights {
    /// The style guides (sim-guide indices) the weights were made for.
    pub style: Vec<u32>,
    pub influences: Influences,
    /// Sim roots without any influence (identity).
    pub identity: Vec<bool>,
    pub report: DomainReport,
}

/// The sim roots' frames and the style guides' (each its sim root's); a
/// style guide must be one of the layer's sim guides.
fn root_and_style_frames(
    scalp: &PolyMesh,
    roots: &RootBindings,
    style: &[u32],
) -> Result<(Vec<Frame>, Vec<Frame>), GroomError> {
    let n_sim = roots.len();
    if let Some(&s) = style.iter().find(|&&s| s as usize >= n_sim) {
        return Err(GroomError::InvalidParameter {
            name: "style guide source",
            value: s as f64,
            expected: "an index of a sim guide of the layer",
        });
    }
    let sim_frames = root_frames(scalp, roots);
    let style_frames = style.iter().map(|&s| sim_frames[s as usize]).collect();
    Ok((sim_frames, style_frames))
}

/// The surface interpolator of one layer.
#[derive(Debug)]
pub struct SurfaceInterpolation {
    pub influences: Influences,
    pub sim_frames: Vec<Frame>,
    pub style_frames: Vec<Frame>,
    /// Sim roots without any influence (identity).
    pub identity: Vec<bool>,
    pub report: DomainReport,
    /// What [`Self::weights_at`] needs: the domain, its partition and factors.
    query: Option<Query>,
}

struct Query {
    domain: Domain,
    solver: Option<Solver>,
    free_index: Vec<u32>,
    style_of_vertex: Vec<u32>,
}

impl std::fmt::Debug for Query {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Query {{ {:?} }}", self.solver)
    }
}

impl SurfaceInterpolation {
    /// Builds the weights of one layer. `roots` are the layer's sim-root
    /// bindings, `style` the sim-guide index of each style guide.
    /// `max_influences` truncates each row (`usize::MAX` keeps all).
    pub fn new(
        scalp: &PolyMesh,
        scalp_frames: &Frames,
        roots: &RootBindings,
        style: &[u32],
        max_influences: usize,
    ) -> Result<Self, GroomError> {
        let n_sim = roots.len();
        let (sim_frames, style_frames) = root_and_style_frames(scalp, roots, style)?;
        let dom = Domain::build(scalp, scalp_frames, roots, style, &style_frames)?;
        let report = dom.report.clone();
        let m = style.len();
        let nv = dom.vertex_count();

        // Partition vertices: constrained (style vertices) and free.
        let mut style_of_vertex = vec![u32::MAX; nv];
        for (g, sv) in dom.style_vertex.iter().enumerate() {
            if let Some(v) = sv {
                style_of_vertex[*v as usize] = g as u32;
            }
        }
        let mut free_index = vec![u32::MAX; nv];
        let mut n_free = 0usize;
        for v in 0..nv {
            if style_of_vertex[v] == u32::MAX {
                free_index[v] = n_free as u32;
                n_free += 1;
            }
        }
        let l = scalar_laplacian(&dom);
        let lc = connection_laplacian(&dom, &dom.frames);
        let (wr, wc, solver) = solve_responses(&l, &lc, &free_index, &style_of_vertex, n_free, m)?;
        // Vertex response of vertex v to style guide g.
        let resp_r = |v: u32, g: usize| -> f64 {
            let s = style_of_vertex[v as usize];
            if s != u32::MAX {
                (s as usize == g) as u8 as f64
            } else {
                wr[(free_index[v as usize] as usize, g)]
            }
        };
        let resp_c = |v: u32, g: usize| -> c64 {
            let s = style_of_vertex[v as usize];
            if s != u32::MAX {
                c64::new((s as usize == g) as u8 as f64, 0.0)
            } else {
                wc[(free_index[v as usize] as usize, g)]
            }
        };

        let mut inf = Influences {
            offsets: vec![0],
            ..Default::default()
        };
        let mut identity = vec![false; n_sim];
        let mut row_w = vec![0.0; m];
        let mut row_c = vec![c64::new(0.0, 0.0); m];
        let mut order: Vec<usize> = Vec::with_capacity(m);
        for r in 0..n_sim {
            let corners = &dom.sim_corners[r];
            if corners.is_empty() || m == 0 {
                identity[r] = true;
                inf.offsets.push(inf.style.len() as u32);
                continue;
            }
            let fr = &sim_frames[r];
            row_w.iter_mut().for_each(|x| *x = 0.0);
            row_c.iter_mut().for_each(|x| *x = c64::new(0.0, 0.0));
            for &(v, beta) in corners {
                let rho = transport(
                    dom.frames.normal[v as usize],
                    dom.frames.t1[v as usize],
                    fr.n,
                    fr.t1,
                    fr.t2,
                );
                for g in 0..m {
                    row_w[g] += beta * resp_r(v, g);
                    row_c[g] += rho * resp_c(v, g) * beta;
                }
            }
            order.clear();
            order.extend((0..m).filter(|&g| row_w[g] != 0.0 || row_c[g].norm() != 0.0));
            if order.len() > max_influences {
                order.sort_by(|&a, &b| row_w[b].abs().total_cmp(&row_w[a].abs()).then(a.cmp(&b)));
                order.truncate(max_influences);
                order.sort_unstable();
                let kept: f64 = order.iter().map(|&g| row_w[g]).sum();
                let scale = if kept.abs() > 1e-12 { 1.0 / kept } else { 1.0 };
                for &g in &order {
                    row_w[g] *= scale;
                    row_c[g] *= scale;
                }
            }
            for &g in &order {
                inf.style.push(g as u32);
                inf.w.push(row_w[g]);
                inf.omega.push(row_c[g]);
            }
            inf.offsets.push(inf.style.len() as u32);
        }
        Ok(Self {
            influences: inf,
            sim_frames,
            style_frames,
            identity,
            report,
            query: Some(Query {
                domain: dom,
                solver,
                free_index,
                style_of_vertex,
            }),
        })
    }

    /// The weights alone, for the style guides `style` they were built for
    /// (the domain and its factors are dropped).
    pub fn into_weights(self, style: &[u32]) -> SurfaceWeights {
        SurfaceWeights {
            style: style.to_vec(),
            influences: self.influences,
            identity: self.identity,
            report: self.report,
        }
    }

    /// The interpolator [`Self::new`] builds for `style`, from the weights it
    /// solved for (made elsewhere, e.g. in another worker): the same bits,
    /// the frames being recomputed here. Checked against the layer and the
    /// style guides; without the domain, [`Self::weights_at`] answers `None`.
    pub fn from_weights(
        scalp: &PolyMesh,
        roots: &RootBindings,
        style: &[u32],
        w: SurfaceWeights,
    ) -> Result<Self, GroomError> {
        let n_sim = roots.len();
        let m = style.len();
        if w.style != style {
            return Err(GroomError::InvalidParameter {
                name: "mover weights",
                value: w.style.len() as f64,
                expected: "weights made for the layer's style guides",
            });
        }
        let inf = &w.influences;
        let count = |what, expected, got| {
            if expected == got {
                Ok(())
            } else {
                Err(GroomError::LengthMismatch {
                    what,
                    expected,
                    got,
                })
            }
        };
        count(
            "mover weights: row offsets (sim roots + 1)",
            n_sim + 1,
            inf.offsets.len(),
        )?;
        count(
            "mover weights: identity flags (sim roots)",
            n_sim,
            w.identity.len(),
        )?;
        let total = inf.offsets.last().map_or(0, |&o| o as usize);
        count("mover weights: style indices", total, inf.style.len())?;
        count("mover weights: real weights", total, inf.w.len())?;
        count("mover weights: complex weights", total, inf.omega.len())?;
        if inf.offsets[0] != 0 || inf.offsets.windows(2).any(|p| p[0] > p[1]) {
            return Err(GroomError::InvalidParameter {
                name: "mover weights: row offsets",
                value: inf.offsets[0] as f64,
                expected: "offsets from 0 that never decrease",
            });
        }
        if let Some(&g) = inf.style.iter().find(|&&g| g as usize >= m) {
            return Err(GroomError::InvalidParameter {
                name: "mover weights: style index",
                value: g as f64,
                expected: "an index of one of the layer's style guides",
            });
        }
        if let Some(&x) = inf
            .w
            .iter()
            .chain(inf.omega.iter().flat_map(|c| [&c.re, &c.im]))
            .find(|x| !x.is_finite())
        {
            return Err(GroomError::InvalidParameter {
                name: "mover weights: weight",
                value: x,
                expected: "a finite number",
            });
        }
        let (sim_frames, style_frames) = root_and_style_frames(scalp, roots, style)?;
        Ok(Self {
            influences: w.influences,
            sim_frames,
            style_frames,
            identity: w.identity,
            report: w.report,
            query: None,
        })
    }

    /// Decoding at any surface point: the interpolation weights `(style
    /// guide, W, Ω)` at the scalp point `(fan triangle, u, v)`, in that
    /// point's root frame ([`root_frame`]). `None` outside the layer's domain.
    /// Costs one real and one complex solve per free corner of the point.
    pub fn weights_at(
        &self,
        scalp: &PolyMesh,
        triangle: usize,
        u: f64,
        v: f64,
    ) -> Option<(Frame, Vec<Influence>)> {
        let q = self.query.as_ref()?;
        let fr = root_frame(scalp, triangle, u, v);
        let p = scalp.triangle_point(triangle, u, v);
        let corners = q.domain.corners_of(scalp.triangle_face(triangle), p)?;
        let m = self.style_frames.len();
        let mut w = vec![0.0; m];
        let mut c = vec![c64::new(0.0, 0.0); m];
        for (vtx, beta) in corners {
            if beta == 0.0 {
                continue;
            }
            let rho = transport(
                q.domain.frames.normal[vtx as usize],
                q.domain.frames.t1[vtx as usize],
                fr.n,
                fr.t1,
                fr.t2,
            );
            let s = q.style_of_vertex[vtx as usize];
            if s != u32::MAX {
                w[s as usize] += beta;
                c[s as usize] += rho * beta;
            } else if let Some(solver) = &q.solver {
                let (rr, rc) = solver.response_rows(q.free_index[vtx as usize] as usize);
                for g in 0..m {
                    w[g] += beta * rr[g];
                    c[g] += rho * rc[g] * beta;
                }
            }
        }
        Some((
            fr,
            (0..m)
                .filter(|&g| w[g] != 0.0 || c[g].norm() != 0.0)
                .map(|g| (g as u32, w[g], c[g]))
                .collect(),
        ))
    }
}

/// Solves `L_UU X = −L_UC` (real) and `L∇_UU X = −L∇_UC` (complex) for the
/// vertex responses to unit data at each style vertex.
fn solve_responses(
    l: &SparseColMat<u32, f64>,
    lc: &SparseColMat<u32, c64>,
    free_index: &[u32],
    style_of_vertex: &[u32],
    n_free: usize,
    m: usize,
) -> Result<Responses, GroomError> {
    let mut tr = Vec::new();
    let mut uc_r = Vec::new();
    let mut uc_c = Vec::new();
    let mut tc = Vec::new();
    let mut br = Mat::<f64>::zeros(n_free, m);
    let mut bc = Mat::<c64>::zeros(n_free, m);
    for j in 0..l.ncols() {
        let rows = l.symbolic().row_idx_of_col_raw(j);
        let (vr, vc) = (l.val_of_col(j), lc.val_of_col(j));
        debug_assert_eq!(rows, lc.symbolic().row_idx_of_col_raw(j));
        for (k, &i) in rows.iter().enumerate() {
            let (fi, fj) = (free_index[i as usize], free_index[j]);
            if fi != u32::MAX && fj != u32::MAX {
                tr.push(Triplet::new(fi, fj, vr[k]));
                tc.push(Triplet::new(fi, fj, vc[k]));
            } else if fi != u32::MAX {
                // Column j is a constrained vertex: move to the right-hand side.
                let g = style_of_vertex[j] as usize;
                br[(fi as usize, g)] -= vr[k];
                bc[(fi as usize, g)] -= vc[k];
                uc_r.push((fi, g as u32, vr[k]));
                uc_c.push((fi, g as u32, vc[k]));
            }
        }
    }
    if n_free == 0 || m == 0 {
        return Ok((br, bc, None));
    }
    let a = SparseColMat::<u32, f64>::try_new_from_triplets(n_free, n_free, &tr)
        .map_err(|_| solver_error("assembly"))?;
    let ac = SparseColMat::<u32, c64>::try_new_from_triplets(n_free, n_free, &tc)
        .map_err(|_| solver_error("assembly"))?;
    let sym = SymbolicLlt::try_new(a.symbolic(), Side::Lower)
        .map_err(|_| solver_error("symbolic analysis"))?;
    let llt = Llt::try_new_with_symbolic(sym.clone(), a.as_ref(), Side::Lower)
        .map_err(|_| solver_error("scalar Laplacian is not positive definite"))?;
    let lltc = Llt::try_new_with_symbolic(sym, ac.as_ref(), Side::Lower)
        .map_err(|_| solver_error("connection Laplacian is not positive definite"))?;
    llt.solve_in_place(br.as_mut());
    lltc.solve_in_place(bc.as_mut());
    Ok((
        br,
        bc,
        Some(Solver {
            llt,
            lltc,
            uc_r,
            uc_c,
            n_free,
            m,
        }),
    ))
}

/// The factorizations of one layer's free block, kept for queries at
/// arbitrary surface points (a few solves per query).
pub struct Solver {
    llt: Llt<u32, f64>,
    lltc: Llt<u32, c64>,
    /// Entries of `L_UC` and `L∇_UC`: (free row, style guide, value).
    uc_r: Vec<(u32, u32, f64)>,
    uc_c: Vec<(u32, u32, c64)>,
    n_free: usize,
    m: usize,
}

impl std::fmt::Debug for Solver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Solver {{ free: {}, style guides: {} }}",
            self.n_free, self.m
        )
    }
}

impl Solver {
    /// Row `u` (a free vertex) of the responses: `X[u, ·] = −e_uᵀ A⁻¹ L_UC`.
    /// For the Hermitian complex system `e_uᵀ A⁻¹ = conj(A⁻¹ e_u)ᵀ`.
    fn response_rows(&self, u: usize) -> (Vec<f64>, Vec<c64>) {
        let mut y = Mat::<f64>::zeros(self.n_free, 1);
        y[(u, 0)] = 1.0;
        self.llt.solve_in_place(y.as_mut());
        let mut z = Mat::<c64>::zeros(self.n_free, 1);
        z[(u, 0)] = c64::new(1.0, 0.0);
        self.lltc.solve_in_place(z.as_mut());
        let mut wr = vec![0.0; self.m];
        let mut wc = vec![c64::new(0.0, 0.0); self.m];
        for &(i, g, v) in &self.uc_r {
            wr[g as usize] -= y[(i as usize, 0)] * v;
        }
        for &(i, g, v) in &self.uc_c {
            wc[g as usize] -= z[(i as usize, 0)].conj() * v;
        }
        (wr, wc)
    }
}

fn solver_error(what: &'static str) -> GroomError {
    GroomError::InvalidParameter {
        name: "style-mover solve",
        value: f64::NAN,
        expected: what,
    }
}

#[cfg(test)]
pub(crate) mod tests;
