//! Reading a legacy VTK file front to back: keyword tokens, and after them values that are
//! either ASCII tokens or big-endian binary, depending on the file.

use crate::vtk::scalar::{Scalar, Value};
use crate::IoError;

pub(super) struct Cursor<'a> {
    pub(super) bytes: &'a [u8],
    pub(super) pos: usize,
    pub(super) binary: bool,
}

impl<'a> Cursor<'a> {
    pub(super) fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, pos: 0, binary: false }
    }

    pub(super) fn err(&self, offset: usize, message: impl Into<String>) -> IoError {
        IoError::malformed(self.bytes, offset, message)
    }

    fn skip_space(&mut self) {
        let rest = &self.bytes[self.pos..];
        self.pos += rest.iter().position(|b| !b.is_ascii_whitespace()).unwrap_or(rest.len());
    }

    /// The next whitespace-separated token and its offset, or `None` at the end.
    pub(super) fn token(&mut self) -> Option<(&'a [u8], usize)> {
        self.skip_space();
        let start = self.pos;
        let rest = &self.bytes[start..];
        let len = rest.iter().position(u8::is_ascii_whitespace).unwrap_or(rest.len());
        if len == 0 {
            return None;
        }
        self.pos += len;
        Some((&rest[..len], start))
    }

    /// A required token as text; `what` names it for the error.
    pub(super) fn word(&mut self, what: &str) -> Result<(&'a str, usize), IoError> {
        match self.token() {
            Some((t, at)) => match std::str::from_utf8(t) {
                Ok(s) => Ok((s, at)),
                Err(_) => Err(self.err(at, format!("{what} is not text"))),
            },
            None => Err(self.err(self.pos, format!("file ends before {what}"))),
        }
    }

    /// A required non-negative integer token.
    pub(super) fn count(&mut self, what: &str) -> Result<u64, IoError> {
        let (s, at) = self.word(what)?;
        s.parse().map_err(|_| self.err(at, format!("{what}: `{}` is not a count", show(s))))
    }

    /// The rest of the current line, its newline consumed.
    pub(super) fn rest_of_line(&mut self) -> &'a [u8] {
        let rest = &self.bytes[self.pos..];
        let len = rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len());
        self.pos += (len + 1).min(rest.len());
        &rest[..len]
    }

    /// Ends a keyword line. Binary data starts just past its newline; ASCII values are
    /// tokens wherever they are.
    pub(super) fn end_line(&mut self) {
        if self.binary {
            self.rest_of_line();
        }
    }

    /// Whether the next keyword is `word`, without consuming anything: binary data may follow
    /// instead, and in a binary file it starts right at the cursor.
    pub(super) fn at_keyword(&self, word: &str) -> bool {
        let mut p = self.pos;
        if !self.binary {
            let rest = &self.bytes[p..];
            p += rest.iter().position(|b| !b.is_ascii_whitespace()).unwrap_or(rest.len());
        }
        let rest = &self.bytes[p..];
        rest.len() >= word.len()
            && rest[..word.len()].eq_ignore_ascii_case(word.as_bytes())
            && !matches!(rest.get(word.len()), Some(b) if !b.is_ascii_whitespace())
    }

    /// Checks that `count` values of `ty` can be in the rest of the file before anything is
    /// reserved for them. ASCII values take at least two bytes each (a digit and a
    /// separator); binary ones their size. `per` values make one record of `element`, which
    /// errors count in.
    pub(super) fn check_room(
        &self,
        count: u64,
        ty: Scalar,
        element: &str,
        per: u64,
    ) -> Result<usize, IoError> {
        let available = self.bytes.len() - self.pos;
        if self.binary {
            if ty.bytes_for(count) > available as u64 {
                let per = per.max(1);
                let (fits, offset) = if ty == Scalar::Bit {
                    let fits = available as u64 * 8 / per;
                    (fits, self.pos as u64 + fits * per / 8)
                } else {
                    let fits = available as u64 / (ty.size() as u64 * per);
                    (fits, self.pos as u64 + fits * per * ty.size() as u64)
                };
                return Err(IoError::Truncated {
                    element: element.to_owned(),
                    index: fits,
                    offset,
                });
            }
        } else if count.saturating_mul(2) > available as u64 + 1 {
            return Err(IoError::CountTooLarge {
                element: element.to_owned(),
                count: count / per.max(1),
                available_bytes: available as u64,
            });
        }
        usize::try_from(count).map_err(|_| IoError::CountTooLarge {
            element: element.to_owned(),
            count,
            available_bytes: available as u64,
        })
    }

    /// Reads up to `count` values of `ty`, calling `f(index, value, offset)` for each, and
    /// returns how many there were before the data ended (the caller names what was cut).
    pub(super) fn values<T: Value>(
        &mut self,
        count: u64,
        ty: Scalar,
        element: &str,
        mut f: impl FnMut(u64, T, usize) -> Result<(), IoError>,
    ) -> Result<u64, IoError> {
        if self.binary {
            if ty == Scalar::Bit {
                return self.bits(count, f);
            }
            let size = ty.size();
            let fit = ((self.bytes.len() - self.pos) / size) as u64;
            let n = count.min(fit);
            let block = &self.bytes[self.pos..self.pos + n as usize * size];
            for (i, b) in block.chunks_exact(size).enumerate() {
                f(i as u64, T::decode(b, ty, true), self.pos + i * size)?;
            }
            self.pos += block.len();
            return Ok(n);
        }
        for i in 0..count {
            let Some((t, at)) = self.token() else { return Ok(i) };
            let value = if ty == Scalar::Bit {
                match t {
                    b"0" => Some(T::bit(false)),
                    b"1" => Some(T::bit(true)),
                    _ => None,
                }
            } else {
                T::parse(t, ty)
            };
            let Some(v) = value else {
                let message =
                    format!("{element} value {i}: `{}` is not a {ty:?} number", show_bytes(t));
                return Err(self.err(at, message));
            };
            f(i, v, at)?;
        }
        Ok(count)
    }

    fn bits<T: Value>(
        &mut self,
        count: u64,
        mut f: impl FnMut(u64, T, usize) -> Result<(), IoError>,
    ) -> Result<u64, IoError> {
        let n = count.min((self.bytes.len() - self.pos) as u64 * 8);
        for i in 0..n {
            let at = self.pos + (i / 8) as usize;
            f(i, T::bit(self.bytes[at] & (0x80 >> (i % 8)) != 0), at)?;
        }
        self.pos += n.div_ceil(8) as usize;
        Ok(n)
    }

    /// Steps over `count` values of `ty` the caller does not keep.
    pub(super) fn skip(&mut self, count: u64, ty: Scalar, element: &str) -> Result<(), IoError> {
        self.check_room(count, ty, element, 1)?;
        if self.binary {
            self.pos += ty.bytes_for(count) as usize;
            return Ok(());
        }
        for i in 0..count {
            if self.token().is_none() {
                let message = format!("data ends inside {element}, after {i} of {count} values");
                return Err(self.err(self.pos, message));
            }
        }
        Ok(())
    }
}

/// A word for an error message, short even if it is huge garbage.
pub(super) fn show(s: &str) -> String {
    crate::text::show(s.as_bytes())
}

fn show_bytes(t: &[u8]) -> String {
    crate::text::show(t)
}
