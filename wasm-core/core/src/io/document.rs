//! A file's content in Tuft's terms, between the readers/writers and the
//! [`Groom`] the numerics use.

use crate::curves::CurveSet;
use crate::groom::{Groom, Layer, Role, RootBindings, Scope};
use crate::mesh::closest::ClosestPoint;
use crate::mesh::PolyMesh;

use super::{Format, ReadError};

/// One layer of curves as a file holds it.
#[derive(Clone, Debug, PartialEq)]
pub struct DocLayer {
    pub name: String,
    pub scope: Scope,
    pub role: Role,
    pub curves: CurveSet,
    /// Style layers: the sim layer their sources index into.
    pub sim_layer: Option<String>,
    /// Style layers: per curve, the index of its source sim guide.
    pub source: Option<Vec<u32>>,
    /// Animated layers: the points at each of the document's `times` (the
    /// layer's layout, world space); empty for a layer that does not move.
    pub samples: Vec<Vec<f32>>,
    /// The strands' width as the file gives it (its median, scene units);
    /// `None`: the writers estimate one from the strand lengths.
    pub width: Option<f32>,
}

/// A scalp (if the file has one), layers and warnings.
#[derive(Clone, Debug)]
pub struct Document {
    pub format: Format,
    pub scalp: Option<PolyMesh>,
    pub layers: Vec<DocLayer>,
    pub warnings: Vec<String>,
    /// Length unit in metres (USD `metersPerUnit`); `None` where the file
    /// does not say (written as USD's own fallback, centimetres).
    pub meters_per_unit: Option<f64>,
    /// Time codes of the animation (USD time samples), ascending; empty for
    /// a still groom.
    pub times: Vec<f64>,
    /// The scalp's positions at each of `times` (its vertex order); empty
    /// when the scalp does not move.
    pub scalp_samples: Vec<Vec<f32>>,
    /// Frame rate of the time codes (USD `timeCodesPerSecond`, 24 where unsaid).
    pub time_codes_per_second: Option<f64>,
    /// Named sculpts (USD only; see [`super::emotes`]).
    pub emotes: Vec<super::emotes::DocEmote>,
    /// Shots: frame ranges with keyed emote weights (USD only).
    pub shots: Vec<super::emotes::DocShot>,
    /// Review notes as the app writes them (JSON text, kept as it is; USD
    /// only: `customData["tuftNotes"]` on `/Groom`).
    pub notes: Option<String>,
    /// Strand colours the file gives, by layer (USD `primvars:displayColor`).
    pub colors: Vec<StrandColors>,
}

/// A layer's strand colours as a file gives them: the mean at the roots and at the tips (linear RGB).
#[derive(Clone, Debug, PartialEq)]
pub struct StrandColors {
    pub layer: String,
    pub root: [f32; 3],
    pub tip: [f32; 3],
}

/// A groom ready for the numerics: the [`Groom`], its style guides per layer
/// (sorted sim-guide indices, as the style mover takes them), and the
/// warnings of binding it.
#[derive(Clone, Debug)]
pub struct LoadedGroom {
    pub groom: Groom,
    pub style_guides: Vec<Vec<u32>>,
    pub warnings: Vec<String>,
    /// The file's animation (time-sampled scalp and curves), empty when still.
    pub animation: GroomAnimation,
}

/// A groom's animation as a file holds it (e.g. a simulation cache from
/// another tool): time codes, the posed scalp and the curves at each.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GroomAnimation {
    /// Time codes, ascending.
    pub times: Vec<f64>,
    /// Time codes per second.
    pub fps: f64,
    /// Scalp positions at each time code (empty: the scalp is still).
    pub scalp: Vec<Vec<f32>>,
    /// Per groom layer, its points at each time code (empty: the layer is still).
    pub layers: Vec<Vec<Vec<f32>>>,
}

impl GroomAnimation {
    pub fn frames(&self) -> usize {
        self.times.len()
    }
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }
    /// The animation after `split` of a layer laid out by `offsets` (the split
    /// layer's curve offsets): its samples go with its curves.
    pub fn split(&self, split: &crate::split::LayerSplit, offsets: &[u32]) -> GroomAnimation {
        let mut out = self.clone();
        if let Some(samples) = out.layers.get_mut(split.layer) {
            let (kept, moved): (Vec<_>, Vec<_>) = samples
                .iter()
                .map(|p| split.split_points(offsets, p))
                .unzip();
            *samples = kept;
            out.layers.insert(split.layer + 1, moved);
        } else if !out.layers.is_empty() {
            out.layers.insert(split.layer + 1, Vec::new());
        }
        out
    }

    /// Points of groom layer `l` at frame `k`: its sample, else `rest`.
    pub fn layer_points<'a>(&'a self, l: usize, k: usize, rest: &'a [f32]) -> &'a [f32] {
        self.layers
            .get(l)
            .and_then(|s| s.get(k))
            .map_or(rest, |p| p.as_slice())
    }
}

/// Viewport colours for layers read from files (linear RGB).
const PALETTE: [[f32; 3]; 8] = [
    [0.55, 0.18, 0.06],
    [0.80, 0.42, 0.12],
    [0.20, 0.12, 0.08],
    [0.85, 0.75, 0.55],
    [0.35, 0.22, 0.15],
    [0.65, 0.30, 0.30],
    [0.45, 0.40, 0.30],
    [0.92, 0.88, 0.80],
];

impl DocLayer {
    /// The sim layer a style layer belongs to: its `tuft:layer`, else its
    /// name without the `_style` suffix.
    pub fn sim_layer_name(&self) -> String {
        self.sim_layer.clone().unwrap_or_else(|| {
            self.name
                .strip_suffix("_style")
                .unwrap_or(&self.name)
                .to_string()
        })
    }
}

impl Document {
    /// A one-layer document (formats that hold one set of strands).
    /// A document holding only a scalp (a mesh file).
    pub fn mesh_only(format: Format, scalp: PolyMesh, warnings: Vec<String>) -> Self {
        Self {
            format,
            scalp: Some(scalp),
            layers: Vec::new(),
            warnings,
            meters_per_unit: None,
            times: Vec::new(),
            scalp_samples: Vec::new(),
            time_codes_per_second: None,
            emotes: Vec::new(),
            shots: Vec::new(),
            notes: None,
            colors: Vec::new(),
        }
    }

    pub fn single(format: Format, (curves, warnings): (CurveSet, Vec<String>), name: &str) -> Self {
        Self {
            format,
            scalp: None,
            layers: vec![DocLayer {
                name: name.to_string(),
                scope: Scope::Head,
                role: Role::Sim,
                curves,
                sim_layer: None,
                source: None,
                samples: Vec::new(),
                width: None,
            }],
            warnings,
            meters_per_unit: None,
            times: Vec::new(),
            scalp_samples: Vec::new(),
            time_codes_per_second: None,
            emotes: Vec::new(),
            shots: Vec::new(),
            notes: None,
            colors: Vec::new(),
        }
    }

    /// Drops layers without curves, with a warning naming each.
    pub fn drop_empty_layers(&mut self) {
        let mut kept = Vec::with_capacity(self.layers.len());
        for l in self.layers.drain(..) {
            if l.curves.is_empty() {
                self.warnings
                    .push(format!("layer '{}' has no curves; skipped", l.name));
            } else {
                kept.push(l);
            }
        }
        self.layers = kept;
    }

    pub fn curve_count(&self) -> usize {
        self.layers.iter().map(|l| l.curves.len()).sum()
    }

    /// Binds the layers to a scalp (`scalp`, else the file's own) and builds
    /// the groom: sim and render layers become groom layers, style layers
    /// become style-guide lists of their sim layers.
    pub fn into_groom(self, scalp: Option<PolyMesh>) -> Result<LoadedGroom, ReadError> {
        let Document {
            scalp: own,
            layers,
            mut warnings,
            times,
            mut scalp_samples,
            time_codes_per_second,
            colors,
            ..
        } = self;
        if scalp.is_some() && !scalp_samples.is_empty() {
            warnings
                .push("the file's scalp animation was left out: another scalp was given".into());
            scalp_samples.clear();
        }
        let scalp = scalp.or(own).ok_or(ReadError::NoScalp)?;
        let mut layer_samples = Vec::new();
        if !layers.iter().any(|l| l.role == Role::Sim) {
            return Err(ReadError::NoCurves);
        }
        let closest = ClosestPoint::new(&scalp);
        let (lo, hi) = scalp.bounds();
        let diagonal = lo.distance(hi).max(f64::MIN_POSITIVE);
        let mut groom_layers: Vec<Layer> = Vec::new();
        let mut style_layers = Vec::new();
        for l in layers {
            if l.role == Role::Style {
                style_layers.push(l);
                continue;
            }
            let roots = RootBindings::bind(&closest, &l.curves);
            let report = roots.report();
            if report.max_distance > 0.02 * diagonal {
                warnings.push(format!(
                    "layer '{}': roots lie up to {:.3} from the scalp ({:.1} % of its size); bound to the closest point",
                    l.name,
                    report.max_distance,
                    100.0 * report.max_distance / diagonal
                ));
            }
            let density = density_from_roots(&scalp, &roots);
            let file = colors.iter().find(|c| c.layer == l.name);
            let color = file.map_or(PALETTE[groom_layers.len() % PALETTE.len()], |c| c.root);
            layer_samples.push(l.samples);
            groom_layers.push(Layer {
                name: l.name,
                scope: l.scope,
                role: l.role,
                curves: l.curves,
                roots,
                density,
                render_density: if l.role == Role::Sim { 1.0 } else { 0.0 },
                color,
                tip_color: file.map(|c| c.tip),
            });
        }
        let mut style_guides = vec![Vec::new(); groom_layers.len()];
        for s in style_layers {
            let target = s.sim_layer_name();
            let Some(li) = groom_layers
                .iter()
                .position(|g| g.role == Role::Sim && g.name == target)
            else {
                return Err(ReadError::Invalid {
                    what: format!(
                        "style layer '{}' names sim layer '{target}', which the file does not have",
                        s.name
                    ),
                });
            };
            let sims = &groom_layers[li].curves;
            let source = match s.source {
                Some(src) => {
                    if src.len() != s.curves.len() {
                        return Err(ReadError::Invalid {
                            what: format!(
                                "style layer '{}': {} source indices for {} curves",
                                s.name,
                                src.len(),
                                s.curves.len()
                            ),
                        });
                    }
                    if let Some(&bad) = src.iter().find(|&&i| i as usize >= sims.len()) {
                        return Err(ReadError::Invalid {
                            what: format!(
                                "style layer '{}': source {bad} is not a sim guide of '{target}' (it has {})",
                                s.name,
                                sims.len()
                            ),
                        });
                    }
                    src
                }
                None => {
                    warnings.push(format!(
                        "style layer '{}' has no tuft:source; matched each curve to the sim guide with the nearest root",
                        s.name
                    ));
                    (0..s.curves.len())
                        .map(|c| {
                            let r = s.curves.root(c);
                            (0..sims.len())
                                .min_by(|&a, &b| {
                                    sims.root(a)
                                        .distance_squared(r)
                                        .total_cmp(&sims.root(b).distance_squared(r))
                                })
                                .unwrap_or(0) as u32
                        })
                        .collect()
                }
            };
            let mut sorted = source.clone();
            sorted.sort_unstable();
            sorted.dedup();
            if sorted.len() != source.len() {
                warnings.push(format!(
                    "style layer '{}': {} duplicate source(s) merged",
                    s.name,
                    source.len() - sorted.len()
                ));
            }
            style_guides[li] = sorted;
        }
        let groom = Groom::new(scalp, groom_layers)?;
        let animation = if times.is_empty() {
            GroomAnimation::default()
        } else {
            GroomAnimation {
                times,
                fps: time_codes_per_second.unwrap_or(24.0),
                scalp: scalp_samples,
                layers: layer_samples,
            }
        };
        Ok(LoadedGroom {
            groom,
            style_guides,
            warnings,
            animation,
        })
    }

    /// The document of a groom: its scalp, each layer with `points` in place
    /// of its own where given (moved sim guides), and a style layer
    /// `<layer>_style` for every layer with style guides, holding its source
    /// sim guides' points (which equal the sculpts once moved: invariant I2).
    pub fn from_groom(
        groom: &Groom,
        style_guides: &[Vec<u32>],
        points: Option<&[Vec<f32>]>,
    ) -> Result<Self, ReadError> {
        let mut layers = Vec::new();
        for (li, l) in groom.layers.iter().enumerate() {
            let curves = match points.and_then(|p| p.get(li)) {
                Some(p) => {
                    CurveSet::new(l.curves.offsets().to_vec(), p.clone()).map_err(|error| {
                        ReadError::Curves {
                            layer: l.name.clone(),
                            error,
                        }
                    })?
                }
                None => l.curves.clone(),
            };
            let style = style_guides.get(li).cloned().unwrap_or_default();
            let style_layer = if style.is_empty() {
                None
            } else {
                let mut offsets = vec![0u32];
                let mut pts = Vec::new();
                for &s in &style {
                    let o = curves.offsets()[s as usize] as usize;
                    let n = curves.curve_len(s as usize);
                    pts.extend_from_slice(&curves.points()[3 * o..3 * (o + n)]);
                    offsets.push((pts.len() / 3) as u32);
                }
                Some(DocLayer {
                    name: format!("{}_style", l.name),
                    scope: l.scope,
                    role: Role::Style,
                    curves: CurveSet::new(offsets, pts).map_err(|error| ReadError::Curves {
                        layer: l.name.clone(),
                        error,
                    })?,
                    sim_layer: Some(l.name.clone()),
                    source: Some(style),
                    samples: Vec::new(),
                    width: None,
                })
            };
            layers.push(DocLayer {
                name: l.name.clone(),
                scope: l.scope,
                role: l.role,
                curves,
                sim_layer: None,
                source: None,
                samples: Vec::new(),
                width: None,
            });
            layers.extend(style_layer);
        }
        Ok(Self {
            format: Format::Usda,
            scalp: Some(groom.scalp.clone()),
            layers,
            warnings: Vec::new(),
            meters_per_unit: None,
            times: Vec::new(),
            scalp_samples: Vec::new(),
            time_codes_per_second: None,
            emotes: Vec::new(),
            shots: Vec::new(),
            notes: None,
            colors: groom
                .layers
                .iter()
                .filter_map(|l| {
                    l.tip_color.map(|tip| StrandColors {
                        layer: l.name.clone(),
                        root: l.color,
                        tip,
                    })
                })
                .collect(),
        })
    }
}

impl Document {
    /// Carries `anim` into a document made by [`Document::from_groom`]: its
    /// time codes, the scalp's samples, each groom layer's samples (`points`
    /// in their place where given, per groom layer and frame) and each style
    /// layer's, which are its source sim guides' points at every frame.
    pub fn set_animation(&mut self, anim: &GroomAnimation, points: Option<&[Vec<Vec<f32>>]>) {
        if anim.is_empty() {
            return;
        }
        self.times = anim.times.clone();
        self.time_codes_per_second = Some(anim.fps);
        self.scalp_samples = anim.scalp.clone();
        let layers = points.unwrap_or(&anim.layers);
        let mut gi = 0usize;
        // The last sim layer seen: style layers follow theirs (from_groom's order).
        let mut sim: (Vec<u32>, Vec<Vec<f32>>) = (Vec::new(), Vec::new());
        for l in &mut self.layers {
            if l.role == Role::Style {
                let src = l.source.clone().unwrap_or_default();
                let offs = &sim.0;
                l.samples = sim
                    .1
                    .iter()
                    .map(|frame| {
                        let mut out = Vec::new();
                        for &s in &src {
                            let (a, b) = (offs[s as usize] as usize, offs[s as usize + 1] as usize);
                            out.extend_from_slice(&frame[3 * a..3 * b]);
                        }
                        out
                    })
                    .collect();
                continue;
            }
            l.samples = layers.get(gi).cloned().unwrap_or_default();
            if l.role == Role::Sim {
                sim = (l.curves.offsets().to_vec(), l.samples.clone());
            }
            gi += 1;
        }
    }
}

/// Render-hair density from where the roots are: 1 on the vertices of every
/// face that holds a root and on their one-ring, 0 elsewhere.
fn density_from_roots(scalp: &PolyMesh, roots: &RootBindings) -> Vec<f32> {
    let topo = scalp.topology();
    let mut hit = vec![false; scalp.vertex_count()];
    for &t in &roots.triangle {
        for &v in topo.face(scalp.triangle_face(t as usize) as usize) {
            hit[v as usize] = true;
        }
    }
    let mut density = vec![0.0f32; scalp.vertex_count()];
    for f in 0..topo.face_count() {
        let face = topo.face(f);
        if face.iter().any(|&v| hit[v as usize]) {
            for &v in face {
                density[v as usize] = 1.0;
            }
        }
    }
    density
}
