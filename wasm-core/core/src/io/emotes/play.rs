//! Carrying emotes between style-guide sets, blending them onto the sim
//! guides, and playing a shot into time samples.

use super::{check_weights, invalid, mode_name, DocEmote, Motion};
use crate::curves::CurveSet;
use crate::emote::{blend_curve, weights_at};
use crate::groom::{Groom, Role};
use crate::io::document::{Document, LoadedGroom};
use crate::io::ops::{move_groom, MoveReport};
use crate::io::ReadError;
use crate::progress::{NoProgress, Progress, SubProgress};
use crate::style_guides;
use crate::style_mover::{resample, Method, Mode, MoverOptions, StyleMover};
use glam::DVec3;

/// Per groom layer, a style-guide set's sorted sim-guide indices.
type Sets = Vec<Vec<u32>>;

/// An emote's sculpted shapes on a set: per groom layer, per style guide of
/// the set (its sorted order), the points (the sim guide's point count).
type Shapes = Vec<Vec<Vec<DVec3>>>;

fn curve_points(c: &CurveSet, i: usize) -> Vec<DVec3> {
    (0..c.curve_len(i)).map(|k| c.point(i, k)).collect()
}

fn layer_index(groom: &Groom, sim_layer: &str) -> Result<usize, ReadError> {
    groom
        .layers
        .iter()
        .position(|g| g.role == Role::Sim && g.name == sim_layer)
        .ok_or_else(|| {
            invalid(format!(
                "an emote sculpts sim layer '{sim_layer}', which the groom does not have"
            ))
        })
}

/// The emote's own set and its sculpted shapes on it (per groom layer).
fn own_shapes(groom: &Groom, e: &DocEmote) -> Result<(Sets, Shapes), ReadError> {
    let n = groom.layers.len();
    let (mut sets, mut shapes): (Sets, Shapes) = (vec![Vec::new(); n], vec![Vec::new(); n]);
    for l in &e.layers {
        let li = layer_index(groom, &l.sim_layer_name())?;
        let sims = &groom.layers[li].curves;
        let source = l.source.as_deref().unwrap_or_default();
        if source.len() != l.curves.len() {
            return Err(invalid(format!(
                "emote '{}', layer '{}': {} source indices for {} curves",
                e.name,
                l.name,
                source.len(),
                l.curves.len()
            )));
        }
        let mut pairs: Vec<(u32, Vec<DVec3>)> = Vec::with_capacity(source.len());
        for (c, &s) in source.iter().enumerate() {
            if s as usize >= sims.len() {
                return Err(invalid(format!(
                    "emote '{}', layer '{}': source {s} is not a sim guide (the layer has {})",
                    e.name,
                    l.name,
                    sims.len()
                )));
            }
            let p = resample(&curve_points(&l.curves, c), sims.curve_len(s as usize));
            pairs.push((s, p));
        }
        pairs.sort_by_key(|(s, _)| *s);
        pairs.dedup_by_key(|(s, _)| *s);
        sets[li] = pairs.iter().map(|(s, _)| *s).collect();
        shapes[li] = pairs.into_iter().map(|(_, p)| p).collect();
    }
    Ok((sets, shapes))
}

/// Carries a sculpt on set `from` (its `shapes`) to set `to`: the mover
/// built on `from`, sculpted with the shapes, applied to the rest sim
/// guides, read at `to`'s sim guides (its field there; at a guide of both
/// sets, the sculpt itself). Layers `from` leaves empty stay at rest.
pub fn carry(
    groom: &Groom,
    from: &Sets,
    shapes: &Shapes,
    to: &Sets,
    progress: &mut dyn Progress,
) -> Result<Shapes, ReadError> {
    let mut mover = StyleMover::new(groom, from, MoverOptions::default(), progress)?;
    let mut out: Shapes = Vec::with_capacity(groom.layers.len());
    for (li, layer) in groom.layers.iter().enumerate() {
        let c = &layer.curves;
        let rest = |s: u32| curve_points(c, s as usize);
        if from[li].is_empty() || to[li] == from[li] {
            out.push(if from[li].is_empty() {
                to[li].iter().map(|&s| rest(s)).collect()
            } else {
                shapes[li].clone()
            });
            continue;
        }
        let lm = mover.layer_mut(li)?;
        let per = lm.points_per_style_guide();
        let guides: Vec<u32> = (0..from[li].len() as u32).collect();
        let mut flat = Vec::with_capacity(3 * per * guides.len());
        for p in &shapes[li] {
            flat.extend(
                resample(p, per)
                    .iter()
                    .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32]),
            );
        }
        lm.set_sculpts(&guides, &flat)?;
        let mut moved = c.points().to_vec();
        mover.apply(li, c.offsets(), c.points(), &mut moved)?;
        let moved =
            CurveSet::new(c.offsets().to_vec(), moved).map_err(|error| ReadError::Curves {
                layer: layer.name.clone(),
                error,
            })?;
        out.push(
            to[li]
                .iter()
                .map(|&s| curve_points(&moved, s as usize))
                .collect(),
        );
    }
    Ok(out)
}

/// One layer's sculpt carried between sets, as a session holds it: style
/// guides `from` (sorted sim-guide indices) with `points` (xyz, `per`
/// points each) carried to the style guides `to` (sorted), `per_out`
/// points each (see [`carry`]).
pub fn carry_layer(
    groom: &Groom,
    layer: usize,
    (from, points, per): (&[u32], &[f32], usize),
    to: &[u32],
    per_out: usize,
) -> Result<Vec<f32>, ReadError> {
    let nl = groom.layers.len();
    if layer >= nl {
        return Err(invalid(format!(
            "layer {layer} is not one of the groom's {nl} layers"
        )));
    }
    if per < 2 || points.len() != 3 * per * from.len() {
        return Err(invalid(format!(
            "{} sculpt numbers for {} style guides of {per} points",
            points.len(),
            from.len()
        )));
    }
    let n = groom.layers[layer].curves.len();
    if let Some(&bad) = from.iter().chain(to).find(|&&s| s as usize >= n) {
        return Err(invalid(format!(
            "sim guide {bad} is not one of layer {layer}'s {n}"
        )));
    }
    let sets = |s: &[u32]| -> Sets {
        (0..nl)
            .map(|l| if l == layer { s.to_vec() } else { Vec::new() })
            .collect()
    };
    let mut shapes: Shapes = vec![Vec::new(); nl];
    shapes[layer] = points
        .chunks_exact(3 * per)
        .map(|g| {
            g.chunks_exact(3)
                .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
                .collect()
        })
        .collect();
    if per_out < 2 {
        return Err(invalid(format!(
            "{per_out} points per style guide: at least 2"
        )));
    }
    let out = carry(groom, &sets(from), &shapes, &sets(to), &mut NoProgress)?;
    Ok(out[layer]
        .iter()
        .flat_map(|p| resample(p, per_out))
        .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32])
        .collect())
}

/// [`nested`] for one layer: `fine` with each guide of `coarse` swapped in
/// for the nearest fine guide (all sorted sim-guide indices).
pub fn nested_layer(groom: &Groom, layer: usize, fine: &[u32], coarse: &[u32]) -> Vec<u32> {
    let nl = groom.layers.len();
    let sets = |s: &[u32]| -> Sets {
        (0..nl)
            .map(|l| if l == layer { s.to_vec() } else { Vec::new() })
            .collect()
    };
    nested(groom, &sets(fine), &sets(coarse))
        .into_iter()
        .nth(layer)
        .unwrap_or_default()
}

/// Levels of detail that nest: `fine` (a denser set, e.g. a shot's
/// on-demand k-means) with each guide of `coarse` (the rig's) swapped in
/// for the nearest fine guide not yet swapped, so the coarse set is a
/// subset of the fine one and a sculpt carried to the fine set and back
/// is exact at the coarse guides (the field at a style guide is its
/// sculpt). Without nesting, the harmonic interpolation's peaks at its
/// point constraints are lost on the way back (ARCHITECTURE.md, "Emotes
/// across levels of detail"). Layers where `fine` is not denser stay as
/// they are.
pub fn nested(groom: &Groom, fine: &Sets, coarse: &Sets) -> Sets {
    fine.iter()
        .zip(coarse)
        .enumerate()
        .map(|(li, (f, c))| {
            if c.is_empty() || f.len() <= c.len() {
                return f.clone();
            }
            let curves = &groom.layers[li].curves;
            let mut out = f.clone();
            let mut kept = vec![false; out.len()];
            for g in c {
                if let Ok(i) = f.binary_search(g) {
                    kept[i] = true;
                }
            }
            for g in c {
                if f.binary_search(g).is_ok() {
                    continue;
                }
                let r = curves.root(*g as usize);
                let nearest = (0..out.len()).filter(|&i| !kept[i]).min_by(|&a, &b| {
                    let d = |i: usize| curves.root(out[i] as usize).distance_squared(r);
                    d(a).total_cmp(&d(b))
                });
                if let Some(i) = nearest {
                    out[i] = *g;
                    kept[i] = true;
                }
            }
            out.sort_unstable();
            out.dedup();
            out
        })
        .collect()
}

/// Emotes' shapes on one style-guide set, each carried there once.
struct Blender<'a> {
    groom: &'a Groom,
    set: &'a Sets,
    doc: &'a Document,
    carried: Vec<(String, Shapes)>,
}

impl<'a> Blender<'a> {
    fn new(groom: &'a Groom, set: &'a Sets, doc: &'a Document) -> Self {
        Self {
            groom,
            set,
            doc,
            carried: Vec::new(),
        }
    }

    fn shapes(&mut self, name: &str, progress: &mut dyn Progress) -> Result<&Shapes, ReadError> {
        if let Some(i) = self.carried.iter().position(|(n, _)| n == name) {
            return Ok(&self.carried[i].1);
        }
        let e = self.doc.emote(name)?;
        let (own, shapes) = own_shapes(self.groom, e)?;
        let on_set = if own
            .iter()
            .zip(self.set)
            .all(|(a, b)| a.is_empty() || a == b)
        {
            // Made on this set: its own shapes, rest where it sculpts nothing.
            own.iter()
                .zip(shapes)
                .zip(self.set)
                .enumerate()
                .map(|(li, ((a, s), b))| {
                    if a.is_empty() {
                        let c = &self.groom.layers[li].curves;
                        b.iter().map(|&g| curve_points(c, g as usize)).collect()
                    } else {
                        s
                    }
                })
                .collect()
        } else {
            carry(self.groom, &own, &shapes, self.set, progress)?
        };
        self.carried.push((name.to_string(), on_set));
        Ok(&self.carried.last().expect("just pushed").1)
    }

    /// The blend of `weights` on the set: per groom layer, per style guide,
    /// the blended points.
    fn blend(
        &mut self,
        weights: &[(String, f64)],
        progress: &mut dyn Progress,
    ) -> Result<Shapes, ReadError> {
        let active: Vec<&(String, f64)> = weights.iter().filter(|(_, w)| *w != 0.0).collect();
        for (n, _) in &active {
            self.shapes(n, progress)?;
        }
        let parts: Vec<(&Shapes, f64)> = active
            .iter()
            .map(|(n, w)| {
                let i = self
                    .carried
                    .iter()
                    .position(|(m, _)| m == n)
                    .expect("carried above");
                (&self.carried[i].1, *w)
            })
            .collect();
        let mut out = Vec::with_capacity(self.set.len());
        for (li, set) in self.set.iter().enumerate() {
            let c = &self.groom.layers[li].curves;
            out.push(
                set.iter()
                    .enumerate()
                    .map(|(g, &s)| {
                        let rest = curve_points(c, s as usize);
                        let p: Vec<(&[DVec3], f64)> = parts
                            .iter()
                            .map(|(sh, w)| (sh[li][g].as_slice(), *w))
                            .collect();
                        blend_curve(&rest, &p)
                    })
                    .collect(),
            );
        }
        Ok(out)
    }
}

/// A sculpt document for [`move_groom`]: `doc`'s style layers with the
/// blended shapes (the rig's set, `sets` = the loaded style guides).
fn sculpt_document(
    doc: &Document,
    groom: &Groom,
    sets: &Sets,
    shapes: &Shapes,
) -> Result<Document, ReadError> {
    let mut sculpt = doc.clone();
    sculpt.emotes.clear();
    sculpt.shots.clear();
    for l in sculpt.layers.iter_mut().filter(|l| l.role == Role::Style) {
        let li = layer_index(groom, &l.sim_layer_name())?;
        let Some(source) = &l.source else { continue };
        let mut offsets = vec![0u32];
        let mut points = Vec::new();
        for (c, s) in source.iter().enumerate() {
            let shape = match sets[li].binary_search(s) {
                Ok(g) => resample(&shapes[li][g], l.curves.curve_len(c)),
                Err(_) => curve_points(&l.curves, c),
            };
            points.extend(
                shape
                    .iter()
                    .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32]),
            );
            offsets.push((points.len() / 3) as u32);
        }
        l.curves = CurveSet::new(offsets, points).map_err(|error| ReadError::Curves {
            layer: l.name.clone(),
            error,
        })?;
    }
    Ok(sculpt)
}

/// Applies the blend of `weights` (emote name, weight) to the sim guides
/// with the rig's style guides, as `tuft move --sculpt` applies a sculpt.
pub fn move_with_emotes(
    doc: Document,
    weights: &[(String, f64)],
    scalp: Option<crate::PolyMesh>,
    options: MoverOptions,
    progress: &mut dyn Progress,
) -> Result<(Document, MoveReport), ReadError> {
    check_weights(&doc, weights)?;
    let LoadedGroom {
        groom,
        style_guides,
        ..
    } = doc.clone().into_groom(scalp.clone())?;
    let shapes = Blender::new(&groom, &style_guides, &doc).blend(
        weights,
        &mut SubProgress {
            parent: progress,
            start: 0.0,
            end: 0.3,
        },
    )?;
    let sculpt = sculpt_document(&doc, &groom, &style_guides, &shapes)?;
    move_groom(
        doc,
        &sculpt,
        scalp,
        options,
        &mut SubProgress {
            parent: progress,
            start: 0.3,
            end: 1.0,
        },
    )
}

/// Plays shot `shot`: on every frame of it, the keyed blend on the shot's
/// style guides carried to the sim guides, written as time samples of the
/// sim layers (and of the style layers when the shot uses the rig's set).
/// In post-simulation mode over the file's animation the blend rides on
/// its frames (a frame between the file's time codes holds the one before).
pub fn move_shot(
    doc: Document,
    shot: &str,
    scalp: Option<crate::PolyMesh>,
    method: Method,
    progress: &mut dyn Progress,
) -> Result<(Document, MoveReport), ReadError> {
    let s = doc.shot(shot)?.clone();
    if !doc.layers.iter().any(|l| l.role == Role::Style) && s.set.is_none() {
        return Err(invalid(format!(
            "shot '{shot}' uses the rig's style guides, and the groom has no style layers (run `tuft style-guides` first)"
        )));
    }
    for k in &s.keys {
        check_weights(&doc, &k.weights)?;
    }
    let mut warnings = doc.warnings.clone();
    let loaded = doc.clone().into_groom(scalp)?;
    warnings.extend(loaded.warnings.iter().cloned());
    let groom = &loaded.groom;
    let anim = &loaded.animation;
    let shot_set = match s.set {
        Some(c) => nested(
            groom,
            &style_guides::select_style_guides(groom, c.percent, c.seed)?,
            &loaded.style_guides,
        ),
        None => loaded.style_guides.clone(),
    };
    let mut shot_set = shot_set;
    for (name, list) in &s.picked {
        let li = layer_index(groom, name)?;
        shot_set[li].clone_from(list);
    }
    let rig_set = s.set.is_none() && s.picked.is_empty();
    let mut blender = Blender::new(groom, &shot_set, &doc);
    for n in crate::emote::keyed_emotes(&s.keys) {
        if doc.emote(&n).is_ok() {
            blender.shapes(
                &n,
                &mut SubProgress {
                    parent: progress,
                    start: 0.0,
                    end: 0.2,
                },
            )?;
        }
    }
    let options = MoverOptions {
        method,
        mode: s.mode,
        ..MoverOptions::default()
    };
    let mut mover = StyleMover::new(
        groom,
        &shot_set,
        options,
        &mut SubProgress {
            parent: progress,
            start: 0.2,
            end: 0.4,
        },
    )?;
    let frames = s.frames();
    let over_file = s.mode == Mode::Post && s.motion == Motion::File && !anim.is_empty();
    let mut held = false;
    let sample_at = |f: f64, held: &mut bool| -> usize {
        let k = anim.times.partition_point(|&t| t <= f);
        if k == 0 || anim.times[k - 1] != f {
            *held = true;
        }
        k.saturating_sub(1)
    };
    let nl = groom.layers.len();
    let mut sim_samples: Vec<Vec<Vec<f32>>> = vec![Vec::new(); nl];
    let mut style_samples: Vec<Vec<Vec<DVec3>>> = Vec::new();
    let mut scalp_samples = Vec::new();
    let mut report = MoveReport::default();
    let mut moved_any: Vec<Vec<bool>> = groom
        .layers
        .iter()
        .map(|l| vec![false; l.curves.len()])
        .collect();
    let mut sculpted_any: Vec<Vec<bool>> = shot_set.iter().map(|s| vec![false; s.len()]).collect();
    for (fi, &f) in frames.iter().enumerate() {
        progress.report(
            "playing the shot",
            0.4 + 0.6 * fi as f32 / frames.len().max(1) as f32,
        );
        let weights = weights_at(&s.keys, f);
        let shapes = blender.blend(&weights, &mut NoProgress)?;
        let k = if over_file {
            sample_at(f, &mut held)
        } else {
            0
        };
        let posed = match (over_file, anim.scalp.get(k)) {
            (true, Some(p)) => Some(crate::sim::posed_scalp(&groom.scalp, p)?),
            _ => None,
        };
        if over_file {
            if let Some(p) = anim.scalp.get(k) {
                scalp_samples.push(p.clone());
            }
        }
        for (li, layer) in groom.layers.iter().enumerate() {
            let rest = layer.curves.points();
            let current = if over_file {
                anim.layer_points(li, k, rest)
            } else {
                rest
            };
            let animated = over_file && anim.layers.get(li).is_some_and(|x| !x.is_empty());
            if layer.role != Role::Sim || mover.layer(li).is_err() {
                if animated {
                    sim_samples[li].push(current.to_vec());
                }
                continue;
            }
            let lm = mover.layer_mut(li)?;
            let per = lm.points_per_style_guide();
            let guides: Vec<u32> = (0..shot_set[li].len() as u32).collect();
            let flat: Vec<f32> = shapes[li]
                .iter()
                .flat_map(|p| resample(p, per))
                .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32])
                .collect();
            lm.set_sculpts(&guides, &flat)?;
            let mut moved = vec![0.0; current.len()];
            if s.mode == Mode::Post {
                let fr = posed
                    .as_ref()
                    .map(|m| crate::sim::posed_root_frames(m, &layer.roots));
                lm.post_frame(current, layer.curves.offsets(), fr, &mut moved)?;
            } else {
                mover.apply(li, layer.curves.offsets(), current, &mut moved)?;
            }
            let offsets = layer.curves.offsets();
            for (c, m) in moved_any[li].iter_mut().enumerate() {
                let (a, b) = (3 * offsets[c] as usize, 3 * offsets[c + 1] as usize);
                *m |= moved[a..b] != current[a..b];
            }
            sim_samples[li].push(moved);
        }
        for (li, set) in shot_set.iter().enumerate() {
            let c = &groom.layers[li].curves;
            for (g, &sg) in set.iter().enumerate() {
                sculpted_any[li][g] |= shapes[li][g] != curve_points(c, sg as usize);
            }
        }
        style_samples.push(shapes.into_iter().flatten().collect());
    }
    progress.report("playing the shot", 1.0);
    if let Motion::Demo(kind) = s.motion {
        warnings.push(format!(
            "shot '{shot}' moves with the app's demo motion '{}', which only the app simulates; played here without motion",
            kind.name()
        ));
    }
    if held {
        warnings.push(format!(
            "shot '{shot}': some of its frames are not among the file's time codes; each holds the sample before it"
        ));
    }
    if !anim.is_empty() && !over_file && anim.layers.iter().any(|l| !l.is_empty()) {
        warnings.push(format!(
            "shot '{shot}' plays in {} mode without the file's motion: the file's time-sampled curves were replaced by the shot's frames",
            mode_name(s.mode)
        ));
    }
    report.frames = frames.len();
    report.moved = moved_any.iter().flatten().filter(|&&m| m).count();
    report.sculpted = sculpted_any.iter().flatten().filter(|&&m| m).count();
    // The output: the document's layers at rest, time-sampled on the shot's frames.
    let mut out = doc.clone();
    out.warnings = warnings;
    out.scalp = Some(groom.scalp.clone());
    out.times = frames.clone();
    out.scalp_samples = scalp_samples;
    out.time_codes_per_second = Some(anim.fps)
        .filter(|_| !anim.is_empty())
        .or(doc.time_codes_per_second);
    let mut gi = 0usize;
    for l in out.layers.iter_mut() {
        if l.role == Role::Style {
            l.samples = Vec::new();
            continue;
        }
        l.samples = std::mem::take(&mut sim_samples[gi]);
        gi += 1;
    }
    if rig_set {
        // Style layers carry the blended sculpt on every frame.
        let order: Vec<(usize, usize)> = shot_set
            .iter()
            .enumerate()
            .flat_map(|(li, set)| (0..set.len()).map(move |g| (li, g)))
            .collect();
        for l in out.layers.iter_mut().filter(|l| l.role == Role::Style) {
            let (Ok(li), Some(source)) = (layer_index(groom, &l.sim_layer_name()), &l.source)
            else {
                continue;
            };
            let base: usize = order.iter().position(|&(a, _)| a == li).unwrap_or(0);
            let mut samples = Vec::with_capacity(frames.len());
            for frame in &style_samples {
                let mut pts = Vec::with_capacity(3 * l.curves.point_count());
                for (c, src) in source.iter().enumerate() {
                    let shape = match shot_set[li].binary_search(src) {
                        Ok(g) => resample(&frame[base + g], l.curves.curve_len(c)),
                        Err(_) => curve_points(&l.curves, c),
                    };
                    pts.extend(
                        shape
                            .iter()
                            .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32]),
                    );
                }
                samples.push(pts);
            }
            l.samples = samples;
        }
    }
    Ok((out, report))
}
