//! CT2Hair's binary `.bin` strands (Shen et al., SIGGRAPH 2023): an int32
//! strand count, then per strand an int32 point count and that many records
//! of seven float32 (x, y, z and four per-point fields Tuft does not use).
//! Little-endian. There is no magic number: the extension names the format,
//! and the counts must account for every byte of the file.

use super::binary::Bytes;
use super::strands::Strands;
use super::ReadError;
use crate::curves::CurveSet;

/// Floats per point record.
const RECORD: usize = 7;

pub fn read(bytes: &[u8]) -> Result<(CurveSet, Vec<String>), ReadError> {
    let mut r = Bytes::new(bytes);
    let count = r.i32("strand count")?;
    if count < 0 {
        return Err(ReadError::Invalid {
            what: format!("CT2Hair .bin: strand count {count} is negative"),
        });
    }
    // Every strand takes at least its 4-byte point count.
    r.check_count("strands", count as u64, 4)?;
    let mut out = Strands::with_capacity(count as usize, 0);
    let mut pts = Vec::new();
    for s in 0..count as usize {
        let n = r.i32("strand point count")?;
        if n < 0 {
            return Err(ReadError::Invalid {
                what: format!("CT2Hair .bin: strand {s} has {n} points"),
            });
        }
        r.check_count(
            &format!("points of strand {s}"),
            n as u64,
            (4 * RECORD) as u64,
        )?;
        let raw = r.f32s(RECORD * n as usize, "point records")?;
        pts.clear();
        for rec in raw.chunks_exact(RECORD) {
            pts.extend_from_slice(&rec[..3]);
        }
        out.push(&pts)?;
    }
    let (curves, mut warnings) = out.into_curves();
    if r.remaining() > 0 {
        warnings.push(format!(
            "CT2Hair .bin: {} bytes after the last strand were not read",
            r.remaining()
        ));
    }
    Ok((curves, warnings))
}

/// Writes curves as a CT2Hair `.bin` (the four extra fields zero).
pub fn write(curves: &CurveSet) -> Vec<u8> {
    let mut out = Vec::with_capacity(4 + curves.len() * 4 + curves.points().len() / 3 * 28);
    out.extend((curves.len() as i32).to_le_bytes());
    for c in 0..curves.len() {
        out.extend((curves.curve_len(c) as i32).to_le_bytes());
        for i in 0..curves.curve_len(c) {
            let p = curves.point(c, i);
            for x in [p.x as f32, p.y as f32, p.z as f32, 0.0, 0.0, 0.0, 0.0] {
                out.extend(x.to_le_bytes());
            }
        }
    }
    out
}
