//! [`GroomMover`]: a [`StyleMover`] with its sim-guide buffers.

use crate::error::GroomError;
use crate::groom::Groom;
use crate::style_mover::{Mode, StyleMover};
use glam::DVec3;

/// A prefactored hair style mover over a groom's sim guides, with per layer
/// the sim guides it applies to (the rest, or a simulated frame) and its
/// output, the moved sim guides the viewport draws.
pub struct GroomMover {
    pub mover: StyleMover,
    offsets: Vec<Vec<u32>>,
    /// The sim guides the sculpt applies to: the rest, or a simulated frame.
    current: Vec<Vec<f32>>,
    /// The moved sim guides (the last result of each row).
    out: Vec<Vec<f32>>,
}

impl GroomMover {
    /// `mover` over `groom` at rest: every layer's output starts as its rest.
    pub fn new(groom: &Groom, mover: StyleMover) -> Self {
        let offsets = groom
            .layers
            .iter()
            .map(|l| l.curves.offsets().to_vec())
            .collect();
        let current: Vec<Vec<f32>> = groom
            .layers
            .iter()
            .map(|l| l.curves.points().to_vec())
            .collect();
        Self {
            mover,
            offsets,
            out: current.clone(),
            current,
        }
    }

    pub fn mode(&self) -> Mode {
        self.mover.options.mode
    }

    fn check_layer(&self, layer: usize) -> Result<(), GroomError> {
        if layer < self.out.len() {
            Ok(())
        } else {
            Err(GroomError::NoSuchLayer {
                index: layer,
                layers: self.out.len(),
            })
        }
    }

    fn check_rows(&self, layer: usize, rows: &[u32]) -> Result<(), GroomError> {
        self.check_layer(layer)?;
        let n = self.offsets[layer].len() - 1;
        match rows.iter().find(|&&r| r as usize >= n) {
            Some(&r) => Err(GroomError::NoSuchCurve {
                what: "sim guide",
                index: r as usize,
                layer,
                count: n,
            }),
            None => Ok(()),
        }
    }

    /// Style guides of a layer (0 for layers without).
    pub fn style_count(&self, layer: usize) -> usize {
        self.mover
            .layers
            .get(layer)
            .and_then(|l| l.as_ref())
            .map_or(0, |l| l.style_count())
    }

    fn check_style(&self, layer: usize, g: usize) -> Result<(), GroomError> {
        let n = self.mover.layer(layer)?.style_count();
        if g < n {
            Ok(())
        } else {
            Err(GroomError::NoSuchCurve {
                what: "style guide",
                index: g,
                layer,
                count: n,
            })
        }
    }

    /// Rest points of style guide `g` of `layer` (xyz).
    pub fn style_rest(&self, layer: usize, g: usize) -> Result<Vec<f32>, GroomError> {
        self.check_style(layer, g)?;
        let l = self.mover.layer(layer)?;
        Ok(l.rest(g)
            .iter()
            .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32])
            .collect())
    }

    /// Current sculpted points of style guides `guides` of `layer`, concatenated.
    pub fn sculpts(&self, layer: usize, guides: &[u32]) -> Result<Vec<f32>, GroomError> {
        let l = self.mover.layer(layer)?;
        let mut out = Vec::with_capacity(guides.len() * 3 * l.points_per_style_guide());
        for &g in guides {
            self.check_style(layer, g as usize)?;
            out.extend(
                l.sculpt(g as usize)
                    .iter()
                    .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32]),
            );
        }
        Ok(out)
    }

    /// The style guides of `layer` as the sim guides `points` (the layer's
    /// layout: a playback frame) have them: each its source sim guide there,
    /// resampled to [`Self::points_per_style_guide`] as the mover takes a
    /// style guide from its source.
    pub fn style_points_on(&self, layer: usize, points: &[f32]) -> Result<Vec<f32>, GroomError> {
        let l = self.mover.layer(layer)?;
        let offsets = &self.offsets[layer];
        let want = 3 * offsets.last().copied().unwrap_or(0) as usize;
        if points.len() != want {
            return Err(GroomError::LengthMismatch {
                what: "sim-guide points of the layer (its curve layout)",
                expected: want,
                got: points.len(),
            });
        }
        let n = l.points_per_style_guide();
        let mut out = Vec::with_capacity(3 * n * l.style_count());
        for s in self.mover.style_set(layer) {
            let (a, b) = (
                offsets[s as usize] as usize,
                offsets[s as usize + 1] as usize,
            );
            let curve: Vec<DVec3> = (a..b)
                .map(|k| {
                    let p = &points[3 * k..3 * k + 3];
                    DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)
                })
                .collect();
            out.extend(
                crate::style_mover::resample(&curve, n)
                    .iter()
                    .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32]),
            );
        }
        Ok(out)
    }

    /// Points per style guide of `layer` (0 without style guides).
    pub fn points_per_style_guide(&self, layer: usize) -> usize {
        self.mover
            .layers
            .get(layer)
            .and_then(|l| l.as_ref())
            .map_or(0, |l| l.points_per_style_guide())
    }

    /// Sim-guide index of each style guide of `layer`.
    pub fn style_sources(&self, layer: usize) -> Vec<u32> {
        self.mover.style_set(layer)
    }

    /// Sculpts every style guide of `layer` as `points` (a moved result in
    /// the layer's layout) has its source sim guide; returns the rows changed.
    pub fn sculpt_from(&mut self, layer: usize, points: &[f32]) -> Result<Vec<u32>, GroomError> {
        self.check_layer(layer)?;
        let offsets = &self.offsets[layer];
        self.mover.layer_mut(layer)?.sculpt_from(offsets, points)
    }

    /// Moves every sim guide of `layer`; returns the moved points.
    pub fn apply(&mut self, layer: usize) -> Result<&[f32], GroomError> {
        self.check_layer(layer)?;
        self.mover.apply(
            layer,
            &self.offsets[layer],
            &self.current[layer],
            &mut self.out[layer],
        )?;
        Ok(&self.out[layer])
    }

    /// Moves only sim guides `rows` of `layer` (the rest keep their last result).
    pub fn apply_rows(&mut self, layer: usize, rows: &[u32]) -> Result<(), GroomError> {
        self.check_rows(layer, rows)?;
        self.mover.apply_rows(
            layer,
            &self.offsets[layer],
            &self.current[layer],
            &mut self.out[layer],
            rows,
        )?;
        Ok(())
    }

    /// Ends a dragged stroke on `layer` ([`crate::style_mover::LayerMover::settle`]):
    /// the sim guides it left off the exact interpolation are refreshed in
    /// full, and those whose interpolation that changed are moved again;
    /// returns these (sorted; empty when none changed).
    pub fn settle(&mut self, layer: usize) -> Result<Vec<u32>, GroomError> {
        self.check_layer(layer)?;
        let Some(lm) = self.mover.layers.get_mut(layer).and_then(|l| l.as_mut()) else {
            return Ok(Vec::new());
        };
        let rows = lm.settle();
        if !rows.is_empty() {
            self.apply_rows(layer, &rows)?;
        }
        Ok(rows)
    }

    /// Back to the rest pose after a playback: the sim guides are `groom`'s
    /// again (post-simulation: the style guides track them) and every layer
    /// is moved.
    pub fn at_rest(&mut self, groom: &Groom) -> Result<(), GroomError> {
        let post = self.mode() == Mode::Post;
        for (li, layer) in groom.layers.iter().enumerate() {
            let Some(cur) = self.current.get_mut(li) else {
                continue;
            };
            cur.clear();
            cur.extend_from_slice(layer.curves.points());
            match self.mover.layers[li].as_mut() {
                Some(lm) => {
                    if post {
                        lm.track(&self.current[li], &self.offsets[li], None)?;
                    }
                    self.mover.apply(
                        li,
                        &self.offsets[li],
                        &self.current[li],
                        &mut self.out[li],
                    )?;
                }
                None => self.out[li].clone_from(&self.current[li]),
            }
        }
        Ok(())
    }

    /// The last moved points of `layer`.
    pub fn moved(&self, layer: usize) -> Result<&[f32], GroomError> {
        self.check_layer(layer)?;
        Ok(&self.out[layer])
    }

    /// Every layer's last moved points.
    pub fn output(&self) -> &[Vec<f32>] {
        &self.out
    }

    /// Last moved points of sim guides `rows` of `layer`, concatenated in
    /// row order (each with the layer's point count for that curve).
    pub fn moved_rows(&self, layer: usize, rows: &[u32]) -> Result<Vec<f32>, GroomError> {
        self.check_rows(layer, rows)?;
        let (off, out) = (&self.offsets[layer], &self.out[layer]);
        let mut v = Vec::new();
        for &r in rows {
            let r = r as usize;
            v.extend_from_slice(&out[3 * off[r] as usize..3 * off[r + 1] as usize]);
        }
        Ok(v)
    }

    /// Resets every sculpt of `layer` to the rest shape.
    pub fn reset_sculpt(&mut self, layer: usize) -> Result<(), GroomError> {
        self.mover.layer_mut(layer)?.reset_sculpt();
        Ok(())
    }

    /// Sets `layer`'s style guides (see [`StyleMover::set_style_guides_with`]:
    /// `given`, the new set's weights where made already); a layer left
    /// without any shows its sim guides as they are.
    pub(super) fn set_style_guides(
        &mut self,
        groom: &Groom,
        layer: usize,
        indices: Vec<u32>,
        given: Option<crate::interpolation::SurfaceWeights>,
    ) -> Result<Vec<u32>, GroomError> {
        let set = self
            .mover
            .set_style_guides_with(groom, layer, indices, given)?;
        if self.mover.layers[layer].is_none() {
            self.out[layer].clone_from(&self.current[layer]);
        }
        Ok(set)
    }

    /// The mover and its buffers borrowed apart (a playback writes a frame
    /// into `current` and styles it into `out`).
    pub fn buffers_mut(&mut self) -> Buffers<'_> {
        Buffers {
            mover: &mut self.mover,
            offsets: &self.offsets,
            current: &mut self.current,
            out: &mut self.out,
        }
    }
}

/// [`GroomMover`]'s parts, borrowed apart.
pub struct Buffers<'a> {
    pub mover: &'a mut StyleMover,
    /// Per layer, the curve offsets of its sim guides.
    pub offsets: &'a [Vec<u32>],
    /// Per layer, the sim guides the sculpt applies to.
    pub current: &'a mut [Vec<f32>],
    /// Per layer, the moved sim guides.
    pub out: &'a mut [Vec<f32>],
}
