//! Alembic `.abc` (Ogawa): curves in and out.
//!
//! No Rust crate reads Alembic safely (`ogawa-rs` 0.4 asserts on corrupt
//! input and panics on valid animated curves), so Tuft has its own small
//! reader of the subset it needs ([`ogawa`] for the container, [`abc`] for
//! Alembic's objects and properties) and a writer of the same subset
//! ([`write`]).
//!
//! Read: every `ICurves` (P, nVertices, type/basis/wrap, widths, time
//! samples) in world space under its `IXform`s, and `IPolyMesh`/`ISubD`
//! objects as scalp candidates. Layers are named after their objects; a
//! layer's role comes from `tuft_role`, else Unreal's `groom_guide`
//! (guides are sim guides, other strands render hairs), else it is a sim
//! layer. Alembic stores faces clockwise; Tuft turns them to USD's
//! counter-clockwise order on read and back on write.

pub mod abc;
pub mod ogawa;
pub mod write;

use glam::{DMat4, DVec3};

use self::abc::{meta_value, Archive, Compound, Kind, ObjectHeader, Prop, MAX_DEPTH};
use super::document::{DocLayer, Document};
use super::mesh_repair::RawMesh;
use super::scalp::{pick_scalp, FoundMesh};
use super::{Format, ReadError};
use crate::curves::CurveSet;
use crate::groom::{Role, Scope};

pub use write::write;

/// At most this many f32 values of animation are expanded (1 GiB).
const MAX_ANIMATION_VALUES: usize = 1 << 28;

/// One `IXform`: its samples (time, local matrix, inherits) and parent.
struct Xform {
    parent: Option<usize>,
    samples: Vec<(f64, DMat4, bool)>,
}

impl Xform {
    fn at(&self, t: f64) -> (DMat4, bool) {
        let s = &self.samples;
        if s.len() == 1 {
            return (s[0].1, s[0].2);
        }
        let i = s.partition_point(|x| x.0 < t).min(s.len() - 1);
        let j = if i > 0 && (t - s[i - 1].0).abs() <= (s[i].0 - t).abs() {
            i - 1
        } else {
            i
        };
        (s[j].1, s[j].2)
    }
}

fn world(xforms: &[Xform], mut x: Option<usize>, t: f64) -> DMat4 {
    let mut m = DMat4::IDENTITY;
    let mut guard = 0;
    while let Some(i) = x {
        let (local, inherits) = xforms[i].at(t);
        m = local * m;
        if !inherits || guard > MAX_DEPTH {
            break;
        }
        guard += 1;
        x = xforms[i].parent;
    }
    m
}

struct FoundCurves {
    path: String,
    name: String,
    scope: Scope,
    xform: Option<usize>,
    counts: Vec<u32>,
    /// P per stored sample index (file space), and the sample times.
    p: Vec<Vec<f32>>,
    p_times: Vec<f64>,
    width: Option<f32>,
    role: Option<Role>,
    guide: Option<Vec<bool>>,
    tuft_scope: Option<Scope>,
    tuft_layer: Option<String>,
    source: Option<Vec<u32>>,
}

struct FoundPoly {
    path: String,
    xform: Option<usize>,
    raw: RawMesh,
    p: Vec<Vec<f32>>,
    p_times: Vec<f64>,
    marked: bool,
}

pub fn read(bytes: &[u8]) -> Result<Document, ReadError> {
    let ar = Archive::open(bytes)?;
    let mut warnings = Vec::new();
    let mut xforms: Vec<Xform> = Vec::new();
    let mut curves: Vec<FoundCurves> = Vec::new();
    let mut polys: Vec<FoundPoly> = Vec::new();
    // (header, path, parent xform, scope from names, depth)
    let mut stack: Vec<(ObjectHeader, String, Option<usize>, Scope, usize)> =
        vec![(ar.top(), String::new(), None, Scope::Head, 0)];
    while let Some((h, path, parent, scope, depth)) = stack.pop() {
        if depth > MAX_DEPTH {
            return Err(ReadError::Invalid {
                what: format!("{path}: objects nested deeper than {MAX_DEPTH}"),
            });
        }
        let obj = ar.object(&h, if path.is_empty() { "/" } else { &path })?;
        let schema = meta_value(&h.meta, "schema").unwrap_or("");
        let scope = Scope::parse(&h.name.to_ascii_lowercase()).unwrap_or(scope);
        let mut here = parent;
        if schema.starts_with("AbcGeom_Xform_v") {
            xforms.push(read_xform(&ar, &obj.props, &path, parent)?);
            here = Some(xforms.len() - 1);
        } else if schema.starts_with("AbcGeom_Curve_v") {
            if let Some(c) = read_curves(
                &ar,
                &obj.props,
                &path,
                &h.name,
                scope,
                parent,
                &mut warnings,
            )? {
                curves.push(c);
            }
        } else if schema.starts_with("AbcGeom_PolyMesh_v") || schema.starts_with("AbcGeom_SubD_v") {
            if let Some(m) = read_poly(&ar, &obj.props, &path, parent)? {
                polys.push(m);
            }
        }
        for c in obj.children.into_iter().rev() {
            let p = format!("{path}/{}", c.name);
            stack.push((c, p, here, scope, depth + 1));
        }
    }

    // The document's times: every animated sample time, in time codes.
    let mut fps = None;
    let mut secs: Vec<f64> = Vec::new();
    let mut note = |times: &[f64], ts_fps: Option<f64>| {
        if times.len() > 1 {
            secs.extend_from_slice(times);
            if fps.is_none() {
                fps = ts_fps;
            }
        }
    };
    for c in &curves {
        note(&c.p_times, fps_of(&c.p_times));
        animated_xform_times(&xforms, c.xform, &mut note);
    }
    for m in &polys {
        note(&m.p_times, fps_of(&m.p_times));
        animated_xform_times(&xforms, m.xform, &mut note);
    }
    secs.sort_by(f64::total_cmp);
    secs.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let fps = snap(fps.unwrap_or(24.0));
    let animated = secs.len() > 1;
    let rest_t = secs.first().copied().unwrap_or(0.0);

    let mut budget = MAX_ANIMATION_VALUES;
    let mut layers = Vec::new();
    for c in curves {
        layers.extend(curves_layers(
            c,
            &xforms,
            &secs,
            rest_t,
            animated,
            &mut budget,
            &mut warnings,
        )?);
    }
    if !layers.iter().any(|l: &DocLayer| l.role == Role::Sim)
        && layers.iter().any(|l| l.role == Role::Render)
    {
        warnings.push(
            "no curves are marked as guides (groom_guide); the strands are read as sim guides"
                .into(),
        );
        for l in &mut layers {
            if l.role == Role::Render {
                l.role = Role::Sim;
            }
        }
    }
    let mut meshes = Vec::new();
    for m in polys {
        let w0 = world(&xforms, m.xform, rest_t);
        let mut raw = m.raw;
        raw.positions = transform(&m.p[0], &w0);
        let mut samples = Vec::new();
        if animated {
            for &t in &secs {
                let k = nearest(&m.p_times, t);
                let s = m.p.get(k).unwrap_or(&m.p[0]);
                if s.len() != raw.positions.len() {
                    warnings.push(format!("{}: the mesh changes its point count over time; its animation was left out", m.path));
                    samples.clear();
                    break;
                }
                charge(&mut budget, s.len())?;
                samples.push(transform(s, &world(&xforms, m.xform, t)));
            }
        }
        meshes.push(FoundMesh {
            path: m.path,
            raw,
            marked: m.marked,
            samples,
        });
    }
    let (scalp, scalp_samples) = match pick_scalp(meshes, &layers, &mut warnings)? {
        Some((m, s)) => (Some(m), s),
        None => (None, Vec::new()),
    };
    if layers.is_empty() && scalp.is_none() {
        return Err(ReadError::NoCurves);
    }
    let times: Vec<f64> = if animated {
        secs.iter().map(|t| snap(t * fps)).collect()
    } else {
        Vec::new()
    };
    if let (Some(a), Some(b)) = (times.first(), times.last()) {
        warnings.push(format!(
            "animation: {} time samples from {a} to {b} ({fps} per second)",
            times.len()
        ));
    }
    let mut doc = Document {
        format: Format::Alembic,
        scalp,
        layers,
        warnings,
        // Alembic has no unit; grooms are exchanged in centimetres (Unreal's convention).
        meters_per_unit: Some(0.01),
        times: if animated {
            secs.iter().map(|t| snap(t * fps)).collect()
        } else {
            Vec::new()
        },
        scalp_samples,
        time_codes_per_second: animated.then_some(fps),
        emotes: Vec::new(),
        shots: Vec::new(),
        notes: None,
        colors: Vec::new(),
    };
    doc.drop_empty_layers();
    Ok(doc)
}

/// Seconds times a rate, back on whole frames where float error left them
/// (1.0 / 24.0 * 24.0 is 23.999999999999957).
fn snap(x: f64) -> f64 {
    let r = x.round();
    if (x - r).abs() <= 1e-6 * x.abs().max(1.0) {
        r
    } else {
        x
    }
}

fn charge(budget: &mut usize, n: usize) -> Result<(), ReadError> {
    if n > *budget {
        return Err(ReadError::Unsupported {
            what: format!(
                "the animation needs more than {} values in memory; export fewer frames",
                MAX_ANIMATION_VALUES
            ),
        });
    }
    *budget -= n;
    Ok(())
}

fn fps_of(times: &[f64]) -> Option<f64> {
    (times.len() > 1 && times[1] > times[0]).then(|| 1.0 / (times[1] - times[0]))
}

fn animated_xform_times(
    xforms: &[Xform],
    mut x: Option<usize>,
    note: &mut impl FnMut(&[f64], Option<f64>),
) {
    let mut guard = 0;
    while let Some(i) = x {
        let t: Vec<f64> = xforms[i].samples.iter().map(|s| s.0).collect();
        note(&t, fps_of(&t));
        if guard > MAX_DEPTH {
            break;
        }
        guard += 1;
        x = xforms[i].parent;
    }
}

fn nearest(times: &[f64], t: f64) -> usize {
    if times.len() <= 1 {
        return 0;
    }
    let i = times.partition_point(|&x| x < t).min(times.len() - 1);
    if i > 0 && (t - times[i - 1]).abs() <= (times[i] - t).abs() {
        i - 1
    } else {
        i
    }
}

fn transform(p: &[f32], m: &DMat4) -> Vec<f32> {
    if *m == DMat4::IDENTITY {
        return p.to_vec();
    }
    let mut out = Vec::with_capacity(p.len());
    for c in p.chunks_exact(3) {
        let q = m.transform_point3(DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64));
        out.extend_from_slice(&[q.x as f32, q.y as f32, q.z as f32]);
    }
    out
}

/// The stored samples of an animated property with their times, or its
/// first sample alone.
fn samples_of(ar: &Archive, p: &Prop, path: &str) -> Result<(Vec<Vec<f32>>, Vec<f64>), ReadError> {
    let ts = ar.time_sampling(p.time_sampling)?.clone();
    if !p.is_animated() {
        return Ok((vec![ar.floats(p, 0, path)?], vec![ts.time(0)]));
    }
    let all = ar.stored_floats(p, path)?;
    let times = (0..all.len() as u32).map(|i| ts.time(i)).collect();
    Ok((all, times))
}

fn read_xform(
    ar: &Archive,
    props: &Compound,
    path: &str,
    parent: Option<usize>,
) -> Result<Xform, ReadError> {
    let Some(xp) = props.get(".xform") else {
        return Ok(Xform {
            parent,
            samples: vec![(0.0, DMat4::IDENTITY, true)],
        });
    };
    let x = ar.sub(xp, path)?;
    let xpath = format!("{path}/.xform");
    let ops: Vec<u8> = match x.get(".ops") {
        Some(p) => ar.sample(p, 0, &xpath)?.to_vec(),
        None => Vec::new(),
    };
    let inherits = match x.get(".inherits") {
        Some(p) => ar.sample(p, 0, &xpath)?.first().is_none_or(|&b| b != 0),
        None => true,
    };
    let channels: usize = ops.iter().map(|&o| op_channels(o >> 4)).sum();
    let Some(vp) = x.get(".vals").filter(|_| channels > 0) else {
        return Ok(Xform {
            parent,
            samples: vec![(0.0, DMat4::IDENTITY, inherits)],
        });
    };
    let ts = ar.time_sampling(vp.time_sampling)?;
    let mut samples = Vec::new();
    let stored = if vp.is_animated() {
        ar.stored_numbers(vp, &xpath)?
    } else {
        vec![ar.numbers(vp, 0, &xpath)?]
    };
    for (i, vals) in stored.into_iter().enumerate() {
        if vals.len() != channels {
            return Err(ReadError::Invalid {
                what: format!(
                    "{xpath}/.vals: {} values for ops that take {channels}",
                    vals.len()
                ),
            });
        }
        if vals.iter().any(|v| !v.is_finite()) {
            return Err(ReadError::NonFinite {
                what: format!("{xpath}/.vals"),
            });
        }
        samples.push((ts.time(i as u32), ops_matrix(&ops, &vals), inherits));
    }
    Ok(Xform { parent, samples })
}

fn op_channels(kind: u8) -> usize {
    match kind {
        0..=1 => 3,
        2 => 4,
        3 => 16,
        4..=6 => 1,
        _ => 0,
    }
}

/// Alembic's op stack as a matrix acting on column vectors: the ops apply
/// to a point last first (scale, then rotate, then translate for T·R·S).
fn ops_matrix(ops: &[u8], vals: &[f64]) -> DMat4 {
    let mut m = DMat4::IDENTITY;
    let mut k = 0;
    for &o in ops {
        let kind = o >> 4;
        let v = &vals[k..k + op_channels(kind)];
        k += v.len();
        let op = match kind {
            0 => DMat4::from_scale(DVec3::new(v[0], v[1], v[2])),
            1 => DMat4::from_translation(DVec3::new(v[0], v[1], v[2])),
            2 => {
                let axis = DVec3::new(v[0], v[1], v[2]);
                if axis.length_squared() > 0.0 {
                    DMat4::from_axis_angle(axis.normalize(), v[3].to_radians())
                } else {
                    DMat4::IDENTITY
                }
            }
            // Imath's row-vector matrix, row-major: its transpose, column-major.
            3 => DMat4::from_cols_array(v.try_into().unwrap_or(&[0.0; 16])),
            4 => DMat4::from_rotation_x(v[0].to_radians()),
            5 => DMat4::from_rotation_y(v[0].to_radians()),
            6 => DMat4::from_rotation_z(v[0].to_radians()),
            _ => DMat4::IDENTITY,
        };
        m *= op;
    }
    m
}

/// An Alembic geom param (array property, or compound of `.vals` and
/// `.indices`), expanded, from sample 0.
fn geom_param(ar: &Archive, p: &Prop, path: &str) -> Result<Vec<f64>, ReadError> {
    match p.kind {
        Kind::Compound => {
            let c = ar.sub(p, path)?;
            let cpath = format!("{path}/{}", p.name);
            let Some(v) = c.get(".vals") else {
                return Ok(Vec::new());
            };
            let vals = ar.numbers(v, 0, &cpath)?;
            match c.get(".indices") {
                Some(ix) => ar
                    .numbers(ix, 0, &cpath)?
                    .into_iter()
                    .map(|i| {
                        vals.get(i as usize)
                            .copied()
                            .ok_or_else(|| ReadError::Invalid {
                                what: format!(
                                    "{cpath}/.indices: index {i} of {} values",
                                    vals.len()
                                ),
                            })
                    })
                    .collect(),
                None => Ok(vals),
            }
        }
        _ => ar.numbers(p, 0, path),
    }
}

fn geom_strings(ar: &Archive, p: &Prop, path: &str) -> Result<Vec<String>, ReadError> {
    match p.kind {
        Kind::Compound => {
            let c = ar.sub(p, path)?;
            match c.get(".vals") {
                Some(v) => ar.strings(v, 0, &format!("{path}/{}", p.name)),
                None => Ok(Vec::new()),
            }
        }
        _ => ar.strings(p, 0, path),
    }
}

#[allow(clippy::too_many_arguments)]
fn read_curves(
    ar: &Archive,
    props: &Compound,
    path: &str,
    name: &str,
    scope: Scope,
    xform: Option<usize>,
    warnings: &mut Vec<String>,
) -> Result<Option<FoundCurves>, ReadError> {
    let Some(gp) = props.get(".geom") else {
        return Ok(None);
    };
    let g = ar.sub(gp, path)?;
    let gpath = format!("{path}/.geom");
    let Some(pp) = g.get("P") else {
        return Ok(None);
    };
    let (mut p, mut p_times) = samples_of(ar, pp, &gpath)?;
    if p.iter().any(|s| s.len() != p[0].len()) {
        warnings.push(format!(
            "{path}: the curves change their point count over time; their animation was left out"
        ));
        p.truncate(1);
        p_times.truncate(1);
    }
    let counts_raw = match g.get("nVertices") {
        Some(n) => ar.numbers(n, 0, &gpath)?,
        None => {
            return Err(ReadError::Invalid {
                what: format!("{gpath}: curves without nVertices"),
            });
        }
    };
    let mut counts = Vec::with_capacity(counts_raw.len());
    let mut total = 0u64;
    for (i, &c) in counts_raw.iter().enumerate() {
        if c < 0.0 || c > u32::MAX as f64 {
            return Err(ReadError::Invalid {
                what: format!("{gpath}/nVertices: curve {i} has {c} points"),
            });
        }
        total += c as u64;
        counts.push(c as u32);
    }
    if total * 3 != p[0].len() as u64 {
        return Err(ReadError::Invalid {
            what: format!(
                "{gpath}: nVertices add up to {total} points, P has {}",
                p[0].len() / 3
            ),
        });
    }
    if let Some(bt) = g.get("curveBasisAndType") {
        let b = ar.sample(bt, 0, &gpath)?;
        if b.first().is_some_and(|&t| t != 1) {
            warnings.push(format!(
                "{path}: cubic curves are read as their control points"
            ));
        }
        if b.get(1).is_some_and(|&w| w != 0) {
            warnings.push(format!("{path}: periodic curves are read open"));
        }
    }
    let width = match g.get("width") {
        Some(w) => {
            let mut v: Vec<f64> = geom_param(ar, w, &gpath)?
                .into_iter()
                .filter(|x| x.is_finite() && *x > 0.0)
                .collect();
            v.sort_by(f64::total_cmp);
            v.get(v.len() / 2).map(|&m| m as f32)
        }
        None => None,
    };
    let (mut role, mut guide, mut tuft_scope, mut tuft_layer, mut source) =
        (None, None, None, None, None);
    if let Some(ap) = g.get(".arbGeomParams") {
        let a = ar.sub(ap, &gpath)?;
        let apath = format!("{gpath}/.arbGeomParams");
        let n = counts.len();
        for p in &a.props {
            match p.name.as_str() {
                "groom_guide" => {
                    let v = geom_param(ar, p, &apath)?;
                    guide = Some(match v.len() {
                        1 => vec![v[0] != 0.0; n],
                        l if l == n => v.iter().map(|&x| x != 0.0).collect(),
                        l => {
                            warnings.push(format!(
                                "{apath}/groom_guide: {l} values for {n} curves; ignored"
                            ));
                            continue;
                        }
                    });
                }
                "tuft_role" => {
                    let s = geom_strings(ar, p, &apath)?;
                    let r = s.first().map(String::as_str).unwrap_or("");
                    role = Some(Role::parse(r).ok_or_else(|| ReadError::Invalid {
                        what: format!("{apath}/tuft_role: '{r}' is not sim, style or render"),
                    })?);
                }
                "tuft_scope" => {
                    let s = geom_strings(ar, p, &apath)?;
                    let r = s.first().map(String::as_str).unwrap_or("");
                    tuft_scope = Some(Scope::parse(r).ok_or_else(|| ReadError::Invalid {
                        what: format!("{apath}/tuft_scope: '{r}' is not head, eye, face or body"),
                    })?);
                }
                "tuft_layer" => tuft_layer = geom_strings(ar, p, &apath)?.into_iter().next(),
                "tuft_source" => {
                    let v = geom_param(ar, p, &apath)?;
                    if let Some(bad) = v
                        .iter()
                        .find(|&&i| i < 0.0 || i > u32::MAX as f64 || i.fract() != 0.0)
                    {
                        return Err(ReadError::Invalid {
                            what: format!("{apath}/tuft_source: index {bad}"),
                        });
                    }
                    source = Some(v.into_iter().map(|i| i as u32).collect());
                }
                _ => {}
            }
        }
    }
    Ok(Some(FoundCurves {
        path: path.to_string(),
        name: name.to_string(),
        scope,
        xform,
        counts,
        p,
        p_times,
        width,
        role,
        guide,
        tuft_scope,
        tuft_layer,
        source,
    }))
}

fn read_poly(
    ar: &Archive,
    props: &Compound,
    path: &str,
    xform: Option<usize>,
) -> Result<Option<FoundPoly>, ReadError> {
    let Some(gp) = props.get(".geom") else {
        return Ok(None);
    };
    let g = ar.sub(gp, path)?;
    let gpath = format!("{path}/.geom");
    let (Some(pp), Some(fi), Some(fc)) = (g.get("P"), g.get(".faceIndices"), g.get(".faceCounts"))
    else {
        return Ok(None);
    };
    let (p, p_times) = samples_of(ar, pp, &gpath)?;
    let idx = ar.numbers(fi, 0, &gpath)?;
    let cnt = ar.numbers(fc, 0, &gpath)?;
    let nv = (p[0].len() / 3) as f64;
    let mut raw = RawMesh::default();
    let mut at = 0usize;
    for (f, &c) in cnt.iter().enumerate() {
        if c < 0.0 || at as f64 + c > idx.len() as f64 {
            return Err(ReadError::Invalid {
                what: format!(
                    "{gpath}/.faceCounts: face {f} needs {c} corners, {} are left",
                    idx.len() - at
                ),
            });
        }
        let corners = &idx[at..at + c as usize];
        at += c as usize;
        if let Some(&bad) = corners.iter().find(|&&v| v < 0.0 || v >= nv) {
            return Err(ReadError::Invalid {
                what: format!("{gpath}/.faceIndices: face {f} uses vertex {bad} of {nv}"),
            });
        }
        // Alembic winds faces clockwise; Tuft (and USD) counter-clockwise.
        raw.face_vertices
            .extend(corners.iter().rev().map(|&v| v as u32));
        raw.end_face();
    }
    let name = path.rsplit('/').next().unwrap_or("").to_ascii_lowercase();
    let marked = name.contains("scalp");
    Ok(Some(FoundPoly {
        path: path.to_string(),
        xform,
        raw,
        p,
        p_times,
        marked,
    }))
}

fn curves_layers(
    c: FoundCurves,
    xforms: &[Xform],
    secs: &[f64],
    rest_t: f64,
    animated: bool,
    budget: &mut usize,
    warnings: &mut Vec<String>,
) -> Result<Vec<DocLayer>, ReadError> {
    let rest_k = nearest(&c.p_times, rest_t);
    let rest = transform(&c.p[rest_k], &world(xforms, c.xform, rest_t));
    let mut frames = Vec::new();
    if animated {
        // Every sample has the rest's length (read_curves keeps only those).
        for &t in secs {
            let s = &c.p[nearest(&c.p_times, t)];
            charge(budget, s.len())?;
            frames.push(transform(s, &world(xforms, c.xform, t)));
        }
    }
    // Curves with fewer than 2 points are skipped (as in every reader).
    let keep: Vec<bool> = c.counts.iter().map(|&n| n >= 2).collect();
    let skipped = keep.iter().filter(|k| !**k).count();
    if skipped > 0 {
        warnings.push(format!(
            "{}: {skipped} curve(s) with fewer than 2 points skipped",
            c.path
        ));
        if c.source.is_some() {
            return Err(ReadError::Invalid {
                what: format!(
                    "{}: curves with fewer than 2 points break tuft_source",
                    c.path
                ),
            });
        }
    }
    let scope = c.tuft_scope.unwrap_or(c.scope);
    let split =
        |mask: &dyn Fn(usize) -> bool, name: String, role: Role| -> Result<DocLayer, ReadError> {
            let mut offsets = vec![0u32];
            let mut pts = Vec::new();
            let mut ranges = Vec::new();
            let mut at = 0usize;
            for (i, &n) in c.counts.iter().enumerate() {
                let n = n as usize;
                if keep[i] && mask(i) {
                    ranges.push((at, at + n));
                    pts.extend_from_slice(&rest[3 * at..3 * (at + n)]);
                    offsets.push((pts.len() / 3) as u32);
                }
                at += n;
            }
            let samples = frames
                .iter()
                .map(|f| {
                    ranges
                        .iter()
                        .flat_map(|&(a, b)| f[3 * a..3 * b].iter().copied())
                        .collect()
                })
                .collect();
            Ok(DocLayer {
                name: name.clone(),
                scope,
                role,
                curves: CurveSet::new(offsets, pts)
                    .map_err(|error| ReadError::Curves { layer: name, error })?,
                sim_layer: c.tuft_layer.clone(),
                source: c.source.clone(),
                samples,
                width: c.width,
            })
        };
    let all = |_: usize| true;
    Ok(match (c.role, &c.guide) {
        (Some(r), _) => vec![split(&all, c.name.clone(), r)?],
        (None, None) => vec![split(&all, c.name.clone(), Role::Sim)?],
        (None, Some(g)) if g.iter().all(|&x| x) => vec![split(&all, c.name.clone(), Role::Sim)?],
        (None, Some(g)) if g.iter().all(|&x| !x) => {
            vec![split(&all, c.name.clone(), Role::Render)?]
        }
        (None, Some(g)) => {
            let g = g.clone();
            vec![
                split(&|i| g[i], format!("{}_guides", c.name), Role::Sim)?,
                split(&|i| !g[i], c.name.clone(), Role::Render)?,
            ]
        }
    })
}

#[cfg(test)]
mod tests;
