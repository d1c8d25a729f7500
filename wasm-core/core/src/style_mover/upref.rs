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
    /// `R = F_b F_aᵀ` with `F_x = [x̂, û_x, x̂ × û_x]` (the UpRef rotation when
    /// the twist weight is 1): no trigonometry.
    LookAt {
        a: [DVec3; 3],
        b: [DVec3; 3],
        s: f64,
    },
    /// The general UpRef rotation (twist faded near the normal).
    Matrix { r: DMat3, s: f64 },
}

impl SegXf {
    #[inline]
    pub(super) fn apply(&self, e: DVec3) -> DVec3 {
        match self {
            SegXf::Identity => e,
            SegXf::LookAt { a, b, s } => {
                (b[0] * a[0].dot(e) + b[1] * a[1].dot(e) + b[2] * a[2].dot(e)) * *s
            }
            SegXf::Matrix { r, s } => (*r * e) * *s,
        }
    }
}

/// The look-at frame `[x̂, û, x̂ × û]` of a unit segment direction (up = local z).
#[inline]
pub(super) fn look_at(x: DVec3) -> Option<[DVec3; 3]> {
    let u = DVec3::Z - x * x.z;
    let su = u.length();
    if su < 20f64.to_radians().sin() {
        return None;
    }
    let u = u / su;
    Some([x, u, x.cross(u)])
}

/// [`upref_rotation`] as a [`SegXf`] with scale `s`.
pub(super) fn upref_xf(a: DVec3, b: DVec3, s: f64) -> SegXf {
    match (look_at(a), look_at(b)) {
        (Some(fa), Some(fb)) => SegXf::LookAt { a: fa, b: fb, s },
        _ => SegXf::Matrix {
            r: upref_rotation(a, b),
            s,
        },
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
