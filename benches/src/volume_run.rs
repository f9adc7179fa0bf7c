//! The volume benchmark (`lumen bench --volume`): a CT-sized label volume holding a colon, from `.nii.gz` and `.nii`
//! to a centerline: where the time goes, the whole process, peak memory, and kimimaro on the
//! same mask side by side.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use crate::timing::{fail, Context, Result};
use lumen_centerline::{extract_tree_with_topology, CenterlineTree, Options};
use lumen_mesh::Topology;
use lumen_synth::ct_colon;
use lumen_volume::{
    read_volume, surface, write_volume, Frame, ReadOptions, Selection, Volume, VoxelData,
};

use crate::timing::{median, ms, peak_rss_kb, Table};

/// The script that times kimimaro, built in: the binary runs it from anywhere (a path from
/// the build's source tree went stale when this harness moved crates).
const KIMIMARO: &str = include_str!("../scripts/kimimaro_skeleton.py");

/// The colon fills about 1.5% of the benchmark volume's voxels.
const FILL: f64 = 0.015;

/// Runs the volume benchmark: `runs` interleaved runs of each whole process.
pub fn run(
    cache: &Path,
    dims: [usize; 3],
    seed: u64,
    runs: usize,
    kimimaro: Option<&Path>,
    markdown: bool,
) -> Result<()> {
    let gz = cached_volume(cache, dims, seed)?;
    let raw = gz.with_extension("").with_extension("nii");
    let exe = std::env::current_exe()?;
    for input in [&gz, &raw] {
        let mut child = Command::new(&exe);
        child.args(["bench", "--measure-volume"]).arg(input);
        if markdown {
            child.arg("--markdown");
        }
        let status = child.status()?;
        if !status.success() {
            return Err(fail(format!("the measuring process failed ({status})")));
        }
    }
    println!();
    let title = format!(
        "whole process (`lumen extract VOLUME --label 1 -o OUT.csv`), median of {runs} runs, \
         interleaved:"
    );
    let out = std::env::temp_dir().join(format!("lumen-bench-volume-{}.csv", std::process::id()));
    let mut times = vec![Vec::new(); 2];
    let mut kimi: Vec<Duration> = Vec::new();
    let mut kimi_inner: Vec<f64> = Vec::new();
    for _ in 0..runs.max(1) {
        for (k, input) in [&gz, &raw].into_iter().enumerate() {
            let start = Instant::now();
            let status = Command::new(&exe)
                .arg("extract")
                .arg(input)
                .args(["--label", "1", "--quiet", "-o"])
                .arg(&out)
                .status()?;
            if !status.success() {
                return Err(fail(format!("lumen extract {} failed ({status})", input.display())));
            }
            times[k].push(start.elapsed());
        }
        if let Some(python) = kimimaro {
            let start = Instant::now();
            let output = Command::new(python).arg("-c").arg(KIMIMARO).arg(&gz).arg("1").output()?;
            if !output.status.success() {
                return Err(fail(format!(
                    "kimimaro failed: {}",
                    String::from_utf8_lossy(&output.stderr)
                )));
            }
            kimi.push(start.elapsed());
            let line: serde_json::Value = serde_json::from_slice(&output.stdout)
                .context("kimimaro's script printed no JSON")?;
            kimi_inner.push(line["skeletonize_s"].as_f64().unwrap_or(f64::NAN));
        }
    }
    let _ = std::fs::remove_file(&out);
    let (t_gz, t_raw) = (ms(median(times[0].clone())), ms(median(times[1].clone())));
    let table = Table::start(markdown, &title, &["input", "ms", ""], &[44, 10, 0]);
    let name =
        |p: &Path| p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    table.row(&[name(&gz), format!("{t_gz:.1}"), String::new()]);
    table.row(&[name(&raw), format!("{t_raw:.1}"), String::new()]);
    if kimimaro.is_some() {
        let t_kimi = ms(median(kimi));
        kimi_inner.sort_by(f64::total_cmp);
        let inner = 1e3 * kimi_inner[kimi_inner.len() / 2];
        let alone = format!("skeletonize alone {inner:.1} ms");
        table.row(&["kimimaro, .nii.gz".into(), format!("{t_kimi:.1}"), alone]);
        let ratios = format!(
            "{:.1} (.nii.gz), {:.1} (.nii); skeletonize alone / lumen .nii.gz: {:.1}",
            t_kimi / t_gz,
            t_kimi / t_raw,
            inner / t_gz
        );
        table.row(&["kimimaro / lumen".into(), String::new(), ratios]);
    }
    Ok(())
}

/// Stage times of one volume in this process: read (and inflate), surface, centerline.
pub fn measure(path: &Path, markdown: bool) -> Result<()> {
    let bytes = std::fs::metadata(path)?.len();
    let t0 = Instant::now();
    let volume = read_volume(path, &ReadOptions::default())?;
    let t1 = Instant::now();
    let mesh = surface(&volume, &Selection::Label { value: 1, layer: 0 })?;
    let t2 = Instant::now();
    let topology = Topology::build(&mesh)?;
    let tree: CenterlineTree = extract_tree_with_topology(&mesh, &topology, &Options::default())?;
    let t3 = Instant::now();
    let title = format!(
        "{} ({:?} voxels, {:.1} MB on disk), {} threads:",
        path.display(),
        volume.dims,
        bytes as f64 / 1e6,
        rayon::current_num_threads()
    );
    let table = Table::start(markdown, &title, &["stage", "ms", ""], &[28, 9, 0]);
    let row = |stage: &str, d: Duration, note: String| {
        table.row(&[stage.to_string(), format!("{:.1}", ms(d)), note]);
    };
    row("read", t1 - t0, String::new());
    row("surface", t2 - t1, format!("{} triangles", mesh.face_count()));
    row("centerline", t3 - t2, format!("{} branches", tree.len()));
    row("total", t3 - t0, String::new());
    if let Some(kb) = peak_rss_kb() {
        let voxels = volume.voxel_count() as f64 * volume.data.scalar().size() as f64;
        let peak = format!(
            "peak resident memory {:.1} MB ({:.1} MB over the volume's {:.1} MB)",
            kb as f64 / 1024.0,
            kb as f64 / 1024.0 - voxels / (1 << 20) as f64,
            voxels / (1 << 20) as f64
        );
        table.row(&["memory".into(), String::new(), peak]);
    }
    Ok(())
}

/// The colon voxelized into a grid of `dims` (about 1.5% of it), as .nii.gz and .nii, made
/// on first use.
fn cached_volume(cache: &Path, dims: [usize; 3], seed: u64) -> Result<PathBuf> {
    std::fs::create_dir_all(cache).with_context(|| format!("creating {}", cache.display()))?;
    let gz = cache.join(format!("colon_{}x{}x{}_s{seed}.nii.gz", dims[0], dims[1], dims[2]));
    let raw = gz.with_extension("").with_extension("nii");
    if gz.exists() && raw.exists() {
        return Ok(gz);
    }
    eprintln!("generating {} (first use)...", gz.display());
    let colon = ct_colon(dims, FILL, seed)?;
    let (dims, index_to_world) = (colon.dims, colon.index_to_world);
    let volume = Volume {
        dims,
        index_to_world,
        frame: Frame::Ras,
        data: VoxelData::from_u8(colon.labels),
        segments: Vec::new(),
    };
    write_volume(&raw, &volume)?;
    write_volume(&gz, &volume)?;
    Ok(gz)
}
