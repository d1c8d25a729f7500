//! USD `.usda`, `.usdc` and `.usdz` through the `openusd` crate, at the
//! layer level (one file, no composition arcs to other files).
//!
//! Reading follows the Tuft convention (README, "The Tuft USD convention")
//! and also takes foreign files: every `BasisCurves` prim becomes a layer
//! named after the prim, its scope from the nearest ancestor named head, eye,
//! face or body (else head); cubic curves (bezier, bspline, catmullRom) are
//! evaluated to points; the mesh marked `tuft:role = "scalp"`, else the mesh
//! the curve roots lie closest to, is the scalp. Transforms (`xformOp:*`) are
//! applied, so points come out in world space.

use std::io::Cursor;

use glam::{DMat4, DQuat, DVec3};
use openusd::sdf::{self, AbstractData, ChildrenKey, FieldKey, Specifier, Value};

use super::document::{DocLayer, Document};
use super::mesh_repair::RawMesh;
use super::scalp::{pick_scalp, FoundMesh};
use super::strands::Strands;
use super::{Format, ReadError};
use crate::groom::{Role, Scope};

fn usd_error(e: impl std::fmt::Display) -> ReadError {
    // anyhow's alternate form carries the cause chain on one line.
    ReadError::Invalid {
        what: format!("USD: {e:#}"),
    }
}

/// Opens the layer data of a USD file of any of the three encodings.
fn open(bytes: &[u8], format: Format) -> Result<Box<dyn AbstractData>, ReadError> {
    match format {
        Format::Usda => {
            let text = std::str::from_utf8(bytes).map_err(|e| ReadError::Invalid {
                what: format!("USD text is not UTF-8 (byte {})", e.valid_up_to()),
            })?;
            check_array_nesting(text)?;
            Ok(Box::new(openusd::usda::parse(text).map_err(usd_error)?))
        }
        Format::Usdc => {
            check_crate_header(bytes)?;
            Ok(Box::new(
                openusd::usdc::CrateData::open(Cursor::new(bytes.to_vec()), true)
                    .map_err(usd_error)?,
            ))
        }
        Format::Usdz => {
            let mut archive = openusd::usdz::Archive::from_reader(Cursor::new(bytes.to_vec()))
                .map_err(usd_error)?;
            archive.read_first_layer().map_err(usd_error)
        }
        other => Err(ReadError::Unsupported {
            what: format!("{} is not a USD encoding", other.name()),
        }),
    }
}

/// Deepest `[` nesting accepted in USD text. USD values nest arrays at most
/// once (`[(x, y, z), …]`); openusd 0.6's parser takes time and memory
/// exponential in the depth (found by fuzzing: 30 levels took 5 s and 440 MB).
const MAX_ARRAY_NESTING: usize = 8;

/// Rejects USD text whose `[` brackets (outside strings and comments) nest
/// deeper than [`MAX_ARRAY_NESTING`], before the parser sees it.
fn check_array_nesting(text: &str) -> Result<(), ReadError> {
    let b = text.as_bytes();
    let (mut i, mut depth, mut line) = (0usize, 0usize, 1usize);
    while i < b.len() {
        match b[i] {
            b'\n' => line += 1,
            b'#' if i > 0 => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            q @ (b'"' | b'\'') => {
                let triple = b.len() >= i + 3 && b[i + 1] == q && b[i + 2] == q;
                i += if triple { 3 } else { 1 };
                while i < b.len() {
                    if b[i] == b'\\' {
                        i += 2;
                        continue;
                    }
                    if b[i] == b'\n' {
                        line += 1;
                    }
                    if b[i] == q
                        && (!triple || (b.len() >= i + 3 && b[i + 1] == q && b[i + 2] == q))
                    {
                        i += if triple { 3 } else { 1 };
                        break;
                    }
                    i += 1;
                }
                continue;
            }
            b'[' => {
                depth += 1;
                if depth > MAX_ARRAY_NESTING {
                    return Err(ReadError::Syntax {
                        line,
                        message: format!(
                            "'[' nested more than {MAX_ARRAY_NESTING} deep: not a USD value"
                        ),
                    });
                }
            }
            b']' => depth = depth.saturating_sub(1),
            _ => {}
        }
        i += 1;
    }
    Ok(())
}

/// Checks a `.usdc` bootstrap header before openusd reads it: the magic,
/// a crate version openusd implements (0.4.0 or newer: older versions reach
/// unimplemented code in openusd 0.6) and a table of contents inside the file.
fn check_crate_header(bytes: &[u8]) -> Result<(), ReadError> {
    let mut r = super::binary::Bytes::new(bytes);
    let magic = r.take(8, "USD crate magic")?;
    if magic != b"PXR-USDC" {
        return Err(ReadError::BadMagic {
            format: "USD crate (.usdc)",
            expected: "'PXR-USDC'".into(),
            found: String::from_utf8_lossy(magic).into_owned(),
        });
    }
    let v = r.take(8, "USD crate version")?;
    if (v[0], v[1]) < (0, 4) {
        return Err(ReadError::Unsupported {
            what: format!("USD crate version {}.{}.{} (Tuft reads 0.4.0 and newer; re-save the file with a current USD)", v[0], v[1], v[2]),
        });
    }
    let toc = r.u32("USD crate table of contents offset")? as u64
        | (r.u32("USD crate table of contents offset")? as u64) << 32;
    if toc < 88 || toc.saturating_add(8) > bytes.len() as u64 {
        return Err(ReadError::Invalid {
            what: format!(
                "USD crate table of contents at byte {toc} is outside the {}-byte file",
                bytes.len()
            ),
        });
    }
    Ok(())
}

/// A prim's field, `None` when absent; an error when the file's data for it
/// cannot be decoded.
fn field(
    data: &dyn AbstractData,
    path: &sdf::Path,
    name: &str,
) -> Result<Option<Value>, ReadError> {
    data.try_field(path, name)
        .map(|v| v.map(|v| v.into_owned()))
        .map_err(|e| ReadError::Invalid {
            what: format!("USD: {path}: field '{name}' cannot be read: {e}"),
        })
}

/// An attribute's value: its default, else its first time sample (the flag
/// says which).
fn attr(
    data: &dyn AbstractData,
    prim: &sdf::Path,
    name: &str,
) -> Result<Option<(Value, bool)>, ReadError> {
    let Ok(p) = prim.append_property(name) else {
        return Ok(None);
    };
    if !data.has_spec(&p) {
        return Ok(None);
    }
    if let Some(v) = field(data, &p, FieldKey::Default.as_str())? {
        if !matches!(v, Value::ValueBlock | Value::None) {
            return Ok(Some((v, false)));
        }
    }
    Ok(match field(data, &p, FieldKey::TimeSamples.as_str())? {
        Some(Value::TimeSamples(s)) => s.into_iter().next().map(|(_, v)| (v, true)),
        _ => None,
    })
}

fn token(v: &Value) -> Option<String> {
    match v {
        Value::Token(t) => Some(t.as_str().to_string()),
        Value::String(s) => Some(s.clone()),
        _ => None,
    }
}

fn ints(v: Value) -> Option<Vec<i64>> {
    Some(match v {
        Value::IntVec(v) => v.into_iter().map(i64::from).collect(),
        Value::UintVec(v) => v.into_iter().map(i64::from).collect(),
        Value::Int64Vec(v) => v,
        _ => return None,
    })
}

fn points3(v: Value) -> Option<Vec<DVec3>> {
    Some(match v {
        Value::Vec3fVec(v) => v
            .into_iter()
            .map(|p| DVec3::new(p.x as f64, p.y as f64, p.z as f64))
            .collect(),
        Value::Vec3dVec(v) => v.into_iter().map(|p| DVec3::new(p.x, p.y, p.z)).collect(),
        Value::Vec3hVec(v) => v
            .into_iter()
            .map(|p| DVec3::new(p.x.to_f64(), p.y.to_f64(), p.z.to_f64()))
            .collect(),
        _ => return None,
    })
}

fn vec3(v: &Value) -> Option<DVec3> {
    match v {
        Value::Vec3f(p) => Some(DVec3::new(p.x as f64, p.y as f64, p.z as f64)),
        Value::Vec3d(p) => Some(DVec3::new(p.x, p.y, p.z)),
        Value::Vec3h(p) => Some(DVec3::new(p.x.to_f64(), p.y.to_f64(), p.z.to_f64())),
        _ => None,
    }
}

fn scalar(v: &Value) -> Option<f64> {
    match v {
        Value::Float(x) => Some(*x as f64),
        Value::Double(x) => Some(*x),
        Value::Half(x) => Some(x.to_f64()),
        _ => None,
    }
}

/// The local transform of a prim from its `xformOpOrder`, and whether it
/// resets the parent's transform. Column-vector convention: the first op in
/// the order is the outermost.
fn local_xform(
    data: &dyn AbstractData,
    prim: &sdf::Path,
    warnings: &mut Vec<String>,
) -> Result<(DMat4, bool), ReadError> {
    let Some((Value::TokenVec(order), _)) = attr(data, prim, "xformOpOrder")? else {
        return Ok((DMat4::IDENTITY, false));
    };
    let mut m = DMat4::IDENTITY;
    let mut reset = false;
    for op in order {
        let op = op.as_str();
        if op == "!resetXformStack!" {
            reset = true;
            m = DMat4::IDENTITY;
            continue;
        }
        let (invert, name) = match op.strip_prefix("!invert!") {
            Some(n) => (true, n),
            None => (false, op),
        };
        let Some((v, _)) = attr(data, prim, name)? else {
            warnings.push(format!("{prim}: xformOp '{name}' has no value; ignored"));
            continue;
        };
        let kind = name.strip_prefix("xformOp:").unwrap_or(name);
        let kind = kind.split(':').next().unwrap_or(kind);
        let deg = |x: f64| x.to_radians();
        let op_m = match kind {
            "translate" => vec3(&v).map(DMat4::from_translation),
            "scale" => vec3(&v).map(DMat4::from_scale),
            "rotateX" => scalar(&v).map(|a| DMat4::from_rotation_x(deg(a))),
            "rotateY" => scalar(&v).map(|a| DMat4::from_rotation_y(deg(a))),
            "rotateZ" => scalar(&v).map(|a| DMat4::from_rotation_z(deg(a))),
            "rotateXYZ" | "rotateXZY" | "rotateYXZ" | "rotateYZX" | "rotateZXY" | "rotateZYX" => {
                vec3(&v).map(|r| {
                    let axes = &kind[6..];
                    let mut rm = DMat4::IDENTITY;
                    // The first named axis is applied first (innermost).
                    for ax in axes.chars() {
                        let a = match ax {
                            'X' => DMat4::from_rotation_x(deg(r.x)),
                            'Y' => DMat4::from_rotation_y(deg(r.y)),
                            _ => DMat4::from_rotation_z(deg(r.z)),
                        };
                        rm = a * rm;
                    }
                    rm
                })
            }
            "orient" => match &v {
                Value::Quatf(q) => Some(DMat4::from_quat(
                    DQuat::from_xyzw(q.x as f64, q.y as f64, q.z as f64, q.w as f64).normalize(),
                )),
                Value::Quatd(q) => Some(DMat4::from_quat(
                    DQuat::from_xyzw(q.x, q.y, q.z, q.w).normalize(),
                )),
                _ => None,
            },
            // USD matrices are row-major for row vectors: as a flat array
            // they are the column-major form of the column-vector matrix.
            "transform" => match &v {
                Value::Matrix4d(mat) => Some(DMat4::from_cols_array(&mat.0)),
                _ => None,
            },
            _ => None,
        };
        match op_m {
            Some(om) => m *= if invert { om.inverse() } else { om },
            None => warnings.push(format!(
                "{prim}: xformOp '{name}' is not supported; ignored"
            )),
        }
    }
    Ok((m, reset))
}

/// Samples of one cubic span per basis, in column-vector form: the point
/// at parameter t is Σ_k b_k(t) P_k for the span's four control points.
fn cubic_weights(basis: &str, t: f64) -> [f64; 4] {
    let (t2, t3) = (t * t, t * t * t);
    let s = 1.0 - t;
    match basis {
        "bezier" => [s * s * s, 3.0 * s * s * t, 3.0 * s * t2, t3],
        "bspline" => [
            s * s * s / 6.0,
            (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
            (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
            t3 / 6.0,
        ],
        // catmullRom
        _ => [
            0.5 * (-t3 + 2.0 * t2 - t),
            0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
            0.5 * (-3.0 * t3 + 4.0 * t2 + t),
            0.5 * (t3 - t2),
        ],
    }
}

/// Samples per cubic span when cubic curves are evaluated to points.
pub const CUBIC_SAMPLES: usize = 4;

/// Evaluates one cubic curve (`cv` control points) to points.
fn evaluate_cubic(basis: &str, wrap: &str, cv: &[DVec3]) -> Vec<DVec3> {
    let n = cv.len();
    let mut pts = Vec::new();
    if basis == "bezier" {
        // Spans share end points: 4, 7, 10, ... control points.
        if n < 4 {
            return cv.to_vec();
        }
        let spans = (n - 1) / 3;
        for s in 0..spans {
            let p = &cv[3 * s..3 * s + 4];
            for k in 0..CUBIC_SAMPLES {
                let w = cubic_weights(basis, k as f64 / CUBIC_SAMPLES as f64);
                pts.push(p[0] * w[0] + p[1] * w[1] + p[2] * w[2] + p[3] * w[3]);
            }
        }
        pts.push(cv[3 * spans]);
        return pts;
    }
    // bspline / catmullRom: "pinned" repeats the end points so the curve
    // reaches them; "periodic" wraps around.
    let mut c: Vec<DVec3> = cv.to_vec();
    if wrap == "pinned" && n >= 2 {
        let (a, b) = (cv[0], cv[n - 1]);
        if basis == "bspline" {
            c.insert(0, 2.0 * a - cv[1]);
            c.push(2.0 * b - cv[n - 2]);
        } else {
            c.insert(0, 2.0 * a - cv[1]);
            c.push(2.0 * b - cv[n - 2]);
        }
    }
    if wrap == "periodic" && n >= 3 {
        c.extend_from_slice(&cv[..3]);
    }
    if c.len() < 4 {
        return cv.to_vec();
    }
    let spans = c.len() - 3;
    for s in 0..spans {
        let p = &c[s..s + 4];
        for k in 0..CUBIC_SAMPLES {
            let w = cubic_weights(basis, k as f64 / CUBIC_SAMPLES as f64);
            pts.push(p[0] * w[0] + p[1] * w[1] + p[2] * w[2] + p[3] * w[3]);
        }
    }
    let p = &c[spans - 1..spans + 3];
    let w = cubic_weights(basis, 1.0);
    pts.push(p[0] * w[0] + p[1] * w[1] + p[2] * w[2] + p[3] * w[3]);
    pts
}

pub fn read(bytes: &[u8], format: Format) -> Result<Document, ReadError> {
    let data = open(bytes, format)?;
    let data: &dyn AbstractData = data.as_ref();
    let mut warnings = Vec::new();
    let mut meshes: Vec<FoundMesh> = Vec::new();
    let mut layers: Vec<DocLayer> = Vec::new();
    let mut times = Times::default();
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
                layers.push(DocLayer {
                    name,
                    scope,
                    role,
                    curves,
                    sim_layer,
                    source,
                    samples,
                    width: None,
                });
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
    Ok(Document {
        format,
        scalp,
        layers,
        warnings,
        meters_per_unit,
        times: times.times,
        scalp_samples,
        time_codes_per_second,
    })
}

fn push_children(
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

fn transform_points(world: &DMat4, pts: &[DVec3], path: &sdf::Path) -> Result<Vec<f32>, ReadError> {
    let mut out = Vec::with_capacity(3 * pts.len());
    for (i, p) in pts.iter().enumerate() {
        let q = world.transform_point3(*p);
        if !q.is_finite() {
            return Err(ReadError::NonFinite {
                what: format!("{path}: point {i}"),
            });
        }
        out.extend([q.x as f32, q.y as f32, q.z as f32]);
    }
    Ok(out)
}

/// Points (xyz, world) at each time code.
type Samples = Vec<Vec<f32>>;

/// A prim's points at rest and over time.
struct PointsAttr {
    /// The default value, else the first time sample.
    rest: Vec<DVec3>,
    /// Every time sample, when the points are animated (a default and
    /// samples, or two samples or more).
    samples: Vec<(f64, Vec<DVec3>)>,
}

/// A point-based prim's `points` (`None` when it has none).
fn read_points(data: &dyn AbstractData, path: &sdf::Path) -> Result<Option<PointsAttr>, ReadError> {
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

fn default_is_sample(a: &[DVec3], b: &[DVec3]) -> bool {
    a == b
}

/// The animation of a document being read: its time codes (the first
/// animated prim's) and checks that every other animated prim agrees.
#[derive(Default)]
struct Times {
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

/// A required int array attribute of a `schema` prim.
fn int_array(
    data: &dyn AbstractData,
    path: &sdf::Path,
    name: &str,
    schema: &str,
) -> Result<Vec<i64>, ReadError> {
    attr(data, path, name)?
        .and_then(|(v, _)| ints(v))
        .ok_or_else(|| ReadError::Invalid {
            what: format!("{path}: {schema} without {name}"),
        })
}

/// Per-element counts must be non-negative and add up to the `items` there are.
fn check_counts(
    path: &sdf::Path,
    name: &str,
    counts: &[i64],
    items: usize,
    what: &str,
) -> Result<(), ReadError> {
    let total: i64 = counts.iter().map(|&c| c.max(0)).sum();
    if counts.iter().any(|&c| c < 0) || total != items as i64 {
        return Err(ReadError::Invalid {
            what: format!("{path}: {name} add up to {total}, but there are {items} {what}"),
        });
    }
    Ok(())
}

fn read_mesh_prim(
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
fn read_curves_prim(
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

mod write;
pub(crate) use write::layer_width;
pub use write::{
    identifier, write_streaming, write_usda, write_usdc, write_usdz, Deferred, DeferredLayer,
};
