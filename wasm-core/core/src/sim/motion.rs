//! Keyframed scalp motions for the demo creature: a head turn, a nod, a
//! shake and a jump, as rigid transforms of the head (head, eye and face
//! scopes) about a neck pivot and of the whole body. Keys are eased with a
//! cubic (C¹) so roots, and the strands pinned to them, see no velocity jumps.

use glam::{Quat, Vec3A};

use crate::groom::Scope;
use crate::sim::RootFrame;

/// The named motions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MotionKind {
    Still,
    HeadTurn,
    Nod,
    Shake,
    Jump,
}

impl MotionKind {
    pub const ALL: [MotionKind; 5] = [
        Self::Still,
        Self::HeadTurn,
        Self::Nod,
        Self::Shake,
        Self::Jump,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Self::Still => "still",
            Self::HeadTurn => "head-turn",
            Self::Nod => "nod",
            Self::Shake => "shake",
            Self::Jump => "jump",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == s)
    }

    /// Length of the motion in seconds.
    pub fn duration(self) -> f32 {
        match self {
            Self::Still => 1.0,
            Self::HeadTurn => 3.0,
            Self::Nod => 2.0,
            Self::Shake => 2.0,
            Self::Jump => 2.0,
        }
    }
}

/// A rigid transform: rotate about `pivot`, then translate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rigid {
    pub rotation: Quat,
    pub pivot: Vec3A,
    pub translation: Vec3A,
}

impl Rigid {
    pub const IDENTITY: Rigid = Rigid {
        rotation: Quat::IDENTITY,
        pivot: Vec3A::ZERO,
        translation: Vec3A::ZERO,
    };

    /// Exactly no motion.
    pub fn is_identity(&self) -> bool {
        self.rotation == Quat::IDENTITY && self.translation == Vec3A::ZERO
    }

    pub fn apply(&self, p: Vec3A) -> Vec3A {
        self.rotation * (p - self.pivot) + self.pivot + self.translation
    }

    /// `self` after `inner` (inner first).
    pub fn then(&self, inner: &Rigid) -> Rigid {
        // p ↦ self(inner(p)); as rotation about self.pivot plus a translation.
        let rotation = self.rotation * inner.rotation;
        let origin = self.apply(inner.apply(self.pivot));
        Rigid {
            rotation,
            pivot: self.pivot,
            translation: origin - self.pivot,
        }
    }
}

/// Piecewise cubic (smoothstep-eased) interpolation of `(time, value)` keys.
fn keyed(keys: &[(f32, f32)], t: f32) -> f32 {
    if t <= keys[0].0 {
        return keys[0].1;
    }
    for w in keys.windows(2) {
        let ((t0, v0), (t1, v1)) = (w[0], w[1]);
        if t <= t1 {
            let s = (t - t0) / (t1 - t0);
            return v0 + (v1 - v0) * s * s * (3.0 - 2.0 * s);
        }
    }
    keys[keys.len() - 1].1
}

/// The head and body transforms of a motion at `t` seconds (clamped to the motion).
pub fn sample(kind: MotionKind, neck: Vec3A, t: f32) -> (Rigid, Rigid) {
    let t = t.clamp(0.0, kind.duration());
    let deg = |d: f32| d.to_radians();
    let (yaw, pitch, lift) = match kind {
        MotionKind::Still => (0.0, 0.0, 0.0),
        MotionKind::HeadTurn => (
            keyed(
                &[
                    (0.0, 0.0),
                    (0.8, 45.0),
                    (1.6, 45.0),
                    (2.4, -30.0),
                    (3.0, 0.0),
                ],
                t,
            ),
            0.0,
            0.0,
        ),
        MotionKind::Nod => (
            0.0,
            keyed(
                &[
                    (0.0, 0.0),
                    (0.5, 25.0),
                    (1.0, -10.0),
                    (1.5, 20.0),
                    (2.0, 0.0),
                ],
                t,
            ),
            0.0,
        ),
        MotionKind::Shake => {
            // Three quick shakes, eased in and out.
            let env = keyed(&[(0.0, 0.0), (0.3, 1.0), (1.6, 1.0), (2.0, 0.0)], t);
            (
                env * 25.0 * (t * std::f32::consts::TAU * 1.5).sin(),
                0.0,
                0.0,
            )
        }
        MotionKind::Jump => (
            0.0,
            keyed(
                &[
                    (0.0, 0.0),
                    (0.4, 10.0),
                    (0.6, -15.0),
                    (1.2, 5.0),
                    (1.5, 8.0),
                    (2.0, 0.0),
                ],
                t,
            ),
            keyed(
                &[
                    (0.0, 0.0),
                    (0.4, -0.06),
                    (0.55, 0.0),
                    (0.95, 0.3),
                    (1.35, 0.0),
                    (1.5, -0.05),
                    (2.0, 0.0),
                ],
                t,
            ),
        ),
    };
    let head = Rigid {
        rotation: Quat::from_rotation_y(deg(yaw)) * Quat::from_rotation_x(deg(pitch)),
        pivot: neck,
        translation: Vec3A::ZERO,
    };
    let body = Rigid {
        rotation: Quat::IDENTITY,
        pivot: neck,
        translation: Vec3A::new(0.0, lift, 0.0),
    };
    (body.then(&head), body)
}

/// Which transform a scope follows.
pub fn follows_head(scope: Scope) -> bool {
    !matches!(scope, Scope::Body)
}

/// Root frames of strands with rest roots `roots` (xyz per curve) under `t`.
pub fn root_frames(t: &Rigid, roots: &[f32]) -> Vec<RootFrame> {
    roots
        .chunks_exact(3)
        .map(|r| RootFrame {
            position: t.apply(Vec3A::new(r[0], r[1], r[2])).into(),
            rotation: t.rotation,
        })
        .collect()
}
