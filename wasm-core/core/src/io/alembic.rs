//! Alembic `.abc`: recognised, not read.
//!
//! The one Rust reader of Ogawa Alembic files (`ogawa-rs` 0.4) asserts and
//! unwraps on unexpected structure and sizes its allocations from the
//! file's declared sizes, so a damaged file would abort the wasm core
//! instead of giving an error, and no Alembic writer is available here to
//! test a reader against. Tuft names the format and says how to convert.

use super::{Document, ReadError};

pub fn read(_bytes: &[u8]) -> Result<Document, ReadError> {
    Err(ReadError::Unsupported {
        what: "Alembic .abc files are recognised but not read; convert the curves to USD first \
               (for example with usdcat from a USD build with the Alembic plugin)"
            .into(),
    })
}
