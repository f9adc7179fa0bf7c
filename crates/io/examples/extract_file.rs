//! A mesh file in, its centerline tree out, in the format the output's extension names:
//! `cargo run --release -p lumen-io --example extract_file -- MESH OUT.vtp`.

use std::path::PathBuf;

use lumen_centerline::{extract_tree, Options};
use lumen_io::{read_mesh, write_tree, InputCounts};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1).map(PathBuf::from);
    let (Some(mesh_path), Some(out)) = (args.next(), args.next()) else {
        return Err("usage: extract_file MESH OUT.{csv,ply,json,swc,obj,vtp,mrk.json}".into());
    };
    let mesh = read_mesh(&mesh_path)?;
    let tree = extract_tree(&mesh, &Options::default())?;
    let input = InputCounts::of(&mesh, None);
    write_tree(&out, &tree, &input)?;
    println!("{} branches, {:.3} long -> {}", tree.len(), tree.length(), out.display());
    Ok(())
}
