//! The repair on every defect of a production head, alone and all together.
use super::*;
use crate::mesh::nasty::{nasty_head, Defect, RawFaces};
use crate::mesh::PolyMesh;

fn repaired(r: &RawFaces) -> (PolyMesh, RepairReport) {
    PolyMesh::repaired(r.offsets.clone(), r.vertices.clone(), r.positions.clone())
        .unwrap_or_else(|e| panic!("refused: {e}"))
}

/// Area of every file face that is usable (3+ distinct corners, no repeats, not degenerate).
fn usable_area(r: &RawFaces) -> (f64, usize) {
    let pos = |v: u32| {
        let i = 3 * v as usize;
        DVec3::new(
            r.positions[i] as f64,
            r.positions[i + 1] as f64,
            r.positions[i + 2] as f64,
        )
    };
    let mut area = 0.0;
    let mut n = 0;
    for w in r.offsets.windows(2) {
        let mut face: Vec<u32> = Vec::new();
        for &v in &r.vertices[w[0] as usize..w[1] as usize] {
            // Weld by position, as the repair does.
            let p = pos(v);
            let rep = (0..r.positions.len() as u32 / 3)
                .find(|&u| pos(u) == p)
                .unwrap_or(v);
            if face.last() != Some(&rep) {
                face.push(rep);
            }
        }
        while face.len() > 1 && face.first() == face.last() {
            face.pop();
        }
        if face.len() < 3 || (1..face.len()).any(|i| face[..i].contains(&face[i])) {
            continue;
        }
        let (a, per) = polygon_area(&face, pos);
        if is_degenerate(a, per, ZERO_AREA_SLACK) {
            continue;
        }
        area += a.length();
        n += 1;
    }
    (area, n)
}

/// What must hold for every repaired mesh: it is a valid PolyMesh (an
/// oriented 2-manifold with boundary: PolyMesh::new checks), every working
/// vertex sits where its file vertex is, the usable faces are all kept with
/// their area, and every kind of fix has one warning.
fn check(r: &RawFaces, name: &str) -> (PolyMesh, RepairReport) {
    let (m, report) = repaired(r);
    let src = m.source();
    for v in 0..m.vertex_count() as u32 {
        let s = src.map_or(v, |s| s.vertex_source[v as usize]);
        let i = 3 * s as usize;
        assert_eq!(
            &m.positions()[3 * v as usize..3 * v as usize + 3],
            &r.positions[i..i + 3],
            "{name}: working vertex {v} moved"
        );
    }
    let (area, faces) = usable_area(r);
    assert_eq!(m.face_count(), faces, "{name}: usable faces kept");
    assert!(
        (m.total_area() - area).abs() < 1e-9 * area,
        "{name}: area {} vs {area}",
        m.total_area()
    );
    // Fan or ear triangles cover each face with its own area, facing its way.
    for t in 0..m.triangles().len() {
        let [a, b, c] = m.triangles()[t];
        let n = (m.position(b) - m.position(a)).cross(m.position(c) - m.position(a));
        let f = m.triangle_face(t) as usize;
        assert!(
            n.dot(m.face_vector_area(f)) > -1e-12,
            "{name}: triangle {t} of face {f} faces away from it"
        );
    }
    let w = report.warnings();
    let kinds = report.kinds().iter().filter(|k| k.0.count > 0).count();
    assert_eq!(w.len(), kinds, "{name}: one warning per kind: {w:?}");
    if let Some(s) = src {
        assert_eq!(
            s.positions, r.positions,
            "{name}: the file's mesh is kept as read"
        );
        assert_eq!(s.topology.face_vertices(), &r.vertices[..]);
    }
    (m, report)
}

/// Outward: every face of the head (unit sphere, centred at 0) faces away from the centre.
fn head_outward(m: &PolyMesh) -> bool {
    (0..m.face_count()).all(|f| {
        let face = m.topology().face(f);
        let c = face.iter().map(|&v| m.position(v)).sum::<DVec3>() / face.len() as f64;
        c.length() > 1.05 || c.length() < 0.9 || m.face_vector_area(f).dot(c) > 0.0
    })
}

#[test]
fn a_clean_head_is_left_exactly_as_it_is() {
    let r = nasty_head(24, 16, &[], 1);
    let (m, report) = check(&r, "clean");
    assert!(report.is_clean());
    assert!(m.source().is_none());
    assert_eq!(m.topology().face_vertices(), &r.vertices[..]);
    assert!(report.warnings().is_empty());
}

#[test]
fn each_defect_alone_is_repaired_and_reported() {
    for d in Defect::ALL {
        let r = nasty_head(24, 16, &[d], 7);
        let name = format!("{d:?}");
        let (m, rep) = check(&r, &name);
        let w = rep.warnings().join("\n");
        match d {
            Defect::SplitSeam => {
                assert!(rep.welded.count >= 10, "{w}");
                // Welded back into one closed surface: one component, no boundary.
                assert_eq!(m.face_components().1, 1);
            }
            Defect::Unreferenced => assert_eq!(rep.unreferenced.count, 7, "{w}"),
            Defect::Fin => {
                assert_eq!(rep.non_manifold_edges.count, 1, "{w}");
                assert!(w.contains("non-manifold edges"), "{w}");
            }
            Defect::Bowtie => assert_eq!(rep.split_vertices.count, 1, "{w}"),
            Defect::FlippedFaces => {
                assert!(rep.flipped_faces.count > 10, "{w}");
                assert!(head_outward(&m), "{name}: head faces outwards");
            }
            Defect::FlippedShell => {
                // A consistently wound shell is left as the file has it.
                assert_eq!(rep.flipped_faces.count, 0, "{w}");
                assert_eq!(m.face_components().1, 2);
            }
            Defect::ZeroArea => assert!(rep.zero_area.count + rep.small_faces.count >= 2, "{w}"),
            Defect::Hole => assert!(rep.is_clean(), "a hole needs no repair: {w}"),
            Defect::TJunction => assert!(rep.is_clean(), "a T-junction is kept as a crack: {w}"),
            Defect::ConcaveNgons => {
                assert!(rep.is_clean(), "{w}");
                assert!(m.face_degree_counts().ngons >= 2);
            }
            Defect::RepeatedCorner => {
                assert_eq!(rep.repeated_corners.count, 1, "{w}");
                assert_eq!(
                    rep.small_faces.count, 0,
                    "a collapsed edge is merged, not dropped"
                );
            }
            Defect::InvertedHead => {
                // Consistent, so the file's winding is kept.
                assert!(rep.is_clean(), "{w}");
            }
        }
    }
}

#[test]
fn every_defect_together_on_one_head() {
    for seed in 0..4 {
        let r = nasty_head(32, 20, &Defect::ALL, seed);
        let (m, rep) = check(&r, &format!("all, seed {seed}"));
        assert!(rep.welded.count > 0 && rep.non_manifold_edges.count > 0);
        assert!(rep.split_vertices.count > 0 && rep.unreferenced.count > 0);
        assert!(rep.zero_area.count + rep.small_faces.count > 0);
        assert!(m.face_components().1 >= 3, "head, eyeball, 10-gon cap");
    }
    // Flipped faces on an inverted head: the head is made consistent, facing outwards.
    let r = nasty_head(24, 16, &[Defect::InvertedHead, Defect::FlippedFaces], 3);
    let (m, rep) = check(&r, "inverted + flipped");
    assert!(rep.flipped_faces.count > 0);
    assert!(head_outward(&m));
}

#[test]
fn fins_and_flaps_of_every_shape_around_one_edge() {
    // 3, 4 and 5 triangles on one edge, wound either way: always repaired.
    for k in 3..=5usize {
        for mask in 0..(1u32 << k) {
            let mut p = vec![0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0];
            let mut verts = Vec::new();
            let mut offsets = vec![0u32];
            for i in 0..k {
                let a = i as f32 * std::f32::consts::TAU / k as f32;
                p.extend([0.5, a.cos(), a.sin()]);
                let t = (2 + i) as u32;
                if mask & (1 << i) != 0 {
                    verts.extend([0, 1, t]);
                } else {
                    verts.extend([1, 0, t]);
                }
                offsets.push(verts.len() as u32);
            }
            let (m, rep) = PolyMesh::repaired(offsets, verts, p).expect("repaired");
            assert_eq!(m.face_count(), k);
            assert_eq!(rep.non_manifold_edges.count, 1);
        }
    }
}

#[test]
fn a_mobius_strip_is_cut_where_it_cannot_be_oriented() {
    // 12 quads round a Möbius band.
    let n = 12;
    let mut p = Vec::new();
    for i in 0..n {
        let t = i as f64 / n as f64 * std::f64::consts::TAU;
        for s in [-0.2, 0.2] {
            let w = s * (t / 2.0).cos();
            let r = 1.0 + w;
            p.extend([
                (r * t.cos()) as f32,
                (r * t.sin()) as f32,
                (s * (t / 2.0).sin()) as f32,
            ]);
        }
    }
    let mut verts = Vec::new();
    let mut offsets = vec![0u32];
    for i in 0..n {
        let (a0, a1) = (2 * i as u32, 2 * i as u32 + 1);
        let (b0, b1) = if i + 1 < n {
            (2 * (i + 1) as u32, 2 * (i + 1) as u32 + 1)
        } else {
            (1, 0) // the half twist
        };
        verts.extend([a0, b0, b1, a1]);
        offsets.push(verts.len() as u32);
    }
    let (m, rep) = PolyMesh::repaired(offsets, verts, p).expect("repaired");
    assert_eq!(m.face_count(), n);
    assert!(
        rep.orientation_cuts.count + rep.detached_faces.count >= 1,
        "{:?}",
        rep.warnings()
    );
}

#[test]
fn what_no_repair_can_fix_is_an_error_that_names_it() {
    let r = nasty_head(8, 6, &[], 1);
    let mut bad = r.positions.clone();
    bad[5] = f32::NAN;
    assert_eq!(
        PolyMesh::repaired(r.offsets.clone(), r.vertices.clone(), bad).unwrap_err(),
        MeshError::NonFiniteVertex { vertex: 1 }
    );
    let mut bad = r.vertices.clone();
    bad[3] = 10_000;
    assert!(matches!(
        PolyMesh::repaired(r.offsets.clone(), bad, r.positions.clone()).unwrap_err(),
        MeshError::IndexOutOfRange { index: 10_000, .. }
    ));
    // Only unusable faces: nothing to work on.
    assert_eq!(
        PolyMesh::repaired(vec![0, 3], vec![0, 0, 0], r.positions.clone()).unwrap_err(),
        MeshError::Empty
    );
}

#[test]
fn a_pose_in_the_files_vertex_order_is_carried_to_the_working_copy() {
    let r = nasty_head(
        16,
        10,
        &[Defect::SplitSeam, Defect::Unreferenced, Defect::Bowtie],
        2,
    );
    let (m, _) = repaired(&r);
    let shifted: Vec<f32> = r
        .positions
        .iter()
        .enumerate()
        .map(|(i, x)| if i % 3 == 1 { x + 1.0 } else { *x })
        .collect();
    let posed = m.posed(&shifted).expect("posed");
    for v in 0..m.vertex_count() {
        let (a, b) = (
            &posed.positions()[3 * v..3 * v + 3],
            &m.positions()[3 * v..3 * v + 3],
        );
        assert_eq!([a[0], a[1], a[2]], [b[0], b[1] + 1.0, b[2]]);
    }
    assert_eq!(
        posed.as_read().1,
        &r.positions[..],
        "the file's mesh stays the rest one"
    );
    assert!(matches!(
        m.posed(&shifted[3..]).unwrap_err(),
        MeshError::PositionCount { .. }
    ));
}
