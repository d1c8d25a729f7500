//! Render hairs as compact GPU instance data.
//!
//! Render hairs are never expanded into points on the CPU: each one is a
//! root (fan triangle + barycentric) and a kernel binding to `K = 4` sim
//! guides of its layer; the vertex shader blends the guides' points from a
//! float texture. Per hair this is 24 bytes:
//!
//! | field    | type       | bytes |
//! |----------|------------|-------|
//! | triangle | u32        | 4     |
//! | uv       | 2 × unorm16| 4     |
//! | guides   | 4 × u16    | 8     | (layer-local index; the layer's base is a uniform)
//! | weights  | 4 × unorm16| 8     | (sum exactly 65535)
//!
//! Hairs are grouped by layer (one draw per layer, so hiding a layer costs
//! nothing) and, within a layer, ordered by a stable random key so that any
//! prefix is a uniform subset: level of detail is a draw count.

use crate::curves::CurveSet;
use crate::error::GroomError;
use crate::groom::Groom;
use crate::kernel_interpolation::{quantize_weights, GuideIndex, K};
use crate::progress::{Progress, SubProgress};
use crate::rotation::rotate_capped;
use crate::scatter::{layer_weights, scatter_layers};
use crate::share::{assign, Share};
use glam::DVec3;

/// GPU bytes per render hair (beyond the shared guide and scalp textures).
pub const BYTES_PER_HAIR: usize = 4 + 4 + 2 * K + 2 * K;

/// Render hairs of a groom, packed for instanced drawing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderHairs {
    /// Layer `l` owns hairs `layer_start[l]..layer_start[l + 1]`.
    pub layer_start: Vec<u32>,
    pub triangle: Vec<u32>,
    pub uv: Vec<u16>,
    pub guides: Vec<u16>,
    pub weights: Vec<u16>,
    /// Scattered roots with no guide facing their way (not drawn).
    pub dropped: usize,
}

impl RenderHairs {
    pub fn len(&self) -> usize {
        self.triangle.len()
    }
    /// Render hairs of groom layer `li`.
    pub fn layer_len(&self, li: usize) -> usize {
        (self.layer_start[li + 1] - self.layer_start[li]) as usize
    }
    pub fn is_empty(&self) -> bool {
        self.triangle.is_empty()
    }
    /// Bytes of instance data (what the GPU holds per hair, in total).
    pub fn instance_bytes(&self) -> usize {
        self.triangle.len() * 4 + self.uv.len() * 2 + self.guides.len() * 2 + self.weights.len() * 2
    }
    /// Root `(u, v)` of hair `h` as decoded by the shader.
    pub fn uv_f64(&self, h: usize) -> (f64, f64) {
        (
            self.uv[2 * h] as f64 / 65535.0,
            self.uv[2 * h + 1] as f64 / 65535.0,
        )
    }
}

/// Stable LSD radix sort by the top 32 bits of `key` (4 passes of 8 bits);
/// equal top bits keep their (triangle) order. O(n), deterministic.
fn radix_sort_by_key_top32(v: &mut Vec<Packed>, spare: &mut Vec<Packed>) {
    if v.len() < 2048 {
        v.sort_by_key(|p| p.key >> 32);
        return;
    }
    spare.clear();
    spare.resize(
        v.len(),
        Packed {
            key: 0,
            triangle: 0,
            uv: [0; 2],
            guides: [0; K],
            weights: [0; K],
        },
    );
    for pass in 0..4 {
        let shift = 32 + 8 * pass;
        let mut count = [0usize; 257];
        for p in v.iter() {
            count[((p.key >> shift) & 0xFF) as usize + 1] += 1;
        }
        for i in 1..257 {
            count[i] += count[i - 1];
        }
        for p in v.iter() {
            let d = ((p.key >> shift) & 0xFF) as usize;
            spare[count[d]] = *p;
            count[d] += 1;
        }
        std::mem::swap(v, spare);
    }
}

/// One hair's packed record while sorting.
#[derive(Clone, Copy)]
struct Packed {
    key: u64,
    triangle: u32,
    uv: [u16; 2],
    guides: [u16; K],
    weights: [u16; K],
}

/// Scatters about `count` render hairs and binds each to its layer's guides.
pub fn build(
    groom: &Groom,
    count: u64,
    seed: u64,
    progress: &mut dyn Progress,
) -> Result<RenderHairs, GroomError> {
    build_share(groom, count, seed, Share::WHOLE, progress)
}

/// What each part of a pool scatters and binds: layers assigned by their
/// expected hair count (see [`crate::share::assign`]).
pub fn owners(groom: &Groom, of: usize) -> Vec<usize> {
    assign(&layer_weights(groom), of)
}

/// Part `share` of [`build`]: the render hairs of the layers it owns (see
/// [`owners`]), every other layer's range empty. A layer's hairs are the
/// same bits as in the whole build, so laying each layer's range from its
/// owner's part in layer order gives [`build`]'s result exactly (and the
/// parts' `dropped` add up to its).
pub fn build_share(
    groom: &Groom,
    count: u64,
    seed: u64,
    share: Share,
    progress: &mut dyn Progress,
) -> Result<RenderHairs, GroomError> {
    let share = Share::new(share.index, share.of)?;
    let owner = owners(groom, share.of);
    let roots = scatter_layers(
        groom,
        count,
        seed,
        &|li| share.owns(&owner, li),
        &mut SubProgress {
            parent: progress,
            start: 0.0,
            end: 0.2,
        },
    )?;
    let total: usize = roots.iter().map(|r| r.len()).sum();
    let mesh = &groom.scalp;
    let mut out = RenderHairs {
        layer_start: Vec::with_capacity(groom.layers.len() + 1),
        triangle: Vec::with_capacity(total),
        uv: Vec::with_capacity(2 * total),
        guides: Vec::with_capacity(K * total),
        weights: Vec::with_capacity(K * total),
        dropped: 0,
    };
    out.layer_start.push(0);
    let mut cand: Vec<u32> = Vec::new();
    let mut dropped = 0usize;
    let mut records: Vec<Packed> = Vec::new();
    let mut spare: Vec<Packed> = Vec::new();
    for (li, layer_roots) in roots.iter().enumerate() {
        progress.report(
            "binding render hairs",
            0.2 + 0.8 * li as f32 / roots.len() as f32,
        );
        let layer = &groom.layers[li];
        if !layer_roots.is_empty() {
            if layer.curves.len() > u16::MAX as usize + 1 {
                return Err(GroomError::TooMany {
                    what: "sim guides in one layer for render-hair binding",
                    count: layer.curves.len() as u64,
                    limit: u16::MAX as u64 + 1,
                });
            }
            let index = GuideIndex::new(
                (0..layer.curves.len())
                    .map(|c| layer.curves.root(c))
                    .collect(),
            );
            let normals = guide_root_normals(groom, li)?;
            let normal = |g: u32| normal_of(&normals, g);
            records.clear();
            records.reserve(layer_roots.len());
            // Roots arrive in triangle order: one candidate query per triangle.
            let mut current = u32::MAX;
            for r in layer_roots {
                let t = r.triangle as usize;
                if r.triangle != current {
                    current = r.triangle;
                    let [a, b, c] = mesh.triangles()[t];
                    let (pa, pb, pc) = (mesh.position(a), mesh.position(b), mesh.position(c));
                    let centre = (pa + pb + pc) / 3.0;
                    let radius = centre
                        .distance(pa)
                        .max(centre.distance(pb))
                        .max(centre.distance(pc));
                    index.candidates(centre, radius, &mut cand);
                }
                let (u, v) = (r.u as f64, r.v as f64);
                let x: DVec3 = mesh.triangle_point(t, u, v);
                let n = mesh.triangle_normal(t, u, v);
                // Guides across a fold (an ear and the head behind it) are
                // rejected: a hair takes the shape only of guides whose
                // roots face its way.
                let Some(b) = index.bind_accepting(x, &cand, |g| facing(normal(g).dot(n))) else {
                    dropped += 1;
                    continue;
                };
                records.push(Packed {
                    key: r.key,
                    triangle: r.triangle,
                    uv: [(u * 65535.0).round() as u16, (v * 65535.0).round() as u16],
                    guides: b.guides.map(|g| g as u16),
                    weights: quantize_weights(&b.weights),
                });
            }
            // Random-key order: every prefix is a uniform subset (LOD).
            radix_sort_by_key_top32(&mut records, &mut spare);
            for p in &records {
                out.triangle.push(p.triangle);
                out.uv.extend(p.uv);
                out.guides.extend(p.guides);
                out.weights.extend(p.weights);
            }
        }
        out.layer_start.push(out.triangle.len() as u32);
    }
    progress.report("binding render hairs", 1.0);
    out.dropped = dropped;
    Ok(out)
}

/// A render hair takes a guide's shape fully when their root normals are
/// within this angle …
pub const FACING_FULL_DEG: f64 = 30.0;
/// … less and less up to this one, and not at all beyond (the guide is
/// across a fold: an ear's back, a lip, the far side of a thin shell).
pub const FACING_NONE_DEG: f64 = 60.0;

/// The weight factor of a guide whose root normal makes `cos` with the hair's.
#[inline]
pub fn facing(cos: f64) -> f64 {
    let (c0, c1) = (
        FACING_NONE_DEG.to_radians().cos(),
        FACING_FULL_DEG.to_radians().cos(),
    );
    let t = ((cos - c0) / (c1 - c0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Guide `g`'s normal from xyz-per-guide `normals`.
fn normal_of(normals: &[f32], g: u32) -> DVec3 {
    let k = 3 * g as usize;
    DVec3::new(
        normals[k] as f64,
        normals[k + 1] as f64,
        normals[k + 2] as f64,
    )
}

/// Per-guide root normals (interpolated vertex normals at the root binding),
/// xyz interleaved, for the shader's `Q(n_guide → n_hair)`.
pub fn guide_root_normals(groom: &Groom, layer: usize) -> Result<Vec<f32>, GroomError> {
    Ok(root_normals_on(&groom.scalp, groom.layer(layer)?))
}

/// Root normals (xyz per curve) of a layer on `scalp` (the groom's, or a
/// posed copy of it).
pub fn root_normals_on(scalp: &crate::PolyMesh, l: &crate::groom::Layer) -> Vec<f32> {
    let mut out = Vec::with_capacity(3 * l.roots.len());
    for c in 0..l.roots.len() {
        let n = scalp.triangle_normal(
            l.roots.triangle[c] as usize,
            l.roots.uv[2 * c] as f64,
            l.roots.uv[2 * c + 1] as f64,
        );
        out.extend([n.x as f32, n.y as f32, n.z as f32]);
    }
    out
}

/// Explicit render-hair curves on the CPU, the same blend the viewport's
/// vertex shader evaluates: per layer, one curve of `points` points per
/// hair (`points` ≥ 2; the layer's guide point count when 0). For renderers
/// that want curves rather than guides plus bindings.
pub fn expand(
    groom: &Groom,
    hairs: &RenderHairs,
    points: usize,
) -> Result<Vec<CurveSet>, GroomError> {
    (0..groom.layers.len())
        .map(|li| {
            if hairs.layer_len(li) == 0 {
                return Ok(CurveSet::empty());
            }
            let pts = expand_layer(groom, hairs, li, points)?;
            CurveSet::uniform(layer_points(groom, li, points) as u32, pts).map_err(|error| {
                GroomError::Curves {
                    layer: groom.layers[li].name.clone(),
                    error,
                }
            })
        })
        .collect()
}

/// Points per render hair of layer `li` when expanded with `points` (0:
/// the layer's guide point count; at least 2).
pub fn layer_points(groom: &Groom, li: usize, points: usize) -> usize {
    if points == 0 {
        groom.layers[li].curves.max_points().max(2)
    } else {
        points.max(2)
    }
}

/// The points (xyz, [`layer_points`] per hair) of layer `li`'s render
/// hairs, one layer at a time (a writer streams layers without holding
/// them all).
pub fn expand_layer(
    groom: &Groom,
    hairs: &RenderHairs,
    li: usize,
    points: usize,
) -> Result<Vec<f32>, GroomError> {
    expand_hairs(groom, hairs, li, points, hairs.layer_len(li))
}

/// The first `first` render hairs of layer `li` (all of them when it has fewer).
pub fn expand_hairs(
    groom: &Groom,
    hairs: &RenderHairs,
    li: usize,
    points: usize,
    first: usize,
) -> Result<Vec<f32>, GroomError> {
    let layer = &groom.layers[li];
    let s = hairs.layer_start[li] as usize;
    let e = s + first.min(hairs.layer_len(li));
    let p = layer_points(groom, li, points);
    let normals = guide_root_normals(groom, li)?;
    let normal = |g: u32| normal_of(&normals, g);
    let mut pts = Vec::with_capacity(3 * p * (e - s));
    for h in s..e {
        let t = hairs.triangle[h] as usize;
        let (u, v) = hairs.uv_f64(h);
        let x = groom.scalp.triangle_point(t, u, v);
        let n = groom.scalp.triangle_normal(t, u, v);
        let guides = &hairs.guides[K * h..K * h + K];
        let weights = &hairs.weights[K * h..K * h + K];
        for i in 0..p {
            let f = i as f64 / (p - 1) as f64;
            let mut q = x;
            for k in 0..K {
                let w = weights[k] as f64 / 65535.0;
                if w <= 0.0 {
                    continue;
                }
                let g = guides[k] as usize;
                let len = layer.curves.curve_len(g);
                let fi = f * (len - 1) as f64;
                let i0 = fi.floor() as usize;
                let i1 = (i0 + 1).min(len - 1);
                let a = layer
                    .curves
                    .point(g, i0)
                    .lerp(layer.curves.point(g, i1), fi - i0 as f64);
                q += w * rotate_capped(normal(g as u32), n, a - layer.curves.root(g));
            }
            pts.extend([q.x as f32, q.y as f32, q.z as f32]);
        }
    }
    Ok(pts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel_interpolation::blend_point;
    use crate::progress::NoProgress;

    #[test]
    fn packs_24_bytes_per_hair_and_matches_a_direct_binding() {
        let g = crate::demo::small(0.03);
        let rh = build(&g, 20_000, 3, &mut NoProgress).unwrap();
        assert_eq!(BYTES_PER_HAIR, 24);
        assert_eq!(rh.instance_bytes(), rh.len() * BYTES_PER_HAIR);
        assert_eq!(*rh.layer_start.last().unwrap() as usize, rh.len());
        let (mut checked, mut differ) = (0, 0);
        for li in 0..g.layers.len() {
            let layer = &g.layers[li];
            let normals = guide_root_normals(&g, li).unwrap();
            let index = GuideIndex::new(
                (0..layer.curves.len())
                    .map(|c| layer.curves.root(c))
                    .collect(),
            );
            let (s, e) = (rh.layer_start[li] as usize, rh.layer_start[li + 1] as usize);
            for h in (s..e).step_by(7) {
                let w: u32 = rh.weights[4 * h..4 * h + 4].iter().map(|&w| w as u32).sum();
                assert_eq!(w, 65535);
                let t = rh.triangle[h] as usize;
                // The shared per-triangle candidate set gives the same guides
                // as a direct query at the same (unquantised) point, with the
                // same rule for guides across a fold.
                let (u, v) = rh.uv_f64(h);
                let x = g.scalp.triangle_point(t, u, v);
                let n = g.scalp.triangle_normal(t, u, v);
                // Every guide of the layer, so the rule alone decides.
                let all: Vec<u32> = (0..layer.curves.len() as u32).collect();
                let Some(direct) = index.bind_accepting(x, &all, |c| {
                    let k = 3 * c as usize;
                    let ng = DVec3::new(
                        normals[k] as f64,
                        normals[k + 1] as f64,
                        normals[k + 2] as f64,
                    );
                    facing(ng.dot(n))
                }) else {
                    panic!(
                        "layer {} hair {h}: drawn with no guide facing its way",
                        layer.name
                    );
                };
                let packed: Vec<u32> = rh.guides[4 * h..4 * h + 4]
                    .iter()
                    .map(|&g| g as u32)
                    .collect();
                // Quantised uv moves x by < 1e-4 of a triangle: the nearest
                // guide agrees, except where the triangle's candidates ran
                // out of guides facing the hair's way (at a fold).
                checked += 1;
                differ += (packed[0] != direct.guides[0]) as usize;
                assert!(packed.iter().all(|&g| (g as usize) < layer.curves.len()));
            }
        }
        assert!(
            differ * 100 <= checked,
            "{differ} of {checked} hairs bound to another nearest guide"
        );
    }

    #[test]
    fn a_hair_blends_its_guides_shapes() {
        let g = crate::demo::small(0.03);
        let rh = build(&g, 2_000, 3, &mut NoProgress).unwrap();
        let li = 0;
        let layer = &g.layers[li];
        let normals = guide_root_normals(&g, li).unwrap();
        let h = rh.layer_start[li] as usize;
        let (u, v) = rh.uv_f64(h);
        let t = rh.triangle[h] as usize;
        let x = g.scalp.triangle_point(t, u, v);
        let n = g.scalp.triangle_normal(t, u, v);
        let b = crate::kernel_interpolation::KernelBinding {
            guides: std::array::from_fn(|k| rh.guides[4 * h + k] as u32),
            weights: std::array::from_fn(|k| rh.weights[4 * h + k] as f64 / 65535.0),
        };
        let last = layer.curves.max_points() - 1;
        let tip = blend_point(
            x,
            n,
            &b,
            |g| layer.curves.point(g as usize, last) - layer.curves.root(g as usize),
            |g| {
                DVec3::new(
                    normals[3 * g as usize] as f64,
                    normals[3 * g as usize + 1] as f64,
                    normals[3 * g as usize + 2] as f64,
                )
            },
        );
        // The tip is about one hair length from the root.
        let mean_len: f64 = (0..layer.curves.len())
            .map(|c| layer.curves.point(c, last).distance(layer.curves.root(c)))
            .sum::<f64>()
            / layer.curves.len() as f64;
        let d = tip.distance(x);
        assert!(
            d > 0.3 * mean_len && d < 1.5 * mean_len,
            "{d} vs {mean_len}"
        );
    }
}

#[cfg(test)]
mod follow_tests;

#[cfg(test)]
mod share_tests;
