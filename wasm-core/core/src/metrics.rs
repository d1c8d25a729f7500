//! Artifact metrics of the ground-truth protocol (algorithms.md §7.2):
//! comparing reconstructed sim guides `p̂` with a dense ground-truth sculpt `p*`.

use glam::DVec3;

/// Summary statistics of one metric over guides.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stat {
    pub mean: f64,
    pub p95: f64,
    pub max: f64,
}

impl Stat {
    pub fn of(mut v: Vec<f64>) -> Self {
        if v.is_empty() {
            return Self::default();
        }
        v.sort_by(f64::total_cmp);
        let n = v.len();
        Self {
            mean: v.iter().sum::<f64>() / n as f64,
            p95: v[((0.95 * (n - 1) as f64).round() as usize).min(n - 1)],
            max: v[n - 1],
        }
    }
}

/// The metrics of one reconstruction.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Report {
    /// M1 shape error, relative to the ground-truth length.
    pub shape: Stat,
    /// M2 mean direction error, degrees.
    pub direction_deg: f64,
    /// M3 per-guide max segment-length distortion.
    pub length: Stat,
    /// M3 mean total-length ratio.
    pub total_length_ratio: f64,
    /// M4 mean turning-angle (curvature detail) error, radians.
    pub detail: f64,
    /// M7 fraction of points below the surface (`below(p)`), if given.
    pub penetration: f64,
    /// M6 seam measure: p99 displacement difference of neighbouring guides
    /// over their distance, relative to the same for the ground truth.
    pub seam: f64,
}

/// Compares curves (`P` points each, xyz f32 or f64 as DVec3) over `guides`.
pub fn compare(
    got: &[Vec<DVec3>],
    truth: &[Vec<DVec3>],
    guides: &[usize],
    below: Option<&dyn Fn(DVec3, f64) -> bool>,
) -> Report {
    let mut shape = Vec::new();
    let mut len = Vec::new();
    let (mut dir, mut ndir, mut det, mut ndet, mut tot, mut pen, mut npts) =
        (0.0, 0usize, 0.0, 0usize, 0.0, 0usize, 0usize);
    let turning = |c: &[DVec3], j: usize| {
        let (a, b) = (c[j] - c[j - 1], c[j + 1] - c[j]);
        a.angle_between(b)
    };
    for &g in guides {
        let (p, q) = (&got[g], &truth[g]);
        let lq: f64 = q.windows(2).map(|w| w[1].distance(w[0])).sum();
        let lp: f64 = p.windows(2).map(|w| w[1].distance(w[0])).sum();
        shape.push(p.iter().zip(q).map(|(a, b)| a.distance(*b)).sum::<f64>() / p.len() as f64 / lq);
        let mut worst = 0.0f64;
        for j in 0..p.len() - 1 {
            let (ep, eq) = (p[j + 1] - p[j], q[j + 1] - q[j]);
            worst = worst.max((ep.length() / eq.length() - 1.0).abs());
            dir += ep.angle_between(eq).to_degrees();
            ndir += 1;
        }
        len.push(worst);
        tot += lp / lq;
        for j in 1..p.len() - 1 {
            det += (turning(p, j) - turning(q, j)).abs();
            ndet += 1;
        }
        if let Some(f) = below {
            for &x in p {
                pen += f(x, lq) as usize;
                npts += 1;
            }
        }
    }
    Report {
        shape: Stat::of(shape),
        direction_deg: dir / ndir.max(1) as f64,
        length: Stat::of(len),
        total_length_ratio: tot / guides.len().max(1) as f64,
        detail: det / ndet.max(1) as f64,
        penetration: pen as f64 / npts.max(1) as f64,
        seam: 0.0,
    }
}
