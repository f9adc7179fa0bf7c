//! The `lumen` binary end to end: outputs, exit codes and messages.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn lumen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lumen")).args(args).output().expect("running lumen")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lumen-cli-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn synth_helix(path: &Path, irregular: bool) {
    let mut args = vec!["synth", "helix", "--triangles", "8000", "-o", path.to_str().unwrap()];
    if irregular {
        args.push("--irregular");
    }
    let out = lumen(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn extract_writes_csv_from_inlet_to_outlet() {
    let mesh = scratch("helix.ply");
    let csv = scratch("helix.csv");
    synth_helix(&mesh, false);
    let out = lumen(&["extract", mesh.to_str().unwrap(), "-o", csv.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains(csv.to_str().unwrap()));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some(
            "x,y,z,radius,arc_length,section_radius,tx,ty,tz,branch,parent,curvature,torsion,\
             section_area"
        )
    );
    let rows: Vec<Vec<f64>> =
        lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert!(rows.len() > 50, "{} rows", rows.len());
    // Inlet at t = 0: (a, 0, 0); arc length increasing; radius near the tube's 5.
    assert!((rows[0][0] - 25.0).abs() < 0.1 && rows[0][2].abs() < 0.1, "{:?}", rows[0]);
    assert!(rows.windows(2).all(|w| w[1][4] >= w[0][4]));
    assert!(rows.iter().all(|r| (r[3] - 5.0).abs() < 0.25), "radius off");

    let reversed = scratch("helix_rev.csv");
    let out =
        lumen(&["extract", mesh.to_str().unwrap(), "-o", reversed.to_str().unwrap(), "--reverse"]);
    assert!(out.status.success());
    let text = std::fs::read_to_string(&reversed).unwrap();
    let first: Vec<f64> =
        text.lines().nth(1).unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    assert!(first[2] > 100.0, "reversed run should start at the top end: {first:?}");
}

#[test]
fn extract_json_and_ply_outputs() {
    let mesh = scratch("helix_mc.ply");
    synth_helix(&mesh, true);
    let json = scratch("helix_mc.json");
    let out = lumen(&[
        "extract",
        mesh.to_str().unwrap(),
        "-o",
        json.to_str().unwrap(),
        "-q",
        "--method",
        "paper",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stdout.is_empty());
    let value: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let n = value["points"].as_array().unwrap().len();
    assert!(n > 50);
    assert_eq!(value["summary"]["point_count"].as_u64(), Some(n as u64));
    assert_eq!(value["summary"]["method"].as_str(), Some("paper"));

    let ply = scratch("helix_mc_cl.ply");
    let out = lumen(&[
        "extract",
        mesh.to_str().unwrap(),
        "-o",
        ply.to_str().unwrap(),
        "--method",
        "paper",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&std::fs::read(&ply).unwrap()).into_owned();
    assert!(text.contains(&format!("element vertex {n}")));
    assert!(text.contains(&format!("element edge {}", n - 1)));
}

#[test]
fn info_reports_counts_as_json() {
    let mesh = scratch("helix_info.ply");
    synth_helix(&mesh, false);
    let out = lumen(&["info", mesh.to_str().unwrap(), "--json"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["boundary_loops"].as_u64(), Some(2));
    assert_eq!(v["components"].as_u64(), Some(1));
    assert_eq!(v["non_manifold_edges"].as_u64(), Some(0));
    assert_eq!(v["euler_characteristic"].as_i64(), Some(0));
}

#[test]
fn missing_file_is_bad_input() {
    let out = lumen(&["extract", "/nonexistent/mesh.ply", "-o", "x.csv"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("/nonexistent/mesh.ply"), "{err}");
    assert_eq!(err.matches("lumen: error").count(), 1, "printed once: {err}");
    assert_eq!(err.matches("No such file").count(), 1, "each cause once: {err}");
}

#[test]
fn a_piece_that_is_no_tube_is_named_in_the_error() {
    // Three separate triangles: three pieces, none of them a tube.
    let path = scratch("three.obj");
    std::fs::write(
        &path,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 0 0\nv 6 0 0\nv 5 1 0\nv 9 0 0\nv 9 1 0\nv 8 0 0\n\
         f 1 2 3\nf 4 5 6\nf 7 8 9\n",
    )
    .unwrap();
    let out_path = scratch("three.csv");
    let out = lumen(&["extract", path.to_str().unwrap(), "-o", out_path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("piece 1 of 3 (1 triangles)"), "{err}");
    assert!(err.contains("1 component(s) and 1 boundary loop(s)"), "{err}");
    assert!(!out_path.exists(), "no output on failure");
}

#[test]
fn writing_over_the_input_is_refused() {
    let mesh = scratch("self.ply");
    synth_helix(&mesh, false);
    let before = std::fs::read(&mesh).unwrap();
    let out = lumen(&["extract", mesh.to_str().unwrap(), "-o", mesh.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read(&mesh).unwrap(), before);
}

#[test]
fn unknown_method_is_a_usage_error() {
    let mesh = scratch("helix_method.ply");
    synth_helix(&mesh, false);
    let csv = scratch("helix_method.csv");
    let args = |method| {
        ["extract", mesh.to_str().unwrap(), "-o", csv.to_str().unwrap(), "--method", method]
    };
    let out = lumen(&args("voronoi"));
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("unknown method `voronoi` (known: planar, paper)"), "{err}");
    assert!(!csv.exists());
    // The same command with a known method runs.
    assert!(lumen(&args("paper")).status.success());
}

/// `lumen info MESH | head -0`: the reader going away ends lumen quietly, not with a panic.
#[test]
fn closed_stdout_is_not_a_panic() {
    let mesh = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/helix_structured.ply");
    let mut child = Command::new(env!("CARGO_BIN_EXE_lumen"))
        .args(["info", mesh])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("running lumen");
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn each_piece_gets_its_own_centerline_and_tiny_ones_are_counted() {
    // Two helices of different sizes and a stray triangle, in one file.
    let (small, big) = (scratch("piece_small.ply"), scratch("piece_big.ply"));
    for (path, n) in [(&small, "3000"), (&big, "6000")] {
        let out = lumen(&["synth", "helix", "--triangles", n, "-o", path.to_str().unwrap(), "-q"]);
        assert!(out.status.success());
    }
    let (a, b) = (lumen_io::read_mesh(&small).unwrap(), lumen_io::read_mesh(&big).unwrap());
    let mut positions = a.positions.to_vec();
    positions.extend(b.positions.iter().map(|p| [p[0] + 200.0, p[1], p[2]]));
    let offset = a.vertex_count() as u32;
    let mut triangles = a.triangles.to_vec();
    triangles.extend(b.triangles.iter().map(|t| t.map(|v| v + offset)));
    let stray = positions.len() as u32;
    positions.extend([[-500.0, 0.0, 0.0], [-499.0, 0.0, 0.0], [-500.0, 1.0, 0.0]]);
    triangles.push([stray, stray + 1, stray + 2]);
    let both = scratch("pieces.ply");
    lumen_io::write_mesh(&both, &lumen_mesh::Mesh::new(positions, triangles).unwrap()).unwrap();
    let csv = scratch("pieces.csv");
    let out = lumen(&["extract", both.to_str().unwrap(), "-o", csv.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("2 centerlines of 3 pieces") && stdout.contains("1 tiny skipped"),
        "{stdout}"
    );
    let rows: Vec<Vec<f64>> = std::fs::read_to_string(&csv)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    // Largest first: branch 0 is the shifted, bigger helix.
    assert!(rows.iter().all(|r| r[10] == -1.0));
    assert!(rows.iter().filter(|r| r[9] == 0.0).all(|r| r[0] > 150.0));
    assert!(rows.iter().filter(|r| r[9] == 1.0).all(|r| r[0] < 50.0));
    assert_eq!(rows.iter().filter(|r| r[9] > 1.0).count(), 0);
    let out = lumen(&["extract", both.to_str().unwrap(), "-o", csv.to_str().unwrap(), "--largest"]);
    assert!(out.status.success());
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.lines().skip(1).all(|l| l.split(',').nth(9) == Some("0")));
    assert!(text.lines().skip(1).all(|l| l.split(',').nth(10) == Some("-1")));
}

#[test]
fn inlet_by_loop_number_or_nearest_point() {
    let mesh = scratch("inlet_helix.ply");
    synth_helix(&mesh, false);
    let first_row = |args: &[&str]| -> Vec<f64> {
        let csv = scratch("inlet.csv");
        let mut all = vec!["extract", mesh.to_str().unwrap(), "-o", csv.to_str().unwrap()];
        all.extend_from_slice(args);
        let out = lumen(&all);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let text = std::fs::read_to_string(&csv).unwrap();
        text.lines().nth(1).unwrap().split(',').map(|x| x.parse().unwrap()).collect()
    };
    // The helix starts at (25, 0, 0) and rises to z = 2 turns x 2π x 12 = 150.8.
    let (zero, one) = (first_row(&["--inlet", "0"]), first_row(&["--inlet", "1"]));
    assert!((zero[2] - one[2]).abs() > 100.0, "{zero:?} {one:?}");
    let top = first_row(&["--inlet", "25,0,150"]);
    assert!(top[2] > 100.0, "{top:?}");
    let bottom = first_row(&["--inlet", "25, 0, 0"]);
    assert!(bottom[2].abs() < 1.0, "{bottom:?}");
    let out = lumen(&["extract", mesh.to_str().unwrap(), "--inlet", "5", "-o", "/tmp/x.csv"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no such boundary loop"));
}

#[test]
fn batch_goes_on_past_a_failure_and_reports_every_input() {
    let dir = scratch("batch-in");
    std::fs::create_dir_all(&dir).unwrap();
    synth_helix(&dir.join("a.ply"), false);
    synth_helix(&dir.join("b.ply"), true);
    std::fs::write(dir.join("broken.obj"), "v 0 0 0\nf 1 2 3\n").unwrap();
    std::fs::write(dir.join("notes.txt"), "not a mesh").unwrap();
    let out_dir = scratch("batch-out");
    let dirs = [dir.to_str().unwrap(), "--out-dir", out_dir.to_str().unwrap()];
    let out = lumen(&[&["extract"], &dirs[..], &["--format", "swc"]].concat());
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(table.contains("3 inputs, 2 done, 1 failed"), "{table}");
    assert!(table.contains("broken.obj") && table.contains("FAILED"), "{table}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("1 of 3 inputs failed"));
    for name in ["a_centerline.swc", "b_centerline.swc"] {
        assert!(std::fs::read_to_string(out_dir.join(name)).unwrap().lines().count() > 10);
    }
    assert!(!out_dir.join("broken_centerline.swc").exists());
    let out = lumen(&[&["extract"], &dirs[..], &["--json"]].concat());
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!((json["inputs"].as_u64(), json["failed"].as_u64()), (Some(3), Some(1)));
    let ok: Vec<bool> =
        json["results"].as_array().unwrap().iter().map(|r| r["ok"].as_bool().unwrap()).collect();
    assert_eq!(ok, [true, true, false]);
    // Two inputs that would write one name are refused before anything runs.
    let other = scratch("batch-other");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::copy(dir.join("a.ply"), other.join("a.ply")).unwrap();
    let clash_dir = scratch("batch-clash");
    let (a, a2) = (dir.join("a.ply"), other.join("a.ply"));
    let out = lumen(&[
        "extract",
        a.to_str().unwrap(),
        a2.to_str().unwrap(),
        "--out-dir",
        clash_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    let clash = clash_dir.join("a_centerline.csv");
    assert!(err.contains(&format!("would both write {}", clash.display())), "{err}");
    assert!(!clash_dir.exists(), "nothing written: {}", clash_dir.display());
    // Several inputs without --out-dir is a usage error.
    let a = dir.join("a.ply");
    let out = lumen(&["extract", a.to_str().unwrap(), a.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--out-dir"));
}

#[test]
fn trunk_keeps_one_branch_from_the_inlet_to_the_farthest_end() {
    let mesh = scratch("trunk_tree.ply");
    let out = lumen(&["synth", "tree", "--triangles", "20000", "-o", mesh.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rows = |extra: &[&str]| -> Vec<Vec<f64>> {
        let csv = scratch("trunk.csv");
        let mut args = vec!["extract", mesh.to_str().unwrap(), "-o", csv.to_str().unwrap()];
        args.extend_from_slice(extra);
        let out = lumen(&args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let text = std::fs::read_to_string(&csv).unwrap();
        text.lines().skip(1).map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect()
    };
    let (tree, trunk) = (rows(&[]), rows(&["--trunk"]));
    assert!(tree.iter().any(|r| r[9] == 6.0), "a three-level tree has 7 branches");
    assert!(trunk.iter().all(|r| r[9] == 0.0 && r[10] == -1.0));
    assert!(trunk.windows(2).all(|w| w[1][4] > w[0][4]), "arc length increases");
    // From the tree's inlet to the end of one of its leaves, through a child and grandchild.
    assert_eq!(trunk[0][..3], tree[0][..3]);
    let last = &trunk[trunk.len() - 1];
    let mut ends: Vec<&Vec<f64>> =
        tree.windows(2).filter(|w| w[1][9] != w[0][9]).map(|w| &w[0]).collect();
    ends.push(&tree[tree.len() - 1]);
    assert!(ends.iter().any(|e| e[..3] == last[..3]), "{last:?}");
    let lengths =
        |branch: f64| tree.iter().filter(|r| r[9] == branch).map(|r| r[4]).fold(0.0, f64::max);
    assert!(last[4] > lengths(0.0) + lengths(1.0), "{} along the trunk", last[4]);
}

#[test]
fn a_handle_is_reported_and_cut_open() {
    let mesh = scratch("hairpin.ply");
    let out = lumen(&[
        "synth",
        "hairpin",
        "--closed",
        "--triangles",
        "20000",
        "-o",
        mesh.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json = scratch("hairpin.json");
    let out = lumen(&["extract", mesh.to_str().unwrap(), "-o", json.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("1 handle(s)") && stderr.contains("1 cycle(s)"), "{stderr}");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["summary"]["cycles_cut"], 1);
    assert_eq!(doc["summary"]["branch_count"], 1);
}

#[test]
fn a_missing_baseline_program_is_a_usage_error_before_any_mesh_is_made() {
    let cache = scratch("baseline-cache");
    let out =
        lumen(&["bench", "--baseline", "/nonexistent/lumen", "--cache", cache.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("/nonexistent/lumen"), "{stderr}");
    assert!(!cache.exists(), "the cache was made");
}

#[test]
fn list_shares_cover_every_input_exactly_once() {
    let dir = scratch("shares-in");
    std::fs::create_dir_all(&dir).unwrap();
    let mut names = Vec::new();
    for i in 0..7 {
        let path = dir.join(format!("m{i}.ply"));
        if i == 0 {
            synth_helix(&path, false);
        } else {
            std::fs::copy(dir.join("m0.ply"), &path).unwrap();
        }
        names.push(path);
    }
    let list = dir.join("cohort.txt");
    let lines: Vec<String> = names.iter().map(|p| p.display().to_string()).collect();
    std::fs::write(&list, format!("# seven copies\n\n{}\n", lines.join("\n"))).unwrap();
    let share = |part: usize, out_dir: &Path| {
        let (list, part, out_dir) = (list.to_str().unwrap(), part.to_string(), out_dir.to_str());
        let args = ["extract", "--list", list, "--num-parts", "3", "--part-id", &part];
        lumen(&[&args[..], &["--out-dir", out_dir.unwrap(), "--json"]].concat())
    };
    let mut seen = Vec::new();
    for part in 0..3 {
        let out_dir = scratch(&format!("shares-out-{part}"));
        let out = share(part, &out_dir);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let rows = json["results"].as_array().unwrap();
        assert!((2..=3).contains(&rows.len()), "share {part}: {} inputs", rows.len());
        assert_eq!(std::fs::read_dir(&out_dir).unwrap().count(), rows.len());
        seen.extend(rows.iter().map(|r| r["input"].as_str().unwrap().to_string()));
    }
    assert_eq!(seen, lines, "every listed input once, in order");
    let out = share(3, &scratch("shares-bad"));
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--part-id 3"));
    let missing = lumen(&["extract", "--list", "/nonexistent/list.txt", "--out-dir", "/tmp/x"]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("/nonexistent/list.txt"));
}
