//! Just enough XML for VTK files: elements with attributes (in any order, either quote,
//! entities decoded), self-closing tags, comments, processing instructions, `DOCTYPE` and
//! CDATA; each element's own character data as byte ranges. `<AppendedData>` is special:
//! after its `_` come raw bytes that are not XML, up to the last `</AppendedData>`.
//!
//! Elements are kept flat, each with its children's indices, so nesting costs no recursion.
//! Written here rather than taken from an XML crate (quick-xml): appended raw data is not
//! XML, which a conforming parser rejects, and VTK files use nothing XML has beyond this.

use std::ops::Range;

use crate::IoError;

/// A parsed document: the root is `elements[0]`.
pub(crate) struct Document<'a> {
    pub(crate) bytes: &'a [u8],
    pub(crate) elements: Vec<Element<'a>>,
    /// The bytes of `<AppendedData>`, from just past its `_` to its closing tag.
    pub(crate) appended: Option<Range<usize>>,
}

pub(crate) struct Element<'a> {
    pub(crate) name: &'a str,
    /// Offset of the `<` of its start tag.
    pub(crate) offset: usize,
    attributes: Vec<(&'a str, String)>,
    children: Vec<usize>,
    /// Its own character data (not its children's), piece by piece.
    pub(crate) text: Vec<Range<usize>>,
}

impl<'a> Element<'a> {
    pub(crate) fn attr(&self, name: &str) -> Option<&str> {
        self.attributes.iter().find(|(n, _)| *n == name).map(|(_, v)| v.as_str())
    }
}

impl<'a> Document<'a> {
    pub(crate) fn root(&self) -> &Element<'a> {
        &self.elements[0]
    }

    /// The children of `e` named `name`, in document order.
    pub(crate) fn children<'d>(
        &'d self,
        e: &'d Element<'a>,
        name: &'d str,
    ) -> impl Iterator<Item = &'d Element<'a>> + 'd {
        e.children.iter().map(|&i| &self.elements[i]).filter(move |c| c.name == name)
    }

    /// The first child of `e` named `name`.
    pub(crate) fn child<'d>(
        &'d self,
        e: &'d Element<'a>,
        name: &'d str,
    ) -> Option<&'d Element<'a>> {
        self.children(e, name).next()
    }
}

fn find(bytes: &[u8], from: usize, needle: &[u8]) -> Option<usize> {
    bytes.get(from..)?.windows(needle.len()).position(|w| w == needle).map(|i| from + i)
}

fn is_name_end(b: u8) -> bool {
    b.is_ascii_whitespace() || matches!(b, b'>' | b'/' | b'=')
}

/// Parses `bytes` as a document with one root element.
pub(crate) fn parse(bytes: &[u8]) -> Result<Document<'_>, IoError> {
    let err = |at: usize, message: String| IoError::malformed(bytes, at, message);
    let mut doc = Document { bytes, elements: Vec::new(), appended: None };
    let mut open: Vec<usize> = Vec::new();
    let mut pos = if bytes.starts_with(b"\xEF\xBB\xBF") { 3 } else { 0 };
    loop {
        let rest = &bytes[pos..];
        let lt = rest.iter().position(|&b| b == b'<').map(|i| pos + i);
        let end = lt.unwrap_or(bytes.len());
        if end > pos {
            match open.last() {
                Some(&top) => doc.elements[top].text.push(pos..end),
                None if bytes[pos..end].trim_ascii().is_empty() => {}
                None => return Err(err(pos, "text outside the root element".into())),
            }
        }
        let Some(lt) = lt else { break };
        let rest = &bytes[lt..];
        if rest.starts_with(b"<!--") {
            let Some(close) = find(bytes, lt + 4, b"-->") else {
                return Err(err(lt, "comment is not closed".into()));
            };
            pos = close + 3;
        } else if rest.starts_with(b"<![CDATA[") {
            let Some(close) = find(bytes, lt + 9, b"]]>") else {
                return Err(err(lt, "CDATA section is not closed".into()));
            };
            let Some(&top) = open.last() else {
                return Err(err(lt, "CDATA outside the root element".into()));
            };
            doc.elements[top].text.push(lt + 9..close);
            pos = close + 3;
        } else if rest.starts_with(b"<?") {
            let Some(close) = find(bytes, lt + 2, b"?>") else {
                return Err(err(lt, "processing instruction is not closed".into()));
            };
            pos = close + 2;
        } else if rest.starts_with(b"<!") {
            let Some(close) = find(bytes, lt + 2, b">") else {
                return Err(err(lt, "declaration is not closed".into()));
            };
            pos = close + 1;
        } else if rest.starts_with(b"</") {
            let Some(close) = find(bytes, lt + 2, b">") else {
                return Err(err(lt, "closing tag is not closed".into()));
            };
            let name = bytes[lt + 2..close].trim_ascii();
            let Some(top) = open.pop() else {
                return Err(err(lt, format!("</{}> closes nothing", crate::text::show(name))));
            };
            let e = &doc.elements[top];
            if e.name.as_bytes() != name {
                let line = crate::text::line_at(bytes, e.offset);
                let message =
                    format!("</{}> closes <{}> of line {line}", crate::text::show(name), e.name);
                return Err(err(lt, message));
            }
            pos = close + 1;
        } else {
            if open.is_empty() && !doc.elements.is_empty() {
                return Err(err(lt, "a second root element".into()));
            }
            let (element, closed, after) = start_tag(bytes, lt)?;
            let index = doc.elements.len();
            if let Some(&parent) = open.last() {
                doc.elements[parent].children.push(index);
            }
            let appended = element.name == "AppendedData" && !closed;
            doc.elements.push(element);
            pos = after;
            if closed {
                continue;
            }
            open.push(index);
            if appended {
                // Raw bytes may hold anything, `<` included: skip to the last closing tag.
                let rest = &bytes[pos..];
                let start = pos + rest.iter().position(|b| !b.is_ascii_whitespace()).unwrap_or(0);
                if bytes.get(start) != Some(&b'_') {
                    return Err(err(start, "AppendedData does not start with `_`".into()));
                }
                let Some(close) = rfind(bytes, start, b"</AppendedData") else {
                    return Err(err(start, "AppendedData is not closed".into()));
                };
                doc.appended = Some(start + 1..close);
                pos = close;
            }
        }
    }
    if let Some(&top) = open.last() {
        let e = &doc.elements[top];
        let line = crate::text::line_at(bytes, e.offset);
        return Err(err(bytes.len(), format!("file ends inside <{}> of line {line}", e.name)));
    }
    if doc.elements.is_empty() {
        return Err(err(0, "no XML element".into()));
    }
    Ok(doc)
}

fn rfind(bytes: &[u8], from: usize, needle: &[u8]) -> Option<usize> {
    bytes.get(from..)?.windows(needle.len()).rposition(|w| w == needle).map(|i| from + i)
}

/// Parses the start tag at `lt`: the element, whether it closed itself, and the offset after.
fn start_tag(bytes: &[u8], lt: usize) -> Result<(Element<'_>, bool, usize), IoError> {
    let err = |at: usize, message: String| IoError::malformed(bytes, at, message);
    let text = |r: Range<usize>, what: &str| utf8(bytes, r, what);
    let mut p = lt + 1;
    while bytes.get(p).is_some_and(|&b| !is_name_end(b)) {
        p += 1;
    }
    if p == lt + 1 {
        return Err(err(lt, "`<` not followed by a tag name".into()));
    }
    let name = text(lt + 1..p, "tag name")?;
    let mut element = Element {
        name,
        offset: lt,
        attributes: Vec::new(),
        children: Vec::new(),
        text: Vec::new(),
    };
    loop {
        while bytes.get(p).is_some_and(u8::is_ascii_whitespace) {
            p += 1;
        }
        match bytes.get(p) {
            None => return Err(err(lt, format!("file ends inside the tag <{name}>"))),
            Some(b'>') => return Ok((element, false, p + 1)),
            Some(b'/') if bytes.get(p + 1) == Some(&b'>') => return Ok((element, true, p + 2)),
            Some(_) => {}
        }
        let start = p;
        while bytes.get(p).is_some_and(|&b| !is_name_end(b)) {
            p += 1;
        }
        if p == start {
            return Err(err(p, format!("stray `{}` in the tag <{name}>", bytes[p] as char)));
        }
        let attr = text(start..p, "attribute name")?;
        while bytes.get(p).is_some_and(u8::is_ascii_whitespace) {
            p += 1;
        }
        if bytes.get(p) != Some(&b'=') {
            return Err(err(start, format!("attribute {attr} of <{name}> has no value")));
        }
        p += 1;
        while bytes.get(p).is_some_and(u8::is_ascii_whitespace) {
            p += 1;
        }
        let quote = match bytes.get(p) {
            Some(&q @ (b'"' | b'\'')) => q,
            _ => return Err(err(p, format!("attribute {attr} of <{name}> is not quoted"))),
        };
        let Some(close) = bytes[p + 1..].iter().position(|&b| b == quote).map(|i| p + 1 + i) else {
            return Err(err(p, format!("attribute {attr} of <{name}> is not closed")));
        };
        let value = unescape(text(p + 1..close, "attribute value")?)
            .ok_or_else(|| err(p + 1, format!("attribute {attr} has a bad entity")))?;
        if element.attr(attr).is_some() {
            return Err(err(start, format!("attribute {attr} given twice in <{name}>")));
        }
        element.attributes.push((attr, value));
        p = close + 1;
    }
}

fn utf8<'a>(bytes: &'a [u8], r: Range<usize>, what: &str) -> Result<&'a str, IoError> {
    std::str::from_utf8(&bytes[r.clone()])
        .map_err(|_| IoError::malformed(bytes, r.start, format!("{what} is not UTF-8")))
}

/// Decodes the five named entities and numeric references; `None` for any other `&`.
fn unescape(s: &str) -> Option<String> {
    if !s.contains('&') {
        return Some(s.to_owned());
    }
    let mut out = String::with_capacity(s.len());
    let mut rest = s;
    while let Some(amp) = rest.find('&') {
        out.push_str(&rest[..amp]);
        let semi = rest[amp..].find(';')? + amp;
        let entity = &rest[amp + 1..semi];
        let c = match entity {
            "lt" => '<',
            "gt" => '>',
            "amp" => '&',
            "quot" => '"',
            "apos" => '\'',
            _ => {
                let code = match entity.strip_prefix("#x").or_else(|| entity.strip_prefix("#X")) {
                    Some(hex) => u32::from_str_radix(hex, 16).ok()?,
                    None => entity.strip_prefix('#')?.parse().ok()?,
                };
                char::from_u32(code)?
            }
        };
        out.push(c);
        rest = &rest[semi + 1..];
    }
    out.push_str(rest);
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elements_attributes_text_and_comments() {
        let xml = b"\xEF\xBB\xBF<?xml version=\"1.0\"?>\n<!DOCTYPE x>\n<!-- a <b> -->\n\
<A x = 'a&amp;b' y=\"&#x41;&#66;\"><B/><!-- c --><C z=\"1\">12 <![CDATA[<3]]> 4</C>\n</A >\n";
        let doc = parse(xml).unwrap();
        let a = doc.root();
        assert_eq!((a.name, a.attr("x"), a.attr("y")), ("A", Some("a&b"), Some("AB")));
        let c = doc.child(a, "C").unwrap();
        assert_eq!(c.attr("z"), Some("1"));
        let text: Vec<&[u8]> = c.text.iter().map(|r| &xml[r.clone()]).collect();
        assert_eq!(text, [&b"12 "[..], b"<3", b" 4"]);
        assert!(doc.child(a, "B").is_some());
        assert_eq!(doc.children(a, "C").count(), 1);
    }

    #[test]
    fn appended_data_may_hold_anything() {
        let xml = b"<V><AppendedData encoding=\"raw\">\n _<</AppendedData>></\n</AppendedData></V>";
        let doc = parse(xml).unwrap();
        let r = doc.appended.clone().unwrap();
        assert_eq!(&xml[r], b"<</AppendedData>></\n");
    }

    #[test]
    fn errors_carry_lines() {
        let cases: &[(&[u8], u64)] = &[
            (b"<A>\n<B>\n</A>", 3),
            (b"<A>\n<B>", 2),
            (b"<A x=1/>", 1),
            (b"<A x='1' x='2'/>", 1),
            (b"<A/>\n<B/>", 2),
            (b"text", 1),
            (b"", 1),
            (b"<A>\n<!-- ", 2),
            (b"<A x='&bogus;'/>", 1),
            (b"<A><AppendedData>\nxyz</AppendedData></A>", 2),
        ];
        for (xml, line) in cases {
            match parse(xml) {
                Err(IoError::Malformed { line: l, .. }) => {
                    assert_eq!(l, *line, "{}", String::from_utf8_lossy(xml))
                }
                Err(e) => panic!("{}: {e}", String::from_utf8_lossy(xml)),
                Ok(_) => panic!("{}: parsed", String::from_utf8_lossy(xml)),
            }
        }
    }
}
