//! `lumen check MESH [--json]`

use std::path::PathBuf;

use anyhow::Result;
use lumen_pipeline::{CheckReport, Problem};

use crate::input::{read_input, VolumeArgs};

/// Arguments of `lumen check`.
#[derive(clap::Args)]
#[command(after_help = "Lists what is wrong with a mesh, the first elements at fault for \
                        each problem, and a summary.\nExit code: 0 clean, 3 problems found, \
                        2 unreadable.\n\nExamples:\n  lumen check colon.ply\n  \
                        lumen check colon.ply --json | jq .summary\n  \
                        lumen extract colon.ply --repair   # weld, drop degenerate, \
                        duplicated faces and tiny pieces")]
pub struct Args {
    /// Input mesh: .ply, .stl, .obj, .vtk or .vtp (also .gz), or a volume: .nii, .nii.gz,
    /// .nrrd, .nhdr, .mha or .mhd (meshed at --label or --iso).
    mesh: PathBuf,
    #[command(flatten)]
    volume_args: VolumeArgs,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

/// Elements listed per problem in the text report.
const SHOWN: usize = 10;

/// Returns whether the mesh is clean: no element-level problem (see `Diagnosis::is_clean`),
/// at least one triangle, one component and no handles.
pub fn run(args: Args) -> Result<bool> {
    let mesh = read_input(&args.mesh, &args.volume_args)?.mesh;
    let report = CheckReport::of(&mesh)?;
    let d = &report.diagnosis;
    let found: Vec<_> = report.found().collect();
    let clean = found.is_empty();
    if args.json {
        let value = report.to_json(Some(&args.mesh.display().to_string()));
        println!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(clean);
    }
    println!(
        "{}: {} vertices, {} triangles",
        args.mesh.display(),
        mesh.vertex_count(),
        mesh.face_count()
    );
    for Problem { name, count, at } in &found {
        let list = at.as_array().map(|a| {
            let shown: Vec<String> = a.iter().take(SHOWN).map(|x| x.to_string()).collect();
            let more = if a.len() > SHOWN {
                format!(" and {} more", a.len() - SHOWN)
            } else {
                String::new()
            };
            format!(": {}{more}", shown.join(" "))
        });
        println!("  {name:<22} {count}{}", list.unwrap_or_default());
    }
    for (i, c) in d.components.iter().enumerate() {
        println!(
            "  component {i:<12} {} faces, {} vertices, {} boundary loop(s), {} handle(s)",
            c.faces, c.vertices, c.boundary_loops, c.handles
        );
    }
    if clean {
        println!("clean");
    } else {
        let names: Vec<&str> = found.iter().map(|p| p.name).collect();
        println!("{} problem(s): {}", found.len(), names.join(", "));
    }
    Ok(clean)
}
