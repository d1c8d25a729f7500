//! A broken head (every mesh defect at once) opens with one warning per repair.
use super::*;
use crate::curves::CurveSet;
use crate::groom::{Role, Scope};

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
    let style = crate::style_guides::select_style_guides(&loaded.groom, 10.0, 1).unwrap();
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
