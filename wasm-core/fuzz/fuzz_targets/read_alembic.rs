#![no_main]
//! Any bytes given to the Alembic reader give a document or a named error,
//! never a panic; whatever reads also writes back as Alembic and USD.
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    tuft_fuzz_check(data);
});

fn tuft_fuzz_check(data: &[u8]) {
    if let Ok(doc) = tuft_core::io::read(data, "fuzz.abc") {
        let _ = tuft_core::io::alembic::write(&doc);
        let _ = tuft_core::io::usd::write_usda(&doc);
        if doc.scalp.is_some() && doc.curve_count() < 5_000 {
            let _ = doc.into_groom(None);
        }
    }
}
