//! Whitespace-separated tokens with line numbers, shared by the text formats.

use crate::IoError;

/// Splits bytes into whitespace-separated tokens, tracking the line each one is on.
pub(crate) struct Tokens<'a> {
    bytes: &'a [u8],
    pos: usize,
    /// Line of the next unread byte.
    line: u64,
    /// Line of the token last returned.
    token_line: u64,
}

impl<'a> Tokens<'a> {
    /// Tokens of `bytes[start..]`, whose first byte is on line `first_line`.
    pub(crate) fn new(bytes: &'a [u8], start: usize, first_line: u64) -> Self {
        Self { bytes, pos: start, line: first_line, token_line: first_line }
    }

    /// The next token, or `None` at the end.
    #[allow(clippy::should_implement_trait)] // also needs line() and remaining() between calls
    pub(crate) fn next(&mut self) -> Option<&'a [u8]> {
        while let Some(&b) = self.bytes.get(self.pos) {
            if !b.is_ascii_whitespace() {
                break;
            }
            if b == b'\n' {
                self.line += 1;
            }
            self.pos += 1;
        }
        if self.pos >= self.bytes.len() {
            return None;
        }
        let start = self.pos;
        while self.bytes.get(self.pos).is_some_and(|b| !b.is_ascii_whitespace()) {
            self.pos += 1;
        }
        self.token_line = self.line;
        Some(&self.bytes[start..self.pos])
    }

    /// The line of the token last returned (or of the end, after `None`).
    pub(crate) fn line(&self) -> u64 {
        if self.pos >= self.bytes.len() {
            self.line
        } else {
            self.token_line
        }
    }

    /// Skips to the end of the current line.
    pub(crate) fn skip_line(&mut self) {
        let rest = &self.bytes[self.pos..];
        self.pos += rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len());
    }

    /// Bytes not yet consumed.
    pub(crate) fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }
}

/// Parses a coordinate; NaN and infinities parse and are rejected later with their index.
pub(crate) fn parse_f32(token: &[u8], line: u64, what: &str) -> Result<f32, IoError> {
    std::str::from_utf8(token)
        .ok()
        .and_then(|s| s.parse::<f32>().ok())
        .ok_or_else(|| IoError::parse(line, format!("{what}: `{}` is not a number", show(token))))
}

/// Parses an integer (indices, counts).
pub(crate) fn parse_i64(token: &[u8], line: u64, what: &str) -> Result<i64, IoError> {
    std::str::from_utf8(token)
        .ok()
        .and_then(|s| s.parse::<i64>().ok())
        .ok_or_else(|| IoError::parse(line, format!("{what}: `{}` is not an integer", show(token))))
}

/// The 1-based line holding byte `offset`: one more than the newlines before it.
pub(crate) fn line_at(bytes: &[u8], offset: usize) -> u64 {
    1 + bytes[..offset.min(bytes.len())].iter().filter(|&&b| b == b'\n').count() as u64
}

/// A token for an error message: lossy, and short even if the token is huge garbage.
pub(crate) fn show(token: &[u8]) -> String {
    let s = String::from_utf8_lossy(&token[..token.len().min(40)]).into_owned();
    if token.len() > 40 {
        s + "…"
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_track_lines() {
        let mut t = Tokens::new(b"a b\r\n\n  c\nd", 0, 1);
        assert_eq!((t.next(), t.line()), (Some(&b"a"[..]), 1));
        assert_eq!((t.next(), t.line()), (Some(&b"b"[..]), 1));
        assert_eq!((t.next(), t.line()), (Some(&b"c"[..]), 3));
        assert_eq!((t.next(), t.line()), (Some(&b"d"[..]), 4));
        assert_eq!(t.next(), None);
        assert_eq!(t.line(), 4);
    }

    #[test]
    fn numbers() {
        assert_eq!(parse_f32(b"-1.5e1", 1, "x").unwrap(), -15.0);
        assert!(parse_f32(b"nan", 1, "x").unwrap().is_nan());
        assert!(matches!(parse_f32(b"1,5", 7, "x"), Err(IoError::Parse { line: 7, .. })));
        assert_eq!(parse_i64(b"-3", 1, "i").unwrap(), -3);
        assert!(parse_i64(b"3.0", 1, "i").is_err());
    }
}
