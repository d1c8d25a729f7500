//! The command line's operations on documents: style guides, move, render hairs.
use super::*;
use crate::curves::CurveSet;
use crate::groom::Role;

#[test]
fn style_guides_then_move_on_sintel() {
    let (doc, scalp) = sintel();
    let floor = crate::floor::Floor::new(&scalp, 1.0);
    let styled = ops::select_style_guides(doc, Some(scalp), 10.0, 7).unwrap();
    let style = styled
        .layers
        .iter()
        .find(|l| l.role == Role::Style)
        .unwrap();
    assert_eq!(style.name, "sintel_hair_style");
    assert_eq!(style.curves.len(), 23); // round(0.1 × 228)
                                        // Through USD and back, the style layer is intact.
    let back = read(usd::write_usda(&styled).unwrap().as_bytes(), "s.usda").unwrap();
    let style_back = back.layers.iter().find(|l| l.role == Role::Style).unwrap();
    assert_eq!(style_back, style);
    // An unchanged sculpt moves nothing (identity, bitwise).
    let sculpt = Document {
        layers: vec![style_back.clone()],
        scalp: None,
        ..back.clone()
    };
    let opts = crate::style_mover::MoverOptions::default();
    let (same, report) = ops::move_groom(
        back.clone(),
        &sculpt,
        None,
        opts.clone(),
        &mut crate::progress::NoProgress,
    )
    .unwrap();
    assert_eq!(
        report,
        ops::MoveReport {
            sculpted: 0,
            moved: 0,
            frames: 0
        }
    );
    assert_eq!(same.layers[0].curves, back.layers[0].curves);
    // Lift the tips of every style guide: the sim guides follow, and a
    // style guide's own source reproduces the sculpt (invariant I2).
    let mut lifted = style_back.clone();
    let c = lifted.curves.clone();
    let mut pts = c.points().to_vec();
    for g in 0..c.len() {
        let o = c.offsets()[g] as usize;
        let n = c.curve_len(g);
        for i in 1..n {
            pts[3 * (o + i) + 1] += 0.5 * i as f32 / (n - 1) as f32;
        }
    }
    lifted.curves = CurveSet::new(c.offsets().to_vec(), pts).unwrap();
    let sculpt = Document {
        layers: vec![lifted.clone()],
        ..sculpt
    };
    let (moved, report) = ops::move_groom(
        back.clone(),
        &sculpt,
        None,
        opts,
        &mut crate::progress::NoProgress,
    )
    .unwrap();
    assert_eq!(report.sculpted, 23);
    assert!(report.moved > 200, "{report:?}");
    let src = style_back.source.as_ref().unwrap();
    let sim = &moved.layers[0].curves;
    let points = |c: &CurveSet, g: usize| {
        (0..c.curve_len(g))
            .map(|i| c.point(g, i))
            .collect::<Vec<_>>()
    };
    let mut floored = 0;
    for (g, &s) in src.iter().enumerate() {
        // The sculpt as the mover reads it: along the rest's spacing.
        let want = crate::style_mover::along_rest(
            &points(&style_back.curves, g),
            &points(&lifted.curves, g),
        );
        // A sculpt that dips under the floor (the lift sinks the hair that
        // hangs behind the head) is kept above it: the floor wins over I2.
        let len: f64 = want.windows(2).map(|s| s[1].distance(s[0])).sum();
        let clear = crate::floor::FLOOR_CLEARANCE * len - floor.tolerance;
        if want.iter().skip(1).any(|w| !floor.above(*w, clear)) {
            floored += 1;
            continue;
        }
        for (i, w) in want.iter().enumerate() {
            let d = sim.point(s as usize, i).distance(*w);
            assert!(d < 1e-3, "style {g} point {i}: {d}");
        }
    }
    assert!(floored < 8, "{floored} of 23 sculpts under the scalp");
    // The kernel baseline runs behind the same call.
    let kernel = crate::style_mover::MoverOptions {
        method: crate::style_mover::Method::Kernel(
            crate::interpolation::kernel::KernelVariant::RotatedDelta { gate: false },
        ),
        ..Default::default()
    };
    let (k, _) = ops::move_groom(
        back,
        &sculpt,
        None,
        kernel,
        &mut crate::progress::NoProgress,
    )
    .unwrap();
    assert_ne!(k.layers[0].curves, moved.layers[0].curves);
}

#[test]
fn explicit_render_hairs_grow_from_the_scalp() {
    let (doc, scalp) = sintel();
    let out = ops::render_hairs(
        doc,
        Some(scalp.clone()),
        2000,
        1,
        &mut crate::progress::NoProgress,
    )
    .unwrap();
    let r = out.layers.iter().find(|l| l.role == Role::Render).unwrap();
    assert_eq!(r.name, "sintel_hair_render");
    assert!(
        (1800..=2200).contains(&r.curves.len()),
        "{}",
        r.curves.len()
    );
    assert_eq!(r.curves.max_points(), 32);
    let cp = crate::mesh::closest::ClosestPoint::new(&scalp);
    for c in (0..r.curves.len()).step_by(50) {
        assert!(cp.project(r.curves.root(c)).unwrap().distance < 1e-3);
    }
    // Written as USD, the render layer reads back as role render.
    let back = read(&usd::write_usdz(&out).unwrap(), "r.usdz").unwrap();
    assert!(back
        .layers
        .iter()
        .any(|l| l.role == Role::Render && l.curves == r.curves));
}

// Files written by Pixar's usd-core (tests/usd/make_fixtures.py).
