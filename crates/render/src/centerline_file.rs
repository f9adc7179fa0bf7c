//! Reading the centerline files `lumen extract` writes (CSV, JSON, PLY) and VMTK's (VTP,
//! VTK), for drawing: points, radii and branches only.

use std::path::Path;

use serde_json::Value;

use crate::branches::Branches;
use crate::error::RenderError;

/// The names VMTK and others give the radius array of a VTK centerline.
const VTK_RADIUS: [&str; 3] = ["MaximumInscribedSphereRadius", "radius", "Radius"];

/// Reads a centerline file in the format its extension names: `.csv`
/// (`x,y,z,radius,...,branch,...`, columns by header name, `radius` and `branch` optional),
/// `.json` (`branches`, or the top-level `points` and `radii` of older files), `.ply` (ASCII,
/// `x y z radius branch` vertices) or `.vtp` / `.vtk` (lines, radius from a point array).
///
/// A new branch starts wherever the `branch` column changes. Missing radii are 0.
pub fn read_branches(path: &Path) -> Result<Branches, RenderError> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let branches = match ext.as_str() {
        "vtp" | "vtk" => vtk(path)?,
        "csv" | "json" | "ply" => {
            let text = std::fs::read_to_string(path).map_err(|source| {
                RenderError::Io(lumen_io::IoError::Io { path: path.into(), source })
            })?;
            let bad =
                |line, message| RenderError::CenterlineLine { path: path.into(), line, message };
            match ext.as_str() {
                "csv" => csv(&text).map_err(|(line, m)| bad(line, m))?,
                "ply" => ply(&text).map_err(|(line, m)| bad(line, m))?,
                _ => json(&text).map_err(|(line, message)| match line {
                    0 => RenderError::Centerline { path: path.into(), message },
                    line => bad(line, message),
                })?,
            }
        }
        _ => return Err(RenderError::UnknownCenterlineFormat { path: path.into() }),
    };
    if branches.is_empty() {
        return Err(RenderError::Centerline {
            path: path.into(),
            message: "no centerline points".into(),
        });
    }
    Ok(branches)
}

/// A problem at a line (counted from 1; 0 for none).
type LineError = (usize, String);

/// Where the columns we draw are, among a header's names.
struct Columns {
    xyz: [usize; 3],
    radius: Option<usize>,
    section: Option<usize>,
    branch: Option<usize>,
}

impl Columns {
    fn find(names: &[&str], line: usize) -> Result<Self, LineError> {
        let find = |name: &str| names.iter().position(|n| n.eq_ignore_ascii_case(name));
        let [Some(x), Some(y), Some(z)] = ["x", "y", "z"].map(find) else {
            return Err((line, format!("no x, y and z columns among `{}`", names.join(","))));
        };
        let (radius, section, branch) = (find("radius"), find("section_radius"), find("branch"));
        Ok(Self { xyz: [x, y, z], radius, section, branch })
    }

    /// Adds one row's point to `out`, starting a new branch where the branch id changes.
    fn push(
        &self,
        fields: &[&str],
        names: &[&str],
        last_branch: &mut Option<i64>,
        out: &mut Branches,
    ) -> Result<(), String> {
        let number =
            |i: usize| -> Result<f64, String> {
                let field = fields[i].trim();
                field.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| {
                    format!("column `{}`: `{field}` is not a finite number", names[i])
                })
            };
        let p = [number(self.xyz[0])?, number(self.xyz[1])?, number(self.xyz[2])?];
        let r = self.radius.map(number).transpose()?.unwrap_or(0.0);
        let section = self.section.map(number).transpose()?;
        if let Some(i) = self.branch {
            let field = fields[i].trim();
            let b = field
                .parse::<i64>()
                .map_err(|_| format!("column `{}`: `{field}` is not a branch number", names[i]))?;
            if last_branch.is_some_and(|last| last != b) {
                out.close_branch();
            }
            *last_branch = Some(b);
        }
        out.points.push(p);
        out.radii.push(r);
        out.section_radii.extend(section);
        Ok(())
    }
}

/// Lines that hold data: numbered from 1, blank ones and `#` comments left out.
fn data_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'))
}

fn csv(text: &str) -> Result<Branches, LineError> {
    let mut lines = data_lines(text);
    let (first, header) = lines.next().ok_or((0, "empty file".to_string()))?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    if names.iter().any(|n| n.parse::<f64>().is_ok()) {
        return Err((first, "no header (expected x,y,z,radius,...)".into()));
    }
    let columns = Columns::find(&names, first)?;
    let mut out = Branches::new();
    let mut last_branch = None;
    for (line, row) in lines {
        let fields: Vec<&str> = row.split(',').collect();
        if fields.len() != names.len() {
            let message = format!("{} fields, the header has {}", fields.len(), names.len());
            return Err((line, message));
        }
        columns.push(&fields, &names, &mut last_branch, &mut out).map_err(|m| (line, m))?;
    }
    out.close_branch();
    Ok(out)
}

fn ply(text: &str) -> Result<Branches, LineError> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim()));
    if lines.next().map(|(_, l)| l) != Some("ply") {
        return Err((1, "not a PLY file (no `ply` on the first line)".into()));
    }
    // The elements in file order, each with its count and, for the vertices, property names.
    let mut elements: Vec<(String, usize)> = Vec::new();
    let mut names: Vec<&str> = Vec::new();
    let mut header_end = None;
    for (line, l) in lines.by_ref() {
        let words: Vec<&str> = l.split_whitespace().collect();
        match words[..] {
            ["format", "ascii", _] => {}
            ["format", ..] => {
                return Err((line, "only ASCII PLY centerlines (as `lumen extract` writes)".into()))
            }
            ["element", name, count] => {
                let count = count.parse().map_err(|_| (line, format!("bad count `{count}`")))?;
                elements.push((name.to_string(), count));
            }
            ["property", "list", ..] if elements.last().is_some_and(|(n, _)| n == "vertex") => {
                return Err((line, "a list property on vertices".into()))
            }
            ["property", _, name] if elements.last().is_some_and(|(n, _)| n == "vertex") => {
                names.push(name)
            }
            ["end_header"] => {
                header_end = Some(line);
                break;
            }
            _ => {}
        }
    }
    let header_end = header_end.ok_or((0, "no end_header".to_string()))?;
    let columns = Columns::find(&names, header_end)?;
    // Rows of the elements before the vertices are skipped.
    let before: usize = elements.iter().take_while(|(n, _)| n != "vertex").map(|(_, c)| c).sum();
    let vertices = elements.iter().find(|(n, _)| n == "vertex").map_or(0, |(_, c)| *c);
    let mut out = Branches::new();
    let mut last_branch = None;
    let mut rows = lines.filter(|(_, l)| !l.is_empty()).skip(before);
    for k in 0..vertices {
        let Some((line, row)) = rows.next() else {
            return Err((0, format!("{vertices} vertices declared, {k} found")));
        };
        let fields: Vec<&str> = row.split_whitespace().collect();
        if fields.len() != names.len() {
            return Err((line, format!("{} values, {} properties", fields.len(), names.len())));
        }
        columns.push(&fields, &names, &mut last_branch, &mut out).map_err(|m| (line, m))?;
    }
    out.close_branch();
    Ok(out)
}

fn json(text: &str) -> Result<Branches, LineError> {
    let value: Value =
        serde_json::from_str(text).map_err(|e| (e.line(), format!("not JSON: {e}")))?;
    let mut out = Branches::new();
    match (value.get("branches").and_then(Value::as_array), value.get("points")) {
        (Some(branches), _) => {
            for (b, branch) in branches.iter().enumerate() {
                json_branch(branch, &mut out).map_err(|m| (0, format!("branch {b}: {m}")))?;
            }
        }
        (None, Some(_)) => json_branch(&value, &mut out).map_err(|m| (0, m))?,
        (None, None) => {
            return Err((0, "no `branches` or `points`: not a lumen centerline".into()));
        }
    }
    Ok(out)
}

fn json_branch(branch: &Value, out: &mut Branches) -> Result<(), String> {
    let points = branch.get("points").and_then(Value::as_array).ok_or("no `points` array")?;
    let radii = match branch.get("radii") {
        None => None,
        Some(r) => Some(r.as_array().ok_or("`radii` is not an array")?),
    };
    if let Some(radii) = radii.filter(|r| r.len() != points.len()) {
        return Err(format!("{} radii for {} points", radii.len(), points.len()));
    }
    let finite = |v: &Value| v.as_f64().filter(|v| v.is_finite());
    for (i, p) in points.iter().enumerate() {
        let xyz = p
            .as_array()
            .filter(|p| p.len() == 3)
            .and_then(|p| Some([finite(&p[0])?, finite(&p[1])?, finite(&p[2])?]));
        let xyz = xyz.ok_or_else(|| format!("point {i} is not [x, y, z]"))?;
        let r = match radii {
            Some(radii) => {
                finite(&radii[i]).ok_or_else(|| format!("radius {i} is not a number"))?
            }
            None => 0.0,
        };
        out.points.push(xyz);
        out.radii.push(r);
    }
    out.close_branch();
    Ok(())
}

fn vtk(path: &Path) -> Result<Branches, RenderError> {
    let data = lumen_io::read_polydata(path)?;
    let radius = VTK_RADIUS
        .iter()
        .find_map(|name| data.point_array(name))
        .filter(|a| a.components == 1 && a.values.len() == data.points.len());
    let mut out = Branches::new();
    for line in data.lines.iter() {
        for &i in line {
            // The reader checked every cell index against the points.
            out.points.push(data.points[i as usize]);
            out.radii.push(radius.map_or(0.0, |r| r.values[i as usize]));
        }
        out.close_branch();
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_splits_on_the_branch_column_and_names_a_bad_line() {
        let text = "x,y,z,radius,branch\n0,0,0,1,0\n1,0,0,2,0\n1,0,0,2,1\n1,1,0,3,1\n";
        let b = csv(text).unwrap();
        assert_eq!((b.len(), b.offsets.clone()), (2, vec![0, 2, 4]));
        assert_eq!(b.radius_range(), Some((1.0, 3.0)));
        assert_eq!(csv("x,y,z,radius\n0,0,0,1\n0,0,x,1\n").unwrap_err().0, 3);
        assert_eq!(csv("x,y,z\n0,0,0\n0,0\n").unwrap_err().0, 3);
        assert_eq!(csv("1,2,3\n").unwrap_err().0, 1);
        assert!(csv("a,b\n1,2\n").is_err());
    }

    #[test]
    fn older_csv_without_branch_columns_is_one_branch() {
        let b = csv("x,y,z,radius,arc_length\n0,0,0,1,0\n\n1,0,0,1,1\n").unwrap();
        assert_eq!(b.offsets, vec![0, 2]);
    }

    #[test]
    fn ply_and_json_as_lumen_writes_them() {
        let ply_text = "ply\nformat ascii 1.0\ncomment x\nelement vertex 3\nproperty double x\n\
                        property double y\nproperty double z\nproperty double radius\n\
                        property double section_radius\nproperty int branch\nelement edge 1\n\
                        property int vertex1\nproperty int vertex2\nend_header\n\
                        0 0 0 1 1 0\n1 0 0 1 1 0\n1 0 0 2 2 1\n0 1\n";
        assert_eq!(ply(ply_text).unwrap().offsets, vec![0, 2, 3]);
        let bad = ply_text.replace("1 0 0 2 2 1", "1 0 0 2 2");
        assert_eq!(ply(&bad).unwrap_err().0, 17);
        let json_text = r#"{"points": [[0,0,0]], "branches": [
            {"points": [[0,0,0],[1,0,0]], "radii": [1,2], "parent": -1},
            {"points": [[1,0,0],[1,1,0]], "radii": [2,3], "parent": 0}]}"#;
        assert_eq!(json(json_text).unwrap().offsets, vec![0, 2, 4]);
        assert!(json(r#"{"points": [[0,0]]}"#).unwrap_err().1.contains("point 0"));
        assert_eq!(json("{\n\"points\": [\n1,,]}").unwrap_err().0, 3);
    }
}
