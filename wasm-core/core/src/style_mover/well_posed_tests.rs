//! The mover is well-posed on real-world strands (issue 16 §2): unevenly
//! spaced points, sculpts that only re-space points, sim guides of 2 to 64
//! points in one layer, opposite neighbouring sculpts, zero-length segments
//! and coincident roots. Nothing flings: lengths stay within the style
//! guides' own length changes, and a re-spacing is no sculpt at all.
use super::tests::{apply_layer, flat, rotate_about_root};
use super::*;
use crate::curves::CurveSet;
use crate::groom::RootBindings;
use crate::interpolation::tests::{fixture_groom, grid_mesh};
use crate::mesh::closest::ClosestPoint;
use crate::progress::NoProgress;
use crate::rng::Rng;
use crate::style_guides::select_style_guides;

/// The points of polyline `p` at arc-length fractions `u` (0 … 1).
fn at_fractions(p: &[DVec3], u: &[f64]) -> Vec<DVec3> {
    let mut cum = vec![0.0; p.len()];
    for i in 1..p.len() {
        cum[i] = cum[i - 1] + p[i].distance(p[i - 1]);
    }
    let total = cum[p.len() - 1];
    u.iter()
        .map(|&f| {
            let s = f * total;
            let j = cum.partition_point(|&c| c < s).clamp(1, p.len() - 1);
            let span = cum[j] - cum[j - 1];
            let t = if span > 0.0 {
                ((s - cum[j - 1]) / span).clamp(0.0, 1.0)
            } else {
                0.0
            };
            p[j - 1].lerp(p[j], t)
        })
        .collect()
}

/// `n` fractions from 0 to 1 whose steps grow geometrically by `ratio` from first to last.
fn uneven(n: usize, ratio: f64) -> Vec<f64> {
    if n < 3 {
        return (0..n).map(|k| k as f64 / (n - 1).max(1) as f64).collect();
    }
    let q = ratio.powf(1.0 / (n - 2) as f64);
    let steps: Vec<f64> = (0..n - 1).map(|k| q.powi(k as i32)).collect();
    let total: f64 = steps.iter().sum();
    let mut u = vec![0.0];
    for s in &steps {
        u.push(u.last().unwrap() + s / total);
    }
    *u.last_mut().unwrap() = 1.0;
    u
}

fn curve(c: &CurveSet, r: usize) -> Vec<DVec3> {
    (0..c.curve_len(r)).map(|i| c.point(r, i)).collect()
}

fn out_curve(c: &CurveSet, out: &[f32], r: usize) -> Vec<DVec3> {
    (c.offsets()[r] as usize..c.offsets()[r + 1] as usize)
        .map(|k| {
            DVec3::new(
                out[3 * k] as f64,
                out[3 * k + 1] as f64,
                out[3 * k + 2] as f64,
            )
        })
        .collect()
}

fn length(p: &[DVec3]) -> f64 {
    p.windows(2).map(|w| w[1].distance(w[0])).sum()
}

/// The groom's curves replaced by `f(curve index, points)`, re-bound.
fn recurved(g: &Groom, f: impl Fn(usize, &[DVec3]) -> Vec<DVec3>) -> Groom {
    let c = &g.layers[0].curves;
    let mut off = vec![0u32];
    let mut pts = Vec::new();
    for r in 0..c.len() {
        let q = f(r, &curve(c, r));
        pts.extend(flat(&q));
        off.push((pts.len() / 3) as u32);
    }
    let curves = CurveSet::new(off, pts).unwrap();
    let cp = ClosestPoint::new(&g.scalp);
    let mut g2 = g.clone();
    g2.layers[0].roots = RootBindings::bind(&cp, &curves);
    g2.layers[0].curves = curves;
    g2
}

/// M1 of each sim guide: its largest point displacement over its length.
fn m1(c: &CurveSet, out: &[f32]) -> Vec<f64> {
    (0..c.len())
        .map(|r| {
            let a = curve(c, r);
            let b = out_curve(c, out, r);
            a.iter()
                .zip(&b)
                .map(|(x, y)| x.distance(*y))
                .fold(0.0, f64::max)
                / length(&a).max(1e-12)
        })
        .collect()
}

#[test]
fn a_sculpt_that_only_re_spaces_points_along_the_rest_curves_moves_nothing() {
    // Strands of 24 points whose segments grow 3× from root to tip.
    let base = fixture_groom(
        grid_mesh(12, |x, y| 0.15 * (3.0 * x).sin() * y),
        500,
        24,
        21,
    );
    let g = recurved(&base, |_, p| at_fractions(p, &uneven(p.len(), 3.0)));
    let style = select_style_guides(&g, 5.0, 1).unwrap();
    for method in [
        Method::Mover,
        Method::Kernel(KernelVariant::RotatedDelta { gate: true }),
    ] {
        let mut m = StyleMover::new(
            &g,
            &style,
            MoverOptions {
                method,
                ..Default::default()
            },
            &mut NoProgress,
        )
        .unwrap();
        let lm = m.layer_mut(0).unwrap();
        let mut rng = Rng::new(3);
        for k in 0..lm.style_count() {
            let rest = lm.rest(k).to_vec();
            // Re-spaced: evenly, or unevenly the other way round, or at random.
            let u = match k % 3 {
                0 => uneven(rest.len(), 1.0),
                1 => uneven(rest.len(), 1.0 / 3.0),
                _ => {
                    let mut u: Vec<f64> = (0..rest.len()).map(|_| rng.uniform()).collect();
                    u.sort_by(f64::total_cmp);
                    u[0] = 0.0;
                    *u.last_mut().unwrap() = 1.0;
                    u
                }
            };
            lm.set_sculpt(k, &flat(&at_fractions(&rest, &u))).unwrap();
        }
        let out = apply_layer(&m, &g, 0);
        let worst = m1(&g.layers[0].curves, &out)
            .into_iter()
            .fold(0.0, f64::max);
        // The kernel baselines pair points by index, so they are not
        // invariant; they are printed for comparison only.
        println!("{method:?}: M1 max {:.4}%", 100.0 * worst);
        if method == Method::Mover {
            assert!(worst < 0.02, "a re-spacing moved a sim guide by M1 {worst}");
        }
    }
}

#[test]
fn lengths_stay_within_the_style_guides_own_changes_over_random_sculpts_spacings_and_point_counts()
{
    let mut rng = Rng::new(77);
    for trial in 0..6 {
        let base = fixture_groom(grid_mesh(10, |x, y| 0.2 * x * y), 300, 16, 30 + trial);
        // Sim guides of 2 to 64 points, each spaced its own way.
        let counts: Vec<usize> = (0..300)
            .map(|i| [2, 3, 5, 9, 16, 33, 64][(i * 7 + trial as usize) % 7])
            .collect();
        let ratios: Vec<f64> = (0..300).map(|_| rng.range(0.33, 3.0)).collect();
        let g = recurved(&base, |r, p| at_fractions(p, &uneven(counts[r], ratios[r])));
        let style = select_style_guides(&g, 6.0, trial).unwrap();
        let mut m = StyleMover::new(&g, &style, MoverOptions::default(), &mut NoProgress).unwrap();
        let lm = m.layer_mut(0).unwrap();
        let mut rho = Vec::new();
        for k in 0..lm.style_count() {
            let rest = lm.rest(k).to_vec();
            let axis = DVec3::new(
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
            );
            let bent = rotate_about_root(&rest, axis.normalize_or(DVec3::X), rng.range(-1.2, 1.2));
            let sigma = rng.range(0.5, 2.0);
            let scaled: Vec<DVec3> = bent
                .iter()
                .map(|p| bent[0] + (*p - bent[0]) * sigma)
                .collect();
            // And re-spaced at random along its own curve.
            let mut u: Vec<f64> = (0..rest.len()).map(|_| rng.uniform()).collect();
            u.sort_by(f64::total_cmp);
            u[0] = 0.0;
            *u.last_mut().unwrap() = 1.0;
            let sculpt = at_fractions(&scaled, &u);
            rho.push(length(&sculpt) / length(&rest));
            lm.set_sculpt(k, &flat(&sculpt)).unwrap();
        }
        let out = apply_layer(&m, &g, 0);
        let c = &g.layers[0].curves;
        let inf = &m.layer(0).unwrap().surface().unwrap().influences;
        for r in 0..c.len() {
            let (a, b) = (curve(c, r), out_curve(c, &out, r));
            assert!(
                b.iter().all(|p| p.is_finite()),
                "trial {trial}, guide {r}: not finite"
            );
            let change = length(&b) / length(&a).max(1e-300);
            let allowed = inf
                .row(r)
                .map(|k| (rho[inf.style[k] as usize] - 1.0).abs())
                .fold(0.0, f64::max);
            assert!(
                (change - 1.0).abs() <= allowed + 0.01,
                "trial {trial}, guide {r} ({} points): length × {change}, the style guides change at most {allowed}",
                a.len()
            );
            // Never out of the ball of its sculpted length around its root.
            let lb = length(&b);
            assert!(b
                .iter()
                .all(|p| p.distance(b[0]) <= lb * (1.0 + 1e-9) + 1e-9));
        }
    }
}

#[test]
fn opposite_neighbouring_sculpts_zero_length_segments_and_coincident_roots_stay_finite_and_bounded()
{
    let base = fixture_groom(grid_mesh(10, |_, _| 0.0), 240, 12, 5);
    // Guide 1 repeats guide 0's root; guides 2.. have zero-length segments.
    let g = recurved(&base, |r, p| {
        let mut q = p.to_vec();
        if r == 1 {
            let root0 = base.layers[0].curves.point(0, 0);
            q = p.iter().map(|x| *x - p[0] + root0).collect();
        } else if r % 5 == 2 {
            q[4] = q[3];
            q[5] = q[3];
        }
        q
    });
    let style = select_style_guides(&g, 10.0, 2).unwrap();
    let mut m = StyleMover::new(&g, &style, MoverOptions::default(), &mut NoProgress).unwrap();
    let lm = m.layer_mut(0).unwrap();
    for k in 0..lm.style_count() {
        let rest = lm.rest(k).to_vec();
        // Neighbours combed in opposite directions, a half turn each way, and shrunk or grown.
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        let bent = rotate_about_root(&rest, DVec3::Z, sign * 3.0);
        let s = if k % 3 == 0 { 0.4 } else { 1.8 };
        let sc: Vec<DVec3> = bent.iter().map(|p| bent[0] + (*p - bent[0]) * s).collect();
        lm.set_sculpt(k, &flat(&sc)).unwrap();
    }
    let out = apply_layer(&m, &g, 0);
    let c = &g.layers[0].curves;
    for r in 0..c.len() {
        let (a, b) = (curve(c, r), out_curve(c, &out, r));
        assert!(b.iter().all(|p| p.is_finite()), "guide {r}");
        let change = length(&b) / length(&a).max(1e-300);
        assert!(
            (0.4 * 0.99..=1.8 * 1.01).contains(&change),
            "guide {r}: length × {change}"
        );
    }
    println!(
        "degenerate segments counted: {}",
        m.layer(0).unwrap().degenerate_segments.get()
    );
}
