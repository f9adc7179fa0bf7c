//! `lumen surface VOLUME -o surface.{ply,stl,obj,vtp}`

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};

use crate::cmd::extract::refuse_overwriting_input;
use crate::exit::BadInput;
use crate::input::{is_volume, read_input, VolumeArgs};

/// Arguments of `lumen surface`.
#[derive(clap::Args)]
#[command(after_help = "Writes the surface of a label (or a level set) of a segmentation \
                        volume: closed, manifold, outward, in world millimetres.\n\n\
                        Examples:\n  lumen surface colon.nii.gz -o colon.ply\n  \
                        lumen surface ct_seg.nii.gz --label colon -o colon.stl\n  \
                        lumen surface Segmentation.seg.nrrd --label Aorta -o aorta.ply\n  \
                        lumen surface levelset.mha --iso 0 -o vessel.obj --frame ras")]
pub struct Args {
    /// Input volume: .nii, .nii.gz, .nrrd, .seg.nrrd, .nhdr, .mha or .mhd.
    volume: PathBuf,
    /// Output mesh, format by extension: .ply, .stl, .obj or .vtp.
    #[arg(short, long)]
    output: PathBuf,
    #[command(flatten)]
    volume_args: VolumeArgs,
    /// Print nothing on success.
    #[arg(short, long)]
    quiet: bool,
}

pub fn run(args: Args) -> Result<()> {
    let start = Instant::now();
    if !is_volume(&args.volume) {
        return Err(BadInput(format!(
            "{}: not a volume (.nii, .nii.gz, .nrrd, .nhdr, .mha, .mhd)",
            args.volume.display()
        ))
        .into());
    }
    refuse_overwriting_input(&args.volume, &args.output)?;
    let input = read_input(&args.volume, &args.volume_args)?;
    lumen_io::write_mesh_in_frame(&args.output, &input.mesh, input.frame.map(|f| f.name()))
        .with_context(|| format!("writing {}", args.output.display()))?;
    if !args.quiet {
        let frame = input.frame.map_or("", |f| f.name());
        println!(
            "{}: {} vertices, {} triangles ({frame}) in {:.0} ms -> {}",
            args.volume.display(),
            input.mesh.vertex_count(),
            input.mesh.face_count(),
            start.elapsed().as_secs_f64() * 1e3,
            args.output.display()
        );
    }
    Ok(())
}
