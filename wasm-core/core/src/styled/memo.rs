//! The surface weights a groom's movers solved (the Poisson solves, ~97 %
//! of a mover's set-up), kept for when the same style-guide set comes back:
//! an undo or redo of a regenerate, of a method or mode switch, of a manual
//! add or remove, a shot's own set chosen again. A layer's weights depend on
//! the scalp, the layer's root bindings, its style guides and the influence
//! cap only, so an entry is used only where all four are the same (compared
//! exactly, not hashed). The memo holds at most [`MEMO_BUDGET`] bytes,
//! dropping the entries used longest ago first.

use std::sync::Mutex;

use crate::groom::Groom;
use crate::interpolation::SurfaceWeights;

/// The most bytes of weights (and the root bindings they are checked by) a
/// memo keeps by default: about five sets of a 12,000-sim-guide groom.
pub const MEMO_BUDGET: usize = 64 << 20;

/// Weights by layer, shared by the grooms a layer split makes (their entries
/// are checked by the layer's roots, so a layer that moved index still finds
/// its own, and another layer none).
pub struct WeightsMemo {
    inner: Mutex<Inner>,
}

impl Default for WeightsMemo {
    fn default() -> Self {
        Self::with_budget(MEMO_BUDGET)
    }
}

struct Inner {
    /// The most bytes kept.
    budget: usize,
    /// Lookups answered, for tests and reports.
    hits: usize,
    /// The scalp every entry was made over (positions, then fan triangles).
    scalp: (Vec<f32>, Vec<[u32; 3]>),
    entries: Vec<Entry>,
    /// Counts uses, for the least recently used.
    clock: u64,
}

struct Entry {
    /// The layer's root bindings the weights were solved for.
    triangle: Vec<u32>,
    uv: Vec<f32>,
    cap: usize,
    weights: SurfaceWeights,
    bytes: usize,
    used: u64,
}

impl Entry {
    fn is_for(&self, groom: &Groom, layer: usize, cap: usize, style: &[u32]) -> bool {
        let roots = &groom.layers[layer].roots;
        self.cap == cap
            && self.weights.style == style
            && self.triangle == roots.triangle
            && self.uv == roots.uv
    }
}

/// Bytes `w` holds, with the bindings it is checked by.
fn size_of(w: &SurfaceWeights, roots: usize) -> usize {
    let inf = &w.influences;
    4 * (inf.offsets.len() + inf.style.len() + w.style.len())
        + 8 * inf.w.len()
        + 16 * inf.omega.len()
        + w.identity.len()
        + 12 * roots
}

impl WeightsMemo {
    /// A memo that keeps at most `budget` bytes.
    pub fn with_budget(budget: usize) -> Self {
        Self {
            inner: Mutex::new(Inner {
                budget,
                hits: 0,
                scalp: (Vec::new(), Vec::new()),
                entries: Vec::new(),
                clock: 0,
            }),
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Inner> {
        self.inner.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The weights of `groom`'s layer `layer` for `style` (sorted, as a
    /// mover holds them) and cap `cap`, where kept.
    pub fn get(
        &self,
        groom: &Groom,
        layer: usize,
        cap: usize,
        style: &[u32],
    ) -> Option<SurfaceWeights> {
        let mut inner = self.lock();
        if layer >= groom.layers.len() || !inner.over(groom) {
            return None;
        }
        inner.clock += 1;
        let now = inner.clock;
        let e = inner
            .entries
            .iter_mut()
            .find(|e| e.is_for(groom, layer, cap, style))?;
        e.used = now;
        let w = e.weights.clone();
        inner.hits += 1;
        Some(w)
    }

    /// Keeps `weights` (solved for `groom`'s layer `layer` with cap `cap`),
    /// dropping the least recently used entries past the budget. A groom
    /// over another scalp than the entries' replaces them all.
    pub fn keep(&self, groom: &Groom, layer: usize, cap: usize, weights: &SurfaceWeights) {
        let mut inner = self.lock();
        let Some(l) = groom.layers.get(layer) else {
            return;
        };
        if !inner.over(groom) {
            inner.entries.clear();
            inner.scalp = (
                groom.scalp.positions().to_vec(),
                groom.scalp.triangles().to_vec(),
            );
        }
        inner.clock += 1;
        let now = inner.clock;
        if let Some(e) = inner
            .entries
            .iter_mut()
            .find(|e| e.is_for(groom, layer, cap, &weights.style))
        {
            e.used = now;
            return;
        }
        let bytes = size_of(weights, l.roots.triangle.len());
        if bytes > inner.budget {
            return;
        }
        while inner.bytes() + bytes > inner.budget {
            let Some(old) = (0..inner.entries.len()).min_by_key(|&i| inner.entries[i].used) else {
                break;
            };
            inner.entries.swap_remove(old);
        }
        inner.entries.push(Entry {
            triangle: l.roots.triangle.clone(),
            uv: l.roots.uv.clone(),
            cap,
            weights: weights.clone(),
            bytes,
            used: now,
        });
    }

    /// The bytes kept, and how many layers' weights.
    pub fn held(&self) -> (usize, usize) {
        let inner = self.lock();
        (inner.bytes(), inner.entries.len())
    }

    /// How many lookups found their weights.
    pub fn hits(&self) -> usize {
        self.lock().hits
    }

    /// Forgets every entry (their memory; the next set-up of any set
    /// solves). The hits counted stay.
    pub fn clear(&self) {
        self.lock().entries = Vec::new();
    }
}

impl Inner {
    /// Whether the entries were made over `groom`'s scalp.
    fn over(&self, groom: &Groom) -> bool {
        self.scalp.0 == groom.scalp.positions() && self.scalp.1 == groom.scalp.triangles()
    }

    fn bytes(&self) -> usize {
        self.entries.iter().map(|e| e.bytes).sum()
    }
}

impl std::fmt::Debug for WeightsMemo {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (bytes, layers) = self.held();
        f.debug_struct("WeightsMemo")
            .field("bytes", &bytes)
            .field("layers", &layers)
            .finish()
    }
}
