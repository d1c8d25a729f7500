//! The Alembic layer on the Ogawa container (what AbcCoreOgawa stores):
//! the archive's time samplings and shared metadata, objects with their
//! children's headers, and compound, scalar and array properties with their
//! samples.
//!
//! Layout (Alembic 1.7+, read back from files the Alembic library wrote):
//! - root group: `[version, library version, top object, archive metadata,
//!   time samplings, indexed metadata]`;
//! - object group: `[properties compound, child objects…, child headers]`,
//!   the headers block ending in two 16-byte hashes;
//! - compound group: `[one child per property…, property headers]`;
//! - scalar property group: one data block per stored sample; array
//!   property group: a (data, dimensions) pair per stored sample. Every
//!   sample block starts with its 16-byte key.

use super::ogawa::{Node, Reader};
use crate::io::binary::Bytes;
use crate::io::ReadError;

/// Objects nested deeper than this are refused (real files nest a few dozen).
pub const MAX_DEPTH: usize = 256;
const KEY: usize = 16;
const ACYCLIC_PER_CYCLE: f64 = f64::MAX / 32.0;

/// Plain-old-data types, as Alembic numbers them.
pub mod pod {
    pub const BOOL: u8 = 0;
    pub const U8: u8 = 1;
    pub const I8: u8 = 2;
    pub const U16: u8 = 3;
    pub const I16: u8 = 4;
    pub const U32: u8 = 5;
    pub const I32: u8 = 6;
    pub const U64: u8 = 7;
    pub const I64: u8 = 8;
    pub const F16: u8 = 9;
    pub const F32: u8 = 10;
    pub const F64: u8 = 11;
    pub const STRING: u8 = 12;
    pub const WSTRING: u8 = 13;

    /// Bytes per value (strings: 0, they are NUL-separated).
    pub fn size(p: u8) -> usize {
        match p {
            BOOL | U8 | I8 => 1,
            U16 | I16 | F16 => 2,
            U32 | I32 | F32 => 4,
            U64 | I64 | F64 => 8,
            _ => 0,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct TimeSampling {
    /// Time between cycles (seconds); [`ACYCLIC_PER_CYCLE`] for acyclic.
    pub per_cycle: f64,
    /// The sample times of one cycle (acyclic: all of them).
    pub times: Vec<f64>,
}

impl TimeSampling {
    pub fn identity() -> Self {
        Self {
            per_cycle: 1.0,
            times: vec![0.0],
        }
    }
    pub fn is_acyclic(&self) -> bool {
        self.per_cycle >= ACYCLIC_PER_CYCLE * 0.5
    }
    /// Time of sample `i` in seconds.
    pub fn time(&self, i: u32) -> f64 {
        let n = self.times.len();
        if n == 0 {
            return i as f64;
        }
        if self.is_acyclic() {
            return self.times[(i as usize).min(n - 1)];
        }
        self.times[i as usize % n] + (i as usize / n) as f64 * self.per_cycle
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Compound,
    Scalar,
    Array,
}

#[derive(Clone, Debug)]
pub struct Prop {
    pub name: String,
    pub kind: Kind,
    pub pod: u8,
    pub extent: u8,
    /// Number of samples (Alembic's next sample index).
    pub samples: u32,
    first_changed: u32,
    last_changed: u32,
    pub time_sampling: u32,
    pub meta: String,
    pub node: Node,
}

impl Prop {
    /// Whether the samples change over time (more than one stored).
    pub fn is_animated(&self) -> bool {
        self.samples > 1 && self.last_changed > 0
    }
    /// The stored sample that sample `i` reads (repeats are stored once).
    fn stored(&self, i: u32) -> u32 {
        if self.first_changed == 0 && self.last_changed == 0 {
            0
        } else if i > self.last_changed {
            self.last_changed
        } else if i < self.first_changed {
            0
        } else {
            i
        }
    }
    /// Index of the sample nearest to time `t` under `ts`.
    pub fn sample_at(&self, ts: &TimeSampling, t: f64) -> u32 {
        if self.samples <= 1 {
            return 0;
        }
        let (mut lo, mut hi) = (0u32, self.samples - 1);
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if ts.time(mid) < t {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        if lo > 0 && (t - ts.time(lo - 1)).abs() <= (ts.time(lo) - t).abs() {
            lo - 1
        } else {
            lo
        }
    }
}

#[derive(Clone, Debug, Default)]
pub struct Compound {
    pub props: Vec<Prop>,
}

impl Compound {
    pub fn get(&self, name: &str) -> Option<&Prop> {
        self.props.iter().find(|p| p.name == name)
    }
}

#[derive(Clone, Debug)]
pub struct ObjectHeader {
    pub name: String,
    pub meta: String,
    pub node: Node,
}

pub struct Object {
    pub props: Compound,
    pub children: Vec<ObjectHeader>,
}

/// The value for `key` in Alembic metadata (`key=value;key=value`).
pub fn meta_value<'m>(meta: &'m str, key: &str) -> Option<&'m str> {
    meta.split(';')
        .filter_map(|kv| kv.split_once('='))
        .find(|(k, _)| *k == key)
        .map(|(_, v)| v)
}

pub struct Archive<'a> {
    og: Reader<'a>,
    meta: Vec<String>,
    pub time_samplings: Vec<TimeSampling>,
    top: Node,
}

impl<'a> Archive<'a> {
    pub fn open(bytes: &'a [u8]) -> Result<Self, ReadError> {
        let og = Reader::new(bytes)?;
        let root = og.children(og.root(), "Alembic archive")?;
        if root.len() < 5 {
            return Err(ReadError::Invalid {
                what: format!(
                    "Alembic archive: {} root entries (an AbcCoreOgawa archive has at least 5)",
                    root.len()
                ),
            });
        }
        let version = og.data(root[0], "Alembic archive version")?;
        if version.len() != 4 || version != [0, 0, 0, 0] {
            return Err(ReadError::Unsupported {
                what: "Alembic archive version (Tuft reads AbcCoreOgawa file version 0)".into(),
            });
        }
        let mut time_samplings = Vec::new();
        let ts = og.data(root[4], "Alembic time samplings")?;
        let mut b = Bytes::new(ts);
        while b.remaining() > 0 {
            let what = "Alembic time sampling";
            let _max_sample = b.u32(what)?;
            let per_cycle = b.f64(what)?;
            let n = b.u32(what)?;
            b.check_count(what, n as u64, 8)?;
            let mut times = Vec::with_capacity(n as usize);
            for _ in 0..n {
                times.push(b.f64(what)?);
            }
            if !per_cycle.is_finite() || times.iter().any(|t| !t.is_finite()) {
                return Err(ReadError::NonFinite {
                    what: "Alembic time sampling".into(),
                });
            }
            time_samplings.push(TimeSampling { per_cycle, times });
        }
        if time_samplings.is_empty() {
            time_samplings.push(TimeSampling::identity());
        }
        let mut meta = vec![String::new()];
        if let Some(&node) = root.get(5) {
            let m = og.data(node, "Alembic indexed metadata")?;
            let mut b = Bytes::new(m);
            while b.remaining() > 0 {
                let n = b.u8("Alembic indexed metadata")? as usize;
                let s = b.take(n, "Alembic indexed metadata")?;
                meta.push(String::from_utf8_lossy(s).into_owned());
            }
        }
        Ok(Self {
            og,
            meta,
            time_samplings,
            top: root[2],
        })
    }

    pub fn time_sampling(&self, i: u32) -> Result<&TimeSampling, ReadError> {
        self.time_samplings
            .get(i as usize)
            .ok_or_else(|| ReadError::Invalid {
                what: format!(
                    "Alembic property uses time sampling {i}, the archive has {}",
                    self.time_samplings.len()
                ),
            })
    }

    fn indexed_meta(&self, i: usize, what: &str) -> Result<String, ReadError> {
        self.meta.get(i).cloned().ok_or_else(|| ReadError::Invalid {
            what: format!(
                "{what}: metadata index {i}, the archive has {}",
                self.meta.len()
            ),
        })
    }

    pub fn top(&self) -> ObjectHeader {
        ObjectHeader {
            name: String::new(),
            meta: String::new(),
            node: self.top,
        }
    }

    pub fn object(&self, h: &ObjectHeader, path: &str) -> Result<Object, ReadError> {
        let kids = self.og.children(h.node, path)?;
        let props = match kids.first() {
            Some(&n @ Node::Group(_)) => self.compound(n, path)?,
            _ => Compound::default(),
        };
        let mut children = Vec::new();
        if kids.len() > 1 {
            if let Some(&last @ Node::Data(_)) = kids.last() {
                let data = self.og.data(last, path)?;
                let body = &data[..data.len().saturating_sub(32)];
                let mut b = Bytes::new(body);
                let what = "Alembic object headers";
                while b.remaining() > 0 {
                    let n = b.u32(what)?;
                    b.check_count(what, n as u64, 1)?;
                    let name = String::from_utf8_lossy(b.take(n as usize, what)?).into_owned();
                    let idx = b.u8(what)?;
                    let meta = if idx == 0xff {
                        let m = b.u32(what)?;
                        b.check_count(what, m as u64, 1)?;
                        String::from_utf8_lossy(b.take(m as usize, what)?).into_owned()
                    } else {
                        self.indexed_meta(idx as usize, &format!("{path}/{name}"))?
                    };
                    let node = *kids
                        .get(children.len() + 1)
                        .filter(|_| children.len() + 2 < kids.len())
                        .ok_or_else(|| ReadError::Invalid {
                            what: format!("{path}: more child headers than child objects"),
                        })?;
                    children.push(ObjectHeader { name, meta, node });
                }
            }
        }
        Ok(Object { props, children })
    }

    pub fn compound(&self, node: Node, path: &str) -> Result<Compound, ReadError> {
        let kids = self.og.children(node, path)?;
        let Some(&last @ Node::Data(_)) = kids.last() else {
            return Ok(Compound::default());
        };
        let data = self.og.data(last, path)?;
        let mut b = Bytes::new(data);
        let mut props = Vec::new();
        let what = "Alembic property headers";
        while b.remaining() > 0 {
            let info = b.u32(what)?;
            let hint = (info >> 2) & 3;
            let sized = |b: &mut Bytes| -> Result<u32, ReadError> {
                match hint {
                    0 => Ok(b.u8(what)? as u32),
                    1 => Ok(b.u16(what)? as u32),
                    2 => b.u32(what),
                    _ => Err(ReadError::Invalid {
                        what: format!("{path}: property header size hint 3"),
                    }),
                }
            };
            let kind = match info & 3 {
                0 => Kind::Compound,
                1 => Kind::Scalar,
                _ => Kind::Array,
            };
            let (mut pod_t, mut extent, mut samples, mut first, mut last, mut ts) =
                (0, 0, 0, 0, 0, 0);
            if kind != Kind::Compound {
                pod_t = ((info >> 4) & 0xf) as u8;
                if pod_t > pod::WSTRING {
                    return Err(ReadError::Invalid {
                        what: format!("{path}: property type {pod_t} is not an Alembic type"),
                    });
                }
                extent = ((info >> 12) & 0xff) as u8;
                samples = sized(&mut b)?;
                if info & 0x200 != 0 {
                    first = sized(&mut b)?;
                    last = sized(&mut b)?;
                } else if info & 0x800 != 0 {
                    (first, last) = (0, 0);
                } else {
                    first = 1;
                    last = samples.saturating_sub(1);
                }
                if info & 0x100 != 0 {
                    ts = sized(&mut b)?;
                }
            }
            let n = sized(&mut b)?;
            b.check_count(what, n as u64, 1)?;
            let name = String::from_utf8_lossy(b.take(n as usize, what)?).into_owned();
            let mi = ((info >> 20) & 0xff) as usize;
            let meta = if mi == 0xff {
                let m = sized(&mut b)?;
                b.check_count(what, m as u64, 1)?;
                String::from_utf8_lossy(b.take(m as usize, what)?).into_owned()
            } else {
                self.indexed_meta(mi, &format!("{path}/{name}"))?
            };
            let node = *kids
                .get(props.len())
                .filter(|_| props.len() + 1 < kids.len())
                .ok_or_else(|| ReadError::Invalid {
                    what: format!("{path}: more property headers than properties"),
                })?;
            props.push(Prop {
                name,
                kind,
                pod: pod_t,
                extent,
                samples,
                first_changed: first,
                last_changed: last,
                time_sampling: ts,
                meta,
                node,
            });
        }
        Ok(Compound { props })
    }

    /// The compound property `p` (a sub-compound of an object's properties).
    pub fn sub(&self, p: &Prop, path: &str) -> Result<Compound, ReadError> {
        if p.kind != Kind::Compound {
            return Err(ReadError::Invalid {
                what: format!("{path}/{}: expected a compound property", p.name),
            });
        }
        self.compound(p.node, &format!("{path}/{}", p.name))
    }

    /// The raw values of sample `i` of a scalar or array property (the key
    /// stripped), checked to hold whole values.
    pub fn sample(&self, p: &Prop, i: u32, path: &str) -> Result<&'a [u8], ReadError> {
        if p.samples == 0 && p.kind != Kind::Compound {
            return Ok(&[]);
        }
        let kids = self.blocks(p, path)?;
        self.block(
            p,
            &kids,
            p.stored(i.min(p.samples.saturating_sub(1))) as usize,
            path,
        )
    }

    /// Every stored sample of a property, in sample order (repeats at the
    /// end are not stored: sample `i` past the last is the last).
    pub fn stored(&self, p: &Prop, path: &str) -> Result<Vec<&'a [u8]>, ReadError> {
        if p.samples == 0 && p.kind != Kind::Compound {
            return Ok(Vec::new());
        }
        let kids = self.blocks(p, path)?;
        let n = if p.is_animated() {
            (p.last_changed as usize + 1).min(p.samples as usize)
        } else {
            1
        };
        (0..n).map(|k| self.block(p, &kids, k, path)).collect()
    }

    pub fn stored_floats(&self, p: &Prop, path: &str) -> Result<Vec<Vec<f32>>, ReadError> {
        self.stored(p, path)?
            .into_iter()
            .map(|raw| floats(raw, p, path))
            .collect()
    }

    pub fn stored_numbers(&self, p: &Prop, path: &str) -> Result<Vec<Vec<f64>>, ReadError> {
        self.stored(p, path)?
            .into_iter()
            .map(|raw| {
                decode(raw, p.pod).ok_or_else(|| ReadError::Invalid {
                    what: format!("{path}/{}: not a numeric property", p.name),
                })
            })
            .collect()
    }

    fn blocks(&self, p: &Prop, path: &str) -> Result<Vec<Node>, ReadError> {
        if p.kind == Kind::Compound {
            return Err(ReadError::Invalid {
                what: format!("{path}/{}: a compound property has no samples", p.name),
            });
        }
        self.og.children(p.node, &format!("{path}/{}", p.name))
    }

    fn block(&self, p: &Prop, kids: &[Node], k: usize, path: &str) -> Result<&'a [u8], ReadError> {
        let what = format!("{path}/{}", p.name);
        let idx = if p.kind == Kind::Array { 2 * k } else { k };
        let node = *kids.get(idx).ok_or_else(|| ReadError::Invalid {
            what: format!("{what}: sample {k} is not stored ({} blocks)", kids.len()),
        })?;
        let data = self.og.data(node, &what)?;
        if data.is_empty() {
            return Ok(data);
        }
        if data.len() < KEY {
            return Err(ReadError::Invalid {
                what: format!(
                    "{what}: sample {k} is {} bytes, shorter than its key",
                    data.len()
                ),
            });
        }
        let vals = &data[KEY..];
        let unit = pod::size(p.pod) * (p.extent.max(1) as usize);
        if unit > 0 && vals.len() % unit != 0 {
            return Err(ReadError::Invalid {
                what: format!(
                    "{what}: sample {k} has {} bytes, not a whole number of {unit}-byte values",
                    vals.len()
                ),
            });
        }
        Ok(vals)
    }

    /// Sample `i` as f64 values (any numeric type).
    pub fn numbers(&self, p: &Prop, i: u32, path: &str) -> Result<Vec<f64>, ReadError> {
        let raw = self.sample(p, i, path)?;
        decode(raw, p.pod).ok_or_else(|| ReadError::Invalid {
            what: format!("{path}/{}: not a numeric property", p.name),
        })
    }

    /// Sample `i` as f32 values, checked finite.
    pub fn floats(&self, p: &Prop, i: u32, path: &str) -> Result<Vec<f32>, ReadError> {
        floats(self.sample(p, i, path)?, p, path)
    }

    /// Sample `i` of a string property, its NUL-separated strings.
    pub fn strings(&self, p: &Prop, i: u32, path: &str) -> Result<Vec<String>, ReadError> {
        if p.pod != pod::STRING {
            return Err(ReadError::Invalid {
                what: format!("{path}/{}: not a string property", p.name),
            });
        }
        let raw = self.sample(p, i, path)?;
        Ok(raw
            .split(|&c| c == 0)
            .take(raw.iter().filter(|&&c| c == 0).count())
            .map(|s| String::from_utf8_lossy(s).into_owned())
            .collect())
    }
}

fn floats(raw: &[u8], p: &Prop, path: &str) -> Result<Vec<f32>, ReadError> {
    let out: Vec<f32> = match p.pod {
        pod::F32 => raw
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect(),
        _ => decode(raw, p.pod)
            .ok_or_else(|| ReadError::Invalid {
                what: format!("{path}/{}: not a numeric property", p.name),
            })?
            .into_iter()
            .map(|x| x as f32)
            .collect(),
    };
    if out.iter().any(|x| !x.is_finite()) {
        return Err(ReadError::NonFinite {
            what: format!("{path}/{}", p.name),
        });
    }
    Ok(out)
}

fn decode(raw: &[u8], p: u8) -> Option<Vec<f64>> {
    macro_rules! conv {
        ($t:ty, $n:expr) => {
            raw.chunks_exact($n)
                .map(|c| <$t>::from_le_bytes(c.try_into().unwrap_or([0; $n])) as f64)
                .collect()
        };
    }
    Some(match p {
        pod::BOOL | pod::U8 => raw.iter().map(|&b| b as f64).collect(),
        pod::I8 => raw.iter().map(|&b| b as i8 as f64).collect(),
        pod::U16 => conv!(u16, 2),
        pod::I16 => conv!(i16, 2),
        pod::U32 => conv!(u32, 4),
        pod::I32 => conv!(i32, 4),
        pod::U64 => conv!(u64, 8),
        pod::I64 => conv!(i64, 8),
        pod::F16 => raw
            .chunks_exact(2)
            .map(|c| half_to_f32(u16::from_le_bytes([c[0], c[1]])) as f64)
            .collect(),
        pod::F32 => conv!(f32, 4),
        pod::F64 => conv!(f64, 8),
        _ => return None,
    })
}

/// IEEE half to f32 (Alembic's float16 widths and colours).
fn half_to_f32(h: u16) -> f32 {
    let s = ((h >> 15) as u32) << 31;
    let e = ((h >> 10) & 0x1f) as u32;
    let m = (h & 0x3ff) as u32;
    let bits = match (e, m) {
        (0, 0) => s,
        (0, _) => {
            // subnormal: normalise
            let mut e = 127 - 15 + 1;
            let mut m = m;
            while m & 0x400 == 0 {
                m <<= 1;
                e -= 1;
            }
            s | (e << 23) | ((m & 0x3ff) << 13)
        }
        (0x1f, _) => s | 0x7f80_0000 | (m << 13),
        _ => s | ((e + 127 - 15) << 23) | (m << 13),
    };
    f32::from_bits(bits)
}
