//! `lumen synth helix|colon|y|tree|hairpin ... -o mesh.ply [--truth truth.csv]`

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Subcommand;
use lumen_io::{write_mesh, MeshEncoding};
use lumen_synth::{
    binary_tree, capped_helix, closed_colon, colon, hairpin, irregular_helix, structured_helix,
    y_bifurcation, Caps, ColonParams, HairpinParams, HelixParams, SynthError, TreeParams, TreeTube,
    Tube, YParams,
};
use lumen_synth::{voxelize, Truth, VoxelGrid};
use lumen_volume::{write_volume, Frame, Volume, VolumeFormat, VoxelData};

use crate::exit::BadInput;
use crate::progress::Progress;

/// Arguments of `lumen synth`.
#[derive(clap::Args)]
#[command(
    after_help = "Examples:\n  lumen synth helix --irregular --triangles 100000 -o helix.ply --truth t.csv\n  \
                        lumen synth colon --closed --triangles 1000000 --seed 1 -o colon.ply\n  \
                        lumen synth tree --triangles 100000 -o tree.ply --truth tree.csv"
)]
pub struct Args {
    #[command(subcommand)]
    shape: Shape,
}

#[derive(Subcommand)]
enum Shape {
    /// A helical tube r(t) = (a cos t, a sin t, b t), open at both ends.
    #[command(
        after_help = "Examples:\n  lumen synth helix --triangles 20000 -o helix.ply --truth truth.csv\n  \
                            lumen synth helix --irregular --triangles 100000 -o helix_mc.ply\n  \
                            lumen synth helix --volume helix.nii.gz --spacing 0.6,0.6,0.8 --oblique 30 --truth truth.csv"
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
    /// A Y bifurcation: a parent tube splitting at a junction into two children, the union
    /// of the tubes meshed CT-like; open (3 boundary loops) or closed.
    #[command(
        after_help = "Examples:\n  lumen synth y --triangles 50000 -o y.ply --truth y_truth.csv\n  \
                            lumen synth y --angle 110 --ratio 0.9 --ratio2 0.6 --bend 30 --closed -o y.ply"
    )]
    Y(YArgs),
    /// A three-level binary tree: root, 2 children, 4 grandchildren, each level's bifurcation
    /// plane turned 90 degrees; open (1 inlet and 4 outlets) or closed.
    #[command(
        after_help = "Examples:\n  lumen synth tree --triangles 100000 -o tree.ply --truth tree_truth.csv\n  \
                            lumen synth tree --angle 90 --ratio 0.7 --closed -o tree.ply"
    )]
    Tree(TreeArgs),
    /// A hairpin: a tube folded back on itself, a thin tunnel joining its two legs (one
    /// handle, as where two loops of a bowel touch); open (2 boundary loops) or closed.
    #[command(
        after_help = "Examples:\n  lumen synth hairpin --closed --triangles 50000 -o hairpin.ply --truth truth.csv\n  \
                            lumen synth hairpin --tunnel-ratio 0.6 --bend-radius 8 -o hairpin.ply"
    )]
    Hairpin(HairpinArgs),
}

/// Where a synthetic tube goes.
#[derive(clap::Args)]
struct OutputArgs {
    /// Output mesh: .ply (binary) or .stl.
    #[arg(short, long, required_unless_present = "volume")]
    output: Option<PathBuf>,
    #[command(flatten)]
    phantom: PhantomArgs,
    /// Also write the true centerline as CSV (x,y,z,radius,arc_length; a tree adds branch and
    /// parent, -1 for the root).
    #[arg(long)]
    truth: Option<PathBuf>,
    /// Print nothing on success.
    #[arg(short, long)]
    quiet: bool,
}

/// A voxelized phantom of the tube instead of (or beside) its mesh.
#[derive(clap::Args)]
struct PhantomArgs {
    /// Write the tube as a label volume: .nii, .nii.gz, .nrrd or .mha (in the file's own
    /// frame: RAS for NIfTI, LPS for the others, the truth CSV in the same coordinates).
    #[arg(long, value_name = "OUT")]
    volume: Option<PathBuf>,
    /// Voxel size along i, j, k (one value for all three).
    #[arg(long, value_name = "SX,SY,SZ", default_value = "0.5", value_parser = parse_spacing, requires = "volume")]
    spacing: [f64; 3],
    /// Turn the voxel grid by DEG about the world's (1, 1, 1) axis.
    #[arg(long, value_name = "DEG", default_value_t = 0.0, requires = "volume")]
    oblique: f64,
    /// The tube's label value.
    #[arg(long, value_name = "N", default_value_t = 1, requires = "volume")]
    label: u8,
    /// Balls of other labels (N+1, N+2, ...) beside the tube.
    #[arg(long, value_name = "K", default_value_t = 0, requires = "volume")]
    distractors: usize,
}

fn parse_spacing(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<f64> = s
        .split(',')
        .map(|p| p.trim().parse::<f64>().map_err(|_| format!("`{s}`: not SX,SY,SZ")))
        .collect::<Result<_, _>>()?;
    match parts[..] {
        [x] => Ok([x; 3]),
        [x, y, z] => Ok([x, y, z]),
        _ => Err(format!("`{s}`: give one spacing or three, SX,SY,SZ")),
    }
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

#[derive(clap::Args)]
struct YArgs {
    /// Parent tube radius.
    #[arg(long, default_value_t = 5.0)]
    radius: f64,
    /// Parent centerline length, inlet to junction.
    #[arg(long, default_value_t = 40.0)]
    length: f64,
    /// How far the parent bends over its length, degrees (0: straight).
    #[arg(long, default_value_t = 0.0)]
    bend: f64,
    /// Full angle between the children's axes, degrees, in (10, 170).
    #[arg(long, default_value_t = 70.0)]
    angle: f64,
    /// Child radius over parent radius, in (0.3, 1].
    #[arg(long, default_value_t = 0.8)]
    ratio: f64,
    /// The second child's ratio, if it differs.
    #[arg(long)]
    ratio2: Option<f64>,
    /// Centerline length of each child, junction to outlet.
    #[arg(long, default_value_t = 32.0)]
    child_length: f64,
    /// Approximate number of triangles.
    #[arg(long, default_value_t = 50_000)]
    triangles: usize,
    /// Seed of the triangulation's grid rotation and offset.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Close the inlet and outlets with hemispherical caps: a watertight surface.
    #[arg(long)]
    closed: bool,
    #[command(flatten)]
    out: OutputArgs,
}

#[derive(clap::Args)]
struct TreeArgs {
    /// Root tube radius.
    #[arg(long, default_value_t = 5.0)]
    radius: f64,
    /// Root centerline length, inlet to junction.
    #[arg(long, default_value_t = 40.0)]
    length: f64,
    /// Full angle between the children's axes at every junction, degrees, in (10, 170).
    #[arg(long, default_value_t = 70.0)]
    angle: f64,
    /// Child radius over parent radius, per level, in (0.3, 1].
    #[arg(long, default_value_t = 0.8)]
    ratio: f64,
    /// Child length over parent length, per level, in [0.3, 3].
    #[arg(long, default_value_t = 0.8)]
    length_ratio: f64,
    /// Approximate number of triangles.
    #[arg(long, default_value_t = 100_000)]
    triangles: usize,
    /// Seed of the triangulation's grid rotation and offset.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Close the inlet and outlets with hemispherical caps: a watertight surface.
    #[arg(long)]
    closed: bool,
    #[command(flatten)]
    out: OutputArgs,
}

#[derive(clap::Args)]
struct HairpinArgs {
    /// Tube radius.
    #[arg(long, default_value_t = 5.0)]
    radius: f64,
    /// Centerline length of each leg.
    #[arg(long, default_value_t = 40.0)]
    leg_length: f64,
    /// Centerline radius of the half-turn joining the legs, at least 1.5 tube radii.
    #[arg(long, default_value_t = 10.0)]
    bend_radius: f64,
    /// Tunnel radius over tube radius, in [0.2, 0.8].
    #[arg(long, default_value_t = 0.4)]
    tunnel_ratio: f64,
    /// Approximate number of triangles.
    #[arg(long, default_value_t = 50_000)]
    triangles: usize,
    /// Seed of the triangulation's grid rotation and offset.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Close both ends with hemispherical caps: a watertight surface of genus 1.
    #[arg(long)]
    closed: bool,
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
            let tube = generating(first_output(&h.out)?, h.out.quiet, || {
                match (h.irregular, h.closed, h.blind) {
                    (false, ..) => structured_helix(&params),
                    (true, true, _) => capped_helix(&params, Caps::Closed),
                    (true, _, true) => capped_helix(&params, Caps::Blind),
                    (true, false, false) => irregular_helix(&params),
                }
            })?;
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
            let tube = generating(first_output(&c.out)?, c.out.quiet, || {
                if c.closed {
                    closed_colon(&params)
                } else {
                    colon(&params)
                }
            })?;
            write(&tube, &c.out)
        }
        Shape::Y(y) => {
            let params = YParams {
                radius: y.radius,
                length: y.length,
                bend: y.bend,
                angle: y.angle,
                ratios: [y.ratio, y.ratio2.unwrap_or(y.ratio)],
                child_length: y.child_length,
                triangles: y.triangles,
                seed: y.seed,
                closed: y.closed,
            };
            let tree = generating(first_output(&y.out)?, y.out.quiet, || y_bifurcation(&params))?;
            write_tree(&tree, &y.out)
        }
        Shape::Tree(t) => {
            let params = TreeParams {
                radius: t.radius,
                length: t.length,
                angle: t.angle,
                ratio: t.ratio,
                length_ratio: t.length_ratio,
                triangles: t.triangles,
                seed: t.seed,
                closed: t.closed,
            };
            let tree = generating(first_output(&t.out)?, t.out.quiet, || binary_tree(&params))?;
            write_tree(&tree, &t.out)
        }
        Shape::Hairpin(h) => {
            let params = HairpinParams {
                radius: h.radius,
                leg_length: h.leg_length,
                bend_radius: h.bend_radius,
                tunnel_ratio: h.tunnel_ratio,
                triangles: h.triangles,
                seed: h.seed,
                closed: h.closed,
            };
            let tube = generating(first_output(&h.out)?, h.out.quiet, || hairpin(&params))?;
            write(&tube, &h.out)
        }
    }
}

/// Runs a generator with a spinner naming its output.
fn generating<T>(
    output: &Path,
    quiet: bool,
    f: impl FnOnce() -> Result<T, SynthError>,
) -> Result<T> {
    let _progress = Progress::start(format!("generating {}", output.display()), quiet);
    Ok(f()?)
}

/// The first output named: the mesh, else the volume. The mesh's format is checked here,
/// before anything is made: the volume (its format checked before it is voxelized) is
/// written first, and must not be left behind by a mesh that cannot be.
fn first_output(out: &OutputArgs) -> Result<&Path> {
    if let Some(path) = &out.output {
        if MeshEncoding::for_path(path).is_none() {
            let written = ".ply, .stl, .obj or .vtp";
            return Err(BadInput(format!(
                "-o {}: not a mesh format lumen writes ({written})",
                path.display()
            ))
            .into());
        }
    }
    Ok(out.output.as_deref().or(out.phantom.volume.as_deref()).expect("clap requires one"))
}

fn write(tube: &Tube, out: &OutputArgs) -> Result<()> {
    write_phantom(std::slice::from_ref(&tube.truth), out)?;
    let truth = || tube.truth.to_csv_string();
    write_outputs(&tube.mesh, truth, tube.truth.points.len(), out)
}

fn write_tree(tree: &TreeTube, out: &OutputArgs) -> Result<()> {
    write_phantom(&tree.branches, out)?;
    let points = tree.branches.iter().map(|t| t.len()).sum();
    write_outputs(&tree.mesh, || tree.to_csv_string(), points, out)
}

/// The voxelized phantom, if asked for, in its format's own frame.
fn write_phantom(truths: &[Truth], out: &OutputArgs) -> Result<()> {
    let p = &out.phantom;
    let Some(path) = &p.volume else { return Ok(()) };
    let format = VolumeFormat::from_path(path).ok_or_else(|| {
        BadInput(format!("--volume {}: not .nii, .nii.gz, .nrrd or .mha", path.display()))
    })?;
    let grid = VoxelGrid {
        spacing: p.spacing,
        oblique_degrees: p.oblique,
        label: p.label,
        distractors: p.distractors,
        seed: 1,
    };
    let labels = generating(path, out.quiet, || voxelize(truths, &grid))?;
    let frame = if format == VolumeFormat::Nifti { Frame::Ras } else { Frame::Lps };
    let [nx, ny, nz] = labels.dims;
    let volume = Volume {
        dims: labels.dims,
        index_to_world: labels.index_to_world,
        frame,
        data: VoxelData::from_u8(labels.labels),
        segments: Vec::new(),
    };
    write_volume(path, &volume).with_context(|| format!("writing {}", path.display()))?;
    if !out.quiet {
        println!("{}: {nx} x {ny} x {nz} voxels ({})", path.display(), frame.name());
    }
    Ok(())
}

/// Writes the mesh and, if asked, the truth CSV (made only then).
fn write_outputs(
    mesh: &lumen_mesh::Mesh,
    truth_csv: impl Fn() -> String,
    truth_points: usize,
    out: &OutputArgs,
) -> Result<()> {
    let (truth, quiet) = (out.truth.as_deref(), out.quiet);
    if let Some(output) = &out.output {
        write_mesh(output, mesh).with_context(|| format!("writing {}", output.display()))?;
        if !quiet {
            let (v, t) = (mesh.vertex_count(), mesh.face_count());
            println!("{}: {v} vertices, {t} triangles", output.display());
        }
    }
    if let Some(path) = truth {
        lumen_io::write_atomic(path, |w| w.write_all(truth_csv().as_bytes()))
            .with_context(|| format!("writing {}", path.display()))?;
        if !quiet {
            println!("{}: {truth_points} truth points", path.display());
        }
    }
    Ok(())
}
