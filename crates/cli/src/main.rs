//! `lumen`: centerlines of tubular triangle meshes.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

// Big buffers on huge pages: fewer page faults (lumen_mesh::HugePages says how many).
#[global_allocator]
static ALLOCATOR: lumen_mesh::HugePages = lumen_mesh::HugePages;

mod cmd;
mod exit;
mod input;
mod progress;

/// Centerlines of tubular triangle meshes (colon, vessels, airways) by 3D-MCE.
#[derive(Parser)]
#[command(name = "lumen", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Extract the centerline of a tubular mesh (PLY, STL, OBJ, VTK, VTP) or of a label of a
    /// segmentation volume (NIfTI, NRRD, MetaImage).
    Extract(cmd::extract::Args),
    /// Write the surface of a segmentation volume's label (NIfTI, NRRD, MetaImage): closed,
    /// manifold, outward, in world millimetres.
    Surface(cmd::surface::Args),
    /// Describe a mesh (or a volume's surface): counts, boundary loops, components,
    /// non-manifold edges, bounding box.
    Info(cmd::info::Args),
    /// List what is wrong with a mesh (or a volume's surface): non-manifold, degenerate,
    /// duplicated and flipped elements, isolated vertices, components, handles. Exit code 3
    /// if anything is.
    Check(cmd::check::Args),
    /// Write a synthetic tube with a known centerline.
    Synth(cmd::synth::Args),
    /// Reproduce the paper's helix validation: fitted a and b, and the density sweep.
    Validate(cmd::validate::Args),
    /// Draw a mesh and its centerline: three shaded orthographic views, the centerline
    /// coloured by radius, a colour bar and a scale bar (PNG or SVG).
    Render(cmd::render::Args),
    /// Time every stage on a synthetic colon: load, topology, sections, write, peak memory.
    Bench(cmd::bench::Args),
}

fn main() -> ExitCode {
    // Like other Unix tools, end quietly when the reader of stdout goes away
    // (`lumen info mesh.ply | head`) instead of panicking on the failed write.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Extract(args) => match args.out_dir() {
            Some(dir) => cmd::batch::run(&args, dir),
            None => cmd::extract::run(args),
        },
        Command::Surface(args) => cmd::surface::run(args),
        Command::Info(args) => cmd::info::run(args),
        Command::Check(args) => match cmd::check::run(args) {
            Ok(true) => Ok(()),
            Ok(false) => return ExitCode::from(3),
            Err(e) => Err(e),
        },
        Command::Synth(args) => cmd::synth::run(args),
        Command::Validate(args) => cmd::validate::run(args),
        Command::Bench(args) => cmd::bench::run(args),
        Command::Render(args) => cmd::render::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("lumen: error: {err:#}");
            exit::code_for(&err)
        }
    }
}
