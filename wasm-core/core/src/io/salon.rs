//! USC-HairSalon `.data` (Hu et al. 2015): `i32` strand count, then per
//! strand an `i32` point count and that many `f32[3]`. Strands of 0 or 1
//! points occur in the data set (they mark empty scalp samples) and are
//! skipped with a count.

use super::binary::Bytes;
use super::strands::Strands;
use super::ReadError;
use crate::curves::CurveSet;

pub fn read(bytes: &[u8]) -> Result<(CurveSet, Vec<String>), ReadError> {
    let mut r = Bytes::new(bytes);
    let n = r.i32("strand count")?;
    if n < 0 {
        return Err(ReadError::Invalid {
            what: format!("strand count is {n}"),
        });
    }
    // Each strand needs at least its 4-byte point count.
    r.check_count("strands", n as u64, 4)?;
    let mut out = Strands::with_capacity(n as usize, 0);
    for s in 0..n {
        let k = r.i32(&format!("point count of strand {s}"))?;
        if k < 0 {
            return Err(ReadError::Invalid {
                what: format!("strand {s} has point count {k}"),
            });
        }
        r.check_count(&format!("points of strand {s}"), k as u64, 12)?;
        let pts = r.f32s(3 * k as usize, &format!("points of strand {s}"))?;
        out.push(&pts)?;
    }
    let (curves, mut warnings) = out.into_curves();
    if r.remaining() > 0 {
        warnings.push(format!(
            "{} trailing bytes after the last strand ignored",
            r.remaining()
        ));
    }
    Ok((curves, warnings))
}

pub fn write(curves: &CurveSet) -> Vec<u8> {
    let mut out = Vec::with_capacity(4 + 4 * curves.len() + 12 * curves.point_count());
    out.extend_from_slice(&(curves.len() as i32).to_le_bytes());
    for c in 0..curves.len() {
        out.extend_from_slice(&(curves.curve_len(c) as i32).to_le_bytes());
        let o = curves.offsets()[c] as usize * 3;
        for x in &curves.points()[o..o + 3 * curves.curve_len(c)] {
            out.extend_from_slice(&x.to_le_bytes());
        }
    }
    out
}
