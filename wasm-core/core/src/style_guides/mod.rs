//! Style-guide selection (talk §2, algorithms.md §2): per layer and per
//! connected scalp region of the layer, `k = max(1, round(p · N))` split
//! over the regions by largest remainder with at least one each, then
//! [`crate::kmeans`] on the region's roots; each cluster's member nearest its
//! centroid becomes a style guide, so style guides are distinct and never
//! mix layers.
//!
//! Where a layer covers both sides of a thin part (ears, lids), features are
//! normal-augmented, `y = [x, s̄ n]` with `s̄ = √(A_ℓ / k_ℓ)` the expected
//! style-guide spacing, so roots on opposite sheets are never clustered
//! together. Same seed, same result.

use crate::error::{check_range, GroomError};
use crate::groom::{Groom, Layer, Role};
use crate::kmeans::{kmeans, representatives, Points};
use crate::mesh::{find_root as find, PolyMesh};
use crate::rng::hash3;
use glam::DVec3;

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
/// (both sides of a thin part in one layer): more than 2 % of the roots
/// have a root within `spacing` whose normal `n_j` has `n_i · n_j < −0.5`.
///
/// The roots are binned by normal direction (96 cells of a cube's faces),
/// one R*-tree per bin. A root searches only the bins whose members' normals
/// can face it (bounds from each bin's normal cone and normal lengths) and
/// whose box of roots comes within `spacing` of it, most opposed first,
/// stopping at the first opposed root; in a bin whose every member faces
/// it, any root within `spacing` is one. On a layer without a thin part the
/// bins that could face a root lie across the body, so most roots search
/// none; and the cost does not grow with the spacing (a low style-guide
/// percentage): the other side is found at its distance, not after every
/// root within the spacing. The same answer as the scan of every root within
/// `spacing` for finite normals (a test compares them).
pub fn covers_thin_part(roots: &[DVec3], normals: &[DVec3], spacing: f64) -> bool {
    // More than 2 % of the roots see the other side within one spacing.
    roots.len() >= 2 && thin_part_hits(roots, normals, spacing) * 50 >= roots.len()
}

/// How many roots have an opposed root within `spacing` ([`covers_thin_part`]).
fn thin_part_hits(roots: &[DVec3], normals: &[DVec3], spacing: f64) -> usize {
    let r2 = spacing * spacing;
    let bins = NormalBins::new(roots, normals, r2);
    (0..roots.len())
        .filter(|&i| faces_anything(normals[i]) && bins.sees_opposite(roots[i], normals[i], r2))
        .count()
}

/// Whether a normal can face another (a zero or non-finite one has no dot below −0.5).
fn faces_anything(n: DVec3) -> bool {
    n.is_finite() && n.length_squared() > 0.0
}

/// The squared distance between two boxes `(lo, hi)` (a point is the box
/// `(x, x)`): never more than the squared distance between a point of each as
/// [`rstar`] computes it (each rounded step is monotonic), so boxes farther
/// apart than `r2` hold no pair within it.
fn boxes_distance2((lo_a, hi_a): (DVec3, DVec3), (lo_b, hi_b): (DVec3, DVec3)) -> f64 {
    let d = (lo_b - hi_a).max(lo_a - hi_b).max(DVec3::ZERO);
    d.x * d.x + d.y * d.y + d.z * d.z
}

/// Cells per cube-face side for [`NormalBins`].
const NORMAL_GRID: usize = 4;

type Root = rstar::primitives::GeomWithData<[f64; 3], DVec3>;

/// Roots grouped by the direction of their normal, each group with an
/// R*-tree; per pair of groups, whether a member of one can face a member
/// of the other (`n_i · n_j < −0.5`), and whether every pair does.
struct NormalBins {
    trees: Vec<rstar::RTree<Root>>,
    /// Per bin: the box of its roots.
    boxes: Vec<(DVec3, DVec3)>,
    /// Per bin: the bins that can face it and come within the distance it
    /// was made for, most opposed first, each with whether all their members
    /// face all of this bin's.
    facing: Vec<Vec<(usize, bool)>>,
}

impl NormalBins {
    fn bin_of(n: DVec3) -> usize {
        let a = n.abs();
        let (face, u, v, m) = if a.x >= a.y && a.x >= a.z {
            (if n.x > 0.0 { 0 } else { 1 }, n.y, n.z, a.x)
        } else if a.y >= a.z {
            (if n.y > 0.0 { 2 } else { 3 }, n.x, n.z, a.y)
        } else {
            (if n.z > 0.0 { 4 } else { 5 }, n.x, n.y, a.z)
        };
        let g = NORMAL_GRID as f64;
        let cell = |t: f64| (((t / m + 1.0) * 0.5 * g) as usize).min(NORMAL_GRID - 1);
        face * NORMAL_GRID * NORMAL_GRID + cell(u) * NORMAL_GRID + cell(v)
    }

    /// The bins of the roots with usable normals, for searches within squared distance `r2`.
    fn new(roots: &[DVec3], normals: &[DVec3], r2: f64) -> Self {
        let nb = 6 * NORMAL_GRID * NORMAL_GRID;
        let mut members: Vec<Vec<usize>> = vec![Vec::new(); nb];
        for (i, n) in normals.iter().enumerate() {
            if faces_anything(*n) {
                members[Self::bin_of(*n)].push(i);
            }
        }
        let root = |i: usize| Root::new(roots[i].to_array(), normals[i]);
        let boxes: Vec<(DVec3, DVec3)> = members
            .iter()
            .map(|m| {
                m.iter()
                    .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), &i| {
                        (lo.min(roots[i]), hi.max(roots[i]))
                    })
            })
            .collect();
        // Each bin's cone: centre, angular radius, shortest and longest normal.
        let cones: Vec<Option<(DVec3, f64, f64, f64)>> = members
            .iter()
            .map(|m| {
                if m.is_empty() {
                    return None;
                }
                let c = m
                    .iter()
                    .map(|&i| normals[i].normalize())
                    .sum::<DVec3>()
                    .try_normalize()
                    .unwrap_or(DVec3::Z);
                let cos_r = m
                    .iter()
                    .map(|&i| normals[i].normalize().dot(c))
                    .fold(1.0f64, f64::min)
                    .clamp(-1.0, 1.0);
                let lens = m.iter().map(|&i| normals[i].length());
                let (lo, hi) = lens.fold((f64::INFINITY, 0.0f64), |(a, b), l| (a.min(l), b.max(l)));
                Some((c, cos_r.acos(), lo, hi))
            })
            .collect();
        let pi = std::f64::consts::PI;
        let mut facing = vec![Vec::new(); nb];
        for a in 0..nb {
            let Some((ca, ra, lo_a, hi_a)) = cones[a] else {
                continue;
            };
            let mut list: Vec<(f64, usize, bool)> = Vec::new();
            for (b, cb) in cones.iter().enumerate() {
                let Some((cb, rb, lo_b, hi_b)) = *cb else {
                    continue;
                };
                // No pair within the distance: nothing to search there.
                if boxes_distance2(boxes[a], boxes[b]) > r2 {
                    continue;
                }
                let between = ca.dot(cb).clamp(-1.0, 1.0).acos();
                // The widest and narrowest angles between a member of a and one of b.
                let widest = (between + ra + rb).min(pi).cos();
                let narrowest = (between - ra - rb).max(0.0).cos();
                // Lowest possible dot (with a margin for rounding): some pair may face.
                if hi_a * hi_b * widest.min(0.0) < -0.5 + 1e-6 {
                    // Every pair faces when even the narrowest angle at the shortest normals does.
                    let all_face = narrowest < 0.0 && lo_a * lo_b * narrowest < -0.5 - 1e-6;
                    list.push((widest, b, all_face));
                }
            }
            list.sort_by(|x, y| x.0.total_cmp(&y.0));
            facing[a] = list.into_iter().map(|(_, b, f)| (b, f)).collect();
        }
        let trees = members
            .iter()
            .map(|m| rstar::RTree::bulk_load(m.iter().map(|&i| root(i)).collect()))
            .collect();
        Self {
            trees,
            boxes,
            facing,
        }
    }

    /// Whether a root at `x` with a usable normal `n` has an opposed root
    /// (`n · n_j < −0.5`) within squared distance `r2`: one of the roots the
    /// bins were made of, and the `r2` they were made for (each bin keeps only
    /// the bins that come within it of its own box).
    fn sees_opposite(&self, x: DVec3, n: DVec3, r2: f64) -> bool {
        let q = x.to_array();
        // Only the bins whose normals can face this one and whose roots can be near, most opposed first.
        for &(b, all_face) in &self.facing[Self::bin_of(n)] {
            if boxes_distance2((x, x), self.boxes[b]) > r2 {
                continue;
            }
            let mut near = self.trees[b].locate_within_distance(q, r2);
            let hit = if all_face {
                near.next().is_some()
            } else {
                near.any(|g| g.data.dot(n) < -0.5)
            };
            if hit {
                return true;
            }
        }
        false
    }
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
    let p = fraction(percent)?;
    Ok((0..groom.layers.len())
        .map(|li| select_layer(groom, li, p, seed, features))
        .collect())
}

/// `percent` as a fraction, checked to be a percentage in (0, 100].
fn fraction(percent: f64) -> Result<f64, GroomError> {
    check_range("percent", percent, 1e-9, 100.0, "a percentage in (0, 100]")?;
    Ok(percent / 100.0)
}

/// How many style guides a layer of `n` sim guides gets at fraction `p`.
fn count_at(p: f64, n: usize) -> usize {
    ((p * n as f64).round() as usize).clamp(1, n.max(1))
}

/// Which part of `of` selects each layer's style guides at `percent` (the
/// app's worker pool; see [`crate::share::assign`]). The cost is sim guides ×
/// the style guides the layer gets, which k-means and the mover's set-up
/// after it grow with: the same cost [`crate::style_mover::weight_owners`]
/// reads once the style guides are known.
pub fn selection_owners(groom: &Groom, percent: f64, of: usize) -> Result<Vec<usize>, GroomError> {
    let p = fraction(percent)?;
    let costs: Vec<f64> = groom
        .layers
        .iter()
        .map(|l| {
            let n = l.curves.len();
            if l.role == Role::Sim && n > 0 {
                n as f64 * count_at(p, n) as f64
            } else {
                0.0
            }
        })
        .collect();
    Ok(crate::share::assign(&costs, of))
}

/// Part `share` of [`select_style_guides`]: the style guides of the layers
/// [`selection_owners`] gives it (the same bits as the whole selection's),
/// `None` for the others.
pub fn select_style_guides_share(
    groom: &Groom,
    percent: f64,
    seed: u64,
    share: crate::share::Share,
) -> Result<Vec<Option<Vec<u32>>>, GroomError> {
    let share = crate::share::Share::new(share.index, share.of)?;
    let p = fraction(percent)?;
    let owners = selection_owners(groom, percent, share.of)?;
    Ok((0..groom.layers.len())
        .map(|li| {
            share
                .owns(&owners, li)
                .then(|| select_layer(groom, li, p, seed, Features::Auto))
        })
        .collect())
}

/// Layer `li`'s style guides at fraction `p` (none for a layer that is not a
/// sim layer or has no curves).
fn select_layer(groom: &Groom, li: usize, p: f64, seed: u64, features: Features) -> Vec<u32> {
    let scalp = &groom.scalp;
    let l = &groom.layers[li];
    if l.role != Role::Sim || l.curves.is_empty() {
        return Vec::new();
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
    let k = count_at(p, n);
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
    chosen
}

#[cfg(test)]
mod tests;
