//! A `<DataArray>`'s values, wherever and however they are stored: ASCII text, inline base64
//! (`format="binary"`) or in `<AppendedData>` (`format="appended"`, raw or base64), each
//! binary payload behind a byte-count header or, with `vtkZLibDataCompressor`, a block
//! table of zlib blocks.

use std::borrow::Cow;
use std::io::Read;
use std::ops::Range;

use super::base64::Base64;
use super::document::{Document, Element};
use crate::vtk::scalar::{Scalar, Value};
use crate::IoError;

/// Deflate cannot inflate more than 1032 bytes per compressed byte; a block table that
/// claims more is corrupt, and is refused before anything is reserved for it.
const ZLIB_RATIO: u64 = 1032;

/// How the file's binary payloads are laid out (attributes of `<VTKFile>`).
pub(super) struct Layout {
    pub(super) big: bool,
    /// Bytes per header word: 4 (`UInt32`) or 8 (`UInt64`).
    pub(super) word: usize,
    pub(super) zlib: bool,
    /// The appended data's range and whether it is base64 (else raw).
    pub(super) appended: Option<(Range<usize>, bool)>,
}

/// Which array of which piece, for errors.
#[derive(Clone, Copy)]
pub(super) struct Label<'l> {
    pub(super) name: &'l str,
    pub(super) piece: u64,
}

impl Layout {
    /// The values of the array `e`, which must hold exactly `count` of them.
    pub(super) fn values<T: Value>(
        &self,
        doc: &Document<'_>,
        e: &Element<'_>,
        count: u64,
        label: Label<'_>,
    ) -> Result<Vec<T>, IoError> {
        let bad = |at: usize, message: String| {
            let (name, piece) = (label.name, label.piece);
            IoError::malformed(
                doc.bytes,
                at,
                format!("data array `{name}` of piece {piece}: {message}"),
            )
        };
        let ty_name = e.attr("type").unwrap_or_default();
        let Some(ty) = Scalar::xml(ty_name) else {
            let message = format!("unknown type `{}`", crate::text::show(ty_name.as_bytes()));
            return Err(bad(e.offset, message));
        };
        if T::INTEGER && !ty.is_integer() {
            return Err(bad(e.offset, format!("{ty_name} values where integers are needed")));
        }
        match e.attr("format") {
            Some("ascii") => return ascii(doc, e, ty, count, &bad),
            Some("binary") => {}
            Some("appended") => {}
            other => {
                return Err(bad(
                    e.offset,
                    format!("format {other:?}, not ascii, binary or appended"),
                ))
            }
        }
        let mut source = self.source(doc, e, &bad)?;
        let start = source.offset();
        let truncated = || IoError::Truncated {
            element: format!("data array `{}` of piece", label.name),
            index: label.piece,
            offset: start as u64,
        };
        let expected = ty.bytes_for(count);
        let payload = if self.zlib {
            self.inflate(&mut source, expected, &bad, &truncated)?
        } else {
            let declared = self.word(&mut source, &truncated)?;
            if declared != expected {
                let message =
                    format!("holds {declared} bytes; {count} {ty:?} values take {expected}");
                return Err(bad(start, message));
            }
            source.take(declared)?.ok_or_else(truncated)?
        };
        let size = ty.size();
        Ok(payload.chunks_exact(size).map(|b| T::decode(b, ty, self.big)).collect())
    }

    /// Where the array's bytes come from.
    fn source<'a>(
        &self,
        doc: &Document<'a>,
        e: &Element<'a>,
        bad: &impl Fn(usize, String) -> IoError,
    ) -> Result<Source<'a>, IoError> {
        if e.attr("format") == Some("binary") {
            return Ok(Source::Base64(Base64::new(doc.bytes, e.text.clone())));
        }
        let Some((region, base64)) = &self.appended else {
            return Err(bad(e.offset, "format appended, but there is no AppendedData".into()));
        };
        let offset = e.attr("offset").and_then(|o| o.trim().parse::<u64>().ok());
        let Some(offset) = offset else {
            return Err(bad(e.offset, "appended without a valid offset".into()));
        };
        let Some(start) = usize::try_from(offset).ok().and_then(|o| region.start.checked_add(o))
        else {
            return Err(bad(e.offset, format!("offset {offset} is past the appended data")));
        };
        if start > region.end {
            return Err(bad(e.offset, format!("offset {offset} is past the appended data")));
        }
        Ok(if *base64 {
            Source::Base64(Base64::new(doc.bytes, std::iter::once(start..region.end).collect()))
        } else {
            Source::Raw { bytes: &doc.bytes[..region.end], pos: start }
        })
    }

    /// One header word (a byte count, a block count or size) in the file's byte order.
    fn word(
        &self,
        source: &mut Source<'_>,
        truncated: &impl Fn() -> IoError,
    ) -> Result<u64, IoError> {
        let b = source.take(self.word as u64)?.ok_or_else(truncated)?;
        Ok(match (self.word, self.big) {
            (4, false) => u64::from(u32::from_le_bytes(b[..4].try_into().unwrap())),
            (4, true) => u64::from(u32::from_be_bytes(b[..4].try_into().unwrap())),
            (_, false) => u64::from_le_bytes(b[..8].try_into().unwrap()),
            (_, true) => u64::from_be_bytes(b[..8].try_into().unwrap()),
        })
    }

    /// The block table (`blocks`, `block size`, `last block size`, each block's compressed
    /// size), then the zlib blocks, inflated and checked against the table block by block.
    fn inflate<'a>(
        &self,
        source: &mut Source<'a>,
        expected: u64,
        bad: &impl Fn(usize, String) -> IoError,
        truncated: &impl Fn() -> IoError,
    ) -> Result<Cow<'a, [u8]>, IoError> {
        let start = source.offset();
        let blocks = self.word(source, truncated)?;
        let block_size = self.word(source, truncated)?;
        let last = self.word(source, truncated)?;
        if blocks.saturating_mul(self.word as u64) > source.bound() {
            return Err(truncated());
        }
        let mut sizes = Vec::with_capacity(blocks as usize);
        for _ in 0..blocks {
            sizes.push(self.word(source, truncated)?);
        }
        // A last block of size 0 is a full one.
        let last = if last == 0 { block_size } else { last };
        let total = match blocks {
            0 => Some(0),
            n => (n - 1).checked_mul(block_size).and_then(|t| t.checked_add(last)),
        };
        if total != Some(expected) {
            let message = format!(
                "block table of {blocks} blocks of {block_size} (last {last}) bytes; \
                 the values take {expected}"
            );
            return Err(bad(start, message));
        }
        let mut out = Vec::new();
        for (i, &compressed) in sizes.iter().enumerate() {
            let size = if i as u64 + 1 == blocks { last } else { block_size };
            if size > compressed.saturating_mul(ZLIB_RATIO) {
                let message = format!("block {i} claims {size} bytes from {compressed} compressed");
                return Err(bad(start, message));
            }
            let at = source.offset();
            let block = source.take(compressed)?.ok_or_else(truncated)?;
            out.reserve(size as usize);
            let before = out.len();
            flate2::read::ZlibDecoder::new(&block[..])
                .take(size + 1)
                .read_to_end(&mut out)
                .map_err(|e| bad(at, format!("zlib block {i}: {e}")))?;
            if (out.len() - before) as u64 != size {
                let message =
                    format!("zlib block {i} inflates to {} bytes, not {size}", out.len() - before);
                return Err(bad(at, message));
            }
        }
        Ok(Cow::Owned(out))
    }
}

/// Binary bytes, borrowed from the file or decoded from base64.
enum Source<'a> {
    Raw { bytes: &'a [u8], pos: usize },
    Base64(Base64<'a>),
}

impl<'a> Source<'a> {
    fn offset(&self) -> usize {
        match self {
            Self::Raw { pos, .. } => *pos,
            Self::Base64(b) => b.offset(),
        }
    }

    /// The most bytes left.
    fn bound(&self) -> u64 {
        match self {
            Self::Raw { bytes, pos } => (bytes.len() - pos) as u64,
            Self::Base64(b) => b.bound(),
        }
    }

    /// The next `n` bytes; `None` if there are fewer.
    fn take(&mut self, n: u64) -> Result<Option<Cow<'a, [u8]>>, IoError> {
        let Ok(n) = usize::try_from(n) else { return Ok(None) };
        match self {
            Self::Raw { bytes, pos } => {
                let Some(b) = pos.checked_add(n).and_then(|end| bytes.get(*pos..end)) else {
                    return Ok(None);
                };
                *pos += n;
                Ok(Some(Cow::Borrowed(b)))
            }
            Self::Base64(b) => {
                let mut out = Vec::new();
                Ok(b.take(n, &mut out)?.then_some(Cow::Owned(out)))
            }
        }
    }
}

/// Whitespace-separated numbers in the element's own text.
fn ascii<T: Value>(
    doc: &Document<'_>,
    e: &Element<'_>,
    ty: Scalar,
    count: u64,
    bad: &impl Fn(usize, String) -> IoError,
) -> Result<Vec<T>, IoError> {
    let length: usize = e.text.iter().map(|r| r.len()).sum();
    if count.saturating_mul(2) > length as u64 + 1 {
        let message = format!("{count} values cannot fit in {length} bytes of text");
        return Err(bad(e.offset, message));
    }
    let mut values = Vec::with_capacity(count as usize);
    for r in &e.text {
        let text = &doc.bytes[r.clone()];
        let mut at = r.start;
        for token in text.split(u8::is_ascii_whitespace) {
            let here = at;
            at += token.len() + 1;
            if token.is_empty() {
                continue;
            }
            if values.len() as u64 == count {
                return Err(bad(here, format!("more than {count} values")));
            }
            let Some(v) = T::parse(token, ty) else {
                let message = format!("`{}` is not a {ty:?} number", crate::text::show(token));
                return Err(bad(here, message));
            };
            values.push(v);
        }
    }
    if (values.len() as u64) < count {
        return Err(bad(e.offset, format!("{} of {count} values", values.len())));
    }
    Ok(values)
}
