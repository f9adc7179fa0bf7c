//! `lumen extract` over several inputs or directories: in parallel, going on past failures, with
//! a summary table (or JSON) at the end.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use lumen_io::CenterlineFormat;
use lumen_pipeline::is_input;
use rayon::prelude::*;

use crate::cmd::extract::{extract_file, Args, Report};
use crate::exit::BadInput;

/// Extracts every input into `dir`; an error only for bad arguments or if any input failed.
pub fn run(args: &Args, dir: &Path) -> Result<()> {
    args.options().validate()?;
    let format = args.format.trim_start_matches('.').to_ascii_lowercase();
    if CenterlineFormat::from_path(Path::new(&format!("x.{format}"))).is_none() {
        return Err(BadInput(format!(
            "--format {format}: not a centerline format (csv, ply, json, swc, obj, vtp, mrk.json)"
        ))
        .into());
    }
    let mut named = args.meshes.clone();
    if let Some(list) = &args.list {
        named.extend(read_list(list)?);
    }
    let inputs = expand(&named)?;
    if inputs.is_empty() {
        return Err(BadInput(
            "no mesh or volume files (.ply, .stl, .obj, .vtk, .vtp, .nii, .nrrd, .mha, ...) among \
             the inputs"
                .into(),
        )
        .into());
    }
    // Two inputs with one name would overwrite each other's centerline.
    let mut seen: HashMap<PathBuf, &Path> = HashMap::new();
    let outputs: Vec<PathBuf> =
        inputs.iter().map(|m| dir.join(lumen_pipeline::output_name(m, &format))).collect();
    for (input, output) in inputs.iter().zip(&outputs) {
        if let Some(other) = seen.insert(output.clone(), input) {
            return Err(BadInput(format!(
                "{} and {} would both write {}: extract them in separate runs",
                other.display(),
                input.display(),
                output.display()
            ))
            .into());
        }
    }
    // Checked over the whole list, so that no two shares write one file either.
    let (inputs, outputs) = match (args.num_parts, args.part_id) {
        (Some(parts), Some(part)) => (
            lumen_pipeline::share(&inputs, parts, part)?.to_vec(),
            lumen_pipeline::share(&outputs, parts, part)?.to_vec(),
        ),
        _ => (inputs, outputs),
    };
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let results: Vec<Result<Report>> =
        inputs.par_iter().zip(&outputs).map(|(m, out)| extract_file(args, m, out)).collect();
    let failed = results.iter().filter(|r| r.is_err()).count();
    if args.json {
        println!("{}", serde_json::to_string_pretty(&json(&inputs, &outputs, &results))?);
    } else if !args.quiet {
        print!("{}", table(&inputs, &outputs, &results));
    }
    if failed > 0 {
        return Err(BadInput(format!("{failed} of {} inputs failed", inputs.len())).into());
    }
    Ok(())
}

/// The paths listed in `file`, one per line; blank lines and `#` comments skipped.
fn read_list(file: &Path) -> Result<Vec<PathBuf>> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| BadInput(format!("reading the list {}: {e}", file.display())))?;
    Ok(text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(PathBuf::from)
        .collect())
}

/// The files named, and the mesh files directly inside the directories named (sorted).
fn expand(paths: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for path in paths {
        if path.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(path)
                .with_context(|| format!("reading the directory {}", path.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file() && is_input(p))
                .collect();
            found.sort();
            out.extend(found);
        } else {
            out.push(path.clone());
        }
    }
    Ok(out)
}

fn table(inputs: &[PathBuf], outputs: &[PathBuf], results: &[Result<Report>]) -> String {
    let w = inputs.iter().map(|p| p.display().to_string().len()).max().unwrap_or(0).max(5);
    let mut s = format!(
        "{:<w$} {:>6} {:>8} {:>7} {:>10} {:>8}  output or error\n",
        "input", "status", "branches", "points", "length", "ms"
    );
    for ((input, output), result) in inputs.iter().zip(outputs).zip(results) {
        let name = input.display().to_string();
        s += &match result {
            Ok(r) => format!(
                "{name:<w$} {:>6} {:>8} {:>7} {:>10.3} {:>8.0}  {}{}\n",
                "ok",
                r.branches,
                r.points,
                r.length,
                r.millis,
                output.display(),
                if r.notes.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", r.notes.join("; "))
                }
            ),
            Err(e) => format!(
                "{name:<40} {:>6} {:>8} {:>7} {:>10} {:>8}  {e:#}\n",
                "FAILED", "-", "-", "-", "-"
            ),
        };
    }
    let failed = results.iter().filter(|r| r.is_err()).count();
    s + &format!("{} inputs, {} done, {failed} failed\n", inputs.len(), inputs.len() - failed)
}

fn json(inputs: &[PathBuf], outputs: &[PathBuf], results: &[Result<Report>]) -> serde_json::Value {
    let rows: Vec<serde_json::Value> = inputs
        .iter()
        .zip(outputs)
        .zip(results)
        .map(|((input, output), result)| match result {
            Ok(r) => serde_json::json!({
                "input": input, "output": output, "ok": true, "branches": r.branches,
                "junctions": r.junctions, "points": r.points, "length": r.length,
                "ms": r.millis, "notes": r.notes,
            }),
            Err(e) => serde_json::json!({
                "input": input, "ok": false, "error": format!("{e:#}"),
            }),
        })
        .collect();
    let failed = results.iter().filter(|r| r.is_err()).count();
    serde_json::json!({ "inputs": inputs.len(), "failed": failed, "results": rows })
}
