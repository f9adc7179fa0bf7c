//! Meshes as real pipelines deliver them (issue 16): the same tube twice, an organ in
//! segments, holes and fins left by repairs, pieces of either orientation, a surface in
//! metres. Each gives the clean mesh's centerline, to 0.1 r.

use std::path::{Path, PathBuf};
use std::process::Command;

use lumen_mesh::Mesh;
use lumen_synth::{closed_colon, colon, ColonParams, Tube};
use lumen_test_fixtures::nearest_on;

const R: f64 = 15.0;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lumen-messy-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// `lumen extract MESH -o OUT.csv ARGS`: each branch's points, and stdout.
fn extract(mesh: &Mesh, name: &str, args: &[&str]) -> (Vec<Vec<[f64; 3]>>, String) {
    let path = scratch(&format!("{name}.ply"));
    lumen_io::write_mesh(&path, mesh).unwrap();
    let out = scratch(&format!("{name}.csv"));
    let run = Command::new(env!("CARGO_BIN_EXE_lumen"))
        .args(["extract", path.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .args(args)
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    (branches(&out), String::from_utf8_lossy(&run.stdout).into_owned())
}

/// The points of each branch of a centerline CSV.
fn branches(csv: &Path) -> Vec<Vec<[f64; 3]>> {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|&h| h == name).unwrap();
    let (x, branch) = (col("x"), col("branch"));
    let mut out: Vec<Vec<[f64; 3]>> = Vec::new();
    for line in lines {
        let f: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        let b = f[branch] as usize;
        if out.len() <= b {
            out.resize(b + 1, Vec::new());
        }
        out[b].push([f[x], f[x + 1], f[x + 2]]);
    }
    out
}

fn distance_to_polyline(p: [f64; 3], line: &[[f64; 3]]) -> f64 {
    let line: Vec<([f64; 3], f64)> = line.iter().map(|&q| (q, 0.0)).collect();
    nearest_on(&[line], p).0
}

/// The largest distance, in radii, from either centerline to the other.
fn apart(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    let one = |x: &[[f64; 3]], y: &[[f64; 3]]| {
        x.iter().map(|&p| distance_to_polyline(p, y)).fold(0.0, f64::max)
    };
    one(a, b).max(one(b, a)) / R
}

fn params() -> ColonParams {
    ColonParams { triangles: 20_000, seed: 4, ..ColonParams::default() }
}

fn joined(meshes: &[Mesh]) -> Mesh {
    let mut out = Mesh::default();
    for m in meshes {
        let base = out.positions.len() as u32;
        out.positions.to_mut().extend_from_slice(&m.positions);
        out.triangles.to_mut().extend(m.triangles.iter().map(|t| t.map(|v| v + base)));
    }
    out
}

/// `mesh` with every vertex moved `d` along its (area-weighted) normal.
fn offset(mesh: &Mesh, d: f64) -> Mesh {
    let mut normals = vec![[0.0f64; 3]; mesh.positions.len()];
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|v| mesh.positions[v as usize].map(f64::from));
        let (u, w) = ([0, 1, 2].map(|k| b[k] - a[k]), [0, 1, 2].map(|k| c[k] - a[k]));
        let n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
        for &v in t {
            (0..3).for_each(|k| normals[v as usize][k] += n[k]);
        }
    }
    let positions = mesh
        .positions
        .iter()
        .zip(&normals)
        .map(|(p, n)| {
            let len = n.iter().map(|x| x * x).sum::<f64>().sqrt().max(f64::MIN_POSITIVE);
            [0, 1, 2].map(|k| (p[k] as f64 + d * n[k] / len) as f32)
        })
        .collect();
    Mesh { positions, triangles: mesh.triangles.clone() }
}

fn flipped(mesh: &Mesh) -> Mesh {
    let triangles = mesh.triangles.iter().map(|t| [t[0], t[2], t[1]]).collect();
    Mesh { positions: mesh.positions.clone(), triangles }
}

/// The faces of `tube` whose centroid's nearest truth point has arc length in `from..to`.
fn segment(tube: &Tube, from: f64, to: f64) -> Mesh {
    let truth = &tube.truth;
    let mut keep = Vec::new();
    for t in &tube.mesh.triangles {
        let c = [0, 1, 2].map(|k| {
            t.iter().map(|&v| tube.mesh.positions[v as usize][k] as f64).sum::<f64>() / 3.0
        });
        let nearest = (0..truth.points.len())
            .min_by(|&i, &j| {
                let d = |i: usize| (0..3).map(|k| (truth.points[i][k] - c[k]).powi(2)).sum::<f64>();
                d(i).total_cmp(&d(j))
            })
            .unwrap();
        if (from..to).contains(&truth.arc_length[nearest]) {
            keep.push(*t);
        }
    }
    // Only the vertices it uses, renumbered.
    let mut index = vec![u32::MAX; tube.mesh.positions.len()];
    let mut positions = Vec::new();
    let triangles = keep
        .iter()
        .map(|t| {
            t.map(|v| {
                if index[v as usize] == u32::MAX {
                    index[v as usize] = positions.len() as u32;
                    positions.push(tube.mesh.positions[v as usize]);
                }
                index[v as usize]
            })
        })
        .collect();
    Mesh { positions: positions.into(), triangles }
}

#[test]
fn a_doubled_shell_gives_one_centerline() {
    for (name, tube) in
        [("open", colon(&params()).unwrap()), ("closed", closed_colon(&params()).unwrap())]
    {
        let (clean, _) = extract(&tube.mesh, &format!("clean_{name}"), &[]);
        assert_eq!(clean.len(), 1);
        let doubles = [
            ("exact", joined(&[tube.mesh.clone(), tube.mesh.clone()])),
            // A wall a fraction of a voxel inside the other, of the other orientation.
            ("inner", joined(&[tube.mesh.clone(), flipped(&offset(&tube.mesh, -0.3))])),
            ("outer", joined(&[offset(&tube.mesh, 0.2), tube.mesh.clone()])),
        ];
        for (kind, mesh) in doubles {
            let (cl, stdout) = extract(&mesh, &format!("{kind}_{name}"), &[]);
            assert_eq!(cl.len(), 1, "{kind} {name}: {stdout}");
            assert!(stdout.contains("1 doubling a tube already there"), "{stdout}");
            let d = apart(&cl[0], &clean[0]);
            assert!(d <= 0.1, "{kind} {name}: {d} r from the clean centerline");
        }
    }
}

#[test]
fn segments_get_a_centerline_each_and_chain_into_one_path() {
    let tube = colon(&params()).unwrap();
    let (clean, _) = extract(&tube.mesh, "clean_segments", &[]);
    let length = *tube.truth.arc_length.last().unwrap();
    // Five segments, out of order, every other one wound the other way.
    let cuts: Vec<f64> = (0..=5).map(|i| length * i as f64 / 5.0 + 1e-9).collect();
    let segments: Vec<Mesh> = [3, 0, 4, 1, 2]
        .iter()
        .enumerate()
        .map(|(i, &k)| {
            let s = segment(&tube, cuts[k], cuts[k + 1]);
            if i % 2 == 1 {
                flipped(&s)
            } else {
                s
            }
        })
        .collect();
    let mesh = joined(&segments);
    let (each, stdout) = extract(&mesh, "segments", &[]);
    assert_eq!(each.len(), 5, "{stdout}");
    for cl in &each {
        let d = cl.iter().map(|&p| distance_to_polyline(p, &clean[0])).fold(0.0, f64::max) / R;
        assert!(d <= 0.1, "a segment's centerline {d} r from the clean one");
    }
    let (chain, stdout) = extract(&mesh, "chained", &["--chain"]);
    assert_eq!(chain.len(), 1, "{stdout}");
    assert!(stdout.contains("chained"), "{stdout}");
    let d = apart(&chain[0], &clean[0]);
    assert!(d <= 0.1, "the chain {d} r from the clean centerline");
    // In order along the organ: the nearest truth point's arc length runs one way.
    let along: Vec<f64> = chain[0]
        .iter()
        .map(|p| {
            let i = (0..tube.truth.points.len())
                .min_by(|&i, &j| {
                    let d = |i: usize| {
                        (0..3).map(|k| (tube.truth.points[i][k] - p[k]).powi(2)).sum::<f64>()
                    };
                    d(i).total_cmp(&d(j))
                })
                .unwrap();
            tube.truth.arc_length[i]
        })
        .collect();
    let sign = (along[along.len() - 1] - along[0]).signum();
    assert!(along.windows(2).all(|w| (w[1] - w[0]) * sign > -0.1 * R), "{along:?}");
}

#[test]
fn holes_and_fins_from_repairs_are_not_openings() {
    for (name, tube) in
        [("open", colon(&params()).unwrap()), ("closed", closed_colon(&params()).unwrap())]
    {
        let (clean, _) = extract(&tube.mesh, &format!("clean_holes_{name}"), &[]);
        let n = tube.mesh.triangles.len();
        // Holes of one face and of two (three vertices and four) along the tube.
        let mut holes = tube.mesh.clone();
        let mut gone: Vec<usize> = (1..7).map(|i| i * n / 7).collect();
        for i in 1..4 {
            // The face sharing an edge with a dropped one.
            let f = tube.mesh.triangles[gone[i]];
            let shares = |t: &[u32; 3]| t.iter().filter(|v| f.contains(v)).count() == 2;
            gone.push((gone[i] + 1..n).find(|&g| shares(&tube.mesh.triangles[g])).unwrap());
        }
        let mut k = 0;
        holes.triangles.to_mut().retain(|_| {
            k += 1;
            !gone.contains(&(k - 1))
        });
        let topology = lumen_mesh::Topology::build(&holes).unwrap();
        let mut sizes: Vec<usize> = (0..topology.boundary_loops().len())
            .map(|l| topology.boundary_loops().group(l).len())
            .collect();
        sizes.sort();
        let ends = if name == "open" { 2 } else { 0 };
        assert_eq!(sizes[..6], [3, 3, 3, 4, 4, 4], "{sizes:?}");
        assert_eq!(sizes.len(), 6 + ends);
        // Fins: a face standing on an inner edge, its tip half a millimetre off the wall.
        let mut fins = tube.mesh.clone();
        for i in 1..6 {
            let [a, b, c] = tube.mesh.triangles[i * n / 6 + 3];
            let [pa, pb, pc] = [a, b, c].map(|v| tube.mesh.positions[v as usize]);
            fins.positions
                .to_mut()
                .push([0, 1, 2].map(|k| 0.5 * (pa[k] + pb[k]) + 0.3 * (pa[k] - pc[k])));
            fins.triangles.to_mut().push([a, b, fins.positions.len() as u32 - 1]);
        }
        for (kind, mesh) in [("holes", holes), ("fins", fins)] {
            let (cl, stdout) = extract(&mesh, &format!("{kind}_{name}"), &[]);
            assert_eq!(cl.len(), 1, "{kind} {name}: {stdout}");
            let d = apart(&cl[0], &clean[0]);
            assert!(d <= 0.1, "{kind} {name}: {d} r from the clean centerline");
        }
    }
}

/// The largest distance, in radii, from the points of `a` farther than `margin` radii from
/// both of its ends to `b`, and back.
fn apart_in_core(a: &[[f64; 3]], b: &[[f64; 3]], margin: f64) -> f64 {
    let core = |x: &[[f64; 3]]| -> Vec<[f64; 3]> {
        let (first, last) = (x[0], x[x.len() - 1]);
        let far = |p: &[f64; 3], q: [f64; 3]| {
            (0..3).map(|k| (p[k] - q[k]).powi(2)).sum::<f64>().sqrt() > margin * R
        };
        x.iter().copied().filter(|p| far(p, first) && far(p, last)).collect()
    };
    let one = |x: &[[f64; 3]], y: &[[f64; 3]]| {
        core(x).into_iter().map(|p| distance_to_polyline(p, y)).fold(0.0, f64::max)
    };
    one(a, b).max(one(b, a)) / R
}

#[test]
fn faces_dropped_at_random_leave_holes_not_openings() {
    for (name, tube) in
        [("open", colon(&params()).unwrap()), ("closed", closed_colon(&params()).unwrap())]
    {
        let (clean, _) = extract(&tube.mesh, &format!("clean_random_{name}"), &[]);
        for seed in 1..=3u64 {
            // One face in 50, some of them side by side (loops of 4 to 6 vertices, and loops
            // through a vertex twice).
            let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15);
            let mut holes = tube.mesh.clone();
            holes.triangles.to_mut().retain(|_| {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (state >> 33) % 50 != 0
            });
            let loops = lumen_mesh::Topology::build(&holes).unwrap().boundary_loops().len();
            assert!(loops > 300, "{name} {seed}: {loops} loops");
            let (cl, stdout) = extract(&holes, &format!("random_{name}_{seed}"), &[]);
            assert_eq!(cl.len(), 1, "{name} {seed}: {stdout}");
            // A closed tube's end is the far tip of its round cap, where the holes' fans can
            // move it along the cap: it is judged a radius and a half from the ends.
            let margin = if name == "open" { 0.0 } else { 1.5 };
            let d = apart_in_core(&cl[0], &clean[0], margin);
            assert!(d <= 0.1, "{name} {seed}: {d} r from the clean centerline");
        }
    }
}

#[test]
fn a_surface_in_metres_gives_the_same_centerline_in_metres() {
    for (name, tube) in
        [("open", colon(&params()).unwrap()), ("closed", closed_colon(&params()).unwrap())]
    {
        let (clean, _) = extract(&tube.mesh, &format!("clean_mm_{name}"), &[]);
        let metres = Mesh {
            positions: tube.mesh.positions.iter().map(|p| p.map(|c| c * 1e-3)).collect(),
            triangles: tube.mesh.triangles.clone(),
        };
        let (cl, _) = extract(&metres, &format!("metres_{name}"), &[]);
        assert_eq!((cl.len(), cl[0].len()), (1, clean[0].len()));
        for (p, q) in cl[0].iter().zip(&clean[0]) {
            let d = (0..3).map(|k| (p[k] * 1e3 - q[k]).powi(2)).sum::<f64>().sqrt();
            // Single-precision vertices: the same to a few parts in 10^7.
            assert!(d <= 1e-5 * R, "{p:?} vs {q:?}");
        }
    }
}

/// `--inlet N` numbers the loops as `lumen info` lists them, fins' rims included.
#[test]
fn the_inlet_is_numbered_with_the_fins_rims_counted() {
    let tube = colon(&params()).unwrap();
    let (clean, _) = extract(&tube.mesh, "clean_inlet", &["--inlet", "1"]);
    // Fins first: their rims are the lowest-numbered loops, 0 to 2; the ends are 3 and 4.
    let mut mesh = tube.mesh.clone();
    let n = mesh.triangles.len();
    let mut fins = Vec::new();
    for i in 1..4 {
        let [a, b, c] = tube.mesh.triangles[i * n / 4];
        let [pa, pb, pc] = [a, b, c].map(|v| tube.mesh.positions[v as usize]);
        mesh.positions
            .to_mut()
            .push([0, 1, 2].map(|k| 0.5 * (pa[k] + pb[k]) + 0.3 * (pa[k] - pc[k])));
        fins.push([a, b, mesh.positions.len() as u32 - 1]);
    }
    mesh.triangles.to_mut().splice(0..0, fins);
    let topology = lumen_mesh::Topology::build(&mesh).unwrap();
    let sizes: Vec<usize> =
        (0..5).map(|l| topology.boundary_loops().group(l).len()).collect::<Vec<_>>();
    assert!(sizes[..3].iter().all(|&s| s <= 3) && sizes[3..].iter().all(|&s| s > 8), "{sizes:?}");
    let (cl, _) = extract(&mesh, "fins_inlet", &["--inlet", "4"]);
    assert_eq!(cl.len(), 1);
    assert!(apart(&cl[0], &clean[0]) <= 0.1);
    // The same end first.
    let d = (0..3).map(|k| (cl[0][0][k] - clean[0][0][k]).powi(2)).sum::<f64>().sqrt();
    assert!(d <= 0.1 * R, "starts {d} from the clean centerline's start");
}

/// `mesh` less the faces whose centroid `gone` says.
fn without(mesh: &Mesh, gone: impl Fn([f64; 3]) -> bool) -> Mesh {
    let mut out = mesh.clone();
    out.triangles.to_mut().retain(|t| {
        let c = [0, 1, 2]
            .map(|k| t.iter().map(|&v| mesh.positions[v as usize][k] as f64).sum::<f64>() / 3.0);
        !gone(c)
    });
    out
}

/// A point of `tube`'s wall beside its truth at the fraction `at` of its length: the mesh
/// vertex nearest a radius off the axis.
fn wall_point(tube: &Tube, at: f64) -> [f64; 3] {
    let truth = &tube.truth;
    let i = ((truth.len() - 1) as f64 * at) as usize;
    let (p, q) = (truth.points[i], truth.points[i + 1]);
    let t = [0, 1, 2].map(|k| q[k] - p[k]);
    // Off the axis square to the tangent.
    let side = [t[1], -t[0], 0.0];
    let len = side.iter().map(|x| x * x).sum::<f64>().sqrt();
    let target = [0, 1, 2].map(|k| p[k] + truth.radii[i] * side[k] / len);
    let d = |v: &[f32; 3]| (0..3).map(|k| (v[k] as f64 - target[k]).powi(2)).sum::<f64>();
    let v = tube.mesh.positions.iter().min_by(|a, b| d(a).total_cmp(&d(b))).unwrap();
    v.map(f64::from)
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt()
}

#[test]
fn a_side_opening_gets_a_branch_and_the_trunk_runs_between_openings() {
    // An opening in the side of an open tube, half a radius across, that the front passes
    // beside without splitting round it.
    let tube = colon(&params()).unwrap();
    let (clean, _) = extract(&tube.mesh, "clean_side", &[]);
    let hole = wall_point(&tube, 0.5);
    let side = without(&tube.mesh, |c| distance(c, hole) < 0.5 * R);
    let loops = lumen_mesh::Topology::build(&side).unwrap().boundary_loops().len();
    assert_eq!(loops, 3);
    let (tree, stdout) = extract(&side, "side", &[]);
    let to_hole = tree.iter().map(|b| distance(b[b.len() - 1], hole)).fold(f64::INFINITY, f64::min);
    assert!(to_hole <= 0.25 * R, "{stdout}: no branch ends at the side opening ({to_hole})");
    // The trunk: inlet to outlet, the clean tube's centerline, beside the opening too.
    let (trunk, _) = extract(&side, "side_trunk", &["--trunk"]);
    assert_eq!(trunk.len(), 1);
    let d = trunk[0].iter().map(|&p| distance_to_polyline(p, &clean[0])).fold(0.0, f64::max) / R;
    assert!(d <= 0.1, "the trunk is {d} r from the clean centerline");
    let ends = (
        distance(trunk[0][0], clean[0][0]),
        distance(*trunk[0].last().unwrap(), *clean[0].last().unwrap()),
    );
    assert!(ends.0.max(ends.1) <= 0.1 * R, "the trunk's ends moved {ends:?}");

    // A pouch: the tube open at its start and closed at its far end, with openings in its
    // side half way and a fifth of its length before that end (a caecum, its ileocaecal
    // valve and its appendix orifice). Each opening ends a branch, and the trunk runs to the
    // farther one, not on to the blind end.
    let closed = closed_colon(&params()).unwrap();
    let truth = &closed.truth;
    let (p0, p1) = (truth.points[0], truth.points[1]);
    let behind_start =
        |c: [f64; 3]| (0..3).map(|k| (c[k] - p0[k]) * (p1[k] - p0[k])).sum::<f64>() < 0.0;
    let holes = [wall_point(&closed, 0.5), wall_point(&closed, 0.8)];
    // The start's cap off, and the two openings.
    let pouch = without(&closed.mesh, |c| {
        (behind_start(c) && distance(c, p0) < 3.0 * R)
            || holes.iter().any(|&h| distance(c, h) < 0.5 * R)
    });
    assert_eq!(lumen_mesh::Topology::build(&pouch).unwrap().boundary_loops().len(), 3);
    let (tree, stdout) = extract(&pouch, "pouch", &[]);
    for hole in holes {
        let to_hole =
            tree.iter().map(|b| distance(b[b.len() - 1], hole)).fold(f64::INFINITY, f64::min);
        assert!(to_hole <= 0.25 * R, "{stdout}: no branch ends at {hole:?} ({to_hole})");
    }
    let (trunk, stdout) = extract(&pouch, "pouch_trunk", &["--trunk"]);
    let end = *trunk[0].last().unwrap();
    let d = distance(end, holes[1]) / R;
    assert!(d <= 0.25, "{stdout}: the trunk ends {d} r from the far opening");
}
