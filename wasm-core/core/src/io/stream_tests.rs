//! Streamed output ([`ops::write_render_hairs`] through a [`ChunkSink`])
//! against the in-memory writers: the same bytes, for `.usda` and `.usdc`,
//! on a multi-layer demo groom; and a points failure surfaces as the error.

use std::io::Cursor;

use super::sink::ChunkSink;
use super::{ops, usd, Document, Format};
use crate::progress::NoProgress;

fn demo_doc() -> Document {
    let g = crate::demo::small(0.05);
    Document::from_groom(&g, &vec![Vec::new(); g.layers.len()], None).unwrap()
}

#[test]
fn streamed_render_hairs_equal_the_in_memory_file() {
    let doc = demo_doc();
    let whole = ops::render_hairs(doc.clone(), None, 5000, 3, &mut NoProgress).unwrap();
    let renders = whole
        .layers
        .iter()
        .filter(|l| l.role == crate::groom::Role::Render)
        .count();
    assert!(renders >= 3, "{renders} render layers");
    for (format, expect) in [
        (Format::Usdc, usd::write_usdc(&whole).unwrap()),
        (Format::Usda, usd::write_usda(&whole).unwrap().into_bytes()),
    ] {
        // Into memory, and through the chunked sink laid out at its offsets.
        let mut cur = Cursor::new(Vec::new());
        let r = ops::write_render_hairs(
            doc.clone(),
            None,
            5000,
            3,
            format,
            &mut cur,
            &mut NoProgress,
        )
        .unwrap();
        assert_eq!(r.layers, renders);
        assert_eq!(cur.into_inner(), expect, "{format:?}");
        let mut file = Vec::new();
        let mut sink = ChunkSink::new(|at: u64, b: &[u8]| {
            let at = at as usize;
            if file.len() < at + b.len() {
                file.resize(at + b.len(), 0);
            }
            file[at..at + b.len()].copy_from_slice(b);
            Ok(())
        });
        ops::write_render_hairs(
            doc.clone(),
            None,
            5000,
            3,
            format,
            &mut sink,
            &mut NoProgress,
        )
        .unwrap();
        assert_eq!(sink.finish().unwrap() as usize, expect.len());
        assert_eq!(file, expect, "{format:?} through the sink");
    }
}

#[test]
fn streaming_only_writes_usda_and_usdc_and_passes_errors_on() {
    let doc = demo_doc();
    let mut cur = Cursor::new(Vec::new());
    let e = ops::write_render_hairs(
        doc.clone(),
        None,
        100,
        1,
        Format::Usdz,
        &mut cur,
        &mut NoProgress,
    )
    .unwrap_err();
    assert!(e.to_string().contains("streams .usda and .usdc"), "{e}");
    // A sink that fails: the error names the sink's failure.
    let mut sink = ChunkSink::new(|_, _| Err(std::io::Error::other("disk full")));
    let e = ops::write_render_hairs(
        doc,
        None,
        20_000,
        1,
        Format::Usdc,
        &mut sink,
        &mut NoProgress,
    )
    .map(|_| ())
    .and_then(|_| {
        sink.finish()
            .map(|_| ())
            .map_err(|e| super::ReadError::Invalid {
                what: e.to_string(),
            })
    })
    .unwrap_err();
    assert!(e.to_string().contains("disk full"), "{e}");
}

/// Point arrays past the text writer's slice size (65,536 points) read back
/// exactly as written.
#[test]
fn big_point_arrays_stream_as_text_that_reads_back() {
    let doc = demo_doc();
    let whole = ops::render_hairs(doc.clone(), None, 40_000, 2, &mut NoProgress).unwrap();
    let biggest = whole
        .layers
        .iter()
        .map(|l| l.curves.point_count())
        .max()
        .unwrap();
    assert!(biggest > 1 << 16, "{biggest}");
    let mut cur = Cursor::new(Vec::new());
    ops::write_render_hairs(
        doc,
        None,
        40_000,
        2,
        Format::Usda,
        &mut cur,
        &mut NoProgress,
    )
    .unwrap();
    let back = super::read(&cur.into_inner(), "big.usda").unwrap();
    assert_eq!(back.layers.len(), whole.layers.len());
    for a in &whole.layers {
        let b = back
            .layers
            .iter()
            .find(|b| b.name == a.name)
            .expect("layer read back");
        assert!(a.curves == b.curves, "{}: points differ", a.name);
    }
}
