//! Identity tests of the polygon operators (algorithms.md §3.4).
use super::*;
use crate::rng::Rng;
use faer::sparse::SparseColMat;

/// A flat list of polygons over f64 positions (test fixture).
pub(crate) struct Soup {
    pub positions: Vec<DVec3>,
    pub faces: Vec<Vec<u32>>,
}

impl Surface for Soup {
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

/// An n×n grid over [0,1]², lifted by `height`, as quads or split triangles.
pub(crate) fn grid(n: usize, triangles: bool, height: impl Fn(f64, f64) -> f64) -> Soup {
    let mut positions = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (i as f64 / n as f64, j as f64 / n as f64);
            positions.push(DVec3::new(x, y, height(x, y)));
        }
    }
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut faces = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let q = [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)];
            if triangles {
                faces.push(vec![q[0], q[1], q[2]]);
                faces.push(vec![q[0], q[2], q[3]]);
            } else {
                faces.push(q.to_vec());
            }
        }
    }
    Soup { positions, faces }
}

fn curved(x: f64, y: f64) -> f64 {
    0.3 * (3.0 * x).sin() * (2.0 * y).cos()
}

fn dense<T: Copy + Default>(m: &SparseColMat<u32, T>) -> Vec<Vec<T>> {
    let n = m.nrows();
    let mut d = vec![vec![T::default(); m.ncols()]; n];
    for j in 0..m.ncols() {
        let rows = m.symbolic().row_idx_of_col_raw(j);
        let vals = m.val_of_col(j);
        for (r, v) in rows.iter().zip(vals) {
            d[*r as usize][j] = *v;
        }
    }
    d
}

fn matvec(d: &[Vec<f64>], x: &[f64]) -> Vec<f64> {
    d.iter()
        .map(|row| row.iter().zip(x).map(|(a, b)| a * b).sum())
        .collect()
}

fn interior(n: usize) -> Vec<usize> {
    let mut v = Vec::new();
    for j in 1..n {
        for i in 1..n {
            v.push(j * (n + 1) + i);
        }
    }
    v
}

fn random_polygon(k: usize, rng: &mut Rng) -> Vec<DVec3> {
    (0..k)
        .map(|i| {
            let a = i as f64 / k as f64 * std::f64::consts::TAU + rng.range(-0.2, 0.2);
            let r = rng.range(0.7, 1.3);
            DVec3::new(r * a.cos(), r * a.sin(), rng.range(-0.3, 0.3))
        })
        .collect()
}

#[test]
fn scalar_laplacian_is_symmetric_psd_with_constants_in_the_kernel() {
    let mut rng = Rng::new(1);
    for tri in [false, true] {
        let s = grid(12, tri, curved);
        let l = dense(&scalar_laplacian(&s));
        let n = l.len();
        let norm = l.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
        for i in 0..n {
            for j in 0..n {
                assert!((l[i][j] - l[j][i]).abs() <= 1e-12 * norm);
            }
        }
        let ones = vec![1.0; n];
        assert!(matvec(&l, &ones).iter().all(|x| x.abs() <= 1e-12 * norm));
        for _ in 0..20 {
            let x: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
            let q: f64 = matvec(&l, &x).iter().zip(&x).map(|(a, b)| a * b).sum();
            assert!(q >= -1e-12, "xᵀLx = {q} (seed 1)");
        }
    }
}

#[test]
fn planar_linear_functions_are_harmonic_at_interior_vertices() {
    for tri in [false, true] {
        let s = grid(12, tri, |_, _| 0.0);
        let l = dense(&scalar_laplacian(&s));
        let u: Vec<f64> = s
            .positions
            .iter()
            .map(|p| 2.0 * p.x - 3.0 * p.y + 0.5)
            .collect();
        let lu = matvec(&l, &u);
        for v in interior(12) {
            assert!(lu[v].abs() < 1e-12, "vertex {v}: {}", lu[v]);
        }
    }
}

#[test]
fn per_face_identities_on_random_non_planar_polygons() {
    let mut rng = Rng::new(2);
    for k in [3usize, 4, 5, 7] {
        for _ in 0..20 {
            let x = random_polygon(k, &mut rng);
            let op = FaceOperators::new(&x);
            let n = op.normal;
            // U V = I − n nᵀ on face vectors.
            for axis in [DVec3::X, DVec3::Y, DVec3::Z] {
                let oneform: Vec<f64> = op.flat.iter().map(|r| r.dot(axis)).collect();
                let back: DVec3 = op.sharp.iter().zip(&oneform).map(|(c, w)| *c * *w).sum();
                assert!((back - (axis - n * n.dot(axis))).length() < 1e-12, "k={k}");
            }
            // G = U D and linear precision: G u = projected gradient of a linear u.
            let grad = DVec3::new(0.7, -1.3, 2.1);
            let u: Vec<f64> = x.iter().map(|p| grad.dot(*p) + 0.4).collect();
            let gu: DVec3 = op.gradient.iter().zip(&u).map(|(c, w)| *c * *w).sum();
            let du: Vec<f64> = (0..k).map(|i| u[(i + 1) % k] - u[i]).collect();
            let udu: DVec3 = op.sharp.iter().zip(&du).map(|(c, w)| *c * *w).sum();
            let proj = grad - n * n.dot(grad);
            assert!((gu - proj).length() < 1e-12, "k={k}: {gu} vs {proj}");
            assert!((udu - gu).length() < 1e-12);
            // P V = 0.
            let p = op.projection();
            for axis in [DVec3::X, DVec3::Y, DVec3::Z] {
                for i in 0..k {
                    let pv: f64 = (0..k).map(|j| p[i * k + j] * op.flat[j].dot(axis)).sum();
                    assert!(pv.abs() < 1e-12);
                }
            }
            // The inner product is symmetric positive definite on 1-forms.
            let m = op.inner_product();
            let w: Vec<f64> = (0..k).map(|_| rng.normal()).collect();
            let q: f64 = (0..k)
                .map(|i| (0..k).map(|j| w[i] * m[i * k + j] * w[j]).sum::<f64>())
                .sum();
            assert!(q > 0.0);
        }
    }
}

/// Cotan Laplacian: L_ij = −½(cot α_ij + cot β_ij), L_ii = −Σ_j L_ij.
fn cotan_laplacian(s: &Soup) -> Vec<Vec<f64>> {
    let n = s.positions.len();
    let mut l = vec![vec![0.0; n]; n];
    for f in &s.faces {
        for c in 0..3 {
            let (i, j, o) = (
                f[c] as usize,
                f[(c + 1) % 3] as usize,
                f[(c + 2) % 3] as usize,
            );
            let (a, b) = (
                s.positions[i] - s.positions[o],
                s.positions[j] - s.positions[o],
            );
            let cot = a.dot(b) / a.cross(b).length();
            l[i][j] -= 0.5 * cot;
            l[j][i] -= 0.5 * cot;
            l[i][i] += 0.5 * cot;
            l[j][j] += 0.5 * cot;
        }
    }
    l
}

#[test]
fn equals_the_cotan_laplacian_on_triangle_meshes() {
    let s = grid(8, true, curved);
    let l = dense(&scalar_laplacian(&s));
    let c = cotan_laplacian(&s);
    for i in 0..l.len() {
        for j in 0..l.len() {
            assert!(
                (l[i][j] - c[i][j]).abs() < 1e-12,
                "({i},{j}) {} vs {}",
                l[i][j],
                c[i][j]
            );
        }
    }
}

#[test]
fn lumped_mass_sums_to_the_area() {
    let s = grid(10, false, |_, _| 0.0);
    let m = lumped_mass(&s);
    assert!((m.iter().sum::<f64>() - 1.0).abs() < 1e-12);
}

#[test]
fn connection_laplacian_is_hermitian_psd_and_kills_parallel_fields_on_planes() {
    let mut rng = Rng::new(3);
    for (height, planar) in [
        (curved as fn(f64, f64) -> f64, false),
        (|_: f64, _: f64| 0.0, true),
    ] {
        for tri in [false, true] {
            let s = grid(12, tri, height);
            let fr = Frames::of_surface(&s);
            let lc = dense(&connection_laplacian(&s, &fr));
            let n = lc.len();
            for i in 0..n {
                for j in 0..n {
                    assert!((lc[i][j] - lc[j][i].conj()).norm() < 1e-12);
                }
            }
            for _ in 0..10 {
                let z: Vec<c64> = (0..n)
                    .map(|_| c64::new(rng.normal(), rng.normal()))
                    .collect();
                let q: c64 = (0..n)
                    .map(|i| z[i].conj() * (0..n).map(|j| lc[i][j] * z[j]).sum::<c64>())
                    .sum();
                assert!(q.re >= -1e-12 && q.im.abs() < 1e-9);
            }
            // A constant ambient direction, expressed in each vertex frame.
            let d = DVec3::new(0.6, 0.8, 0.0);
            let z: Vec<c64> = (0..n)
                .map(|v| {
                    let t = d - fr.normal[v] * fr.normal[v].dot(d);
                    frames::to_complex(t, fr.t1[v], fr.t2[v])
                })
                .collect();
            let res: f64 = (0..n)
                .map(|i| (0..n).map(|j| lc[i][j] * z[j]).sum::<c64>().norm())
                .fold(0.0, f64::max);
            if planar {
                assert!(res < 1e-12, "parallel field not in the kernel: {res}");
            } else {
                assert!(
                    res > 1e-3,
                    "curved mesh should transport non-trivially: {res}"
                );
            }
        }
    }
}

#[test]
fn connection_laplacian_equals_scalar_laplacian_with_identity_transport_on_a_plane() {
    let s = grid(6, false, |_, _| 0.0);
    let fr = Frames::from_normals_and_hints(
        vec![DVec3::Z; s.positions.len()],
        &vec![DVec3::X; s.positions.len()],
    );
    let l = dense(&scalar_laplacian(&s));
    let lc = dense(&connection_laplacian(&s, &fr));
    for i in 0..l.len() {
        for j in 0..l.len() {
            assert!((lc[i][j] - c64::new(l[i][j], 0.0)).norm() < 1e-12);
        }
    }
}
