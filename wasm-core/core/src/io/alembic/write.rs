//! Alembic `.abc` (Ogawa) writing, following Unreal's *Alembic for Grooms*
//! convention so a Tuft groom imports into Unreal and Houdini as it is:
//!
//! ```text
//! /groom                 IXform; .arbGeomParams groom_version_major = 1, _minor = 5
//!   /groom/scalp         IPolyMesh (the scalp as read, faces clockwise)
//!   /groom/<layer>       ICurves per layer: P, nVertices, linear, width (constant),
//!                        .arbGeomParams: groom_version_major/minor (constant),
//!                        groom_group_id and groom_guide (per curve),
//!                        tuft_role, tuft_scope [, tuft_layer, tuft_source]
//! ```
//!
//! Y is up (as in Tuft) and lengths are centimetres: points are scaled by
//! the document's `metersPerUnit / 0.01`. An animated document writes its
//! frames as time samples of `P` (uniform time sampling at its frame rate
//! when the frames are evenly spaced, acyclic otherwise).

use super::abc::pod;
use super::ogawa::{Node, Writer};
use crate::groom::Role;
use crate::io::document::Document;
use crate::io::usd::layer_width;
use crate::io::ReadError;

const UNREAL_GROOM_VERSION: (i32, i32) = (1, 5);

/// A 128-bit key for a sample (the Alembic library uses it to recognise
/// repeated samples; readers only compare keys).
fn key(data: &[u8]) -> [u8; 16] {
    let mut a: u64 = 0x9e37_79b9_7f4a_7c15 ^ data.len() as u64;
    let mut b: u64 = 0xc2b2_ae3d_27d4_eb4f;
    let mut chunks = data.chunks_exact(8);
    for c in &mut chunks {
        let w = u64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]);
        a = (a ^ w).wrapping_mul(0xff51_afd7_ed55_8ccd).rotate_left(31);
        b = (b ^ w.rotate_left(17))
            .wrapping_mul(0xc4ce_b9fe_1a85_ec53)
            .rotate_left(29);
    }
    for &x in chunks.remainder() {
        a = (a ^ x as u64).wrapping_mul(0xff51_afd7_ed55_8ccd);
        b = (b ^ x as u64).wrapping_mul(0xc4ce_b9fe_1a85_ec53);
    }
    a ^= a >> 33;
    b ^= b >> 29;
    let mut k = [0u8; 16];
    k[..8].copy_from_slice(&a.to_le_bytes());
    k[8..].copy_from_slice(&b.to_le_bytes());
    k
}

/// A property written: its header fields and its group.
struct Written {
    name: String,
    kind: u32,
    pod: u8,
    extent: u8,
    samples: u32,
    time_sampling: u32,
    meta: String,
    node: Node,
}

impl Written {
    fn header(&self, out: &mut Vec<u8>) {
        // Sizes as u32 (size hint 2), metadata inline (index 0xff).
        let mut info = self.kind | (2 << 2) | (0xff << 20);
        if self.kind != 0 {
            info |= (self.pod as u32) << 4 | (self.extent as u32) << 12;
            if self.time_sampling != 0 {
                info |= 0x100;
            }
            if self.kind == 1 {
                info |= 0x400; // scalars: every sample the same size
            }
            if self.samples <= 1 {
                info |= 0x800; // constant: first = last changed = 0
            }
        }
        out.extend_from_slice(&info.to_le_bytes());
        if self.kind != 0 {
            out.extend_from_slice(&self.samples.to_le_bytes());
            if self.time_sampling != 0 {
                out.extend_from_slice(&self.time_sampling.to_le_bytes());
            }
        }
        out.extend_from_slice(&(self.name.len() as u32).to_le_bytes());
        out.extend_from_slice(self.name.as_bytes());
        out.extend_from_slice(&(self.meta.len() as u32).to_le_bytes());
        out.extend_from_slice(self.meta.as_bytes());
    }
}

struct Abc {
    w: Writer,
}

fn bytes_f32(v: &[f32], scale: f32) -> Vec<u8> {
    let mut out = Vec::with_capacity(4 * v.len());
    for &x in v {
        out.extend_from_slice(&(x * scale).to_le_bytes());
    }
    out
}

fn bytes_i32(v: impl IntoIterator<Item = i32>) -> Vec<u8> {
    v.into_iter().flat_map(|x| x.to_le_bytes()).collect()
}

fn bounds(p: &[u8]) -> Vec<u8> {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for c in p.chunks_exact(12) {
        for k in 0..3 {
            let x = f32::from_le_bytes([c[4 * k], c[4 * k + 1], c[4 * k + 2], c[4 * k + 3]]) as f64;
            lo[k] = lo[k].min(x);
            hi[k] = hi[k].max(x);
        }
    }
    if p.is_empty() {
        lo = [0.0; 3];
        hi = [0.0; 3];
    }
    lo.iter()
        .chain(hi.iter())
        .flat_map(|x| x.to_le_bytes())
        .collect()
}

impl Abc {
    fn sample(&mut self, data: &[u8]) -> Node {
        if data.is_empty() {
            return Node::Data(0);
        }
        let k = key(data);
        self.w.data(&[&k, data])
    }

    fn scalar(
        &mut self,
        name: &str,
        pod: u8,
        extent: u8,
        ts: u32,
        samples: &[Vec<u8>],
        meta: &str,
    ) -> Written {
        let nodes: Vec<Node> = samples.iter().map(|s| self.sample(s)).collect();
        Written {
            name: name.into(),
            kind: 1,
            pod,
            extent,
            samples: samples.len() as u32,
            time_sampling: ts,
            meta: meta.into(),
            node: self.w.group(&nodes),
        }
    }

    fn array(
        &mut self,
        name: &str,
        pod: u8,
        extent: u8,
        ts: u32,
        samples: &[Vec<u8>],
        meta: &str,
    ) -> Written {
        let mut nodes = Vec::with_capacity(2 * samples.len());
        for s in samples {
            nodes.push(self.sample(s));
            nodes.push(Node::Data(0)); // rank-1 dimensions follow from the size
        }
        Written {
            name: name.into(),
            kind: 2,
            pod,
            extent,
            samples: samples.len() as u32,
            time_sampling: ts,
            meta: meta.into(),
            node: self.w.group(&nodes),
        }
    }

    /// A point-based schema's `.selfBnds` and `P` (xyz f32 per sample).
    fn positions(&mut self, ts: u32, samples: &[Vec<u8>]) -> [Written; 2] {
        let bnds: Vec<Vec<u8>> = samples.iter().map(|p| bounds(p)).collect();
        [
            self.scalar(".selfBnds", pod::F64, 6, ts, &bnds, "interpretation=box"),
            self.array(
                "P",
                pod::F32,
                3,
                ts,
                samples,
                "geoScope=vtx;interpretation=point",
            ),
        ]
    }

    fn strings(&mut self, name: &str, values: &[&str], meta: &str) -> Written {
        let mut data = Vec::new();
        for v in values {
            data.extend_from_slice(v.as_bytes());
            data.push(0);
        }
        let d = self.sample(&data);
        let dims = self.w.data(&[&(values.len() as u64).to_le_bytes()]);
        Written {
            name: name.into(),
            kind: 2,
            pod: pod::STRING,
            extent: 1,
            samples: 1,
            time_sampling: 0,
            meta: meta.into(),
            node: self.w.group(&[d, dims]),
        }
    }

    fn compound(&mut self, name: &str, props: Vec<Written>, meta: &str) -> Written {
        let mut nodes: Vec<Node> = props.iter().map(|p| p.node).collect();
        let mut headers = Vec::new();
        for p in &props {
            p.header(&mut headers);
        }
        nodes.push(self.w.data(&[&headers]));
        Written {
            name: name.into(),
            kind: 0,
            pod: 0,
            extent: 0,
            samples: 0,
            time_sampling: 0,
            meta: meta.into(),
            node: self.w.group(&nodes),
        }
    }

    /// An object group: its properties and its children `(name, meta, node)`.
    fn object(&mut self, props: Vec<Written>, children: &[(String, String, Node)]) -> Node {
        let top = self.compound("", props, "");
        let mut nodes = vec![top.node];
        let mut headers = Vec::new();
        for (name, meta, node) in children {
            nodes.push(*node);
            headers.extend_from_slice(&(name.len() as u32).to_le_bytes());
            headers.extend_from_slice(name.as_bytes());
            headers.push(0xff);
            headers.extend_from_slice(&(meta.len() as u32).to_le_bytes());
            headers.extend_from_slice(meta.as_bytes());
        }
        // The data and children hashes Alembic appends (readers skip them).
        headers.extend_from_slice(&key(&headers));
        headers.extend_from_slice(&[0u8; 16]);
        nodes.push(self.w.data(&[&headers]));
        self.w.group(&nodes)
    }
}

fn geom_meta(scope: &str, pod_name: &str) -> String {
    format!("arrayExtent=1;geoScope={scope};isGeomParam=true;podExtent=1;podName={pod_name}")
}

/// Writes a document as an Alembic `.abc` (Ogawa) file.
pub fn write(doc: &Document) -> Result<Vec<u8>, ReadError> {
    let mut a = Abc { w: Writer::new() };
    let scale = (doc.meters_per_unit.unwrap_or(0.01) / 0.01) as f32;
    let fps = doc.time_codes_per_second.unwrap_or(24.0);
    let animated = doc.times.len() > 1;
    // Time samplings: 0 is the identity; 1 the document's frames.
    let mut ts_block = Vec::new();
    let mut push_ts = |max: u32, per_cycle: f64, times: &[f64]| {
        ts_block.extend_from_slice(&max.to_le_bytes());
        ts_block.extend_from_slice(&per_cycle.to_le_bytes());
        ts_block.extend_from_slice(&(times.len() as u32).to_le_bytes());
        for t in times {
            ts_block.extend_from_slice(&t.to_le_bytes());
        }
    };
    push_ts(1, 1.0, &[0.0]);
    if animated {
        let secs: Vec<f64> = doc.times.iter().map(|t| t / fps).collect();
        let step = secs[1] - secs[0];
        let uniform = step > 0.0
            && secs
                .windows(2)
                .all(|w| ((w[1] - w[0]) - step).abs() <= 1e-9 * step.max(1.0));
        if uniform {
            push_ts(secs.len() as u32, step, &secs[..1]);
        } else {
            push_ts(secs.len() as u32, f64::MAX / 32.0, &secs);
        }
    }
    let frames_ts = if animated { 1 } else { 0 };
    let version = |a: &mut Abc, scope: &str| {
        let (major, minor) = UNREAL_GROOM_VERSION;
        vec![
            a.array(
                "groom_version_major",
                pod::I32,
                1,
                0,
                &[bytes_i32([major])],
                &geom_meta(scope, "int32_t"),
            ),
            a.array(
                "groom_version_minor",
                pod::I32,
                1,
                0,
                &[bytes_i32([minor])],
                &geom_meta(scope, "int32_t"),
            ),
        ]
    };

    let mut children: Vec<(String, String, Node)> = Vec::new();
    let mut used: Vec<String> = vec!["scalp".into()];
    if let Some(scalp) = &doc.scalp {
        let (topo, pos) = scalp.as_read();
        let mut idx = Vec::with_capacity(topo.face_vertices().len());
        let mut counts = Vec::with_capacity(topo.face_count());
        for f in 0..topo.face_count() {
            let face = topo.face(f);
            counts.push(face.len() as i32);
            idx.extend(face.iter().rev().map(|&v| v as i32));
        }
        let mut p_samples = vec![bytes_f32(pos, scale)];
        let mut ts = 0;
        if animated && doc.scalp_samples.len() == doc.times.len() {
            p_samples = doc
                .scalp_samples
                .iter()
                .map(|s| bytes_f32(s, scale))
                .collect();
            ts = frames_ts;
        }
        let [bnds, p] = a.positions(ts, &p_samples);
        let geom = vec![
            bnds,
            p,
            a.array(".faceIndices", pod::I32, 1, 0, &[bytes_i32(idx)], ""),
            a.array(".faceCounts", pod::I32, 1, 0, &[bytes_i32(counts)], ""),
        ];
        let g = a.compound(
            ".geom",
            geom,
            "schema=AbcGeom_PolyMesh_v1;schemaBaseType=AbcGeom_GeomBase_v1",
        );
        let node = a.object(vec![g], &[]);
        children.push((
            "scalp".into(),
            "schema=AbcGeom_PolyMesh_v1;schemaBaseType=AbcGeom_GeomBase_v1;schemaObjTitle=AbcGeom_PolyMesh_v1:.geom".into(),
            node,
        ));
    }
    // Group ids: one per sim layer; style and render layers join theirs.
    let sims: Vec<&str> = doc
        .layers
        .iter()
        .filter(|l| l.role == Role::Sim)
        .map(|l| l.name.as_str())
        .collect();
    for (li, l) in doc.layers.iter().enumerate() {
        let c = &l.curves;
        let owner = match l.role {
            Role::Sim => l.name.clone(),
            _ => l.sim_layer_name(),
        };
        let group = sims
            .iter()
            .position(|s| *s == owner)
            .unwrap_or(sims.len() + li) as i32;
        let mut name = crate::io::usd::identifier(&l.name);
        while used.contains(&name) {
            name.push('_');
        }
        used.push(name.clone());
        let mut p_samples = vec![bytes_f32(c.points(), scale)];
        let mut ts = 0;
        if animated && l.samples.len() == doc.times.len() {
            p_samples = l.samples.iter().map(|s| bytes_f32(s, scale)).collect();
            ts = frames_ts;
        }
        let [bnds, p] = a.positions(ts, &p_samples);
        let n = c.len();
        let counts = bytes_i32((0..n).map(|i| c.curve_len(i) as i32));
        let width = l.width.unwrap_or_else(|| layer_width(c)) * scale;
        let guide = (l.role != Role::Render) as i32;
        let mut arb = version(&mut a, "con");
        arb.push(a.array(
            "groom_group_id",
            pod::I32,
            1,
            0,
            &[bytes_i32(std::iter::repeat_n(group, n))],
            &geom_meta("uni", "int32_t"),
        ));
        arb.push(a.array(
            "groom_guide",
            pod::I32,
            1,
            0,
            &[bytes_i32(std::iter::repeat_n(guide, n))],
            &geom_meta("uni", "int32_t"),
        ));
        arb.push(a.strings("tuft_role", &[l.role.name()], &geom_meta("con", "string")));
        arb.push(a.strings("tuft_scope", &[l.scope.name()], &geom_meta("con", "string")));
        if let Some(s) = &l.sim_layer {
            arb.push(a.strings("tuft_layer", &[s], &geom_meta("con", "string")));
        }
        if let Some(src) = &l.source {
            arb.push(a.array(
                "tuft_source",
                pod::I32,
                1,
                0,
                &[bytes_i32(src.iter().map(|&s| s as i32))],
                &geom_meta("uni", "int32_t"),
            ));
        }
        let geom = vec![
            bnds,
            p,
            a.array("nVertices", pod::I32, 1, 0, &[counts], ""),
            // linear, non-periodic (the basis is unused for linear curves)
            a.scalar("curveBasisAndType", pod::U8, 4, 0, &[vec![1, 0, 1, 1]], ""),
            a.array(
                "width",
                pod::F32,
                1,
                0,
                &[bytes_f32(&[width], 1.0)],
                &geom_meta("con", "float32_t"),
            ),
            a.compound(".arbGeomParams", arb, ""),
        ];
        let g = a.compound(
            ".geom",
            geom,
            "schema=AbcGeom_Curve_v2;schemaBaseType=AbcGeom_GeomBase_v1",
        );
        let node = a.object(vec![g], &[]);
        children.push((
            name,
            "schema=AbcGeom_Curve_v2;schemaBaseType=AbcGeom_GeomBase_v1;schemaObjTitle=AbcGeom_Curve_v2:.geom".into(),
            node,
        ));
    }
    let inherits = a.scalar(".inherits", pod::BOOL, 1, 0, &[vec![1]], "");
    let arb = version(&mut a, "con");
    let arb = a.compound(".arbGeomParams", arb, "");
    let xform = a.compound(".xform", vec![inherits, arb], "schema=AbcGeom_Xform_v3");
    let groom = a.object(vec![xform], &children);
    let top = a.object(
        Vec::new(),
        &[(
            "groom".into(),
            "schema=AbcGeom_Xform_v3;schemaObjTitle=AbcGeom_Xform_v3:.xform".into(),
            groom,
        )],
    );
    let version = a.w.data(&[&0i32.to_le_bytes()]);
    let library = a.w.data(&[&10812i32.to_le_bytes()]);
    let meta = a.w.data(&[
        b"_ai_Application=Tuft;_ai_Description=groom (Unreal Alembic for Grooms convention)",
    ]);
    let ts = a.w.data(&[&ts_block]);
    let indexed = Node::Data(0);
    let root = a.w.group(&[version, library, top, meta, ts, indexed]);
    Ok(a.w.finish(root))
}
