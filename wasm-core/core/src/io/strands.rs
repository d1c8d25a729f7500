//! Collects strands from a reader into flat offsets + points, skipping (and
//! counting) strands with fewer than two points and rejecting NaN/Inf.

use super::ReadError;
use crate::curves::CurveSet;

/// Strands as the file had them, ready to become one layer.
#[derive(Debug, Default)]
pub struct Strands {
    offsets: Vec<u32>,
    points: Vec<f32>,
    /// Strands skipped because they had 0 or 1 points.
    pub skipped_short: usize,
    read: u32,
}

impl Strands {
    pub fn with_capacity(strands: usize, points: usize) -> Self {
        let mut offsets = Vec::with_capacity(strands + 1);
        offsets.push(0);
        Self {
            offsets,
            points: Vec::with_capacity(points * 3),
            ..Self::default()
        }
    }

    /// Adds one strand of xyz points (`pts.len()` a multiple of 3).
    pub fn push(&mut self, pts: &[f32]) -> Result<(), ReadError> {
        let index = self.read;
        self.read += 1;
        if let Some(i) = pts.iter().position(|x| !x.is_finite()) {
            return Err(ReadError::NonFinite {
                what: format!("strand {index} point {}", i / 3),
            });
        }
        if pts.len() < 6 {
            self.skipped_short += 1;
            return Ok(());
        }
        if self.offsets.is_empty() {
            self.offsets.push(0);
        }
        self.points.extend_from_slice(pts);
        let n = (self.points.len() / 3) as u64;
        if n > u32::MAX as u64 {
            return Err(ReadError::CountTooLarge {
                what: "points".into(),
                count: n,
                available: u32::MAX as u64,
            });
        }
        self.offsets.push(n as u32);
        Ok(())
    }

    /// The warnings a reader reports for what it skipped.
    pub fn warnings(&self) -> Vec<String> {
        if self.skipped_short > 0 {
            vec![format!(
                "{} strand(s) with fewer than 2 points skipped",
                self.skipped_short
            )]
        } else {
            Vec::new()
        }
    }

    pub fn into_curves(mut self) -> (CurveSet, Vec<String>) {
        let warnings = self.warnings();
        if self.offsets.is_empty() {
            self.offsets.push(0);
        }
        // Every kept strand has ≥ 2 finite points, so this cannot fail.
        let curves = CurveSet::new(self.offsets, self.points).unwrap_or_else(|_| CurveSet::empty());
        (curves, warnings)
    }
}
