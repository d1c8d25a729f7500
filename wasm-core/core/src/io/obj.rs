//! Wavefront `.obj` meshes: `v` and `f` records (1-based or negative
//! indices, `v/vt/vn` corners), polygons of any degree kept as they are.
//! Every object and group in the file becomes part of one mesh.

use super::mesh_repair::RawMesh;
use super::ReadError;

pub fn read(bytes: &[u8]) -> Result<RawMesh, ReadError> {
    let text = std::str::from_utf8(bytes).map_err(|e| ReadError::Invalid {
        what: format!("not UTF-8 text (byte {})", e.valid_up_to()),
    })?;
    let mut m = RawMesh::default();
    m.face_offsets.push(0);
    for (i, line) in text.lines().enumerate() {
        let line_no = i + 1;
        let mut it = line.split_ascii_whitespace();
        match it.next() {
            Some("v") => {
                for axis in ["x", "y", "z"] {
                    let x = it.next().ok_or_else(|| {
                        syntax(line_no, format!("vertex has no {axis} coordinate"))
                    })?;
                    let v: f32 = x.parse().map_err(|_| {
                        syntax(line_no, format!("vertex {axis} '{x}' is not a number"))
                    })?;
                    if !v.is_finite() {
                        return Err(ReadError::NonFinite {
                            what: format!("line {line_no}: vertex {axis}"),
                        });
                    }
                    m.positions.push(v);
                }
            }
            Some("f") => {
                let vertex_count = m.positions.len() / 3;
                for corner in it {
                    let idx = corner.split('/').next().unwrap_or("");
                    let k: i64 = idx.parse().map_err(|_| {
                        syntax(line_no, format!("face index '{corner}' is not an integer"))
                    })?;
                    let v = if k > 0 {
                        k - 1
                    } else if k < 0 {
                        vertex_count as i64 + k
                    } else {
                        return Err(syntax(
                            line_no,
                            "face index 0 (OBJ indices start at 1)".into(),
                        ));
                    };
                    if v < 0 || v >= vertex_count as i64 {
                        return Err(syntax(
                            line_no,
                            format!(
                                "face index {k} is out of range: {vertex_count} vertices are defined so far"
                            ),
                        ));
                    }
                    m.face_vertices.push(v as u32);
                }
                m.end_face();
            }
            _ => {}
        }
    }
    Ok(m)
}

fn syntax(line: usize, message: String) -> ReadError {
    ReadError::Syntax { line, message }
}

/// Writes a mesh as `.obj` (for tests and export).
pub fn write(m: &crate::PolyMesh) -> String {
    let mut s = String::from("# written by Tuft\n");
    // The mesh as it was read (Tuft's repairs are its working copy).
    let (t, points) = m.as_read();
    for p in points.chunks_exact(3) {
        s.push_str(&format!("v {} {} {}\n", p[0], p[1], p[2]));
    }
    for f in 0..t.face_count() {
        s.push('f');
        for v in t.face(f) {
            s.push_str(&format!(" {}", v + 1));
        }
        s.push('\n');
    }
    s
}
