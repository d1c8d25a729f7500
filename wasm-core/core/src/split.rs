//! Splitting a sim layer in two: the chosen curves (a selection, or every
//! curve rooted on one connected part of the scalp) move to a new layer placed
//! right after it, with the same scope, a name of their own and the part of
//! the render-hair density their roots are nearest. Imported grooms arrive as
//! one or a few layers; a split is how an artist gives the ears, the brows or
//! a fringe their own layer (and scope, style guides and toggles).
//!
//! A [`LayerSplit`] says where every curve of the split layer went, so that
//! what is kept per curve elsewhere (style-guide sets, sculpts, a file's
//! animation, points) follows it, and so that the split can be undone exactly.
use crate::curves::CurveSet;
use crate::error::GroomError;
use crate::groom::{Groom, Layer, Role, RootBindings};
use rstar::primitives::GeomWithData;
use rstar::RTree;

/// Where the curves of a split layer went: `kept` stay in `layer` (in their
/// order), `moved` are the new layer `layer + 1` (in their order). Both sorted.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LayerSplit {
    pub layer: usize,
    pub kept: Vec<u32>,
    pub moved: Vec<u32>,
}

/// One connected part of the scalp that holds roots of a layer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ScalpPart {
    /// The part's id (as `PolyMesh::face_components` numbers them).
    pub part: u32,
    /// How many of the layer's curves are rooted on it.
    pub curves: u32,
    /// How many faces it has.
    pub faces: u32,
}

fn refuse(layer: &str, why: String) -> GroomError {
    GroomError::Split {
        layer: layer.to_string(),
        why,
    }
}

impl LayerSplit {
    /// Where curve `c` of the split layer is now: (layer, index in it).
    pub fn place(&self, c: u32) -> Option<(usize, u32)> {
        if let Ok(i) = self.moved.binary_search(&c) {
            return Some((self.layer + 1, i as u32));
        }
        self.kept
            .binary_search(&c)
            .ok()
            .map(|i| (self.layer, i as u32))
    }

    /// A per-curve indexed list of the split layer (style-guide sources, a
    /// selection) as two lists, re-indexed into the kept and the new layer,
    /// in the given order. Indices outside the layer are dropped.
    pub fn split_indices(&self, indices: &[u32]) -> (Vec<u32>, Vec<u32>) {
        let (mut kept, mut moved) = (Vec::new(), Vec::new());
        for &c in indices {
            match self.place(c) {
                Some((l, i)) if l == self.layer => kept.push(i),
                Some((_, i)) => moved.push(i),
                None => {}
            }
        }
        (kept, moved)
    }

    /// Per-layer lists of curve indices (style-guide sets, selections) after
    /// the split: the split layer's list becomes two, the others stay.
    pub fn split_lists(&self, lists: &[Vec<u32>]) -> Vec<Vec<u32>> {
        let mut out = lists.to_vec();
        if let Some(list) = lists.get(self.layer) {
            let (kept, moved) = self.split_indices(list);
            out[self.layer] = kept;
            out.insert(self.layer + 1, moved);
        }
        out
    }

    /// Points in the split layer's layout (`offsets` its curve offsets) as
    /// the kept layer's and the new layer's points.
    pub fn split_points(&self, offsets: &[u32], points: &[f32]) -> (Vec<f32>, Vec<f32>) {
        let take = |curves: &[u32]| {
            let mut out = Vec::new();
            for &c in curves {
                let (a, b) = (
                    offsets[c as usize] as usize,
                    offsets[c as usize + 1] as usize,
                );
                out.extend_from_slice(&points[3 * a..3 * b]);
            }
            out
        };
        (take(&self.kept), take(&self.moved))
    }

    /// The inverse of [`LayerSplit::split_points`]: the two layers' points
    /// back in the split layer's layout.
    pub fn join_points(&self, offsets: &[u32], kept: &[f32], moved: &[f32]) -> Vec<f32> {
        let mut out = vec![0.0f32; 3 * *offsets.last().unwrap_or(&0) as usize];
        for (curves, src) in [(&self.kept, kept), (&self.moved, moved)] {
            let mut at = 0;
            for &c in curves.iter() {
                let (a, b) = (
                    offsets[c as usize] as usize,
                    offsets[c as usize + 1] as usize,
                );
                let n = 3 * (b - a);
                out[3 * a..3 * b].copy_from_slice(&src[at..at + n]);
                at += n;
            }
        }
        out
    }
}

fn subset_curves(curves: &CurveSet, take: &[u32]) -> CurveSet {
    let mut offsets = vec![0u32];
    let mut points = Vec::new();
    for &c in take {
        let (a, b) = (
            curves.offsets()[c as usize],
            curves.offsets()[c as usize + 1],
        );
        points.extend_from_slice(&curves.points()[3 * a as usize..3 * b as usize]);
        offsets.push(offsets.last().unwrap() + (b - a));
    }
    // Every curve came from a valid set, so the subset is valid too.
    CurveSet::new(offsets, points).unwrap_or_else(|_| CurveSet::empty())
}

fn subset_roots(r: &RootBindings, take: &[u32]) -> RootBindings {
    RootBindings {
        triangle: take.iter().map(|&c| r.triangle[c as usize]).collect(),
        uv: take
            .iter()
            .flat_map(|&c| [r.uv[2 * c as usize], r.uv[2 * c as usize + 1]])
            .collect(),
        distance: take.iter().map(|&c| r.distance[c as usize]).collect(),
    }
}

impl Groom {
    /// The connected parts of the scalp that hold roots of layer `layer`,
    /// with how many of its curves each holds (parts without any are left out).
    pub fn layer_parts(&self, layer: usize) -> Result<Vec<ScalpPart>, GroomError> {
        let l = self.layer(layer)?;
        let (comp, count) = self.scalp.face_components();
        let mut faces = vec![0u32; count];
        for &c in &comp {
            faces[c as usize] += 1;
        }
        let mut curves = vec![0u32; count];
        for &t in &l.roots.triangle {
            curves[comp[self.scalp.triangle_face(t as usize) as usize] as usize] += 1;
        }
        Ok((0..count)
            .filter(|&p| curves[p] > 0)
            .map(|p| ScalpPart {
                part: p as u32,
                curves: curves[p],
                faces: faces[p],
            })
            .collect())
    }

    /// The curves of layer `layer` rooted on scalp part `part`.
    pub fn curves_on_part(&self, layer: usize, part: u32) -> Result<Vec<u32>, GroomError> {
        let l = self.layer(layer)?;
        let (comp, count) = self.scalp.face_components();
        if part as usize >= count {
            return Err(refuse(
                &l.name,
                format!("the scalp has {count} parts; there is no part {part}"),
            ));
        }
        Ok((0..l.roots.len() as u32)
            .filter(|&c| {
                let t = l.roots.triangle[c as usize] as usize;
                comp[self.scalp.triangle_face(t) as usize] == part
            })
            .collect())
    }

    /// The groom with the curves `curves` of sim layer `layer` moved to a new
    /// layer called `name`, right after it (same scope and role). Each scalp
    /// vertex's render-hair density goes with the curve whose root is nearest.
    /// Refused with a named error: not a sim layer, no curves or every curve
    /// chosen (a split leaves curves on both sides), an index out of range, or
    /// a name another layer has. Repeated indices count once.
    pub fn split_layer(
        &self,
        layer: usize,
        curves: &[u32],
        name: &str,
    ) -> Result<(Groom, LayerSplit), GroomError> {
        let src = self.layer(layer)?;
        if src.role != Role::Sim {
            return Err(refuse(
                &src.name,
                format!(
                    "only sim layers are split (this one is {})",
                    src.role.name()
                ),
            ));
        }
        let n = src.curves.len() as u32;
        if let Some(&c) = curves.iter().find(|&&c| c >= n) {
            return Err(refuse(
                &src.name,
                format!("curve {c} does not exist (the layer has {n})"),
            ));
        }
        let mut chosen = vec![false; n as usize];
        for &c in curves {
            chosen[c as usize] = true;
        }
        let moved: Vec<u32> = (0..n).filter(|&c| chosen[c as usize]).collect();
        let kept: Vec<u32> = (0..n).filter(|&c| !chosen[c as usize]).collect();
        if moved.is_empty() {
            return Err(refuse(
                &src.name,
                "no curves are chosen to split off".into(),
            ));
        }
        if kept.is_empty() {
            return Err(refuse(
                &src.name,
                format!(
                    "all {n} curves are chosen; a split leaves some in each layer (rename the layer instead)"
                ),
            ));
        }
        let name = self.valid_layer_name(name, None)?;

        // Density: each vertex to the side whose nearest root it is.
        let tree = RTree::bulk_load(
            (0..n)
                .map(|c| {
                    let r = src.curves.root(c as usize);
                    GeomWithData::new([r.x, r.y, r.z], chosen[c as usize])
                })
                .collect(),
        );
        let (mut keep_density, mut move_density) = (src.density.clone(), src.density.clone());
        for (v, d) in src.density.iter().enumerate() {
            if *d <= 0.0 {
                continue;
            }
            let p = self.scalp.position(v as u32);
            let to_new = tree
                .nearest_neighbor([p.x, p.y, p.z])
                .is_some_and(|g| g.data);
            if to_new {
                keep_density[v] = 0.0;
            } else {
                move_density[v] = 0.0;
            }
        }
        let c = src.color;
        let new_layer = Layer {
            name,
            scope: src.scope,
            role: src.role,
            curves: subset_curves(&src.curves, &moved),
            roots: subset_roots(&src.roots, &moved),
            density: move_density,
            render_density: src.render_density,
            // Told apart in the viewport: a lighter shade of the same colour.
            color: c.map(|x| x + 0.35 * (1.0 - x)),
            tip_color: src.tip_color.map(|t| t.map(|x| x + 0.35 * (1.0 - x))),
        };
        let kept_layer = Layer {
            curves: subset_curves(&src.curves, &kept),
            roots: subset_roots(&src.roots, &kept),
            density: keep_density,
            ..src.clone()
        };
        let mut layers = self.layers.clone();
        layers[layer] = kept_layer;
        layers.insert(layer + 1, new_layer);
        let g = Groom::new(self.scalp.clone(), layers)?;
        Ok((g, LayerSplit { layer, kept, moved }))
    }
}

#[cfg(test)]
mod tests;
