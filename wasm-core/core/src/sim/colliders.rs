//! Collision shapes in world space (spheres and capsules), their per-step
//! precomputation, and the shapes fitted inside a character's roots.
use super::strand::V3;
use glam::{Quat, Vec3A};
use wide::f32x4;

/// A collision shape in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Collider {
    Sphere {
        center: [f32; 3],
        radius: f32,
    },
    Capsule {
        a: [f32; 3],
        b: [f32; 3],
        radius: f32,
    },
}

impl Collider {
    /// Signed distance from `p` to the surface (negative inside) and the outward normal.
    pub fn distance(&self, p: Vec3A) -> (f32, Vec3A) {
        let (c, r) = match *self {
            Collider::Sphere { center, radius } => (Vec3A::from(center), radius),
            Collider::Capsule { a, b, radius } => {
                let (a, b) = (Vec3A::from(a), Vec3A::from(b));
                let ab = b - a;
                let t =
                    ((p - a).dot(ab) / ab.length_squared().max(f32::MIN_POSITIVE)).clamp(0.0, 1.0);
                (a + ab * t, radius)
            }
        };
        let d = p - c;
        let len = d.length();
        let n = if len > 0.0 { d / len } else { Vec3A::Y };
        (len - r, n)
    }

    /// The same shape moved by a rigid transform (rotation about `pivot`, then translation).
    pub fn transformed(&self, rotation: Quat, pivot: [f32; 3], translation: [f32; 3]) -> Collider {
        let (pv, t) = (Vec3A::from(pivot), Vec3A::from(translation));
        let f = |x: [f32; 3]| -> [f32; 3] { (rotation * (Vec3A::from(x) - pv) + pv + t).into() };
        match *self {
            Collider::Sphere { center, radius } => Collider::Sphere {
                center: f(center),
                radius,
            },
            Collider::Capsule { a, b, radius } => Collider::Capsule {
                a: f(a),
                b: f(b),
                radius,
            },
        }
    }
}

/// A collider with what its distance test needs precomputed.
pub(super) struct Prepared {
    pub(super) sphere: bool,
    pub(super) a: V3,
    pub(super) ab: V3,
    pub(super) inv_ab2: f32x4,
    pub(super) reach: f32x4,
}

impl Prepared {
    pub(super) fn new(c: &Collider, margin: f32) -> Self {
        let (a, b, r) = match *c {
            Collider::Sphere { center, radius } => {
                (Vec3A::from(center), Vec3A::from(center), radius)
            }
            Collider::Capsule { a, b, radius } => (Vec3A::from(a), Vec3A::from(b), radius),
        };
        let ab = b - a;
        let l2 = ab.length_squared();
        Prepared {
            sphere: l2 == 0.0,
            a: V3::splat(a),
            ab: V3::splat(ab),
            inv_ab2: f32x4::splat(if l2 > 0.0 { 1.0 / l2 } else { 0.0 }),
            reach: f32x4::splat(r + margin),
        }
    }

    /// The nearest point of the collider's core (the sphere's centre, the capsule's axis) to `p`.
    #[inline(always)]
    pub(super) fn core_point(&self, p: V3) -> V3 {
        if self.sphere {
            self.a
        } else {
            let t = (p.sub(self.a).dot(self.ab) * self.inv_ab2)
                .max(f32x4::ZERO)
                .min(f32x4::ONE);
            self.a.add(self.ab.scale(t))
        }
    }

    /// Moves the lanes of `p` closer than the margin to the surface out to it while keeping
    /// them at `len` from `parent`: the nearest point of the circle where the sphere of
    /// radius `len` about the parent meets the collider's reach (about the core point
    /// nearest `p`; exact for a sphere, and for a capsule wherever that core point holds).
    /// A parent inside the reach lowers it to the parent's own distance. Returns (lanes
    /// moved, lanes where no such circle exists — the parent on the core, or a segment
    /// longer than the circle's diameter — which were pushed straight out, their length off).
    #[inline(always)]
    pub(super) fn push_out_at_length(&self, p: &mut V3, parent: V3, len: f32x4) -> (f32x4, f32x4) {
        let c = self.core_point(*p);
        let d = p.sub(c);
        let d2 = d.dot(d);
        if !d2.simd_lt(self.reach * self.reach).any() {
            return (f32x4::ZERO, f32x4::ZERO);
        }
        let u = parent.sub(c);
        let du2 = u.dot(u);
        let du = du2.sqrt();
        // A parent within the reach (a root on the margin, a point the root's plane holds):
        // the child is kept no deeper than the parent, never pulled in.
        let r = self.reach.min(du);
        let inside = d2.simd_lt(r * r);
        if !inside.any() {
            return (inside, inside);
        }
        let tiny = f32x4::splat(1e-12);
        let inv_du = f32x4::ONE / du.max(tiny);
        let uh = u.scale(inv_du);
        // The circle's plane lies `a` from the core point along `uh`; its radius is `h`.
        let a = (du2 + r * r - len * len) * f32x4::splat(0.5) * inv_du;
        let h2 = r * r - a * a;
        let w = d.sub(uh.scale(d.dot(uh)));
        let wl = w.dot(w).sqrt();
        let ok = h2.simd_gt(f32x4::ZERO) & wl.simd_gt(tiny);
        let on_circle = c
            .add(uh.scale(a))
            .add(w.scale(h2.max(f32x4::ZERO).sqrt() / wl.max(tiny)));
        let exact = inside & ok;
        let mut straight = *p;
        let fell_back = inside & !ok;
        if fell_back.any() {
            self.push_out(&mut straight);
        }
        *p = V3::select(exact, on_circle, V3::select(fell_back, straight, *p));
        (inside, fell_back)
    }

    /// Moves the lanes of `p` that are closer than `margin` to the surface out to it; returns
    /// the mask of lanes moved (no square root when none is).
    #[inline(always)]
    pub(super) fn push_out(&self, p: &mut V3) -> f32x4 {
        let d = p.sub(self.core_point(*p));
        let l2 = d.dot(d);
        let inside = l2.simd_lt(self.reach * self.reach);
        if !inside.any() {
            return inside;
        }
        let l = l2.sqrt();
        // A point exactly on the axis goes out along +y.
        let safe = l.simd_gt(f32x4::ZERO);
        let inv = safe.bitselect(f32x4::ONE / l, f32x4::ZERO);
        let n = V3 {
            x: d.x * inv,
            y: safe.bitselect(d.y * inv, f32x4::ONE),
            z: d.z * inv,
        };
        *p = V3::select(inside, p.add(n.scale(self.reach - l)), *p);
        inside
    }
}

/// A sphere inside a cloud of surface points: at their centroid, with the
/// radius of the `fraction` quantile of their distances (0.5: the median).
pub fn fit_sphere(points: &[Vec3A], fraction: f32) -> Option<Collider> {
    if points.is_empty() {
        return None;
    }
    let c = points.iter().fold(Vec3A::ZERO, |s, p| s + *p) / points.len() as f32;
    let mut d: Vec<f32> = points.iter().map(|p| p.distance(c)).collect();
    d.sort_by(f32::total_cmp);
    let r = d[((d.len() - 1) as f32 * fraction.clamp(0.0, 1.0)) as usize];
    Some(Collider::Sphere {
        center: c.into(),
        radius: r,
    })
}

/// A capsule inside a cloud of surface points: its axis is their principal
/// direction (power iteration on the covariance), its ends the extent of the
/// points along it less the radius, its radius the `fraction` quantile of
/// their distances from the axis.
pub fn fit_capsule(points: &[Vec3A], fraction: f32) -> Option<Collider> {
    if points.len() < 3 {
        return fit_sphere(points, fraction);
    }
    let n = points.len() as f32;
    let c = points.iter().fold(Vec3A::ZERO, |s, p| s + *p) / n;
    let cov = points.iter().fold(glam::Mat3A::ZERO, |m, p| {
        let d = *p - c;
        m + glam::Mat3A::from_cols(d * d.x, d * d.y, d * d.z)
    });
    let mut axis = Vec3A::new(0.577, 0.577, 0.577);
    for _ in 0..50 {
        axis = (cov * axis).normalize_or(Vec3A::Y);
    }
    let (mut lo, mut hi) = (f32::MAX, f32::MIN);
    let mut radial: Vec<f32> = Vec::with_capacity(points.len());
    for p in points {
        let d = *p - c;
        let t = d.dot(axis);
        lo = lo.min(t);
        hi = hi.max(t);
        radial.push((d - axis * t).length());
    }
    radial.sort_by(f32::total_cmp);
    let r = radial[((radial.len() - 1) as f32 * fraction.clamp(0.0, 1.0)) as usize];
    let (t0, t1) = if hi - lo > 2.0 * r {
        (lo + r, hi - r)
    } else {
        ((lo + hi) / 2.0, (lo + hi) / 2.0)
    };
    Some(Collider::Capsule {
        a: (c + axis * t0).into(),
        b: (c + axis * t1).into(),
        radius: r,
    })
}
