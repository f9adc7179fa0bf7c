//! The world frame a file says its coordinates are in: what lumen writes for a volume's
//! surface or centerline, and what 3D Slicer writes in its models.

use std::io::Read;
use std::path::Path;

/// `"RAS"` or `"LPS"` where the file names its frame: `SPACE=RAS` in a PLY header comment,
/// an OBJ's leading comments or a binary STL's header (or an ASCII STL's `solid` line), a
/// `SPACE` field-data string in a VTP, the summary's `frame` of a lumen JSON centerline.
/// `None` where it names none, or cannot be read (the readers report that).
pub fn declared_frame(path: &Path) -> Option<&'static str> {
    let name = path.file_name()?.to_string_lossy().to_ascii_lowercase();
    let named = |s: &str| ["RAS", "LPS"].into_iter().find(|f| *f == s);
    if name.ends_with(".json") {
        let value: serde_json::Value = serde_json::from_slice(&std::fs::read(path).ok()?).ok()?;
        return named(value["summary"]["frame"].as_str()?);
    }
    // Every format keeps it in its first bytes. Only the region that can hold it is read as
    // text: a binary file's 64 KiB read lossily cost half a millisecond a file.
    let mut head = Vec::new();
    std::fs::File::open(path).ok()?.take(64 * 1024).read_to_end(&mut head).ok()?;
    let region: &[u8] = if name.ends_with(".vtp") {
        let text = String::from_utf8_lossy(&head);
        let after = &text[text.find("Name=\"SPACE\"")?..];
        let body = &after[after.find('>')? + 1..after.find("</Array>")?];
        let bytes: Vec<u8> = body.split_whitespace().map_while(|b| b.parse().ok()).collect();
        return named(std::str::from_utf8(bytes.split(|&b| b == 0).next()?).ok()?);
    } else if name.ends_with(".ply") {
        &head[..head.windows(10).position(|w| w == b"end_header")?]
    } else if name.ends_with(".obj") {
        // The leading comment lines, each with its own line ending (CRLF included).
        let end: usize = head
            .split_inclusive(|&b| b == b'\n')
            .take_while(|l| l.starts_with(b"#"))
            .map(<[u8]>::len)
            .sum();
        &head[..end]
    } else if name.ends_with(".stl") {
        // The 80-byte header of a binary STL, or an ASCII STL's first line.
        let line = head.split(|&b| b == b'\n').next().unwrap_or(&[]);
        &line[..line.len().min(80)]
    } else {
        return None;
    };
    let region = String::from_utf8_lossy(region);
    let at = region.find("SPACE=")? + "SPACE=".len();
    named(region.get(at..at + 3)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame_of(name: &str, bytes: &[u8]) -> Option<&'static str> {
        let dir = std::env::temp_dir().join(format!("lumen-frame-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap();
        declared_frame(&path)
    }

    #[test]
    fn headers_with_crlf_and_multibyte_text_are_read_without_a_panic() {
        let obj = "# lumen é SPACE=RAS\r\n# ünïcode\r\nv 0 0 0\r\n".as_bytes();
        assert_eq!(frame_of("a.obj", obj), Some("RAS"));
        // A multibyte character across the STL header's 80th byte, and invalid UTF-8.
        let mut stl = b"solid SPACE=LPS ".to_vec();
        while stl.len() < 79 {
            stl.push(b'x');
        }
        stl.extend("é€".as_bytes());
        stl.extend([0xff, 0xfe, b'\n']);
        assert_eq!(frame_of("b.stl", &stl), Some("LPS"));
        let mut binary = vec![0xe2u8; 84];
        binary[..10].copy_from_slice(b"SPACE=RAS ");
        assert_eq!(frame_of("c.stl", &binary), Some("RAS"));
    }
}
