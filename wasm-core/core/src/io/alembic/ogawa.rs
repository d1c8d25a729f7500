//! Ogawa, the container under Alembic `.abc` files: a tree of groups and
//! data blocks addressed by byte offsets.
//!
//! A file starts with 16 bytes: `Ogawa`, a frozen flag (`0xff` once the
//! writer finished), the version `0 1`, and the little-endian offset of the
//! root group. A group at offset `p` is a `u64` child count and that many
//! `u64` child offsets; the top bit marks a data child, offset 0 an empty
//! one. A data block is a `u64` size and its bytes.
//!
//! The reader trusts nothing: every offset and size is checked against the
//! file's length before it is used, a count is checked against the bytes
//! that could hold it before anything is allocated, and the number of group
//! entries read is capped (a group graph that refers back to itself, or
//! shares children to explode, fails with a named error instead of looping).

use crate::io::binary::Bytes;
use crate::io::ReadError;

pub const MAGIC: &[u8; 5] = b"Ogawa";
const DATA_BIT: u64 = 1 << 63;

/// A child of a group.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Node {
    /// A group at this offset (0: empty).
    Group(u64),
    /// A data block at this offset (0: empty).
    Data(u64),
}

impl Node {
    fn from_raw(raw: u64) -> Self {
        if raw & DATA_BIT != 0 {
            Node::Data(raw & !DATA_BIT)
        } else {
            Node::Group(raw)
        }
    }
    fn raw(self) -> u64 {
        match self {
            Node::Group(p) => p,
            Node::Data(p) => p | DATA_BIT,
        }
    }
}

pub struct Reader<'a> {
    bytes: &'a [u8],
    root: u64,
    /// Group entries still allowed (see the module docs).
    entries_left: std::cell::Cell<u64>,
}

impl<'a> Reader<'a> {
    pub fn new(bytes: &'a [u8]) -> Result<Self, ReadError> {
        if bytes.len() < 16 {
            return Err(ReadError::Truncated {
                what: "Ogawa header".into(),
                offset: 0,
                needed: 16,
                len: bytes.len(),
            });
        }
        if &bytes[..5] != MAGIC {
            return Err(ReadError::BadMagic {
                format: "Alembic",
                expected: "'Ogawa' (an HDF5 Alembic file must be converted to Ogawa first, e.g. with abcconvert -toOgawa)".into(),
                found: crate::io::magic_text(bytes),
            });
        }
        if bytes[5] != 0xff {
            return Err(ReadError::Invalid {
                what: "the Ogawa file was never finished by its writer (frozen flag is not set): \
                       the export was interrupted"
                    .into(),
            });
        }
        if bytes[6..8] != [0, 1] {
            return Err(ReadError::Unsupported {
                what: format!("Ogawa version {}.{} (Tuft reads 0.1)", bytes[6], bytes[7]),
            });
        }
        let mut b = Bytes::new(bytes);
        b.seek(8, "Ogawa root offset")?;
        let root = b.u64("Ogawa root offset")?;
        // A legitimate file reads each group entry once; allow generous sharing.
        let entries = 4 * (bytes.len() as u64 / 8) + 1024;
        Ok(Self {
            bytes,
            root,
            entries_left: std::cell::Cell::new(entries),
        })
    }

    pub fn root(&self) -> Node {
        Node::Group(self.root)
    }

    /// The children of a group node (`what` names it in errors).
    pub fn children(&self, node: Node, what: &str) -> Result<Vec<Node>, ReadError> {
        let Node::Group(pos) = node else {
            return Err(ReadError::Invalid {
                what: format!("{what}: expected a group, found a data block"),
            });
        };
        if pos == 0 {
            return Ok(Vec::new());
        }
        let mut b = Bytes::new(self.bytes);
        b.seek(usize::try_from(pos).unwrap_or(usize::MAX), what)?;
        let n = b.u64(what)?;
        b.check_count(what, n, 8)?;
        let left = self.entries_left.get();
        if n >= left {
            return Err(ReadError::Invalid {
                what: format!(
                    "{what}: the group graph refers to more entries than the file holds (shared or cyclic groups)"
                ),
            });
        }
        self.entries_left.set(left - n - 1);
        let mut out = Vec::with_capacity(n as usize);
        for _ in 0..n {
            out.push(Node::from_raw(b.u64(what)?));
        }
        Ok(out)
    }

    /// The bytes of a data node.
    pub fn data(&self, node: Node, what: &str) -> Result<&'a [u8], ReadError> {
        let Node::Data(pos) = node else {
            return Err(ReadError::Invalid {
                what: format!("{what}: expected a data block, found a group"),
            });
        };
        if pos == 0 {
            return Ok(&[]);
        }
        let mut b = Bytes::new(self.bytes);
        b.seek(usize::try_from(pos).unwrap_or(usize::MAX), what)?;
        let n = b.u64(what)?;
        b.check_count(what, n, 1)?;
        b.take(n as usize, what)
    }
}

/// Builds an Ogawa file in memory, children before their parents (as the
/// Alembic library writes them).
pub struct Writer {
    buf: Vec<u8>,
}

impl Default for Writer {
    fn default() -> Self {
        Self::new()
    }
}

impl Writer {
    pub fn new() -> Self {
        let mut buf = Vec::with_capacity(1 << 16);
        buf.extend_from_slice(MAGIC);
        // Frozen: the whole file is built before it is handed out.
        buf.extend_from_slice(&[0xff, 0, 1]);
        buf.extend_from_slice(&0u64.to_le_bytes());
        Self { buf }
    }

    /// A data block made of `parts` one after another.
    pub fn data(&mut self, parts: &[&[u8]]) -> Node {
        let size: usize = parts.iter().map(|p| p.len()).sum();
        if size == 0 {
            return Node::Data(0);
        }
        let pos = self.buf.len() as u64;
        self.buf.extend_from_slice(&(size as u64).to_le_bytes());
        for p in parts {
            self.buf.extend_from_slice(p);
        }
        Node::Data(pos)
    }

    pub fn group(&mut self, children: &[Node]) -> Node {
        if children.is_empty() {
            return Node::Group(0);
        }
        let pos = self.buf.len() as u64;
        self.buf
            .extend_from_slice(&(children.len() as u64).to_le_bytes());
        for c in children {
            self.buf.extend_from_slice(&c.raw().to_le_bytes());
        }
        Node::Group(pos)
    }

    pub fn finish(mut self, root: Node) -> Vec<u8> {
        self.buf[8..16].copy_from_slice(&root.raw().to_le_bytes());
        self.buf
    }
}
