//! Style-guide selection by k-means on sim-guide roots (talk §2,
//! algorithms.md §2).
//!
//! Per layer and per connected scalp region of the layer: `k = max(1,
//! round(p · N))` split over the regions by largest remainder with at least
//! one each; greedy k-means++ initialisation as scikit-learn defines it
//! (`2 + ⌊ln k⌋` candidates per centre drawn by inverse CDF on `D²`, keep the
//! one with the smallest potential); Lloyd iterations until labels stop
//! changing or the centre shift `Σ |c_new − c_old|² ≤ tol · mean_d Var(y_d)`
//! (`tol = 1e-4`, scikit-learn's rule), at most 300, with a final assignment
//! so labels match the centres; empty clusters move to the points farthest
//! from their centres. Each cluster's member nearest its centroid becomes a
//! style guide, so style guides are distinct and never mix layers.
//!
//! Where a layer covers both sides of a thin part (ears, lids), features are
//! normal-augmented, `y = [x, s̄ n]` with `s̄ = √(A_ℓ / k_ℓ)` the expected
//! style-guide spacing, so roots on opposite sheets are never clustered
//! together. Same seed, same result.

use crate::error::{check_range, GroomError};
use crate::groom::{Groom, Layer, Role};
use crate::kernel_interpolation::GuideIndex;
use crate::mesh::{find_root as find, PolyMesh};
use crate::rng::{hash3, Rng};
use glam::DVec3;

pub const MAX_ITER: usize = 300;
pub const TOL: f64 = 1e-4;

/// A set of `n` points of dimension `dim`, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Points {
    pub data: Vec<f64>,
    pub dim: usize,
}

impl Points {
    pub fn new(data: Vec<f64>, dim: usize) -> Self {
        Self { data, dim }
    }
    pub fn from_vec3(p: &[DVec3]) -> Self {
        Self {
            data: p.iter().flat_map(|x| x.to_array()).collect(),
            dim: 3,
        }
    }
    pub fn len(&self) -> usize {
        self.data.len() / self.dim
    }
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
    #[inline]
    pub fn row(&self, i: usize) -> &[f64] {
        &self.data[i * self.dim..(i + 1) * self.dim]
    }
}

/// Squared distance, unrolled for the feature sizes used (3 and 6).
#[inline(always)]
fn d2(a: &[f64], b: &[f64]) -> f64 {
    match (a.len(), b.len()) {
        (3, 3) => {
            let (x, y, z) = (a[0] - b[0], a[1] - b[1], a[2] - b[2]);
            x * x + y * y + z * z
        }
        (6, 6) => {
            let (x, y, z) = (a[0] - b[0], a[1] - b[1], a[2] - b[2]);
            let (u, v, w) = (a[3] - b[3], a[4] - b[4], a[5] - b[5]);
            (x * x + y * y + z * z) + (u * u + v * v + w * w)
        }
        _ => a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum(),
    }
}

/// k-means result on one point set.
#[derive(Clone, Debug, PartialEq)]
pub struct KMeans {
    pub centers: Points,
    pub labels: Vec<u32>,
    pub inertia: f64,
    pub iterations: usize,
}

/// Greedy k-means++ (scikit-learn's `_kmeans_plusplus`): the indices of the
/// chosen initial centres.
///
/// Exact, with triangle-inequality pruning: a point `i` whose closest centre
/// is `j` can only get nearer to a candidate `c` if `|c − c_j| < 2 √D²_i`, so
/// whole groups of points (those of centre `j`, with `R_j = max √D²_i`) are
/// skipped when `|c − c_j| ≥ 2 R_j`; a candidate's potential is
/// `φ − Σ (D²_i − |x_i − c|²)` over the points that improve.
pub fn kmeans_plusplus(x: &Points, k: usize, rng: &mut Rng) -> Vec<usize> {
    let n = x.len();
    let mut chosen = Vec::with_capacity(k);
    let first = ((rng.uniform() * n as f64) as usize).min(n - 1);
    chosen.push(first);
    let mut closest: Vec<f64> = (0..n).map(|i| d2(x.row(i), x.row(first))).collect();
    let trials = 2 + (k as f64).ln().floor() as usize;
    let mut cum = vec![0.0; n];
    // Members of each chosen centre and their largest distance.
    let mut groups: Vec<Vec<u32>> = vec![(0..n as u32).collect()];
    let mut radius: Vec<f64> = vec![closest.iter().fold(0.0f64, |m, &d| m.max(d)).sqrt()];
    let mut near_groups: Vec<usize> = Vec::new();
    for _ in 1..k {
        let mut acc = 0.0;
        for i in 0..n {
            acc += closest[i];
            cum[i] = acc;
        }
        let pot = acc;
        let mut best = (f64::INFINITY, 0usize);
        for _ in 0..trials {
            let r = rng.uniform() * pot;
            // numpy searchsorted(side="left"): first index with cum >= r.
            let c = cum.partition_point(|&v| v < r).min(n - 1);
            let cx = x.row(c);
            let mut gain = 0.0;
            for (j, members) in groups.iter().enumerate() {
                let dc = d2(cx, x.row(chosen[j])).sqrt();
                if dc >= 2.0 * radius[j] {
                    continue;
                }
                for &i in members {
                    let d = d2(x.row(i as usize), cx);
                    if d < closest[i as usize] {
                        gain += closest[i as usize] - d;
                    }
                }
            }
            let p = pot - gain;
            if p < best.0 {
                best = (p, c);
            }
        }
        // Accept the best candidate: move the points it is nearest to.
        let c = best.1;
        let cx = x.row(c).to_vec();
        let new_group = groups.len();
        near_groups.clear();
        for j in 0..groups.len() {
            if d2(&cx, x.row(chosen[j])).sqrt() < 2.0 * radius[j] {
                near_groups.push(j);
            }
        }
        let mut moved = Vec::new();
        for &j in &near_groups {
            let mut keep = Vec::with_capacity(groups[j].len());
            let mut rmax = 0.0f64;
            for &i in &groups[j] {
                let d = d2(x.row(i as usize), &cx);
                if d < closest[i as usize] {
                    closest[i as usize] = d;
                    moved.push(i);
                } else {
                    rmax = rmax.max(closest[i as usize]);
                    keep.push(i);
                }
            }
            groups[j] = keep;
            radius[j] = rmax.sqrt();
        }
        let r_new = moved
            .iter()
            .fold(0.0f64, |m, &i| m.max(closest[i as usize]))
            .sqrt();
        groups.push(moved);
        radius.push(r_new);
        chosen.push(c);
        debug_assert_eq!(groups.len(), new_group + 1);
    }
    chosen
}

/// scikit-learn's `_tolerance`: `tol` times the mean over features of the
/// per-feature variance.
fn tolerance(x: &Points) -> f64 {
    let (n, dim) = (x.len(), x.dim);
    let mut mean = vec![0.0; dim];
    for i in 0..n {
        for d in 0..dim {
            mean[d] += x.row(i)[d] / n as f64;
        }
    }
    let mut var = 0.0;
    for i in 0..n {
        for d in 0..dim {
            var += (x.row(i)[d] - mean[d]).powi(2) / n as f64;
        }
    }
    TOL * var / dim as f64
}

/// Per-cluster coordinate sums and member counts for the given labels.
fn cluster_sums(x: &Points, labels: &[u32], sums: &mut [f64], counts: &mut [usize]) {
    let dim = x.dim;
    sums.iter_mut().for_each(|s| *s = 0.0);
    counts.iter_mut().for_each(|c| *c = 0);
    for (i, &l) in labels.iter().enumerate() {
        let l = l as usize;
        counts[l] += 1;
        for d in 0..dim {
            sums[l * dim + d] += x.row(i)[d];
        }
    }
}

/// `Σ_i |x_i − c_{label(i)}|²` (scikit-learn's `inertia_`).
fn inertia(x: &Points, centers: &Points, labels: &[u32]) -> f64 {
    labels
        .iter()
        .enumerate()
        .map(|(i, &l)| d2(x.row(i), centers.row(l as usize)))
        .sum()
}

fn assign(x: &Points, centers: &Points, labels: &mut [u32]) -> bool {
    let mut changed = false;
    for i in 0..x.len() {
        let xi = x.row(i);
        let mut best = (f64::INFINITY, 0u32);
        for c in 0..centers.len() {
            let d = d2(xi, centers.row(c));
            if d < best.0 {
                best = (d, c as u32);
            }
        }
        changed |= labels[i] != best.1;
        labels[i] = best.1;
    }
    changed
}

/// Lloyd iterations from the given centres, with scikit-learn's stopping rule.
pub fn lloyd(x: &Points, mut centers: Points) -> KMeans {
    let (n, dim, k) = (x.len(), x.dim, centers.len());
    let tol = tolerance(x);
    let mut labels = vec![u32::MAX; n];
    assign(x, &centers, &mut labels);
    let mut iterations = 0;
    let mut sums = vec![0.0; k * dim];
    let mut counts = vec![0usize; k];
    for it in 0..MAX_ITER {
        iterations = it + 1;
        cluster_sums(x, &labels, &mut sums, &mut counts);
        // Empty clusters: take the points farthest from their current centre
        // (and remove them from the cluster they leave), as scikit-learn does.
        let empty: Vec<usize> = (0..k).filter(|&c| counts[c] == 0).collect();
        if !empty.is_empty() {
            let mut far: Vec<(f64, usize)> = (0..n)
                .map(|i| (d2(x.row(i), centers.row(labels[i] as usize)), i))
                .collect();
            far.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
            for (&e, &(_, i)) in empty.iter().zip(&far) {
                let old = labels[i] as usize;
                if counts[old] > 1 {
                    counts[old] -= 1;
                    for d in 0..dim {
                        sums[old * dim + d] -= x.row(i)[d];
                    }
                    counts[e] = 1;
                    for d in 0..dim {
                        sums[e * dim + d] = x.row(i)[d];
                    }
                }
            }
        }
        let mut new_centers = centers.clone();
        for c in 0..k {
            if counts[c] > 0 {
                for d in 0..dim {
                    new_centers.data[c * dim + d] = sums[c * dim + d] / counts[c] as f64;
                }
            }
        }
        let shift: f64 = (0..k).map(|c| d2(centers.row(c), new_centers.row(c))).sum();
        centers = new_centers;
        let changed = assign(x, &centers, &mut labels);
        if !changed || shift <= tol {
            break;
        }
    }
    let inertia = inertia(x, &centers, &labels);
    KMeans {
        centers,
        labels,
        inertia,
        iterations,
    }
}

/// Hamerly's accelerated Lloyd (Hamerly 2010, "Making k-means even faster"):
/// the same iterations as [`lloyd`] (same assignments, centres and stopping
/// rule), skipping distance computations with one upper bound (to the
/// assigned centre) and one lower bound (to the second closest) per point.
pub fn hamerly(x: &Points, mut centers: Points) -> KMeans {
    let (n, dim, k) = (x.len(), x.dim, centers.len());
    if k < 2 {
        return lloyd(x, centers);
    }
    let tol = tolerance(x);
    let mut labels = vec![0u32; n];
    let mut upper = vec![0.0f64; n];
    let mut lower = vec![0.0f64; n];
    // Full assignment: closest and second-closest distances.
    let full = |xi: &[f64], centers: &Points| {
        let (mut b1, mut b2, mut a) = (f64::INFINITY, f64::INFINITY, 0u32);
        for c in 0..k {
            let d = d2(xi, centers.row(c));
            if d < b1 {
                b2 = b1;
                b1 = d;
                a = c as u32;
            } else if d < b2 {
                b2 = d;
            }
        }
        (a, b1.sqrt(), b2.sqrt())
    };
    for i in 0..n {
        let (a, u, l) = full(x.row(i), &centers);
        labels[i] = a;
        upper[i] = u;
        lower[i] = l;
    }
    let mut sums = vec![0.0; k * dim];
    let mut counts = vec![0usize; k];
    let mut half = vec![0.0f64; k];
    let mut iterations = 0;
    for it in 0..MAX_ITER {
        iterations = it + 1;
        cluster_sums(x, &labels, &mut sums, &mut counts);
        let empty: Vec<usize> = (0..k).filter(|&c| counts[c] == 0).collect();
        if !empty.is_empty() {
            // Rare: fall back to plain Lloyd from here (it relocates exactly as scikit-learn).
            return lloyd(x, centers);
        }
        let mut new_centers = centers.clone();
        for c in 0..k {
            for d in 0..dim {
                new_centers.data[c * dim + d] = sums[c * dim + d] / counts[c] as f64;
            }
        }
        let moved: Vec<f64> = (0..k)
            .map(|c| d2(centers.row(c), new_centers.row(c)).sqrt())
            .collect();
        let shift: f64 = moved.iter().map(|m| m * m).sum();
        centers = new_centers;
        // Bounds follow the centres.
        let (mut m1, mut m1c, mut m2) = (0.0f64, 0usize, 0.0f64);
        for (c, &m) in moved.iter().enumerate() {
            if m > m1 {
                m2 = m1;
                m1 = m;
                m1c = c;
            } else if m > m2 {
                m2 = m;
            }
        }
        for i in 0..n {
            let a = labels[i] as usize;
            upper[i] += moved[a];
            lower[i] -= if a == m1c { m2 } else { m1 };
        }
        for c in 0..k {
            let mut best = f64::INFINITY;
            for o in 0..k {
                if o != c {
                    best = best.min(d2(centers.row(c), centers.row(o)));
                }
            }
            half[c] = 0.5 * best.sqrt();
        }
        let mut changed = false;
        for i in 0..n {
            let a = labels[i] as usize;
            let m = half[a].max(lower[i]);
            // Strict: a tie could prefer a smaller index in Lloyd's scan.
            if upper[i] < m {
                continue;
            }
            upper[i] = d2(x.row(i), centers.row(a)).sqrt();
            if upper[i] < m {
                continue;
            }
            let (na, u, l) = full(x.row(i), &centers);
            if na as usize != a {
                changed = true;
            }
            labels[i] = na;
            upper[i] = u;
            lower[i] = l;
        }
        if !changed || shift <= tol {
            break;
        }
    }
    let inertia = inertia(x, &centers, &labels);
    KMeans {
        centers,
        labels,
        inertia,
        iterations,
    }
}

/// k-means++ then Lloyd (accelerated by Hamerly's bounds).
pub fn kmeans(x: &Points, k: usize, seed: u64) -> KMeans {
    let mut rng = Rng::new(seed);
    let init = kmeans_plusplus(x, k, &mut rng);
    let mut c = Vec::with_capacity(k * x.dim);
    for &i in &init {
        c.extend_from_slice(x.row(i));
    }
    hamerly(x, Points::new(c, x.dim))
}

/// For each cluster, the member nearest its centre (ties: smallest index).
pub fn representatives(x: &Points, km: &KMeans) -> Vec<u32> {
    let mut best = vec![(f64::INFINITY, u32::MAX); km.centers.len()];
    for i in 0..x.len() {
        let c = km.labels[i] as usize;
        let d = d2(x.row(i), km.centers.row(c));
        if (d, i as u32) < best[c] {
            best[c] = (d, i as u32);
        }
    }
    let mut reps: Vec<u32> = best
        .into_iter()
        .filter(|b| b.1 != u32::MAX)
        .map(|b| b.1)
        .collect();
    reps.sort_unstable();
    reps
}

/// Splits `k` over groups of the given sizes: largest remainder, at least 1
/// per non-empty group, never more than a group's size.
pub fn split_count(k: usize, sizes: &[usize]) -> Vec<usize> {
    let n: usize = sizes.iter().sum();
    if n == 0 {
        return vec![0; sizes.len()];
    }
    let exact: Vec<f64> = sizes
        .iter()
        .map(|&s| k as f64 * s as f64 / n as f64)
        .collect();
    let mut out: Vec<usize> = exact
        .iter()
        .zip(sizes)
        .map(|(&e, &s)| (e.floor() as usize).max((s > 0) as usize).min(s))
        .collect();
    let mut order: Vec<usize> = (0..sizes.len()).collect();
    order.sort_by(|&a, &b| {
        (exact[b] - exact[b].floor())
            .total_cmp(&(exact[a] - exact[a].floor()))
            .then(a.cmp(&b))
    });
    let mut total: usize = out.iter().sum();
    // Too many (the minimum of one per group): take back from the groups
    // furthest above their exact share, never below one.
    while total > k {
        let Some(g) = (0..sizes.len()).filter(|&g| out[g] > 1).max_by(|&a, &b| {
            (out[a] as f64 - exact[a])
                .total_cmp(&(out[b] as f64 - exact[b]))
                .then(b.cmp(&a))
        }) else {
            break;
        };
        out[g] -= 1;
        total -= 1;
    }
    for &g in order.iter().cycle().take(4 * sizes.len() + k) {
        if total >= k {
            break;
        }
        if out[g] < sizes[g] {
            out[g] += 1;
            total += 1;
        }
    }
    out
}

/// Connected regions of a layer on the scalp (faces where its density is
/// positive or a root lies, joined through shared vertices): one region id
/// per root, and the region count.
pub fn layer_regions(scalp: &PolyMesh, layer: &Layer) -> (Vec<u32>, usize) {
    let topo = scalp.topology();
    let nf = scalp.face_count();
    let mut in_region = vec![false; nf];
    for f in 0..nf {
        in_region[f] = topo
            .face(f)
            .iter()
            .any(|&v| layer.density.get(v as usize).is_some_and(|&d| d > 0.0));
    }
    for &t in &layer.roots.triangle {
        in_region[scalp.triangle_face(t as usize) as usize] = true;
    }
    let mut parent: Vec<u32> = (0..scalp.vertex_count() as u32).collect();
    for f in (0..nf).filter(|&f| in_region[f]) {
        let vs = topo.face(f);
        let r0 = find(&mut parent, vs[0]);
        for &v in &vs[1..] {
            let r = find(&mut parent, v);
            if r != r0 {
                parent[r as usize] = r0;
            }
        }
    }
    let mut ids = std::collections::HashMap::new();
    let region: Vec<u32> = layer
        .roots
        .triangle
        .iter()
        .map(|&t| {
            let v = topo.face(scalp.triangle_face(t as usize) as usize)[0];
            let r = find(&mut parent, v);
            let next = ids.len() as u32;
            *ids.entry(r).or_insert(next)
        })
        .collect();
    let count = ids.len();
    (region, count)
}

/// Whether roots with (nearly) opposite normals sit closer than `spacing`
/// (both sides of a thin part in one layer).
pub fn covers_thin_part(roots: &[DVec3], normals: &[DVec3], spacing: f64) -> bool {
    if roots.len() < 2 {
        return false;
    }
    let index = GuideIndex::new(roots.to_vec());
    let mut hits = 0usize;
    let mut near = Vec::new();
    for (i, &x) in roots.iter().enumerate() {
        index.within(x, spacing, &mut near);
        if near
            .iter()
            .any(|&g| normals[g as usize].dot(normals[i]) < -0.5)
        {
            hits += 1;
        }
    }
    // More than 2 % of the roots see the other side within one spacing.
    hits * 50 >= roots.len()
}

/// Options of [`select_style_guides_with`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Features {
    /// Normal-augmented where a layer covers a thin part, plain roots elsewhere.
    Auto,
    Positions,
    NormalAugmented,
}

/// Style guides per layer at `percent` (0 < percent ≤ 100): the indices of
/// the chosen sim guides of each sim layer (empty for other layers).
pub fn select_style_guides(
    groom: &Groom,
    percent: f64,
    seed: u64,
) -> Result<Vec<Vec<u32>>, GroomError> {
    select_style_guides_with(groom, percent, seed, Features::Auto)
}

pub fn select_style_guides_with(
    groom: &Groom,
    percent: f64,
    seed: u64,
    features: Features,
) -> Result<Vec<Vec<u32>>, GroomError> {
    check_range("percent", percent, 1e-9, 100.0, "a percentage in (0, 100]")?;
    let p = percent / 100.0;
    let scalp = &groom.scalp;
    let mut out = Vec::with_capacity(groom.layers.len());
    for (li, l) in groom.layers.iter().enumerate() {
        if l.role != Role::Sim || l.curves.is_empty() {
            out.push(Vec::new());
            continue;
        }
        let n = l.curves.len();
        let roots: Vec<DVec3> = (0..n).map(|c| l.curves.root(c)).collect();
        let normals: Vec<DVec3> = (0..n)
            .map(|c| {
                scalp.triangle_normal(
                    l.roots.triangle[c] as usize,
                    l.roots.uv[2 * c] as f64,
                    l.roots.uv[2 * c + 1] as f64,
                )
            })
            .collect();
        let k = ((p * n as f64).round() as usize).clamp(1, n);
        let (region, regions) = layer_regions(scalp, l);
        let mut sizes = vec![0usize; regions];
        for &r in &region {
            sizes[r as usize] += 1;
        }
        let ks = split_count(k, &sizes);
        // Expected spacing s̄ = √(A_ℓ / k) with A_ℓ the area of the faces holding roots.
        let mut seen = vec![false; scalp.face_count()];
        let mut area = 0.0;
        for &t in &l.roots.triangle {
            let f = scalp.triangle_face(t as usize) as usize;
            if !seen[f] {
                seen[f] = true;
                area += scalp.face_area(f);
            }
        }
        let spacing = (area / k as f64).sqrt();
        let augment = match features {
            Features::Positions => false,
            Features::NormalAugmented => true,
            Features::Auto => covers_thin_part(&roots, &normals, spacing),
        };
        let mut chosen = Vec::with_capacity(k);
        for (r, &kr) in ks.iter().enumerate() {
            if kr == 0 {
                continue;
            }
            let members: Vec<usize> = (0..n).filter(|&i| region[i] as usize == r).collect();
            let dim = if augment { 6 } else { 3 };
            let mut data = Vec::with_capacity(members.len() * dim);
            for &i in &members {
                data.extend(roots[i].to_array());
                if augment {
                    data.extend((normals[i] * spacing).to_array());
                }
            }
            let x = Points::new(data, dim);
            let km = kmeans(&x, kr, hash3(seed, li as u64, r as u64));
            chosen.extend(
                representatives(&x, &km)
                    .into_iter()
                    .map(|j| members[j as usize] as u32),
            );
        }
        chosen.sort_unstable();
        out.push(chosen);
    }
    Ok(out)
}

#[cfg(test)]
mod tests;
