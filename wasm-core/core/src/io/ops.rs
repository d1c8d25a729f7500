//! The command line's operations on documents, in the core so Node, the
//! browser and the native tests share them: pick style guides, carry a
//! sculpt back to the sim guides, expand render hairs.

use super::document::{DocLayer, Document};
use super::usd::{layer_width, Deferred, DeferredLayer};
use super::ReadError;
use crate::curves::CurveSet;
use crate::groom::Role;
use crate::progress::{Progress, SubProgress};
use crate::style_guides;
use crate::style_mover::{resample, Mode, MoverOptions, StyleMover};
use crate::{render_hairs, PolyMesh};
use glam::DVec3;

/// Picks style guides at `percent` of each sim layer by k-means and returns
/// the groom with a style layer per sim layer (replacing any it had).
pub fn select_style_guides(
    doc: Document,
    scalp: Option<PolyMesh>,
    percent: f64,
    seed: u64,
) -> Result<Document, ReadError> {
    let mut warnings = doc.warnings.clone();
    let units = doc.meters_per_unit;
    // Emotes keep the sets they were made on; shots on the rig's set now use the new one.
    let (emotes, shots) = (doc.emotes.clone(), doc.shots.clone());
    let loaded = doc.into_groom(scalp)?;
    warnings.extend(loaded.warnings);
    let style = style_guides::select_style_guides(&loaded.groom, percent, seed)?;
    let mut out = Document::from_groom(&loaded.groom, &style, None)?;
    out.set_animation(&loaded.animation, None);
    out.warnings = warnings;
    out.meters_per_unit = units;
    out.emotes = emotes;
    out.shots = shots;
    Ok(out)
}

/// What [`move_groom`] did, for the command line's report.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MoveReport {
    /// Style curves whose sculpt differs from their rest shape.
    pub sculpted: usize,
    /// Sim guides whose points changed.
    pub moved: usize,
    /// Time samples written (post-simulation mode on an animated groom).
    pub frames: usize,
}

/// Applies the sculpt in `sculpt` (the style layers of `doc`, same names and
/// curve counts, new points) to the sim guides with the mover or the kernel
/// baseline. The result is `doc` with moved sim layers and the sculpted
/// style layers.
pub fn move_groom(
    doc: Document,
    sculpt: &Document,
    scalp: Option<PolyMesh>,
    options: MoverOptions,
    progress: &mut dyn Progress,
) -> Result<(Document, MoveReport), ReadError> {
    let original = doc.clone();
    let mode = options.mode;
    if !original.layers.iter().any(|l| l.role == Role::Style) {
        return Err(ReadError::Invalid {
            what: "the groom has no style layers (run `tuft style-guides` first)".into(),
        });
    }
    let loaded = doc.into_groom(scalp)?;
    let groom = &loaded.groom;
    let mut warnings = original.warnings.clone();
    warnings.extend(loaded.warnings.iter().cloned());
    let mut mover = StyleMover::new(
        groom,
        &loaded.style_guides,
        options,
        &mut SubProgress {
            parent: progress,
            start: 0.0,
            end: 0.6,
        },
    )?;
    // Groom layer index of every non-style document layer.
    let mut groom_index = Vec::with_capacity(original.layers.len());
    let mut gi = 0usize;
    for l in &original.layers {
        if l.role == Role::Style {
            groom_index.push(usize::MAX);
        } else {
            groom_index.push(gi);
            gi += 1;
        }
    }
    let mut report = MoveReport::default();
    let mut out_layers = original.layers.clone();
    for (di, l) in original.layers.iter().enumerate() {
        if l.role != Role::Style {
            continue;
        }
        let Some(s) = sculpt.layers.iter().find(|s| s.name == l.name) else {
            warnings.push(format!(
                "style layer '{}' is not in the sculpt; left at rest",
                l.name
            ));
            continue;
        };
        if s.curves.len() != l.curves.len() {
            return Err(ReadError::Invalid {
                what: format!(
                    "sculpt layer '{}' has {} curves, the groom's {}",
                    l.name,
                    s.curves.len(),
                    l.curves.len()
                ),
            });
        }
        let target = l.sim_layer_name();
        let li = groom
            .layers
            .iter()
            .position(|g| g.role == Role::Sim && g.name == target)
            .ok_or_else(|| ReadError::Invalid {
                what: format!(
                    "style layer '{}' names sim layer '{target}', which the groom does not have",
                    l.name
                ),
            })?;
        let sorted = &loaded.style_guides[li];
        let source = l.source.clone().unwrap_or_default();
        let lm = mover.layer_mut(li)?;
        let mut guides = Vec::new();
        let mut pts = Vec::new();
        for (c, src) in source.iter().enumerate() {
            let Ok(g) = sorted.binary_search(src) else {
                continue;
            };
            let rest_len = lm.rest(g).len();
            let curve: Vec<DVec3> = (0..s.curves.curve_len(c))
                .map(|k| s.curves.point(c, k))
                .collect();
            let curve = resample(&curve, rest_len);
            if curve
                .iter()
                .zip(lm.rest(g))
                .any(|(a, b)| a.distance(*b) > 1e-6)
            {
                report.sculpted += 1;
            }
            guides.push(g as u32);
            pts.extend(
                curve
                    .iter()
                    .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32]),
            );
        }
        lm.set_sculpts(&guides, &pts)?;
        out_layers[di].curves = s.curves.clone();
    }
    for (di, l) in original.layers.iter().enumerate() {
        let li = groom_index[di];
        if li == usize::MAX || groom.layers[li].role != Role::Sim {
            continue;
        }
        progress.report(
            "moving sim guides",
            0.6 + 0.4 * di as f32 / original.layers.len() as f32,
        );
        if mover.layer(li).is_err() {
            continue;
        }
        let current = l.curves.points();
        let mut moved = current.to_vec();
        mover.apply(li, l.curves.offsets(), current, &mut moved)?;
        report.moved += (0..l.curves.len())
            .filter(|&c| {
                let (a, b) = (
                    3 * l.curves.offsets()[c] as usize,
                    3 * l.curves.offsets()[c + 1] as usize,
                );
                current[a..b] != moved[a..b]
            })
            .count();
        out_layers[di].curves =
            CurveSet::new(l.curves.offsets().to_vec(), moved).map_err(|error| {
                ReadError::Curves {
                    layer: l.name.clone(),
                    error,
                }
            })?;
    }
    progress.report("moving sim guides", 1.0);
    let anim = &loaded.animation;
    let mut out = Document {
        format: original.format,
        scalp: Some(groom.scalp.clone()),
        layers: out_layers,
        warnings,
        meters_per_unit: original.meters_per_unit,
        times: Vec::new(),
        scalp_samples: Vec::new(),
        time_codes_per_second: None,
        emotes: original.emotes.clone(),
        shots: original.shots.clone(),
        notes: original.notes.clone(),
        colors: original.colors.clone(),
    };
    if !anim.is_empty() {
        let points = match mode {
            Mode::Post => Some(post_sim_frames(groom, &mut mover, anim, progress)?),
            Mode::Pre => {
                if anim.layers.iter().any(|l| !l.is_empty()) {
                    out.warnings.push(
                        "pre-simulation mode sets the rest state: the file's time-sampled curves (simulated from the unsculpted rest) were left out; simulate again from the result, or use --mode post".into(),
                    );
                }
                Some(anim.layers.iter().map(|_| Vec::new()).collect())
            }
        };
        out.set_animation(anim, points.as_deref());
        report.frames = anim.frames();
    }
    Ok((out, report))
}

/// Render hairs scattered on a groom, ready to be expanded layer by layer.
struct RenderHairsPlan {
    /// The document with the groom's scalp and the binding warnings.
    out: Document,
    groom: crate::Groom,
    hairs: render_hairs::RenderHairs,
}

fn plan_render_hairs(
    doc: Document,
    scalp: Option<PolyMesh>,
    count: u64,
    seed: u64,
    progress: &mut dyn Progress,
) -> Result<RenderHairsPlan, ReadError> {
    let mut out = doc.clone();
    let loaded = doc.into_groom(scalp)?;
    out.warnings.extend(loaded.warnings.iter().cloned());
    let hairs = render_hairs::build(
        &loaded.groom,
        count,
        seed,
        &mut SubProgress {
            parent: progress,
            start: 0.0,
            end: 0.5,
        },
    )?;
    out.scalp = Some(loaded.groom.scalp.clone());
    Ok(RenderHairsPlan {
        out,
        groom: loaded.groom,
        hairs,
    })
}

impl RenderHairsPlan {
    /// Groom layers with render hairs, and each one's `<layer>_render` layer.
    fn layers(&self) -> Result<Vec<(usize, DeferredLayer)>, ReadError> {
        let mut out = Vec::new();
        for (li, l) in self.groom.layers.iter().enumerate() {
            let n = self.hairs.layer_len(li);
            if n == 0 {
                continue;
            }
            let p = render_hairs::layer_points(&self.groom, li, 0);
            // The width the writers give an in-memory layer: from its first 64 hairs.
            let first = render_hairs::expand_hairs(&self.groom, &self.hairs, li, 0, 64)?;
            let first = CurveSet::uniform(p as u32, first).map_err(|error| ReadError::Curves {
                layer: l.name.clone(),
                error,
            })?;
            out.push((
                li,
                DeferredLayer {
                    name: format!("{}_render", l.name),
                    scope: l.scope,
                    sim_layer: l.name.clone(),
                    curves: n,
                    points_per_curve: p,
                    width: layer_width(&first),
                },
            ));
        }
        Ok(out)
    }
}

/// Scatters about `count` render hairs, blends each from its sim guides and
/// adds them as `<layer>_render` layers (role render) after the groom's own.
pub fn render_hairs(
    doc: Document,
    scalp: Option<PolyMesh>,
    count: u64,
    seed: u64,
    progress: &mut dyn Progress,
) -> Result<Document, ReadError> {
    let plan = plan_render_hairs(doc, scalp, count, seed, progress)?;
    progress.report("blending render hairs", 0.5);
    let curves = render_hairs::expand(&plan.groom, &plan.hairs, 0)?;
    progress.report("blending render hairs", 1.0);
    let mut out = plan.out;
    for (l, c) in plan.groom.layers.iter().zip(curves) {
        if c.is_empty() {
            continue;
        }
        out.layers.push(DocLayer {
            name: format!("{}_render", l.name),
            scope: l.scope,
            role: Role::Render,
            curves: c,
            sim_layer: Some(l.name.clone()),
            source: None,
            samples: Vec::new(),
            width: None,
        });
    }
    Ok(out)
}

/// What [`write_render_hairs`] wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderHairsWritten {
    pub hairs: usize,
    pub layers: usize,
    pub warnings: Vec<String>,
}

/// [`render_hairs`] written straight to `out` as `.usda` or `.usdc`, each
/// render layer blended when the writer reaches it and dropped once
/// written: a file of millions of hairs never exists twice in memory. The
/// bytes equal writing [`render_hairs`]'s document.
pub fn write_render_hairs<W: std::io::Write + std::io::Seek>(
    doc: Document,
    scalp: Option<PolyMesh>,
    count: u64,
    seed: u64,
    format: super::Format,
    out: &mut W,
    progress: &mut dyn Progress,
) -> Result<RenderHairsWritten, ReadError> {
    let plan = plan_render_hairs(doc, scalp, count, seed, progress)?;
    let layers = plan.layers()?;
    let n = layers.len().max(1);
    let progress = std::cell::RefCell::new(progress);
    let points = |i: usize| -> Result<Vec<f32>, ReadError> {
        progress
            .borrow_mut()
            .report("writing render hairs", 0.5 + 0.5 * i as f32 / n as f32);
        Ok(render_hairs::expand_layer(
            &plan.groom,
            &plan.hairs,
            layers[i].0,
            0,
        )?)
    };
    let deferred = Deferred {
        layers: layers.iter().map(|(_, l)| l.clone()).collect(),
        points: &points,
    };
    super::usd::write_streaming(&plan.out, &deferred, format, out)?;
    progress.borrow_mut().report("writing render hairs", 1.0);
    Ok(RenderHairsWritten {
        hairs: plan.hairs.len(),
        layers: layers.len(),
        warnings: plan.out.warnings.clone(),
    })
}

/// Post-simulation styling of an animation (talk §3): on every frame the
/// style guides track the file's sim guides and the sculpt is reapplied in
/// the posed root frames. Returns, per groom layer, its points per frame
/// (empty for still layers without style guides).
fn post_sim_frames(
    groom: &crate::Groom,
    mover: &mut StyleMover,
    anim: &super::document::GroomAnimation,
    progress: &mut dyn Progress,
) -> Result<Vec<Vec<Vec<f32>>>, ReadError> {
    let mut out: Vec<Vec<Vec<f32>>> = vec![Vec::new(); groom.layers.len()];
    for k in 0..anim.frames() {
        progress.report("post-simulation frames", k as f32 / anim.frames() as f32);
        let posed = match anim.scalp.get(k) {
            Some(p) => Some(crate::sim::posed_scalp(&groom.scalp, p)?),
            None => None,
        };
        for (li, layer) in groom.layers.iter().enumerate() {
            let animated = anim.layers.get(li).is_some_and(|s| !s.is_empty());
            let current = anim.layer_points(li, k, layer.curves.points());
            let Ok(lm) = mover.layer_mut(li) else {
                if animated {
                    out[li].push(current.to_vec());
                }
                continue;
            };
            if current.len() != layer.curves.points().len() {
                return Err(ReadError::Invalid {
                    what: format!(
                        "layer '{}' at time {}: {} coordinates, the rest {}",
                        layer.name,
                        anim.times[k],
                        current.len(),
                        layer.curves.points().len()
                    ),
                });
            }
            let frames = posed
                .as_ref()
                .map(|m| crate::sim::posed_root_frames(m, &layer.roots));
            let mut moved = vec![0.0; current.len()];
            lm.post_frame(current, layer.curves.offsets(), frames, &mut moved)?;
            out[li].push(moved);
        }
    }
    progress.report("post-simulation frames", 1.0);
    Ok(out)
}
