//! Curve sets stored flat: curve `c` owns points `offsets[c]..offsets[c + 1]`
//! of `points` (xyz interleaved `f32`, the layout three.js buffers take).

use crate::error::CurveError;
use glam::DVec3;

#[derive(Clone, Debug, PartialEq)]
pub struct CurveSet {
    offsets: Vec<u32>,
    points: Vec<f32>,
}

impl CurveSet {
    /// Validates offsets and points: every curve has ≥ 2 finite points.
    pub fn new(offsets: Vec<u32>, points: Vec<f32>) -> Result<Self, CurveError> {
        if points.len() % 3 != 0 {
            return Err(CurveError::PointsNotXyz { len: points.len() });
        }
        if offsets.is_empty() || offsets[0] != 0 {
            return Err(CurveError::BadOffsets {
                reason: "the first offset must be 0",
            });
        }
        if *offsets.last().unwrap_or(&0) as usize != points.len() / 3 {
            return Err(CurveError::BadOffsets {
                reason: "the last offset must equal the number of points",
            });
        }
        for (c, w) in offsets.windows(2).enumerate() {
            if w[1] < w[0] {
                return Err(CurveError::BadOffsets {
                    reason: "offsets must not decrease",
                });
            }
            if w[1] - w[0] < 2 {
                return Err(CurveError::TooFewPoints {
                    curve: c as u32,
                    points: w[1] - w[0],
                });
            }
        }
        if let Some(i) = points.iter().position(|x| !x.is_finite()) {
            let p = (i / 3) as u32;
            let c = offsets.partition_point(|&o| o <= p) - 1;
            return Err(CurveError::NonFinitePoint {
                curve: c as u32,
                point: p - offsets[c],
            });
        }
        Ok(Self { offsets, points })
    }

    /// `count` curves of `points_per_curve` points each.
    pub fn uniform(points_per_curve: u32, points: Vec<f32>) -> Result<Self, CurveError> {
        let total = (points.len() / 3) as u32;
        let n = total.checked_div(points_per_curve).unwrap_or(0);
        let offsets = (0..=n).map(|c| c * points_per_curve).collect();
        Self::new(offsets, points)
    }

    pub fn empty() -> Self {
        Self {
            offsets: vec![0],
            points: Vec::new(),
        }
    }

    pub fn len(&self) -> usize {
        self.offsets.len() - 1
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    pub fn point_count(&self) -> usize {
        self.points.len() / 3
    }
    pub fn offsets(&self) -> &[u32] {
        &self.offsets
    }
    pub fn points(&self) -> &[f32] {
        &self.points
    }
    pub fn points_mut(&mut self) -> &mut [f32] {
        &mut self.points
    }
    pub fn curve_len(&self, c: usize) -> usize {
        (self.offsets[c + 1] - self.offsets[c]) as usize
    }
    /// The largest point count of any curve.
    pub fn max_points(&self) -> usize {
        self.offsets
            .windows(2)
            .map(|w| (w[1] - w[0]) as usize)
            .max()
            .unwrap_or(0)
    }
    #[inline]
    pub fn point(&self, c: usize, i: usize) -> DVec3 {
        let k = (self.offsets[c] as usize + i) * 3;
        DVec3::new(
            self.points[k] as f64,
            self.points[k + 1] as f64,
            self.points[k + 2] as f64,
        )
    }
    pub fn root(&self, c: usize) -> DVec3 {
        self.point(c, 0)
    }
    /// Arc length of curve `c`.
    pub fn length(&self, c: usize) -> f64 {
        (1..self.curve_len(c))
            .map(|i| self.point(c, i).distance(self.point(c, i - 1)))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validates_and_names_the_bad_point() {
        let pts = vec![0., 0., 0., 0., 0., 1., 1., 0., 0., 1., 0., 1., 1., 0., 2.];
        let c = CurveSet::new(vec![0, 2, 5], pts.clone()).unwrap();
        assert_eq!(c.len(), 2);
        assert_eq!(c.max_points(), 3);
        assert!((c.length(1) - 2.0).abs() < 1e-12);
        let mut bad = pts.clone();
        bad[10] = f32::INFINITY;
        assert_eq!(
            CurveSet::new(vec![0, 2, 5], bad).unwrap_err(),
            CurveError::NonFinitePoint { curve: 1, point: 1 }
        );
        assert_eq!(
            CurveSet::new(vec![0, 1, 5], pts.clone()).unwrap_err(),
            CurveError::TooFewPoints {
                curve: 0,
                points: 1
            }
        );
        assert!(matches!(
            CurveSet::new(vec![0, 2, 4], pts.clone()),
            Err(CurveError::BadOffsets { .. })
        ));
        assert!(matches!(
            CurveSet::new(vec![0, 2], pts[..4].to_vec()),
            Err(CurveError::PointsNotXyz { len: 4 })
        ));
    }
}
