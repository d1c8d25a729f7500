//! A/B comparison of two states of one groom's sim guides (a review's
//! "where do these differ?"): per-guide displacement and length change, the
//! figures a review reads, the guides that differ most, and a difference map
//! on the scalp.
//!
//! Definitions (the browser's Compare panel, `compare()` and the Node test
//! all use these):
//! - a guide's **displacement** is the largest distance between its points in
//!   `a` and in `b`, point by point (scene units; usually the tip's);
//! - its **length change** is `|L_b / L_a − 1|` with `L` the polyline length
//!   (0 when both are 0, 1 when only `L_a` is);
//! - it has **moved** when its displacement is over [`MOVED`] of `L_a`;
//! - `mean` sums displacements in guide order (layer by layer) and divides by
//!   the count; `p95` is the sorted displacements' element at
//!   `round(0.95 · (n − 1))`.
//!
//! Sums and distances are in f64 from the f32 points, so a reference that
//! follows the same definitions gets the same figures to the last bits.

use std::fmt;

use glam::DVec3;
use rstar::primitives::GeomWithData;
use rstar::RTree;

/// A guide has moved when its displacement is over this fraction of its length.
pub const MOVED: f64 = 0.01;

/// Scalp vertices with this region grow no hair (see `Groom::dominant_layer_per_vertex`).
pub const BARE: u16 = u16::MAX;

/// How many nearby guide roots a scalp vertex's map value blends.
const MAP_K: usize = 4;

/// What is wrong with the two states given.
#[derive(Debug, Clone, PartialEq)]
pub enum CompareError {
    /// `offsets` does not start at 0, decreases, or is empty.
    BadOffsets { layer: usize },
    /// A side's points do not match the offsets (3 floats per point).
    PointCount {
        layer: usize,
        side: char,
        expected: usize,
        got: usize,
    },
}

impl fmt::Display for CompareError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BadOffsets { layer } => write!(
                f,
                "compare layer {layer}: curve offsets must start at 0 and never decrease"
            ),
            Self::PointCount { layer, side, expected, got } => write!(
                f,
                "compare layer {layer}: side {side} has {got} floats where its curves need {expected} \
                 (the two sides are not states of the same groom)"
            ),
        }
    }
}

impl std::error::Error for CompareError {}

/// How one guide differs between the sides.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GuideDiff {
    /// Largest point distance, scene units.
    pub displacement: f64,
    /// `|L_b / L_a − 1|`.
    pub length_change: f64,
    /// `L_a`, scene units.
    pub length: f64,
}

impl GuideDiff {
    pub fn moved(&self) -> bool {
        self.displacement > MOVED * self.length
    }
}

/// The figures of a comparison, over every guide compared.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Figures {
    pub max_displacement: f64,
    pub mean_displacement: f64,
    pub p95_displacement: f64,
    pub length_change_max: f64,
    /// Guides whose displacement is over 1 % of their length.
    pub guides_moved: usize,
    /// Guides compared.
    pub guides: usize,
}

/// One layer of a comparison.
struct LayerDiff {
    layer: usize,
    /// Each guide's root in side `a`.
    roots: Vec<DVec3>,
    diffs: Vec<GuideDiff>,
}

/// A guide of a comparison, by layer and index in it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ranked {
    pub layer: usize,
    pub guide: usize,
    pub displacement: f64,
}

/// The comparison of two states, layer by layer.
#[derive(Default)]
pub struct Comparison {
    layers: Vec<LayerDiff>,
}

fn point(p: &[f32], i: usize) -> DVec3 {
    DVec3::new(p[3 * i] as f64, p[3 * i + 1] as f64, p[3 * i + 2] as f64)
}

fn length(p: &[f32], s: usize, e: usize) -> f64 {
    (s + 1..e)
        .map(|i| point(p, i).distance(point(p, i - 1)))
        .sum()
}

/// Compares one layer's curves (`offsets`: curve `c` is points
/// `offsets[c]..offsets[c + 1]`; xyz interleaved) in states `a` and `b`.
pub fn guide_diffs(
    a: &[f32],
    b: &[f32],
    offsets: &[u32],
    layer: usize,
) -> Result<Vec<GuideDiff>, CompareError> {
    if offsets.first() != Some(&0) || offsets.windows(2).any(|w| w[1] < w[0]) {
        return Err(CompareError::BadOffsets { layer });
    }
    let expected = 3 * *offsets.last().unwrap_or(&0) as usize;
    for (side, p) in [('a', a), ('b', b)] {
        if p.len() != expected {
            return Err(CompareError::PointCount {
                layer,
                side,
                expected,
                got: p.len(),
            });
        }
    }
    Ok(offsets
        .windows(2)
        .map(|w| {
            let (s, e) = (w[0] as usize, w[1] as usize);
            let displacement = (s..e)
                .map(|i| point(a, i).distance(point(b, i)))
                .fold(0.0, f64::max);
            let (la, lb) = (length(a, s, e), length(b, s, e));
            let length_change = if la > 0.0 {
                (lb / la - 1.0).abs()
            } else if lb > 0.0 {
                1.0
            } else {
                0.0
            };
            GuideDiff {
                displacement,
                length_change,
                length: la,
            }
        })
        .collect())
}

impl Comparison {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds groom layer `layer` (its curves in states `a` and `b`); returns its guides' displacements.
    pub fn add_layer(
        &mut self,
        layer: usize,
        a: &[f32],
        b: &[f32],
        offsets: &[u32],
    ) -> Result<&[GuideDiff], CompareError> {
        let diffs = guide_diffs(a, b, offsets, layer)?;
        let roots = offsets[..offsets.len() - 1]
            .iter()
            .map(|&s| point(a, s as usize))
            .collect();
        self.layers.push(LayerDiff {
            layer,
            roots,
            diffs,
        });
        Ok(&self.layers.last().expect("just pushed").diffs)
    }

    fn all(&self) -> impl Iterator<Item = (usize, usize, &GuideDiff)> {
        self.layers.iter().flat_map(|l| {
            l.diffs
                .iter()
                .enumerate()
                .map(move |(g, d)| (l.layer, g, d))
        })
    }

    pub fn figures(&self) -> Figures {
        let mut disp: Vec<f64> = self.all().map(|(_, _, d)| d.displacement).collect();
        let n = disp.len();
        if n == 0 {
            return Figures::default();
        }
        let mean_displacement = disp.iter().sum::<f64>() / n as f64;
        let length_change_max = self
            .all()
            .map(|(_, _, d)| d.length_change)
            .fold(0.0, f64::max);
        let guides_moved = self.all().filter(|(_, _, d)| d.moved()).count();
        disp.sort_by(f64::total_cmp);
        Figures {
            max_displacement: disp[n - 1],
            mean_displacement,
            p95_displacement: disp[(0.95 * (n - 1) as f64).round() as usize],
            length_change_max,
            guides_moved,
            guides: n,
        }
    }

    /// The `k` guides that moved most (largest displacement first; ties by layer, then guide).
    pub fn largest(&self, k: usize) -> Vec<Ranked> {
        let mut all: Vec<Ranked> = self
            .all()
            .filter(|(_, _, d)| d.displacement > 0.0)
            .map(|(layer, guide, d)| Ranked {
                layer,
                guide,
                displacement: d.displacement,
            })
            .collect();
        all.sort_by(|x, y| {
            y.displacement
                .total_cmp(&x.displacement)
                .then(x.layer.cmp(&y.layer))
                .then(x.guide.cmp(&y.guide))
        });
        all.truncate(k);
        all
    }

    /// The difference map on the scalp: per vertex (`positions` xyz), the
    /// displacement of the guides rooted nearby — inverse-square-distance
    /// weights over the [`MAP_K`] nearest roots of the layer growing there
    /// (`regions[v]`, a groom layer index), or of every compared layer when
    /// that one was not compared. NaN where the scalp is bare ([`BARE`]) or
    /// nothing was compared.
    pub fn scalp_map(&self, positions: &[f32], regions: &[u16]) -> Vec<f32> {
        type Root = GeomWithData<[f64; 3], f64>;
        let tree = |ls: &mut dyn Iterator<Item = &LayerDiff>| -> RTree<Root> {
            RTree::bulk_load(
                ls.flat_map(|l| {
                    l.roots
                        .iter()
                        .zip(&l.diffs)
                        .map(|(r, d)| Root::new(r.to_array(), d.displacement))
                })
                .collect(),
            )
        };
        let trees: Vec<(usize, RTree<Root>)> = self
            .layers
            .iter()
            .map(|l| (l.layer, tree(&mut std::iter::once(l))))
            .collect();
        let union = tree(&mut self.layers.iter());
        let nv = positions.len() / 3;
        (0..nv)
            .map(|v| {
                let region = regions.get(v).copied().unwrap_or(BARE);
                if region == BARE || union.size() == 0 {
                    return f32::NAN;
                }
                let t = trees
                    .iter()
                    .find(|(l, t)| *l == region as usize && t.size() > 0)
                    .map_or(&union, |(_, t)| t);
                let x = [
                    positions[3 * v] as f64,
                    positions[3 * v + 1] as f64,
                    positions[3 * v + 2] as f64,
                ];
                let (mut sum, mut wsum) = (0.0, 0.0);
                for (r, d2) in t.nearest_neighbor_iter_with_distance_2(x).take(MAP_K) {
                    if d2 == 0.0 {
                        return r.data as f32;
                    }
                    sum += r.data / d2;
                    wsum += 1.0 / d2;
                }
                (sum / wsum) as f32
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(points: &[[f32; 3]]) -> Vec<f32> {
        points.iter().flatten().copied().collect()
    }

    #[test]
    fn identical_states_differ_nowhere() {
        let a = curve(&[
            [0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 2.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
        ]);
        let mut c = Comparison::new();
        c.add_layer(0, &a, &a, &[0, 3, 5]).unwrap();
        let f = c.figures();
        assert_eq!(
            f,
            Figures {
                guides: 2,
                ..Figures::default()
            }
        );
        assert!(c.largest(5).is_empty());
    }

    #[test]
    fn figures_follow_their_definitions() {
        // Guide 0 (length 2): tip moved 0.5 sideways; guide 1 (length 1) stretched to 1.5.
        let a = curve(&[
            [0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 2.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
        ]);
        let b = curve(&[
            [0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.5, 2.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.5, 0.0],
        ]);
        let mut c = Comparison::new();
        let d = c.add_layer(3, &a, &b, &[0, 3, 5]).unwrap().to_vec();
        assert_eq!(d[0].displacement, 0.5);
        assert!((d[0].length_change - ((1.0f64 + 0.25).sqrt() + 1.0 - 2.0) / 2.0).abs() < 1e-15);
        assert_eq!(d[1].displacement, 0.5);
        assert_eq!(d[1].length_change, 0.5);
        let f = c.figures();
        assert_eq!(
            (f.max_displacement, f.mean_displacement, f.p95_displacement),
            (0.5, 0.5, 0.5)
        );
        assert_eq!((f.guides_moved, f.guides, f.length_change_max), (2, 2, 0.5));
        let top = c.largest(1);
        assert_eq!(
            top,
            vec![Ranked {
                layer: 3,
                guide: 0,
                displacement: 0.5
            }]
        );
    }

    #[test]
    fn a_rigid_motion_of_both_sides_changes_no_figure() {
        let a = curve(&[
            [0.0, 0.0, 0.0],
            [0.1, 1.0, 0.0],
            [0.3, 2.0, 0.2],
            [1.0, 0.0, 0.0],
            [1.2, 1.0, 0.1],
        ]);
        let b = curve(&[
            [0.0, 0.0, 0.0],
            [0.2, 1.0, 0.1],
            [0.9, 1.9, 0.2],
            [1.0, 0.0, 0.0],
            [1.0, 1.3, 0.4],
        ]);
        let q = glam::DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 3.0).normalize(), 0.7);
        let t = DVec3::new(0.25, -0.5, 2.0);
        let moved = |p: &[f32]| -> Vec<f32> {
            p.chunks(3)
                .flat_map(|c| {
                    (q * DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64) + t)
                        .to_array()
                        .map(|x| x as f32)
                })
                .collect()
        };
        let (mut c0, mut c1) = (Comparison::new(), Comparison::new());
        c0.add_layer(0, &a, &b, &[0, 3, 5]).unwrap();
        c1.add_layer(0, &moved(&a), &moved(&b), &[0, 3, 5]).unwrap();
        let (f0, f1) = (c0.figures(), c1.figures());
        assert!((f0.max_displacement - f1.max_displacement).abs() < 1e-6);
        assert!((f0.length_change_max - f1.length_change_max).abs() < 1e-6);
        assert_eq!(f0.guides_moved, f1.guides_moved);
    }

    #[test]
    fn mismatched_sides_name_the_layer_and_side() {
        let a = curve(&[[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
        let mut c = Comparison::new();
        let e = c.add_layer(2, &a, &a[..3], &[0, 2]).err().unwrap();
        assert_eq!(
            e,
            CompareError::PointCount {
                layer: 2,
                side: 'b',
                expected: 6,
                got: 3
            }
        );
        assert!(e.to_string().contains("not states of the same groom"));
        assert_eq!(
            c.add_layer(2, &a, &a, &[1, 2]).err(),
            Some(CompareError::BadOffsets { layer: 2 })
        );
        assert_eq!(
            c.add_layer(2, &a, &a, &[]).err(),
            Some(CompareError::BadOffsets { layer: 2 })
        );
    }

    #[test]
    fn the_scalp_map_reads_nearby_guides_and_leaves_bare_skin_blank() {
        // Two guides of layer 0 rooted at x = 0 and x = 1, displaced 0 and 1.
        let a = curve(&[
            [0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
        ]);
        let b = curve(&[
            [0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            [2.0, 1.0, 0.0],
        ]);
        let mut c = Comparison::new();
        c.add_layer(0, &a, &b, &[0, 2, 4]).unwrap();
        let verts = [
            0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.9, 0.0, 0.0, 5.0, 0.0, 0.0,
        ];
        let m = c.scalp_map(&verts, &[0, 0, 0, 7, BARE]);
        assert_eq!(&m[..3], &[0.0, 1.0, 0.5]);
        // A region whose layer was not compared reads every compared layer.
        assert!(m[3] > 0.9 && m[3] < 1.0, "{}", m[3]);
        assert!(m[4].is_nan());
        // Bounded by the guides' values everywhere.
        assert!(m
            .iter()
            .filter(|x| !x.is_nan())
            .all(|&x| (0.0..=1.0).contains(&x)));
    }
}
