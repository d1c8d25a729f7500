//! Style-guide selection by k-means on sim-guide roots (talk §2,
//! algorithms.md §2).
//!
//! Per layer: `k = max(1, round(p · N))`; greedy k-means++ initialisation as
//! scikit-learn defines it (`2 + ⌊ln k⌋` candidates per centre, keep the one
//! with the smallest potential); Lloyd iterations until labels stop changing
//! or the centre shift `Σ |c_new − c_old|² ≤ tol · mean_d Var(y_d)`
//! (`tol = 1e-4`, scikit-learn's rule), at most 300; empty clusters move to
//! the points farthest from their centres. Each cluster's member nearest its
//! centroid becomes a style guide, so style guides are distinct and never mix
//! layers. Same seed, same result.

use crate::error::{check_range, GroomError};
use crate::groom::{Groom, Role};
use crate::rng::{hash3, Rng};
use glam::DVec3;

/// k-means result on one point set.
#[derive(Clone, Debug, PartialEq)]
pub struct KMeans {
    pub centers: Vec<DVec3>,
    pub labels: Vec<u32>,
    pub inertia: f64,
    pub iterations: usize,
}

pub const MAX_ITER: usize = 300;
pub const TOL: f64 = 1e-4;

/// Greedy k-means++ (scikit-learn's `_kmeans_plusplus`): returns the indices
/// of the chosen initial centres.
pub fn kmeans_plusplus(points: &[DVec3], k: usize, rng: &mut Rng) -> Vec<usize> {
    let n = points.len();
    let mut chosen = Vec::with_capacity(k);
    let first = ((rng.uniform() * n as f64) as usize).min(n - 1);
    chosen.push(first);
    let mut d2: Vec<f64> = points
        .iter()
        .map(|p| p.distance_squared(points[first]))
        .collect();
    let mut pot: f64 = d2.iter().sum();
    let trials = 2 + (k as f64).ln().floor() as usize;
    let mut cum = vec![0.0; n];
    let mut best_d2 = vec![0.0; n];
    let mut cand_d2 = vec![0.0; n];
    for _ in 1..k {
        let mut acc = 0.0;
        for i in 0..n {
            acc += d2[i];
            cum[i] = acc;
        }
        let mut best = (f64::INFINITY, 0usize);
        for _ in 0..trials {
            let r = rng.uniform() * pot;
            let c = cum.partition_point(|&x| x <= r).min(n - 1);
            let mut p = 0.0;
            for i in 0..n {
                cand_d2[i] = d2[i].min(points[i].distance_squared(points[c]));
                p += cand_d2[i];
            }
            if p < best.0 {
                best = (p, c);
                std::mem::swap(&mut best_d2, &mut cand_d2);
            }
        }
        chosen.push(best.1);
        pot = best.0;
        std::mem::swap(&mut d2, &mut best_d2);
    }
    chosen
}

/// Lloyd iterations from given centres.
pub fn lloyd(points: &[DVec3], mut centers: Vec<DVec3>) -> KMeans {
    let n = points.len();
    let k = centers.len();
    let mean = points.iter().copied().sum::<DVec3>() / n as f64;
    let var = points
        .iter()
        .map(|p| (*p - mean) * (*p - mean))
        .sum::<DVec3>()
        / n as f64;
    let tol = TOL * (var.x + var.y + var.z) / 3.0;
    let mut labels = vec![0u32; n];
    let assign = |centers: &[DVec3], labels: &mut [u32]| {
        let mut changed = false;
        for (i, p) in points.iter().enumerate() {
            let mut best = (f64::INFINITY, 0u32);
            for (c, q) in centers.iter().enumerate() {
                let d = p.distance_squared(*q);
                if d < best.0 {
                    best = (d, c as u32);
                }
            }
            changed |= labels[i] != best.1;
            labels[i] = best.1;
        }
        changed
    };
    assign(&centers, &mut labels);
    let mut iterations = 0;
    let mut converged_strict = false;
    for it in 0..MAX_ITER {
        iterations = it + 1;
        let mut sums = vec![DVec3::ZERO; k];
        let mut counts = vec![0usize; k];
        for (i, p) in points.iter().enumerate() {
            sums[labels[i] as usize] += *p;
            counts[labels[i] as usize] += 1;
        }
        let mut new_centers: Vec<DVec3> = (0..k)
            .map(|c| {
                if counts[c] > 0 {
                    sums[c] / counts[c] as f64
                } else {
                    centers[c]
                }
            })
            .collect();
        // Empty clusters: relocate to the points farthest from their centres.
        let empty: Vec<usize> = (0..k).filter(|&c| counts[c] == 0).collect();
        if !empty.is_empty() {
            let mut far: Vec<(f64, usize)> = (0..n)
                .map(|i| (points[i].distance_squared(centers[labels[i] as usize]), i))
                .collect();
            far.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
            for (e, &(_, i)) in empty.iter().zip(&far) {
                new_centers[*e] = points[i];
            }
        }
        let shift: f64 = centers
            .iter()
            .zip(&new_centers)
            .map(|(a, b)| a.distance_squared(*b))
            .sum();
        centers = new_centers;
        let changed = assign(&centers, &mut labels);
        if !changed {
            converged_strict = true;
            break;
        }
        if shift <= tol {
            break;
        }
    }
    let _ = converged_strict;
    let inertia = points
        .iter()
        .zip(&labels)
        .map(|(p, &l)| p.distance_squared(centers[l as usize]))
        .sum();
    KMeans {
        centers,
        labels,
        inertia,
        iterations,
    }
}

/// k-means++ then Lloyd.
pub fn kmeans(points: &[DVec3], k: usize, seed: u64) -> KMeans {
    let mut rng = Rng::new(seed);
    let init = kmeans_plusplus(points, k, &mut rng);
    lloyd(points, init.iter().map(|&i| points[i]).collect())
}

/// For each cluster, the member nearest its centre (ties: smallest index).
pub fn representatives(points: &[DVec3], km: &KMeans) -> Vec<u32> {
    let mut best = vec![(f64::INFINITY, u32::MAX); km.centers.len()];
    for (i, p) in points.iter().enumerate() {
        let c = km.labels[i] as usize;
        let d = p.distance_squared(km.centers[c]);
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

/// Style guides per layer at `percent` (0 < percent ≤ 100): the indices of
/// the chosen sim guides of each sim layer (empty for other layers).
pub fn select_style_guides(
    groom: &Groom,
    percent: f64,
    seed: u64,
) -> Result<Vec<Vec<u32>>, GroomError> {
    check_range("percent", percent, 1e-9, 100.0, "a percentage in (0, 100]")?;
    let p = percent / 100.0;
    groom
        .layers
        .iter()
        .enumerate()
        .map(|(li, l)| {
            if l.role != Role::Sim || l.curves.is_empty() {
                return Ok(Vec::new());
            }
            let n = l.curves.len();
            let pts: Vec<DVec3> = (0..n).map(|c| l.curves.root(c)).collect();
            let k = ((p * n as f64).round() as usize).clamp(1, n);
            let km = kmeans(&pts, k, hash3(seed, li as u64, 0x57_1E));
            Ok(representatives(&pts, &km))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::demo::{generate, DemoParams};
    use crate::progress::NoProgress;

    #[test]
    fn separated_blobs_are_found() {
        let mut r = Rng::new(1);
        let centres = [
            DVec3::ZERO,
            DVec3::new(10.0, 0.0, 0.0),
            DVec3::new(0.0, 10.0, 0.0),
        ];
        let pts: Vec<DVec3> = (0..300)
            .map(|i| centres[i % 3] + DVec3::new(r.normal(), r.normal(), r.normal()) * 0.1)
            .collect();
        let km = kmeans(&pts, 3, 5);
        for i in 0..300 {
            assert_eq!(km.labels[i], km.labels[i % 3], "point {i}");
        }
        assert!(km.inertia < 300.0 * 0.1 * 0.1 * 3.0 * 1.5);
    }

    #[test]
    fn style_guides_are_distinct_per_layer_and_deterministic() {
        let g = generate(
            &DemoParams {
                size: 0.05,
                ..DemoParams::default()
            },
            &mut NoProgress,
        )
        .unwrap();
        let s = select_style_guides(&g, 5.0, 7).unwrap();
        assert_eq!(s, select_style_guides(&g, 5.0, 7).unwrap());
        for (l, sel) in g.layers.iter().zip(&s) {
            let k = ((0.05 * l.curves.len() as f64).round() as usize).max(1);
            assert_eq!(sel.len(), k, "{}", l.name);
            assert!(sel.windows(2).all(|w| w[0] < w[1]));
            assert!(sel.iter().all(|&i| (i as usize) < l.curves.len()));
        }
        assert!(select_style_guides(&g, 0.0, 1).is_err());
        assert!(select_style_guides(&g, f64::NAN, 1).is_err());
    }
}
