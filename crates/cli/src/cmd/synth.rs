//! `lumen synth helix|colon ... -o mesh.ply [--truth truth.csv]`

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Subcommand;
use lumen_io::write_mesh;
use lumen_synth::{
    capped_helix, closed_colon, colon, irregular_helix, structured_helix, Caps, ColonParams,
    HelixParams, Tube,
};

use crate::progress::Progress;

/// Arguments of `lumen synth`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    shape: Shape,
}

#[derive(Subcommand)]
enum Shape {
    /// A helical tube r(t) = (a cos t, a sin t, b t), open at both ends.
    #[command(
        after_help = "Examples:\n  lumen synth helix --triangles 20000 -o helix.ply --truth truth.csv\n  \
                            lumen synth helix --irregular --triangles 100000 -o helix_mc.ply"
    )]
    Helix(HelixArgs),
    /// A colon-like tube: a seeded smooth self-avoiding random centerline, radius modulated
    /// by haustral folds r(s) = r0 (1 + A sin(2π s / period)), CT-like triangulation, open
    /// ends.
    #[command(
        after_help = "Examples:\n  lumen synth colon --triangles 1000000 --seed 1 -o colon.ply --truth truth.csv\n  \
                            lumen synth colon --triangles 100000 -o colon.stl"
    )]
    Colon(ColonArgs),
}

/// Where a synthetic tube goes.
#[derive(clap::Args)]
struct OutputArgs {
    /// Output mesh: .ply (binary) or .stl.
    #[arg(short, long)]
    output: PathBuf,
    /// Also write the true centerline as CSV (x,y,z,radius,arc_length).
    #[arg(long)]
    truth: Option<PathBuf>,
    /// Print nothing on success.
    #[arg(short, long)]
    quiet: bool,
}

#[derive(clap::Args)]
struct ColonArgs {
    /// Approximate number of triangles (10k to 10M).
    #[arg(long, default_value_t = 200_000)]
    triangles: usize,
    /// Seed of the centerline and of the triangulation.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Centerline length, mm.
    #[arg(long, default_value_t = 600.0)]
    length: f64,
    /// Mean radius r0, mm.
    #[arg(long, default_value_t = 15.0)]
    radius: f64,
    /// Relative fold amplitude A.
    #[arg(long, default_value_t = 0.25)]
    fold_amplitude: f64,
    /// Arc length between folds, mm.
    #[arg(long, default_value_t = 20.0)]
    fold_period: f64,
    /// Close both ends with hemispherical caps: a watertight tube.
    #[arg(long)]
    closed: bool,
    #[command(flatten)]
    out: OutputArgs,
}

#[derive(clap::Args)]
struct HelixArgs {
    /// Helix radius a.
    #[arg(long, default_value_t = 25.0)]
    a: f64,
    /// Helix pitch parameter b (the rise per revolution is 2πb).
    #[arg(long, default_value_t = 12.0)]
    b: f64,
    /// Tube radius r.
    #[arg(long, default_value_t = 5.0)]
    radius: f64,
    /// Number of turns.
    #[arg(long, default_value_t = 2.0)]
    turns: f64,
    /// Approximate number of triangles.
    #[arg(long, default_value_t = 20_000)]
    triangles: usize,
    /// Irregular, CT-like triangulation (an iso-surface of the distance field) instead of
    /// ring-by-ring.
    #[arg(long)]
    irregular: bool,
    /// Seed of the irregular triangulation's grid offset.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Close both ends with hemispherical caps: a watertight tube (irregular only).
    #[arg(long, requires = "irregular", conflicts_with = "blind")]
    closed: bool,
    /// Close the far end (t = 2π turns) with a hemispherical cap: a blind-ended tube
    /// (irregular only).
    #[arg(long, requires = "irregular")]
    blind: bool,
    #[command(flatten)]
    out: OutputArgs,
}

pub fn run(args: Args) -> Result<()> {
    match args.shape {
        Shape::Helix(h) => {
            let params = HelixParams {
                a: h.a,
                b: h.b,
                radius: h.radius,
                turns: h.turns,
                triangles: h.triangles,
                seed: h.seed,
            };
            let progress =
                Progress::start(format!("generating {}", h.out.output.display()), h.out.quiet);
            let tube = match (h.irregular, h.closed, h.blind) {
                (false, ..) => structured_helix(&params)?,
                (true, true, _) => capped_helix(&params, Caps::Closed)?,
                (true, _, true) => capped_helix(&params, Caps::Blind)?,
                (true, false, false) => irregular_helix(&params)?,
            };
            drop(progress);
            write(&tube, &h.out)
        }
        Shape::Colon(c) => {
            let params = ColonParams {
                triangles: c.triangles,
                seed: c.seed,
                length: c.length,
                radius: c.radius,
                fold_amplitude: c.fold_amplitude,
                fold_period: c.fold_period,
            };
            let progress =
                Progress::start(format!("generating {}", c.out.output.display()), c.out.quiet);
            let tube = if c.closed { closed_colon(&params)? } else { colon(&params)? };
            drop(progress);
            write(&tube, &c.out)
        }
    }
}

fn write(tube: &Tube, out: &OutputArgs) -> Result<()> {
    let (output, truth, quiet) = (&out.output, out.truth.as_deref(), out.quiet);
    write_mesh(output, &tube.mesh).with_context(|| format!("writing {}", output.display()))?;
    if !quiet {
        let (v, t) = (tube.mesh.vertex_count(), tube.mesh.face_count());
        println!("{}: {v} vertices, {t} triangles", output.display());
    }
    if let Some(path) = truth {
        lumen_io::write_atomic(path, |w| w.write_all(tube.truth.to_csv_string().as_bytes()))
            .with_context(|| format!("writing {}", path.display()))?;
        if !quiet {
            println!("{}: {} truth points", path.display(), tube.truth.points.len());
        }
    }
    Ok(())
}
