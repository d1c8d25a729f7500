//! Kernel interpolation from style guides to sim roots: the baseline the
//! hair style mover replaced (talk §3; algorithms.md §6.3, KB1–KB3).
//! Each sim root binds to its K = 4 nearest style roots of the same layer
//! (rest pose) with Wendland C2 weights over the (K+1)-th distance.

use crate::kernel_interpolation::{GuideIndex, KernelBinding};
use glam::DVec3;

/// Which kernel baseline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KernelVariant {
    /// KB1: world-space blend of root-relative deltas.
    WorldDelta,
    /// KB2: each delta rotated by `Q(n_g → n_r)`; `gate` multiplies weights
    /// by `max(0, n_r·n_g)` (and renormalises).
    RotatedDelta { gate: bool },
    /// KB3: shape replacement (Blender's behaviour); loses the sim guide's detail.
    Shape,
}

/// Kernel bindings of a layer's sim roots to its style roots.
#[derive(Clone, Debug)]
pub struct KernelWeights {
    pub bindings: Vec<KernelBinding>,
}

impl KernelWeights {
    pub fn new(sim_roots: &[DVec3], style_roots: Vec<DVec3>) -> Self {
        let index = GuideIndex::new(style_roots);
        Self {
            bindings: sim_roots.iter().map(|&x| index.bind(x)).collect(),
        }
    }
}
