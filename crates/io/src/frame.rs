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
    // Every format keeps it in its first bytes.
    let mut head = Vec::new();
    std::fs::File::open(path).ok()?.take(64 * 1024).read_to_end(&mut head).ok()?;
    let text = String::from_utf8_lossy(&head);
    let region = if name.ends_with(".vtp") {
        let after = &text[text.find("Name=\"SPACE\"")?..];
        let body = &after[after.find('>')? + 1..after.find("</Array>")?];
        let bytes: Vec<u8> = body.split_whitespace().map_while(|b| b.parse().ok()).collect();
        return named(std::str::from_utf8(bytes.split(|&b| b == 0).next()?).ok()?);
    } else if name.ends_with(".ply") {
        &text[..text.find("end_header")?]
    } else if name.ends_with(".obj") {
        let end: usize = text.lines().take_while(|l| l.starts_with('#')).map(|l| l.len() + 1).sum();
        &text[..end.min(text.len())]
    } else if name.ends_with(".stl") {
        &text[..text.find('\n').unwrap_or(text.len()).min(80)]
    } else {
        return None;
    };
    let at = region.find("SPACE=")? + "SPACE=".len();
    named(region.get(at..at + 3)?)
}
