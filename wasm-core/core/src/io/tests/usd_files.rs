//! USD: round trips through Tuft's writer, foreign stages (scopes,
//! transforms, cubic curves), files written by Pixar's USD, time samples.
use super::*;
use crate::curves::CurveSet;
use crate::groom::{Role, Scope};

#[test]
fn usd_round_trips_in_usda_and_usdz() {
    let doc = tuft_document();
    let text = usd::write_usda(&doc).unwrap();
    assert!(text.starts_with("#usda 1.0"), "{}", &text[..40]);
    assert!(
        text.contains("custom string tuft:role = \"scalp\""),
        "{text}"
    );
    let a = read(text.as_bytes(), "g.usda").unwrap();
    assert_eq!(a.format, Format::Usda);
    assert_same(&doc, &a);
    // read → write → read is identical.
    let again = read(usd::write_usda(&a).unwrap().as_bytes(), "g.usda").unwrap();
    assert_same(&a, &again);
    let z = read(&usd::write_usdz(&doc).unwrap(), "g.usdz").unwrap();
    assert_eq!(z.format, Format::Usdz);
    assert_same(&doc, &z);
    // And the groom: style layer → style guides of its sim layer.
    let g = a.into_groom(None).unwrap();
    assert_eq!(g.groom.layers.len(), 2);
    assert_eq!(g.style_guides, vec![vec![2, 11, 25], vec![]]);
}

#[test]
fn foreign_usd_scopes_transforms_and_cubic_curves() {
    let text = r#"#usda 1.0
(
    defaultPrim = "World"
)
def Xform "World" (
)
{
    double3 xformOp:translate = (10, 0, 0)
    uniform token[] xformOpOrder = ["xformOp:translate"]

    def Mesh "Hat"
    {
        int[] faceVertexCounts = [4]
        int[] faceVertexIndices = [0, 1, 2, 3]
        point3f[] points = [(0, 5, 0), (1, 5, 0), (1, 5, 1), (0, 5, 1)]
    }
    def Mesh "Skin"
    {
        int[] faceVertexCounts = [4]
        int[] faceVertexIndices = [0, 3, 2, 1]
        point3f[] points = [(0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1)]
    }
    def Xform "Face"
    {
        def BasisCurves "beard"
        {
            uniform token type = "cubic"
            uniform token basis = "bezier"
            int[] curveVertexCounts = [4, 7, 1]
            point3f[] points = [(0.5, 0, 0.5), (0.5, 1, 0.5), (0.5, 2, 0.5), (0.5, 3, 0.5),
                                (0.2, 0, 0.2), (0.2, 1, 0.2), (0.3, 2, 0.2), (0.4, 3, 0.2), (0.5, 4, 0.2), (0.6, 5, 0.2), (0.7, 6, 0.2),
                                (0, 0, 0)]
        }
    }
    def BasisCurves "fuzz"
    {
        uniform token type = "linear"
        int[] curveVertexCounts = [2]
        point3f[] points = [(0.1, 0, 0.1), (0.1, 1, 0.1)]
    }
}
"#;
    let doc = read(text.as_bytes(), "foreign.usda").unwrap();
    let names: Vec<_> = doc
        .layers
        .iter()
        .map(|l| (l.name.as_str(), l.scope))
        .collect();
    assert_eq!(names, vec![("beard", Scope::Face), ("fuzz", Scope::Head)]);
    let beard = &doc.layers[0].curves;
    // One point curve skipped with a warning; 2 cubic bezier curves evaluated.
    assert_eq!(beard.len(), 2);
    assert!(
        doc.warnings
            .iter()
            .any(|w| w.contains("fewer than 2 points")),
        "{:?}",
        doc.warnings
    );
    assert_eq!(beard.curve_len(0), usd::CUBIC_SAMPLES + 1);
    assert_eq!(beard.curve_len(1), 2 * usd::CUBIC_SAMPLES + 1);
    // Bezier passes through its end points, translated by the parent Xform.
    assert_eq!(beard.point(0, 0).to_array(), [10.5, 0.0, 0.5]);
    assert_eq!(
        beard.point(0, usd::CUBIC_SAMPLES).to_array(),
        [10.5, 3.0, 0.5]
    );
    assert!((beard.point(1, 2 * usd::CUBIC_SAMPLES).x - 10.7).abs() < 1e-5);
    // The scalp is the mesh the roots lie on (Skin), not the Hat above it.
    let scalp = doc.scalp.as_ref().unwrap();
    assert!(scalp.positions().chunks(3).all(|p| p[1] == 0.0));
    assert!((scalp.positions()[0] - 10.0).abs() < 1e-6);
}

#[test]
fn bspline_and_catmull_rom_reproduce_lines() {
    for basis in ["bspline", "catmullRom"] {
        let text = format!(
            "#usda 1.0\ndef BasisCurves \"c\"\n{{\n uniform token type = \"cubic\"\n uniform token basis = \"{basis}\"\n int[] curveVertexCounts = [6]\n point3f[] points = [(0,0,0),(0,1,0),(0,2,0),(0,3,0),(0,4,0),(0,5,0)]\n}}\n"
        );
        let doc = read(text.as_bytes(), "c.usda").unwrap();
        let c = &doc.layers[0].curves;
        assert_eq!(c.len(), 1);
        // Both bases reproduce linear data: points stay on the line, in order.
        let mut last = -1.0;
        for i in 0..c.curve_len(0) {
            let p = c.point(0, i);
            assert!(p.x.abs() < 1e-6 && p.z.abs() < 1e-6);
            assert!(p.y > last);
            last = p.y;
        }
        // Catmull-Rom interpolates its interior control points.
        if basis == "catmullRom" {
            assert!((c.point(0, 0).y - 1.0).abs() < 1e-6);
        }
    }
}

// ------------------------------------------------------------ bad input

#[test]
fn reads_usdc_and_usda_written_by_pixar_usd() {
    let a = read(&usd_fixture("tuft_groom.usda"), "tuft_groom.usda").unwrap();
    let c = read(&usd_fixture("tuft_groom.usdc"), "tuft_groom.usdc").unwrap();
    assert_eq!(c.format, Format::Usdc);
    assert_same(&a, &c);
    let names: Vec<_> = c
        .layers
        .iter()
        .map(|l| (l.name.as_str(), l.scope, l.role))
        .collect();
    assert_eq!(
        names,
        vec![
            ("whiskers", Scope::Face, Role::Sim),
            ("whiskers_style", Scope::Face, Role::Style)
        ]
    );
    assert_eq!(c.layers[0].curves.len(), 12);
    assert_eq!(c.layers[1].source, Some(vec![1, 6, 10]));
    assert_eq!(c.layers[1].sim_layer.as_deref(), Some("whiskers"));
    assert_eq!(c.scalp.as_ref().unwrap().face_count(), 16);
    let g = c.into_groom(None).unwrap();
    assert_eq!(g.style_guides, vec![vec![1, 6, 10]]);
}

#[test]
fn foreign_usdc_xforms_bspline_and_time_samples() {
    let d = read(&usd_fixture("foreign.usdc"), "foreign.usdc").unwrap();
    assert_eq!(d.layers.len(), 1);
    let fur = &d.layers[0];
    assert_eq!(
        (fur.name.as_str(), fur.scope, fur.role),
        ("fur", Scope::Body, Role::Sim)
    );
    // Two time samples and no default: the first is the rest, both the animation.
    assert_eq!(d.times, vec![1.0, 2.0]);
    assert_eq!(fur.samples.len(), 2);
    assert_eq!(fur.samples[0], fur.curves.points());
    assert!(
        d.warnings.iter().any(|w| w.contains("2 time samples")),
        "{:?}",
        d.warnings
    );
    // Pinned bspline: the curve starts at its first control point, which the
    // Xform maps (scale 2, rotate Y 90°, translate y+2) to world space.
    let p = fur.curves.root(0);
    let expect = glam::DVec3::new(0.5, 2.0, -0.5);
    assert!(p.distance(expect) < 1e-5, "{p}");
    // The scalp is the skin the roots lie on, not the hat.
    let scalp = d.scalp.as_ref().unwrap();
    assert_eq!(scalp.face_count(), 9);
}

#[test]
fn an_animation_from_pixar_usd_reads_and_writes_back_with_its_time_samples() {
    let d = read(&usd_fixture("animated.usda"), "animated.usda").unwrap();
    assert_eq!(d.times, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    assert_eq!(d.time_codes_per_second, Some(24.0));
    assert_eq!(d.scalp_samples.len(), 6);
    let sim = &d.layers[0];
    assert_eq!(sim.samples.len(), 6);
    assert!(d.layers[1].samples.is_empty(), "the style layer is still");
    assert_ne!(sim.samples[5], sim.samples[0]);
    // Written back and read again: the same animation, bit for bit.
    let back = read(usd::write_usda(&d).unwrap().as_bytes(), "a.usda").unwrap();
    assert_eq!(back.times, d.times);
    assert_eq!(back.scalp_samples, d.scalp_samples);
    assert_eq!(back.layers[0].samples, sim.samples);
    let g = back.into_groom(None).unwrap();
    assert_eq!(g.animation.frames(), 6);
    assert_eq!(g.animation.layers[0], sim.samples);
    // Frames of another length are a named error.
    let text = String::from_utf8(usd_fixture("animated.usda")).unwrap();
    let broken = text.replacen("3: [(", "3: [(0, 0, 0), (", 1);
    let e = read(broken.as_bytes(), "b.usda").unwrap_err().to_string();
    assert!(e.contains("at time 3") && e.contains("points"), "{e}");
}

#[test]
fn post_simulation_move_on_a_time_sampled_groom_writes_a_time_sampled_result() {
    let doc = read(&usd_fixture("animated.usda"), "animated.usda").unwrap();
    let style = doc.layers[1].clone();
    let sculpt = Document {
        layers: vec![style.clone()],
        scalp: None,
        ..doc.clone()
    };
    // No sculpt: every frame is the file's simulation, exactly.
    let (same, report) = ops::move_groom(
        doc.clone(),
        &sculpt,
        None,
        post_options(),
        &mut crate::progress::NoProgress,
    )
    .unwrap();
    assert_eq!(report.frames, 6);
    assert_eq!(same.times, doc.times);
    assert_eq!(same.layers[0].samples, doc.layers[0].samples);
    assert_eq!(same.scalp_samples, doc.scalp_samples);
    // A sculpt: bend every style guide's upper half sideways.
    let mut bent = style.clone();
    let c = bent.curves.clone();
    let mut pts = c.points().to_vec();
    for g in 0..c.len() {
        let o = c.offsets()[g] as usize;
        for i in 2..c.curve_len(g) {
            pts[3 * (o + i) + 2] += 0.03 * (i - 1) as f32;
        }
    }
    bent.curves = CurveSet::new(c.offsets().to_vec(), pts).unwrap();
    let sculpt = Document {
        layers: vec![bent.clone()],
        ..sculpt
    };
    let (moved, report) = ops::move_groom(
        doc.clone(),
        &sculpt,
        None,
        post_options(),
        &mut crate::progress::NoProgress,
    )
    .unwrap();
    assert_eq!((report.sculpted, report.frames), (3, 6));
    let src = style.source.clone().unwrap();
    let (sim_in, sim_out, style_out) = (&doc.layers[0], &moved.layers[0], &moved.layers[1]);
    assert_eq!(style_out.samples.len(), 6);
    let offs = sim_in.curves.offsets();
    for f in 0..6 {
        let (a, b) = (&sim_in.samples[f], &sim_out.samples[f]);
        for (k, &s) in src.iter().enumerate() {
            let (lo, hi) = (
                3 * offs[s as usize] as usize,
                3 * offs[s as usize + 1] as usize,
            );
            // The sculpt rides on the simulation: the source moved away from it…
            let d = (lo..hi).map(|i| (a[i] - b[i]).abs()).fold(0.0f32, f32::max);
            assert!(d > 0.02, "frame {f}, style guide {k}: {d}");
            // …scaling each segment as the sculpt scaled it at rest…
            for (j, i) in (lo + 3..hi).step_by(3).enumerate() {
                let len = |p: &[f32], i: usize| {
                    glam::Vec3::from_slice(&p[i..i + 3])
                        .distance(glam::Vec3::from_slice(&p[i - 3..i]))
                };
                // The sculpt as the mover reads it: along the rest's spacing.
                let pts = |c: &CurveSet| {
                    (0..c.curve_len(k))
                        .map(|i| c.point(k, i))
                        .collect::<Vec<_>>()
                };
                let read = crate::style_mover::along_rest(&pts(&style.curves), &pts(&bent.curves));
                let want = read[j + 1].distance(read[j])
                    / style
                        .curves
                        .point(k, j + 1)
                        .distance(style.curves.point(k, j));
                // The length channel is a geometric mean of the influencing
                // style guides' ratios: at a style guide's own root, within
                // a percent of its own.
                let got = (len(b, i) / len(a, i)) as f64;
                assert!(
                    (got / want - 1.0).abs() < 1e-2,
                    "frame {f}, segment {j}: scale {got} vs {want}"
                );
            }
            // …and the style layer holds the sources' moved points.
            assert_eq!(&style_out.samples[f][15 * k..15 * (k + 1)], &b[lo..hi]);
        }
        // Roots stay on the animated scalp's roots (the file's).
        for c in 0..sim_in.curves.len() {
            let r = 3 * offs[c] as usize;
            assert_eq!(&a[r..r + 3], &b[r..r + 3]);
        }
    }
    // The first frame (the rest pose) is what the still move gives.
    let (still, _) = ops::move_groom(
        Document {
            times: Vec::new(),
            scalp_samples: Vec::new(),
            layers: doc
                .layers
                .iter()
                .map(|l| DocLayer {
                    samples: Vec::new(),
                    width: None,
                    ..l.clone()
                })
                .collect(),
            ..doc.clone()
        },
        &sculpt,
        None,
        post_options(),
        &mut crate::progress::NoProgress,
    )
    .unwrap();
    let f0 = &sim_out.samples[0];
    let d = f0
        .iter()
        .zip(still.layers[0].curves.points())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f32, f32::max);
    assert!(d < 1e-5, "frame 1 vs the still move: {d}");
    // And it writes back as time samples.
    let back = read(usd::write_usda(&moved).unwrap().as_bytes(), "m.usda").unwrap();
    assert_eq!(back.layers[0].samples, sim_out.samples);
    // Pre-simulation mode writes the moved rest and leaves the cache out, saying so.
    let (pre, _) = ops::move_groom(
        doc,
        &sculpt,
        None,
        crate::style_mover::MoverOptions::default(),
        &mut crate::progress::NoProgress,
    )
    .unwrap();
    assert!(pre.layers[0].samples.is_empty());
    assert_eq!(pre.scalp_samples.len(), 6);
    assert!(
        pre.warnings.iter().any(|w| w.contains("--mode post")),
        "{:?}",
        pre.warnings
    );
}

// ------------------------------------------------------------ fuzz regressions
//
// Inputs the fuzz targets (wasm-core/fuzz) found; each must give an error,
// never a panic. FUZZING.md lists them.

#[test]
fn usdc_writes_and_reads_back_the_same_document() {
    let doc = tuft_document();
    let bytes = usd::write_usdc(&doc).unwrap();
    assert!(bytes.starts_with(b"PXR-USDC"));
    let back = read(&bytes, "g.usdc").unwrap();
    assert_same(&doc, &back);
    if let Ok(dir) = std::env::var("TUFT_USDC_OUT") {
        std::fs::write(format!("{dir}/tuft-doc.usdc"), &bytes).unwrap();
        std::fs::write(
            format!("{dir}/tuft-doc.usda"),
            usd::write_usda(&doc).unwrap(),
        )
        .unwrap();
    }
}

#[test]
fn display_colors_give_root_and_tip_colours_and_travel_through_tuft_files() {
    let text = r#"#usda 1.0
def Xform "Groom"
{
    def Mesh "Skin"
    {
        int[] faceVertexCounts = [4]
        int[] faceVertexIndices = [0, 3, 2, 1]
        point3f[] points = [(0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1)]
    }
    def BasisCurves "mane"
    {
        uniform token type = "linear"
        int[] curveVertexCounts = [3, 2]
        point3f[] points = [(0.2, 0, 0.2), (0.2, 1, 0.2), (0.2, 2, 0.2), (0.8, 0, 0.8), (0.8, 1, 0.8)]
        color3f[] primvars:displayColor = [(0.2, 0.1, 0), (0.5, 0.3, 0.1), (0.9, 0.8, 0.6), (0.4, 0.1, 0), (0.7, 0.6, 0.4)] (interpolation = "vertex")
    }
    def BasisCurves "fuzz"
    {
        uniform token type = "linear"
        int[] curveVertexCounts = [2]
        point3f[] points = [(0.5, 0, 0.5), (0.5, 1, 0.5)]
        color3f[] primvars:displayColor = [(3, 0.5, -1)] (interpolation = "constant")
    }
    def BasisCurves "odd"
    {
        uniform token type = "linear"
        int[] curveVertexCounts = [2]
        point3f[] points = [(0.4, 0, 0.4), (0.4, 1, 0.4)]
        color3f[] primvars:displayColor = [(1, 0, 0), (0, 1, 0), (0, 0, 1)]
    }
}
"#;
    let doc = read(text.as_bytes(), "colours.usda").unwrap();
    let near = |a: [f32; 3], b: [f32; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-6);
    let mane = doc
        .colors
        .iter()
        .find(|c| c.layer == "mane")
        .unwrap()
        .clone();
    assert!(near(mane.root, [0.3, 0.1, 0.0]), "{:?}", mane.root);
    assert!(near(mane.tip, [0.8, 0.7, 0.5]), "{:?}", mane.tip);
    let fuzz = doc.colors.iter().find(|c| c.layer == "fuzz").unwrap();
    assert_eq!(
        (fuzz.root, fuzz.tip),
        ([1.0, 0.5, 0.0], [1.0, 0.5, 0.0]),
        "clamped to [0, 1]"
    );
    assert!(doc.colors.iter().all(|c| c.layer != "odd"));
    assert!(
        doc.warnings
            .iter()
            .any(|w| w.contains("odd: primvars:displayColor has 3 values for 1 curves")),
        "{:?}",
        doc.warnings
    );

    let loaded = doc.into_groom(None).unwrap();
    let g = &loaded.groom;
    let layer = |n: &str| g.layers.iter().find(|l| l.name == n).unwrap();
    assert!(near(layer("mane").color, [0.3, 0.1, 0.0]));
    assert!(near(layer("mane").tip_color.unwrap(), [0.8, 0.7, 0.5]));
    assert_eq!(layer("odd").tip_color, None);

    // Tuft writes them per vertex, root to tip; reading its file gives the same colours back.
    let out = Document::from_groom(g, &loaded.style_guides, None).unwrap();
    let again = read(usd::write_usda(&out).unwrap().as_bytes(), "again.usda").unwrap();
    let m = again.colors.iter().find(|c| c.layer == "mane").unwrap();
    assert!(near(m.root, mane.root) && near(m.tip, mane.tip), "{m:?}");
    assert_eq!(again.colors.len(), 2);
}
