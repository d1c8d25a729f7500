//! The scalp as a hard floor for hair: where a point is over the surface
//! (signed by the surface normal at its closest point), cheaply enough to ask
//! for every moved point of a brush step or a mover update.
//!
//! The exact answer is a closest-point query ([`ClosestPoint`], a bounding-
//! volume hierarchy over the scalp's triangles). Most hair points are far from the scalp, and
//! the rest close to a few of its triangles, so [`Floor`] puts a grid over
//! the scalp's surroundings with cell size `h`:
//!
//! - a **near** cell lists every triangle within `2h` of its centre, so a
//!   point in it whose nearest listed triangle is within `h` has found its
//!   exact closest point (any triangle within `h` of a point in the cell is
//!   within `h + 0.87h` of the centre, hence listed);
//! - a **far** cell has no triangle within `2h` of its centre, so every point
//!   in it is more than `h` from the surface and on the same side as the
//!   centre (the segment between them, shorter than `0.87h`, cannot cross
//!   it); the centre's side is asked once, the first time a point lands in
//!   the cell.
//!
//! A moved sim guide is mostly near where it rests or where it last was, so
//! the mover also keeps [`Anchors`]: a point per sim-guide point with a lower
//! bound of its clearance (the rest points at first, their clearance worked
//! out the first time a point needs it; then where the floor last found them
//! clear). A point within `c − need` of an anchor `c` above is `need` above
//! with no query (the distance is 1-Lipschitz). The anchor is asked first,
//! by squared lengths (no square root); the walk along the strand from the
//! point before only where it cannot tell, then the grid. On a dragged step
//! of the core's brush bench (1,717 sim guides, 53,056 moved points) the
//! anchors vouch for 51,301, the walk for 69, and 1,686 go to the grid; when
//! the walk was asked first (30,000 points) each of its points moved its
//! anchor, 21,000 writes a step, and cost a square root more. Like the walk
//! and the far cells, they answer with the physical side, which differs from
//! the closest normal's only at a medial point between two sheets: which of
//! them answers a point changes such rows only (6 of 23,240 in the floor's
//! test with anchors first, 2 with the walk first).
//!
//! Everything else (a point in a near cell farther than `h` from every
//! listed triangle, a point outside the grid) takes the exact query.
//! [`Floor::probe`] is always exact; [`Floor::above`] answers "at least this
//! high?" from the grid where it can. Far from the surface a point's side is
//! the side it is on physically (the centre's), which is the closest
//! normal's side except on the medial surface between two sheets that face
//! each other (an ear and the head behind it), where the physical side is the
//! one that matters for hair.

use std::sync::atomic::{AtomicI8, Ordering};

use glam::DVec3;

use crate::mesh::closest::{closest_on_triangle, ClosestPoint};
use crate::PolyMesh;

/// The floor's clearance, × the strand's length: how far above the scalp a
/// pushed point lands (brushes and the mover).
pub const FLOOR_CLEARANCE: f64 = 0.01;
/// Depths within this fraction of the scalp's bounding diagonal count as on
/// the surface: the floor's tolerance.
pub const FLOOR_TOLERANCE: f64 = 1e-5;
/// The most grid cells a floor keeps (one byte each, plus the near cells'
/// triangle lists).
const MAX_CELLS: f64 = 4_194_304.0;

/// The scalp as a floor: its triangles, a closest-point index and the grid.
pub struct Floor {
    scalp: PolyMesh,
    closest: ClosestPoint,
    grid: Grid,
    /// [`FLOOR_TOLERANCE`] × the scalp's bounding diagonal.
    pub tolerance: f64,
}

/// How far out from the scalp a floor for `groom`'s hair reaches: one and a
/// half times its longest curve.
fn reach_for(groom: &crate::Groom) -> f64 {
    let longest = groom
        .layers
        .iter()
        .flat_map(|l| (0..l.curves.len()).map(|c| l.curves.length(c)))
        .fold(0.0, f64::max);
    1.5 * longest
}

/// A groom's floor, built the first time it is asked for
/// ([`LazyFloor::get`]), and shared by every mover made over the same groom
/// (a new method, a new style-guide set): building one was a third of a
/// mover's set-up, and an app can show the groom before it is needed.
pub struct LazyFloor {
    scalp: PolyMesh,
    reach: f64,
    built: std::sync::OnceLock<Floor>,
}

impl LazyFloor {
    /// [`Floor::for_groom`], not built yet.
    pub fn for_groom(groom: &crate::Groom) -> Self {
        Self {
            scalp: groom.scalp.clone(),
            reach: reach_for(groom),
            built: std::sync::OnceLock::new(),
        }
    }

    /// The floor, built now if it is not yet.
    pub fn get(&self) -> &Floor {
        self.built
            .get_or_init(|| Floor::new(&self.scalp, self.reach))
    }

    /// Whether [`Self::get`] has built it.
    pub fn is_built(&self) -> bool {
        self.built.get().is_some()
    }

    /// Whether this is `groom`'s floor: the same scalp, the same reach.
    pub fn serves(&self, groom: &crate::Groom) -> bool {
        let (a, b) = (&self.scalp, &groom.scalp);
        a.positions() == b.positions()
            && a.topology().face_offsets() == b.topology().face_offsets()
            && a.topology().face_vertices() == b.topology().face_vertices()
            && self.reach == reach_for(groom)
    }
}

impl std::fmt::Debug for LazyFloor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LazyFloor")
            .field("reach", &self.reach)
            .field("built", &self.is_built())
            .finish()
    }
}

/// Where a point is over the floor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Depth {
    /// Signed distance to the surface (negative: below).
    pub depth: f64,
    /// The surface normal at the closest point.
    pub normal: DVec3,
}

impl Floor {
    /// A floor for hair within `reach` of the scalp (points farther out are
    /// answered exactly, only more slowly).
    pub fn new(scalp: &PolyMesh, reach: f64) -> Self {
        let (lo, hi) = scalp.bounds();
        let diag = lo.distance(hi);
        let reach = if reach.is_finite() && reach > 0.0 {
            reach
        } else {
            0.1 * diag
        };
        Self {
            closest: ClosestPoint::new(scalp),
            grid: Grid::new(scalp, lo - DVec3::splat(reach), hi + DVec3::splat(reach)),
            tolerance: FLOOR_TOLERANCE * diag,
            scalp: scalp.clone(),
        }
    }

    /// A floor for `groom`'s hair: reaching one and a half times its longest
    /// curve out from the scalp.
    pub fn for_groom(groom: &crate::Groom) -> Self {
        Self::new(&groom.scalp, reach_for(groom))
    }

    /// The scalp the floor was built from.
    pub fn scalp(&self) -> &PolyMesh {
        &self.scalp
    }

    /// The exact signed depth of `p` and the normal at its closest point.
    pub fn probe(&self, p: DVec3) -> Option<Depth> {
        if let Some(Near::Exact { tri, u, v, dist, q }) = self.grid.near(p) {
            return Some(self.signed(p, q, dist, tri, u, v));
        }
        self.past_grid(p)
    }

    /// [`Self::probe`] for a point the grid has just failed to answer
    /// exactly ([`Self::bound`] gave no [`Bound::Exact`]): the hierarchy's
    /// query alone, since asking the grid again would fail again. A failing
    /// grid lookup is its most expensive kind (it reads the whole list).
    fn past_grid(&self, p: DVec3) -> Option<Depth> {
        let s = self.closest.project(p)?;
        Some(self.signed(p, s.point, s.distance, s.triangle, s.u, s.v))
    }

    /// Whether `p` is at least `height` above the surface (signed: a negative
    /// height asks "no deeper than"). Exact where the grid cannot tell.
    pub fn above(&self, p: DVec3, height: f64) -> bool {
        match self.bound(p) {
            Bound::Exact(d) => d.depth >= height,
            Bound::Beyond { above, at_least } if height.abs() < at_least => above,
            Bound::Unknown | Bound::Beyond { .. } => {
                self.past_grid(p).is_none_or(|d| d.depth >= height)
            }
        }
    }

    /// What the grid tells of `p` without the exact query where it can.
    pub fn bound(&self, p: DVec3) -> Bound {
        match self.grid.near(p) {
            Some(Near::Exact { tri, u, v, dist, q }) => {
                Bound::Exact(self.signed(p, q, dist, tri, u, v))
            }
            Some(Near::Far {
                centre,
                side,
                at_least,
            }) => {
                let s = match side.load(Ordering::Relaxed) {
                    0 => {
                        let s = match self.probe(centre) {
                            Some(d) if d.depth < 0.0 => -1,
                            _ => 1,
                        };
                        side.store(s, Ordering::Relaxed);
                        s
                    }
                    s => s,
                };
                Bound::Beyond {
                    above: s > 0,
                    at_least,
                }
            }
            None => Bound::Unknown,
        }
    }

    fn signed(&self, p: DVec3, q: DVec3, dist: f64, tri: u32, u: f64, v: f64) -> Depth {
        let n = self.scalp.triangle_normal(tri as usize, u, v);
        // The sign from the normal; the size from the distance (exact off edges too).
        Depth {
            depth: if (p - q).dot(n) < 0.0 { -dist } else { dist },
            normal: n,
        }
    }

    /// Turns the segment from `prev` to `p` about `prev`, as little as
    /// needed, until `p` is at least `want - slack` above the surface (exact
    /// on a plane; a few tries for curvature). The length never changes.
    /// `probe` gives the depth (a mirrored view may wrap [`Self::probe`]).
    /// Returns whether it cleared.
    pub fn lift(
        probe: impl Fn(DVec3) -> Option<Depth>,
        prev: DVec3,
        p: &mut DVec3,
        len: f64,
        want: f64,
        slack: f64,
    ) -> bool {
        match probe(*p) {
            Some(first) => Self::lift_from(probe, first, prev, p, len, want, slack),
            None => true,
        }
    }

    /// [`Self::lift`] for a point whose depth `first` (what `probe` gives
    /// there) is known already: the same turns, one query fewer.
    pub fn lift_from(
        probe: impl Fn(DVec3) -> Option<Depth>,
        first: Depth,
        prev: DVec3,
        p: &mut DVec3,
        len: f64,
        want: f64,
        slack: f64,
    ) -> bool {
        let len = len.max(f64::MIN_POSITIVE);
        let mut known = Some(first);
        for _ in 0..4 {
            let Some(Depth { depth, normal: n }) = known.take().or_else(|| probe(*p)) else {
                return true;
            };
            if depth >= want - slack {
                return true;
            }
            let u = (*p - prev) / len;
            // The height the segment's tip must gain over the plane, per unit length.
            let h = (u.dot(n) + (want - depth) / len).min(1.0);
            let tangent = (u - n * u.dot(n))
                .try_normalize()
                .unwrap_or_else(|| n.any_orthonormal_vector());
            *p = prev + (tangent * (1.0 - h * h).max(0.0).sqrt() + n * h) * len;
        }
        probe(*p).is_none_or(|d| d.depth >= want - slack)
    }

    /// The depth a point that was at `before` (depth `d0`) must keep, and the
    /// slack allowed: `clearance` above the surface, or the surface itself
    /// for a point already closer than that, or where it was if it was below
    /// (no slack there, so repeated steps cannot sink it).
    pub fn keep(&self, d0: f64, clearance: f64) -> (f64, f64) {
        let below = d0 < -self.tolerance;
        let want = if below {
            d0
        } else if d0 >= clearance {
            clearance
        } else {
            0.0
        };
        (want, if below { 0.0 } else { self.tolerance })
    }

    /// [`Self::keep`] for a point at `before`: from the grid where it
    /// settles it (a point clear by more than `clearance` keeps `clearance`,
    /// whatever its exact depth), else from the exact query. `None` where
    /// the floor has no surface. `known`: what an earlier call found of the
    /// same point, used instead of asking again, and updated.
    fn keep_at(&self, before: DVec3, clearance: f64, known: &mut Found) -> Option<(f64, f64)> {
        match *known {
            Found::Depth(d) => return Some(self.keep(d, clearance)),
            Found::Above(at_least) if at_least >= clearance => {
                return Some(self.keep(at_least, clearance));
            }
            Found::NoSurface => return None,
            Found::Above(_) | Found::Nothing => {}
        }
        let exact = |found: &mut Found| match self.past_grid(before) {
            Some(d) => {
                *found = Found::Depth(d.depth);
                Some(self.keep(d.depth, clearance))
            }
            None => {
                *found = Found::NoSurface;
                None
            }
        };
        if let Found::Above(_) = *known {
            // The grid said no more than this: only the exact query can.
            return exact(known);
        }
        match self.bound(before) {
            Bound::Exact(d) => {
                *known = Found::Depth(d.depth);
                Some(self.keep(d.depth, clearance))
            }
            Bound::Beyond {
                above: true,
                at_least,
            } => {
                *known = Found::Above(at_least);
                if at_least >= clearance {
                    Some(self.keep(at_least, clearance))
                } else {
                    exact(known)
                }
            }
            _ => exact(known),
        }
    }
}

/// What the floor knows of a point cheaply.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bound {
    /// Its exact depth.
    Exact(Depth),
    /// Farther than `at_least` from the surface, on the side given.
    Beyond { above: bool, at_least: f64 },
    /// Only the exact query can tell.
    Unknown,
}

impl Bound {
    /// How far above the surface this says the point is, at least (0 where
    /// it says nothing of the kind: below, on it, or unknown).
    fn clearance(&self) -> f64 {
        match *self {
            Bound::Exact(d) => d.depth.max(0.0),
            Bound::Beyond {
                above: true,
                at_least,
            } => at_least,
            _ => 0.0,
        }
    }
}

/// What the grid knows about a point.
enum Near<'a> {
    /// The exact closest point (within `h`).
    Exact {
        tri: u32,
        u: f64,
        v: f64,
        dist: f64,
        q: DVec3,
    },
    /// More than `at_least` (> 0.87h) from the surface, on the side of
    /// `centre` (cached in `side`: 0 not yet asked).
    Far {
        centre: DVec3,
        side: &'a AtomicI8,
        at_least: f64,
    },
}

struct Grid {
    lo: DVec3,
    h: f64,
    dims: [usize; 3],
    /// Per cell: the centre's side, 0 not yet asked, 1 above, -1 below.
    side: Vec<AtomicI8>,
    /// Per cell, and one past the last: where its list starts in `tris`
    /// (a far cell's is empty). Dense, not hashed: one load finds a list.
    first: Vec<u32>,
    tris: Vec<u32>,
    /// Beside `tris`: each triangle's distance from the cell's centre (a lower bound).
    dist: Vec<f32>,
    /// Triangle corners, by fan-triangle index.
    corners: Vec<[DVec3; 3]>,
    /// Per triangle: a ball holding it (centre, radius), whose distance
    /// from a point bounds the triangle's from below.
    balls: Vec<(DVec3, f64)>,
}

impl Grid {
    fn new(scalp: &PolyMesh, lo: DVec3, hi: DVec3) -> Self {
        let ext = (hi - lo).max(DVec3::splat(1e-12));
        let h = (ext.x * ext.y * ext.z / MAX_CELLS)
            .cbrt()
            .max(ext.max_element() / 4096.0);
        let dims = [
            ((ext.x / h).ceil() as usize).max(1),
            ((ext.y / h).ceil() as usize).max(1),
            ((ext.z / h).ceil() as usize).max(1),
        ];
        let corners: Vec<[DVec3; 3]> = scalp
            .triangles()
            .iter()
            .map(|&[a, b, c]| [scalp.position(a), scalp.position(b), scalp.position(c)])
            .collect();
        // Every (cell, triangle) pair with the triangle within 2h of the
        // cell's centre, with that distance (rounded down, so a bound).
        let reach = 2.0 * h;
        let mut pairs: Vec<(u32, f32, u32)> = Vec::new();
        let cell_of = |x: f64, d: usize| ((x / h).floor().max(0.0) as usize).min(d - 1);
        for (t, &[a, b, c]) in corners.iter().enumerate() {
            let tlo = a.min(b).min(c) - DVec3::splat(reach) - lo;
            let thi = a.max(b).max(c) + DVec3::splat(reach) - lo;
            if thi.min_element() < 0.0 || (tlo - ext).max_element() > 0.0 {
                continue;
            }
            let (x0, x1) = (cell_of(tlo.x, dims[0]), cell_of(thi.x, dims[0]));
            let (y0, y1) = (cell_of(tlo.y, dims[1]), cell_of(thi.y, dims[1]));
            let (z0, z1) = (cell_of(tlo.z, dims[2]), cell_of(thi.z, dims[2]));
            for z in z0..=z1 {
                for y in y0..=y1 {
                    for x in x0..=x1 {
                        let centre = lo + (DVec3::new(x as f64, y as f64, z as f64) + 0.5) * h;
                        let (q, _, _) = closest_on_triangle(centre, a, b, c);
                        let d = q.distance(centre);
                        if d <= reach {
                            let cell = (x + dims[0] * (y + dims[1] * z)) as u32;
                            let down = (d * (1.0 - 1e-6)) as f32;
                            pairs.push((cell, down, t as u32));
                        }
                    }
                }
            }
        }
        pairs.sort_unstable_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
        let cells = dims[0] * dims[1] * dims[2];
        let mut first = vec![0u32; cells + 1];
        for &(cell, _, _) in &pairs {
            first[cell as usize + 1] += 1;
        }
        for c in 0..cells {
            first[c + 1] += first[c];
        }
        let tris = pairs.iter().map(|p| p.2).collect();
        let dist = pairs.iter().map(|p| p.1).collect();
        let balls = corners
            .iter()
            .map(|&[a, b, c]| {
                let m = (a + b + c) / 3.0;
                let r = m.distance(a).max(m.distance(b)).max(m.distance(c));
                // Grown a little, so rounding cannot make it a strict bound.
                (m, r * (1.0 + 1e-9) + 1e-12 * m.abs().max_element())
            })
            .collect();
        Self {
            lo,
            h,
            dims,
            side: (0..cells).map(|_| AtomicI8::new(0)).collect(),
            first,
            tris,
            dist,
            corners,
            balls,
        }
    }

    fn centre(&self, x: usize, y: usize, z: usize) -> DVec3 {
        self.lo + (DVec3::new(x as f64, y as f64, z as f64) + 0.5) * self.h
    }

    /// What the grid knows about `p`; `None` outside it or where it cannot tell.
    fn near(&self, p: DVec3) -> Option<Near<'_>> {
        let g = (p - self.lo) / self.h;
        if g.is_nan() || g.min_element() < 0.0 {
            return None;
        }
        let (x, y, z) = (g.x as usize, g.y as usize, g.z as usize);
        if x >= self.dims[0] || y >= self.dims[1] || z >= self.dims[2] {
            return None;
        }
        let cell = x + self.dims[0] * (y + self.dims[1] * z);
        let centre = self.centre(x, y, z);
        let pc = p.distance(centre);
        // Every unlisted triangle is farther than this from `p`.
        let unlisted = 2.0 * self.h - pc;
        let far = |at_least: f64| Near::Far {
            centre,
            side: &self.side[cell],
            at_least,
        };
        let (s, e) = (self.first[cell], self.first[cell + 1]);
        if s == e {
            return Some(far(unlisted));
        }
        // Listed nearest to the centre first: a triangle `d` from the centre
        // is at least `d − |p − c|` from `p`, so the search stops early.
        let mut best = f64::INFINITY;
        let mut hit: Option<(u32, DVec3, f64, f64)> = None;
        for i in s as usize..e as usize {
            if self.dist[i] as f64 - pc > best {
                break;
            }
            let t = self.tris[i];
            // A triangle whose ball is farther than the best cannot be nearer.
            let (m, r) = self.balls[t as usize];
            let reach = best + r;
            if reach < f64::INFINITY && m.distance_squared(p) > reach * reach {
                continue;
            }
            let [a, b, c] = self.corners[t as usize];
            let (q, u, v) = closest_on_triangle(p, a, b, c);
            let d = q.distance(p);
            if d < best {
                best = d;
                hit = Some((t, q, u, v));
            }
        }
        let (tri, q, u, v) = hit?;
        if best <= unlisted {
            return Some(Near::Exact {
                tri,
                u,
                v,
                dist: best,
                q,
            });
        }
        // Farther than `unlisted` (> 1.13h) from every triangle: the ball
        // that clear about `p` holds the centre, whose side `p` is on.
        Some(far(unlisted))
    }
}

/// What the floor did to a mover's output.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FloorReport {
    /// Rows with a point lifted back above the surface.
    pub lifted: usize,
    /// Rows no turn could clear (a crease): left as they were before the move.
    pub kept: usize,
}

/// Points whose clearance over a [`Floor`] is known, one per point of a
/// layer: at first its rest points (their clearance worked out the first time
/// a point needs it), then wherever the floor last found a point clear by
/// more than its anchor promised there (a stroke's points move a little a
/// step). A moved point within `c − need` of an anchor with clearance `c` is
/// `need` above with no query: the distance to the surface is 1-Lipschitz,
/// and the ball of radius `c` about the anchor holds no surface.
pub struct Anchors {
    /// Per point: x, y, z and a lower bound of its clearance (NaN not yet
    /// worked out, 0 no use: on, below or too near the surface).
    at: std::sync::Mutex<Vec<[f32; 4]>>,
    /// Per point: what the floor found of the last `current` point it kept a
    /// moved point to ([`Floor::keep_at`]), and that point. A stroke's steps
    /// keep the same points (the rest, or one simulated frame) step after
    /// step; asking again would give the same answer. Empty until first used.
    kept: std::sync::Mutex<Vec<Kept>>,
}

/// What [`Floor::keep_at`] found of a point `p` (bits as given).
#[derive(Clone, Copy)]
struct Kept {
    p: [f32; 3],
    found: Found,
}

/// How deep a point is, as far as the floor looked.
#[derive(Clone, Copy, PartialEq)]
enum Found {
    /// Not looked at yet.
    Nothing,
    /// Its exact depth.
    Depth(f64),
    /// Above by at least this much (the grid's far cell; the exact depth not asked).
    Above(f64),
    /// No surface: the exact query had no answer.
    NoSurface,
}

impl Anchors {
    /// Anchors at `points` (xyz), no clearance worked out yet.
    pub fn new(points: &[f32]) -> Self {
        Self {
            at: std::sync::Mutex::new(
                points
                    .chunks_exact(3)
                    .map(|p| [p[0], p[1], p[2], f32::NAN])
                    .collect(),
            ),
            kept: std::sync::Mutex::new(Vec::new()),
        }
    }
}

/// `c` rounded down to an f32 (so still a lower bound), never negative.
fn down(c: f64) -> f32 {
    let c32 = c as f32;
    if c32 as f64 > c {
        f32::from_bits(c32.to_bits().saturating_sub(1)).max(0.0)
    } else {
        c32.max(0.0)
    }
}

fn anchor_point(a: &[f32; 4]) -> DVec3 {
    DVec3::new(a[0] as f64, a[1] as f64, a[2] as f64)
}

impl Floor {
    /// Anchor `a`'s clearance (a lower bound, physically above; 0 nothing),
    /// worked out the first time it is asked.
    fn anchor_clearance(&self, a: &mut [f32; 4]) -> f64 {
        if a[3].is_nan() {
            let p = anchor_point(a);
            let c = match self.bound(p) {
                Bound::Unknown => self.past_grid(p).map_or(0.0, |d| d.depth.max(0.0)),
                b => b.clearance(),
            };
            a[3] = down(c);
        }
        a[3] as f64
    }

    /// Whether anchor `a` promises `q` at least `need` above the surface
    /// (and more than nothing): `|q − a| ≤ c − need` by squared lengths, with
    /// a margin far above their rounding, so no square root.
    /// Returns the anchor if it does.
    #[inline]
    fn vouches(&self, a: &mut [f32; 4], q: DVec3, need: f64) -> Option<[f32; 4]> {
        let t = self.anchor_clearance(a) - need.max(0.0);
        (t > 0.0 && q.distance_squared(anchor_point(a)) < t * t * (1.0 - 1e-9)).then_some(*a)
    }
}

impl Floor {
    /// Keeps the moved sim guides `rows` (xyz in the layout `offsets`) above
    /// the surface: every point of `out` that moved from `current` ends at
    /// least [`FLOOR_CLEARANCE`] × its strand's length above the scalp, or no
    /// deeper than it was in `current` if it was already below. A point that
    /// would end below turns about the previous point (its segment keeps its
    /// length) and the rest of the strand follows rigidly; a strand that no
    /// turn clears keeps its `current` shape. `anchors` (in the same layout)
    /// spare the queries of points that stayed near them, and move to where
    /// points are found clear; they change the answer only at a medial point
    /// (one that went from above one sheet to under another without crossing
    /// either, which they call above).
    pub fn keep_rows_above(
        &self,
        offsets: &[u32],
        current: &[f32],
        out: &mut [f32],
        rows: &[u32],
        anchors: Option<&Anchors>,
    ) -> FloorReport {
        let at = |b: &[f32], k: usize| {
            DVec3::new(b[3 * k] as f64, b[3 * k + 1] as f64, b[3 * k + 2] as f64)
        };
        let mut report = FloorReport::default();
        let mut kept = anchors.map(|a| {
            let mut kept = a.kept.lock().unwrap_or_else(|e| e.into_inner());
            if kept.len() * 3 != current.len() {
                kept.clear();
                kept.resize(
                    current.len() / 3,
                    Kept {
                        p: [0.0; 3],
                        found: Found::Nothing,
                    },
                );
            }
            kept
        });
        let mut anchors = anchors.map(|a| a.at.lock().unwrap_or_else(|e| e.into_inner()));
        for &r in rows {
            let r = r as usize;
            let (Some(&s), Some(&e)) = (offsets.get(r), offsets.get(r + 1)) else {
                continue;
            };
            let (s, e) = (s as usize, e as usize);
            if e <= s + 1 || 3 * e > current.len().min(out.len()) {
                continue;
            }
            let strand: f64 = (s + 1..e)
                .map(|k| at(current, k).distance(at(current, k - 1)))
                .sum();
            let clearance = FLOOR_CLEARANCE * strand;
            let mut shift = DVec3::ZERO;
            let mut prev = at(out, s);
            let mut lifted = false;
            let mut cleared = true;
            // How far the previous point is known to be above the surface
            // (a lower bound; 0 unknown): a point closer to it than that
            // less the clearance is above too, with no query.
            let mut free = 0.0f64;
            // The anchor that vouched for the previous point: `free` is what
            // it promises there, worked out only if the next point asks.
            let mut from: Option<[f32; 4]> = None;
            let need = clearance - self.tolerance;
            for k in s + 1..e {
                let moved = at(out, k);
                let mut q = moved + shift;
                let before = at(current, k);
                let mut vouched = false;
                let anchor = anchors.as_deref_mut().and_then(|a| a.get_mut(k));
                if q == before {
                    free = 0.0;
                    from = None;
                } else if let Some(a) = anchor.and_then(|a| self.vouches(a, q, need)) {
                    // The anchor vouched for it (and stays where it is).
                    from = Some(a);
                    vouched = true;
                } else {
                    if let Some(a) = from.take() {
                        free = (a[3] as f64 - prev.distance(anchor_point(&a))).max(0.0);
                    }
                    let step = q.distance(prev);
                    if free - step >= need {
                        free -= step;
                    } else {
                        let b = self.bound(q);
                        free = b.clearance();
                        if free < need {
                            free = 0.0;
                        }
                        let depth = match b {
                            _ if free > 0.0 => None,
                            Bound::Exact(d) => Some(d),
                            _ => self.past_grid(q),
                        };
                        if let Some(dq) = depth.filter(|d| d.depth < need) {
                            let p = [current[3 * k], current[3 * k + 1], current[3 * k + 2]];
                            let mut none = Found::Nothing;
                            let known = match kept.as_deref_mut().and_then(|c| c.get_mut(k)) {
                                Some(c) => {
                                    if c.p.map(f32::to_bits) != p.map(f32::to_bits) {
                                        *c = Kept {
                                            p,
                                            found: Found::Nothing,
                                        };
                                    }
                                    &mut c.found
                                }
                                None => &mut none,
                            };
                            let want = self.keep_at(before, clearance, known);
                            if let Some((want, slack)) = want {
                                if dq.depth < want - slack {
                                    if !Self::lift_from(
                                        |x| self.probe(x),
                                        dq,
                                        prev,
                                        &mut q,
                                        step,
                                        want,
                                        slack,
                                    ) {
                                        cleared = false;
                                        break;
                                    }
                                    lifted = true;
                                    shift = q - moved;
                                }
                            }
                        }
                    }
                }
                let stored = [q.x as f32, q.y as f32, q.z as f32];
                if q != moved {
                    out[3 * k..3 * k + 3].copy_from_slice(&stored);
                }
                // Known clear here by more than the anchor promises: the anchor
                // moves here (at the stored point, less its rounding).
                if free > 0.0 && !vouched {
                    if let Some(a) = anchors.as_deref_mut().and_then(|a| a.get_mut(k)) {
                        let p = DVec3::new(stored[0] as f64, stored[1] as f64, stored[2] as f64);
                        let c = free - p.distance(q);
                        let promised = if a[3].is_nan() {
                            0.0
                        } else {
                            a[3] as f64 - p.distance(anchor_point(a))
                        };
                        if c > 0.0 && c > promised {
                            *a = [stored[0], stored[1], stored[2], down(c)];
                        }
                    }
                }
                prev = q;
            }
            if !cleared {
                out[3 * s..3 * e].copy_from_slice(&current[3 * s..3 * e]);
                report.kept += 1;
            } else if lifted {
                report.lifted += 1;
            }
        }
        report
    }
}

#[cfg(test)]
mod tests;
