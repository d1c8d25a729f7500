//! AMD TressFX `.tfx`, versions 3 and 4: fixed-length strands (every strand
//! has `vertsPerStrand` points) stored from an offset the header gives.
//! Version 4 stores float4 positions (w = inverse mass), version 3 float3.

use super::binary::Bytes;
use super::strands::Strands;
use super::ReadError;
use crate::curves::CurveSet;

pub const V4_HEADER: usize = 160;
pub const V3_HEADER: usize = 296;

pub fn read(bytes: &[u8]) -> Result<(CurveSet, Vec<String>), ReadError> {
    let mut r = Bytes::new(bytes);
    let version = r.f32("header version")?;
    let strands = r.u32("header strand count")? as u64;
    let per = r.u32("header points per strand")? as u64;
    let (offset, stride) = if version == 4.0 {
        (r.u32("header position offset")? as usize, 4)
    } else if version == 3.0 {
        r.seek(144, "version 3 offsets table")?;
        (r.u32("header vertices offset")? as usize, 3)
    } else {
        return Err(ReadError::BadMagic {
            format: "TressFX .tfx",
            expected: "version 3.0 or 4.0 as the first float".into(),
            found: super::readable_number(version as f64),
        });
    };
    let header = if version == 4.0 { V4_HEADER } else { V3_HEADER };
    r.seek(header, "end of the header")?;
    if offset < header {
        return Err(ReadError::Invalid {
            what: format!("position offset {offset} points inside the {header}-byte header"),
        });
    }
    r.seek(offset, "positions")?;
    if strands == 0 {
        return Ok((CurveSet::empty(), Vec::new()));
    }
    if per < 2 {
        // Every strand is too short to be a curve: say so without walking them.
        return Ok((
            CurveSet::empty(),
            vec![format!("{strands} strand(s) with fewer than 2 points skipped (the header gives {per} points per strand)")],
        ));
    }
    let total = strands
        .checked_mul(per)
        .ok_or_else(|| ReadError::CountTooLarge {
            what: "points (strands × points per strand)".into(),
            count: u64::MAX,
            available: r.remaining() as u64 / (4 * stride),
        })?;
    r.check_count("points (strands × points per strand)", total, 4 * stride)?;
    let raw = r.f32s(stride as usize * total as usize, "positions")?;
    let mut out = Strands::with_capacity(strands as usize, total as usize);
    let mut pts = Vec::with_capacity(3 * per as usize);
    for s in 0..strands as usize {
        pts.clear();
        for p in 0..per as usize {
            let k = (s * per as usize + p) * stride as usize;
            pts.extend_from_slice(&raw[k..k + 3]);
        }
        out.push(&pts)?;
    }
    Ok(out.into_curves())
}

/// The common point count of curves that all have the same, as TressFX needs.
fn equal_length(curves: &CurveSet) -> Result<usize, ReadError> {
    let per = curves.max_points();
    if (0..curves.len()).any(|c| curves.curve_len(c) != per) {
        return Err(ReadError::Invalid {
            what: "TressFX needs every strand to have the same number of points".into(),
        });
    }
    Ok(per)
}

/// Writes equal-length curves as a version 4 `.tfx` (roots pinned: w = 0 on
/// the first two points, as TressFX exporters do).
pub fn write_v4(curves: &CurveSet) -> Result<Vec<u8>, ReadError> {
    let per = equal_length(curves)?;
    let mut out = Vec::with_capacity(V4_HEADER + 16 * curves.point_count());
    out.extend_from_slice(&4.0f32.to_le_bytes());
    for v in [
        curves.len() as u32,
        per as u32,
        V4_HEADER as u32,
        0,
        0,
        0,
        0,
    ] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.resize(V4_HEADER, 0);
    for (i, p) in curves.points().chunks_exact(3).enumerate() {
        let w = if i % per.max(1) < 2 { 0.0f32 } else { 1.0 };
        for x in [p[0], p[1], p[2], w] {
            out.extend_from_slice(&x.to_le_bytes());
        }
    }
    Ok(out)
}

/// Writes equal-length curves as a version 3 `.tfx` (float3 vertices).
pub fn write_v3(curves: &CurveSet) -> Result<Vec<u8>, ReadError> {
    let per = equal_length(curves)?;
    let mut out = Vec::with_capacity(V3_HEADER + 12 * curves.point_count());
    out.extend_from_slice(&3.0f32.to_le_bytes());
    for v in [curves.len() as u32, per as u32, 0, 0] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.resize(144, 0);
    out.extend_from_slice(&(V3_HEADER as u32).to_le_bytes());
    out.resize(V3_HEADER, 0);
    for x in curves.points() {
        out.extend_from_slice(&x.to_le_bytes());
    }
    Ok(out)
}
