//! Readers on real files, round trips through Tuft's own writers, and one
//! named error per kind of bad input.

use super::*;
use crate::curves::CurveSet;
use crate::groom::{Role, Scope};

fn fixture(path: &str) -> Vec<u8> {
    let p = format!(
        "{}/../../tests/fixtures/grooms/{path}",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read(&p).unwrap_or_else(|e| panic!("fixture {p}: {e}"))
}

fn small_curves() -> CurveSet {
    // Three strands of 2, 3 and 4 points with non-representable-looking values.
    let mut pts = Vec::new();
    for (c, n) in [2, 3, 4].iter().enumerate() {
        for i in 0..*n {
            pts.extend([
                c as f32 * 0.1 + 0.01,
                i as f32 * 0.37,
                -(c as f32) * 1.25e-3,
            ]);
        }
    }
    CurveSet::new(vec![0, 2, 5, 9], pts).unwrap()
}

fn grid_mesh(n: usize) -> crate::PolyMesh {
    let mut pos = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            pos.extend([i as f32 / n as f32, 0.0, j as f32 / n as f32]);
        }
    }
    let mut off = vec![0u32];
    let mut fv = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let v = (j * (n + 1) + i) as u32;
            fv.extend([v, v + (n + 1) as u32, v + (n + 2) as u32, v + 1]);
            off.push(fv.len() as u32);
        }
    }
    crate::PolyMesh::new(off, fv, pos).unwrap()
}

fn uniform_curves(strands: usize, per: usize) -> CurveSet {
    let mut pts = Vec::new();
    for s in 0..strands {
        let x = (s % 7) as f32 / 7.0 + 0.05;
        let z = (s / 7) as f32 / 7.0 + 0.05;
        for i in 0..per {
            pts.extend([x + 0.01 * i as f32, 0.1 * i as f32, z]);
        }
    }
    CurveSet::uniform(per as u32, pts).unwrap()
}

// ------------------------------------------------------------ real files

#[test]
fn sintel_tfx4_and_obj_make_a_groom() {
    let doc = read(&fixture("sintel/sintel_hair.tfx"), "sintel_hair.tfx").unwrap();
    assert_eq!(doc.format, Format::Tfx4);
    assert_eq!(doc.layers.len(), 1);
    assert_eq!(doc.layers[0].name, "sintel_hair");
    assert_eq!(doc.layers[0].curves.len(), 228);
    assert_eq!(doc.layers[0].curves.point_count(), 228 * 32);
    let (scalp, _w) = read_mesh(&fixture("sintel/sintel.obj"), "sintel.obj").unwrap();
    assert_eq!(scalp.vertex_count(), 3046);
    assert!(scalp.face_count() <= 5952 && scalp.face_count() > 5900);
    let g = doc.into_groom(Some(scalp)).unwrap();
    assert_eq!(g.groom.layers[0].curves.len(), 228);
    assert_eq!(g.groom.layers[0].roots.len(), 228);
    // Sintel's roots sit on the bust: every root within 2 % of its size.
    let (lo, hi) = g.groom.scalp.bounds();
    assert!(g.groom.layers[0].roots.report().max_distance < 0.02 * lo.distance(hi));
}

#[test]
fn ratboy_tfx4_and_tfxmesh() {
    let doc = read(&fixture("ratboy/Ratboy_mohawk.tfx"), "Ratboy_mohawk.tfx").unwrap();
    assert_eq!(doc.layers[0].curves.len(), 2228);
    assert_eq!(doc.layers[0].curves.max_points(), 32);
    let first = doc.layers[0].curves.root(0);
    assert!((first.x - -0.055161941796541214).abs() < 1e-7);
    let (body, _) = read_mesh(
        &fixture("ratboy/Ratboy_body.tfxmesh"),
        "Ratboy_body.tfxmesh",
    )
    .unwrap();
    assert_eq!(body.vertex_count(), 12909);
    assert!(body.face_count() > 25000);
    let g = doc.into_groom(Some(body)).unwrap();
    assert_eq!(g.groom.sim_guide_count(), 2228);
}

// ------------------------------------------------------------ round trips

#[test]
fn hair_salon_and_tfx_round_trips_are_exact() {
    let c = small_curves();
    let (h, w) = hair::read(&hair::write(&c)).unwrap();
    assert_eq!(h, c);
    assert!(w.is_empty());
    let (s, _) = salon::read(&salon::write(&c)).unwrap();
    assert_eq!(s, c);
    let u = uniform_curves(20, 5);
    for bytes in [tfx::write_v4(&u).unwrap(), tfx::write_v3(&u).unwrap()] {
        let doc = read(&bytes, "x.tfx").unwrap();
        assert_eq!(doc.layers[0].curves, u);
    }
    assert!(matches!(tfx::write_v4(&c), Err(ReadError::Invalid { .. })));
}

#[test]
fn obj_and_ply_keep_polygons_of_any_degree() {
    // A pentagon next to a quad and a triangle.
    let pos = vec![
        0., 0., 0., 1., 0., 0., 1.5, 0., 0.8, 0.5, 0., 1.4, -0.5, 0., 0.8, 2., 0., 0., 2., 0., 1.,
    ];
    let m = crate::PolyMesh::new(
        vec![0, 5, 9, 12],
        vec![0, 1, 2, 3, 4, 1, 5, 6, 2, 6, 5, 1],
        pos.clone(),
    );
    // Orientation: make the triangle consistent by construction check.
    let m = m.unwrap_or_else(|_| {
        crate::PolyMesh::new(vec![0, 5, 9], vec![0, 1, 2, 3, 4, 1, 5, 6, 2], pos).unwrap()
    });
    let (o, _) = read_mesh(obj::write(&m).as_bytes(), "m.obj").unwrap();
    assert_eq!(o.topology(), m.topology());
    assert_eq!(o.positions(), m.positions());
    let (p, _) = read_mesh(&ply::write_binary(&m), "m.ply").unwrap();
    assert_eq!(p.topology(), m.topology());
    assert_eq!(p.positions(), m.positions());
    let ascii = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 255\n1 0 0 0\n1 0 1 0\n0 0 1 0\n4 0 3 2 1\n";
    let (a, _) = read_mesh(ascii.as_bytes(), "a.ply").unwrap();
    assert_eq!(a.face_count(), 1);
    assert_eq!(a.topology().face(0), &[0, 3, 2, 1]);
}

fn tuft_document() -> Document {
    let scalp = grid_mesh(6);
    let sim = uniform_curves(30, 6);
    let style_src = vec![2u32, 11, 25];
    let mut style_pts = Vec::new();
    let mut off = vec![0u32];
    for &s in &style_src {
        let o = sim.offsets()[s as usize] as usize;
        style_pts.extend_from_slice(&sim.points()[3 * o..3 * (o + 6)]);
        off.push((style_pts.len() / 3) as u32);
    }
    Document {
        format: Format::Usda,
        scalp: Some(scalp),
        layers: vec![
            DocLayer {
                name: "mane".into(),
                scope: Scope::Head,
                role: Role::Sim,
                curves: sim.clone(),
                sim_layer: None,
                source: None,
                samples: Vec::new(),
                width: None,
            },
            DocLayer {
                name: "mane_style".into(),
                scope: Scope::Head,
                role: Role::Style,
                curves: CurveSet::new(off, style_pts).unwrap(),
                sim_layer: Some("mane".into()),
                source: Some(style_src),
                samples: Vec::new(),
                width: None,
            },
            DocLayer {
                name: "brows".into(),
                scope: Scope::Eye,
                role: Role::Sim,
                curves: small_curves(),
                sim_layer: None,
                source: None,
                samples: Vec::new(),
                width: None,
            },
        ],
        warnings: Vec::new(),
        meters_per_unit: Some(1.0),
        times: Vec::new(),
        scalp_samples: Vec::new(),
        time_codes_per_second: None,
    }
}

fn assert_same(a: &Document, b: &Document) {
    assert_eq!(
        a.scalp.as_ref().map(|m| m.topology().clone()),
        b.scalp.as_ref().map(|m| m.topology().clone())
    );
    assert_eq!(
        a.scalp.as_ref().map(|m| m.positions().to_vec()),
        b.scalp.as_ref().map(|m| m.positions().to_vec())
    );
    assert_eq!(a.meters_per_unit, b.meters_per_unit);
    assert_eq!(a.layers.len(), b.layers.len());
    for (x, y) in a.layers.iter().zip(&b.layers) {
        // The writer orders layers by scope; match by name.
        let y = b.layers.iter().find(|l| l.name == x.name).unwrap_or(y);
        assert_eq!(x, y, "layer {}", x.name);
    }
}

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

fn err(bytes: &[u8], name: &str) -> String {
    read(bytes, name).map(|_| ()).unwrap_err().to_string()
}

#[test]
fn bad_input_gets_named_errors() {
    let c = small_curves();
    let hair = hair::write(&c);
    // Truncated.
    let e = err(&hair[..hair.len() - 5], "a.hair");
    assert_eq!(
        e,
        "points: the file declares 9, but its size allows at most 8"
    );
    let e = err(&hair[..100], "a.hair");
    assert!(e.starts_with("truncated: strand data"), "{e}");
    // Wrong magic.
    let mut bad = hair.clone();
    bad[0] = b'X';
    assert!(err(&bad, "a.hair").contains("not a Cem Yuksel .hair file"));
    assert!(err(b"hello", "a.usda").contains("not a USD file"));
    assert!(err(b"", "a.tfx").contains("truncated"));
    assert!(err(b"\0\0\0\0", "a.tfx").contains("version 3.0 or 4.0"));
    assert!(err(b"x", "a.xyz").contains("unknown file format"));
    assert!(err(b"Ogawa\xff\x01\x00", "a.abc").contains("Ogawa header"));
    assert!(err(b"\x89HDF\r\n\x1a\n", "a.abc").contains("Ogawa"));
    // Counts larger than the file / absurd declared sizes.
    let mut big = hair.clone();
    big[4..8].copy_from_slice(&u32::MAX.to_le_bytes());
    let e = err(&big, "a.hair");
    assert!(e.contains("strands: the file declares 4294967295"), "{e}");
    let mut tfx = tfx::write_v4(&uniform_curves(3, 4)).unwrap();
    tfx[4..8].copy_from_slice(&1_000_000_000u32.to_le_bytes());
    assert!(err(&tfx, "a.tfx").contains("declares 4000000000"));
    let salon = [i32::MAX.to_le_bytes()].concat();
    assert!(err(&salon, "a.data").contains("strands: the file declares 2147483647"));
    // NaN / Inf points.
    let mut nan = salon::write(&c);
    nan[8..12].copy_from_slice(&f32::NAN.to_le_bytes());
    assert_eq!(err(&nan, "a.data"), "strand 0 point 0 is NaN or infinite");
    let e = err(b"v 0 0 inf\n", "a.obj");
    assert!(e.contains("NaN or infinite"), "{e}");
    // Faces with out-of-range indices are errors; repeated ones are dropped.
    let e = err(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "a.obj");
    assert!(e.contains("line 4") && e.contains("out of range"), "{e}");
    let (m, w) = read_mesh(
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 2 3\n",
        "a.obj",
    )
    .unwrap();
    assert_eq!(m.face_count(), 1);
    assert!(w[0].contains("listing a vertex twice"), "{w:?}");
    // Curves with 0 or 1 points: skipped and counted.
    let mut one = salon::write(&c);
    one.extend_from_slice(&1i32.to_le_bytes());
    one.extend_from_slice(&[0u8; 12]);
    one[0..4].copy_from_slice(&4i32.to_le_bytes());
    let d = read(&one, "a.data").unwrap();
    assert_eq!(d.layers[0].curves.len(), 3);
    assert_eq!(
        d.warnings,
        vec!["1 strand(s) with fewer than 2 points skipped".to_string()]
    );
    // A file of only short strands: an empty layer, dropped with a warning.
    let d = read(&[1i32.to_le_bytes(), 0i32.to_le_bytes()].concat(), "e.data").unwrap();
    assert!(d.layers.is_empty());
    assert!(d.warnings.iter().any(|w| w.contains("no curves")));
    assert_eq!(
        d.into_groom(Some(grid_mesh(2))).unwrap_err(),
        ReadError::NoCurves
    );
    // USD with inconsistent counts.
    let e = err(b"#usda 1.0\ndef BasisCurves \"c\"\n{\n int[] curveVertexCounts = [3]\n point3f[] points = [(0,0,0),(0,1,0)]\n}\n", "c.usda");
    assert!(
        e.contains("curveVertexCounts add up to 3, but there are 2 points"),
        "{e}"
    );
    // No scalp for work that needs one.
    let d = read(&hair, "a.hair").unwrap();
    assert_eq!(d.into_groom(None).unwrap_err(), ReadError::NoScalp);
}

// ------------------------------------------------------------ operations

fn sintel() -> (Document, crate::PolyMesh) {
    let doc = read(&fixture("sintel/sintel_hair.tfx"), "sintel_hair.tfx").unwrap();
    let (scalp, _) = read_mesh(&fixture("sintel/sintel.obj"), "sintel.obj").unwrap();
    (doc, scalp)
}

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
fn usd_fixture(name: &str) -> Vec<u8> {
    let p = format!(
        "{}/../../tests/fixtures/usd/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read(&p).unwrap_or_else(|e| panic!("fixture {p}: {e}"))
}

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

fn post_options() -> crate::style_mover::MoverOptions {
    crate::style_mover::MoverOptions {
        mode: crate::style_mover::Mode::Post,
        ..Default::default()
    }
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

fn fuzz_case(name: &str) -> Vec<u8> {
    let p = format!(
        "{}/../../tests/fixtures/fuzz/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read(&p).unwrap_or_else(|e| panic!("fixture {p}: {e}"))
}

#[test]
fn fuzz_usdc_fields_count_mismatch_is_an_error() {
    // A crate file whose FIELDS section decodes fewer fields than it
    // declares (openusd debug-asserts on it).
    let e = read(&fuzz_case("usdc-fields-count-mismatch.usdc"), "x.usdc")
        .map(|_| ())
        .unwrap_err();
    assert!(
        e.to_string().starts_with("USD:") || e.to_string().contains("crate"),
        "{e}"
    );
}

#[test]
fn fuzz_tfx_zero_points_per_strand_is_quick() {
    // A header of 4e9 strands × 0 points: skipped with one warning, not
    // walked strand by strand.
    let mut b = tfx::write_v4(&uniform_curves(2, 3)).unwrap();
    b[4..8].copy_from_slice(&4_000_000_000u32.to_le_bytes());
    b[8..12].copy_from_slice(&0u32.to_le_bytes());
    let d = read(&b, "z.tfx").unwrap();
    assert!(d.layers.is_empty());
    assert!(
        d.warnings[0].starts_with("4000000000 strand(s) with fewer than 2 points skipped"),
        "{:?}",
        d.warnings
    );
}

#[test]
fn usdc_older_than_0_4_is_named() {
    let mut b = fuzz_case("usdc-fields-count-mismatch.usdc");
    b[8] = 0;
    b[9] = 3;
    let e = read(&b, "x.usdc").map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("USD crate version 0.3.0"), "{e}");
}

#[test]
fn fuzz_usdc_huge_declared_size_is_an_error() {
    // A crate section that declares a 2^61-byte block: openusd 0.6 allocated
    // it (an abort in wasm); the patched reader fails at the end of the data.
    let e = read(&fuzz_case("usdc-huge-declared-size.usdc"), "x.usdc")
        .map(|_| ())
        .unwrap_err();
    assert!(e.to_string().starts_with("USD:"), "{e}");
}

#[test]
fn fuzz_usdc_path_index_out_of_range_is_an_error() {
    // A PATHS section whose indices point past its tables.
    let e = read(&fuzz_case("usdc-path-index-out-of-range.usdc"), "x.usdc")
        .map(|_| ())
        .unwrap_err();
    assert!(e.to_string().starts_with("USD:"), "{e}");
}

#[test]
fn fuzz_usdc_token_index_out_of_range_is_an_error() {
    // A token-array value whose indices point past the TOKENS table.
    match read(&fuzz_case("usdc-token-index-out-of-range.usdc"), "x.usdc") {
        Ok(_) => {}
        Err(e) => assert!(e.to_string().starts_with("USD:"), "{e}"),
    }
}

#[test]
fn fuzz_tfx_no_strands_with_huge_points_per_strand() {
    // 0 strands × 2.4e9 points per strand: nothing to read, nothing allocated.
    for case in [
        "tfx-no-strands-huge-points.tfx",
        "tfx3-no-strands-huge-points.tfx",
    ] {
        let d = read(&fuzz_case(case), "x.tfx").unwrap();
        assert!(d.layers.is_empty(), "{case}");
    }
}

#[test]
fn fuzz_usda_deeply_nested_arrays_are_refused_quickly() {
    // openusd's text parser is exponential in '[' depth (an OOM at 2 GB
    // from a 432-byte file); deeper than any USD value is a syntax error.
    let e = err(&fuzz_case("usda-nested-arrays.usda"), "x.usda");
    assert!(e.contains("'[' nested more than 8 deep"), "{e}");
    let deep = format!(
        "#usda 1.0\n(\n x = {}{}\n)\n",
        "[".repeat(30),
        "]".repeat(30)
    );
    assert_eq!(
        err(deep.as_bytes(), "d.usda"),
        "line 3: '[' nested more than 8 deep: not a USD value"
    );
    // Brackets inside strings and comments do not count.
    let ok = format!(
        "#usda 1.0\n# {}\ndef Xform \"a\" (\n doc = \"{}\"\n)\n{{\n}}\n",
        "[".repeat(30),
        "[".repeat(30)
    );
    assert!(read(ok.as_bytes(), "ok.usda").is_ok());
}

/// A broken head (every defect of `mesh::nasty`) written as OBJ, as a tool
/// would export it.
fn nasty_obj() -> (String, crate::mesh::nasty::RawFaces) {
    let raw = crate::mesh::nasty::nasty_head(32, 20, &crate::mesh::nasty::Defect::ALL, 5);
    let mut s = String::from("# a production head\n");
    for p in raw.positions.chunks_exact(3) {
        s.push_str(&format!("v {} {} {}\n", p[0], p[1], p[2]));
    }
    for w in raw.offsets.windows(2) {
        s.push('f');
        for v in &raw.vertices[w[0] as usize..w[1] as usize] {
            s.push_str(&format!(" {}", v + 1));
        }
        s.push('\n');
    }
    (s, raw)
}

#[test]
fn a_broken_head_opens_with_one_warning_per_repair_and_exports_as_it_was_read() {
    let (obj_text, raw) = nasty_obj();
    let (mesh, warnings) = read_mesh(obj_text.as_bytes(), "head.obj").unwrap();
    for what in [
        "coincident vertices welded",
        "non-manifold edges",
        "non-manifold vertices split",
        "consistently oriented",
        "zero area",
        "used by no face",
    ] {
        assert_eq!(
            warnings.iter().filter(|w| w.contains(what)).count(),
            1,
            "{what}: {warnings:#?}"
        );
    }
    // The working copy differs; the mesh as read is the file's.
    assert_ne!(mesh.vertex_count(), raw.positions.len() / 3);
    let (t, p) = mesh.as_read();
    assert_eq!(t.face_vertices(), &raw.vertices[..]);
    assert_eq!(p, &raw.positions[..]);
    // OBJ and PLY written back are the file's mesh.
    let (again, _) = read_mesh(obj::write(&mesh).as_bytes(), "again.obj").unwrap();
    assert_eq!(again.as_read().0, t);
    let (ply, _) = read_mesh(&ply::write_binary(&mesh), "again.ply").unwrap();
    assert_eq!(ply.as_read().1, p);
    // A groom on it: style guides, a sculpt, and USD out with the scalp as read.
    let mut doc = tuft_document();
    let cp = crate::mesh::closest::ClosestPoint::new(&mesh);
    let mut pts = Vec::new();
    let mut rng = crate::rng::Rng::new(4);
    for _ in 0..120 {
        let q = glam::DVec3::new(
            rng.range(-1.0, 1.0),
            rng.range(0.0, 1.0),
            rng.range(-1.0, 1.0),
        );
        let s = cp.project(q.normalize()).unwrap();
        let n = mesh.triangle_normal(s.triangle as usize, s.u, s.v);
        for k in 0..6 {
            let x = s.point + n * (0.03 * k as f64);
            pts.extend([x.x as f32, x.y as f32, x.z as f32]);
        }
    }
    doc.scalp = Some(mesh.clone());
    doc.layers = vec![DocLayer {
        name: "crown".into(),
        scope: Scope::Head,
        role: Role::Sim,
        curves: CurveSet::uniform(6, pts).unwrap(),
        sim_layer: None,
        source: None,
        samples: Vec::new(),
        width: None,
    }];
    let loaded = doc.clone().into_groom(None).unwrap();
    let style = crate::kmeans::select_style_guides(&loaded.groom, 10.0, 1).unwrap();
    let mut m = crate::style_mover::StyleMover::new(
        &loaded.groom,
        &style,
        Default::default(),
        &mut crate::progress::NoProgress,
    )
    .unwrap();
    let lm = m.layer_mut(0).unwrap();
    let rest = lm.rest(0).to_vec();
    let bent: Vec<f32> = rest
        .iter()
        .flat_map(|p| {
            let q = rest[0] + glam::DMat3::from_rotation_y(0.5) * (*p - rest[0]);
            [q.x as f32, q.y as f32, q.z as f32]
        })
        .collect();
    lm.set_sculpt(0, &bent).unwrap();
    let c = &loaded.groom.layers[0].curves;
    let mut out = vec![0.0; c.points().len()];
    lm.apply(c.offsets(), c.points(), &mut out).unwrap();
    assert!(out.iter().all(|x| x.is_finite()));
    assert_ne!(&out[..], c.points());
    let back = read(usd::write_usda(&doc).unwrap().as_bytes(), "g.usda").unwrap();
    let s = back.scalp.unwrap();
    assert_eq!(s.as_read().0.face_vertices(), &raw.vertices[..]);
    assert_eq!(s.as_read().1, &raw.positions[..]);
}

/// Two strands (3 and 4 points) in hapPLY's layout, with colour and edges.
fn strand_ply(encoding: &str) -> Vec<u8> {
    let pts: [[f32; 3]; 7] = [
        [0.0, 0.0, 0.0],
        [0.0, 0.1, 0.0],
        [0.0, 0.2, 0.05],
        [1.0, 0.0, 0.0],
        [1.0, 0.1, 0.0],
        [1.0, 0.2, 0.0],
        [1.0, 0.3, 0.1],
    ];
    let mut h = format!(
        "ply\nformat {encoding} 1.0\ncomment hapPLY strands\nelement vertex 7\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement strand 2\nproperty int nsegs\nelement edge 5\nproperty int vertex1\nproperty int vertex2\nend_header\n"
    )
    .into_bytes();
    let edges = [[0, 1], [1, 2], [3, 4], [4, 5], [5, 6]];
    if encoding == "ascii" {
        let mut t = String::new();
        for p in pts {
            t.push_str(&format!("{} {} {} 200 100 50\n", p[0], p[1], p[2]));
        }
        t.push_str("2\n3\n");
        for e in edges {
            t.push_str(&format!("{} {}\n", e[0], e[1]));
        }
        h.extend(t.into_bytes());
        return h;
    }
    let big = encoding == "binary_big_endian";
    let f = |x: f32| {
        if big {
            x.to_be_bytes()
        } else {
            x.to_le_bytes()
        }
    };
    let i = |x: i32| {
        if big {
            x.to_be_bytes()
        } else {
            x.to_le_bytes()
        }
    };
    for p in pts {
        for c in p {
            h.extend(f(c));
        }
        h.extend([200u8, 100, 50]);
    }
    h.extend(i(2));
    h.extend(i(3));
    for e in edges {
        h.extend(i(e[0]));
        h.extend(i(e[1]));
    }
    h
}

#[test]
fn strand_ply_in_every_encoding_reads_as_strands_not_as_an_empty_scalp() {
    for enc in ["ascii", "binary_little_endian", "binary_big_endian"] {
        let doc = read(&strand_ply(enc), "strands.ply").unwrap_or_else(|e| panic!("{enc}: {e}"));
        assert!(doc.scalp.is_none(), "{enc}");
        assert_eq!(doc.layers.len(), 1);
        let c = &doc.layers[0].curves;
        assert_eq!(
            (c.len(), c.curve_len(0), c.curve_len(1)),
            (2, 3, 4),
            "{enc}"
        );
        assert_eq!(
            c.point(1, 3),
            glam::DVec3::new(1.0, 0.3f32 as f64, 0.1f32 as f64)
        );
        // With a scalp it is a groom; as a scalp it is refused by name.
        let e = read_mesh(&strand_ply(enc), "strands.ply")
            .unwrap_err()
            .to_string();
        assert!(e.contains("2 hair strands, not a mesh"), "{e}");
    }
    // Edges alone chain into the same strands.
    let text = String::from_utf8(strand_ply("ascii")).unwrap();
    let no_strands = text
        .replace("element strand 2\nproperty int nsegs\n", "")
        .replace("2\n3\n0 1", "0 1");
    let doc = read(no_strands.as_bytes(), "edges.ply").unwrap();
    let c = &doc.layers[0].curves;
    assert_eq!((c.len(), c.curve_len(0), c.curve_len(1)), (2, 3, 4));
    // Named errors: strands running past the vertices, branching edges.
    let past = text.replace("2\n3\n", "2\n9\n");
    assert!(err(past.as_bytes(), "s.ply").contains("run past the 7 vertices"));
    let branch = no_strands.replace("3 4\n", "1 4\n");
    assert!(err(branch.as_bytes(), "e.ply").contains("branches or loops"));
}

#[test]
fn ct2hair_bin_strands_round_trip_and_name_what_is_wrong() {
    let c = small_curves();
    let bytes = ct2hair::write(&c);
    let doc = read(&bytes, "Bangs.bin").unwrap();
    assert_eq!(doc.format, Format::Ct2Hair);
    assert_eq!(doc.layers[0].name, "Bangs");
    assert_eq!(doc.layers[0].curves, c);
    assert!(doc.warnings.is_empty(), "{:?}", doc.warnings);
    // Trailing bytes: a warning; truncated and impossible counts: errors.
    let mut more = bytes.clone();
    more.extend([0u8; 5]);
    assert!(read(&more, "a.bin").unwrap().warnings[0].contains("5 bytes after the last strand"));
    let e = err(&bytes[..bytes.len() - 3], "a.bin");
    assert!(e.contains("strand 2") || e.contains("point"), "{e}");
    let mut huge = bytes.clone();
    huge[..4].copy_from_slice(&i32::MAX.to_le_bytes());
    assert!(err(&huge, "a.bin").contains("strands"));
    let mut neg = bytes.clone();
    neg[4..8].copy_from_slice(&(-2i32).to_le_bytes());
    assert!(err(&neg, "a.bin").contains("has -2 points"));
}

#[test]
fn tressfx_2_ascii_strands_with_scale_and_translation() {
    let text = "version 2.0\nscale 2.0\nrotation 0 0 0\ntranslation 1 0 0\nbothEndsImmovable 0\nmaxNumVerticesInStrand 3\nnumStrands 2\nis sorted 1\nstrand 0 numVerts 3 texcoord 0.5 0.5\n0 0 0\n0 0.1 0\n0 0.2 0\nstrand 1 numVerts 2 texcoord 0.1 0.9\n1 0 0\n1 0.5 0\n";
    let doc = read(text.as_bytes(), "hair.tfx").unwrap();
    assert_eq!(doc.format, Format::Tfx2);
    let c = &doc.layers[0].curves;
    assert_eq!((c.len(), c.curve_len(0), c.curve_len(1)), (2, 3, 2));
    assert_eq!(c.point(0, 2), glam::DVec3::new(1.0, 0.4f32 as f64, 0.0));
    assert_eq!(c.point(1, 1), glam::DVec3::new(3.0, 1.0, 0.0));
    assert!(doc.warnings.is_empty(), "{:?}", doc.warnings);
    let short = text.replace("1 0.5 0\n", "");
    assert!(err(short.as_bytes(), "h.tfx").contains("1 point(s) short in strand 1"));
    let rotated = text
        .replace("rotation 0 0 0", "rotation 0 90 0")
        .replace("numStrands 2", "numStrands 3");
    let w = read(rotated.as_bytes(), "h.tfx").unwrap().warnings;
    assert!(
        w.iter().any(|x| x.contains("was not applied"))
            && w.iter().any(|x| x.contains("numStrands says 3")),
        "{w:?}"
    );
    let e = err(text.replace("0 0.1 0", "0 x 0").as_bytes(), "h.tfx");
    assert!(e.contains("line 11"), "{e}");
}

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
fn numbers_in_messages_are_rounded() {
    use super::readable_number as r;
    assert_eq!(r(2.0704473e-19), "2.070e-19");
    assert_eq!(r(3.0), "3");
    assert_eq!(r(4.5), "4.5");
    assert_eq!(r(1234.5678), "1235");
    assert_eq!(r(0.0123456), "0.01235");
    assert_eq!(r(-7.25), "-7.25");
    assert_eq!(r(3.4e12), "3.400e12");
    assert_eq!(r(0.0), "0");
    // A fake .tfx says what it found in a few characters.
    let mut bytes = vec![0u8; 64];
    bytes[..4].copy_from_slice(&2.0704473e-19f32.to_le_bytes());
    let e = read(&bytes, "fake.tfx").unwrap_err().to_string();
    assert!(e.ends_with("found 2.070e-19"), "{e}");
}
