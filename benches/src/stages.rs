//! The stage benchmark (`lumen bench`): a lumen-synth colon read, its topology built, its
//! centerline extracted by both methods and written, each timed; the whole process timed
//! from outside. The tables are printed as they are measured (a run takes minutes).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use lumen_centerline::{extract_with_topology, Method, Options};
use lumen_io::{read_mesh, write_centerline, InputCounts};
use lumen_mesh::Topology;
use lumen_synth::{colon, ColonParams};

use crate::timing::{fail, median, ms, peak_rss_kb, Context, Result, Table};

/// Generates the colon (PLY and STL) on first use.
pub fn cached_colon(cache: &Path, triangles: usize, seed: u64) -> Result<PathBuf> {
    std::fs::create_dir_all(cache).with_context(|| format!("creating {}", cache.display()))?;
    let ply = cache.join(format!("colon_{}_s{}.ply", triangles, seed));
    let stl = ply.with_extension("stl");
    if !ply.exists() || !stl.exists() {
        eprintln!("generating {} (first use)...", ply.display());
        let tube = colon(&ColonParams { triangles, seed, ..Default::default() })?;
        lumen_io::write_mesh(&ply, &tube.mesh)?;
        lumen_io::write_mesh(&stl, &tube.mesh)?;
    }
    Ok(ply)
}

/// Times each stage on the mesh at `path`, `runs` times, and prints their medians, the
/// throughput and the peak memory of this process.
pub fn measure(path: &Path, runs: usize, markdown: bool) -> Result<()> {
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
        let input = InputCounts::of(&mesh, None);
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
    let title = format!(
        "{} ({triangles} triangles, {:.1} MB), {} threads, median of {runs} runs:",
        path.display(),
        bytes as f64 / 1e6,
        rayon::current_num_threads()
    );
    let table = Table::start(markdown, &title, &["stage", "ms", ""], &[28, 9, 0]);
    let row = |stage: &str, ms: f64, note: String| {
        table.row(&[stage.to_string(), format!("{ms:.1}"), note]);
    };
    let load_ms = ms(median(load));
    row("load PLY", load_ms, format!("{:.2} GB/s", bytes as f64 / load_ms / 1e6));
    row("topology", ms(median(topo)), String::new());
    row("centerline (default)", ms(median(sections)), String::new());
    row("centerline (--method paper)", ms(median(paper)), String::new());
    row("write CSV", ms(median(write)), String::new());
    let rate = triangles as f64 / e2e.as_secs_f64() / 1e6;
    row("end to end", ms(e2e), format!("{rate:.2} M triangles/s"));
    if let Some(kb) = peak_rss_kb() {
        let peak = format!("peak resident memory {:.1} MB", kb as f64 / 1024.0);
        table.row(&["memory".into(), String::new(), peak]);
    }
    Ok(())
}

/// The whole `exe extract INPUT -o OUT.csv --quiet` process for each input, median of `runs`.
pub fn whole_process(exe: &Path, inputs: &[&Path], runs: usize, markdown: bool) -> Result<()> {
    let title = format!("whole process (`lumen extract MESH -o OUT.csv`), median of {runs} runs:");
    let table = Table::start(markdown, &title, &["input", "ms"], &[44, 9]);
    for input in inputs {
        let out = std::env::temp_dir().join(format!("lumen-bench-{}.csv", std::process::id()));
        let times: Vec<Duration> = (0..runs)
            .map(|_| {
                let start = Instant::now();
                let status = Command::new(exe)
                    .arg("extract")
                    .arg(input)
                    .arg("-o")
                    .arg(&out)
                    .arg("--quiet")
                    .status()?;
                if !status.success() {
                    return Err(fail(format!(
                        "lumen extract {} failed ({status})",
                        input.display()
                    )));
                }
                Ok(start.elapsed())
            })
            .collect::<Result<_>>()?;
        let _ = std::fs::remove_file(&out);
        let name = input.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        table.row(&[name, format!("{:.1}", ms(median(times)))]);
    }
    Ok(())
}
