//! Curve geometry the mover encodes through: resampling, matching a sculpt
//! to its rest along the strand, and the UpRef rotation (minimal arc plus
//! the scalp-up twist, faded near the normal; algorithms.md §5.2).
use super::*;
use crate::rotation::min_arc_matrix;

/// Resamples a curve to `n` points uniformly in arc length (no-op when it
/// already has `n` points).
pub fn resample(p: &[DVec3], n: usize) -> Vec<DVec3> {
    if p.len() == n || p.len() < 2 {
        return p.to_vec();
    }
    let mut cum = vec![0.0; p.len()];
    for i in 1..p.len() {
        cum[i] = cum[i - 1] + p[i].distance(p[i - 1]);
    }
    let total = cum[p.len() - 1];
    (0..n)
        .map(|k| {
            let s = total * k as f64 / (n - 1) as f64;
            let j = cum.partition_point(|&c| c <= s).clamp(1, p.len() - 1);
            let t = if cum[j] > cum[j - 1] {
                (s - cum[j - 1]) / (cum[j] - cum[j - 1])
            } else {
                0.0
            };
            p[j - 1].lerp(p[j], t.clamp(0.0, 1.0))
        })
        .collect()
}

/// The sculpt re-parametrised to the rest's spacing: its points at the
/// rest's fractions of arc length (`sculpt` itself when it already has them,
/// bitwise when it is the rest). The mover encodes sculpts through it, so a
/// sculpt that only re-spaces points along the rest curve encodes as the
/// rest, and segment `j` of rest and sculpt is always the same part of the
/// strand, whatever the spacing of the points given.
pub fn along_rest(rest: &[DVec3], sculpt: &[DVec3]) -> Vec<DVec3> {
    let n = rest.len();
    if sculpt == rest || n < 3 || sculpt.len() != n {
        return sculpt.to_vec();
    }
    let cum = |p: &[DVec3]| {
        let mut c = vec![0.0; p.len()];
        for i in 1..p.len() {
            c[i] = c[i - 1] + p[i].distance(p[i - 1]);
        }
        c
    };
    let (cr, cs) = (cum(rest), cum(sculpt));
    let (lr, ls) = (cr[n - 1], cs[n - 1]);
    if !(lr > 0.0) || !(ls > 0.0) {
        return sculpt.to_vec();
    }
    // Already at the rest's fractions (to rounding): keep the points given.
    if (1..n - 1).all(|k| (cs[k] / ls - cr[k] / lr).abs() <= 1e-12) {
        return sculpt.to_vec();
    }
    let mut out = Vec::with_capacity(n);
    out.push(sculpt[0]);
    let mut j = 1;
    for k in 1..n - 1 {
        let target = cr[k] / lr * ls;
        while j < n - 1 && cs[j] < target {
            j += 1;
        }
        let span = cs[j] - cs[j - 1];
        let t = if span > 0.0 {
            ((target - cs[j - 1]) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        out.push(sculpt[j - 1].lerp(sculpt[j], t));
    }
    out.push(sculpt[n - 1]);
    out
}

/// `R = Rot(b̂, c·ψ) · Q(â → b̂)`: minimal arc plus the scalp-up twist
/// (algorithms.md §5.2, "UpRef"); local coordinates, `z` = the root normal.
pub fn upref_rotation(a: DVec3, b: DVec3) -> DMat3 {
    let r0 = min_arc_matrix(a, b);
    let z = DVec3::Z;
    let ua = z - a * z.dot(a);
    let ub = z - b * z.dot(b);
    let (sa, sb) = (ua.length(), ub.length());
    let lo = 5f64.to_radians().sin();
    let hi = 20f64.to_radians().sin();
    let x = ((sa.min(sb) - lo) / (hi - lo)).clamp(0.0, 1.0);
    let c = x * x * (3.0 - 2.0 * x);
    if c == 0.0 {
        return r0;
    }
    let w = r0 * (ua / sa);
    let ubn = ub / sb;
    let psi = b.dot(w.cross(ubn)).atan2(w.dot(ubn));
    axis_angle(b, c * psi) * r0
}

/// A per-segment transform `e ↦ s R e`, in the cheapest exact form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum SegXf {
    /// Rest and sculpt agree: exactly the identity.
    Identity,
    /// `s R = F_b F_aᵀ` of the look-at frames `F_x = [x̂, û_x, x̂ × û_x]`
    /// (the UpRef rotation when the twist weight is 1; [`upref_xf`]), kept
    /// as the two directions `a`, `b` unnormalised, their squared lengths, and three
    /// factors `k` that carry the frames' lengths and `s`: no trigonometry,
    /// two square roots, and 25 operations a segment to apply (building and
    /// applying the frames' nine columns took about 65).
    LookAt {
        a: DVec3,
        qa: f64,
        b: DVec3,
        qb: f64,
        k: [f64; 3],
    },
    /// The general UpRef rotation (twist faded near the normal).
    Matrix { r: DMat3, s: f64 },
}

impl SegXf {
    /// `s R e`. For the look-at form: the components of `e` along `a`,
    /// `u_a = q_a ẑ − a a_z` (`a`'s unnormalised up vector) and
    /// `(a_y, −a_x, 0)` (`x̂ × û` times `√k_a`) are `a·e`,
    /// `q_a e_z − a_z (a·e)` and `a_y e_x − a_x e_y`; scaled by `k` they are
    /// `β₀`, `β₁` and `g`, and `b β₀ + u_b β₁ + (b_y, −b_x, 0) g` is
    /// `b (β₀ − b_z β₁) + (g b_y, −g b_x, q_b β₁)`.
    #[inline]
    pub(super) fn apply(&self, e: DVec3) -> DVec3 {
        match self {
            SegXf::Identity => e,
            SegXf::LookAt { a, qa, b, qb, k } => {
                let a0 = a.dot(e);
                let b0 = k[0] * a0;
                let b1 = k[1] * (*qa * e.z - a.z * a0);
                let g = k[2] * (a.y * e.x - a.x * e.y);
                let w = b0 - b.z * b1;
                DVec3::new(b.x * w + g * b.y, b.y * w - g * b.x, b.z * w + *qb * b1)
            }
            SegXf::Matrix { r, s } => (*r * e) * *s,
        }
    }
}

/// The sine of the angle to the up axis from which the twist weight is 1 (20°).
const LOOK_AT_MIN_SIN: f64 = 0.342_020_143_325_668_7;

/// [`upref_rotation`] between the directions of `a` and `b` (any non-zero
/// lengths) as a [`SegXf`] with scale `s`. Where both directions are at least
/// 20° from the up axis the rotation is `F_b F_aᵀ` of their look-at frames.
/// For `v` with `q = |v|²` and `k = q − v_z²` (`q` times the squared sine of
/// its angle to up), `x̂ = v/√q`, `û = (q ẑ − v v_z)/√(q k)` and
/// `x̂ × û = (v_y, −v_x, 0)/√k`; so the products of the lengths of the
/// unnormalised columns that [`SegXf::apply`] uses are `r₀ = √(q_a q_b)`,
/// `r₁ = √(q_a k_a q_b k_b)` and `√(k_a k_b) = r₀ r₁/(q_a q_b)`, and its
/// factors `s/r₀`, `s/r₁` and `s q_a q_b/(r₀ r₁)` (one division).
pub(super) fn upref_xf(a: DVec3, b: DVec3, s: f64) -> SegXf {
    let (qa, qb) = (a.length_squared(), b.length_squared());
    let (ka, kb) = (qa - a.z * a.z, qb - b.z * b.z);
    let lim = LOOK_AT_MIN_SIN * LOOK_AT_MIN_SIN;
    if ka >= lim * qa && kb >= lim * qb {
        let q = qa * qb;
        let r0 = q.sqrt();
        let r1 = (q * (ka * kb)).sqrt();
        let t = s / (r0 * r1);
        SegXf::LookAt {
            a,
            qa,
            b,
            qb,
            k: [t * r1, t * r0, t * q],
        }
    } else {
        SegXf::Matrix {
            r: upref_rotation(a / qa.sqrt(), b / qb.sqrt()),
            s,
        }
    }
}

/// Rodrigues `I + sin ψ [b]× + (1 − cos ψ)[b]×²`; exactly `I` for `ψ = 0`.
pub(super) fn axis_angle(b: DVec3, psi: f64) -> DMat3 {
    if psi == 0.0 {
        return DMat3::IDENTITY;
    }
    let k = skew(b);
    DMat3::IDENTITY + k * psi.sin() + (k * k) * (1.0 - psi.cos())
}

pub(super) fn skew(v: DVec3) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(0.0, v.z, -v.y),
        DVec3::new(-v.z, 0.0, v.x),
        DVec3::new(v.y, -v.x, 0.0),
    )
}

#[cfg(test)]
mod xf_tests {
    use super::*;
    use crate::rng::Rng;

    /// A direction at `polar` from up (local z), at azimuth `azimuth`, of length `len`.
    fn dir(polar: f64, azimuth: f64, len: f64) -> DVec3 {
        DVec3::new(
            polar.sin() * azimuth.cos(),
            polar.sin() * azimuth.sin(),
            polar.cos(),
        ) * len
    }

    #[test]
    fn the_folded_look_at_form_is_the_upref_rotation_at_any_lengths() {
        let mut rng = Rng::new(7);
        let deg = |d: f64| d.to_radians();
        // Polar angles on and around the 20° switch, near up and down, and anywhere.
        let polar = |rng: &mut Rng, i: usize| match i % 6 {
            0 => deg(20.0),
            1 => deg(160.0),
            2 => deg(20.0) + rng.range(-1e-9, 1e-9),
            3 => rng.range(0.0, deg(20.0)),
            _ => rng.range(0.0, std::f64::consts::PI),
        };
        let (mut look_at, mut matrix) = (0, 0);
        for i in 0..4000 {
            let la = 10f64.powf(rng.range(-5.0, 3.0));
            let lb = la * rng.range(0.2, 5.0);
            let a = dir(polar(&mut rng, i), rng.range(-3.2, 3.2), la);
            let b = dir(polar(&mut rng, i / 6), rng.range(-3.2, 3.2), lb);
            let s = rng.range(0.5, 2.0);
            let xf = upref_xf(a, b, s);
            match xf {
                SegXf::LookAt { .. } => look_at += 1,
                SegXf::Matrix { .. } => matrix += 1,
                SegXf::Identity => unreachable!("never the identity"),
            }
            // The reference's minimal arc loses digits as the directions turn
            // opposite (its axis `a × b` vanishes); the folded form does not.
            let r = upref_rotation(a / la, b / lb);
            let tol = 1e-13 / (1.0 + (a / la).dot(b / lb)).max(1e-6);
            for e in [DVec3::X, DVec3::Y, DVec3::Z, a / la] {
                let (got, want) = (xf.apply(e), r * e * s);
                assert!(
                    (got - want).length() <= tol * s,
                    "a {a}, b {b}, s {s}, e {e}: {got} against {want}"
                );
            }
            // The folded form is a rotation times `s` to rounding, whatever the
            // reference's accuracy (which is looser where it fades the twist).
            let m = DMat3::from_cols(
                xf.apply(DVec3::X) / s,
                xf.apply(DVec3::Y) / s,
                xf.apply(DVec3::Z) / s,
            );
            let dev = (m.transpose() * m - DMat3::IDENTITY)
                .to_cols_array()
                .iter()
                .fold(0f64, |d, x| d.max(x.abs()));
            if matches!(xf, SegXf::LookAt { .. }) {
                assert!(dev <= 1e-14, "{xf:?}: off a rotation by {dev}");
                assert!((m.determinant() - 1.0).abs() <= 1e-14);
            }
            // The direction of `a` goes to that of `b`, scaled by `s`.
            let ab = xf.apply(a / la);
            assert!((ab - b / lb * s).length() <= tol * s);
        }
        assert!(look_at > 1000 && matrix > 1000, "{look_at} / {matrix}");
    }

    #[test]
    fn the_length_channel_is_exp_of_the_mean_log_ratio_to_rounding() {
        let mut rng = Rng::new(11);
        for i in 0..20000 {
            let x = match i % 4 {
                0 => rng.range(-1e-4, 1e-4),
                1 => rng.range(-1e-7, 1e-7),
                2 => (1e-4 - 1e-12) * if i % 8 == 2 { 1.0 } else { -1.0 },
                _ => rng.range(-2.0, 2.0),
            };
            let w = rng.range(0.1, 3.0);
            let got = LayerMover::segment_scale([0.0, 0.0, 0.0, x * w], w);
            let want = (x * w / w).exp();
            assert!(
                (got - want).abs() <= 2.0 * f64::EPSILON * want,
                "x {x}: {got} against {want}"
            );
        }
        assert_eq!(LayerMover::segment_scale([0.0; 4], 1.0), 1.0);
        assert_eq!(LayerMover::segment_scale([0.0, 0.0, 0.0, 0.3], 0.0), 1.0);
    }
}
