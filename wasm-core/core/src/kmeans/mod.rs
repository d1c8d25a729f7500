//! k-means on points of any dimension (algorithms.md §2), as scikit-learn
//! defines it: greedy k-means++ initialisation (`2 + ⌊ln k⌋` candidates per
//! centre drawn by inverse CDF on `D²`, keep the one with the smallest
//! potential); Lloyd iterations until labels stop changing or the centre
//! shift `Σ |c_new − c_old|² ≤ tol · mean_d Var(y_d)` (`tol = 1e-4`,
//! scikit-learn's rule), at most 300, with a final assignment so labels
//! match the centres; empty clusters move to the points farthest from their
//! centres. Hamerly's bounds give Lloyd's labels with fewer distances.
//! [`representatives`]: each cluster's member nearest its centroid. Same
//! seed, same result. Style-guide selection on top of it is
//! [`crate::style_guides`].

use crate::rng::Rng;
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

/// The larger of two numbers that are not NaN, by one comparison (`f64::max`
/// is a sequence with NaN cases on wasm).
#[inline(always)]
fn larger(a: f64, b: f64) -> f64 {
    if b > a {
        b
    } else {
        a
    }
}

/// The smaller of two numbers that are not NaN, by one comparison.
#[inline(always)]
fn smaller(a: f64, b: f64) -> f64 {
    if b < a {
        b
    } else {
        a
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
/// With triangle-inequality pruning: a point `i` whose closest centre is `j`
/// can only get nearer to a candidate `c` if `|c − c_j| < 2 √D²_i`. Each
/// centre's points are kept farthest first, so the ones a candidate can reach
/// are a prefix of them, and the rest are never visited; a candidate's
/// potential is `φ − Σ (D²_i − |x_i − c|²)` over the points that improve.
pub fn kmeans_plusplus(x: &Points, k: usize, rng: &mut Rng) -> Vec<usize> {
    seeding::seed_centres(x, k, rng).chosen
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
/// rule), skipping distance computations with bounds per point: an upper
/// bound to the assigned centre; a lower bound to the second closest, which
/// drops by that centre's own move; and a lower bound to every other centre,
/// which drops by the largest move among the centres near the cluster
/// ([`sweep::Sweep::lower_drops`]) rather than among all, as Hamerly's one
/// lower bound does. A point whose second's bound alone fails is settled by
/// one distance to it; only then are the centres searched.
pub fn hamerly(x: &Points, centers: Points) -> KMeans {
    hamerly_from(x, centers, None)
}

/// [`hamerly`], from the first assignment when it is known (labels, and
/// squared distances to the assigned centres): no second-closest distances
/// then, so the lower bounds start at 0 (valid, only weaker).
fn hamerly_from(x: &Points, mut centers: Points, first: Option<(Vec<u32>, Vec<f64>)>) -> KMeans {
    let (n, dim, k) = (x.len(), x.dim, centers.len());
    if k < 2 {
        return lloyd(x, centers);
    }
    let tol = tolerance(x);
    // Per point: an upper bound on the distance to its centre, the second
    // closest centre and a lower bound on the distance to it, and a lower
    // bound on the distance to every other centre.
    let (mut labels, mut upper, mut second, mut lower2, mut lower3);
    match first {
        Some((l, d2s)) if l.len() == n && d2s.len() == n => {
            upper = d2s.iter().map(|d| d.sqrt()).collect::<Vec<f64>>();
            second = l.clone();
            labels = l;
            (lower2, lower3) = (vec![0.0f64; n], vec![0.0f64; n]);
        }
        _ => {
            (labels, upper, second) = (vec![0u32; n], vec![0.0f64; n], vec![0u32; n]);
            (lower2, lower3) = (vec![0.0f64; n], vec![0.0f64; n]);
            for i in 0..n {
                let t = sweep::three_closest_scan(x.row(i), &centers);
                (labels[i], upper[i], second[i], lower2[i], lower3[i]) = t;
            }
        }
    }
    let mut sums = vec![0.0; k * dim];
    let mut counts = vec![0usize; k];
    // The centres along the data's longest axis (the searches prune by it),
    // each centre's distance to its nearest other, and per centre the
    // largest upper bound among its points.
    let axis = sweep::widest_axis(x);
    let mut along = sweep::Sweep::new(&centers, axis);
    let mut near: Vec<f64> = along.nearest_others().iter().map(|d| d.sqrt()).collect();
    let mut reach = vec![0.0f64; k];
    let mut drop = vec![0.0f64; k];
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
        // Bounds follow the centres. The second closest's by its own move;
        // how far the others' can drop is found among the centres near each
        // cluster, before they move (for bounds within `u + near`).
        reach.iter_mut().for_each(|r| *r = 0.0);
        for i in 0..n {
            let a = labels[i] as usize;
            lower3[i] = smaller(lower3[i], upper[i] + near[a]);
            reach[a] = larger(reach[a], upper[i]);
        }
        along.lower_drops(&moved, &near, &reach, &mut drop);
        centers = new_centers;
        for i in 0..n {
            let a = labels[i] as usize;
            upper[i] += moved[a];
            lower2[i] -= moved[second[i] as usize];
            lower3[i] -= drop[a];
        }
        along = along.after(&centers);
        near = along.nearest_others().iter().map(|d| d.sqrt()).collect();
        let mut changed = false;
        for i in 0..n {
            let a = labels[i] as usize;
            let half = 0.5 * near[a];
            // Strict: a tie could prefer a smaller index in Lloyd's scan.
            if upper[i] < larger(half, smaller(lower2[i], lower3[i])) {
                continue;
            }
            upper[i] = d2(x.row(i), centers.row(a)).sqrt();
            if upper[i] < larger(half, smaller(lower2[i], lower3[i])) {
                continue;
            }
            let s = second[i] as usize;
            if s != a && upper[i] < larger(half, lower3[i]) {
                lower2[i] = d2(x.row(i), centers.row(s)).sqrt();
                if upper[i] < lower2[i] {
                    continue;
                }
            }
            let t = along
                .three_closest(x.row(i))
                .unwrap_or_else(|| sweep::three_closest_scan(x.row(i), &centers));
            if t.0 as usize != a {
                changed = true;
            }
            (labels[i], upper[i], second[i], lower2[i], lower3[i]) = t;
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
    let seeding = seeding::seed_centres(x, k, &mut rng);
    let mut c = Vec::with_capacity(k * x.dim);
    for &i in &seeding.chosen {
        c.extend_from_slice(x.row(i));
    }
    hamerly_from(
        x,
        Points::new(c, x.dim),
        Some((seeding.labels, seeding.closest)),
    )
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

mod draw;
mod seeding;
mod sweep;
#[cfg(test)]
mod tests;
