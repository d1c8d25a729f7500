//! Discrete differential operators on polygon meshes after de Goes, Butts &
//! Desbrun 2020, "Discrete Differential Operators on Polygonal Meshes"
//! (ACM TOG 39(4):110), as specified in algorithms.md §3.
//!
//! Per face `f` with corners `x_0 … x_{k−1}`: vector area `a_f`, normal `n_f`,
//! gradient `G_f` (column `i` = `n_f × (x_{i−1} − x_{i+1}) / (2A_f)`), flat
//! `V_f` (row `i` = edge `e_i` projected on the face plane), sharp `U_f`
//! (column `i` = `n_f × (m_i − c_f) / A_f`), projection `P_f = I − V_f U_f`,
//! and the weak Laplacian `L_f = A_f G_fᵀG_f + λ (P_f D_f)ᵀ(P_f D_f)`, `λ = 1`.
//! The connection Laplacian for tangent fields (complex Hermitian form,
//! §3.3) is `L∇_f,ij = conj(ρ_i) ρ_j L_f,ij` with `ρ_i` the Levi-Civita
//! transport from vertex `i`'s tangent frame to the face's: because `G_f`'s
//! columns lie in the face plane, `(T_fᵀG_f)ᵀ(T_fᵀG_f) = G_fᵀG_f`.

pub mod frames;

use faer::c64;
use faer::sparse::{SparseColMat, Triplet};
use glam::DVec3;

pub use frames::{transport, Frames};

/// The stabilisation weight λ of the inner product (the paper's recommended 1).
pub const LAMBDA: f64 = 1.0;

/// What the operators need of a surface: polygon faces and f64 positions.
pub trait Surface {
    fn vertex_count(&self) -> usize;
    fn face_count(&self) -> usize;
    fn face(&self, f: usize) -> &[u32];
    fn position(&self, v: u32) -> DVec3;
}

impl Surface for crate::mesh::PolyMesh {
    fn vertex_count(&self) -> usize {
        crate::mesh::PolyMesh::vertex_count(self)
    }
    fn face_count(&self) -> usize {
        crate::mesh::PolyMesh::face_count(self)
    }
    fn face(&self, f: usize) -> &[u32] {
        self.topology().face(f)
    }
    fn position(&self, v: u32) -> DVec3 {
        crate::mesh::PolyMesh::position(self, v)
    }
}

/// The local operators of one polygon face.
#[derive(Clone, Debug)]
pub struct FaceOperators {
    pub k: usize,
    pub area: f64,
    pub normal: DVec3,
    /// Gradient: `k` columns (3-vectors).
    pub gradient: Vec<DVec3>,
    /// Flat: `k` rows (3-vectors).
    pub flat: Vec<DVec3>,
    /// Sharp: `k` columns (3-vectors).
    pub sharp: Vec<DVec3>,
}

impl FaceOperators {
    pub fn new(x: &[DVec3]) -> Self {
        let k = x.len();
        let mut a = DVec3::ZERO;
        for i in 0..k {
            a += x[i].cross(x[(i + 1) % k]);
        }
        a *= 0.5;
        let area = a.length();
        let normal = a / area;
        let centroid = x.iter().copied().sum::<DVec3>() / k as f64;
        let gradient = (0..k)
            .map(|i| normal.cross(x[(i + k - 1) % k] - x[(i + 1) % k]) / (2.0 * area))
            .collect();
        let flat = (0..k)
            .map(|i| {
                let e = x[(i + 1) % k] - x[i];
                e - normal * normal.dot(e)
            })
            .collect();
        let sharp = (0..k)
            .map(|i| normal.cross(0.5 * (x[i] + x[(i + 1) % k]) - centroid) / area)
            .collect();
        Self {
            k,
            area,
            normal,
            gradient,
            flat,
            sharp,
        }
    }

    /// `P_f = I − V_f U_f`, row-major `k×k`.
    pub fn projection(&self) -> Vec<f64> {
        let k = self.k;
        let mut p = vec![0.0; k * k];
        for i in 0..k {
            for j in 0..k {
                p[i * k + j] = if i == j { 1.0 } else { 0.0 } - self.flat[i].dot(self.sharp[j]);
            }
        }
        p
    }

    /// `P_f D_f`, row-major `k×k`, with `(D u)_i = u_{i+1} − u_i`.
    pub fn projected_difference(&self) -> Vec<f64> {
        let k = self.k;
        let p = self.projection();
        let mut pd = vec![0.0; k * k];
        for i in 0..k {
            for j in 0..k {
                // (P D)_{ij} = Σ_l P_il D_lj, D_lj = −1 if j = l, +1 if j = l+1.
                pd[i * k + j] = p[i * k + (j + k - 1) % k] - p[i * k + j];
            }
        }
        pd
    }

    /// The 1-form inner product `M_f = A_f U_fᵀU_f + λ P_fᵀP_f`, row-major.
    #[cfg(test)]
    pub fn inner_product(&self) -> Vec<f64> {
        let k = self.k;
        let p = self.projection();
        let mut m = vec![0.0; k * k];
        for i in 0..k {
            for j in 0..k {
                let pp: f64 = (0..k).map(|l| p[l * k + i] * p[l * k + j]).sum();
                m[i * k + j] = self.area * self.sharp[i].dot(self.sharp[j]) + LAMBDA * pp;
            }
        }
        m
    }

    /// The weak (positive semi-definite) Laplacian `L_f`, row-major `k×k`.
    pub fn laplacian(&self) -> Vec<f64> {
        let k = self.k;
        let pd = self.projected_difference();
        let mut l = vec![0.0; k * k];
        for i in 0..k {
            for j in 0..k {
                let s: f64 = (0..k).map(|r| pd[r * k + i] * pd[r * k + j]).sum();
                l[i * k + j] = self.area * self.gradient[i].dot(self.gradient[j]) + LAMBDA * s;
            }
        }
        l
    }
}

fn face_positions<S: Surface>(s: &S, f: usize, buf: &mut Vec<DVec3>) {
    buf.clear();
    buf.extend(s.face(f).iter().map(|&v| s.position(v)));
}

/// The global scalar Laplacian `L = Σ_f E_fᵀ L_f E_f` (PSD, `L·1 = 0`).
pub fn scalar_laplacian<S: Surface>(s: &S) -> SparseColMat<u32, f64> {
    let n = s.vertex_count();
    let mut trip = Vec::new();
    let mut x = Vec::new();
    for f in 0..s.face_count() {
        face_positions(s, f, &mut x);
        let op = FaceOperators::new(&x);
        let lf = op.laplacian();
        let vs = s.face(f);
        for i in 0..op.k {
            for j in 0..op.k {
                trip.push(Triplet::new(vs[i], vs[j], lf[i * op.k + j]));
            }
        }
    }
    SparseColMat::try_new_from_triplets(n, n, &trip).expect("indices are in range")
}

/// The connection Laplacian on vertex tangent fields in complex form:
/// `L∇ = Σ_f E_fᵀ L∇_f E_f`, Hermitian PSD, same sparsity as `L`.
pub fn connection_laplacian<S: Surface>(s: &S, frames: &Frames) -> SparseColMat<u32, c64> {
    let n = s.vertex_count();
    let mut trip = Vec::new();
    let mut x = Vec::new();
    let mut rho = Vec::new();
    for f in 0..s.face_count() {
        face_positions(s, f, &mut x);
        let op = FaceOperators::new(&x);
        let lf = op.laplacian();
        let vs = s.face(f);
        let (t1f, t2f) = frames::face_tangents(op.normal, x[1] - x[0]);
        rho.clear();
        rho.extend(vs.iter().map(|&v| {
            transport(
                frames.normal[v as usize],
                frames.t1[v as usize],
                op.normal,
                t1f,
                t2f,
            )
        }));
        for i in 0..op.k {
            for j in 0..op.k {
                let w = rho[i].conj() * rho[j] * lf[i * op.k + j];
                trip.push(Triplet::new(vs[i], vs[j], w));
            }
        }
    }
    SparseColMat::try_new_from_triplets(n, n, &trip).expect("indices are in range")
}

/// Lumped vertex mass `M_v = Σ_{f∋v} A_f / k_f`.
#[cfg(test)]
pub fn lumped_mass<S: Surface>(s: &S) -> Vec<f64> {
    let mut m = vec![0.0; s.vertex_count()];
    let mut x = Vec::new();
    for f in 0..s.face_count() {
        face_positions(s, f, &mut x);
        let op = FaceOperators::new(&x);
        for &v in s.face(f) {
            m[v as usize] += op.area / op.k as f64;
        }
    }
    m
}

#[cfg(test)]
mod tests;
