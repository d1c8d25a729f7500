//! Writing USD in the Tuft convention (README, "The Tuft USD convention"):
//! a document becomes one layer of `sdf::Data`, written by openusd's text
//! or crate writer. Layers whose points are made while writing (the render
//! hairs of `tuft render-hairs`) go through [`write_streaming`], so a file of
//! two million hairs never holds all of them at once.

use std::io::Cursor;

use openusd::sdf::{self, ChildrenKey, FieldKey, SpecType, Specifier, Value, Variability};

use super::usd_error;
use crate::groom::{Role, Scope};
use crate::io::document::{DocLayer, Document};
use crate::io::ReadError;

/// A USD identifier from a layer name: letters, digits and `_`, not starting
/// with a digit.
pub fn identifier(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.as_bytes()[0].is_ascii_digit() {
        s.insert(0, '_');
    }
    s
}

pub(super) struct Writer {
    pub(super) data: sdf::Data,
}

impl Writer {
    pub(super) fn prim(
        &mut self,
        path: &sdf::Path,
        type_name: &str,
        children: Vec<String>,
        props: Vec<String>,
    ) {
        let spec = self.data.create_spec(path.clone(), SpecType::Prim);
        spec.add(FieldKey::Specifier, Value::Specifier(Specifier::Def));
        spec.add(FieldKey::TypeName, Value::Token(type_name.into()));
        if !children.is_empty() {
            spec.add(
                ChildrenKey::PrimChildren,
                Value::TokenVec(children.into_iter().map(Into::into).collect()),
            );
        }
        if !props.is_empty() {
            spec.add(
                ChildrenKey::PropertyChildren,
                Value::TokenVec(props.into_iter().map(Into::into).collect()),
            );
        }
    }

    pub(super) fn attr(
        &mut self,
        prim: &sdf::Path,
        name: &str,
        type_name: &str,
        value: Value,
        custom: bool,
        uniform: bool,
        interpolation: Option<&str>,
    ) -> Result<(), ReadError> {
        let p = prim.append_property(name).map_err(usd_error)?;
        let spec = self.data.create_spec(p, SpecType::Attribute);
        spec.add(FieldKey::TypeName, Value::Token(type_name.into()));
        spec.add(FieldKey::Default, value);
        if custom {
            spec.add(FieldKey::Custom, Value::Bool(true));
        }
        if uniform {
            spec.add(
                FieldKey::Variability,
                Value::Variability(Variability::Uniform),
            );
        }
        if let Some(i) = interpolation {
            spec.add("interpolation", Value::Token(i.into()));
        }
        Ok(())
    }
}

impl Writer {
    /// Time samples of a point attribute written by [`Writer::attr`] (none
    /// when `samples` is empty).
    fn samples(
        &mut self,
        prim: &sdf::Path,
        name: &str,
        times: &[f64],
        samples: &[Vec<f32>],
    ) -> Result<(), ReadError> {
        if samples.is_empty() {
            return Ok(());
        }
        if samples.len() != times.len() {
            return Err(ReadError::Invalid {
                what: format!(
                    "{prim}.{name}: {} time samples for {} time codes",
                    samples.len(),
                    times.len()
                ),
            });
        }
        let p = prim.append_property(name).map_err(usd_error)?;
        let map = times
            .iter()
            .zip(samples)
            .map(|(&t, s)| (t, vec3f(s)))
            .collect();
        if let Some(spec) = self.data.spec_mut(&p) {
            spec.add(FieldKey::TimeSamples, Value::TimeSamples(map));
        }
        Ok(())
    }
}

pub(super) fn vec3f(points: &[f32]) -> Value {
    Value::Vec3fVec(
        points
            .chunks_exact(3)
            .map(|p| openusd::gf::Vec3f {
                x: p[0],
                y: p[1],
                z: p[2],
            })
            .collect(),
    )
}

/// A render layer whose points are made while the file is written: its
/// name, place and shape; the points come from [`Deferred::points`].
#[derive(Clone, Debug)]
pub struct DeferredLayer {
    pub name: String,
    pub scope: Scope,
    pub sim_layer: String,
    pub curves: usize,
    pub points_per_curve: usize,
    pub width: f32,
}

/// Layers added after a document's own whose points are made on demand,
/// one layer at a time, as the writer reaches them.
pub struct Deferred<'a> {
    pub layers: Vec<DeferredLayer>,
    pub points: &'a dyn Fn(usize) -> Result<Vec<f32>, ReadError>,
}

/// What the writer needs of a layer, from a [`DocLayer`] or a
/// [`DeferredLayer`] (whose `points` are `None` until written).
pub(super) struct LayerOut<'a> {
    name: &'a str,
    scope: Scope,
    role: Role,
    sim_layer: Option<&'a str>,
    source: Option<&'a [u32]>,
    counts: Vec<i32>,
    points: Option<&'a [f32]>,
    samples: &'a [Vec<f32>],
    width: f32,
    /// Root and tip colours (written as `primvars:displayColor` per vertex, root to tip).
    colors: Option<([f32; 3], [f32; 3])>,
}

impl<'a> LayerOut<'a> {
    pub(super) fn of(l: &'a DocLayer) -> Self {
        let c = &l.curves;
        Self {
            name: &l.name,
            scope: l.scope,
            role: l.role,
            sim_layer: l.sim_layer.as_deref(),
            source: l.source.as_deref(),
            counts: (0..c.len()).map(|i| c.curve_len(i) as i32).collect(),
            points: Some(c.points()),
            samples: &l.samples,
            width: l.width.unwrap_or_else(|| layer_width(c)),
            colors: None,
        }
    }
    fn deferred(l: &'a DeferredLayer) -> Self {
        Self {
            name: &l.name,
            scope: l.scope,
            role: Role::Render,
            sim_layer: Some(&l.sim_layer),
            source: None,
            counts: vec![l.points_per_curve as i32; l.curves],
            points: None,
            samples: &[],
            width: l.width,
            colors: None,
        }
    }
}

/// Builds the layer data of a document in the Tuft convention, with
/// `deferred` layers after its own; returns with it the `points` attribute
/// of each deferred layer (left empty, for [`Lazy`] to fill).
fn build_with(
    doc: &Document,
    deferred: &[DeferredLayer],
) -> Result<(sdf::Data, Vec<sdf::Path>), ReadError> {
    let mut layers: Vec<LayerOut> = doc
        .layers
        .iter()
        .map(LayerOut::of)
        .chain(deferred.iter().map(LayerOut::deferred))
        .collect();
    for l in &mut layers {
        l.colors = doc
            .colors
            .iter()
            .find(|c| c.layer == l.name)
            .map(|c| (c.root, c.tip));
    }
    let mut deferred_paths = vec![sdf::Path::abs_root(); deferred.len()];
    let mut w = Writer {
        data: sdf::Data::new(),
    };
    let root = sdf::Path::abs_root();
    let groom = sdf::path("/Groom").map_err(usd_error)?;
    {
        let spec = w.data.create_spec(root.clone(), SpecType::PseudoRoot);
        spec.add(
            ChildrenKey::PrimChildren,
            Value::TokenVec(vec!["Groom".into()]),
        );
        spec.add(FieldKey::DefaultPrim, Value::Token("Groom".into()));
        spec.add("upAxis", Value::Token("Y".into()));
        spec.add(
            "metersPerUnit",
            Value::Double(doc.meters_per_unit.unwrap_or(0.01)),
        );
        if let (Some(&a), Some(&b)) = (doc.times.first(), doc.times.last()) {
            spec.add("startTimeCode", Value::Double(a));
            spec.add("endTimeCode", Value::Double(b));
            spec.add(
                "timeCodesPerSecond",
                Value::Double(doc.time_codes_per_second.unwrap_or(24.0)),
            );
        }
    }
    let scopes: Vec<Scope> = Scope::ALL
        .into_iter()
        .filter(|s| layers.iter().any(|l| l.scope == *s))
        .collect();
    let mut children: Vec<String> = Vec::new();
    if doc.scalp.is_some() {
        children.push("Scalp".into());
    }
    children.extend(scopes.iter().map(|s| s.name().to_string()));
    if !doc.emotes.is_empty() {
        children.push("Emotes".into());
    }
    if !doc.shots.is_empty() {
        children.push("Shots".into());
    }
    w.prim(&groom, "Xform", children, Vec::new());
    if let Some(notes) = &doc.notes {
        // Review notes as prim metadata: usd-core reads them with GetCustomDataByKey("tuftNotes").
        let data = std::collections::HashMap::from([(
            "tuftNotes".to_string(),
            super::notes::to_usd(notes)?,
        )]);
        if let Some(spec) = w.data.spec_mut(&groom) {
            spec.add(FieldKey::CustomData, Value::Dictionary(data));
        }
    }
    if let Some(m) = &doc.scalp {
        let p = groom.append_path("Scalp").map_err(usd_error)?;
        w.prim(
            &p,
            "Mesh",
            Vec::new(),
            [
                "faceVertexCounts",
                "faceVertexIndices",
                "points",
                "subdivisionScheme",
                "tuft:role",
            ]
            .map(String::from)
            .to_vec(),
        );
        // The mesh as it was read (Tuft's repairs are its working copy, not an edit of the asset).
        let (t, points) = m.as_read();
        let counts = (0..t.face_count())
            .map(|f| t.face(f).len() as i32)
            .collect();
        w.attr(
            &p,
            "faceVertexCounts",
            "int[]",
            Value::IntVec(counts),
            false,
            false,
            None,
        )?;
        let idx = t.face_vertices().iter().map(|&v| v as i32).collect();
        w.attr(
            &p,
            "faceVertexIndices",
            "int[]",
            Value::IntVec(idx),
            false,
            false,
            None,
        )?;
        w.attr(&p, "points", "point3f[]", vec3f(points), false, false, None)?;
        w.samples(&p, "points", &doc.times, &doc.scalp_samples)?;
        w.attr(
            &p,
            "subdivisionScheme",
            "token",
            Value::Token("none".into()),
            false,
            true,
            None,
        )?;
        w.attr(
            &p,
            "tuft:role",
            "string",
            Value::String("scalp".into()),
            true,
            false,
            None,
        )?;
    }
    let mut used: Vec<String> = Vec::new();
    for s in &scopes {
        let sp = groom.append_path(s.name()).map_err(usd_error)?;
        let names: Vec<String> = layers
            .iter()
            .filter(|l| l.scope == *s)
            .map(|l| {
                let mut n = identifier(l.name);
                while used.contains(&n) {
                    n.push('_');
                }
                used.push(n.clone());
                n
            })
            .collect();
        w.prim(&sp, "Scope", names.clone(), Vec::new());
        for ((li, l), name) in layers
            .iter()
            .enumerate()
            .filter(|(_, l)| l.scope == *s)
            .zip(names)
        {
            let lp = sp.append_path(name.as_str()).map_err(usd_error)?;
            let points = match l.points {
                Some(p) => vec3f(p),
                None => {
                    deferred_paths[li - doc.layers.len()] =
                        lp.append_property("points").map_err(usd_error)?;
                    Value::Vec3fVec(Vec::new())
                }
            };
            w.curves_prim(&lp, l, l.role.name(), points, &doc.times)?;
        }
    }
    w.emotes_and_shots(&groom, doc)?;
    Ok((w.data, deferred_paths))
}

impl Writer {
    /// A layer's `BasisCurves` prim at `lp` (`role`: its `tuft:role`;
    /// `points`: its points attribute value, written before its `samples`).
    pub(super) fn curves_prim(
        &mut self,
        lp: &sdf::Path,
        l: &LayerOut,
        role: &str,
        points: Value,
        times: &[f64],
    ) -> Result<(), ReadError> {
        let mut props: Vec<String> = [
            "basis",
            "curveVertexCounts",
            "points",
            "type",
            "widths",
            "wrap",
            "tuft:role",
            "tuft:scope",
        ]
        .map(String::from)
        .to_vec();
        if l.sim_layer.is_some() {
            props.push("tuft:layer".into());
        }
        if l.source.is_some() {
            props.push("primvars:tuft:source".into());
        }
        if l.colors.is_some() {
            props.push("primvars:displayColor".into());
        }
        self.prim(lp, "BasisCurves", Vec::new(), props);
        if let Some((root, tip)) = l.colors {
            // Per vertex, root to tip, so another tool shows the strands as Tuft does.
            let mut c = Vec::new();
            for &n in &l.counts {
                for i in 0..n.max(0) as usize {
                    let t = if n > 1 {
                        i as f32 / (n - 1) as f32
                    } else {
                        0.0
                    };
                    c.extend((0..3).map(|k| root[k] + (tip[k] - root[k]) * t));
                }
            }
            self.attr(
                lp,
                "primvars:displayColor",
                "color3f[]",
                vec3f(&c),
                false,
                false,
                Some("vertex"),
            )?;
        }
        let counts = l.counts.clone();
        self.attr(
            lp,
            "curveVertexCounts",
            "int[]",
            Value::IntVec(counts),
            false,
            false,
            None,
        )?;
        self.attr(lp, "points", "point3f[]", points, false, false, None)?;
        self.samples(lp, "points", times, l.samples)?;
        self.attr(
            lp,
            "type",
            "token",
            Value::Token("linear".into()),
            false,
            true,
            None,
        )?;
        self.attr(
            lp,
            "basis",
            "token",
            Value::Token("bezier".into()),
            false,
            true,
            None,
        )?;
        self.attr(
            lp,
            "wrap",
            "token",
            Value::Token("nonperiodic".into()),
            false,
            true,
            None,
        )?;
        let width = l.width;
        self.attr(
            lp,
            "widths",
            "float[]",
            Value::FloatVec(vec![width]),
            false,
            false,
            Some("constant"),
        )?;
        self.attr(
            lp,
            "tuft:role",
            "string",
            Value::String(role.into()),
            true,
            false,
            None,
        )?;
        self.attr(
            lp,
            "tuft:scope",
            "string",
            Value::String(l.scope.name().into()),
            true,
            false,
            None,
        )?;
        if let Some(sl) = &l.sim_layer {
            self.attr(
                lp,
                "tuft:layer",
                "string",
                Value::String(sl.to_string()),
                true,
                false,
                None,
            )?;
        }
        if let Some(src) = &l.source {
            let v = src.iter().map(|&i| i as i32).collect();
            self.attr(
                lp,
                "primvars:tuft:source",
                "int[]",
                Value::IntVec(v),
                false,
                true,
                Some("uniform"),
            )?;
        }
        Ok(())
    }
}

fn build(doc: &Document) -> Result<sdf::Data, ReadError> {
    Ok(build_with(doc, &[])?.0)
}

/// A display width for a layer: 1/200 of its mean strand length.
pub(crate) fn layer_width(c: &crate::CurveSet) -> f32 {
    let n = c.len().clamp(1, 64);
    let mean: f64 = (0..c.len().min(64)).map(|i| c.length(i)).sum::<f64>() / n as f64;
    (mean / 200.0).max(1e-6) as f32
}

/// Writes a document as `.usda` text.
pub fn write_usda(doc: &Document) -> Result<String, ReadError> {
    let data = build(doc)?;
    openusd::usda::TextWriter::write_to_string(&data).map_err(usd_error)
}

/// Writes a document as a binary crate `.usdc` (openusd's writer, with the
/// patch in `third_party/openusd/TUFT-PATCH.md` that Pixar's USD needs).
pub fn write_usdc(doc: &Document) -> Result<Vec<u8>, ReadError> {
    let data = build(doc)?;
    let mut out = Cursor::new(Vec::new());
    openusd::usdc::CrateWriter::write(&data, &mut out).map_err(usd_error)?;
    Ok(out.into_inner())
}

/// Writes a document as a `.usdz` archive holding one `.usda` layer.
pub fn write_usdz(doc: &Document) -> Result<Vec<u8>, ReadError> {
    let layer = write_usda(doc)?;
    let mut zip = openusd::usdz::ArchiveWriter::new(Cursor::new(Vec::new()));
    zip.add_layer("groom.usda", layer.as_bytes())
        .map_err(usd_error)?;
    Ok(zip.finish().map_err(usd_error)?.into_inner())
}

/// The layer data with the deferred layers' points made when a writer asks
/// for them (and dropped once written): a writer walks the fields once, so
/// at most one layer's points exist at a time.
struct Lazy<'a> {
    data: &'a sdf::Data,
    paths: std::collections::HashMap<sdf::Path, usize>,
    points: &'a dyn Fn(usize) -> Result<Vec<f32>, ReadError>,
    failed: std::cell::RefCell<Option<ReadError>>,
}

impl sdf::AbstractData for Lazy<'_> {
    fn has_spec(&self, path: &sdf::Path) -> bool {
        self.data.has_spec(path)
    }
    fn has_field(&self, path: &sdf::Path, field: &str) -> bool {
        self.data.has_field(path, field)
    }
    fn spec_type(&self, path: &sdf::Path) -> Option<SpecType> {
        self.data.spec_type(path)
    }
    fn try_field(
        &self,
        path: &sdf::Path,
        field: &str,
    ) -> Result<Option<std::borrow::Cow<'_, Value>>, sdf::DataError> {
        if field == FieldKey::Default.as_str() {
            if let Some(&i) = self.paths.get(path) {
                return match (self.points)(i) {
                    // Reinterpreted in place (xyz f32 triples are gf::Vec3f):
                    // a layer's points exist once, not twice, while written.
                    Ok(p) => Ok(Some(std::borrow::Cow::Owned(
                        match bytemuck::allocation::try_cast_vec::<f32, openusd::gf::Vec3f>(p) {
                            Ok(v) => Value::Vec3fVec(v),
                            Err((_, p)) => vec3f(&p),
                        },
                    ))),
                    Err(e) => {
                        let message = e.to_string();
                        *self.failed.borrow_mut() = Some(e);
                        Err(sdf::DataError::Decode {
                            path: path.clone(),
                            field: field.to_owned(),
                            source: message.into(),
                        })
                    }
                };
            }
        }
        self.data.try_field(path, field)
    }
    fn list_fields(&self, path: &sdf::Path) -> Option<Vec<String>> {
        self.data.list_fields(path)
    }
    fn spec_paths(&self) -> Vec<sdf::Path> {
        self.data.spec_paths()
    }
    fn create_spec(&mut self, _: sdf::Path, _: SpecType) {}
    fn erase_spec(&mut self, _: &sdf::Path) {}
    fn set_field(&mut self, _: &sdf::Path, _: &str, _: Value) {}
    fn erase_field(&mut self, _: &sdf::Path, _: &str) {}
}

/// Writes `doc` and the `deferred` layers after its own as `.usda` or
/// `.usdc` into `out`, making each deferred layer's points only when the
/// writer reaches it. The bytes equal those of writing a document that
/// holds the same layers ([`write_usda`], [`write_usdc`]).
pub fn write_streaming<W: std::io::Write + std::io::Seek>(
    doc: &Document,
    deferred: &Deferred,
    format: crate::io::Format,
    out: &mut W,
) -> Result<(), ReadError> {
    let (data, paths) = build_with(doc, &deferred.layers)?;
    let lazy = Lazy {
        data: &data,
        paths: paths.into_iter().enumerate().map(|(i, p)| (p, i)).collect(),
        points: deferred.points,
        failed: std::cell::RefCell::new(None),
    };
    let r = match format {
        crate::io::Format::Usda => openusd::usda::TextWriter::write(&lazy, out),
        crate::io::Format::Usdc => openusd::usdc::CrateWriter::write(&lazy, out),
        f => {
            return Err(ReadError::Unsupported {
                what: format!(
                    "streaming output as {} (Tuft streams .usda and .usdc)",
                    f.name()
                ),
            })
        }
    };
    if let Some(e) = lazy.failed.into_inner() {
        return Err(e);
    }
    r.map_err(usd_error)
}
