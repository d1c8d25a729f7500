//! Emotes: named sculpts that blend like facial-animation sliders, and the
//! keys of a shot that animate their weights.
//!
//! An emote is stored as the sculpted points of the style guides of the set
//! it was made on (what a USD file holds). For blending, each segment of a
//! sculpted style guide is read as a rotation and a scale of its rest
//! segment: the minimal arc from the rest direction to the sculpted one, and
//! the length ratio. Weights blend in log space: per segment the rotation is
//! `exp(Σ wᵢ log Rᵢ)` and the scale `exp(Σ wᵢ ln sᵢ)`, so weight 0 leaves
//! the rest shape, weight 1 gives the emote, and half of a 30° comb is a 15°
//! comb. Rotations and scales are taken relative to the rest segment, so the
//! blend is the same in the root frame as in the world: the mover carries
//! the blended sculpt under any pose (post-simulation mode stores it per
//! segment in the root frame).
//!
//! The exact cases are exact in floating point: a style guide no weighted
//! emote changes keeps its rest points bit for bit, and one changed by a
//! single emote at weight 1 gets that emote's points bit for bit. Emotes on
//! disjoint style guides therefore compose as if applied one after the
//! other.

use glam::{DQuat, DVec3};

use crate::GroomError;

/// How weights go from one key to the next.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Ease {
    /// Straight from one key's weights to the next.
    #[default]
    Linear,
    /// Ease out of the key and into the next (smoothstep): the weights
    /// leave and reach the keys with zero speed.
    Smooth,
}

impl Ease {
    pub fn name(self) -> &'static str {
        match self {
            Ease::Linear => "linear",
            Ease::Smooth => "smooth",
        }
    }
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "linear" => Some(Ease::Linear),
            "smooth" => Some(Ease::Smooth),
            _ => None,
        }
    }
    /// The eased fraction of the way from one key to the next (`t` in [0, 1]).
    pub fn ease(self, t: f64) -> f64 {
        let t = t.clamp(0.0, 1.0);
        match self {
            Ease::Linear => t,
            Ease::Smooth => t * t * (3.0 - 2.0 * t),
        }
    }
}

/// A key of a shot: at `frame`, these emote weights (an emote not named has
/// weight 0 here). `ease` shapes the way to the next key.
#[derive(Clone, Debug, PartialEq)]
pub struct Key {
    pub frame: f64,
    pub weights: Vec<(String, f64)>,
    pub ease: Ease,
}

impl Key {
    /// This key's weight of `emote` (0 where it names none).
    pub fn weight(&self, emote: &str) -> f64 {
        self.weights
            .iter()
            .find(|(n, _)| n == emote)
            .map_or(0.0, |&(_, w)| w)
    }
}

/// Every emote named by any key, in the order first named.
pub fn keyed_emotes(keys: &[Key]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for k in keys {
        for (n, _) in &k.weights {
            if !out.contains(n) {
                out.push(n.clone());
            }
        }
    }
    out
}

/// The emote weights at `frame` from `keys` (sorted by frame, as
/// [`insert_key`] keeps them): a key's weights at its frame exactly, the
/// first key's before it, the last key's after it, and between two keys the
/// way the earlier key's ease says. Every emote any key names is in the
/// result, in [`keyed_emotes`] order.
pub fn weights_at(keys: &[Key], frame: f64) -> Vec<(String, f64)> {
    let names = keyed_emotes(keys);
    let at = |k: &Key| names.iter().map(|n| (n.clone(), k.weight(n))).collect();
    let (Some(first), Some(last)) = (keys.first(), keys.last()) else {
        return Vec::new();
    };
    if frame <= first.frame {
        return at(first);
    }
    if frame >= last.frame {
        return at(last);
    }
    let i = keys.partition_point(|k| k.frame <= frame) - 1;
    let (a, b) = (&keys[i], &keys[i + 1]);
    if frame == a.frame {
        return at(a);
    }
    let t = a.ease.ease((frame - a.frame) / (b.frame - a.frame));
    names
        .iter()
        .map(|n| {
            let (wa, wb) = (a.weight(n), b.weight(n));
            (n.clone(), wa + (wb - wa) * t)
        })
        .collect()
}

/// Sets a key at `frame`: a key already there takes the given weights (the
/// others it holds stay); a new key starts from the weights the keys give
/// at that frame, so nothing else jumps. Keys stay sorted by frame.
pub fn insert_key(keys: &mut Vec<Key>, frame: f64, weights: &[(String, f64)], ease: Option<Ease>) {
    let i = keys.partition_point(|k| k.frame < frame);
    if i == keys.len() || keys[i].frame != frame {
        let start = weights_at(keys, frame);
        let ease = keys.get(i.wrapping_sub(1)).map_or(Ease::Linear, |k| k.ease);
        keys.insert(
            i,
            Key {
                frame,
                weights: start,
                ease,
            },
        );
    }
    let key = &mut keys[i];
    for (n, w) in weights {
        match key.weights.iter_mut().find(|(m, _)| m == n) {
            Some(slot) => slot.1 = *w,
            None => key.weights.push((n.clone(), *w)),
        }
    }
    if let Some(e) = ease {
        key.ease = e;
    }
}

/// The log of the minimal-arc rotation from direction `a` to `b` (a
/// rotation vector: axis × angle; zero when they are parallel; at 180° a
/// deterministic axis ⟂ `a`).
fn min_arc_log(a: DVec3, b: DVec3) -> DVec3 {
    let (a, b) = (a.normalize_or_zero(), b.normalize_or_zero());
    let v = a.cross(b);
    let s = v.length();
    let c = a.dot(b);
    if s <= 1e-300 {
        if c >= 0.0 {
            return DVec3::ZERO;
        }
        return a.any_orthonormal_vector() * std::f64::consts::PI;
    }
    v * (s.atan2(c) / s)
}

/// One emote's part in a blend: its sculpted points of a style guide (the
/// rest's point count) and its weight.
pub type Part<'a> = (&'a [DVec3], f64);

/// The blend of `parts` on a style guide whose rest points are `rest`
/// (see the module documentation for the rule and its exact cases).
/// Points of a part that differ in count from the rest are an error of the
/// caller (resample first); such parts are skipped.
pub fn blend_curve(rest: &[DVec3], parts: &[Part]) -> Vec<DVec3> {
    let active: Vec<&Part> = parts
        .iter()
        .filter(|(p, w)| *w != 0.0 && p.len() == rest.len() && *p != rest)
        .collect();
    match active.as_slice() {
        [] => return rest.to_vec(),
        [(p, w)] if *w == 1.0 => return p.to_vec(),
        _ => {}
    }
    let mut out = Vec::with_capacity(rest.len());
    let Some(&root) = rest.first() else {
        return out;
    };
    out.push(root);
    let mut at = root;
    for j in 1..rest.len() {
        let d0 = rest[j] - rest[j - 1];
        let l0 = d0.length();
        let mut log_r = DVec3::ZERO;
        let mut log_s = 0.0;
        for (p, w) in &active {
            let d = p[j] - p[j - 1];
            log_r += *w * min_arc_log(d0, d);
            let l = d.length();
            if l0 > 0.0 && l > 0.0 {
                log_s += *w * (l / l0).ln();
            }
        }
        let d = DQuat::from_scaled_axis(log_r) * d0 * log_s.exp();
        at += d;
        out.push(at);
    }
    out
}

/// Per segment, the rotation vector and log length ratio of `curve`
/// against `rest` (zero where a length is zero).
fn segment_logs(rest: &[DVec3], curve: &[DVec3], j: usize) -> (DVec3, f64) {
    let (d0, d) = (rest[j] - rest[j - 1], curve[j] - curve[j - 1]);
    let (l0, l) = (d0.length(), d.length());
    let s = if l0 > 0.0 && l > 0.0 {
        (l / l0).ln()
    } else {
        0.0
    };
    (min_arc_log(d0, d), s)
}

/// The correction `c` that, blended at weight 1 with `parts`, gives
/// `target`: per segment, `target`'s rotation vector and log length ratio
/// minus the parts' weighted sum (the inverse of [`blend_curve`] with `c`
/// as one more part; exactly `target` when no part is active). A brush
/// stroke on a blend edits this correction, so moving a slider afterwards
/// keeps the stroke.
pub fn unblend_curve(rest: &[DVec3], target: &[DVec3], parts: &[Part]) -> Vec<DVec3> {
    let active: Vec<&Part> = parts
        .iter()
        .filter(|(p, w)| *w != 0.0 && p.len() == rest.len() && *p != rest)
        .collect();
    if active.is_empty() || target.len() != rest.len() {
        return target.to_vec();
    }
    let mut out = Vec::with_capacity(rest.len());
    let Some(&root) = target.first() else {
        return out;
    };
    out.push(root);
    let mut at = root;
    for j in 1..rest.len() {
        let (mut log_r, mut log_s) = segment_logs(rest, target, j);
        for (p, w) in &active {
            let (r, s) = segment_logs(rest, p, j);
            log_r -= *w * r;
            log_s -= *w * s;
        }
        at += DQuat::from_scaled_axis(log_r) * (rest[j] - rest[j - 1]) * log_s.exp();
        out.push(at);
    }
    out
}

fn to_points(flat: &[f32]) -> Vec<DVec3> {
    flat.chunks_exact(3)
        .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
        .collect()
}

/// Flat arrays for [`blend_flat`] and [`unblend_flat`]: `rest` holds the
/// style guides' points (xyz, `per` points each); `parts` one array like
/// it per weight, concatenated.
fn check_flat(rest: &[f32], per: usize, parts: &[f32], weights: &[f64]) -> Result<(), GroomError> {
    if per < 2 || rest.len() % (3 * per) != 0 {
        return Err(GroomError::LengthMismatch {
            what: "rest points (xyz, the same point count per style guide)",
            expected: 3 * per * (rest.len() / (3 * per.max(1))).max(1),
            got: rest.len(),
        });
    }
    if parts.len() != rest.len() * weights.len() {
        return Err(GroomError::LengthMismatch {
            what: "emote points (one array like the rest per weight)",
            expected: rest.len() * weights.len(),
            got: parts.len(),
        });
    }
    if let Some(w) = weights.iter().find(|w| !w.is_finite()) {
        return Err(GroomError::InvalidParameter {
            name: "emote weight",
            value: *w,
            expected: "a finite number",
        });
    }
    Ok(())
}

fn per_guide(
    rest: &[f32],
    per: usize,
    parts: &[f32],
    weights: &[f64],
    f: impl Fn(&[DVec3], &[Part], usize) -> Vec<DVec3>,
) -> Vec<f32> {
    let n = rest.len();
    let mut out = Vec::with_capacity(n);
    for (g, r) in rest.chunks_exact(3 * per).enumerate() {
        let r = to_points(r);
        let own: Vec<Vec<DVec3>> = (0..weights.len())
            .map(|k| to_points(&parts[k * n + g * 3 * per..k * n + (g + 1) * 3 * per]))
            .collect();
        let p: Vec<Part> = own
            .iter()
            .map(|c| c.as_slice())
            .zip(weights.iter().copied())
            .collect();
        out.extend(
            f(&r, &p, g)
                .iter()
                .flat_map(|q| [q.x as f32, q.y as f32, q.z as f32]),
        );
    }
    out
}

/// [`blend_curve`] over flat arrays of style guides (see `check_flat`);
/// a guide the blend leaves exact keeps its `f32` points bit for bit.
pub fn blend_flat(
    rest: &[f32],
    per: usize,
    parts: &[f32],
    weights: &[f64],
) -> Result<Vec<f32>, GroomError> {
    check_flat(rest, per, parts, weights)?;
    Ok(per_guide(rest, per, parts, weights, |r, p, _| {
        blend_curve(r, p)
    }))
}

/// [`unblend_curve`] over flat arrays; `target` is laid out like `rest`.
pub fn unblend_flat(
    rest: &[f32],
    per: usize,
    target: &[f32],
    parts: &[f32],
    weights: &[f64],
) -> Result<Vec<f32>, GroomError> {
    check_flat(rest, per, parts, weights)?;
    if target.len() != rest.len() {
        return Err(GroomError::LengthMismatch {
            what: "sculpt points (laid out like the rest)",
            expected: rest.len(),
            got: target.len(),
        });
    }
    Ok(per_guide(rest, per, parts, weights, |r, p, g| {
        unblend_curve(r, &to_points(&target[g * 3 * per..(g + 1) * 3 * per]), p)
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(turn_deg: f64, n: usize) -> Vec<DVec3> {
        // A straight strand along +y, each segment turned about z by `turn_deg`.
        let q = DQuat::from_rotation_z(turn_deg.to_radians());
        let mut p = vec![DVec3::new(0.3, 1.0, -0.2)];
        for j in 1..n {
            let d = q * DVec3::new(0.0, 0.1 + 0.01 * j as f64, 0.0);
            p.push(p[j - 1] + d);
        }
        p
    }

    fn angle(a: DVec3, b: DVec3) -> f64 {
        a.angle_between(b).to_degrees()
    }

    #[test]
    fn weight_zero_is_the_rest_and_one_the_emote_bit_for_bit() {
        let rest = curve(0.0, 8);
        let comb = curve(30.0, 8);
        assert_eq!(blend_curve(&rest, &[(&comb, 0.0)]), rest);
        assert_eq!(blend_curve(&rest, &[(&comb, 1.0)]), comb);
        // An emote that leaves this guide at rest does not stop another's exactness.
        assert_eq!(blend_curve(&rest, &[(&comb, 1.0), (&rest, 0.7)]), comb);
        assert_eq!(blend_curve(&rest, &[]), rest);
    }

    #[test]
    fn half_of_a_30_degree_comb_is_a_15_degree_comb() {
        let rest = curve(0.0, 6);
        let comb = curve(30.0, 6);
        let half = blend_curve(&rest, &[(&comb, 0.5)]);
        for j in 1..rest.len() {
            let a = angle(rest[j] - rest[j - 1], half[j] - half[j - 1]);
            assert!((a - 15.0).abs() < 1e-9, "segment {j}: {a}°");
            let l = (half[j] - half[j - 1]).length() / (rest[j] - rest[j - 1]).length();
            assert!((l - 1.0).abs() < 1e-12);
        }
        assert_eq!(half[0], rest[0]);
    }

    #[test]
    fn scales_blend_geometrically_and_rotations_add_about_one_axis() {
        let rest = curve(0.0, 4);
        let long: Vec<DVec3> = rest
            .iter()
            .map(|p| rest[0] + (*p - rest[0]) * 4.0)
            .collect();
        let half = blend_curve(&rest, &[(&long, 0.5)]);
        let l = (half[3] - half[0]).length() / (rest[3] - rest[0]).length();
        assert!((l - 2.0).abs() < 1e-12, "√4 = 2, got {l}");
        // 0.5 × 20° + 0.5 × 40° about the same axis: 30°.
        let (a, b) = (curve(20.0, 4), curve(40.0, 4));
        let mid = blend_curve(&rest, &[(&a, 0.5), (&b, 0.5)]);
        let c = curve(30.0, 4);
        for (x, y) in mid.iter().zip(&c) {
            assert!(x.distance(*y) < 1e-12);
        }
    }

    #[test]
    fn blending_is_rigid_motion_equivariant() {
        let rest = curve(0.0, 7);
        let (a, b) = (curve(25.0, 7), curve(-50.0, 7));
        let m = glam::DAffine3::from_rotation_translation(
            DQuat::from_axis_angle(DVec3::new(1.0, 2.0, -0.5).normalize(), 1.1),
            DVec3::new(3.0, -1.0, 0.5),
        );
        let t = |c: &[DVec3]| c.iter().map(|p| m.transform_point3(*p)).collect::<Vec<_>>();
        let once = t(&blend_curve(&rest, &[(&a, 0.3), (&b, 0.4)]));
        let moved = blend_curve(&t(&rest), &[(&t(&a), 0.3), (&t(&b), 0.4)]);
        for (x, y) in once.iter().zip(&moved) {
            assert!(x.distance(*y) < 1e-12);
        }
    }

    #[test]
    fn a_half_turn_segment_blends_without_nans() {
        let rest = curve(0.0, 3);
        let back: Vec<DVec3> = rest.iter().map(|p| 2.0 * rest[0] - *p).collect();
        let half = blend_curve(&rest, &[(&back, 0.5)]);
        assert!(half.iter().all(|p| p.is_finite()));
        let a = angle(rest[1] - rest[0], half[1] - half[0]);
        assert!((a - 90.0).abs() < 1e-9, "{a}");
    }

    #[test]
    fn unblending_a_blend_gives_back_the_correction() {
        let rest = curve(0.0, 9);
        let (a, b, c) = (curve(25.0, 9), curve(-40.0, 9), curve(12.0, 9));
        // A brush stroke's result on top of a blend of a and b…
        let target = blend_curve(&rest, &[(&c, 1.0), (&a, 0.3), (&b, 0.6)]);
        let got = unblend_curve(&rest, &target, &[(&a, 0.3), (&b, 0.6)]);
        for (x, y) in got.iter().zip(&c) {
            assert!(x.distance(*y) < 1e-12);
        }
        // …and blending the correction again with new weights keeps it.
        let again = blend_curve(&rest, &[(&got, 1.0), (&a, 0.0), (&b, 0.0)]);
        assert_eq!(again, got, "weights 0: the correction alone, bit for bit");
        // Nothing active: the target itself.
        assert_eq!(unblend_curve(&rest, &target, &[(&a, 0.0)]), target);
    }

    #[test]
    fn flat_blends_check_their_arrays_and_keep_exact_guides_bitwise() {
        let flat = |c: &[DVec3]| {
            c.iter()
                .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32])
                .collect::<Vec<f32>>()
        };
        let rest: Vec<f32> = [flat(&curve(0.0, 4)), flat(&curve(5.0, 4))].concat();
        let emote: Vec<f32> = [flat(&curve(30.0, 4)), rest[12..].to_vec()].concat();
        let one = blend_flat(&rest, 4, &emote, &[1.0]).unwrap();
        assert_eq!(one, emote);
        assert_eq!(blend_flat(&rest, 4, &emote, &[0.0]).unwrap(), rest);
        let half = blend_flat(&rest, 4, &emote, &[0.5]).unwrap();
        assert_eq!(&half[12..], &rest[12..], "a guide the emote leaves alone");
        let back = unblend_flat(&rest, 4, &half, &emote, &[0.5]).unwrap();
        assert!(back.iter().zip(&rest).all(|(a, b)| (a - b).abs() < 1e-5));
        assert!(blend_flat(&rest, 4, &emote[..9], &[1.0]).is_err());
        assert!(blend_flat(&rest, 5, &emote, &[1.0]).is_err());
        assert!(blend_flat(&rest, 4, &emote, &[f64::NAN]).is_err());
        assert!(unblend_flat(&rest, 4, &half[..3], &emote, &[0.5]).is_err());
    }

    fn key(frame: f64, w: &[(&str, f64)], ease: Ease) -> Key {
        Key {
            frame,
            weights: w.iter().map(|(n, w)| (n.to_string(), *w)).collect(),
            ease,
        }
    }

    #[test]
    fn keys_give_their_weights_exactly_and_hold_outside() {
        let keys = vec![
            key(10.0, &[("a", 0.25)], Ease::Linear),
            key(20.0, &[("a", 1.0), ("b", 0.5)], Ease::Smooth),
            key(30.0, &[("b", 1.0)], Ease::Linear),
        ];
        let w = |f| weights_at(&keys, f);
        let pair = |a: f64, b: f64| vec![("a".to_string(), a), ("b".to_string(), b)];
        assert_eq!(w(10.0), pair(0.25, 0.0));
        assert_eq!(w(20.0), pair(1.0, 0.5));
        assert_eq!(w(30.0), pair(0.0, 1.0));
        assert_eq!(w(-5.0), pair(0.25, 0.0));
        assert_eq!(w(99.0), pair(0.0, 1.0));
        assert_eq!(w(15.0), pair(0.625, 0.25));
        // Smooth: the midpoint is halfway, the quarter point is eased.
        assert_eq!(w(25.0), pair(0.5, 0.75));
        let q = w(22.5)[1].1;
        assert!((q - (0.5 + 0.5 * 0.15625)).abs() < 1e-15, "{q}");
        assert!(weights_at(&[], 3.0).is_empty());
    }

    #[test]
    fn weights_between_two_keys_are_monotone() {
        for ease in [Ease::Linear, Ease::Smooth] {
            let keys = vec![
                key(1.0, &[("a", 0.1)], ease),
                key(24.0, &[("a", 0.9)], ease),
            ];
            let mut last = f64::NEG_INFINITY;
            for i in 0..=460 {
                let w = weights_at(&keys, 1.0 + 23.0 * i as f64 / 460.0)[0].1;
                assert!(w >= last, "{ease:?} at step {i}");
                last = w;
            }
            assert_eq!(last, 0.9);
        }
    }

    #[test]
    fn a_new_key_starts_from_the_current_weights() {
        let mut keys = Vec::new();
        insert_key(&mut keys, 20.0, &[("a".into(), 1.0)], None);
        insert_key(&mut keys, 0.0, &[("b".into(), 1.0)], Some(Ease::Smooth));
        assert_eq!(keys.len(), 2);
        assert_eq!(keys[0].frame, 0.0);
        // The key at 0 held a = 1 (the only key's weight there) and added b.
        assert_eq!(keys[0].weight("a"), 1.0);
        assert_eq!(keys[0].weight("b"), 1.0);
        assert_eq!(keys[0].ease, Ease::Smooth);
        // Re-keying a frame changes only what it names.
        insert_key(&mut keys, 20.0, &[("b".into(), 0.5)], None);
        assert_eq!(keys[1].weight("a"), 1.0);
        assert_eq!(keys[1].weight("b"), 0.5);
        assert_eq!(keys[1].ease, Ease::Linear);
    }
}
