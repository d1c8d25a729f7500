//! Readers on real files, round trips through Tuft's own writers, and one
//! named error per kind of bad input.

use super::*;
use crate::curves::CurveSet;
use crate::groom::{Role, Scope};

pub(super) fn fixture(path: &str) -> Vec<u8> {
    let p = format!(
        "{}/../../tests/fixtures/grooms/{path}",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read(&p).unwrap_or_else(|e| panic!("fixture {p}: {e}"))
}

pub(super) fn small_curves() -> CurveSet {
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

pub(super) fn grid_mesh(n: usize) -> crate::PolyMesh {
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

pub(super) fn uniform_curves(strands: usize, per: usize) -> CurveSet {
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

pub(super) fn tuft_document() -> Document {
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
        emotes: Vec::new(),
        shots: Vec::new(),
        notes: None,
        colors: Vec::new(),
    }
}

pub(super) fn assert_same(a: &Document, b: &Document) {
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

pub(super) fn err(bytes: &[u8], name: &str) -> String {
    read(bytes, name).map(|_| ()).unwrap_err().to_string()
}

pub(super) fn sintel() -> (Document, crate::PolyMesh) {
    let doc = read(&fixture("sintel/sintel_hair.tfx"), "sintel_hair.tfx").unwrap();
    let (scalp, _) = read_mesh(&fixture("sintel/sintel.obj"), "sintel.obj").unwrap();
    (doc, scalp)
}

pub(super) fn usd_fixture(name: &str) -> Vec<u8> {
    let p = format!(
        "{}/../../tests/fixtures/usd/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read(&p).unwrap_or_else(|e| panic!("fixture {p}: {e}"))
}

pub(super) fn post_options() -> crate::style_mover::MoverOptions {
    crate::style_mover::MoverOptions {
        mode: crate::style_mover::Mode::Post,
        ..Default::default()
    }
}

pub(super) fn fuzz_case(name: &str) -> Vec<u8> {
    let p = format!(
        "{}/../../tests/fixtures/fuzz/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read(&p).unwrap_or_else(|e| panic!("fixture {p}: {e}"))
}

mod bad_input;
mod broken_head;
mod emotes;
mod operations;
mod readers;
mod usd_files;
