//! Cem Yuksel's `.hair` format (<http://www.cemyuksel.com/research/hairmodels/>):
//! a 128-byte header, then the arrays its flags name, in flag order.

use super::binary::Bytes;
use super::strands::Strands;
use super::ReadError;
use crate::curves::CurveSet;

pub const FLAG_SEGMENTS: u32 = 1;
pub const FLAG_POINTS: u32 = 2;
pub const FLAG_THICKNESS: u32 = 4;
pub const FLAG_TRANSPARENCY: u32 = 8;
pub const FLAG_COLOR: u32 = 16;

pub fn read(bytes: &[u8]) -> Result<(CurveSet, Vec<String>), ReadError> {
    let mut r = Bytes::new(bytes);
    let magic = r.take(4, "header magic")?;
    if magic != b"HAIR" {
        return Err(ReadError::BadMagic {
            format: "Cem Yuksel .hair",
            expected: "'HAIR'".into(),
            found: format!("{:?}", String::from_utf8_lossy(magic)),
        });
    }
    let strands = r.u32("header strand count")? as u64;
    let total = r.u32("header point count")? as u64;
    let flags = r.u32("header flags")?;
    let default_segments = r.u32("header default segment count")?;
    r.seek(128, "strand data (after the 128-byte header)")?;
    if flags & FLAG_POINTS == 0 {
        return Err(ReadError::Invalid {
            what: "header flags have no points array (bit 2): the file holds no geometry".into(),
        });
    }
    let seg_bytes = if flags & FLAG_SEGMENTS != 0 { 2 } else { 0 };
    r.check_count("strands", strands, seg_bytes.max(1))?;
    let segments: Vec<u32> = if flags & FLAG_SEGMENTS != 0 {
        (0..strands)
            .map(|_| r.u16("segment counts").map(|s| s as u32))
            .collect::<Result<_, _>>()?
    } else {
        vec![default_segments; strands as usize]
    };
    let sum: u64 = segments.iter().map(|&s| s as u64 + 1).sum();
    if sum != total {
        return Err(ReadError::Invalid {
            what: format!(
                "the strands' segment counts add up to {sum} points, but the header declares {total}"
            ),
        });
    }
    r.check_count("points", total, 12)?;
    let points = r.f32s(3 * total as usize, "points")?;
    let mut warnings = Vec::new();
    // Per-point extras are read past (and checked for room) but not used.
    for (flag, what, floats) in [
        (FLAG_THICKNESS, "thickness array", 1),
        (FLAG_TRANSPARENCY, "transparency array", 1),
        (FLAG_COLOR, "colour array", 3),
    ] {
        if flags & flag != 0 {
            r.take(4 * floats * total as usize, what)?;
        }
    }
    if r.remaining() > 0 {
        warnings.push(format!(
            "{} trailing bytes after the arrays ignored",
            r.remaining()
        ));
    }
    let mut out = Strands::with_capacity(strands as usize, total as usize);
    let mut start = 0usize;
    for &s in &segments {
        let n = s as usize + 1;
        out.push(&points[3 * start..3 * (start + n)])?;
        start += n;
    }
    let (curves, mut w) = out.into_curves();
    warnings.append(&mut w);
    Ok((curves, warnings))
}

/// Writes curves as a `.hair` file (segments + points arrays), for tests and
/// for the round trip of files Tuft reads.
pub fn write(curves: &CurveSet) -> Vec<u8> {
    let n = curves.len();
    let mut out = Vec::with_capacity(128 + 2 * n + 12 * curves.point_count());
    out.extend_from_slice(b"HAIR");
    out.extend_from_slice(&(n as u32).to_le_bytes());
    out.extend_from_slice(&(curves.point_count() as u32).to_le_bytes());
    out.extend_from_slice(&(FLAG_SEGMENTS | FLAG_POINTS).to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes());
    for v in [1.0f32, 0.0, 0.0, 0.0, 0.0] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    let mut info = [0u8; 88];
    info[..16].copy_from_slice(b"written by Tuft\0");
    out.extend_from_slice(&info);
    for c in 0..n {
        out.extend_from_slice(&((curves.curve_len(c) - 1) as u16).to_le_bytes());
    }
    for x in curves.points() {
        out.extend_from_slice(&x.to_le_bytes());
    }
    out
}
