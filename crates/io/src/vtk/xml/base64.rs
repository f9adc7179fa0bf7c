//! Base64 as VTK writes it, decoded on demand.
//!
//! VTK encodes an array's header and its data (or its compressed blocks) as separate base64
//! runs, each padded, one after the other: `AQAAAACAAAAIAAAA` `EAAAAA==eJzj...`. A padded
//! group here ends a run and the next group starts afresh, so the runs decode to their
//! bytes concatenated; general decoders (the `base64` crate's among them) reject padding
//! mid-stream, hence this one. Whitespace anywhere is skipped.

use std::ops::Range;

use crate::IoError;

/// A decoder over character data given as byte ranges of the file (an element's text
/// pieces, or the rest of the appended data).
pub(crate) struct Base64<'a> {
    bytes: &'a [u8],
    spans: Vec<Range<usize>>,
    /// The span being read, and the offset in the file of the next character.
    span: usize,
    pos: usize,
    /// Bytes of the last group not yet taken.
    group: [u8; 3],
    group_len: u8,
    group_next: u8,
}

fn sextet(c: u8) -> Option<u8> {
    Some(match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        b'/' => 63,
        _ => return None,
    })
}

impl<'a> Base64<'a> {
    pub(crate) fn new(bytes: &'a [u8], spans: Vec<Range<usize>>) -> Self {
        let pos = spans.first().map_or(0, |s| s.start);
        Self { bytes, spans, span: 0, pos, group: [0; 3], group_len: 0, group_next: 0 }
    }

    /// The offset of the next undecoded character (for errors).
    pub(crate) fn offset(&self) -> usize {
        self.pos
    }

    /// The most bytes the rest could decode to, for checking a count before reserving.
    pub(crate) fn bound(&self) -> u64 {
        let left: usize =
            self.spans.iter().skip(self.span).map(|s| s.end - s.start.max(self.pos)).sum();
        (left as u64 / 4 + 1) * 3 + u64::from(self.group_len - self.group_next)
    }

    /// The next character that is not whitespace, and its offset.
    fn next_char(&mut self) -> Option<(u8, usize)> {
        while let Some(span) = self.spans.get(self.span) {
            while self.pos < span.end {
                let (c, at) = (self.bytes[self.pos], self.pos);
                self.pos += 1;
                if !c.is_ascii_whitespace() {
                    return Some((c, at));
                }
            }
            self.span += 1;
            self.pos = self.spans.get(self.span).map_or(self.pos, |s| s.start);
        }
        None
    }

    /// Decodes the next group of up to four characters; false at the end of the text.
    fn fill(&mut self) -> Result<bool, IoError> {
        let mut bits = 0u32;
        let mut n = 0;
        while n < 4 {
            let Some((c, at)) = self.next_char() else { break };
            if c == b'=' {
                if n < 2 {
                    let message = format!("base64 padding after {n} characters of a group");
                    return Err(IoError::malformed(self.bytes, at, message));
                }
                // The run ends here; a second `=` may follow.
                let save = (self.span, self.pos);
                match self.next_char() {
                    Some((b'=', _)) => {}
                    _ => (self.span, self.pos) = save,
                }
                break;
            }
            let Some(v) = sextet(c) else {
                let message = format!("byte {c:#04x} is not base64");
                return Err(IoError::malformed(self.bytes, at, message));
            };
            bits = bits << 6 | u32::from(v);
            n += 1;
        }
        // Two characters make one byte, three two, four three; an unpadded tail counts too.
        if n < 2 {
            return Ok(false);
        }
        bits <<= 6 * (4 - n);
        self.group = [(bits >> 16) as u8, (bits >> 8) as u8, bits as u8];
        self.group_len = n as u8 - 1;
        self.group_next = 0;
        Ok(true)
    }

    /// Appends the next `n` bytes to `out`; false if the text ends first.
    pub(crate) fn take(&mut self, n: usize, out: &mut Vec<u8>) -> Result<bool, IoError> {
        if n as u64 > self.bound() {
            return Ok(false);
        }
        out.reserve(n);
        for _ in 0..n {
            if self.group_next == self.group_len && !self.fill()? {
                return Ok(false);
            }
            out.push(self.group[self.group_next as usize]);
            self.group_next += 1;
        }
        Ok(true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decode(text: &[u8]) -> Result<Vec<u8>, IoError> {
        let mut b = Base64::new(text, std::iter::once(0..text.len()).collect());
        let mut out = Vec::new();
        while b.take(1, &mut out)? {}
        Ok(out)
    }

    #[test]
    fn runs_padded_apart_concatenate() {
        assert_eq!(decode(b"TWFu").unwrap(), b"Man");
        assert_eq!(decode(b"TWE=").unwrap(), b"Ma");
        assert_eq!(decode(b"TQ==TWFu\n  TQ").unwrap(), b"MManM");
        assert_eq!(decode(b"").unwrap(), b"");
        assert!(matches!(decode(b"TW*u"), Err(IoError::Malformed { offset: 2, .. })));
        assert!(matches!(decode(b"T===").unwrap_err(), IoError::Malformed { .. }));
    }

    #[test]
    fn spans_join_and_bound_holds() {
        let text = b"TW<!-- -->Fu";
        let mut b = Base64::new(text, vec![0..2, 10..12]);
        assert!(b.bound() >= 3);
        let mut out = Vec::new();
        assert!(b.take(3, &mut out).unwrap());
        assert_eq!(out, b"Man");
        assert!(!b.take(1, &mut out).unwrap());
    }
}
