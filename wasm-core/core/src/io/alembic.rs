use super::{Document, ReadError};
pub fn read(_bytes: &[u8]) -> Result<Document, ReadError> {
    Err(ReadError::Unsupported { what: "Alembic (in progress)".into() })
}
