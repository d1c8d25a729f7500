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
}

/// A groom ready for the numerics: the [`Groom`], its style guides per layer
/// (sorted sim-guide indices, as the style mover takes them), and the
/// warnings of binding it.
#[derive(Clone, Debug)]
pub struct LoadedGroom {
    pub groom: Groom,
    pub style_guides: Vec<Vec<u32>>,
    pub warnings: Vec<String>,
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
            }],
            warnings,
            meters_per_unit: None,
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
            ..
        } = self;
        let scalp = scalp.or(own).ok_or(ReadError::NoScalp)?;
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
            let color = PALETTE[groom_layers.len() % PALETTE.len()];
            groom_layers.push(Layer {
                name: l.name,
                scope: l.scope,
                role: l.role,
                curves: l.curves,
                roots,
                density,
                render_density: if l.role == Role::Sim { 1.0 } else { 0.0 },
                color,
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
        Ok(LoadedGroom {
            groom,
            style_guides,
            warnings,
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
                })
            };
            layers.push(DocLayer {
                name: l.name.clone(),
                scope: l.scope,
                role: l.role,
                curves,
                sim_layer: None,
                source: None,
            });
            layers.extend(style_layer);
        }
        Ok(Self {
            format: Format::Usda,
            scalp: Some(groom.scalp.clone()),
            layers,
            warnings: Vec::new(),
            meters_per_unit: None,
        })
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
