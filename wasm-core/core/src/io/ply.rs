//! Stanford `.ply`, ASCII and binary (either byte order), told apart by its
//! elements: a **mesh** (the `vertex` element's x, y, z and the `face`
//! element's index list, polygons of any degree) or **strands** as research
//! tools write them (hapPLY's layout: `vertex` x, y, z with optional colour,
//! `strand` with `nsegs` — each strand is the next `nsegs + 1` vertices —
//! and an optional `edge` element; a file with edges but no strands or faces
//! is read as the polylines its edges chain into). Other elements and
//! properties are read past.

use super::mesh_repair::RawMesh;
use super::ReadError;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }
    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }
}

#[derive(Debug)]
struct Property {
    name: String,
    /// `Some(count type)` for a list property.
    list: Option<Scalar>,
    ty: Scalar,
}

#[derive(Debug)]
struct Element {
    name: String,
    count: usize,
    props: Vec<Property>,
}

#[derive(Clone, Copy, PartialEq)]
enum Encoding {
    Ascii,
    Little,
    Big,
}

/// What a PLY file holds.
#[derive(Debug)]
pub enum PlyContent {
    Mesh(RawMesh),
    Strands(crate::curves::CurveSet, Vec<String>),
}

/// Reads a PLY mesh (a strand file is an error that says what it is).
pub fn read(bytes: &[u8]) -> Result<RawMesh, ReadError> {
    match read_any(bytes)? {
        PlyContent::Mesh(m) => Ok(m),
        PlyContent::Strands(c, _) => Err(ReadError::Invalid {
            what: format!(
                "this PLY file holds {} hair strands, not a mesh: it cannot be a scalp",
                c.len()
            ),
        }),
    }
}

/// Reads a PLY file: a mesh, or strands when it has a `strand` element (or
/// only edges).
pub fn read_any(bytes: &[u8]) -> Result<PlyContent, ReadError> {
    if !bytes.starts_with(b"ply") {
        return Err(ReadError::BadMagic {
            format: "PLY",
            expected: "'ply'".into(),
            found: String::from_utf8_lossy(&bytes[..bytes.len().min(8)]).into_owned(),
        });
    }
    let end = find(bytes, b"end_header").ok_or_else(|| ReadError::Invalid {
        what: "PLY header has no end_header line".into(),
    })?;
    let mut body = end + b"end_header".len();
    // The header ends with a newline (\n or \r\n).
    while body < bytes.len() && (bytes[body] == b'\r' || bytes[body] == b'\n') {
        body += 1;
        if bytes[body - 1] == b'\n' {
            break;
        }
    }
    let header = std::str::from_utf8(&bytes[..end]).map_err(|_| ReadError::Invalid {
        what: "PLY header is not ASCII text".into(),
    })?;
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    for (i, line) in header.lines().enumerate() {
        let ln = i + 1;
        let f: Vec<&str> = line.split_ascii_whitespace().collect();
        match f.first().copied() {
            Some("format") => {
                encoding = Some(match f.get(1).copied() {
                    Some("ascii") => Encoding::Ascii,
                    Some("binary_little_endian") => Encoding::Little,
                    Some("binary_big_endian") => Encoding::Big,
                    other => {
                        return Err(ReadError::Syntax {
                            line: ln,
                            message: format!("unknown PLY format {other:?}"),
                        })
                    }
                })
            }
            Some("element") => {
                let (Some(name), Some(count)) = (f.get(1), f.get(2)) else {
                    return Err(ReadError::Syntax {
                        line: ln,
                        message: "element needs a name and a count".into(),
                    });
                };
                let count: usize = count.parse().map_err(|_| ReadError::Syntax {
                    line: ln,
                    message: format!("element count '{count}' is not a number"),
                })?;
                // Every element takes at least one byte of the body.
                if count > bytes.len() - body {
                    return Err(ReadError::CountTooLarge {
                        what: format!("PLY element '{name}'"),
                        count: count as u64,
                        available: (bytes.len() - body) as u64,
                    });
                }
                elements.push(Element {
                    name: name.to_string(),
                    count,
                    props: Vec::new(),
                });
            }
            Some("property") => {
                let e = elements.last_mut().ok_or_else(|| ReadError::Syntax {
                    line: ln,
                    message: "property before any element".into(),
                })?;
                let bad = || ReadError::Syntax {
                    line: ln,
                    message: format!("cannot read property '{line}'"),
                };
                let p = if f.get(1) == Some(&"list") {
                    Property {
                        list: Some(f.get(2).and_then(|s| Scalar::parse(s)).ok_or_else(bad)?),
                        ty: f.get(3).and_then(|s| Scalar::parse(s)).ok_or_else(bad)?,
                        name: f.get(4).ok_or_else(bad)?.to_string(),
                    }
                } else {
                    Property {
                        list: None,
                        ty: f.get(1).and_then(|s| Scalar::parse(s)).ok_or_else(bad)?,
                        name: f.get(2).ok_or_else(bad)?.to_string(),
                    }
                };
                e.props.push(p);
            }
            _ => {}
        }
    }
    let encoding = encoding.ok_or_else(|| ReadError::Invalid {
        what: "PLY header has no format line".into(),
    })?;
    let mut src = Source {
        bytes: &bytes[body..],
        pos: 0,
        encoding,
        base: body,
    };
    let mut m = RawMesh::default();
    m.face_offsets.push(0);
    let mut vertex_count = 0usize;
    let mut nsegs: Vec<f64> = Vec::new();
    let mut edges: Vec<[f64; 2]> = Vec::new();
    let has = |n: &str| elements.iter().any(|e| e.name == n);
    let strand_file = has("strand") || (has("edge") && !has("face"));
    for e in &elements {
        let is_strand = e.name == "strand";
        let is_edge = e.name == "edge" && !has("strand");
        let nsegs_prop = e.props.iter().position(|p| {
            p.list.is_none()
                && matches!(
                    p.name.as_str(),
                    "nsegs" | "nseg" | "segments" | "num_segments"
                )
        });
        if is_strand && nsegs_prop.is_none() {
            return Err(ReadError::Invalid {
                what: "PLY strand element needs an nsegs property".into(),
            });
        }
        let edge_props = (
            e.props
                .iter()
                .position(|p| p.list.is_none() && p.name == "vertex1"),
            e.props
                .iter()
                .position(|p| p.list.is_none() && p.name == "vertex2"),
        );
        if is_edge && (edge_props.0.is_none() || edge_props.1.is_none()) {
            return Err(ReadError::Invalid {
                what: "PLY edge element needs vertex1 and vertex2 properties".into(),
            });
        }
        let mut edge_now = [0f64; 2];
        let is_vertex = e.name == "vertex";
        let is_face = e.name == "face";
        let xyz: Vec<Option<usize>> = e
            .props
            .iter()
            .map(|p| ["x", "y", "z"].iter().position(|a| *a == p.name))
            .collect();
        if is_vertex {
            if xyz.iter().flatten().count() != 3 {
                return Err(ReadError::Invalid {
                    what: "PLY vertex element needs x, y and z properties".into(),
                });
            }
            vertex_count = e.count;
            m.positions.reserve(3 * e.count);
        }
        let face_list = e.props.iter().position(|p| {
            p.list.is_some() && (p.name == "vertex_indices" || p.name == "vertex_index")
        });
        if is_face && face_list.is_none() {
            return Err(ReadError::Invalid {
                what: "PLY face element needs a vertex_indices list".into(),
            });
        }
        let mut xyz_now = [0f32; 3];
        for k in 0..e.count {
            for (pi, p) in e.props.iter().enumerate() {
                if let Some(ct) = p.list {
                    let n = src.scalar(ct, &e.name)?;
                    if !(n >= 0.0 && n.fract() == 0.0 && n <= src.remaining() as f64) {
                        return Err(ReadError::Invalid {
                            what: format!(
                                "PLY {} {k}: list length {n} is not possible here",
                                e.name
                            ),
                        });
                    }
                    for _ in 0..n as usize {
                        let v = src.scalar(p.ty, &e.name)?;
                        if is_face && Some(pi) == face_list {
                            if !(v >= 0.0 && v.fract() == 0.0 && (v as usize) < vertex_count) {
                                return Err(ReadError::Invalid {
                                    what: format!(
                                        "PLY face {k} refers to vertex {v}, but the file has {vertex_count} vertices"
                                    ),
                                });
                            }
                            m.face_vertices.push(v as u32);
                        }
                    }
                    if is_face && Some(pi) == face_list {
                        m.end_face();
                    }
                } else {
                    let v = src.scalar(p.ty, &e.name)?;
                    if let (true, Some(a)) = (is_vertex, xyz[pi]) {
                        xyz_now[a] = v as f32;
                    }
                    if is_strand && Some(pi) == nsegs_prop {
                        nsegs.push(v);
                    }
                    if is_edge && Some(pi) == edge_props.0 {
                        edge_now[0] = v;
                    }
                    if is_edge && Some(pi) == edge_props.1 {
                        edge_now[1] = v;
                    }
                }
            }
            if is_edge {
                edges.push(edge_now);
            }
            if is_vertex {
                if xyz_now.iter().any(|x| !x.is_finite()) {
                    return Err(ReadError::NonFinite {
                        what: format!("PLY vertex {k}"),
                    });
                }
                m.positions.extend_from_slice(&xyz_now);
            }
        }
    }
    if !strand_file {
        return Ok(PlyContent::Mesh(m));
    }
    let pts = &m.positions;
    let mut strands = super::strands::Strands::with_capacity(nsegs.len().max(1), vertex_count);
    if has("strand") {
        let mut at = 0usize;
        for (k, &n) in nsegs.iter().enumerate() {
            if !(n >= 0.0 && n.fract() == 0.0 && at as f64 + n < vertex_count as f64) {
                return Err(ReadError::Invalid {
                    what: format!(
                        "PLY strand {k}: {n} segments from vertex {at} run past the {vertex_count} vertices"
                    ),
                });
            }
            let end = at + n as usize + 1;
            strands.push(&pts[3 * at..3 * end])?;
            at = end;
        }
        let mut out = strands.into_curves();
        if at < vertex_count {
            out.1.push(format!(
                "PLY: {} vertices after the last strand were not used",
                vertex_count - at
            ));
        }
        return Ok(PlyContent::Strands(out.0, out.1));
    }
    // Edges only: chain them into polylines (each vertex at most one next).
    let mut next = vec![u32::MAX; vertex_count];
    let mut has_prev = vec![false; vertex_count];
    for (k, &[a, b]) in edges.iter().enumerate() {
        let ok = |v: f64| v >= 0.0 && v.fract() == 0.0 && (v as usize) < vertex_count;
        if !ok(a) || !ok(b) {
            return Err(ReadError::Invalid {
                what: format!(
                    "PLY edge {k} refers to a vertex outside the {vertex_count} vertices"
                ),
            });
        }
        let (a, b) = (a as usize, b as usize);
        if next[a] != u32::MAX || has_prev[b] || a == b {
            return Err(ReadError::Invalid {
                what: format!(
                    "PLY edge {k} ({a}-{b}) branches or loops: edges must chain into strands"
                ),
            });
        }
        next[a] = b as u32;
        has_prev[b] = true;
    }
    let mut buf = Vec::new();
    for start in 0..vertex_count {
        if has_prev[start] || next[start] == u32::MAX {
            continue;
        }
        buf.clear();
        let mut v = start;
        loop {
            buf.extend_from_slice(&pts[3 * v..3 * v + 3]);
            if next[v] == u32::MAX {
                break;
            }
            v = next[v] as usize;
        }
        strands.push(&buf)?;
    }
    let (c, w) = strands.into_curves();
    Ok(PlyContent::Strands(c, w))
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

struct Source<'a> {
    bytes: &'a [u8],
    pos: usize,
    encoding: Encoding,
    base: usize,
}

impl Source<'_> {
    fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }
    fn scalar(&mut self, ty: Scalar, element: &str) -> Result<f64, ReadError> {
        if self.encoding == Encoding::Ascii {
            while self.pos < self.bytes.len() && self.bytes[self.pos].is_ascii_whitespace() {
                self.pos += 1;
            }
            let start = self.pos;
            while self.pos < self.bytes.len() && !self.bytes[self.pos].is_ascii_whitespace() {
                self.pos += 1;
            }
            if start == self.pos {
                return Err(ReadError::Invalid {
                    what: format!("PLY data ends inside the {element} element"),
                });
            }
            let tok = String::from_utf8_lossy(&self.bytes[start..self.pos]);
            return tok.parse::<f64>().map_err(|_| ReadError::Invalid {
                what: format!("PLY {element} value '{tok}' is not a number"),
            });
        }
        let n = ty.size();
        if self.remaining() < n {
            return Err(ReadError::Truncated {
                what: format!("PLY {element} data"),
                offset: self.base + self.pos,
                needed: n,
                len: self.base + self.bytes.len(),
            });
        }
        let mut b = [0u8; 8];
        b[..n].copy_from_slice(&self.bytes[self.pos..self.pos + n]);
        self.pos += n;
        if self.encoding == Encoding::Big {
            b[..n].reverse();
        }
        Ok(match ty {
            Scalar::I8 => b[0] as i8 as f64,
            Scalar::U8 => b[0] as f64,
            Scalar::I16 => i16::from_le_bytes([b[0], b[1]]) as f64,
            Scalar::U16 => u16::from_le_bytes([b[0], b[1]]) as f64,
            Scalar::I32 => i32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
            Scalar::U32 => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
            Scalar::F32 => f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
            Scalar::F64 => f64::from_le_bytes(b),
        })
    }
}

/// Writes a mesh as binary little-endian PLY (for tests and export).
pub fn write_binary(m: &crate::PolyMesh) -> Vec<u8> {
    // The mesh as it was read (Tuft's repairs are its working copy).
    let (t, points) = m.as_read();
    let mut out = format!(
        "ply\nformat binary_little_endian 1.0\ncomment written by Tuft\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        t.vertex_count(),
        t.face_count()
    )
    .into_bytes();
    for x in points {
        out.extend_from_slice(&x.to_le_bytes());
    }
    for f in 0..t.face_count() {
        let face = t.face(f);
        out.push(face.len().min(255) as u8);
        for v in face.iter().take(255) {
            out.extend_from_slice(&(*v as i32).to_le_bytes());
        }
    }
    out
}
