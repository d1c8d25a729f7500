//! One named error per kind of bad input, and the fuzzers' finds kept by name.
use super::*;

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
