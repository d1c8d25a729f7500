//! Greedy k-means++ (scikit-learn's `_kmeans_plusplus`) with
//! triangle-inequality pruning ([`super::kmeans_plusplus`]).
//!
//! Each chosen centre keeps its members farthest first, each with its squared
//! distance and its coordinates beside its index, so a candidate reads the
//! members it can reach in order from one place rather than gathering them
//! from the whole point set, and the reachable ones are a prefix found by
//! bisection.

use super::draw::Draw;
use super::{d2, Points};
use crate::rng::Rng;

/// What k-means++ leaves: the chosen points, and each point's closest chosen
/// one (the first of equals, as a scan in centre order finds it) with its
/// squared distance — Lloyd's first assignment, already made.
pub(super) struct Seeding {
    pub(super) chosen: Vec<usize>,
    pub(super) labels: Vec<u32>,
    pub(super) closest: Vec<f64>,
}

/// Whether a candidate at squared distance `dc2` from a point's closest
/// chosen centre can bring the point (at squared distance `d`) nearer: by
/// the triangle inequality only when `|c − c_j| < 2 √D²`.
#[inline(always)]
fn reaches(d: f64, dc2: f64) -> bool {
    4.0 * d > dc2
}

/// A key that puts `d` in the reverse of `f64::total_cmp`'s order.
#[inline]
fn farthest_first(d: f64) -> u64 {
    let b = d.to_bits() as i64;
    let total = b ^ ((((b >> 63) as u64) >> 1) as i64);
    !((total as u64) ^ (1 << 63))
}

/// The points whose closest chosen centre is one centre, farthest first
/// (then by index): their indices, squared distances and coordinates.
struct Group {
    index: Vec<u32>,
    d: Vec<f64>,
    rows: Vec<f64>,
}

impl Group {
    /// The points `members` of `x`, with their squared distances in `closest`, put farthest first.
    fn new(x: &Points, closest: &[f64], members: &[u32]) -> Self {
        let mut keys: Vec<(u64, u32)> = members
            .iter()
            .map(|&i| (farthest_first(closest[i as usize]), i))
            .collect();
        keys.sort_unstable();
        let mut rows = Vec::with_capacity(keys.len() * x.dim);
        for &(_, i) in &keys {
            rows.extend_from_slice(x.row(i as usize));
        }
        Self {
            d: keys.iter().map(|&(_, i)| closest[i as usize]).collect(),
            index: keys.into_iter().map(|(_, i)| i).collect(),
            rows,
        }
    }

    /// How many of the members a point at squared distance `dc2` from the
    /// group's centre can bring nearer: a prefix of them.
    #[inline]
    fn reach(&self, dc2: f64) -> usize {
        self.d.partition_point(|&d| reaches(d, dc2))
    }

    /// `gain` plus `D² − |x − c|²` for each of the first `end` members `c`
    /// brings nearer, in order (`D` coordinates a point, known when this is
    /// compiled, so each distance is a few operations without checks).
    #[inline]
    fn gain<const D: usize>(&self, end: usize, c: &[f64], mut gain: f64) -> f64 {
        let Ok(c) = <&[f64; D]>::try_from(c) else {
            return self.gain_any(end, c, gain);
        };
        for (row, &di) in self.rows[..end * D].chunks_exact(D).zip(&self.d[..end]) {
            let d = d2(row, c);
            // Adding 0 leaves the sum's bits as they are.
            gain += if d < di { di - d } else { 0.0 };
        }
        gain
    }

    /// [`Group::gain`] for points of any dimension.
    fn gain_any(&self, end: usize, c: &[f64], mut gain: f64) -> f64 {
        let dim = c.len();
        for (r, &di) in self.d[..end].iter().enumerate() {
            let d = d2(&self.rows[r * dim..(r + 1) * dim], c);
            gain += if d < di { di - d } else { 0.0 };
        }
        gain
    }

    /// The squared distance of the farthest member (-1 when there is none,
    /// which no point reaches).
    fn farthest(&self) -> f64 {
        self.d.first().copied().unwrap_or(-1.0)
    }
}

pub(super) fn seed_centres(x: &Points, k: usize, rng: &mut Rng) -> Seeding {
    let (n, dim) = (x.len(), x.dim);
    let mut chosen = Vec::with_capacity(k);
    let first = ((rng.uniform() * n as f64) as usize).min(n - 1);
    chosen.push(first);
    let mut closest: Vec<f64> = (0..n).map(|i| d2(x.row(i), x.row(first))).collect();
    let trials = 2 + (k as f64).ln().floor() as usize;
    let mut draw = Draw::new(&closest);
    let everyone: Vec<u32> = (0..n as u32).collect();
    let mut groups = vec![Group::new(x, &closest, &everyone)];
    // Beside the groups, in one place each: the chosen centres' coordinates
    // and each group's farthest member, which decide whether a candidate
    // reaches the group at all (most do not).
    let mut centres: Vec<f64> = x.row(first).to_vec();
    let mut far = vec![groups[0].farthest()];
    let mut moved = Vec::new();
    let (mut cands, mut gains, mut rows) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 1..k {
        let pot = draw.potential();
        // numpy's searchsorted(cumsum(D²), r): the first point whose running
        // sum reaches r. The draws do not depend on the gains, so every
        // candidate is drawn first and all are weighed in one pass over the
        // groups (each candidate's sum in the same order as alone).
        cands.clear();
        cands.extend((0..trials).map(|_| draw.pick(&closest, rng.uniform() * pot)));
        gains.clear();
        gains.resize(trials, 0.0);
        rows.clear();
        for &c in &cands {
            rows.extend_from_slice(x.row(c));
        }
        for (j, g) in groups.iter().enumerate() {
            let cj = &centres[j * dim..(j + 1) * dim];
            for (t, cx) in rows.chunks_exact(dim).enumerate() {
                let dc2 = d2(cx, cj);
                if !reaches(far[j], dc2) {
                    continue;
                }
                let end = g.reach(dc2);
                gains[t] = match dim {
                    3 => g.gain::<3>(end, cx, gains[t]),
                    6 => g.gain::<6>(end, cx, gains[t]),
                    _ => g.gain_any(end, cx, gains[t]),
                };
            }
        }
        let mut best = (f64::INFINITY, 0usize);
        for (&c, &gain) in cands.iter().zip(&gains) {
            let p = pot - gain;
            if p < best.0 {
                best = (p, c);
            }
        }
        // Accept the best candidate: move the points it is nearest to. What
        // stays keeps its order, so every group stays farthest first.
        let c = best.1;
        let cx = x.row(c);
        moved.clear();
        for j in 0..groups.len() {
            let dc2 = d2(cx, &centres[j * dim..(j + 1) * dim]);
            if !reaches(far[j], dc2) {
                continue;
            }
            let g = &mut groups[j];
            let end = g.reach(dc2);
            let mut kept = 0;
            for r in 0..end {
                let i = g.index[r];
                let d = d2(&g.rows[r * dim..(r + 1) * dim], cx);
                if d < g.d[r] {
                    closest[i as usize] = d;
                    draw.changed(i as usize);
                    moved.push(i);
                } else {
                    g.index[kept] = i;
                    g.d[kept] = g.d[r];
                    g.rows.copy_within(r * dim..(r + 1) * dim, kept * dim);
                    kept += 1;
                }
            }
            g.index.drain(kept..end);
            g.d.drain(kept..end);
            g.rows.drain(kept * dim..end * dim);
            far[j] = g.farthest();
        }
        groups.push(Group::new(x, &closest, &moved));
        far.push(groups[groups.len() - 1].farthest());
        centres.extend_from_slice(cx);
        chosen.push(c);
        draw.refresh(&closest);
    }
    // A point moves to a new centre only when strictly nearer, so its group
    // is its first closest centre.
    let mut labels = vec![0u32; n];
    for (j, g) in groups.iter().enumerate() {
        for &i in &g.index {
            labels[i as usize] = j as u32;
        }
    }
    Seeding {
        chosen,
        labels,
        closest,
    }
}

#[cfg(test)]
mod tests {
    use super::farthest_first;

    #[test]
    fn the_key_orders_as_total_cmp_reversed() {
        let v = [
            0.0,
            -0.0,
            1.0,
            2.5,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            -f64::NAN,
            1e-300,
            f64::MIN_POSITIVE / 2.0,
            -3.0,
        ];
        for a in v {
            for b in v {
                assert_eq!(
                    farthest_first(a).cmp(&farthest_first(b)),
                    b.total_cmp(&a),
                    "{a} {b}"
                );
            }
        }
    }
}
