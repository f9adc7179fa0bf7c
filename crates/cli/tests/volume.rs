//! Segmentation volumes through the `lumen` binary: phantoms written by `lumen synth
//! --volume`, meshed and extracted; the same mask in three formats; bad volumes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use lumen_synth::{centerline_error, Truth};

fn lumen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lumen")).args(args).output().expect("running lumen")
}

fn ok(out: &Output) -> String {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lumen-volume-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Rows of a CSV of numbers, without its header.
fn rows(path: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines().skip(1).map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect()
}

fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A helix phantom at 0.8 mm, one label.
fn coarse_helix(volume: &Path) {
    ok(&lumen(&[
        "synth",
        "helix",
        "--triangles",
        "2000",
        "--volume",
        s(volume),
        "--spacing",
        "0.8",
        "-q",
    ]));
}

fn truth(path: &Path) -> Truth {
    let rows = rows(path);
    Truth::from_points(
        rows.iter().map(|r| [r[0], r[1], r[2]]).collect(),
        rows.iter().map(|r| r[3]).collect(),
    )
}

/// A helix phantom (r = 5 at 0.6 mm: over 8 voxels a radius) on a 30 degree grid, in `ext`.
fn phantom(name: &str, ext: &str) -> (PathBuf, PathBuf) {
    let volume = scratch(&format!("{name}.{ext}"));
    let truth = scratch(&format!("{name}_truth.csv"));
    ok(&lumen(&[
        "synth",
        "helix",
        "--triangles",
        "2000",
        "--volume",
        s(&volume),
        "--spacing",
        "0.6,0.55,0.6",
        "--oblique",
        "30",
        "--distractors",
        "2",
        "--truth",
        s(&truth),
        "-q",
    ]));
    (volume, truth)
}

#[test]
fn a_phantom_volume_extracts_on_its_axis() {
    let (volume, truth_csv) = phantom("helix", "nii.gz");
    let csv = scratch("helix_cl.csv");
    // The tube is label 1; the distractors 2 and 3 are left out.
    ok(&lumen(&["extract", s(&volume), "--label", "1", "-o", s(&csv), "-q"]));
    let points: Vec<[f64; 3]> = rows(&csv).iter().map(|r| [r[0], r[1], r[2]]).collect();
    let err = centerline_error(&points, &truth(&truth_csv), 10.0);
    assert!(err.core.mean <= 0.005 && err.core.p95 <= 0.015 && err.core.max <= 0.03, "{err:?}");
    assert!(err.coverage >= 0.98, "{err:?}");
    // Every non-zero voxel: three pieces, the tube the largest.
    let out = ok(&lumen(&["extract", s(&volume), "-o", s(&csv)]));
    assert!(out.contains("3 centerlines of 3 pieces"), "{out}");
}

#[test]
fn its_surface_passes_check() {
    let (volume, _) = phantom("check", "mha");
    for ext in ["ply", "stl", "obj", "vtp"] {
        let mesh = scratch(&format!("check_surface.{ext}"));
        let out = ok(&lumen(&["surface", s(&volume), "--label", "1", "-o", s(&mesh)]));
        assert!(out.contains("(LPS)"), "{out}");
        let check = lumen(&["check", s(&mesh)]);
        assert_eq!(
            check.status.code(),
            Some(0),
            "{ext}: {}",
            String::from_utf8_lossy(&check.stdout)
        );
    }
    // Smoothed, the same triangles: still clean.
    let smoothed = scratch("check_smoothed.ply");
    ok(&lumen(&["surface", s(&volume), "--label", "1", "--smooth", "-o", s(&smoothed)]));
    assert_eq!(lumen(&["check", s(&smoothed)]).status.code(), Some(0));
    // `check` and `info` read the volume itself.
    assert_eq!(lumen(&["check", s(&volume), "--label", "2"]).status.code(), Some(0));
    let info = ok(&lumen(&["info", s(&volume), "--label", "1", "--json"]));
    let v: serde_json::Value = serde_json::from_str(&info).unwrap();
    assert_eq!((v["boundary_loops"].as_u64(), v["components"].as_u64()), (Some(0), Some(1)));
}

/// Each format's phantom in its own frame (RAS for NIfTI, LPS for the others), on the truth
/// written beside it; `--frame` mirrors x and y.
#[test]
fn every_format_extracts_on_its_axis_in_its_frame() {
    for ext in ["nii", "nrrd", "mha"] {
        let (volume, truth_csv) = phantom(&format!("format_{ext}"), ext);
        let csv = scratch(&format!("format_{ext}.csv"));
        ok(&lumen(&["extract", s(&volume), "--label", "1", "-o", s(&csv), "-q"]));
        let own = rows(&csv);
        let points: Vec<[f64; 3]> = own.iter().map(|r| [r[0], r[1], r[2]]).collect();
        let err = centerline_error(&points, &truth(&truth_csv), 10.0);
        assert!(err.core.mean <= 0.005 && err.core.max <= 0.03, "{ext}: {err:?}");
        let other = if ext == "nii" { "lps" } else { "ras" };
        ok(&lumen(&["extract", s(&volume), "--label", "1", "--frame", other, "-o", s(&csv), "-q"]));
        let mirrored = rows(&csv);
        assert_eq!(mirrored.len(), own.len());
        for (a, b) in own.iter().zip(&mirrored) {
            let expect = [-a[0], -a[1], a[2]];
            for k in 0..3 {
                assert!(
                    (b[k] - expect[k]).abs() <= 1e-6 * (1.0 + a[k].abs()),
                    "{ext}: {a:?} vs {b:?}"
                );
            }
        }
    }
}

#[test]
fn bad_volumes_are_exit_code_2_naming_the_problem() {
    let (volume, _) = phantom("bad", "nii.gz");
    let csv = scratch("bad.csv");
    let out = lumen(&["extract", s(&volume), "--label", "9", "-o", s(&csv)]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("label 9: no voxel selected") && err.contains("label 1:"), "{err}");
    assert!(!csv.exists());
    let out = lumen(&["extract", s(&volume), "--label", "no_such_organ", "-o", s(&csv)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no_such_organ"));
    // A truncated file: the error, no output, no panic.
    let bytes = std::fs::read(&volume).unwrap();
    let cut = scratch("cut.nii.gz");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let out = lumen(&["extract", s(&cut), "-o", s(&csv)]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("cut.nii.gz") && !err.contains("panicked"), "{err}");
    assert!(!csv.exists());
    // Volume options on a mesh.
    let mesh = scratch("bad_mesh.ply");
    ok(&lumen(&["synth", "helix", "--triangles", "2000", "-o", s(&mesh), "-q"]));
    let out = lumen(&["extract", s(&mesh), "--label", "1", "-o", s(&csv)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("are for volumes"));
    // A phantom whose mesh output cannot be written writes no volume either.
    let phantom = scratch("unwritten.nii.gz");
    let out = lumen(&["synth", "helix", "--volume", s(&phantom), "-o", s(&csv)]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("not a mesh format") && !phantom.exists(), "{err}");
}

#[test]
fn a_batch_mixes_meshes_and_volumes() {
    let dir = scratch("mixed");
    std::fs::create_dir_all(&dir).unwrap();
    let volume = dir.join("tube.nii.gz");
    coarse_helix(&volume);
    ok(&lumen(&["synth", "helix", "--triangles", "4000", "-o", s(&dir.join("mesh.ply")), "-q"]));
    let out_dir = scratch("mixed_out");
    let out = ok(&lumen(&["extract", s(&dir), "--out-dir", s(&out_dir), "--json"]));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!((v["inputs"].as_u64(), v["failed"].as_u64()), (Some(2), Some(0)));
    assert!(
        out_dir.join("tube_centerline.csv").exists()
            && out_dir.join("mesh_centerline.csv").exists()
    );
}

/// The outputs say the frame of a volume's centerline: the JSON summary, the VTP's field
/// data and Slicer's `coordinateSystem`.
#[test]
fn outputs_name_the_volumes_frame() {
    for (ext, frame) in [("nii.gz", "RAS"), ("mha", "LPS")] {
        let volume = scratch(&format!("frame.{ext}"));
        coarse_helix(&volume);
        let json = scratch("frame.json");
        ok(&lumen(&["extract", s(&volume), "-o", s(&json), "-q"]));
        let v = read_json(&json);
        assert_eq!(v["summary"]["frame"], frame);
        let markups = scratch("frame.mrk.json");
        ok(&lumen(&["extract", s(&volume), "-o", s(&markups), "-q"]));
        let v = read_json(&markups);
        assert_eq!(v["markups"][0]["coordinateSystem"], frame);
        let vtp = scratch("frame.vtp");
        ok(&lumen(&["extract", s(&volume), "-o", s(&vtp), "-q"]));
        // The frame as VTK's ascii string array: its bytes and a terminating zero.
        let text = std::fs::read_to_string(&vtp).unwrap();
        let bytes: Vec<String> = frame.bytes().chain([0]).map(|b| b.to_string()).collect();
        assert!(text.contains("Name=\"SPACE\"") && text.contains(&bytes.join(" ")), "{frame}");
        // A surface written from it says its frame, and so its centerline's markups do.
        let surface = scratch("frame_surface.ply");
        ok(&lumen(&["surface", s(&volume), "-o", s(&surface), "-q"]));
        let markups = scratch("frame_surface.mrk.json");
        ok(&lumen(&["extract", s(&surface), "-o", s(&markups), "-q"]));
        let v = read_json(&markups);
        assert_eq!(v["markups"][0]["coordinateSystem"], frame);
        // `render` reads the volume too.
        let png = scratch("frame.png");
        ok(&lumen(&["render", s(&volume), s(&vtp), "-o", s(&png), "--size", "600", "-q"]));
        assert!(std::fs::metadata(&png).unwrap().len() > 1000);
    }
    // A mesh names none, and markups keep Slicer's model frame.
    let mesh = scratch("frame_mesh.ply");
    ok(&lumen(&["synth", "helix", "--triangles", "2000", "-o", s(&mesh), "-q"]));
    let json = scratch("frame_mesh.json");
    ok(&lumen(&["extract", s(&mesh), "-o", s(&json), "-q"]));
    let v = read_json(&json);
    assert!(v["summary"]["frame"].is_null());
    let markups = scratch("frame_mesh.mrk.json");
    ok(&lumen(&["extract", s(&mesh), "-o", s(&markups), "-q"]));
    let v = read_json(&markups);
    assert_eq!(v["markups"][0]["coordinateSystem"], "LPS");
}

/// A Y phantom: three branches meeting at one junction.
#[test]
fn a_y_phantom_extracts_as_a_tree() {
    let volume = scratch("y.nrrd");
    ok(&lumen(&[
        "synth",
        "y",
        "--triangles",
        "5000",
        "--volume",
        s(&volume),
        "--spacing",
        "0.6",
        "--oblique",
        "20",
        "-q",
    ]));
    let json = scratch("y.json");
    ok(&lumen(&["extract", s(&volume), "-o", s(&json), "-q"]));
    let v = read_json(&json);
    let summary = &v["summary"];
    assert_eq!(
        (summary["branch_count"].as_u64(), summary["junction_count"].as_u64()),
        (Some(3), Some(1)),
        "{summary}"
    );
}

/// A centerline written in the other frame is drawn where it belongs on the volume.
#[test]
fn render_mirrors_a_centerline_of_the_other_frame() {
    let volume = scratch("mirror.mha");
    coarse_helix(&volume);
    let mut pictures = Vec::new();
    for frame in ["lps", "ras"] {
        // One file name, so that the captions match.
        let dir = scratch(&format!("mirror_{frame}"));
        std::fs::create_dir_all(&dir).unwrap();
        let vtp = dir.join("line.vtp");
        ok(&lumen(&["extract", s(&volume), "--frame", frame, "-o", s(&vtp), "-q"]));
        let png = dir.join("view.png");
        ok(&lumen(&["render", s(&volume), s(&vtp), "-o", s(&png), "--size", "600", "-q"]));
        pictures.push(std::fs::read(&png).unwrap());
    }
    assert!(pictures[0] == pictures[1], "the RAS centerline drawn elsewhere than the LPS one");
}
