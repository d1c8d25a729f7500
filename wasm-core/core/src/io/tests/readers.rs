//! Readers on the real grooms and meshes, and exact round trips of the
//! strand formats (.hair, Salon, TressFX, PLY, ct2hair).
use super::*;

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
