//! Render-hair root scattering by layer density (algorithms.md §6.2).
//!
//! For layer `ℓ` and fan triangle `t` the expected count is
//! `N̄ = D · A_t · ρ̄_t · r_ℓ` (`ρ̄_t` the mean of the density map at the
//! triangle's vertices, `r_ℓ` the layer's relative density, `D` the global
//! scale that yields the requested total). The integer count uses stable
//! stochastic rounding `N = ⌊N̄ + ξ(ℓ, t)⌋`, and sample `i` of `(ℓ, t)` is a
//! point of the R2 low-discrepancy sequence with a hashed per-triangle offset.
//! Sample `(ℓ, t, i)` never depends on `D`, so raising the density only adds
//! hairs: it never moves or reshuffles the existing ones.

use crate::error::{check_range, GroomError};
use crate::groom::{Groom, Role};
use crate::progress::Progress;
use crate::rng::{hash3, unit_f64};

/// Upper bound on scattered hairs (memory guard against absurd requests).
pub const MAX_RENDER_HAIRS: u64 = 20_000_000;

/// 1/φ₂ and 1/φ₂² for the plastic number φ₂ (R2 sequence).
const R2_A1: f64 = 0.754_877_666_246_692_8;
const R2_A2: f64 = 0.569_840_290_998_053_3;

/// One scattered root.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScatteredRoot {
    /// Stable random key of `(seed, layer, triangle, i)`; sorting by it makes
    /// every prefix a uniform random subset (level of detail).
    pub key: u64,
    pub triangle: u32,
    pub u: f32,
    pub v: f32,
}

/// The global scale `D` that makes the expected total equal `count`, and the
/// per-layer weights `Σ_t A_t ρ̄_t r_ℓ` (zero for layers without sim guides).
pub fn layer_weights(groom: &Groom) -> Vec<f64> {
    let mesh = &groom.scalp;
    groom
        .layers
        .iter()
        .map(|l| {
            if l.role != Role::Sim || l.curves.is_empty() || l.render_density <= 0.0 {
                return 0.0;
            }
            let r = l.render_density as f64;
            mesh.triangles()
                .iter()
                .enumerate()
                .map(|(t, tri)| {
                    let rho = tri
                        .iter()
                        .map(|&v| l.density[v as usize] as f64)
                        .sum::<f64>()
                        / 3.0;
                    if rho > 0.0 {
                        mesh.triangle_area(t) * rho * r
                    } else {
                        0.0
                    }
                })
                .sum()
        })
        .collect()
}

/// Scatters about `count` render-hair roots over the groom's sim layers.
/// Returns the roots of each layer, sorted by their stable random key.
#[cfg(test)]
pub fn scatter(
    groom: &Groom,
    count: u64,
    seed: u64,
    progress: &mut dyn Progress,
) -> Result<Vec<Vec<ScatteredRoot>>, GroomError> {
    let mut roots = scatter_in_triangle_order(groom, count, seed, progress)?;
    for r in &mut roots {
        r.sort_unstable_by_key(|r| r.key);
    }
    Ok(roots)
}

/// [`scatter`] without the final sort: roots come in triangle order, which
/// keeps per-triangle work (binding) cache-friendly.
#[cfg(test)]
pub fn scatter_in_triangle_order(
    groom: &Groom,
    count: u64,
    seed: u64,
    progress: &mut dyn Progress,
) -> Result<Vec<Vec<ScatteredRoot>>, GroomError> {
    scatter_layers(groom, count, seed, &|_| true, progress)
}

/// As [`scatter_in_triangle_order`], for the layers `wanted` only (the others
/// get no roots). A layer's roots are the same whichever others are wanted:
/// the scale comes from every layer's weight.
pub fn scatter_layers(
    groom: &Groom,
    count: u64,
    seed: u64,
    wanted: &dyn Fn(usize) -> bool,
    progress: &mut dyn Progress,
) -> Result<Vec<Vec<ScatteredRoot>>, GroomError> {
    if count > MAX_RENDER_HAIRS {
        return Err(GroomError::TooMany {
            what: "render hairs",
            count,
            limit: MAX_RENDER_HAIRS,
        });
    }
    let weights = layer_weights(groom);
    let total: f64 = weights.iter().sum();
    if count > 0 && total <= 0.0 {
        return Err(GroomError::InvalidParameter {
            name: "density",
            value: 0.0,
            expected: "a positive density somewhere on a layer with sim guides",
        });
    }
    let scale = if count == 0 {
        0.0
    } else {
        count as f64 / total
    };
    check_range(
        "render-hair density scale",
        scale,
        0.0,
        f64::MAX,
        "a finite scale",
    )?;
    let mesh = &groom.scalp;
    let areas: Vec<f64> = (0..mesh.triangles().len())
        .map(|t| mesh.triangle_area(t))
        .collect();
    let mut out = Vec::with_capacity(groom.layers.len());
    for (li, layer) in groom.layers.iter().enumerate() {
        progress.report(
            "scattering render hairs",
            li as f32 / groom.layers.len() as f32,
        );
        if weights[li] > 0.0 && wanted(li) {
            let r = layer.render_density as f64 * scale;
            out.push(scatter_layer(
                mesh,
                &areas,
                &layer.density,
                r,
                seed,
                li as u64,
            ));
        } else {
            out.push(Vec::new());
        }
    }
    progress.report("scattering render hairs", 1.0);
    Ok(out)
}

/// Scatters one density map: expected count `scale · A_t · ρ̄_t` per fan
/// triangle (`areas` are the triangle areas). `stream` separates independent
/// uses (layers, guide roots vs render roots). Roots come in triangle order.
pub fn scatter_layer(
    mesh: &crate::mesh::PolyMesh,
    areas: &[f64],
    density: &[f32],
    scale: f64,
    seed: u64,
    stream: u64,
) -> Vec<ScatteredRoot> {
    let layer_key = stream << 32;
    let mut roots = Vec::new();
    for (t, tri) in mesh.triangles().iter().enumerate() {
        let rho = tri.iter().map(|&v| density[v as usize] as f64).sum::<f64>() / 3.0;
        if rho <= 0.0 {
            continue;
        }
        let expected = scale * areas[t] * rho;
        let tkey = layer_key | t as u64;
        let n = (expected + unit_f64(hash3(seed, tkey, 0x5EED))).floor() as u64;
        if n == 0 {
            continue;
        }
        let o1 = unit_f64(hash3(seed, tkey, 1));
        let o2 = unit_f64(hash3(seed, tkey, 2));
        for i in 0..n {
            let mut u = (o1 + i as f64 * R2_A1).fract();
            let mut v = (o2 + i as f64 * R2_A2).fract();
            if u + v > 1.0 {
                u = 1.0 - u;
                v = 1.0 - v;
            }
            roots.push(ScatteredRoot {
                key: hash3(seed ^ 0xA5A5_5A5A, tkey, i),
                triangle: t as u32,
                u: u as f32,
                v: v as f32,
            });
        }
    }
    roots
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::demo::{generate, DemoParams};
    use crate::progress::NoProgress;
    use std::collections::HashSet;

    fn small() -> Groom {
        generate(
            &DemoParams {
                size: 0.03,
                ..DemoParams::default()
            },
            &mut NoProgress,
        )
        .unwrap()
    }

    #[test]
    fn count_is_close_to_requested_and_roots_lie_in_layer_regions() {
        let g = small();
        let roots = scatter(&g, 20_000, 1, &mut NoProgress).unwrap();
        let n: usize = roots.iter().map(|r| r.len()).sum();
        // Stochastic rounding: the expected count is exact; the spread is a few σ.
        assert!((n as f64 - 20_000.0).abs() < 600.0, "{n}");
        for (li, rs) in roots.iter().enumerate() {
            for r in rs {
                let tri = g.scalp.triangles()[r.triangle as usize];
                assert!(tri.iter().any(|&v| g.layers[li].density[v as usize] > 0.0));
                assert!(r.u >= 0.0 && r.v >= 0.0 && r.u + r.v <= 1.0 + 1e-6);
            }
            assert!(rs.windows(2).all(|w| w[0].key <= w[1].key));
        }
    }

    #[test]
    fn raising_density_adds_hairs_without_reshuffling() {
        let g = small();
        let a = scatter(&g, 5_000, 9, &mut NoProgress).unwrap();
        let b = scatter(&g, 12_000, 9, &mut NoProgress).unwrap();
        for (la, lb) in a.iter().zip(&b) {
            let set: HashSet<(u64, u32, u32, u32)> = lb
                .iter()
                .map(|r| (r.key, r.triangle, r.u.to_bits(), r.v.to_bits()))
                .collect();
            for r in la {
                assert!(
                    set.contains(&(r.key, r.triangle, r.u.to_bits(), r.v.to_bits())),
                    "hair moved: {r:?}"
                );
            }
            assert!(lb.len() >= la.len());
        }
    }

    #[test]
    fn deterministic_and_seed_dependent() {
        let g = small();
        let a = scatter(&g, 3_000, 4, &mut NoProgress).unwrap();
        assert_eq!(a, scatter(&g, 3_000, 4, &mut NoProgress).unwrap());
        assert_ne!(a, scatter(&g, 3_000, 5, &mut NoProgress).unwrap());
    }

    #[test]
    fn density_zero_layers_get_no_hairs_and_absurd_counts_are_refused() {
        let mut g = small();
        g.layers[0].render_density = 0.0;
        let roots = scatter(&g, 5_000, 1, &mut NoProgress).unwrap();
        assert!(roots[0].is_empty());
        let e = scatter(&g, u64::MAX, 1, &mut NoProgress).unwrap_err();
        assert!(matches!(e, GroomError::TooMany { .. }), "{e}");
        for l in &mut g.layers {
            l.density.iter_mut().for_each(|d| *d = 0.0);
        }
        assert!(scatter(&g, 10, 1, &mut NoProgress).is_err());
        assert!(scatter(&g, 0, 1, &mut NoProgress)
            .unwrap()
            .iter()
            .all(|r| r.is_empty()));
    }
}
