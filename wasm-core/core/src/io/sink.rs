//! An output that hands its bytes on in chunks as they are written, for
//! files too big to hold twice (a 2-million-hair `.usdc`): the JavaScript
//! side writes each chunk to disk at its offset. Seeking (the crate writer
//! goes back to fill in its header) flushes the chunk in progress and starts
//! the next one at the new position.

use std::io::{self, Seek, SeekFrom, Write};

/// Bytes gathered before a chunk is handed on.
pub const CHUNK: usize = 8 << 20;

pub struct ChunkSink<F: FnMut(u64, &[u8]) -> io::Result<()>> {
    emit: F,
    buf: Vec<u8>,
    /// File offset of `buf[0]`.
    start: u64,
    /// Bytes handed on so far (the file's length so far is the maximum end).
    end: u64,
}

impl<F: FnMut(u64, &[u8]) -> io::Result<()>> ChunkSink<F> {
    pub fn new(emit: F) -> Self {
        Self {
            emit,
            buf: Vec::with_capacity(CHUNK),
            start: 0,
            end: 0,
        }
    }

    fn pos(&self) -> u64 {
        self.start + self.buf.len() as u64
    }

    fn hand_on(&mut self) -> io::Result<()> {
        if !self.buf.is_empty() {
            (self.emit)(self.start, &self.buf)?;
            self.end = self.end.max(self.pos());
            self.start = self.pos();
            self.buf.clear();
        }
        Ok(())
    }

    /// Hands on what is left; returns the file's length.
    pub fn finish(mut self) -> io::Result<u64> {
        self.hand_on()?;
        Ok(self.end)
    }
}

impl<F: FnMut(u64, &[u8]) -> io::Result<()>> Write for ChunkSink<F> {
    fn write(&mut self, data: &[u8]) -> io::Result<usize> {
        self.buf.extend_from_slice(data);
        if self.buf.len() >= CHUNK {
            self.hand_on()?;
        }
        Ok(data.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        self.hand_on()
    }
}

impl<F: FnMut(u64, &[u8]) -> io::Result<()>> Seek for ChunkSink<F> {
    fn seek(&mut self, to: SeekFrom) -> io::Result<u64> {
        let here = self.pos();
        let target = match to {
            SeekFrom::Start(n) => Some(n),
            SeekFrom::Current(d) => here.checked_add_signed(d),
            SeekFrom::End(d) => self.end.max(here).checked_add_signed(d),
        }
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "seek before the start"))?;
        if target != here {
            self.hand_on()?;
            self.start = target;
        }
        Ok(target)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Writes, seeks back and overwrites, through the sink and into a plain
    /// buffer: the chunks laid at their offsets give the same bytes.
    #[test]
    fn chunks_at_their_offsets_rebuild_the_file() {
        let mut file: Vec<u8> = Vec::new();
        let mut chunks = 0;
        let mut reference = io::Cursor::new(Vec::new());
        {
            let mut sink = ChunkSink::new(|at: u64, b: &[u8]| {
                let at = at as usize;
                if file.len() < at + b.len() {
                    file.resize(at + b.len(), 0);
                }
                file[at..at + b.len()].copy_from_slice(b);
                chunks += 1;
                Ok(())
            });
            for out in [&mut sink as &mut dyn WriteSeek, &mut reference] {
                out.seek(SeekFrom::Start(16)).unwrap();
                for i in 0..3 * CHUNK / 1000 {
                    out.write_all(&[(i % 251) as u8; 1000]).unwrap();
                }
                let p = out.stream_position().unwrap();
                out.seek(SeekFrom::Start(0)).unwrap();
                out.write_all(b"header..........").unwrap();
                out.seek(SeekFrom::Start(p)).unwrap();
                out.write_all(b"tail").unwrap();
            }
            assert_eq!(sink.finish().unwrap(), reference.get_ref().len() as u64);
        }
        assert!(chunks >= 4);
        assert_eq!(file, reference.into_inner());
    }

    trait WriteSeek: Write + Seek {}
    impl<T: Write + Seek> WriteSeek for T {}
}
