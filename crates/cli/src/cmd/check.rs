//! `lumen check MESH [--json]`

use std::path::PathBuf;

use anyhow::Result;
use lumen_mesh::{Diagnosis, FaceId, Topology, VertexId};
use serde_json::json;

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
    let topology = Topology::build(&mesh)?;
    let d = Diagnosis::of(&mesh, &topology);
    let handles: usize = d.components.iter().map(|c| c.handles).sum();
    // Each problem: its name, its count, and the elements at fault (as plain indices).
    let listed = |name, ids: Vec<serde_json::Value>| (name, ids.len(), json!(ids));
    let vertices = |v: &[VertexId]| v.iter().map(|v| json!(v.0)).collect();
    let faces = |f: &[FaceId]| f.iter().map(|f| json!(f.0)).collect();
    let pairs = |e: &[[VertexId; 2]]| e.iter().map(|[a, b]| json!([a.0, b.0])).collect();
    let counted = |name, count| (name, count, json!(null));
    let problems: Vec<(&str, usize, serde_json::Value)> = vec![
        listed("non-manifold edges", pairs(&d.non_manifold_edges)),
        listed("non-manifold vertices", vertices(&d.non_manifold_vertices)),
        listed("degenerate faces", faces(&d.degenerate_faces)),
        listed("zero-area faces", faces(&d.zero_area_faces)),
        listed("duplicated faces", faces(&d.duplicate_faces)),
        listed("flipped edges", pairs(&d.flipped_edges)),
        listed("isolated vertices", vertices(&d.isolated_vertices)),
        counted("no triangles", usize::from(d.components.is_empty())),
        counted("extra components", d.components.len().saturating_sub(1)),
        counted("handles", handles),
    ];
    let found: Vec<_> = problems.iter().filter(|p| p.1 > 0).collect();
    let clean = found.is_empty();
    if args.json {
        let mut report = serde_json::Map::new();
        for (name, count, at) in &problems {
            report.insert(name.replace([' ', '-'], "_"), json!({ "count": count, "at": at }));
        }
        let components: Vec<_> = d
            .components
            .iter()
            .map(|c| {
                json!({ "faces": c.faces, "vertices": c.vertices,
                        "boundary_loops": c.boundary_loops, "handles": c.handles })
            })
            .collect();
        let value = json!({
            "file": args.mesh.display().to_string(),
            "problems": report,
            "components": components,
            "summary": { "clean": clean, "problems": found.len(),
                         "vertices": mesh.vertex_count(), "triangles": mesh.face_count() },
        });
        println!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(clean);
    }
    println!(
        "{}: {} vertices, {} triangles",
        args.mesh.display(),
        mesh.vertex_count(),
        mesh.face_count()
    );
    for (name, count, at) in &found {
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
        let names: Vec<&str> = found.iter().map(|p| p.0).collect();
        println!("{} problem(s): {}", found.len(), names.join(", "));
    }
    Ok(clean)
}
