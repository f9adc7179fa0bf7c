//! `lumen info MESH [--json]`

use std::path::PathBuf;

use anyhow::Result;
use lumen_mesh::{Components, Topology};
use serde_json::json;

use crate::input::{read_input, VolumeArgs};

/// Arguments of `lumen info`.
#[derive(clap::Args)]
#[command(after_help = "Examples:\n  lumen info colon.ply\n  lumen info colon.ply --json")]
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

pub fn run(args: Args) -> Result<()> {
    let mesh = read_input(&args.mesh, &args.volume_args)?.mesh;
    let topo = Topology::build(&mesh)?;
    let components = Components::build(&mesh).count();
    let loop_sizes: Vec<usize> = topo.boundary_loops().iter().map(|l| l.len()).collect();
    let (lo, hi) = mesh.bounding_box().unwrap_or(([0.0; 3], [0.0; 3]));
    let edges = topo.edge_count();
    let euler = mesh.vertex_count() as i64 - edges as i64 + mesh.face_count() as i64;
    if args.json {
        let value = json!({
            "file": args.mesh.display().to_string(),
            "vertices": mesh.vertex_count(),
            "triangles": mesh.face_count(),
            "edges": edges,
            "euler_characteristic": euler,
            "boundary_loops": loop_sizes.len(),
            "boundary_loop_sizes": loop_sizes,
            "components": components,
            "non_manifold_edges": topo.non_manifold_edges().len(),
            "degenerate_faces": topo.degenerate_faces().len(),
            "bounding_box": { "min": lo, "max": hi },
        });
        println!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(());
    }
    println!("file                {}", args.mesh.display());
    println!("vertices            {}", mesh.vertex_count());
    println!("triangles           {}", mesh.face_count());
    println!("edges               {edges}");
    println!("euler               {euler}");
    println!("boundary loops      {} {:?}", loop_sizes.len(), loop_sizes);
    println!("components          {}", components);
    println!("non-manifold edges  {}", topo.non_manifold_edges().len());
    println!("degenerate faces    {}", topo.degenerate_faces().len());
    println!(
        "bounding box        [{}, {}, {}] .. [{}, {}, {}]",
        lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]
    );
    Ok(())
}
