//! Cubic curves (bezier, bspline, catmullRom; pinned, nonperiodic or
//! periodic) evaluated to points.

use super::*;

/// Samples of one cubic span per basis, in column-vector form: the point
/// at parameter t is Σ_k b_k(t) P_k for the span's four control points.
pub(super) fn cubic_weights(basis: &str, t: f64) -> [f64; 4] {
    let (t2, t3) = (t * t, t * t * t);
    let s = 1.0 - t;
    match basis {
        "bezier" => [s * s * s, 3.0 * s * s * t, 3.0 * s * t2, t3],
        "bspline" => [
            s * s * s / 6.0,
            (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
            (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
            t3 / 6.0,
        ],
        // catmullRom
        _ => [
            0.5 * (-t3 + 2.0 * t2 - t),
            0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
            0.5 * (-3.0 * t3 + 4.0 * t2 + t),
            0.5 * (t3 - t2),
        ],
    }
}

/// Samples per cubic span when cubic curves are evaluated to points.
pub const CUBIC_SAMPLES: usize = 4;

/// Evaluates one cubic curve (`cv` control points) to points.
pub(super) fn evaluate_cubic(basis: &str, wrap: &str, cv: &[DVec3]) -> Vec<DVec3> {
    let n = cv.len();
    let mut pts = Vec::new();
    if basis == "bezier" {
        // Spans share end points: 4, 7, 10, ... control points.
        if n < 4 {
            return cv.to_vec();
        }
        let spans = (n - 1) / 3;
        for s in 0..spans {
            let p = &cv[3 * s..3 * s + 4];
            for k in 0..CUBIC_SAMPLES {
                let w = cubic_weights(basis, k as f64 / CUBIC_SAMPLES as f64);
                pts.push(p[0] * w[0] + p[1] * w[1] + p[2] * w[2] + p[3] * w[3]);
            }
        }
        pts.push(cv[3 * spans]);
        return pts;
    }
    // bspline / catmullRom: "pinned" repeats the end points so the curve
    // reaches them; "periodic" wraps around.
    let mut c: Vec<DVec3> = cv.to_vec();
    if wrap == "pinned" && n >= 2 {
        let (a, b) = (cv[0], cv[n - 1]);
        // The same phantom points for both bases: reflected through the ends.
        c.insert(0, 2.0 * a - cv[1]);
        c.push(2.0 * b - cv[n - 2]);
    }
    if wrap == "periodic" && n >= 3 {
        c.extend_from_slice(&cv[..3]);
    }
    if c.len() < 4 {
        return cv.to_vec();
    }
    let spans = c.len() - 3;
    for s in 0..spans {
        let p = &c[s..s + 4];
        for k in 0..CUBIC_SAMPLES {
            let w = cubic_weights(basis, k as f64 / CUBIC_SAMPLES as f64);
            pts.push(p[0] * w[0] + p[1] * w[1] + p[2] * w[2] + p[3] * w[3]);
        }
    }
    let p = &c[spans - 1..spans + 3];
    let w = cubic_weights(basis, 1.0);
    pts.push(p[0] * w[0] + p[1] * w[1] + p[2] * w[2] + p[3] * w[3]);
    pts
}
