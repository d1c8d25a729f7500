//! The minimal-arc rotation: the rotation taking one unit vector to another
//! about their common normal, which the hair style mover (UpRef frames), the
//! kernel baselines, the render-hair blend and the frame operators share.
//!
//! Two precisions, one rule each: the exact `f64` form the core computes
//! with, and in [`shader`] the `f32` form the viewport's render-hair shader
//! evaluates (`rotMinArc` / `rotCapped` in `RenderHairMaterial.ts`, with its
//! cut-off near 180°), which the CPU pick scene must reproduce to pick what
//! is drawn.

use glam::{DMat3, DVec3};

/// The most a render hair turns a guide's shape (towards its own root
/// normal): beyond it the surface folds between them (a lid's rim, an ear),
/// and a full turn would swing the hair out of its guides' reach. A hair
/// point is then within `reach + 2 sin(MAX_TURN_DEG / 2) × length` of the
/// same blend of its guides' own points.
pub const MAX_TURN_DEG: f64 = 30.0;

/// The minimal rotation taking unit `a` to unit `b`, applied to `x`
/// (exactly `x` when `a = b`; at 180° a deterministic turn about an axis ⟂ `a`).
#[inline]
pub fn rotate_min_arc(a: DVec3, b: DVec3, x: DVec3) -> DVec3 {
    let v = a.cross(b);
    let c = a.dot(b);
    if c <= -1.0 + 1e-12 {
        // 180°: rotate about a deterministic axis ⟂ a.
        let axis = if a.x.abs() > 0.9 {
            a.cross(DVec3::Y)
        } else {
            a.cross(DVec3::X)
        }
        .normalize();
        return 2.0 * axis.dot(x) * axis - x;
    }
    x * c + v.cross(x) + v * (v.dot(x) / (1.0 + c))
}

/// [`rotate_min_arc`] as a matrix (its columns are the turned axes; exactly
/// `I` when `a = b`).
pub fn min_arc_matrix(a: DVec3, b: DVec3) -> DMat3 {
    if a == b {
        return DMat3::IDENTITY;
    }
    DMat3::from_cols(
        rotate_min_arc(a, b, DVec3::X),
        rotate_min_arc(a, b, DVec3::Y),
        rotate_min_arc(a, b, DVec3::Z),
    )
}

/// [`rotate_min_arc`] from `a` towards `b`, by at most [`MAX_TURN_DEG`]
/// (the viewport's shader does the same, [`shader::capped_matrix`]).
#[inline]
pub fn rotate_capped(a: DVec3, b: DVec3, x: DVec3) -> DVec3 {
    let (cap_cos, cap_sin) = (
        MAX_TURN_DEG.to_radians().cos(),
        MAX_TURN_DEG.to_radians().sin(),
    );
    let c = a.dot(b);
    if c >= cap_cos {
        return rotate_min_arc(a, b, x);
    }
    let u = (b - a * c)
        .try_normalize()
        .unwrap_or_else(|| a.any_orthonormal_vector());
    rotate_min_arc(a, a * cap_cos + u * cap_sin, x)
}

/// The render-hair shader's rule in `f32`, as the pick scene reproduces it.
pub mod shader {
    use glam::{Mat3, Vec3};

    /// The shader's minimal rotation taking unit `a` to unit `b`, applied to
    /// `x` (`rotMinArc`, including its cut-off: within ~0.8° of 180° it
    /// leaves `x` as it is).
    #[inline]
    pub fn rot_min_arc(a: Vec3, b: Vec3, x: Vec3) -> Vec3 {
        let v = a.cross(b);
        let c = a.dot(b);
        if c < -0.9999 {
            return x;
        }
        x * c + v.cross(x) + v * (v.dot(x) / (1.0 + c))
    }

    /// [`rot_min_arc`] as a matrix (its columns are the turned axes).
    #[inline]
    pub fn min_arc_matrix(a: Vec3, b: Vec3) -> Mat3 {
        Mat3::from_cols(
            rot_min_arc(a, b, Vec3::X),
            rot_min_arc(a, b, Vec3::Y),
            rot_min_arc(a, b, Vec3::Z),
        )
    }

    /// cos and sin of the most a hair turns a guide's shape ([`super::MAX_TURN_DEG`]).
    pub fn turn_cap() -> (f32, f32) {
        let c = super::MAX_TURN_DEG.to_radians();
        (c.cos() as f32, c.sin() as f32)
    }

    /// The shader's `rotCapped` as a matrix: the minimal rotation from `a`
    /// towards `b`, by at most the cap.
    #[inline]
    pub fn capped_matrix(a: Vec3, b: Vec3) -> Mat3 {
        let (cc, cs) = turn_cap();
        let c = a.dot(b);
        if c >= cc {
            return min_arc_matrix(a, b);
        }
        let u = b - a * c;
        let l = u.length();
        let u = if l > 1e-6 {
            u / l
        } else {
            a.cross(if a.x.abs() > 0.9 { Vec3::Y } else { Vec3::X })
                .normalize()
        };
        min_arc_matrix(a, a * cc + u * cs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;
    use glam::Vec3;

    fn unit(r: &mut Rng) -> DVec3 {
        DVec3::new(r.normal(), r.normal(), r.normal()).normalize()
    }

    #[test]
    fn min_arc_rotation_maps_a_to_b_and_keeps_lengths() {
        let mut r = Rng::new(5);
        for _ in 0..100 {
            let (a, b) = (unit(&mut r), unit(&mut r));
            let x = DVec3::new(r.normal(), r.normal(), r.normal());
            assert!((rotate_min_arc(a, b, a) - b).length() < 1e-12);
            assert!((rotate_min_arc(a, b, x).length() - x.length()).abs() < 1e-12);
            // The axis a × b is left where it is (the turn is about it).
            let axis = a.cross(b);
            assert!((rotate_min_arc(a, b, axis) - axis).length() < 1e-12);
            // The matrix is the same rotation, and orthonormal with det 1.
            let m = min_arc_matrix(a, b);
            assert!((m * x - rotate_min_arc(a, b, x)).length() < 1e-12);
            assert!((m.determinant() - 1.0).abs() < 1e-12);
            assert!((m.transpose() * m - DMat3::IDENTITY)
                .to_cols_array()
                .iter()
                .all(|e| e.abs() < 1e-12));
        }
        let a = DVec3::Z;
        assert!((rotate_min_arc(a, -a, a) + a).length() < 1e-12);
        assert_eq!(rotate_min_arc(a, a, DVec3::X), DVec3::X);
        assert_eq!(min_arc_matrix(a, a), DMat3::IDENTITY);
    }

    #[test]
    fn the_capped_turn_stops_at_the_cap_towards_b() {
        let mut r = Rng::new(9);
        let cap = MAX_TURN_DEG.to_radians();
        for _ in 0..200 {
            let (a, b) = (unit(&mut r), unit(&mut r));
            let t = rotate_capped(a, b, a);
            let turned = a.dot(t).clamp(-1.0, 1.0).acos();
            let wanted = a.dot(b).clamp(-1.0, 1.0).acos();
            assert!(
                (turned - wanted.min(cap)).abs() < 1e-9,
                "{turned} vs {wanted}"
            );
            // Towards b: in the plane of a and b, on b's side.
            assert!(t.dot(a.cross(b)).abs() < 1e-9 && t.dot(b) >= a.dot(b) - 1e-12);
        }
    }

    #[test]
    fn the_shaders_f32_rule_agrees_with_the_exact_one_away_from_its_cut_off() {
        let mut r = Rng::new(13);
        for _ in 0..500 {
            let (a, b) = (unit(&mut r), unit(&mut r));
            let x = DVec3::new(r.normal(), r.normal(), r.normal());
            let (af, bf, xf) = (a.as_vec3(), b.as_vec3(), x.as_vec3());
            let scale = 1.0 + x.length();
            if a.dot(b) > -0.999 {
                let d =
                    (shader::rot_min_arc(af, bf, xf).as_dvec3() - rotate_min_arc(a, b, x)).length();
                assert!(d < 2e-5 * scale, "min arc: {d}");
            }
            let d = (shader::capped_matrix(af, bf) * xf).as_dvec3() - rotate_capped(a, b, x);
            assert!(d.length() < 2e-5 * scale, "capped: {}", d.length());
        }
        // The cut-off: at 180° the shader leaves x alone.
        assert_eq!(shader::rot_min_arc(Vec3::Z, -Vec3::Z, Vec3::X), Vec3::X);
    }
}
