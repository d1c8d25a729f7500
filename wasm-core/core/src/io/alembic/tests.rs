//! The Alembic reader on files the Alembic library wrote (PyAlembic, from
//! `tests/alembic/make_fixtures.py`), compared with what Alembic itself
//! computes for them (the `.json` beside each file: world-space points per
//! sample through Imath's transforms); the writer read back by the reader;
//! and damaged files that must fail with an error, never a panic.

use serde_json::Value;

use crate::groom::{Role, Scope};
use crate::io::{read, Document, Format};

fn fixture(name: &str) -> Vec<u8> {
    let p = format!(
        "{}/../../tests/fixtures/alembic/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read(&p).unwrap_or_else(|e| panic!("fixture {p}: {e}"))
}

fn expected(name: &str) -> Vec<Value> {
    let j = String::from_utf8(fixture(&name.replace(".abc", ".json"))).unwrap();
    serde_json::from_str::<Value>(&j)
        .unwrap()
        .as_array()
        .unwrap()
        .clone()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn assert_close(got: &[f32], want: &[f64], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (*g as f64 - w).abs() <= 1e-5 * (1.0 + w.abs()),
            "{what}[{i}]: {g} vs {w}"
        );
    }
}

fn layer<'d>(doc: &'d Document, name: &str) -> &'d crate::io::DocLayer {
    doc.layers
        .iter()
        .find(|l| l.name == name)
        .unwrap_or_else(|| panic!("no layer {name}"))
}

#[test]
fn reads_static_curves_in_world_space_as_alembic_computes_them() {
    let doc = read(&fixture("static.abc"), "static.abc").unwrap();
    assert_eq!(doc.format, Format::Alembic);
    assert!(doc.times.is_empty());
    for e in expected("static.abc") {
        let name = e["path"].as_str().unwrap().rsplit('/').next().unwrap();
        let l = layer(&doc, name);
        let counts: Vec<usize> = (0..l.curves.len()).map(|i| l.curves.curve_len(i)).collect();
        let want: Vec<usize> = e["counts"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_u64().unwrap() as usize)
            .collect();
        assert_eq!(counts, want, "{name}: counts");
        assert_close(l.curves.points(), &floats(&e["samples"][0]["points"]), name);
        assert_eq!(l.role, Role::Sim);
        let w = floats(&e["widths"]);
        let mut s = w.clone();
        s.sort_by(f64::total_cmp);
        assert!(
            (l.width.unwrap() as f64 - s[s.len() / 2]).abs() < 1e-7,
            "{name}: width"
        );
    }
    assert!(
        doc.warnings
            .iter()
            .any(|w| w.contains("brow_curves") && w.contains("cubic")),
        "{:?}",
        doc.warnings
    );
    // The scalp: the grid under the transformed head, turned counter-clockwise.
    let scalp = doc.scalp.as_ref().expect("scalp");
    assert_eq!(scalp.face_count(), 16);
    let g = doc.clone().into_groom(None).unwrap();
    assert_eq!(g.groom.layers.len(), 2);
    // Outward normals: the grid's face normal is the head's +y turned by
    // its 30 degree rotation about y, i.e. still +y.
    let n = scalp.vertex_normal(0);
    assert!(n.y > 0.99, "normal {n:?}");
}

#[test]
fn reads_time_samples_of_curves_and_transforms() {
    let doc = read(&fixture("animated.abc"), "animated.abc").unwrap();
    assert_eq!(doc.time_codes_per_second, Some(24.0));
    let want_t = [24.0, 25.0, 26.0];
    assert_eq!(doc.times.len(), 3);
    for (t, w) in doc.times.iter().zip(want_t) {
        assert!((t - w).abs() < 1e-9, "{:?}", doc.times);
    }
    for e in expected("animated.abc") {
        let name = e["path"].as_str().unwrap().rsplit('/').next().unwrap();
        let l = layer(&doc, name);
        let samples = e["samples"].as_array().unwrap();
        assert_close(l.curves.points(), &floats(&samples[0]["points"]), name);
        assert_eq!(l.samples.len(), 3, "{name}");
        for (k, s) in l.samples.iter().enumerate() {
            let want = &samples[k.min(samples.len() - 1)]["points"];
            assert_close(s, &floats(want), &format!("{name} frame {k}"));
        }
    }
}

#[test]
fn reads_strands_of_2_to_64_points() {
    let doc = read(&fixture("many.abc"), "many.abc").unwrap();
    let e = &expected("many.abc")[0];
    let l = layer(&doc, "groom");
    assert_eq!(l.curves.len(), e["counts"].as_array().unwrap().len());
    let most = e["counts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_u64().unwrap())
        .max()
        .unwrap();
    assert_eq!(l.curves.max_points() as u64, most);
    assert_close(
        l.curves.points(),
        &floats(&e["samples"][0]["points"]),
        "groom",
    );
}

#[test]
fn written_files_read_back_with_roles_scopes_sources_and_frames() {
    let mut doc = read(&fixture("animated.abc"), "animated.abc").unwrap();
    doc.layers[1].scope = Scope::Face;
    let abc = super::write(&doc).unwrap();
    let back = read(&abc, "back.abc").unwrap();
    assert_eq!(back.times, doc.times);
    assert_eq!(back.layers.len(), doc.layers.len());
    for (a, b) in doc.layers.iter().zip(&back.layers) {
        assert_eq!(
            (a.name.as_str(), a.scope, a.role),
            (b.name.as_str(), b.scope, b.role)
        );
        assert_eq!(a.curves, b.curves);
        assert_eq!(a.samples, b.samples);
    }
    // A groom with a scalp, style guides and render hairs.
    let g = read(&fixture("static.abc"), "static.abc")
        .unwrap()
        .into_groom(None)
        .unwrap();
    let styled = Document::from_groom(&g.groom, &[vec![0, 3], vec![1]], None).unwrap();
    let back = read(&super::write(&styled).unwrap(), "styled.abc").unwrap();
    let names: Vec<_> = back
        .layers
        .iter()
        .map(|l| (l.name.as_str(), l.role))
        .collect();
    assert_eq!(
        names,
        vec![
            ("hair", Role::Sim),
            ("hair_style", Role::Style),
            ("brow_curves", Role::Sim),
            ("brow_curves_style", Role::Style)
        ]
    );
    assert_eq!(back.layers[1].source, Some(vec![0, 3]));
    assert_eq!(back.layers[1].sim_layer.as_deref(), Some("hair"));
    let (t0, p0) = styled.scalp.as_ref().unwrap().as_read();
    let (t1, p1) = back.scalp.as_ref().unwrap().as_read();
    assert_eq!(p0, p1);
    assert_eq!(t0.face_count(), t1.face_count());
    for f in 0..t0.face_count() {
        assert_eq!(t0.face(f), t1.face(f));
    }
    let again = back.into_groom(None).unwrap();
    assert_eq!(again.style_guides, vec![vec![0, 3], vec![1]]);
}

#[test]
fn metres_are_written_as_centimetres() {
    let mut doc = read(&fixture("many.abc"), "many.abc").unwrap();
    doc.meters_per_unit = Some(1.0);
    let back = read(&super::write(&doc).unwrap(), "m.abc").unwrap();
    let (a, b) = (
        doc.layers[0].curves.points(),
        back.layers[0].curves.points(),
    );
    for (x, y) in a.iter().zip(b) {
        assert!((x * 100.0 - y).abs() <= 1e-4 * (1.0 + y.abs()));
    }
}

/// Every prefix and a spread of single-byte changes of real files: errors,
/// never a panic (the fuzz target `read_alembic` runs longer).
#[test]
fn damaged_files_fail_with_errors() {
    for name in ["static.abc", "animated.abc"] {
        let bytes = fixture(name);
        for n in (0..bytes.len()).step_by(7) {
            let _ = read(&bytes[..n], name);
        }
        for i in (0..bytes.len()).step_by(3) {
            for x in [0x00u8, 0xff, 0x80, 0x01] {
                let mut b = bytes.clone();
                b[i] ^= x | 1;
                let _ = read(&b, name);
            }
        }
    }
    let e = read(b"Ogawa\x00\x00\x01\0\0\0\0\0\0\0\0", "x.abc")
        .unwrap_err()
        .to_string();
    assert!(e.contains("never finished"), "{e}");
}

#[test]
fn curves_that_change_their_point_count_keep_their_first_sample() {
    let doc = read(&fixture("topology.abc"), "topology.abc").unwrap();
    let l = layer(&doc, "growing");
    assert_eq!(l.curves.len(), 3);
    assert!(l.samples.is_empty());
    assert!(
        doc.warnings
            .iter()
            .any(|w| w.contains("change their point count")),
        "{:?}",
        doc.warnings
    );
}
