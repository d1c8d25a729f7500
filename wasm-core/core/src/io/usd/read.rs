//! Reading a layer: every `BasisCurves` prim becomes a document layer, every
//! mesh a scalp candidate; time samples become the animation.

use super::*;
use crate::io::StrandColors;

pub fn read(bytes: &[u8], format: Format) -> Result<Document, ReadError> {
    let data = open(bytes, format)?;
    let data: &dyn AbstractData = data.as_ref();
    let mut warnings = Vec::new();
    let mut meshes: Vec<FoundMesh> = Vec::new();
    let mut layers: Vec<DocLayer> = Vec::new();
    let mut times = Times::default();
    let mut gathered = super::emotes::Gathered::default();
    let mut colors: Vec<StrandColors> = Vec::new();
    // Depth-first in authored order, carrying the parent's world transform
    // and the nearest scope-named ancestor.
    let mut stack: Vec<(sdf::Path, DMat4, Scope)> = Vec::new();
    let root = sdf::Path::abs_root();
    push_children(data, &root, DMat4::IDENTITY, Scope::Head, &mut stack)?;
    let mut visited = 0usize;
    while let Some((path, parent, scope)) = stack.pop() {
        visited += 1;
        if visited > 1_000_000 {
            return Err(ReadError::CountTooLarge {
                what: "USD prims".into(),
                count: visited as u64,
                available: 1_000_000,
            });
        }
        if matches!(
            field(data, &path, FieldKey::Specifier.as_str())?,
            Some(Value::Specifier(Specifier::Class))
        ) || matches!(
            field(data, &path, FieldKey::Active.as_str())?,
            Some(Value::Bool(false))
        ) {
            continue;
        }
        let name = path.name().unwrap_or_default().to_string();
        let scope = Scope::parse(&name.to_ascii_lowercase()).unwrap_or(scope);
        let (local, reset) = local_xform(data, &path, &mut warnings)?;
        let world = if reset { local } else { parent * local };
        let type_name = field(data, &path, FieldKey::TypeName.as_str())?
            .as_ref()
            .and_then(token)
            .unwrap_or_default();
        let role_attr = attr(data, &path, "tuft:role")?.and_then(|(v, _)| token(&v));
        if role_attr.as_deref() == Some("shot") {
            gathered.shot(data, &path, &mut warnings)?;
            continue;
        }
        let emote = role_attr.as_deref() == Some("emote");
        match type_name.as_str() {
            "Mesh" => {
                if let Some((raw, samples)) = read_mesh_prim(data, &path, &world, &mut times)? {
                    meshes.push(FoundMesh {
                        path: path.as_str().to_string(),
                        raw,
                        marked: role_attr.as_deref() == Some("scalp"),
                        samples,
                    });
                }
            }
            "BasisCurves" => {
                let (curves, skipped, samples) = read_curves_prim(data, &path, &world, &mut times)?;
                let role = match role_attr.as_deref() {
                    Some("emote") => Role::Style,
                    Some(r) => Role::parse(r).ok_or_else(|| ReadError::Invalid {
                        what: format!("{path}: tuft:role '{r}' is not sim, style or render"),
                    })?,
                    None => Role::Sim,
                };
                let scope = match attr(data, &path, "tuft:scope")?.and_then(|(v, _)| token(&v)) {
                    Some(s) => Scope::parse(&s).ok_or_else(|| ReadError::Invalid {
                        what: format!("{path}: tuft:scope '{s}' is not head, eye, face or body"),
                    })?,
                    None => scope,
                };
                let sim_layer = attr(data, &path, "tuft:layer")?.and_then(|(v, _)| token(&v));
                let source = match attr(data, &path, "primvars:tuft:source")? {
                    Some((v, _)) => {
                        let s = ints(v).ok_or_else(|| ReadError::Invalid {
                            what: format!("{path}: primvars:tuft:source is not an int array"),
                        })?;
                        if let Some(bad) = s.iter().find(|&&i| i < 0 || i > u32::MAX as i64) {
                            return Err(ReadError::Invalid {
                                what: format!("{path}: primvars:tuft:source has index {bad}"),
                            });
                        }
                        Some(s.into_iter().map(|i| i as u32).collect::<Vec<u32>>())
                    }
                    None => None,
                };
                if skipped > 0 {
                    warnings.push(format!(
                        "{path}: {skipped} curve(s) with fewer than 2 points skipped"
                    ));
                }
                if let (Some(src), true) = (&source, skipped > 0) {
                    if src.len() != curves.len() {
                        return Err(ReadError::Invalid {
                            what: format!("{path}: curves with fewer than 2 points break primvars:tuft:source"),
                        });
                    }
                }
                if role != Role::Style && !emote {
                    if let Some((root, tip)) = display_color(data, &path, &mut warnings)? {
                        colors.push(StrandColors {
                            layer: name.clone(),
                            root,
                            tip,
                        });
                    }
                }
                let layer = DocLayer {
                    name,
                    scope,
                    role,
                    curves,
                    sim_layer,
                    source,
                    samples,
                    width: None,
                };
                if emote {
                    gathered.emote_layer(&path, layer);
                } else {
                    layers.push(layer);
                }
            }
            _ => {}
        }
        push_children(data, &path, world, scope, &mut stack)?;
    }
    let (scalp, mut scalp_samples) = match pick_scalp(meshes, &layers, &mut warnings)? {
        Some((m, s)) => (Some(m), s),
        None => (None, Vec::new()),
    };
    if let Some(m) = &scalp {
        if scalp_samples
            .first()
            .is_some_and(|s| s.len() != m.as_read().1.len())
        {
            warnings.push(
                "the scalp's time samples were left out: repairing the mesh changed its vertices"
                    .into(),
            );
            scalp_samples.clear();
        }
    }
    let time_codes_per_second = match field(data, &root, "timeCodesPerSecond")? {
        Some(Value::Double(f)) if f.is_finite() && f > 0.0 => Some(f),
        Some(Value::Float(f)) if f.is_finite() && f > 0.0 => Some(f as f64),
        _ => None,
    };
    if !times.times.is_empty() {
        warnings.push(format!(
            "animation: {} time samples from {} to {}",
            times.times.len(),
            times.times[0],
            times.times[times.times.len() - 1]
        ));
    }
    let meters_per_unit = match field(data, &root, "metersPerUnit")? {
        Some(Value::Double(m)) if m.is_finite() && m > 0.0 => Some(m),
        Some(Value::Float(m)) if m.is_finite() && m > 0.0 => Some(m as f64),
        _ => None,
    };
    let (emotes, shots) = gathered.finish(data, &mut warnings)?;
    // Review notes: `customData["tuftNotes"]` on /Groom (see `notes`).
    let notes = match sdf::Path::new("/Groom")
        .ok()
        .map(|p| field(data, &p, FieldKey::CustomData.as_str()))
    {
        Some(Ok(Some(Value::Dictionary(d)))) => {
            match d.get("tuftNotes").map(super::notes::from_usd) {
                Some(Some(json)) => Some(json),
                Some(None) => {
                    warnings.push(
                        "/Groom: customData tuftNotes holds no notes Tuft can read; left out"
                            .into(),
                    );
                    None
                }
                None => None,
            }
        }
        Some(Err(e)) => return Err(e),
        _ => None,
    };
    Ok(Document {
        format,
        scalp,
        layers,
        warnings,
        meters_per_unit,
        times: times.times,
        scalp_samples,
        time_codes_per_second,
        emotes,
        shots,
        notes,
        colors,
    })
}

/// A layer's strand colours at the roots and at the tips (linear RGB).
type RootTip = ([f32; 3], [f32; 3]);

/// A layer's strand colours from `primvars:displayColor`: one for all (constant), one per curve
/// (uniform), or one per control vertex (vertex, varying) — the mean at the roots and at the
/// tips, clamped to [0, 1]. `None` (with a warning when it is unreadable) where it has none.
fn display_color(
    data: &dyn AbstractData,
    path: &sdf::Path,
    warnings: &mut Vec<String>,
) -> Result<Option<RootTip>, ReadError> {
    let Some((v, _)) = attr(data, path, "primvars:displayColor")? else {
        return Ok(None);
    };
    let Some(c) = points3(v) else {
        warnings.push(format!(
            "{path}: primvars:displayColor is not a colour array; the layer's own colour is used"
        ));
        return Ok(None);
    };
    if c.is_empty() {
        return Ok(None);
    }
    let counts = int_array(data, path, "curveVertexCounts", "BasisCurves")?;
    let total: i64 = counts.iter().sum();
    let mean = |xs: &mut dyn Iterator<Item = DVec3>| {
        let (s, n) = xs.fold((DVec3::ZERO, 0usize), |(s, n), x| (s + x, n + 1));
        s / n.max(1) as f64
    };
    let (root, tip) = if c.len() == 1 {
        (c[0], c[0])
    } else if c.len() == counts.len() {
        let m = mean(&mut c.iter().copied());
        (m, m)
    } else if c.len() as i64 == total {
        let mut starts = Vec::with_capacity(counts.len());
        let mut at = 0usize;
        for &n in &counts {
            if n > 0 {
                starts.push((at, at + n as usize - 1));
            }
            at += n.max(0) as usize;
        }
        (
            mean(&mut starts.iter().map(|&(s, _)| c[s])),
            mean(&mut starts.iter().map(|&(_, e)| c[e])),
        )
    } else {
        warnings.push(format!(
            "{path}: primvars:displayColor has {} values for {} curves of {total} vertices; the layer's own colour is used",
            c.len(),
            counts.len()
        ));
        return Ok(None);
    };
    let rgb = |p: DVec3| {
        [p.x, p.y, p.z].map(|x| {
            if x.is_finite() {
                x.clamp(0.0, 1.0) as f32
            } else {
                0.5
            }
        })
    };
    Ok(Some((rgb(root), rgb(tip))))
}

pub(super) fn push_children(
    data: &dyn AbstractData,
    path: &sdf::Path,
    world: DMat4,
    scope: Scope,
    stack: &mut Vec<(sdf::Path, DMat4, Scope)>,
) -> Result<(), ReadError> {
    if let Some(Value::TokenVec(children)) = field(data, path, ChildrenKey::PrimChildren.as_str())?
    {
        for c in children.iter().rev() {
            if let Ok(p) = path.append_path(c.as_str()) {
                if data.has_spec(&p) {
                    stack.push((p, world, scope));
                }
            }
        }
    }
    Ok(())
}

/// Points (xyz, world) at each time code.
pub(super) type Samples = Vec<Vec<f32>>;

/// A prim's points at rest and over time.
pub(super) struct PointsAttr {
    /// The default value, else the first time sample.
    rest: Vec<DVec3>,
    /// Every time sample, when the points are animated (a default and
    /// samples, or two samples or more).
    samples: Vec<(f64, Vec<DVec3>)>,
}

/// A point-based prim's `points` (`None` when it has none).
pub(super) fn read_points(
    data: &dyn AbstractData,
    path: &sdf::Path,
) -> Result<Option<PointsAttr>, ReadError> {
    let bad = || ReadError::Invalid {
        what: format!("{path}: points is not a point3f[] array"),
    };
    let Ok(p) = path.append_property("points") else {
        return Ok(None);
    };
    if !data.has_spec(&p) {
        return Ok(None);
    }
    let default = match field(data, &p, FieldKey::Default.as_str())? {
        Some(Value::ValueBlock | Value::None) | None => None,
        Some(v) => Some(points3(v).ok_or_else(bad)?),
    };
    let mut samples = Vec::new();
    if let Some(Value::TimeSamples(ts)) = field(data, &p, FieldKey::TimeSamples.as_str())? {
        for (t, v) in ts {
            if !t.is_finite() {
                return Err(ReadError::Invalid {
                    what: format!("{path}: points has a time sample at time {t}"),
                });
            }
            samples.push((t, points3(v).ok_or_else(bad)?));
        }
    }
    samples.sort_by(|a, b| a.0.total_cmp(&b.0));
    let rest = match default {
        Some(d) => d,
        None => match samples.first() {
            Some((_, p)) => p.clone(),
            None => return Ok(None),
        },
    };
    if samples.len() == 1 && default_is_sample(&rest, &samples[0].1) {
        samples.clear();
    }
    if let Some((t, s)) = samples.iter().find(|(_, s)| s.len() != rest.len()) {
        return Err(ReadError::Invalid {
            what: format!(
                "{path}: points at time {t} has {} points, the rest {} (Tuft reads animations of a fixed topology)",
                s.len(),
                rest.len()
            ),
        });
    }
    Ok(Some(PointsAttr { rest, samples }))
}

pub(super) fn default_is_sample(a: &[DVec3], b: &[DVec3]) -> bool {
    a == b
}

/// The animation of a document being read: its time codes (the first
/// animated prim's) and checks that every other animated prim agrees.
#[derive(Default)]
pub(super) struct Times {
    times: Vec<f64>,
    first: String,
}

impl Times {
    fn take(&mut self, path: &sdf::Path, samples: &[(f64, Vec<DVec3>)]) -> Result<(), ReadError> {
        if samples.is_empty() {
            return Ok(());
        }
        let t: Vec<f64> = samples.iter().map(|(t, _)| *t).collect();
        if self.times.is_empty() {
            self.times = t;
            self.first = path.as_str().to_string();
        } else if self.times != t {
            return Err(ReadError::Invalid {
                what: format!(
                    "{path}: time samples at {} times from {} to {}, but {} has {} from {} to {} (Tuft reads animations on one set of time codes)",
                    t.len(),
                    t[0],
                    t[t.len() - 1],
                    self.first,
                    self.times.len(),
                    self.times[0],
                    self.times[self.times.len() - 1]
                ),
            });
        }
        Ok(())
    }
}

pub(super) fn read_mesh_prim(
    data: &dyn AbstractData,
    path: &sdf::Path,
    world: &DMat4,
    times: &mut Times,
) -> Result<Option<(RawMesh, Samples)>, ReadError> {
    let Some(PointsAttr { rest: pts, samples }) = read_points(data, path)? else {
        return Ok(None);
    };
    times.take(path, &samples)?;
    let samples = samples
        .iter()
        .map(|(_, p)| transform_points(world, p, path))
        .collect::<Result<Vec<_>, _>>()?;
    let counts = int_array(data, path, "faceVertexCounts", "Mesh")?;
    let indices = int_array(data, path, "faceVertexIndices", "Mesh")?;
    check_counts(
        path,
        "faceVertexCounts",
        &counts,
        indices.len(),
        "faceVertexIndices",
    )?;
    let mut raw = RawMesh {
        positions: transform_points(world, &pts, path)?,
        ..RawMesh::default()
    };
    raw.face_offsets.push(0);
    let mut k = 0usize;
    for (f, &c) in counts.iter().enumerate() {
        for _ in 0..c {
            let v = indices[k];
            k += 1;
            if v < 0 || v as usize >= pts.len() {
                return Err(ReadError::Invalid {
                    what: format!(
                        "{path}: face {f} refers to point {v}, but there are {}",
                        pts.len()
                    ),
                });
            }
            raw.face_vertices.push(v as u32);
        }
        raw.end_face();
    }
    // A left-handed mesh flips its winding so normals point the same way.
    if let Some(Value::Token(o)) = attr(data, path, "orientation")?.map(|(v, _)| v) {
        if o.as_str() == "leftHanded" {
            for w in raw.face_offsets.windows(2) {
                raw.face_vertices[w[0] as usize..w[1] as usize].reverse();
            }
        }
    }
    Ok(Some((raw, samples)))
}

/// Reads one BasisCurves prim; returns its curves and how many were skipped
/// for having fewer than two points.
pub(super) fn read_curves_prim(
    data: &dyn AbstractData,
    path: &sdf::Path,
    world: &DMat4,
    times: &mut Times,
) -> Result<(crate::CurveSet, usize, Vec<Vec<f32>>), ReadError> {
    let Some(PointsAttr { rest: pts, samples }) = read_points(data, path)? else {
        return Ok((crate::CurveSet::empty(), 0, Vec::new()));
    };
    times.take(path, &samples)?;
    let counts = int_array(data, path, "curveVertexCounts", "BasisCurves")?;
    check_counts(path, "curveVertexCounts", &counts, pts.len(), "points")?;
    let get_token = |name: &str, default: &str| -> Result<String, ReadError> {
        Ok(attr(data, path, name)?
            .and_then(|(v, _)| token(&v))
            .unwrap_or_else(|| default.to_string()))
    };
    let ty = get_token("type", "cubic")?;
    let basis = get_token("basis", "bezier")?;
    let wrap = get_token("wrap", "nonperiodic")?;
    if ty != "linear" && ty != "cubic" {
        return Err(ReadError::Unsupported {
            what: format!("{path}: curve type '{ty}'"),
        });
    }
    if ty == "cubic" && !["bezier", "bspline", "catmullRom"].contains(&basis.as_str()) {
        return Err(ReadError::Unsupported {
            what: format!(
                "{path}: cubic basis '{basis}' (Tuft reads bezier, bspline and catmullRom)"
            ),
        });
    }
    let evaluate = |pts: &[DVec3]| -> Result<(crate::CurveSet, usize), ReadError> {
        let world_pts = transform_points(world, pts, path)?;
        let mut out = Strands::with_capacity(counts.len(), pts.len());
        let mut start = 0usize;
        for &c in &counts {
            let c = c as usize;
            let range = &world_pts[3 * start..3 * (start + c)];
            if ty == "linear" || c < 2 {
                out.push(range)?;
            } else {
                let cv: Vec<DVec3> = range
                    .chunks_exact(3)
                    .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
                    .collect();
                let ev: Vec<f32> = evaluate_cubic(&basis, &wrap, &cv)
                    .iter()
                    .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32])
                    .collect();
                out.push(&ev)?;
            }
            start += c;
        }
        let skipped = out.skipped_short;
        let (curves, _) = out.into_curves();
        Ok((curves, skipped))
    };
    let (curves, skipped) = evaluate(&pts)?;
    let mut frames = Vec::with_capacity(samples.len());
    for (t, p) in &samples {
        let (c, _) = evaluate(p)?;
        if c.offsets() != curves.offsets() {
            return Err(ReadError::Invalid {
                what: format!("{path}: the curves at time {t} have another layout than at rest"),
            });
        }
        frames.push(c.points().to_vec());
    }
    Ok((curves, skipped, frames))
}
