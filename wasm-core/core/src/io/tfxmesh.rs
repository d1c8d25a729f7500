//! TressFX collision/skin mesh `.tfxmesh` (text): a bone list, then
//! `numOfVertices` lines `i x y z nx ny nz j0..j3 w0..w3`, then
//! `numOfTriangles` lines `i a b c`. Comments start with `#`.

use super::mesh_repair::RawMesh;
use super::ReadError;

pub fn read(bytes: &[u8]) -> Result<RawMesh, ReadError> {
    let text = std::str::from_utf8(bytes).map_err(|e| ReadError::Invalid {
        what: format!("not UTF-8 text (byte {})", e.valid_up_to()),
    })?;
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let mut m = RawMesh::default();
    m.face_offsets.push(0);
    let (mut saw_vertices, mut saw_triangles) = (false, false);
    while let Some((ln, line)) = lines.next() {
        let mut it = line.split_ascii_whitespace();
        let key = it.next().unwrap_or("");
        let count = |it: &mut std::str::SplitAsciiWhitespace| -> Result<usize, ReadError> {
            let c = it.next().unwrap_or("");
            c.parse::<usize>().map_err(|_| ReadError::Syntax {
                line: ln,
                message: format!("{key} '{c}' is not a count"),
            })
        };
        match key {
            "numOfBones" => {
                let n = count(&mut it)?;
                check_lines(n, text.len(), ln, key)?;
                for _ in 0..n {
                    lines.next().ok_or_else(|| eof(key))?;
                }
            }
            "numOfVertices" => {
                let n = count(&mut it)?;
                check_lines(n, text.len(), ln, key)?;
                m.positions.reserve(3 * n);
                for k in 0..n {
                    let (ln, l) = lines.next().ok_or_else(|| eof("vertices"))?;
                    let f: Vec<&str> = l.split_ascii_whitespace().collect();
                    if f.len() < 4 {
                        return Err(ReadError::Syntax {
                            line: ln,
                            message: format!("vertex {k} needs an index and x y z"),
                        });
                    }
                    for x in &f[1..4] {
                        let v: f32 = x.parse().map_err(|_| ReadError::Syntax {
                            line: ln,
                            message: format!("vertex coordinate '{x}' is not a number"),
                        })?;
                        if !v.is_finite() {
                            return Err(ReadError::NonFinite {
                                what: format!("line {ln}: vertex {k}"),
                            });
                        }
                        m.positions.push(v);
                    }
                }
                saw_vertices = true;
            }
            "numOfTriangles" => {
                let n = count(&mut it)?;
                check_lines(n, text.len(), ln, key)?;
                let vc = m.positions.len() / 3;
                for k in 0..n {
                    let (ln, l) = lines.next().ok_or_else(|| eof("triangles"))?;
                    let f: Vec<&str> = l.split_ascii_whitespace().collect();
                    if f.len() < 4 {
                        return Err(ReadError::Syntax {
                            line: ln,
                            message: format!("triangle {k} needs an index and three vertices"),
                        });
                    }
                    for x in &f[1..4] {
                        let v: usize = x.parse().map_err(|_| ReadError::Syntax {
                            line: ln,
                            message: format!("triangle vertex '{x}' is not an index"),
                        })?;
                        if v >= vc {
                            return Err(ReadError::Syntax {
                                line: ln,
                                message: format!(
                                    "triangle {k} refers to vertex {v}, but there are {vc}"
                                ),
                            });
                        }
                        m.face_vertices.push(v as u32);
                    }
                    m.end_face();
                }
                saw_triangles = true;
            }
            _ => {}
        }
    }
    if !saw_vertices || !saw_triangles {
        return Err(ReadError::Invalid {
            what: "a .tfxmesh needs numOfVertices and numOfTriangles sections".into(),
        });
    }
    Ok(m)
}

/// A declared count larger than the file could hold (2 bytes a line) is an
/// error before anything is reserved.
fn check_lines(n: usize, bytes: usize, line: usize, key: &str) -> Result<(), ReadError> {
    if n > bytes / 2 {
        return Err(ReadError::CountTooLarge {
            what: format!("line {line}: {key}"),
            count: n as u64,
            available: (bytes / 2) as u64,
        });
    }
    Ok(())
}

fn eof(what: &str) -> ReadError {
    ReadError::Invalid {
        what: format!("the file ends inside the {what} section"),
    }
}
