//! `lumen bench [--triangles N]`: stage times, end to end, throughput and peak memory on a
//! lumen-synth colon.

use std::path::PathBuf;
use std::process::Command;

use anyhow::{bail, Result};
use lumen_benches::{baseline, stages, volume_run};

use crate::exit::BadInput;

/// Arguments of `lumen bench`.
#[derive(clap::Args)]
#[command(after_help = "Examples:\n  lumen bench\n  lumen bench --triangles 4000000 --runs 7\n  \
                        lumen bench --volume --runs 5 --kimimaro /path/to/venv/bin/python\n  \
                        lumen bench --baseline ../lumen-8120c6c/target/release/lumen --runs 11\n  \
                        lumen bench --markdown >> docs/performance.md")]
pub struct Args {
    /// Triangles of the colon-like mesh.
    #[arg(long, default_value_t = 1_000_000)]
    triangles: usize,
    /// Seed of the colon's random centerline.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Timed runs per stage; medians are reported.
    #[arg(long, default_value_t = 5)]
    runs: usize,
    /// Where generated meshes are kept between runs.
    #[arg(long, default_value = "bench-cache")]
    cache: PathBuf,
    /// Measure an existing mesh instead of generating one (used for the child process).
    #[arg(long, hide = true)]
    measure: Option<PathBuf>,
    /// Benchmark a 512 x 512 x 400 label volume holding a colon instead (NIfTI, gzipped and
    /// not): stage times, the whole `lumen extract` process, peak memory.
    #[arg(long)]
    volume: bool,
    /// With --volume: the volume's voxels along i, j and k.
    #[arg(long, value_name = "NX,NY,NZ", default_value = "512,512,400", value_parser = parse_dims, requires = "volume")]
    dims: [usize; 3],
    /// With --volume: also time kimimaro on the same mask with this Python (one with
    /// kimimaro and nibabel installed).
    #[arg(long, value_name = "PYTHON", requires = "volume")]
    kimimaro: Option<PathBuf>,
    /// Compare this build with another `lumen` program (say the build of an older commit):
    /// whole-process times of both, interleaved, on 1M colons (both methods), a 150k colon,
    /// and this build's STL / PLY, 4M / 1M, closed / open and Y / colon ratios, with peak
    /// memory per triangle.
    #[arg(long, value_name = "LUMEN", conflicts_with = "volume")]
    baseline: Option<PathBuf>,
    /// Measure an existing volume (used for the child process).
    #[arg(long, hide = true)]
    measure_volume: Option<PathBuf>,
    /// Print the tables as Markdown (for docs/performance.md).
    #[arg(long)]
    markdown: bool,
}

pub fn run(mut args: Args) -> Result<()> {
    // Medians of nothing are not a measurement.
    args.runs = args.runs.max(1);
    let harness = |r: lumen_benches::Result<()>| r.map_err(|e| anyhow::anyhow!(e));
    if let Some(mesh) = &args.measure {
        return harness(stages::measure(mesh, args.runs, args.markdown));
    }
    if let Some(volume) = &args.measure_volume {
        return harness(volume_run::measure(volume, args.markdown));
    }
    if let Some(baseline) = &args.baseline {
        if !baseline.is_file() {
            let message = format!("--baseline {}: no such program", baseline.display());
            return Err(BadInput(message).into());
        }
        return harness(baseline::run(baseline, &args.cache, args.runs, args.markdown));
    }
    if args.volume {
        let kimimaro = args.kimimaro.as_deref();
        let (cache, dims, seed, runs, md) =
            (&args.cache, args.dims, args.seed, args.runs, args.markdown);
        return harness(volume_run::run(cache, dims, seed, runs, kimimaro, md));
    }
    let mesh = harness_value(stages::cached_colon(&args.cache, args.triangles, args.seed))?;
    let stl = mesh.with_extension("stl");
    let exe = std::env::current_exe()?;
    // The stages run in a child process so that its peak memory is the pipeline's alone,
    // not the generator's.
    let mut child = Command::new(&exe);
    child.args(["bench", "--runs", &args.runs.to_string(), "--measure"]).arg(&mesh);
    if args.markdown {
        child.arg("--markdown");
    }
    let status = child.status()?;
    if !status.success() {
        bail!("the measuring process failed ({status})");
    }
    println!();
    harness(stages::whole_process(&exe, &[&mesh, &stl], args.runs, args.markdown))
}

fn harness_value<T>(r: lumen_benches::Result<T>) -> Result<T> {
    r.map_err(|e| anyhow::anyhow!(e))
}

fn parse_dims(s: &str) -> Result<[usize; 3], String> {
    let n: Vec<usize> = s.split(',').filter_map(|p| p.trim().parse().ok()).collect();
    match n[..] {
        [x, y, z] if x.checked_mul(y).and_then(|v| v.checked_mul(z)).is_some_and(|v| v > 0) => {
            Ok([x, y, z])
        }
        _ => Err(format!("`{s}`: give three voxel counts NX,NY,NZ")),
    }
}
