//! Opening a USD layer from bytes (text, crate or zip), with the checks that
//! keep a corrupt file from exhausting memory or the stack.

use super::*;

pub(super) fn usd_error(e: impl std::fmt::Display) -> ReadError {
    // anyhow's alternate form carries the cause chain on one line.
    ReadError::Invalid {
        what: format!("USD: {e:#}"),
    }
}

/// Opens the layer data of a USD file of any of the three encodings.
pub(super) fn open(bytes: &[u8], format: Format) -> Result<Box<dyn AbstractData>, ReadError> {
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
pub(super) const MAX_ARRAY_NESTING: usize = 8;

/// Rejects USD text whose `[` brackets (outside strings and comments) nest
/// deeper than [`MAX_ARRAY_NESTING`], before the parser sees it.
pub(super) fn check_array_nesting(text: &str) -> Result<(), ReadError> {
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
pub(super) fn check_crate_header(bytes: &[u8]) -> Result<(), ReadError> {
    let mut r = crate::io::binary::Bytes::new(bytes);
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
