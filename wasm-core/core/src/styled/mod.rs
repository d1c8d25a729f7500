//! What a sculpting session edits, as one value each: a groom with its
//! style-guide sets and its file's animation ([`StyledGroom`]), and a hair
//! style mover over it with the sim guides it applies to and its output
//! ([`GroomMover`]). The wasm bindings hold one of each and only convert;
//! the logic (which buffers a brush step refreshes, what "at rest" means in
//! post-simulation mode) lives here and is tested natively.

mod memo;
#[cfg(test)]
mod memo_tests;
mod mover;
#[cfg(test)]
pub(crate) mod tests;

pub use memo::{WeightsMemo, MEMO_BUDGET};
pub use mover::{Buffers, GroomMover};

use std::sync::Arc;

use crate::brush::{Brush, ScreenView, SculptStep};
use crate::error::GroomError;
use crate::floor::LazyFloor;
use crate::groom::Groom;
use crate::interpolation::SurfaceWeights;
use crate::io::document::GroomAnimation;
use crate::progress::Progress;
use crate::share::Share;
use crate::split::LayerSplit;
use crate::style_mover::{weights_of, weights_share, Method, MoverOptions, StyleMover};

/// One part of a regenerate ([`StyledGroom::regenerate_share`]), by layer:
/// the new style guides of the layers the part owns, and their weights.
#[derive(Clone, Debug)]
pub struct RegenerateShare {
    pub style: Vec<Option<Vec<u32>>>,
    pub weights: Vec<Option<SurfaceWeights>>,
}

/// A groom, the style guides chosen on each layer (sim-guide indices, sorted),
/// and its file's animation (empty when still).
#[derive(Clone, Debug)]
pub struct StyledGroom {
    pub groom: Groom,
    style_guides: Vec<Vec<u32>>,
    pub animation: GroomAnimation,
    /// The scalp's floor, shared by every mover made here (and by the
    /// grooms a split makes, which keep the scalp); built when first needed.
    floor: Arc<LazyFloor>,
    /// The surface weights movers made here solved, for when a set comes
    /// back (shared with the grooms a split makes, as the floor is).
    memo: Arc<WeightsMemo>,
}

impl StyledGroom {
    /// A groom with no style guides yet and no animation.
    pub fn new(groom: Groom) -> Self {
        let n = groom.layers.len();
        Self {
            floor: Arc::new(LazyFloor::for_groom(&groom)),
            memo: Arc::default(),
            groom,
            style_guides: vec![Vec::new(); n],
            animation: GroomAnimation::default(),
        }
    }

    /// A groom as a file gave it: its style guides (one list per layer; any
    /// missing are empty) and its animation.
    pub fn with(groom: Groom, mut style_guides: Vec<Vec<u32>>, animation: GroomAnimation) -> Self {
        style_guides.resize(groom.layers.len(), Vec::new());
        Self {
            floor: Arc::new(LazyFloor::for_groom(&groom)),
            memo: Arc::default(),
            groom,
            style_guides,
            animation,
        }
    }

    /// Every layer's style guides.
    pub fn style_sets(&self) -> &[Vec<u32>] {
        &self.style_guides
    }

    /// Layer `layer`'s style guides (sim-guide indices, sorted).
    pub fn style_guides(&self, layer: usize) -> Result<&[u32], GroomError> {
        self.groom.layer(layer)?;
        Ok(&self.style_guides[layer])
    }

    /// Layer `layer`'s style guides at rest as a new mover holds them (xyz,
    /// [`crate::style_mover::rest_style_points`]): what a viewer draws
    /// before the mover is set up. Empty for a layer that is not a sim layer.
    pub fn rest_style_points(&self, layer: usize) -> Result<Vec<f32>, GroomError> {
        let l = self.groom.layer(layer)?;
        let set = &self.style_guides[layer];
        if l.role != crate::groom::Role::Sim || l.curves.is_empty() || set.is_empty() {
            return Ok(Vec::new());
        }
        Ok(crate::style_mover::rest_style_points(&l.curves, set)
            .iter()
            .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32])
            .collect())
    }

    /// Picks style guides by k-means at `percent` of each sim layer's sim
    /// guides ([`crate::style_guides::select_style_guides`]).
    pub fn select_style_guides(&mut self, percent: f64, seed: u64) -> Result<(), GroomError> {
        self.style_guides = crate::style_guides::select_style_guides(&self.groom, percent, seed)?;
        Ok(())
    }

    /// Sets layer `layer`'s style guides without a mover (e.g. to restore a
    /// saved session; build the mover afterwards). Returns them sorted and
    /// deduplicated.
    pub fn set_style_guides(
        &mut self,
        layer: usize,
        indices: &[u32],
    ) -> Result<Vec<u32>, GroomError> {
        let n = self.groom.layer(layer)?.curves.len();
        if let Some(&s) = indices.iter().find(|&&s| s as usize >= n) {
            return Err(GroomError::NoSuchCurve {
                what: "sim guide",
                index: s as usize,
                layer,
                count: n,
            });
        }
        let mut v = indices.to_vec();
        v.sort_unstable();
        v.dedup();
        self.style_guides[layer].clone_from(&v);
        Ok(v)
    }

    /// Prefactors the hair style mover for the current style guides.
    pub fn mover(
        &self,
        options: MoverOptions,
        progress: &mut dyn Progress,
    ) -> Result<GroomMover, GroomError> {
        self.mover_with(options, Vec::new(), progress)
    }

    /// [`Self::mover`] with some layers' surface weights made already, by
    /// [`Self::weights_share`] in other workers (see [`StyleMover::with_weights`]).
    pub fn mover_with(
        &self,
        options: MoverOptions,
        given: Vec<Option<SurfaceWeights>>,
        progress: &mut dyn Progress,
    ) -> Result<GroomMover, GroomError> {
        if self.style_guides.iter().all(|s| s.is_empty()) {
            return Err(GroomError::NoStyleGuides);
        }
        let mut given = given;
        given.resize(self.groom.layers.len(), None);
        // Layers solved before for the same set take those weights; the
        // others, once solved (or given), are kept for next time.
        let mut remembered = vec![false; given.len()];
        if options.method == Method::Mover {
            for (l, w) in given.iter_mut().enumerate() {
                if w.is_none() {
                    *w = self.memo.get(
                        &self.groom,
                        l,
                        options.max_influences,
                        &self.style_guides[l],
                    );
                    remembered[l] = w.is_some();
                }
            }
        }
        let mover = StyleMover::with_weights(
            &self.groom,
            &self.style_guides,
            options,
            self.floor.clone(),
            given,
            progress,
        )?;
        for (l, &r) in remembered.iter().enumerate() {
            if !r {
                self.remember(&mover, l);
            }
        }
        Ok(GroomMover::new(&self.groom, mover))
    }

    /// Keeps `mover`'s surface weights of layer `l` in the memo.
    fn remember(&self, mover: &StyleMover, l: usize) {
        if let Some(w) = mover.layer_surface_weights(l) {
            self.memo
                .keep(&self.groom, l, mover.options.max_influences, &w);
        }
    }

    /// The memo of surface weights this groom's movers share.
    pub fn memo(&self) -> &WeightsMemo {
        &self.memo
    }

    /// [`Self::mover`] reusing what `from` (a mover of this groom, of any
    /// method and mode) solved: each layer whose style guides and influence
    /// cap are the same takes `from`'s surface weights instead of its Poisson
    /// solves (the same bits); the others are set up here. A switch between
    /// pre- and post-simulation, or back to the mover from a kernel baseline
    /// that kept it, costs no solve.
    pub fn mover_from(
        &self,
        options: MoverOptions,
        from: &GroomMover,
        progress: &mut dyn Progress,
    ) -> Result<GroomMover, GroomError> {
        let same_cap = from.mover.options.max_influences == options.max_influences;
        let given = from
            .mover
            .surface_weights()
            .into_iter()
            .zip(&self.style_guides)
            .map(|(w, set)| w.filter(|w| same_cap && w.style == *set))
            .collect();
        self.mover_with(options, given, progress)
    }

    /// Part `share` of the mover's set-up for the current style guides: the
    /// surface weights of the layers that part owns ([`weights_share`]).
    pub fn weights_share(
        &self,
        options: &MoverOptions,
        share: Share,
        progress: &mut dyn Progress,
    ) -> Result<Vec<Option<SurfaceWeights>>, GroomError> {
        weights_share(&self.groom, &self.style_guides, options, share, progress)
    }

    /// Part `share` of a regenerate at `percent` % (the app's worker pool),
    /// without changing this groom's style guides: the style guides k-means
    /// picks on the layers [`crate::style_guides::selection_owners`] gives
    /// it, and their mover's surface weights (none for a kernel baseline).
    /// Each is the same bits as the whole regenerate makes for that layer, so
    /// the style guides set from every part and [`Self::mover_with`] on the
    /// parts' weights make the mover one worker would.
    pub fn regenerate_share(
        &self,
        percent: f64,
        seed: u64,
        options: &MoverOptions,
        share: Share,
        progress: &mut dyn Progress,
    ) -> Result<RegenerateShare, GroomError> {
        let style =
            crate::style_guides::select_style_guides_share(&self.groom, percent, seed, share)?;
        // A set solved before here (a regenerate to an earlier choice) is not solved again.
        let cap = options.max_influences;
        let mut known: Vec<Option<SurfaceWeights>> = style
            .iter()
            .enumerate()
            .map(|(l, s)| {
                let s = s.as_deref().filter(|_| options.method == Method::Mover)?;
                self.memo.get(&self.groom, l, cap, s)
            })
            .collect();
        let sets: Vec<Option<&[u32]>> = style
            .iter()
            .zip(&known)
            .map(|(s, k)| s.as_deref().filter(|_| k.is_none()))
            .collect();
        let mut weights = weights_of(&self.groom, &sets, options, progress)?;
        for (l, w) in weights.iter_mut().enumerate() {
            match known[l].take() {
                Some(k) => *w = Some(k),
                None => {
                    if let Some(w) = w {
                        self.memo.keep(&self.groom, l, cap, w);
                    }
                }
            }
        }
        Ok(RegenerateShare { style, weights })
    }

    /// Manual add/remove: sets layer `layer`'s style guides and updates
    /// `mover` for that layer only, keeping the sculpts of style guides that
    /// stay. Returns the layer's new style-guide list.
    pub fn set_layer_style_guides(
        &mut self,
        mover: &mut GroomMover,
        layer: usize,
        indices: &[u32],
    ) -> Result<Vec<u32>, GroomError> {
        let mut style = indices.to_vec();
        style.sort_unstable();
        style.dedup();
        let options = &mover.mover.options;
        let known = (options.method == Method::Mover)
            .then(|| {
                self.memo
                    .get(&self.groom, layer, options.max_influences, &style)
            })
            .flatten();
        let remembered = known.is_some();
        let set = mover.set_style_guides(&self.groom, layer, style, known)?;
        if !remembered {
            self.remember(&mover.mover, layer);
        }
        self.style_guides[layer].clone_from(&set);
        Ok(set)
    }

    /// One brush step on style guides `guides` (indices into the layer's
    /// style guides) of `layer`: stores the new sculpts in `mover` and moves
    /// the sim guides they affect.
    pub fn brush_step(
        &self,
        mover: &mut GroomMover,
        layer: usize,
        guides: &[u32],
        view: &ScreenView,
        brush: &Brush,
    ) -> Result<SculptStep, GroomError> {
        let step = mover
            .mover
            .brush_step(&self.groom, layer, guides, view, brush)?;
        mover.apply_rows(layer, &step.rows)?;
        Ok(step)
    }

    /// The groom with `curves` of sim layer `layer` moved to a new layer
    /// `name` right after it; its style guides and animation follow.
    pub fn split_layer(
        &self,
        layer: usize,
        curves: &[u32],
        name: &str,
    ) -> Result<(StyledGroom, LayerSplit), GroomError> {
        let (groom, split) = self.groom.split_layer(layer, curves, name)?;
        let offsets = self.groom.layers[layer].curves.offsets();
        let styled = StyledGroom {
            style_guides: split.split_lists(&self.style_guides),
            animation: self.animation.split(&split, offsets),
            floor: self.floor.clone(),
            memo: self.memo.clone(),
            groom,
        };
        Ok((styled, split))
    }
}
