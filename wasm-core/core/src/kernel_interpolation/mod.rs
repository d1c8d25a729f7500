//! Kernel interpolation from guides (algorithms.md §6.3): the render-hair
//! binding, and the blend the GPU evaluates.
//!
//! Each point `x` is bound to its `K = 4` nearest guide roots of the same
//! layer with Wendland C2 weights `φ(t) = (1 − t)⁴ (4t + 1)`, `t = d_i / d_{K+1}`,
//! normalised (the (K+1)-th neighbour gets weight 0, so weights stay
//! continuous when the neighbour set changes). A layer with at most `K`
//! guides uses all of them with inverse-distance weights (Blender's rule).
//!
//! The blended curve is `p_i = x + Σ_k w_k Q(n_k → n_x) (G_{k,i} − G_{k,0})`:
//! root-relative guide offsets, rotated by the minimal rotation between the
//! guide's and the hair's surface normals (by at most [`MAX_TURN_DEG`](crate::rotation::MAX_TURN_DEG)).

#[cfg(test)]
use glam::DVec3;

mod index;

#[cfg(test)]
use crate::rotation::rotate_capped;
pub use index::GuideIndex;

/// Guides per render hair.
pub const K: usize = 4;

/// The K nearest guides of one point and their normalised weights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelBinding {
    pub guides: [u32; K],
    pub weights: [f64; K],
}

/// Wendland C2 kernel on `[0, 1]`.
#[inline]
pub fn wendland_c2(t: f64) -> f64 {
    if t >= 1.0 {
        0.0
    } else {
        let a = 1.0 - t;
        a * a * a * a * (4.0 * t + 1.0)
    }
}

/// Reference (CPU) evaluation of the blend for one point `i` of a hair with
/// root `x` and normal `n`: `x + Σ_k w_k Q(n_k → n)(G_{k,i} − G_{k,0})`
/// (`Q` turning by at most [`MAX_TURN_DEG`](crate::rotation::MAX_TURN_DEG), [`rotate_capped`]).
/// `guide_offset(k, i)` returns guide `k`'s root-relative point `i` and
/// `guide_normal(k)` its root normal.
#[cfg(test)]
pub fn blend_point(
    x: DVec3,
    n: DVec3,
    binding: &KernelBinding,
    guide_offset: impl Fn(u32) -> DVec3,
    guide_normal: impl Fn(u32) -> DVec3,
) -> DVec3 {
    let mut p = x;
    for k in 0..K {
        let w = binding.weights[k];
        if w != 0.0 {
            let g = binding.guides[k];
            p += w * rotate_capped(guide_normal(g), n, guide_offset(g));
        }
    }
    p
}

/// Quantises weights summing to 1 into unorm16 values summing to exactly 65535.
pub fn quantize_weights(w: &[f64; K]) -> [u16; K] {
    let mut q = [0u16; K];
    let mut sum: i64 = 0;
    for k in 0..K {
        q[k] = (w[k].clamp(0.0, 1.0) * 65535.0).round() as u16;
        sum += q[k] as i64;
    }
    let largest = (0..K)
        .max_by(|&a, &b| w[a].total_cmp(&w[b]).then(b.cmp(&a)))
        .unwrap_or(0);
    q[largest] = (q[largest] as i64 + 65535 - sum).clamp(0, 65535) as u16;
    q
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;
    use crate::rotation::MAX_TURN_DEG;

    fn random_points(n: usize, seed: u64) -> Vec<DVec3> {
        let mut r = Rng::new(seed);
        (0..n)
            .map(|_| DVec3::new(r.uniform(), r.uniform(), 0.1 * r.uniform()))
            .collect()
    }

    #[test]
    fn nearest_guides_match_brute_force() {
        let roots = random_points(500, 11);
        let idx = GuideIndex::new(roots.clone());
        let mut r = Rng::new(12);
        let mut cand = Vec::new();
        for _ in 0..400 {
            let c = DVec3::new(r.uniform(), r.uniform(), 0.05);
            let radius = 0.02;
            idx.candidates(c, radius, &mut cand);
            // A point within `radius` of the centre, bound through the shared set.
            let x = c + DVec3::new(r.range(-0.7, 0.7), r.range(-0.7, 0.7), 0.0) * radius;
            let b = idx.bind_with(x, &cand);
            let mut order: Vec<u32> = (0..roots.len() as u32).collect();
            order.sort_by(|&a, &b| {
                roots[a as usize]
                    .distance_squared(x)
                    .total_cmp(&roots[b as usize].distance_squared(x))
                    .then(a.cmp(&b))
            });
            assert_eq!(&b.guides[..], &order[..K], "seed 12");
            assert!((b.weights.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            assert!(b.weights.windows(2).all(|w| w[0] >= w[1]));
        }
    }

    #[test]
    fn weights_are_continuous_when_the_neighbour_set_changes() {
        // Moving x along a line, the bound weight function is continuous:
        // the (K+1)-th neighbour has weight 0 at the switch.
        let roots = random_points(60, 3);
        let idx = GuideIndex::new(roots.clone());
        let field = |x: DVec3| {
            let b = idx.bind(x);
            b.guides
                .iter()
                .zip(b.weights)
                .map(|(&g, w)| w * roots[g as usize].x)
                .sum::<f64>()
        };
        let n = 4000;
        let mut max_jump = 0.0f64;
        let mut prev = field(DVec3::new(0.0, 0.5, 0.05));
        for i in 1..=n {
            let x = DVec3::new(i as f64 / n as f64, 0.5, 0.05);
            let f = field(x);
            max_jump = max_jump.max((f - prev).abs());
            prev = f;
        }
        assert!(max_jump < 0.01, "max jump {max_jump}");
    }

    #[test]
    fn few_guides_use_inverse_distance_and_quantisation_sums_to_one() {
        let idx = GuideIndex::new(vec![DVec3::ZERO, DVec3::X]);
        let b = idx.bind(DVec3::new(0.25, 0.0, 0.0));
        assert_eq!(&b.guides[..2], &[0, 1]);
        assert!((b.weights[0] - 0.75).abs() < 1e-12 && (b.weights[1] - 0.25).abs() < 1e-12);
        let q = quantize_weights(&b.weights);
        assert_eq!(q.iter().map(|&x| x as u32).sum::<u32>(), 65535);
        let q = quantize_weights(&[1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, 0.0]);
        assert_eq!(q.iter().map(|&x| x as u32).sum::<u32>(), 65535);
    }

    #[test]
    fn blend_is_a_partition_of_unity_and_rotates_with_the_normal() {
        let roots = random_points(30, 8);
        let idx = GuideIndex::new(roots.clone());
        let b = idx.bind(roots[7]);
        // At a guide's own root that guide has the largest weight (φ(0) = 1).
        assert_eq!(b.guides[0], 7);
        assert!(b.weights[0] > b.weights[1]);
        // Identical guides are reproduced exactly (weights sum to one) ...
        let off = DVec3::new(0.1, 0.2, 0.3);
        let p = blend_point(roots[7], DVec3::Z, &b, |_| off, |_| DVec3::Z);
        assert!((p - (roots[7] + off)).length() < 1e-12);
        // ... and follow the hair's normal: a guide offset along its normal
        // lands along the hair's normal.
        let n = DVec3::new(20f64.to_radians().sin(), 0.0, 20f64.to_radians().cos());
        let p = blend_point(DVec3::ZERO, n, &b, |_| DVec3::Z * 0.5, |_| DVec3::Z);
        assert!((p - n * 0.5).length() < 1e-12);
        // Beyond the cap the turn stops at it (a fold between them).
        let n = DVec3::new(1.0, 0.0, 0.2).normalize();
        let p = blend_point(DVec3::ZERO, n, &b, |_| DVec3::Z * 0.5, |_| DVec3::Z);
        let cap = MAX_TURN_DEG.to_radians();
        assert!((p - DVec3::new(cap.sin(), 0.0, cap.cos()) * 0.5).length() < 1e-12);
    }
}
