//! A NRRD header as text: the magic, then `field: value` lines and `key:=value` pairs up to
//! the blank line that ends it, each kept with its line number for errors.

use crate::read::lines;
use crate::VolumeError;

/// A field's or key's value and the line it is on.
#[derive(Clone, Debug)]
pub(super) struct Entry {
    pub value: String,
    pub line: u64,
}

/// The header's lines, sorted into fields and key-value pairs.
#[derive(Debug)]
pub(super) struct Header {
    /// Fields by canonical name (lower case, single spaces, `byteskip` as `byte skip`).
    fields: Vec<(String, Entry)>,
    /// `key:=value` pairs, the value unescaped.
    pub key_values: Vec<(String, Entry)>,
    /// Offset just past the blank line, or `None` when the header runs to the end of the
    /// file (a detached header may).
    pub data_start: Option<usize>,
    /// Lines read, the magic included.
    pub lines: u64,
}

/// A [`VolumeError::Header`] of a NRRD file.
pub(super) fn error(line: u64, message: impl Into<String>) -> VolumeError {
    VolumeError::Header { format: "NRRD", line, message: message.into() }
}

impl Header {
    /// The field `name` (canonical spelling), if given.
    pub fn get(&self, name: &str) -> Option<&Entry> {
        self.fields.iter().find(|(n, _)| n == name).map(|(_, e)| e)
    }
}

/// Splits the header of `bytes` into fields and pairs.
pub(super) fn parse(bytes: &[u8]) -> Result<Header, VolumeError> {
    let mut lines = lines(bytes);
    let magic = lines.next().map(|l| l.text.into_owned()).unwrap_or_default();
    let known = ["NRRD0001", "NRRD0002", "NRRD0003", "NRRD0004", "NRRD0005", "NRRD00.01"];
    if !known.contains(&magic.trim_end()) {
        let shown: String = magic.chars().take(20).collect();
        return Err(error(
            1,
            format!("`{shown}`: not a NRRD file (the first line must be NRRD0001 to NRRD0005)"),
        ));
    }
    let mut header =
        Header { fields: Vec::new(), key_values: Vec::new(), data_start: None, lines: 1 };
    for line in lines {
        header.lines = line.number;
        let text = line.text.trim_end();
        if text.is_empty() {
            header.data_start = Some(line.end);
            break;
        }
        if text.starts_with('#') {
            continue;
        }
        let Some(colon) = text.find(':') else {
            let shown: String = text.chars().take(40).collect();
            return Err(error(
                line.number,
                format!("`{shown}` is neither `field: value` nor `key:=value`"),
            ));
        };
        let (name, rest) = (&text[..colon], &text[colon + 1..]);
        if let Some(value) = rest.strip_prefix('=') {
            let entry = Entry { value: unescape(value), line: line.number };
            header.key_values.push((name.to_string(), entry));
            continue;
        }
        let name = canonical(name);
        if let Some(first) = header.get(&name) {
            return Err(error(
                line.number,
                format!("`{name}` given twice (first on line {})", first.line),
            ));
        }
        let entry = Entry { value: rest.trim().to_string(), line: line.number };
        header.fields.push((name, entry));
    }
    Ok(header)
}

/// Lower case with single spaces, and the spellings without a space made the same.
fn canonical(name: &str) -> String {
    let name = name.split_whitespace().collect::<Vec<_>>().join(" ").to_ascii_lowercase();
    match name.as_str() {
        "byteskip" => "byte skip".into(),
        "lineskip" => "line skip".into(),
        "datafile" => "data file".into(),
        "centerings" => "centers".into(),
        _ => name,
    }
}

/// Undoes the two escapes the format defines for values: `\n` and `\\`.
fn unescape(value: &str) -> String {
    let mut out = String::with_capacity(value.len());
    let mut chars = value.chars();
    while let Some(c) = chars.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        match chars.next() {
            Some('n') => out.push('\n'),
            Some('\\') => out.push('\\'),
            Some(other) => {
                out.push('\\');
                out.push(other);
            }
            None => out.push('\\'),
        }
    }
    out
}

/// The `(a,b,c)` vectors and `none`s of a `space directions` or `space origin` value.
pub(super) fn vectors(value: &str, line: u64) -> Result<Vec<Option<Vec<f64>>>, VolumeError> {
    let mut out = Vec::new();
    let mut rest = value.trim_start();
    while !rest.is_empty() {
        if let Some(r) = rest.strip_prefix("none") {
            out.push(None);
            rest = r.trim_start();
            continue;
        }
        let Some(inner) = rest.strip_prefix('(') else {
            return Err(error(line, format!("expected `(x,y,z)` or `none` at `{}`", shown(rest))));
        };
        let Some(close) = inner.find(')') else {
            return Err(error(line, format!("`({}` has no closing parenthesis", shown(inner))));
        };
        let numbers = inner[..close]
            .split(',')
            .map(|n| {
                n.trim()
                    .parse::<f64>()
                    .map_err(|_| error(line, format!("`{}` is not a number", shown(n.trim()))))
            })
            .collect::<Result<Vec<_>, _>>()?;
        out.push(Some(numbers));
        rest = inner[close + 1..].trim_start();
    }
    Ok(out)
}

/// The start of `s`, for an error message.
pub(super) fn shown(s: &str) -> String {
    s.chars().take(40).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_pairs_comments_and_the_blank_line() {
        let bytes =
            b"NRRD0004\n# a comment\ntype: short\nByteSkip: 3\nSegment0_Name:=a\\nb\r\n\nDATA";
        let h = parse(bytes).unwrap();
        assert_eq!(h.get("type").unwrap().value, "short");
        assert_eq!(h.get("byte skip").unwrap().line, 4);
        assert_eq!(h.key_values[0].0, "Segment0_Name");
        assert_eq!(h.key_values[0].1.value, "a\nb");
        assert_eq!(h.data_start, Some(bytes.len() - 4));
        let e = parse(b"NRRD0004\ntype: short\ntype: float\n\n").unwrap_err();
        assert!(matches!(e, VolumeError::Header { line: 3, .. }), "{e}");
        let e = parse(b"NRRD0004\ntype short\n").unwrap_err();
        assert!(matches!(e, VolumeError::Header { line: 2, .. }), "{e}");
        let e = parse(b"P5\n").unwrap_err();
        assert!(matches!(e, VolumeError::Header { line: 1, .. }), "{e}");
        assert_eq!(parse(b"NRRD0005\ntype: short").unwrap().data_start, None);
    }

    #[test]
    fn vectors_and_nones() {
        let v = vectors("none (1,0,0) ( 0 , 2.5,0)(0,0,-1e-3)", 7).unwrap();
        assert_eq!(
            v,
            [None, Some(vec![1., 0., 0.]), Some(vec![0., 2.5, 0.]), Some(vec![0., 0., -1e-3])]
        );
        assert!(matches!(vectors("(1,0", 7), Err(VolumeError::Header { line: 7, .. })));
        assert!(matches!(vectors("1,0,0", 7), Err(VolumeError::Header { line: 7, .. })));
        assert!(matches!(vectors("(1,x,0)", 7), Err(VolumeError::Header { line: 7, .. })));
    }
}
