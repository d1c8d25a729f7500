//! The built-in demo creature: a procedurally generated furry character in
//! the spirit of the talk's red panda, built from a fixed seed.
//!
//! The scalp is quad-dominant (latitude–longitude grids closed by triangle
//! fans) over six kinds of part: head (a red panda's face as regions of it:
//! bare eye sockets, nose and mouth; lids with lashes and brows; muzzle with
//! whiskers, cheek patches, chin), two eyeballs, two thin ears with white
//! tufts inside, body and a ringed tail. Thirteen layers
//! under the four scopes each have their own length, lift, droop, curl,
//! clump and comb direction. At `size = 1` there are 12,000 sim guides of
//! 32 points on a ~20,000-vertex scalp; smaller sizes scale the guide count
//! linearly and the scalp resolution by √size, for fast tests.

use crate::curves::CurveSet;
use crate::error::{check_range, GroomError};
use crate::groom::{Groom, Layer, Role, RootBindings, Scope};
use crate::kernel_interpolation::GuideIndex;
use crate::mesh::PolyMesh;
use crate::progress::Progress;
use crate::rng::{hash3, unit_f64, Rng};
use crate::scatter::scatter_layer;
use glam::DVec3;
use std::f64::consts::{PI, TAU};

/// Sim guides of the full-size demo.
pub const FULL_SIM_GUIDES: usize = 12_000;

#[derive(Clone, Debug, PartialEq)]
pub struct DemoParams {
    /// Fraction of the production size, in (0, 1].
    pub size: f64,
    pub seed: u64,
    /// Points per sim guide (2..=256).
    pub points_per_guide: u32,
}

impl Default for DemoParams {
    fn default() -> Self {
        Self {
            size: 1.0,
            seed: 2022,
            points_per_guide: 32,
        }
    }
}

/// How one layer's hairs grow.
struct LayerStyle {
    name: &'static str,
    scope: Scope,
    /// Hair length (scene units; the creature is ~1.2 tall).
    length: f64,
    /// Elevation of the root segment off the surface, in degrees.
    lift_deg: f64,
    /// Bend towards −y along the strand.
    droop: f64,
    /// Bend towards the comb direction along the strand (lay down).
    lay: f64,
    /// Curl radius relative to the length, and turns per strand.
    curl: f64,
    curl_turns: f64,
    /// Pull of tips towards clump centres, and the fraction of centres.
    clump: f64,
    /// Sim guides per unit area relative to the rest.
    guide_density: f64,
    /// Render hairs per unit area relative to the rest.
    render_density: f32,
    color: [f32; 3],
}

const fn style(
    name: &'static str,
    scope: Scope,
    length: f64,
    lift_deg: f64,
    droop: f64,
    lay: f64,
    curl: f64,
    curl_turns: f64,
    clump: f64,
    guide_density: f64,
    render_density: f32,
    color: [f32; 3],
) -> LayerStyle {
    LayerStyle {
        name,
        scope,
        length,
        lift_deg,
        droop,
        lay,
        curl,
        curl_turns,
        clump,
        guide_density,
        render_density,
        color,
    }
}

const CROWN: usize = 0;
const EAR_FRONT: usize = 1;
const EAR_BACK: usize = 2;
const BROWS: usize = 3;
const LASHES: usize = 4;
const CHEEKS: usize = 5;
const MUZZLE: usize = 6;
const CHIN: usize = 7;
const WHISKERS: usize = 8;
const BACK: usize = 9;
const BELLY: usize = 10;
const TAIL_LIGHT: usize = 11;
const TAIL_DARK: usize = 12;
const NONE: usize = usize::MAX;

#[rustfmt::skip]
const STYLES: [LayerStyle; 13] = [
    style("crown",      Scope::Head, 0.060, 30.0, 0.35, 0.6, 0.06, 1.5, 0.35, 1.0, 1.0,  [0.62, 0.17, 0.05]),
    style("ear_front",  Scope::Head, 0.040, 35.0, 0.00, 0.3, 0.03, 1.0, 0.50, 1.6, 1.2,  [0.93, 0.90, 0.84]),
    style("ear_back",   Scope::Head, 0.030, 20.0, 0.00, 0.5, 0.02, 1.0, 0.20, 1.2, 1.0,  [0.30, 0.07, 0.03]),
    style("brows",      Scope::Eye,  0.045, 45.0, 0.10, 0.4, 0.02, 1.0, 0.25, 2.0, 1.3,  [0.96, 0.94, 0.90]),
    style("lashes",     Scope::Eye,  0.022, 55.0, 0.00, 0.2, 0.00, 0.0, 0.00, 3.0, 1.5,  [0.06, 0.04, 0.03]),
    style("cheeks",     Scope::Face, 0.085, 40.0, 0.30, 0.4, 0.08, 1.2, 0.50, 1.0, 1.0,  [0.95, 0.92, 0.86]),
    style("muzzle",     Scope::Face, 0.020, 25.0, 0.10, 0.5, 0.02, 1.0, 0.10, 1.5, 1.3,  [0.94, 0.91, 0.86]),
    style("chin",       Scope::Face, 0.032, 25.0, 0.30, 0.5, 0.03, 1.0, 0.20, 1.2, 1.0,  [0.14, 0.06, 0.03]),
    style("whiskers",   Scope::Face, 0.170, 12.0, 0.12, 0.0, 0.00, 0.0, 0.00, 0.4, 0.03, [0.98, 0.98, 0.96]),
    style("back",       Scope::Body, 0.085, 25.0, 0.40, 0.6, 0.07, 1.5, 0.45, 1.0, 1.0,  [0.66, 0.21, 0.06]),
    style("belly",      Scope::Body, 0.055, 20.0, 0.50, 0.6, 0.05, 1.0, 0.30, 1.0, 1.0,  [0.09, 0.05, 0.03]),
    style("tail_light", Scope::Body, 0.095, 35.0, 0.20, 0.6, 0.06, 2.0, 0.50, 1.0, 1.0,  [0.78, 0.36, 0.12]),
    style("tail_dark",  Scope::Body, 0.095, 35.0, 0.20, 0.6, 0.06, 2.0, 0.50, 1.0, 1.0,  [0.27, 0.08, 0.03]),
];

/// Accumulates closed lat-long parts into one mesh, with per-vertex layer
/// and comb direction.
struct Builder {
    positions: Vec<f32>,
    offsets: Vec<u32>,
    indices: Vec<u32>,
    layer: Vec<usize>,
    /// Extra (overlapping) layer, e.g. whiskers over the muzzle.
    extra: Vec<usize>,
    comb: Vec<DVec3>,
}

/// What a part's classifier returns for one vertex.
struct VertexInfo {
    layer: usize,
    extra: usize,
    comb: DVec3,
}

impl Builder {
    fn new() -> Self {
        Self {
            positions: Vec::new(),
            offsets: vec![0],
            indices: Vec::new(),
            layer: Vec::new(),
            extra: Vec::new(),
            comb: Vec::new(),
        }
    }

    /// Adds a closed lat-long surface: `nu` around, `nv` rings from the
    /// north pole (v = 0) to the south pole (v = 1), poles closed by
    /// triangle fans. `f(u, v)` gives the position and `info(u, v, p)` the
    /// vertex's layer and comb direction. Faces are oriented outward by the
    /// sign of the enclosed volume.
    fn add_part(
        &mut self,
        nu: usize,
        nv: usize,
        f: impl Fn(f64, f64) -> DVec3,
        info: impl Fn(f64, f64, DVec3) -> VertexInfo,
    ) {
        let base = (self.positions.len() / 3) as u32;
        let push = |b: &mut Self, u: f64, v: f64| {
            let p = f(u, v);
            b.positions.extend([p.x as f32, p.y as f32, p.z as f32]);
            let i = info(u, v, p);
            b.layer.push(i.layer);
            b.extra.push(i.extra);
            b.comb.push(i.comb);
        };
        push(self, 0.0, 0.0);
        for j in 1..nv {
            for i in 0..nu {
                push(self, i as f64 / nu as f64, j as f64 / nv as f64);
            }
        }
        push(self, 0.0, 1.0);
        let north = base;
        let south = base + 1 + ((nv - 1) * nu) as u32;
        let ring = |j: usize, i: usize| base + 1 + ((j - 1) * nu + (i % nu)) as u32;
        let first_face = self.offsets.len() - 1;
        let face = |b: &mut Self, vs: &[u32]| {
            b.indices.extend_from_slice(vs);
            b.offsets.push(b.indices.len() as u32);
        };
        for i in 0..nu {
            face(self, &[north, ring(1, i + 1), ring(1, i)]);
        }
        for j in 1..nv - 1 {
            for i in 0..nu {
                face(
                    self,
                    &[
                        ring(j, i),
                        ring(j, i + 1),
                        ring(j + 1, i + 1),
                        ring(j + 1, i),
                    ],
                );
            }
        }
        for i in 0..nu {
            face(self, &[south, ring(nv - 1, i), ring(nv - 1, i + 1)]);
        }
        // Signed volume (1/6 Σ over fan triangles of a·(b×c)); flip if inward.
        let p = |v: u32| {
            let k = v as usize * 3;
            DVec3::new(
                self.positions[k] as f64,
                self.positions[k + 1] as f64,
                self.positions[k + 2] as f64,
            )
        };
        let mut vol = 0.0;
        for fi in first_face..self.offsets.len() - 1 {
            let vs = &self.indices[self.offsets[fi] as usize..self.offsets[fi + 1] as usize];
            for k in 1..vs.len() - 1 {
                vol += p(vs[0]).dot(p(vs[k]).cross(p(vs[k + 1])));
            }
        }
        if vol < 0.0 {
            for fi in first_face..self.offsets.len() - 1 {
                self.indices[self.offsets[fi] as usize..self.offsets[fi + 1] as usize].reverse();
            }
        }
    }
}

/// A closed lat-long mesh (for tests and fixtures).
pub fn lat_long_mesh(nu: usize, nv: usize, f: impl Fn(f64, f64) -> DVec3) -> PolyMesh {
    let mut b = Builder::new();
    b.add_part(nu, nv, f, |_, _, _| VertexInfo {
        layer: NONE,
        extra: NONE,
        comb: DVec3::ZERO,
    });
    PolyMesh::new(b.offsets, b.indices, b.positions).expect("lat-long mesh is valid")
}

fn sphere_dir(u: f64, v: f64) -> DVec3 {
    let (th, ph) = (u * TAU, v * PI);
    DVec3::new(ph.sin() * th.sin(), ph.cos(), ph.sin() * th.cos())
}

fn smooth_noise(p: DVec3, phase: &[f64; 6]) -> f64 {
    let a = (p.x * 17.0 + phase[0]).sin() * (p.y * 13.0 + phase[1]).cos();
    let b = (p.y * 23.0 + phase[2]).sin() * (p.z * 19.0 + phase[3]).cos();
    let c = (p.z * 29.0 + phase[4]).sin() * (p.x * 31.0 + phase[5]).cos();
    (a + b + c) / 3.0
}

const HEAD_C: DVec3 = DVec3::new(0.0, 0.95, 0.04);
const HEAD_R: DVec3 = DVec3::new(0.19, 0.165, 0.175);
const BODY_C: DVec3 = DVec3::new(0.0, 0.45, 0.0);
const BODY_R: DVec3 = DVec3::new(0.21, 0.33, 0.19);

fn head_point(d: DVec3) -> DVec3 {
    // Snout: a bump forward and down on the front.
    let snout = 0.085 * (-((d.y + 0.28).powi(2) / 0.05 + d.x * d.x / 0.07)).exp() * d.z.max(0.0);
    // Cheek ruff: wider low on the sides.
    let wide = 1.0 + 0.12 * (-((d.y + 0.1).powi(2) / 0.1)).exp();
    HEAD_C
        + DVec3::new(d.x * HEAD_R.x * wide, d.y * HEAD_R.y, d.z * HEAD_R.z)
        + DVec3::new(0.0, -0.3 * snout, snout)
}

/// Where each eye looks out of the head (unit direction on the head sphere).
fn eye_dir(side: f64) -> DVec3 {
    DVec3::new(0.40 * side, 0.30, 0.866).normalize()
}

/// The eye sockets' angular radius on the head sphere.
const EYE_A: f64 = 0.12;

/// A red panda's face on the head sphere `d` (front +z, up +y). `band`: the
/// angular width of the lid and lash ring, at least ~1.5 vertex spacings of
/// the head grid so that coarse (small-size) demos still have lashes.
///
/// Bare: the eye sockets (an eyeball sits in each, see [`build_scalp`]), the
/// nose at the snout's tip and the mouth below it. Eye scope: lashes on the
/// upper lids, brows above. Face scope: the white muzzle round the nose
/// (whiskers on its sides), white cheek patches under the eyes, the dark
/// chin. The rest is the crown.
fn head_info(d: DVec3, band: f64) -> VertexInfo {
    let side = if d.x >= 0.0 { 1.0 } else { -1.0 };
    let eye = eye_dir(side);
    let a = d.dot(eye).clamp(-1.0, 1.0).acos();
    let mut extra = NONE;
    let nose = d.z > 0.96 && d.y > -0.22 && d.y < -0.04 && d.x.abs() < 0.15;
    let mouth = d.z > 0.78 && (d.y + 0.46).abs() < 0.035 && d.x.abs() < 0.3;
    // The lower lid is bare skin, as the socket (lashes grow on the upper one).
    let lower_lid = a < EYE_A + band && d.y <= eye.y - 0.02;
    let (layer, comb) = if a < EYE_A || lower_lid || nose || mouth {
        (NONE, DVec3::Z) // eyes, lower lids, nose, mouth: bare
    } else if a < EYE_A + band {
        (LASHES, DVec3::new(0.3 * side, 0.7, 1.0))
    } else if a > EYE_A + 0.01 + band && a < EYE_A + 0.13 + band && d.y - eye.y > 0.07 {
        (BROWS, DVec3::new(0.6 * side, 1.0, 0.2))
    } else if d.z > 0.72 && d.y < 0.02 && d.y > -0.62 {
        if d.z < 0.9 && d.y > -0.36 && d.y < -0.06 && d.x.abs() > 0.26 {
            extra = WHISKERS;
        }
        (MUZZLE, DVec3::new(0.3 * d.x, -0.6, 1.0))
    } else if d.y < -0.55 && d.z > 0.1 {
        (CHIN, DVec3::new(0.0, -1.0, 0.3))
    } else if d.x.abs() > 0.42 && d.z > 0.2 && d.y > -0.55 && d.y < eye.y - 0.12 {
        // The white patches under the eyes, towards the jaw.
        (CHEEKS, DVec3::new(side, -0.5, 0.3))
    } else if a < EYE_A + 0.4 && d.z > 0.3 {
        // Round the eyes the crown leans up, out and back, clear of them.
        (CROWN, DVec3::new(0.4 * side, 0.6, -1.0))
    } else {
        (CROWN, DVec3::new(0.15 * d.x, 0.1, -1.0))
    };
    VertexInfo { layer, extra, comb }
}

/// Ear: a flattened spindle along `axis`, thin along `front`.
fn ear_point(base: DVec3, axis: DVec3, width: DVec3, front: DVec3, u: f64, v: f64) -> DVec3 {
    let s = 1.0 - 1.15 * v; // tip at v = 0, base below the head surface
    let th = u * TAU;
    let env = (PI * v).sin().powf(0.7);
    let rw = 0.07 * env * (1.0 - 0.35 * (1.0 - v));
    let rt = 0.016 * env + 0.004 * (PI * v).sin();
    base + axis * (0.15 * s) + width * (rw * th.cos()) + front * (rt * th.sin())
}

fn tail_spine(s: f64) -> (DVec3, DVec3) {
    let p = DVec3::new(0.06 * (PI * s).sin(), 0.2 + 0.32 * s * s, -0.12 - 0.5 * s);
    let d = DVec3::new(0.06 * PI * (PI * s).cos(), 0.64 * s, -0.5).normalize();
    (p, d)
}

/// Builds the scalp and per-vertex layer assignment.
fn build_scalp(q: f64) -> Builder {
    let r = |n: f64, min: usize| ((n * q).round() as usize).max(min);
    let mut b = Builder::new();
    // Head.
    let head_nv = r(72.0, 10);
    let band = (1.6 * PI / head_nv as f64).max(0.04);
    b.add_part(
        r(112.0, 16),
        head_nv,
        |u, v| head_point(sphere_dir(u, v)),
        move |u, v, _| head_info(sphere_dir(u, v), band),
    );
    // Eyeballs: dark, bare, set into the sockets so they bulge a little
    // through the bare patch (the lids and lashes ring them).
    for side in [-1.0f64, 1.0] {
        let centre = head_point(eye_dir(side)) - eye_dir(side) * 0.012;
        let radius = 0.026;
        b.add_part(
            r(24.0, 8),
            r(16.0, 6),
            move |u, v| centre + sphere_dir(u, v) * radius,
            |_u, _v, _p| VertexInfo {
                layer: NONE,
                extra: NONE,
                comb: DVec3::Z,
            },
        );
    }
    // Ears.
    for side in [-1.0f64, 1.0] {
        let axis = DVec3::new(0.55 * side, 1.0, -0.15).normalize();
        let front = DVec3::new(0.0, 0.1, 1.0).normalize();
        let width = axis.cross(front).normalize();
        let front = width.cross(axis).normalize() * if side > 0.0 { -1.0 } else { 1.0 };
        let front = if front.z < 0.0 { -front } else { front };
        let base = HEAD_C + DVec3::new(0.13 * side, 0.1, -0.02);
        b.add_part(
            r(40.0, 10),
            r(28.0, 8),
            move |u, v| ear_point(base, axis, width, front, u, v),
            move |u, _v, _p| {
                let layer = if (u * TAU).sin() >= 0.0 {
                    EAR_FRONT
                } else {
                    EAR_BACK
                };
                VertexInfo {
                    layer,
                    extra: NONE,
                    comb: axis,
                }
            },
        );
    }
    // Body.
    b.add_part(
        r(96.0, 16),
        r(72.0, 10),
        |u, v| {
            let d = sphere_dir(u, v);
            let pear = 1.0 + 0.15 * (-d.y).max(0.0);
            BODY_C + DVec3::new(d.x * BODY_R.x * pear, d.y * BODY_R.y, d.z * BODY_R.z * pear)
        },
        |u, v, _| {
            let d = sphere_dir(u, v);
            if d.z > 0.35 && d.y < 0.55 {
                VertexInfo {
                    layer: BELLY,
                    extra: NONE,
                    comb: DVec3::new(0.0, -1.0, 0.2),
                }
            } else {
                VertexInfo {
                    layer: BACK,
                    extra: NONE,
                    comb: DVec3::new(0.2 * d.x, -1.0, -0.5),
                }
            }
        },
    );
    // Tail.
    b.add_part(
        r(56.0, 10),
        r(48.0, 10),
        |u, v| {
            let s = v;
            let (p, d) = tail_spine(s);
            let n1 = d.cross(DVec3::X).normalize();
            let n2 = d.cross(n1).normalize();
            let rad = 0.075 * (0.75 + 0.45 * (PI * s * 0.85).sin()) * (PI * v).sin().powf(0.45);
            let th = u * TAU;
            p + (n1 * th.cos() + n2 * th.sin()) * rad
        },
        |_u, v, _| {
            let (_, d) = tail_spine(v);
            let ring = ((v * 9.0).floor() as i64) % 2 == 0;
            VertexInfo {
                layer: if ring { TAIL_LIGHT } else { TAIL_DARK },
                extra: NONE,
                comb: d,
            }
        },
    );
    b
}

/// Generates the demo groom.
/// A demo groom of `size` (a fraction of the full one, default seed) for tests.
#[cfg(test)]
pub(crate) fn small(size: f64) -> Groom {
    generate(
        &DemoParams {
            size,
            ..DemoParams::default()
        },
        &mut crate::progress::NoProgress,
    )
    .expect("the demo groom")
}

pub fn generate(params: &DemoParams, progress: &mut dyn Progress) -> Result<Groom, GroomError> {
    check_range(
        "size",
        params.size,
        1e-4,
        1.0,
        "a fraction of the full demo in (0, 1]",
    )?;
    if !(2..=256).contains(&params.points_per_guide) {
        return Err(GroomError::InvalidParameter {
            name: "points_per_guide",
            value: params.points_per_guide as f64,
            expected: "2 to 256 points per guide",
        });
    }
    progress.report("building scalp", 0.0);
    let q = params.size.sqrt().clamp(0.3, 1.0);
    let b = build_scalp(q);
    let nv = b.layer.len();
    let (layer_of, extra_of, comb_of) = (b.layer.clone(), b.extra.clone(), b.comb.clone());
    let scalp = PolyMesh::new(b.offsets, b.indices, b.positions)?;
    progress.report("building scalp", 0.15);

    let mut rng = Rng::new(params.seed);
    let phase: [f64; 6] = std::array::from_fn(|_| rng.range(0.0, TAU));
    let areas: Vec<f64> = (0..scalp.triangles().len())
        .map(|t| scalp.triangle_area(t))
        .collect();

    // Density maps: the layer's region with a gentle noise.
    let densities: Vec<Vec<f32>> = (0..STYLES.len())
        .map(|l| {
            (0..nv)
                .map(|v| {
                    if layer_of[v] == l || extra_of[v] == l {
                        let n = smooth_noise(scalp.position(v as u32), &phase);
                        (0.8 + 0.2 * n) as f32
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect();
    let region_weight: Vec<f64> = densities
        .iter()
        .zip(&STYLES)
        .map(|(d, s)| {
            let w: f64 = scalp
                .triangles()
                .iter()
                .enumerate()
                .map(|(t, tri)| {
                    areas[t] * tri.iter().map(|&v| d[v as usize] as f64).sum::<f64>() / 3.0
                })
                .sum();
            w * s.guide_density
        })
        .collect();

    // Guide counts: largest-remainder split of the total, at least 3 per layer.
    let total = ((FULL_SIM_GUIDES as f64 * params.size).round() as usize).max(3 * STYLES.len());
    let wsum: f64 = region_weight.iter().sum();
    let mut counts: Vec<usize> = region_weight
        .iter()
        .map(|w| ((w / wsum) * total as f64).floor() as usize)
        .collect();
    let mut order: Vec<usize> = (0..STYLES.len()).collect();
    order.sort_by(|&a, &b| {
        let fa = (region_weight[a] / wsum) * total as f64 - counts[a] as f64;
        let fb = (region_weight[b] / wsum) * total as f64 - counts[b] as f64;
        fb.total_cmp(&fa).then(a.cmp(&b))
    });
    let short = total - counts.iter().sum::<usize>();
    for &l in order.iter().take(short) {
        counts[l] += 1;
    }
    for c in counts.iter_mut() {
        *c = (*c).max(3);
    }

    let ppg = params.points_per_guide as usize;
    let mut layers = Vec::with_capacity(STYLES.len());
    for (li, st) in STYLES.iter().enumerate() {
        progress.report(
            "growing sim guides",
            0.15 + 0.8 * li as f32 / STYLES.len() as f32,
        );
        let n = counts[li];
        let w = region_weight[li] / st.guide_density;
        // Oversample, then take the first n by random key (a uniform subset).
        if !(w > 0.0) {
            return Err(GroomError::InvalidParameter {
                name: "size",
                value: params.size,
                expected: "a size whose scalp resolves every layer's region",
            });
        }
        let mut scale = 1.2 * n as f64 / w + 1.0;
        let roots = loop {
            let mut r = scatter_layer(
                &scalp,
                &areas,
                &densities[li],
                scale,
                params.seed,
                1000 + li as u64,
            );
            r.sort_unstable_by_key(|r| r.key);
            if r.len() >= n {
                break r;
            }
            scale *= 2.0;
        };
        let roots = &roots[..n];
        let mut bindings = RootBindings::default();
        let mut points = Vec::with_capacity(n * ppg * 3);
        let mut curves: Vec<Vec<DVec3>> = Vec::with_capacity(n);
        for (gi, r) in roots.iter().enumerate() {
            let t = r.triangle as usize;
            let (u, v) = (r.u as f64, r.v as f64);
            let x = scalp.triangle_point(t, u, v);
            let nrm = scalp.triangle_normal(t, u, v);
            let tri = scalp.triangles()[t];
            let comb = comb_of[tri[0] as usize] * (1.0 - u - v)
                + comb_of[tri[1] as usize] * u
                + comb_of[tri[2] as usize] * v;
            let mut g = Rng::new(hash3(params.seed, li as u64, gi as u64));
            curves.push(grow(st, x, nrm, comb, ppg, &mut g, li == WHISKERS));
            bindings.triangle.push(r.triangle);
            bindings.uv.extend([r.u, r.v]);
            bindings.distance.push(0.0);
        }
        if st.clump > 0.0 && n > 4 {
            clump(&mut curves, st.clump, params.seed ^ li as u64);
        }
        for c in &curves {
            for p in c {
                points.extend([p.x as f32, p.y as f32, p.z as f32]);
            }
        }
        let curves = CurveSet::uniform(ppg as u32, points).map_err(|error| GroomError::Curves {
            layer: st.name.to_string(),
            error,
        })?;
        layers.push(Layer {
            name: st.name.to_string(),
            scope: st.scope,
            role: Role::Sim,
            curves,
            roots: bindings,
            density: densities[li].clone(),
            render_density: st.render_density,
            color: st.color,
            tip_color: None,
        });
    }
    progress.report("growing sim guides", 1.0);
    Groom::new(scalp, layers)
}

/// Grows one guide from root `x` with surface normal `n`.
fn grow(
    st: &LayerStyle,
    x: DVec3,
    n: DVec3,
    comb: DVec3,
    points: usize,
    rng: &mut Rng,
    stiff: bool,
) -> Vec<DVec3> {
    let mut t0 = comb - n * comb.dot(n);
    if t0.length_squared() < 1e-12 {
        t0 = n.any_orthonormal_vector();
    }
    let t0 = t0.normalize();
    // Jitter the comb direction about the normal.
    let jitter = rng.range(-0.25, 0.25);
    let side0 = n.cross(t0);
    let t0 = (t0 * jitter.cos() + side0 * jitter.sin()).normalize();
    let lift = (st.lift_deg + rng.range(-8.0, 8.0)).to_radians();
    let dir0 = (t0 * lift.cos() + n * lift.sin()).normalize();
    let length = st.length * rng.range(0.8, 1.2);
    let segs = (points - 1) as f64;
    let seg = length / segs;
    let side = dir0.cross(n).normalize_or(n.any_orthonormal_vector());
    let up = side.cross(dir0).normalize_or(n);
    let phase = rng.range(0.0, TAU);
    let curl = st.curl * length * rng.range(0.7, 1.3);
    let droop = if stiff { st.droop * 0.5 } else { st.droop };
    let mut out = Vec::with_capacity(points);
    let mut p = x;
    out.push(p);
    for j in 0..points - 1 {
        let s = (j as f64 + 0.5) / segs;
        let d = (dir0 + DVec3::NEG_Y * (droop * s * 1.5) + t0 * (st.lay * s)).normalize();
        p += d * seg;
        out.push(p);
    }
    if curl > 0.0 {
        for (j, q) in out.iter_mut().enumerate() {
            let s = j as f64 / segs;
            let a = TAU * st.curl_turns * s + phase;
            let off = (side * (a.cos() - phase.cos()) + up * (a.sin() - phase.sin()))
                * (curl * s.min(1.0));
            *q += off;
        }
    }
    out
}

/// Pulls each guide's tip towards the nearest clump centre.
fn clump(curves: &mut [Vec<DVec3>], strength: f64, seed: u64) {
    let n = curves.len();
    let centres: Vec<usize> = (0..n)
        .filter(|&i| unit_f64(hash3(seed, i as u64, 77)) < 0.12)
        .collect();
    if centres.is_empty() {
        return;
    }
    let index = GuideIndex::new(centres.iter().map(|&c| curves[c][0]).collect());
    let originals: Vec<Vec<DVec3>> = centres.iter().map(|&c| curves[c].clone()).collect();
    for (i, curve) in curves.iter_mut().enumerate() {
        if centres.binary_search(&i).is_ok() {
            continue;
        }
        let b = index.bind(curve[0]);
        let c = &originals[b.guides[0] as usize];
        let m = curve.len() - 1;
        for (j, p) in curve.iter_mut().enumerate().skip(1) {
            let s = j as f64 / m as f64;
            let w = strength * s * s;
            *p = p.lerp(c[j], w);
        }
    }
}

impl Groom {
    /// For each scalp vertex, the layer with the largest density there
    /// (`u16::MAX` where no layer grows): the scalp's region map.
    pub fn dominant_layer_per_vertex(&self) -> Vec<u16> {
        (0..self.scalp.vertex_count())
            .map(|v| {
                let mut best = (0.0f32, u16::MAX);
                for (l, layer) in self.layers.iter().enumerate() {
                    let d = layer.density[v]
                        * if layer.render_density < 0.1 {
                            0.01
                        } else {
                            1.0
                        };
                    if d > best.0 {
                        best = (d, l as u16);
                    }
                }
                best.1
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::closest::ClosestPoint;
    use crate::progress::NoProgress;
    use std::collections::HashSet;

    #[test]
    fn full_size_demo_matches_the_production_shape() {
        let mut stages = Vec::new();
        let mut last = -1.0f32;
        let mut monotone = true;
        let mut rec = |s: &str, f: f32| {
            monotone &= f >= last;
            last = f;
            stages.push(s.to_string());
        };
        let g = generate(&DemoParams::default(), &mut rec).unwrap();
        assert!(monotone, "progress went backwards");
        assert_eq!(last, 1.0);
        assert_eq!(g.sim_guide_count(), FULL_SIM_GUIDES);
        assert!(g.layers.len() >= 12);
        let scopes: HashSet<Scope> = g.layers.iter().map(|l| l.scope).collect();
        assert_eq!(scopes.len(), 4, "all four scopes");
        for l in &g.layers {
            assert_eq!(l.curves.max_points(), 32, "{}", l.name);
            assert!(l.curves.len() >= 3, "{}", l.name);
        }
        let c = g.scalp.face_degree_counts();
        assert!(
            c.quads as f64 > 0.9 * g.scalp.face_count() as f64,
            "quad-dominant: {c:?}"
        );
        let v = g.scalp.vertex_count();
        assert!((15_000..=25_000).contains(&v), "{v} vertices");
        assert_eq!(
            g.scalp.face_components().1,
            7,
            "head, two eyeballs, two ears, body, tail"
        );
    }

    #[test]
    fn same_seed_same_groom_and_seed_matters() {
        let p = DemoParams {
            size: 0.02,
            ..DemoParams::default()
        };
        let a = generate(&p, &mut NoProgress).unwrap();
        let b = generate(&p, &mut NoProgress).unwrap();
        for (la, lb) in a.layers.iter().zip(&b.layers) {
            assert_eq!(la.curves, lb.curves);
        }
        let c = generate(&DemoParams { seed: 1, ..p }, &mut NoProgress).unwrap();
        assert_ne!(a.layers[0].curves, c.layers[0].curves);
    }

    #[test]
    fn roots_lie_on_the_scalp_and_hairs_grow_outward() {
        let g = generate(
            &DemoParams {
                size: 0.05,
                ..DemoParams::default()
            },
            &mut NoProgress,
        )
        .unwrap();
        let cp = ClosestPoint::new(&g.scalp);
        for l in &g.layers {
            let rebound = RootBindings::bind(&cp, &l.curves);
            assert!(
                rebound.report().max_distance < 1e-6,
                "{}: {:?}",
                l.name,
                rebound.report()
            );
            for c in 0..l.curves.len() {
                let t = l.roots.triangle[c] as usize;
                let n = g.scalp.triangle_normal(
                    t,
                    l.roots.uv[2 * c] as f64,
                    l.roots.uv[2 * c + 1] as f64,
                );
                let first = l.curves.point(c, 1) - l.curves.point(c, 0);
                assert!(
                    first.normalize().dot(n) > 0.0,
                    "{} guide {c} grows into the scalp",
                    l.name
                );
            }
        }
    }

    #[test]
    fn bad_parameters_are_named() {
        let e = generate(
            &DemoParams {
                size: f64::NAN,
                ..DemoParams::default()
            },
            &mut NoProgress,
        )
        .unwrap_err();
        assert!(e.to_string().contains("'size'"), "{e}");
        let e = generate(
            &DemoParams {
                points_per_guide: 1,
                ..DemoParams::default()
            },
            &mut NoProgress,
        )
        .unwrap_err();
        assert!(e.to_string().contains("points_per_guide"), "{e}");
        assert!(generate(
            &DemoParams {
                size: 2.0,
                ..DemoParams::default()
            },
            &mut NoProgress
        )
        .is_err());
    }

    #[test]
    fn every_layer_has_a_density_region_and_the_ears_are_two_sided() {
        let g = generate(
            &DemoParams {
                size: 0.02,
                ..DemoParams::default()
            },
            &mut NoProgress,
        )
        .unwrap();
        let dom = g.dominant_layer_per_vertex();
        for (l, layer) in g.layers.iter().enumerate() {
            assert!(layer.density.iter().any(|&d| d > 0.0), "{}", layer.name);
            if layer.name != "whiskers" {
                assert!(dom.contains(&(l as u16)), "{}", layer.name);
            }
        }
        assert!(dom.contains(&u16::MAX), "bare eyes, nose and mouth");
    }
}

#[cfg(test)]
mod size_tests {
    use super::*;
    use crate::progress::NoProgress;

    #[test]
    fn every_size_resolves_every_layer() {
        for size in [
            1e-4, 0.001, 0.01, 0.02, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0,
        ] {
            let g = generate(
                &DemoParams {
                    size,
                    ..DemoParams::default()
                },
                &mut NoProgress,
            )
            .unwrap_or_else(|e| panic!("size {size}: {e}"));
            assert!(g.layers.iter().all(|l| l.curves.len() >= 3), "size {size}");
        }
    }
}
