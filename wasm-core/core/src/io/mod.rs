//! Reading and writing grooms.
//!
//! Every reader turns bytes into a [`Document`]: an optional scalp mesh and
//! named curve layers, exactly as the file has them, plus warnings for what
//! was usable but odd (a one-point strand skipped, an empty layer dropped).
//! [`Document::into_groom`] then binds the layers to a scalp to make a
//! [`Groom`](crate::groom::Groom) the numerics work on, and
//! [`Document::from_groom`] goes back for writing.
//!
//! Readers never panic on bad bytes: every count is checked against the bytes
//! left before anything is allocated, and every failure is a [`ReadError`]
//! whose message names the field or line that is wrong. Each has a fuzz target
//! (`wasm-core/fuzz`).

pub mod alembic;
mod binary;
pub mod ct2hair;
pub mod document;
pub mod emotes;
pub mod hair;
pub mod mesh_repair;
pub mod obj;
pub mod ops;
pub mod ply;
pub mod salon;
mod scalp;
pub mod sink;
pub mod strands;
pub mod tfx;
pub mod tfx2;
pub mod tfxmesh;
pub mod usd;

#[cfg(test)]
mod stream_tests;
#[cfg(test)]
mod tests;

use std::fmt;

pub use document::{DocLayer, Document, LoadedGroom, StrandColors};

use crate::error::{CurveError, GroomError, MeshError};

/// The file formats Tuft reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Usda,
    Usdc,
    Usdz,
    /// Cem Yuksel's `.hair`.
    Hair,
    /// USC-HairSalon `.data`.
    HairSalon,
    /// AMD TressFX 2 ASCII `.tfx`.
    Tfx2,
    Tfx3,
    Tfx4,
    /// CT2Hair binary `.bin` strands.
    Ct2Hair,
    /// Alembic (Ogawa) `.abc`.
    Alembic,
    Obj,
    Ply,
    /// TressFX collision mesh `.tfxmesh` (text).
    TfxMesh,
}

impl Format {
    pub fn name(self) -> &'static str {
        match self {
            Format::Usda => "usda",
            Format::Usdc => "usdc",
            Format::Usdz => "usdz",
            Format::Hair => "hair",
            Format::HairSalon => "hairsalon-data",
            Format::Tfx2 => "tfx2",
            Format::Ct2Hair => "ct2hair-bin",
            Format::Tfx3 => "tfx3",
            Format::Tfx4 => "tfx4",
            Format::Alembic => "alembic",
            Format::Obj => "obj",
            Format::Ply => "ply",
            Format::TfxMesh => "tfxmesh",
        }
    }

    /// Whether the format is read as a mesh by [`read_mesh`] (a PLY file may
    /// also hold strands: [`read`] tells them apart by its elements).
    pub fn is_mesh_only(self) -> bool {
        matches!(self, Format::Obj | Format::Ply | Format::TfxMesh)
    }

    /// Detects the format from the leading bytes, falling back to the file
    /// name's extension for formats without a magic number.
    pub fn detect(bytes: &[u8], name: &str) -> Result<Self, ReadError> {
        let ext = name
            .rsplit_once('.')
            .map(|(_, e)| e.to_ascii_lowercase())
            .unwrap_or_default();
        if bytes.starts_with(b"PXR-USDC") {
            return Ok(Format::Usdc);
        }
        if bytes.starts_with(b"#usda") {
            return Ok(Format::Usda);
        }
        if bytes.starts_with(b"PK\x03\x04") && ext != "abc" {
            return Ok(Format::Usdz);
        }
        if bytes.starts_with(b"HAIR") {
            return Ok(Format::Hair);
        }
        if bytes.starts_with(b"Ogawa") {
            return Ok(Format::Alembic);
        }
        if bytes.starts_with(b"ply") {
            return Ok(Format::Ply);
        }
        match ext.as_str() {
            "usda" | "usd" | "usdc" | "usdz" => Err(ReadError::BadMagic {
                format: "USD",
                expected: "'#usda', 'PXR-USDC' or a zip archive".into(),
                found: magic_text(bytes),
            }),
            "hair" => Err(ReadError::BadMagic {
                format: "Cem Yuksel .hair",
                expected: "'HAIR'".into(),
                found: magic_text(bytes),
            }),
            "abc" => Err(ReadError::BadMagic {
                format: "Alembic",
                expected: "'Ogawa' (HDF5 Alembic files are not supported)".into(),
                found: magic_text(bytes),
            }),
            "ply" => Err(ReadError::BadMagic {
                format: "PLY",
                expected: "'ply'".into(),
                found: magic_text(bytes),
            }),
            "tfx" if bytes.trim_ascii_start().starts_with(b"version") => Ok(Format::Tfx2),
            "bin" => Ok(Format::Ct2Hair),
            "tfx" => {
                if bytes.len() < 4 {
                    return Err(ReadError::Truncated {
                        what: "TressFX header version".into(),
                        offset: 0,
                        needed: 4,
                        len: bytes.len(),
                    });
                }
                let v = f32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]);
                if v == 4.0 {
                    Ok(Format::Tfx4)
                } else if v == 3.0 {
                    Ok(Format::Tfx3)
                } else {
                    Err(ReadError::BadMagic {
                        format: "TressFX .tfx",
                        expected: "version 3.0 or 4.0 as the first float".into(),
                        found: readable_number(v as f64),
                    })
                }
            }
            "data" => Ok(Format::HairSalon),
            "obj" => Ok(Format::Obj),
            "tfxmesh" => Ok(Format::TfxMesh),
            _ => Err(ReadError::UnknownFormat {
                name: name.to_string(),
            }),
        }
    }
}

pub(crate) fn magic_text(bytes: &[u8]) -> String {
    let head = &bytes[..bytes.len().min(8)];
    if head.is_empty() {
        return "an empty file".into();
    }
    let printable = head.iter().all(|b| b.is_ascii_graphic() || *b == b' ');
    if printable {
        format!("'{}'", String::from_utf8_lossy(head))
    } else {
        head.iter()
            .map(|b| format!("{b:02x}"))
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// What is wrong with a file. `Display` gives one line naming the problem;
/// the command line prefixes it with the file name.
#[derive(Debug, Clone, PartialEq)]
pub enum ReadError {
    /// The name and bytes match no format Tuft reads.
    UnknownFormat {
        name: String,
    },
    /// The leading bytes are not the format's magic number.
    BadMagic {
        format: &'static str,
        expected: String,
        found: String,
    },
    /// The file ends inside a field.
    Truncated {
        what: String,
        offset: usize,
        needed: usize,
        len: usize,
    },
    /// A declared count needs more bytes than the file has.
    CountTooLarge {
        what: String,
        count: u64,
        available: u64,
    },
    /// A point coordinate is NaN or infinite.
    NonFinite {
        what: String,
    },
    /// A text line could not be parsed.
    Syntax {
        line: usize,
        message: String,
    },
    /// Well-formed, but not something Tuft can use (for example an unknown
    /// curve basis).
    Unsupported {
        what: String,
    },
    /// Structurally wrong content (inconsistent counts, bad indices).
    Invalid {
        what: String,
    },
    /// The file holds no curves at all (and is not a mesh file).
    NoCurves,
    /// Work that needs a scalp mesh got none.
    NoScalp,
    Mesh(MeshError),
    Curves {
        layer: String,
        error: CurveError,
    },
    Groom(GroomError),
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::UnknownFormat { name } => write!(
                f,
                "unknown file format for '{name}' (Tuft reads .usda .usdc .usdz .abc .hair .data .tfx .bin .ply .obj .tfxmesh)"
            ),
            Self::BadMagic {
                format,
                expected,
                found,
            } => write!(f, "not a {format} file: expected {expected}, found {found}"),
            Self::Truncated {
                what,
                offset,
                needed,
                len,
            } => {
                if *needed == 0 {
                    write!(f, "truncated: {what} starts at byte {offset}, past the end of the {len}-byte file")
                } else {
                    write!(
                        f,
                        "truncated: {what} needs {needed} bytes at byte {offset}, but the file has {len} bytes"
                    )
                }
            }
            Self::CountTooLarge {
                what,
                count,
                available,
            } => write!(
                f,
                "{what}: the file declares {count}, but its size allows at most {available}"
            ),
            Self::NonFinite { what } => write!(f, "{what} is NaN or infinite"),
            Self::Syntax { line, message } => write!(f, "line {line}: {message}"),
            Self::Unsupported { what } => write!(f, "unsupported: {what}"),
            Self::Invalid { what } => write!(f, "{what}"),
            Self::NoCurves => write!(f, "the file holds no curves"),
            // No advice here: the CLI adds its flag, the browser a file picker.
            Self::NoScalp => write!(f, "no scalp mesh: the file has none"),
            Self::Mesh(e) => write!(f, "scalp: {e}"),
            Self::Curves { layer, error } => write!(f, "layer '{layer}': {error}"),
            Self::Groom(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ReadError {}

/// A number as a message shows it: four significant digits at most, and
/// scientific notation only for the very large or very small (a header that
/// is not a float reads as "2.070e-19", not as twenty digits).
pub fn readable_number(v: f64) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-3..1e6).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{v:.3e}")
    }
}

impl From<MeshError> for ReadError {
    fn from(e: MeshError) -> Self {
        Self::Mesh(e)
    }
}
impl From<GroomError> for ReadError {
    fn from(e: GroomError) -> Self {
        Self::Groom(e)
    }
}

/// Reads any supported file. `name` is the file name (its extension helps
/// formats without a magic number; its stem names single-layer files).
pub fn read(bytes: &[u8], name: &str) -> Result<Document, ReadError> {
    let format = Format::detect(bytes, name)?;
    let stem = file_stem(name);
    let mut doc = match format {
        Format::Usda | Format::Usdc | Format::Usdz => usd::read(bytes, format)?,
        Format::Hair => Document::single(format, hair::read(bytes)?, &stem),
        Format::HairSalon => Document::single(format, salon::read(bytes)?, &stem),
        Format::Tfx3 | Format::Tfx4 => Document::single(format, tfx::read(bytes)?, &stem),
        Format::Tfx2 => Document::single(format, tfx2::read(bytes)?, &stem),
        Format::Ct2Hair => Document::single(format, ct2hair::read(bytes)?, &stem),
        Format::Alembic => alembic::read(bytes)?,
        Format::Ply => match ply::read_any(bytes)? {
            ply::PlyContent::Strands(curves, warnings) => {
                Document::single(format, (curves, warnings), &stem)
            }
            ply::PlyContent::Mesh(raw) => {
                let mut warnings = Vec::new();
                let mesh = mesh_repair::build(raw, &mut warnings)?;
                Document::mesh_only(format, mesh, warnings)
            }
        },
        Format::Obj | Format::TfxMesh => {
            let (mesh, warnings) = read_mesh_as(bytes, format)?;
            Document::mesh_only(format, mesh, warnings)
        }
    };
    doc.format = format;
    doc.drop_empty_layers();
    Ok(doc)
}

/// Reads a scalp mesh from any format that holds one (a mesh file, or the
/// scalp of a USD groom).
pub fn read_mesh(bytes: &[u8], name: &str) -> Result<(crate::PolyMesh, Vec<String>), ReadError> {
    let format = Format::detect(bytes, name)?;
    if format.is_mesh_only() {
        return read_mesh_as(bytes, format);
    }
    let doc = read(bytes, name)?;
    match doc.scalp {
        Some(m) => Ok((m, doc.warnings)),
        None => Err(ReadError::Invalid {
            what: format!("a {} file without a mesh cannot be a scalp", format.name()),
        }),
    }
}

fn read_mesh_as(bytes: &[u8], format: Format) -> Result<(crate::PolyMesh, Vec<String>), ReadError> {
    let raw = match format {
        Format::Obj => obj::read(bytes)?,
        Format::Ply => ply::read(bytes)?,
        Format::TfxMesh => tfxmesh::read(bytes)?,
        other => {
            return Err(ReadError::Unsupported {
                what: format!("{} is not a mesh format", other.name()),
            })
        }
    };
    let mut warnings = Vec::new();
    let mesh = mesh_repair::build(raw, &mut warnings)?;
    Ok((mesh, warnings))
}

/// The file name without folders and extension.
pub fn file_stem(name: &str) -> String {
    let base = name.rsplit(['/', '\\']).next().unwrap_or(name);
    let stem = base.split_once('.').map_or(base, |(s, _)| s);
    if stem.is_empty() {
        "hair".into()
    } else {
        stem.to_string()
    }
}
