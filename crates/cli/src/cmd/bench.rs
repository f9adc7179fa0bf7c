//! `lumen bench [--triangles N]`: stage times, end to end, throughput and peak memory on a
//! lumen-synth colon.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use anyhow::{bail, Context, Result};
use lumen_centerline::{extract_with_topology, Method, Options};
use lumen_io::{read_mesh, write_centerline, InputCounts};
use lumen_mesh::Topology;
use lumen_synth::{colon, ColonParams};

use super::{bench_baseline, bench_volume};

/// Arguments of `lumen bench`.
#[derive(clap::Args)]
#[command(after_help = "Examples:\n  lumen bench\n  lumen bench --triangles 4000000 --runs 7\n  \
                        lumen bench --volume --runs 5 --kimimaro /path/to/venv/bin/python\n  \
                        lumen bench --baseline ../lumen-8120c6c/target/release/lumen --runs 11")]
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
}

pub fn run(args: Args) -> Result<()> {
    if let Some(mesh) = &args.measure {
        return measure(mesh, args.runs);
    }
    if let Some(volume) = &args.measure_volume {
        return bench_volume::measure(volume);
    }
    if let Some(baseline) = &args.baseline {
        return bench_baseline::run(baseline, &args.cache, args.runs);
    }
    if args.volume {
        let kimimaro = args.kimimaro.as_deref();
        return bench_volume::run(&args.cache, args.dims, args.seed, args.runs, kimimaro);
    }
    let mesh = cached_colon(&args)?;
    let stl = mesh.with_extension("stl");
    let exe = std::env::current_exe()?;
    // The stages run in a child process so that its peak memory is the pipeline's alone,
    // not the generator's.
    let status = Command::new(&exe)
        .args(["bench", "--runs", &args.runs.to_string(), "--measure"])
        .arg(&mesh)
        .status()?;
    if !status.success() {
        bail!("the measuring process failed ({status})");
    }
    println!();
    println!("whole process (`lumen extract MESH -o OUT.csv`), median of {} runs:", args.runs);
    for input in [&mesh, &stl] {
        let out = std::env::temp_dir().join(format!("lumen-bench-{}.csv", std::process::id()));
        let times: Vec<Duration> = (0..args.runs)
            .map(|_| {
                let start = Instant::now();
                let status = Command::new(&exe)
                    .arg("extract")
                    .arg(input)
                    .arg("-o")
                    .arg(&out)
                    .arg("--quiet")
                    .status()?;
                if !status.success() {
                    bail!("lumen extract {} failed ({status})", input.display());
                }
                Ok(start.elapsed())
            })
            .collect::<Result<_>>()?;
        let _ = std::fs::remove_file(&out);
        println!(
            "  {:<44} {:>9.1} ms",
            input.file_name().unwrap().to_string_lossy(),
            ms(median(times))
        );
    }
    Ok(())
}

/// Generates the colon (PLY and STL) on first use.
fn cached_colon(args: &Args) -> Result<PathBuf> {
    std::fs::create_dir_all(&args.cache)
        .with_context(|| format!("creating {}", args.cache.display()))?;
    let ply = args.cache.join(format!("colon_{}_s{}.ply", args.triangles, args.seed));
    let stl = ply.with_extension("stl");
    if !ply.exists() || !stl.exists() {
        eprintln!("generating {} (first use)...", ply.display());
        let tube = colon(&ColonParams {
            triangles: args.triangles,
            seed: args.seed,
            ..Default::default()
        })?;
        lumen_io::write_mesh(&ply, &tube.mesh)?;
        lumen_io::write_mesh(&stl, &tube.mesh)?;
    }
    Ok(ply)
}

fn measure(path: &Path, runs: usize) -> Result<()> {
    let bytes = std::fs::metadata(path)?.len();
    let mut load = Vec::new();
    let mut topo = Vec::new();
    let mut sections = Vec::new();
    let mut paper = Vec::new();
    let mut write = Vec::new();
    let mut total = Vec::new();
    let out = std::env::temp_dir().join(format!("lumen-bench-{}.csv", std::process::id()));
    let mut triangles = 0;
    for _ in 0..runs.max(1) {
        let t0 = Instant::now();
        let mesh = read_mesh(path)?;
        let t1 = Instant::now();
        let topology = Topology::build(&mesh)?;
        let t2 = Instant::now();
        let centerline = extract_with_topology(&mesh, &topology, &Options::default())?;
        let t3 = Instant::now();
        let input = InputCounts {
            vertices: mesh.vertex_count(),
            triangles: mesh.face_count(),
            frame: None,
        };
        write_centerline(&out, &centerline, &input)?;
        let t4 = Instant::now();
        let paper_options = Options { method: Method::Paper, ..Options::default() };
        extract_with_topology(&mesh, &topology, &paper_options)?;
        paper.push(t4.elapsed());
        triangles = mesh.face_count();
        drop((mesh, topology));
        load.push(t1 - t0);
        topo.push(t2 - t1);
        sections.push(t3 - t2);
        write.push(t4 - t3);
        total.push(t4 - t0);
    }
    let _ = std::fs::remove_file(&out);
    let e2e = median(total);
    println!(
        "{} ({triangles} triangles, {:.1} MB), {} threads, median of {runs} runs:",
        path.display(),
        bytes as f64 / 1e6,
        rayon::current_num_threads()
    );
    println!("  {:<28} {:>9}", "stage", "ms");
    let load_ms = ms(median(load));
    println!("  {:<28} {:>9.1}   ({:.2} GB/s)", "load PLY", load_ms, bytes as f64 / load_ms / 1e6);
    println!("  {:<28} {:>9.1}", "topology", ms(median(topo)));
    println!("  {:<28} {:>9.1}", "centerline (default)", ms(median(sections)));
    println!("  {:<28} {:>9.1}", "centerline (--method paper)", ms(median(paper)));
    println!("  {:<28} {:>9.1}", "write CSV", ms(median(write)));
    println!("  {:<28} {:>9.1}", "end to end", ms(e2e));
    println!(
        "  {:<28} {:>9.2} M/s",
        "triangles per second",
        triangles as f64 / e2e.as_secs_f64() / 1e6
    );
    if let Some(kb) = peak_rss_kb() {
        println!("  {:<28} {:>9.1} MB", "peak resident memory", kb as f64 / 1024.0);
    }
    Ok(())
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

pub(super) fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

pub(super) fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// VmHWM from /proc (Linux); elsewhere nothing is printed.
pub(super) fn peak_rss_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}
