//! `lumen extract MESH -o OUT.{csv,ply,json,swc,obj}`

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use lumen_centerline::{Inlet, Method};
use lumen_io::{write_tree, InputCounts};
use lumen_pipeline::{extract_with, ExtractOptions, Pieces, Stage};

use crate::exit::BadInput;
use crate::input::{read_input, VolumeArgs};
use crate::progress::Progress;

/// Arguments of `lumen extract`.
#[derive(clap::Args)]
#[command(after_help = "Examples:\n  lumen extract data/helix_structured.ply -o helix.csv\n  \
                        lumen extract colon.stl -o colon.json --reverse\n  \
                        lumen extract colon.ply -o colon.csv --step 1.0\n  \
                        lumen extract scan.stl -o scan.csv --repair --weld-tolerance 1e-4\n  \
                        lumen extract intestine.ply -o path.csv --inlet 12.5,-40,80\n  \
                        lumen extract small_intestine.ply -o path.csv --trunk\n  \
                        lumen extract colon_segments.vtk -o path.csv --chain\n  \
                        lumen extract aorta.vtp -o aorta_cl.vtp\n  \
                        lumen extract ct_seg.nii.gz --label colon -o colon.csv --trunk\n  \
                        lumen extract levelset.mha --iso 0 -o vessel.vtp\n  \
                        lumen extract scans/ --out-dir centerlines/ --format vtp --json\n  \
                        lumen extract --list cohort.txt --num-parts 50 --part-id \
                        $SLURM_ARRAY_TASK_ID --out-dir centerlines/")]
pub struct Args {
    /// Input meshes (.ply, .stl, .obj, .vtk or .vtp, also .gz) or volumes (.nii, .nii.gz,
    /// .nrrd, .nhdr, .mha, .mhd: meshed at --label or --iso), or directories of them: more
    /// than one, or a directory, is a batch (see --out-dir).
    #[arg(required_unless_present = "list", value_name = "MESH")]
    pub(crate) meshes: Vec<PathBuf>,
    /// Batch: also every input named in FILE, one path per line (blank lines and lines
    /// starting with # skipped; relative paths from the current directory).
    #[arg(long, value_name = "FILE", requires = "out_dir")]
    pub(crate) list: Option<PathBuf>,
    /// Batch: split the inputs (after --list and directories are expanded, in order) into N
    /// contiguous shares and extract only share --part-id; every input is in exactly one
    /// share. For job arrays: `sbatch --array=0-(N-1)` with `--part-id $SLURM_ARRAY_TASK_ID`.
    #[arg(long, value_name = "N", requires_all = ["part_id", "out_dir"])]
    pub(crate) num_parts: Option<usize>,
    /// Batch: which share of --num-parts to extract, from 0.
    #[arg(long, value_name = "K", requires = "num_parts")]
    pub(crate) part_id: Option<usize>,
    /// Output centerline of a single input, format by extension: .csv, .ply, .json, .swc,
    /// .obj, .vtp or .mrk.json [default: MESH's name with `_centerline.csv`, in the current
    /// directory].
    #[arg(short, long, conflicts_with = "out_dir")]
    output: Option<PathBuf>,
    /// Batch: write each input's centerline into DIR as NAME_centerline.FORMAT, extracting
    /// the inputs in parallel and going on past failures; prints a summary table and exits
    /// with 2 if any input failed.
    #[arg(long, value_name = "DIR")]
    out_dir: Option<PathBuf>,
    /// Batch output format (an extension: csv, ply, json, swc, obj, vtp, mrk.json).
    #[arg(long, default_value = "csv", requires = "out_dir")]
    pub(crate) format: String,
    /// Batch: the summary as JSON on stdout instead of a table.
    #[arg(long, requires = "out_dir")]
    pub(crate) json: bool,
    /// Algorithm: `planar` refines the paper's sections by planar cuts normal to the
    /// centerline; `paper` is the published 3D-MCE as printed.
    #[arg(long, default_value = "planar", value_parser = parse_method)]
    method: Method,
    /// Resample the centerline at uniform arc length S (in the mesh's units).
    #[arg(long, value_name = "S")]
    step: Option<f64>,
    /// Swap inlet and outlet (by default the inlet is the larger boundary loop; with more
    /// than two loops, pick the inlet with --inlet instead).
    #[arg(long)]
    reverse: bool,
    /// Start from boundary loop N (numbered as `lumen info` lists them), or from the end
    /// nearest the point X,Y,Z.
    #[arg(long, value_name = "N|X,Y,Z", value_parser = parse_inlet)]
    inlet: Option<Inlet>,
    /// Repair what is safe to repair first: weld vertices (see --weld-tolerance), drop
    /// degenerate and duplicated faces and components under 1% of the largest one's faces;
    /// what changed is printed on stderr.
    #[arg(long)]
    repair: bool,
    /// With --repair, weld vertices closer than D (in the mesh's units) [default: 0, exact
    /// duplicates only].
    #[arg(long, value_name = "D", requires = "repair")]
    weld_tolerance: Option<f32>,
    /// Of a mesh in several pieces, extract only the largest (by default each piece over 1%
    /// of the largest one's triangles gets its own centerline, largest first, and a piece
    /// that is a tube already there, such as a doubled shell, is dropped).
    #[arg(long)]
    largest: bool,
    /// Of a mesh in several pieces, such as an organ delivered as segments: join the pieces'
    /// centerlines (each one's trunk) end to end into one path, nearest ends first; the
    /// largest piece keeps its direction.
    #[arg(long, conflicts_with = "largest")]
    chain: bool,
    /// Of a branching result, keep only the trunk: the path from the inlet to the farthest
    /// opening (boundary loop), or of a surface with none the farthest branch end, as one
    /// branch (one per piece). For a tube that is not meant to branch but whose side pouches
    /// or touching loops split the front, such as a closed bowel.
    #[arg(long)]
    trunk: bool,
    #[command(flatten)]
    volume: VolumeArgs,
    /// Print nothing on success.
    #[arg(short, long)]
    pub(crate) quiet: bool,
}

fn parse_inlet(s: &str) -> Result<Inlet, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    match parts[..] {
        [n] => n.parse().map(Inlet::Loop).map_err(|_| format!("`{s}`: not a loop number")),
        [x, y, z] => {
            let c = [x, y, z].map(|c| c.parse::<f64>().ok().filter(|c| c.is_finite()));
            match c {
                [Some(x), Some(y), Some(z)] => Ok(Inlet::Near([x, y, z])),
                _ => Err(format!("`{s}`: not a point x,y,z")),
            }
        }
        _ => Err(format!("`{s}`: give a loop number N or a point x,y,z")),
    }
}

pub fn parse_method(s: &str) -> Result<Method, String> {
    Method::from_name(s).ok_or_else(|| format!("unknown method `{s}` (known: planar, paper)"))
}

/// One input to its centerline (a batch, with --out-dir, is `batch::run`).
pub fn run(args: Args) -> Result<()> {
    args.options().validate()?;
    let [mesh] = &args.meshes[..] else {
        return Err(BadInput(
            "several inputs are a batch: give --out-dir DIR for their centerlines".into(),
        )
        .into());
    };
    if mesh.is_dir() {
        return Err(BadInput(format!(
            "{} is a directory: give --out-dir DIR for its centerlines",
            mesh.display()
        ))
        .into());
    }
    let output = args.output.clone().unwrap_or_else(|| lumen_pipeline::output_name(mesh, "csv"));
    let report = extract_file(&args, mesh, &output)?;
    if !args.quiet {
        for note in &report.notes {
            eprintln!("{note}");
        }
        println!("{}", report.line(mesh, &output, args.method));
    }
    Ok(())
}

impl Args {
    /// The batch's output directory, if this is a batch.
    pub fn out_dir(&self) -> Option<&Path> {
        self.out_dir.as_deref()
    }
}

/// What one extraction produced, for the summary line or the batch table.
pub struct Report {
    pub branches: usize,
    pub junctions: usize,
    pub points: usize,
    pub length: f64,
    pub millis: f64,
    /// Pieces, when the mesh was in several.
    pieces: Option<Pieces>,
    /// Warnings and what a repair changed, for stderr.
    pub notes: Vec<String>,
}

impl Report {
    /// The line `lumen extract` prints for a single input.
    fn line(&self, mesh: &Path, output: &Path, method: Method) -> String {
        let branches = match self.branches {
            1 => String::new(),
            n => format!("{n} branches, {} junctions, ", self.junctions),
        };
        let what = match &self.pieces {
            None => format!("{branches}{} points", self.points),
            Some(p) => format!(
                "{} centerlines of {} pieces ({branches}{} points; pieces of {} triangles; {} tiny \
                 skipped{}{})",
                if p.chained { 1 } else { p.sizes.len() - p.doubled },
                p.sizes.len() + p.tiny,
                self.points,
                p.sizes.iter().map(|s| s.to_string()).collect::<Vec<_>>().join(", "),
                p.tiny,
                match p.doubled {
                    0 => String::new(),
                    d => format!("; {d} doubling a tube already there, dropped"),
                },
                if p.chained { "; chained" } else { "" },
            ),
        };
        format!(
            "{}: {what}, length {:.3}, method {method}, in {:.0} ms -> {}",
            mesh.display(),
            self.length,
            self.millis,
            output.display()
        )
    }
}

impl Args {
    /// The library's options.
    pub fn options(&self) -> ExtractOptions {
        ExtractOptions {
            method: self.method,
            reverse: self.reverse,
            inlet: self.inlet,
            repair: self.repair,
            weld_tolerance: self.weld_tolerance,
            largest: self.largest,
            chain: self.chain,
            trunk: self.trunk,
            step: self.step,
        }
    }
}

/// Reads, repairs if asked, extracts and writes one mesh's centerline.
pub fn extract_file(args: &Args, mesh_path: &Path, output: &Path) -> Result<Report> {
    refuse_overwriting_input(mesh_path, output)?;
    let batch = args.out_dir.is_some();
    let quiet = args.quiet || batch;
    let start = Instant::now();
    let progress = Progress::start(format!("reading {}", mesh_path.display()), quiet);
    let read = read_input(mesh_path, &args.volume)?;
    let input = InputCounts::of(&read.mesh, read.frame.map(|f| f.name()));
    let done = extract_with(&read.mesh, &args.options(), &mut |stage| match stage {
        Stage::Repairing => progress.stage(format!("repairing {}", mesh_path.display())),
        Stage::Extracting(n) => {
            progress.stage(format!("extracting the centerline of {n} triangles"))
        }
    })
    .with_context(|| format!("extracting {}", mesh_path.display()))?;
    let notes = done.notes();
    progress.stage(format!("writing {}", output.display()));
    let tree = &done.tree;
    write_tree(output, tree, &input).with_context(|| format!("writing {}", output.display()))?;
    drop(progress);
    let report = Report {
        branches: tree.len(),
        junctions: tree.junctions.len(),
        points: tree.point_count(),
        length: tree.length(),
        millis: start.elapsed().as_secs_f64() * 1e3,
        pieces: done.pieces,
        notes,
    };
    // A single run ends here: handing ~80 bytes per triangle back to the allocator one buffer
    // at a time would only cost time the kernel spends again when it reclaims the process.
    if !batch {
        std::mem::forget((read, done.scratch));
    }
    Ok(report)
}

/// Refuses an output path that is an input file.
pub(crate) fn refuse_overwriting_input(input: &Path, output: &Path) -> Result<()> {
    let same = match (input.canonicalize(), output.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    };
    if same {
        return Err(BadInput(format!(
            "output {} is an input; choose another path with -o",
            output.display()
        ))
        .into());
    }
    Ok(())
}
