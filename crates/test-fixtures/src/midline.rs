//! The GCA authors' midline files (`{"n": N, "points": [[x, y, z], ...], ...}`).

use std::path::Path;

/// The points of the midline file at `path`; an unreadable or malformed file is an error
/// naming it, never a skip.
pub fn midline(path: &Path) -> Result<Vec<[f64; 3]>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    parse_midline(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// A midline from the text of its file: `points` as `[x, y, z]` triples, as many as `n` says,
/// every coordinate finite.
pub fn parse_midline(text: &str) -> Result<Vec<[f64; 3]>, String> {
    let json: serde_json::Value = serde_json::from_str(text).map_err(|e| e.to_string())?;
    let n = json["n"].as_u64().ok_or("no point count `n`")?;
    let points = json["points"].as_array().ok_or("no `points` array")?;
    if points.len() as u64 != n {
        return Err(format!("{} points where `n` says {n}", points.len()));
    }
    if points.len() < 2 {
        return Err(format!("{} points: a midline needs two", points.len()));
    }
    points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let xyz: Option<Vec<f64>> = p
                .as_array()
                .map(|a| a.iter().map(|c| c.as_f64()).collect())
                .and_then(|c: Vec<Option<f64>>| c.into_iter().collect());
            match xyz.as_deref() {
                Some(&[x, y, z]) if [x, y, z].iter().all(|c| c.is_finite()) => Ok([x, y, z]),
                _ => Err(format!("point {i} is not three finite numbers: {p}")),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"{"n": 3, "points": [[0, 0, 0], [1, 0, 0], [2, 0.5, 0]], "tangents": []}"#;

    #[test]
    fn a_midline_file_gives_its_points() {
        assert_eq!(parse_midline(GOOD).unwrap(), [[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.5, 0.0]]);
    }

    #[test]
    fn a_broken_midline_is_an_error() {
        // Truncated, as a copy cut short.
        let err = parse_midline(&GOOD[..GOOD.len() / 2]).unwrap_err();
        assert!(err.contains("EOF"), "{err}");
        let short = GOOD.replace("\"n\": 3", "\"n\": 4");
        assert!(parse_midline(&short).unwrap_err().contains("3 points where `n` says 4"));
        let bad = GOOD.replace("[1, 0, 0]", "[1, \"x\", 0]");
        assert!(parse_midline(&bad).unwrap_err().contains("point 1"));
        let flat = GOOD.replace("[1, 0, 0]", "[1, 0]");
        assert!(parse_midline(&flat).unwrap_err().contains("point 1"));
        assert!(parse_midline(r#"{"points": []}"#).unwrap_err().contains("`n`"));
    }

    #[test]
    fn an_unreadable_file_names_itself() {
        let err = midline(Path::new("/nonexistent/lumen/midline.jsn")).unwrap_err();
        assert!(err.contains("/nonexistent/lumen/midline.jsn"), "{err}");
    }
}
