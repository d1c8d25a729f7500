//! Nearest-guide queries over one layer's guide roots (an R*-tree), and the
//! K-nearest binding with Wendland weights that render hairs, the pick
//! scene and the kernel baselines share.

use glam::DVec3;
use rstar::primitives::GeomWithData;
use rstar::RTree;

use super::{wendland_c2, KernelBinding, K};

type GuidePoint = GeomWithData<[f64; 3], u32>;

/// Nearest-guide queries over one layer's guide roots.
pub struct GuideIndex {
    tree: RTree<GuidePoint>,
    roots: Vec<DVec3>,
}

impl GuideIndex {
    pub fn new(roots: Vec<DVec3>) -> Self {
        let pts = roots
            .iter()
            .enumerate()
            .map(|(i, p)| GuidePoint::new(p.to_array(), i as u32))
            .collect();
        Self {
            tree: RTree::bulk_load(pts),
            roots,
        }
    }

    /// Guides that can be among the K+1 nearest of any point within `radius`
    /// of `center` (exact superset: triangle inequality).
    pub fn candidates(&self, center: DVec3, radius: f64, out: &mut Vec<u32>) {
        out.clear();
        if self.roots.len() <= K + 1 {
            out.extend(0..self.roots.len() as u32);
            return;
        }
        let c = center.to_array();
        let r_k1 = self
            .tree
            .nearest_neighbor_iter_with_distance_2(c)
            .nth(K)
            .map(|(_, d2)| d2.sqrt())
            .unwrap_or(0.0);
        let r = r_k1 + 2.0 * radius;
        // Tiny relative slack so points exactly on the sphere are kept.
        let r2 = r * r * (1.0 + 1e-9) + 1e-300;
        out.extend(self.tree.locate_within_distance(c, r2).map(|g| g.data));
        out.sort_unstable();
    }

    /// Guides within distance `r` of `x` (any order).
    #[cfg(test)]
    pub fn within(&self, x: DVec3, r: f64, out: &mut Vec<u32>) {
        out.clear();
        out.extend(
            self.tree
                .locate_within_distance(x.to_array(), r * r)
                .map(|g| g.data),
        );
    }

    /// Binds `x` using the guides listed in `candidates` (see [`Self::candidates`]),
    /// which must be in ascending order.
    pub fn bind_with(&self, x: DVec3, candidates: &[u32]) -> KernelBinding {
        self.bind_accepting(x, candidates, |_| 1.0)
            .unwrap_or(KernelBinding {
                guides: [0; K],
                weights: [0.0; K],
            })
    }

    /// [`Self::bind_with`] among the candidates `accept` gives a weight
    /// factor in `(0, 1]` (0 rejects a guide; the kernel weights are scaled
    /// by the factor, then normalised); `None` when it rejects them all.
    pub fn bind_accepting(
        &self,
        x: DVec3,
        candidates: &[u32],
        accept: impl Fn(u32) -> f64,
    ) -> Option<KernelBinding> {
        // The K+1 nearest. Candidates come in ascending index order and only a
        // strictly smaller distance displaces, so ties go to the smaller index.
        let mut best = [(f64::INFINITY, u32::MAX, 0.0); K + 1];
        let mut n = 0;
        for &g in candidates {
            let d2 = self.roots[g as usize].distance_squared(x);
            if d2 < best[K].0 {
                let a = accept(g);
                if a.is_nan() || a <= 0.0 {
                    continue;
                }
                n += 1;
                let mut j = K;
                while j > 0 && d2 < best[j - 1].0 {
                    best[j] = best[j - 1];
                    j -= 1;
                }
                best[j] = (d2, g, a.min(1.0));
            }
        }
        if n == 0 {
            return None;
        }
        let n = n.min(K + 1);
        let mut guides = [0u32; K];
        let mut weights = [0.0f64; K];
        let used = n.min(K);
        for k in 0..used {
            guides[k] = best[k].1;
        }
        for k in used..K {
            guides[k] = guides[0];
        }
        if n > K {
            let dmax = best[K].0.sqrt();
            for k in 0..K {
                weights[k] = if dmax > 0.0 {
                    wendland_c2(best[k].0.sqrt() / dmax) * best[k].2
                } else {
                    0.0
                };
            }
        }
        if weights.iter().sum::<f64>() <= 0.0 {
            // Few guides, or every neighbour equidistant: inverse distance.
            for k in 0..used {
                weights[k] = best[k].2 / best[k].0.sqrt().max(1e-6);
            }
        }
        let s: f64 = weights.iter().sum();
        for w in &mut weights {
            *w /= s;
        }
        Some(KernelBinding { guides, weights })
    }

    /// Binds one point by a direct query (no shared candidate set).
    pub fn bind(&self, x: DVec3) -> KernelBinding {
        let mut c = Vec::new();
        self.candidates(x, 0.0, &mut c);
        self.bind_with(x, &c)
    }
}
