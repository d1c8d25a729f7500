//! A bounds-checked little-endian cursor over a byte slice. Every read names
//! what it was reading, so a truncated file says which field ran out.

use super::ReadError;

pub struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Bytes<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Self { data, pos: 0 }
    }
    pub fn remaining(&self) -> usize {
        self.data.len() - self.pos
    }
    pub fn seek(&mut self, pos: usize, what: &str) -> Result<(), ReadError> {
        if pos > self.data.len() {
            return Err(ReadError::Truncated {
                what: what.to_string(),
                offset: pos,
                needed: 0,
                len: self.data.len(),
            });
        }
        self.pos = pos;
        Ok(())
    }
    pub fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], ReadError> {
        if n > self.remaining() {
            return Err(ReadError::Truncated {
                what: what.to_string(),
                offset: self.pos,
                needed: n,
                len: self.data.len(),
            });
        }
        let s = &self.data[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    pub fn u8(&mut self, what: &str) -> Result<u8, ReadError> {
        Ok(self.take(1, what)?[0])
    }
    pub fn u64(&mut self, what: &str) -> Result<u64, ReadError> {
        let b = self.take(8, what)?;
        Ok(u64::from_le_bytes([
            b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7],
        ]))
    }
    pub fn f64(&mut self, what: &str) -> Result<f64, ReadError> {
        Ok(f64::from_bits(self.u64(what)?))
    }
    pub fn u16(&mut self, what: &str) -> Result<u16, ReadError> {
        let b = self.take(2, what)?;
        Ok(u16::from_le_bytes([b[0], b[1]]))
    }
    pub fn u32(&mut self, what: &str) -> Result<u32, ReadError> {
        let b = self.take(4, what)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
    pub fn i32(&mut self, what: &str) -> Result<i32, ReadError> {
        Ok(self.u32(what)? as i32)
    }
    pub fn f32(&mut self, what: &str) -> Result<f32, ReadError> {
        Ok(f32::from_bits(self.u32(what)?))
    }
    /// `n` little-endian f32 values, checked for room before allocating.
    pub fn f32s(&mut self, n: usize, what: &str) -> Result<Vec<f32>, ReadError> {
        let bytes = n.checked_mul(4).ok_or_else(|| ReadError::CountTooLarge {
            what: what.to_string(),
            count: n as u64,
            available: self.remaining() as u64 / 4,
        })?;
        let b = self.take(bytes, what)?;
        Ok(b.chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect())
    }
    /// Fails early when a declared count of `unit`-byte items cannot fit in
    /// what is left of the file: no allocation is sized by an absurd header.
    pub fn check_count(&self, what: &str, count: u64, unit: u64) -> Result<(), ReadError> {
        let available = self.remaining() as u64 / unit.max(1);
        if count > available {
            return Err(ReadError::CountTooLarge {
                what: what.to_string(),
                count,
                available,
            });
        }
        Ok(())
    }
}
