//! Integration tests: every generated tube is one open, oriented 2-manifold annulus with its
//! two boundary loops in the end planes, and lies on the tube around its truth; every tree is
//! one oriented 2-manifold with a boundary loop per open end, on the union of its tubes.

use std::collections::{HashMap, HashSet};

use lumen_mesh::{Components, Diagnosis, Mesh};
use lumen_synth::{
    binary_tree, capped_helix, colon, irregular_helix, structured_helix, y_bifurcation, Caps,
    ColonParams, HelixParams, SynthError, TreeParams, TreeTube, Truth, Tube, YParams,
};

type V3 = [f64; 3];

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V3, b: V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}
fn pos(mesh: &Mesh, v: u32) -> V3 {
    mesh.positions[v as usize].map(f64::from)
}

/// Closest point of the truth polyline to `p` (brute force is fine at test sizes):
/// (distance, segment, fraction along it).
fn closest_on_truth(truth: &Truth, p: V3) -> (f64, usize, f64) {
    let mut best = (f64::INFINITY, 0, 0.0);
    for i in 0..truth.len() - 1 {
        let (a, b) = (truth.points[i], truth.points[i + 1]);
        let ab = sub(b, a);
        let u = (dot(sub(p, a), ab) / dot(ab, ab)).clamp(0.0, 1.0);
        let q = [a[0] + u * ab[0], a[1] + u * ab[1], a[2] + u * ab[2]];
        let d = norm(sub(p, q));
        if d < best.0 {
            best = (d, i, u);
        }
    }
    best
}

/// Topology facts of a mesh, computed from scratch.
struct Topology {
    boundary_loops: Vec<Vec<u32>>,
    edges: usize,
    components: usize,
}

fn find(parent: &mut [usize], mut v: usize) -> usize {
    while parent[v] != v {
        parent[v] = parent[parent[v]];
        v = parent[v];
    }
    v
}

/// Checks manifoldness and orientation (panicking with the offending element) and returns the
/// boundary loops, edge count and component count.
fn topology(mesh: &Mesh) -> Topology {
    let mut directed: HashMap<(u32, u32), u32> = HashMap::new();
    for (f, t) in mesh.triangles.iter().enumerate() {
        assert!(
            t[0] != t[1] && t[1] != t[2] && t[0] != t[2],
            "triangle {f} repeats a vertex: {t:?}"
        );
        for i in 0..3 {
            let e = (t[i], t[(i + 1) % 3]);
            let prev = directed.insert(e, f as u32);
            assert!(prev.is_none(), "directed edge {e:?} used twice (faces {prev:?}, {f}): inconsistent orientation or non-manifold edge");
        }
    }
    let mut undirected = HashSet::new();
    let mut boundary_next: HashMap<u32, u32> = HashMap::new();
    for &(a, b) in directed.keys() {
        undirected.insert((a.min(b), a.max(b)));
        if !directed.contains_key(&(b, a)) {
            // A boundary half-edge; a vertex with two outgoing ones is a non-manifold vertex.
            assert!(boundary_next.insert(a, b).is_none(), "vertex {a} starts two boundary edges");
        }
    }
    // Chain boundary edges into loops.
    let mut seen = HashSet::new();
    let mut loops = Vec::new();
    let mut starts: Vec<u32> = boundary_next.keys().copied().collect();
    starts.sort_unstable();
    for s in starts {
        if seen.contains(&s) {
            continue;
        }
        let mut lp = vec![s];
        seen.insert(s);
        let mut v = boundary_next[&s];
        while v != s {
            assert!(seen.insert(v), "boundary loop through {v} does not close");
            lp.push(v);
            v = *boundary_next.get(&v).unwrap_or_else(|| panic!("boundary chain ends at {v}"));
        }
        loops.push(lp);
    }
    // Each vertex's fan must be one disc or half-disc: the corners around it link up into one
    // chain (next vertex after it -> previous vertex) with a single component.
    let mut fans: Vec<Vec<(u32, u32)>> = vec![Vec::new(); mesh.vertex_count()];
    for t in &mesh.triangles {
        for i in 0..3 {
            fans[t[i] as usize].push((t[(i + 1) % 3], t[(i + 2) % 3]));
        }
    }
    for (v, fan) in fans.iter().enumerate() {
        assert!(!fan.is_empty(), "vertex {v} is unused");
        let ids: HashMap<u32, usize> = fan
            .iter()
            .flat_map(|&(a, b)| [a, b])
            .collect::<HashSet<_>>()
            .into_iter()
            .enumerate()
            .map(|(i, x)| (x, i))
            .collect();
        let mut parent: Vec<usize> = (0..ids.len()).collect();
        for &(a, b) in fan {
            let (ra, rb) = (find(&mut parent, ids[&a]), find(&mut parent, ids[&b]));
            parent[ra] = rb;
        }
        let comps = (0..ids.len()).filter(|&i| find(&mut parent, i) == i).count();
        assert_eq!(
            comps, 1,
            "vertex {v} is non-manifold (its fan falls apart into {comps} pieces)"
        );
    }
    let mut parent: Vec<usize> = (0..mesh.vertex_count()).collect();
    for t in &mesh.triangles {
        for i in 1..3 {
            let (a, b) = (find(&mut parent, t[0] as usize), find(&mut parent, t[i] as usize));
            parent[a] = b;
        }
    }
    let components = (0..mesh.vertex_count()).filter(|&i| find(&mut parent, i) == i).count();
    Topology { boundary_loops: loops, edges: undirected.len(), components }
}

/// How far vertices may be from the tube surface, in absolute units.
fn check_tube(tube: &Tube, requested: usize, surface_tol: f64) {
    let (mesh, truth) = (&tube.mesh, &tube.truth);
    mesh.validate().expect("valid buffers");
    let f = mesh.face_count();
    let ratio = f as f64 / requested as f64;
    assert!((0.85..=1.15).contains(&ratio), "{f} triangles for {requested} requested");

    // No zero-area and no duplicate triangles.
    let mut distinct = HashSet::new();
    for (i, t) in mesh.triangles.iter().enumerate() {
        let [a, b, c] = t.map(|v| pos(mesh, v));
        let area = 0.5 * norm(cross(sub(b, a), sub(c, a)));
        assert!(area > 1e-9, "triangle {i} has area {area}");
        let mut key = *t;
        key.sort_unstable();
        assert!(distinct.insert(key), "triangle {i} is a duplicate");
    }

    let topo = topology(mesh);
    assert_eq!(topo.components, 1, "one connected component");
    assert_eq!(topo.boundary_loops.len(), 2, "two boundary loops");
    let euler = mesh.vertex_count() as i64 - topo.edges as i64 + f as i64;
    assert_eq!(euler, 0, "Euler characteristic of an annulus");

    // Boundary loops lie in the end planes (normal to the truth at its ends; the one-sided
    // second-order difference gets the tangent from the dense samples).
    let n = truth.len();
    let tangent = |a: V3, b: V3, c: V3| [0, 1, 2].map(|k| -3.0 * a[k] + 4.0 * b[k] - c[k]);
    let pt = &truth.points;
    let ends = [
        (pt[0], tangent(pt[0], pt[1], pt[2])),
        (pt[n - 1], tangent(pt[n - 1], pt[n - 2], pt[n - 3])),
    ];
    for lp in &topo.boundary_loops {
        let (c, dir) =
            if norm(sub(pos(mesh, lp[0]), ends[0].0)) < norm(sub(pos(mesh, lp[0]), ends[1].0)) {
                ends[0]
            } else {
                ends[1]
            };
        let dir = dir.map(|x| x / norm(dir));
        for &v in lp {
            let off = dot(sub(pos(mesh, v), c), dir).abs();
            assert!(off < 1e-3 * truth.radii[0], "boundary vertex {v} is {off} off its end plane");
        }
    }
    let first_start = topo
        .boundary_loops
        .iter()
        .any(|lp| norm(sub(pos(mesh, lp[0]), ends[0].0)) < 2.0 * truth.radii[0]);
    assert!(first_start, "one loop at the start");

    // Vertices on the surface; normals point away from the centerline.
    let mut outward = 0usize;
    for (v, p) in mesh.positions.iter().enumerate() {
        let (d, seg, u) = closest_on_truth(truth, p.map(f64::from));
        let r = truth.radii[seg] * (1.0 - u) + truth.radii[seg + 1] * u;
        assert!(
            (d - r).abs() <= surface_tol,
            "vertex {v} at {p:?} is {d} from the centerline (segment {seg} at {u}), radius {r}"
        );
    }
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|v| pos(mesh, v));
        let centroid = [0, 1, 2].map(|k| (a[k] + b[k] + c[k]) / 3.0);
        let (_, seg, u) = closest_on_truth(truth, centroid);
        let (p0, p1) = (truth.points[seg], truth.points[seg + 1]);
        let q = [0, 1, 2].map(|k| p0[k] + u * (p1[k] - p0[k]));
        if dot(cross(sub(b, a), sub(c, a)), sub(centroid, q)) > 0.0 {
            outward += 1;
        }
    }
    assert!(outward as f64 >= 0.995 * f as f64, "only {outward} of {f} triangles face outward");
}

#[test]
fn structured_helix_is_an_open_tube() {
    let params = HelixParams::default();
    let tube = structured_helix(&params).unwrap();
    check_tube(&tube, params.triangles, 1e-4 * params.radius);
    // Ring 0 holds the lowest indices and sits at the start.
    let p0 = tube.mesh.positions[0].map(f64::from);
    assert!((norm(sub(p0, tube.truth.points[0])) - params.radius).abs() < 1e-4);
}

#[test]
fn irregular_helix_is_an_open_tube() {
    let params = HelixParams::default();
    let tube = irregular_helix(&params).unwrap();
    check_tube(&tube, params.triangles, 0.02 * params.radius);
}

#[test]
fn irregular_helix_seeds_differ() {
    let a = irregular_helix(&HelixParams { triangles: 10_000, seed: 1, ..HelixParams::default() })
        .unwrap();
    let b = irregular_helix(&HelixParams { triangles: 10_000, seed: 1, ..HelixParams::default() })
        .unwrap();
    let c = irregular_helix(&HelixParams { triangles: 10_000, seed: 2, ..HelixParams::default() })
        .unwrap();
    assert_eq!(a, b, "same seed, same mesh");
    assert_ne!(a.mesh, c.mesh, "another seed, another triangulation");
}

#[test]
fn truth_of_helix_matches_parameters() {
    let params = HelixParams::default();
    let tube = structured_helix(&params).unwrap();
    let truth = &tube.truth;
    assert!((truth.length() - params.length()).abs() < 1e-3 * params.length());
    let spacing = truth.arc_length[1] - truth.arc_length[0];
    assert!(spacing <= params.radius / 20.0);
    assert!(truth.radii.iter().all(|&r| r == params.radius));
}

#[test]
fn invalid_parameters_are_rejected() {
    let bad = [
        HelixParams { radius: -1.0, ..HelixParams::default() },
        HelixParams { radius: 20.0, ..HelixParams::default() },
        HelixParams { b: 0.5, ..HelixParams::default() },
        HelixParams { a: f64::NAN, ..HelixParams::default() },
        HelixParams { triangles: 10, ..HelixParams::default() },
    ];
    for p in &bad {
        assert!(structured_helix(p).is_err(), "{p:?}");
        assert!(irregular_helix(p).is_err(), "{p:?}");
    }
    // Too coarse a grid for an irregular tube.
    assert!(irregular_helix(&HelixParams { triangles: 1_000, ..HelixParams::default() }).is_err());
}

/// Many seeds and sizes; slow in debug: `cargo test --release -- --ignored`.
#[test]
#[ignore]
fn irregular_helix_many_seeds() {
    for seed in 0..200u64 {
        let triangles = [12_000, 20_000, 35_000, 50_000][seed as usize % 4];
        let params = HelixParams { triangles, seed, ..HelixParams::default() };
        let tube = irregular_helix(&params).unwrap();
        eprintln!("seed {seed}");
        check_tube(&tube, triangles, 0.02 * params.radius);
    }
}

#[test]
fn metrics_on_a_structured_centerline() {
    let params = HelixParams::default();
    let tube = structured_helix(&params).unwrap();
    // The fits recover the generating parameters from the truth.
    let fit = lumen_synth::circle_fit_xy(&tube.truth.points);
    assert!((fit.radius - params.a).abs() < 1e-6, "{fit:?}");
    let pitch = lumen_synth::pitch_fit(&tube.truth.points, fit.center);
    assert!((pitch.b - params.b).abs() < 1e-6, "{pitch:?}");
}

#[test]
fn centerline_error_is_fast_on_big_inputs() {
    // 40k truth segments, 5k centerline points, out of order and some far away.
    let truth = Truth::from_curve(
        |t| [25.0 * t.cos(), 25.0 * t.sin(), 12.0 * t],
        |_| 5.0,
        0.0,
        40.0,
        40_001,
    );
    let mut points: Vec<[f64; 3]> = (0..5_000)
        .map(|i| {
            let t = 40.0 * ((i * 7919) % 5_000) as f64 / 5_000.0;
            [26.0 * t.cos(), 26.0 * t.sin(), 12.0 * t]
        })
        .collect();
    points.extend((0..50).map(|i| [300.0, -200.0, i as f64 * 10.0]));
    let start = std::time::Instant::now();
    let e = lumen_synth::centerline_error(&points, &truth, 10.0);
    let took = start.elapsed().as_secs_f64();
    assert!(took < 2.0, "took {took} s");
    assert!((e.core.p95 - 0.2).abs() < 1e-3, "{e:?}");
    assert!(e.all.max > 10.0);
}

#[test]
fn colon_is_an_open_tube() {
    let params = ColonParams { triangles: 20_000, seed: 3, ..ColonParams::default() };
    let tube = colon(&params).unwrap();
    // At 20k triangles the grid is coarse (about 5 mm); vertices still lie on the wall.
    check_tube(&tube, params.triangles, 0.02 * params.radius);
    let truth = &tube.truth;
    assert!((truth.length() - params.length).abs() < 1e-3 * params.length, "{}", truth.length());
    let spacing = truth.arc_length[1] - truth.arc_length[0];
    assert!(spacing <= params.radius * (1.0 - params.fold_amplitude) / 20.0 + 1e-9);
    let (lo, hi) =
        truth.radii.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &r| (lo.min(r), hi.max(r)));
    assert!((lo - 11.25).abs() < 0.01 && (hi - 18.75).abs() < 0.01, "radii {lo}..{hi}");
}

#[test]
fn colon_is_deterministic_per_seed() {
    let params = ColonParams { triangles: 20_000, seed: 11, ..ColonParams::default() };
    let a = colon(&params).unwrap();
    let b = colon(&params).unwrap();
    assert_eq!(a, b, "same seed, same mesh and truth");
    let c = colon(&ColonParams { seed: 12, ..params.clone() }).unwrap();
    assert_ne!(a.truth, c.truth, "another seed, another centerline");
    assert_ne!(a.mesh, c.mesh);
}

#[test]
fn colon_centerline_keeps_its_clearance() {
    let params = ColonParams { triangles: 20_000, seed: 5, ..ColonParams::default() };
    let tube = colon(&params).unwrap();
    let t = &tube.truth;
    let r_max = params.radius * (1.0 + params.fold_amplitude);
    let neighbourhood = std::f64::consts::PI * 2.0 * r_max;
    for i in (0..t.len()).step_by(8) {
        for j in (i..t.len()).step_by(8) {
            if t.arc_length[j] - t.arc_length[i] > neighbourhood {
                let d = norm(sub(t.points[i], t.points[j]));
                assert!(d > 2.5 * r_max, "points {i} and {j} are {d} apart");
            }
        }
    }
}

#[test]
fn invalid_colon_parameters_are_rejected() {
    let bad = [
        ColonParams { radius: 0.0, ..ColonParams::default() },
        ColonParams { fold_amplitude: 0.9, ..ColonParams::default() },
        ColonParams { fold_period: 1.0, ..ColonParams::default() },
        ColonParams { length: 50.0, ..ColonParams::default() },
        ColonParams { triangles: 10, ..ColonParams::default() },
    ];
    for p in &bad {
        assert!(colon(p).is_err(), "{p:?}");
    }
}

/// Many seeds; slow in debug: `cargo test --release -- --ignored`.
#[test]
#[ignore]
fn colon_many_seeds() {
    for seed in 0..40u64 {
        let triangles = [20_000, 35_000, 50_000][seed as usize % 3];
        let params = ColonParams { triangles, seed, ..ColonParams::default() };
        eprintln!("seed {seed}");
        let tube = colon(&params).unwrap();
        check_tube(&tube, triangles, 0.02 * params.radius);
    }
}

/// Capped helices: watertight (no boundary, Euler characteristic 2) or blind (one loop,
/// Euler 1), manifold, one piece, the vertices on the capsule's surface.
#[test]
fn capped_helices_are_closed_or_blind_capsules() {
    let params = HelixParams { triangles: 10_000, seed: 2, ..HelixParams::default() };
    for (caps, loops, euler) in [(Caps::Closed, 0, 2), (Caps::Blind, 1, 1)] {
        let tube = capped_helix(&params, caps).unwrap();
        let m = &tube.mesh;
        let topo = lumen_mesh::Topology::build(m).unwrap();
        assert_eq!(topo.boundary_loops().len(), loops, "{caps:?}");
        assert!(topo.non_manifold_edges().is_empty());
        assert_eq!(Components::build(m).count(), 1);
        let e = m.vertex_count() as i64 - topo.edge_count() as i64 + m.face_count() as i64;
        assert_eq!(e, euler, "{caps:?}");
        // Every vertex a radius from the (unextended) helix segment.
        let truth = &tube.truth.points;
        for p in &m.positions {
            let p = p.map(f64::from);
            let d = truth
                .windows(2)
                .map(|w| {
                    let (a, b) = (w[0], w[1]);
                    let ab = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
                    let ap = [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
                    let l2 = ab.iter().map(|x| x * x).sum::<f64>();
                    let t =
                        (ap.iter().zip(&ab).map(|(x, y)| x * y).sum::<f64>() / l2).clamp(0.0, 1.0);
                    (0..3).map(|k| (ap[k] - t * ab[k]).powi(2)).sum::<f64>().sqrt()
                })
                .fold(f64::INFINITY, f64::min);
            assert!((d / params.radius - 1.0).abs() < 0.02, "{caps:?}: vertex at {d}");
        }
    }
}

/// Distance from `p` to the segment `a`-`b`.
fn segment_distance(p: V3, a: V3, b: V3) -> f64 {
    let ab = sub(b, a);
    let u = (dot(sub(p, a), ab) / dot(ab, ab)).clamp(0.0, 1.0);
    norm(sub(p, [a[0] + u * ab[0], a[1] + u * ab[1], a[2] + u * ab[2]]))
}

/// Each branch's wall distance at `p`: distance to its truth polyline less its radius.
fn wall_distances(tree: &TreeTube, p: V3) -> Vec<f64> {
    tree.branches
        .iter()
        .map(|t| {
            let d = t
                .points
                .windows(2)
                .map(|w| segment_distance(p, w[0], w[1]))
                .fold(f64::INFINITY, f64::min);
            d - t.radii[0]
        })
        .collect()
}

/// The end planes of a tree's open ends, (point, unit normal pointing into the tube): the
/// root's start and every leaf's end.
fn end_planes(tree: &TreeTube) -> Vec<(V3, V3)> {
    let unit = |v: V3| v.map(|x| x / norm(v));
    let mut planes = Vec::new();
    for (b, t) in tree.branches.iter().enumerate() {
        let (p, n) = (&t.points, t.points.len());
        // The one-sided second-order difference: the tangent from the dense samples.
        let tangent =
            |a: V3, b: V3, c: V3| unit([0, 1, 2].map(|k| -3.0 * a[k] + 4.0 * b[k] - c[k]));
        if tree.parents[b].is_none() {
            planes.push((p[0], tangent(p[0], p[1], p[2])));
        }
        if tree.children(b).next().is_none() {
            planes.push((p[n - 1], tangent(p[n - 1], p[n - 2], p[n - 3])));
        }
    }
    planes
}

/// Checks a generated tree: triangle count, one manifold oriented piece with `loops` boundary
/// loops in the end planes (or none, closed) and the Euler characteristic of a sphere with that
/// many holes, vertices on the union of the tubes away from the creases where walls meet,
/// triangles facing outward, and the truth meeting at the junctions.
fn check_tree(tree: &TreeTube, requested: usize, loops: usize) {
    let mesh = &tree.mesh;
    mesh.validate().expect("valid buffers");
    let f = mesh.face_count();
    let ratio = f as f64 / requested as f64;
    assert!((0.94..=1.06).contains(&ratio), "{f} triangles for {requested} requested");

    let topo = lumen_mesh::Topology::build(mesh).unwrap();
    let diagnosis = Diagnosis::of(mesh, &topo);
    assert!(topo.non_manifold_edges().is_empty(), "{:?}", topo.non_manifold_edges());
    assert!(diagnosis.non_manifold_vertices.is_empty(), "{:?}", diagnosis.non_manifold_vertices);
    assert!(diagnosis.flipped_edges.is_empty(), "orientation flips: {:?}", diagnosis.flipped_edges);
    assert!(diagnosis.degenerate_faces.is_empty() && diagnosis.duplicate_faces.is_empty());
    assert!(diagnosis.isolated_vertices.is_empty());
    assert_eq!(Components::build(mesh).count(), 1, "one connected component");
    assert_eq!(topo.boundary_loops().len(), loops, "boundary loops");
    let euler = mesh.vertex_count() as i64 - topo.edge_count() as i64 + f as i64;
    assert_eq!(euler, 2 - loops as i64, "Euler characteristic of a sphere with {loops} holes");

    // Each loop lies in its own end plane, on the circle of its branch's radius.
    let r_min = tree.branches.iter().map(|t| t.radii[0]).fold(f64::INFINITY, f64::min);
    let planes = end_planes(tree);
    let on_plane = |p: V3| planes.iter().position(|&(c, n)| dot(sub(p, c), n).abs() < 1e-3 * r_min);
    let mut used = vec![false; planes.len()];
    for lp in topo.boundary_loops().iter() {
        let plane = on_plane(pos(mesh, lp[0].0)).expect("loop starts on an end plane");
        assert!(!used[plane], "two loops in end plane {plane}");
        used[plane] = true;
        for v in lp {
            assert_eq!(on_plane(pos(mesh, v.0)), Some(plane), "loop vertex {v:?} off its plane");
        }
    }
    // Zero-area faces (to f32 precision) only at the cuts, where the clip can leave two cut
    // vertices a hair apart on an end plane (as for the tubes).
    for face in &diagnosis.zero_area_faces {
        let t = mesh.triangles[face.0 as usize];
        let cut = t.iter().filter(|&&v| on_plane(pos(mesh, v)).is_some()).count();
        assert!(cut >= 2, "zero-area face {face:?} away from the cuts");
    }

    // On the union of the tubes: the nearest wall through every vertex (to a small fraction of
    // the grid spacing h) but where two siblings' walls are both within 2.5 h: there the
    // chamfer (δ = h) fills their crease, at most δ off the walls, and only round a junction.
    let area: f64 = mesh
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| pos(mesh, v));
            0.5 * norm(cross(sub(b, a), sub(c, a)))
        })
        .sum();
    // The extraction's triangles per h² of surface.
    let h = (8.85 * area / f as f64).sqrt();
    // A sibling crease reaches no farther from its junction than the crotch, r / sin(θ / 2),
    // and the chamfer beyond it.
    let mut narrowest = 180.0f64;
    let reaches: Vec<(V3, f64)> = (0..tree.branches.len())
        .filter_map(|b| {
            let children: Vec<usize> = tree.children(b).collect();
            let [x, y] = children[..] else { return None };
            let (tx, ty) = (&tree.branches[x], &tree.branches[y]);
            narrowest = narrowest.min(start_angle(tx, ty));
            let half = 0.5 * start_angle(tx, ty).to_radians();
            let r = tx.radii[0].max(ty.radii[0]);
            Some((tx.points[0], (r + 3.0 * h) / half.sin()))
        })
        .collect();
    let mut crease = 0;
    for v in 0..mesh.vertex_count() as u32 {
        let p = pos(mesh, v);
        let walls = wall_distances(tree, p);
        let nearest = walls.iter().copied().fold(f64::INFINITY, f64::min);
        let siblings = (0..walls.len()).any(|a| {
            (a + 1..walls.len()).any(|b| {
                tree.parents[a].is_some()
                    && tree.parents[a] == tree.parents[b]
                    && walls[a].max(walls[b]) < 2.5 * h
            })
        });
        if siblings {
            crease += 1;
            assert!(nearest.abs() < 1.5 * h, "crease vertex {v} at {p:?}: {walls:?}");
            let near = reaches.iter().any(|&(j, reach)| norm(sub(p, j)) < reach);
            assert!(near, "crease vertex {v} at {p:?} far from every junction");
        } else {
            assert!(nearest.abs() < 0.02 * h, "vertex {v} at {p:?} is {nearest} off: {walls:?}");
        }
    }
    // Narrower bifurcations have longer crotches.
    if narrowest >= 60.0 {
        assert!(crease < mesh.vertex_count() / 4, "{crease} vertices at creases");
    }

    // Outward: away from the creases, the normal points away from the nearest axis.
    let mut outward = 0usize;
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|v| pos(mesh, v));
        let centroid = [0, 1, 2].map(|k| (a[k] + b[k] + c[k]) / 3.0);
        let (truth, (_, seg, u)) = tree
            .branches
            .iter()
            .map(|t| (t, closest_on_truth(t, centroid)))
            .min_by(|x, y| x.1 .0.total_cmp(&y.1 .0))
            .unwrap();
        let (p0, p1) = (truth.points[seg], truth.points[seg + 1]);
        let q = [0, 1, 2].map(|k| p0[k] + u * (p1[k] - p0[k]));
        if dot(cross(sub(b, a), sub(c, a)), sub(centroid, q)) > 0.0 {
            outward += 1;
        }
    }
    assert!(outward as f64 >= 0.995 * f as f64, "only {outward} of {f} triangles face outward");

    // The truth: children start exactly at their parent's end, the junction.
    assert_eq!(tree.branches.len(), tree.parents.len());
    assert_eq!(tree.parents[0], None);
    let mut junction = 0;
    for b in 0..tree.branches.len() {
        let children: Vec<usize> = tree.children(b).collect();
        if children.is_empty() {
            continue;
        }
        let end = *tree.branches[b].points.last().unwrap();
        assert_eq!(tree.junctions[junction], end, "junction {junction} ends branch {b}");
        for c in children {
            assert!(c > b, "parents come first");
            assert_eq!(tree.branches[c].points[0], end, "branch {c} starts at junction {junction}");
        }
        junction += 1;
    }
    assert_eq!(junction, tree.junctions.len());
    for t in &tree.branches {
        assert!(t.arc_length[0] == 0.0 && t.radii.iter().all(|&r| r == t.radii[0]));
        assert!(t.arc_length[1] <= t.radii[0] / 20.0 + 1e-9);
    }
}

/// Signed volume enclosed by a closed mesh (positive when it faces outward).
fn signed_volume(mesh: &Mesh) -> f64 {
    lumen_test_fixtures::enclosed_volume(&mesh.positions, &mesh.triangles)
}

/// The angle in degrees between two branches' directions at their start.
fn start_angle(a: &Truth, b: &Truth) -> f64 {
    let dir = |t: &Truth| {
        let d = sub(*t.points.last().unwrap(), t.points[0]);
        d.map(|x| x / norm(d))
    };
    dot(dir(a), dir(b)).clamp(-1.0, 1.0).acos().to_degrees()
}

#[test]
fn y_bifurcation_is_an_open_y() {
    let params = YParams { triangles: 30_000, seed: 1, ..YParams::default() };
    let tree = y_bifurcation(&params).unwrap();
    check_tree(&tree, params.triangles, 3);
    assert_eq!(tree.parents, [None, Some(0), Some(0)]);
    assert_eq!(tree.junctions, [[0.0, 0.0, params.length]]);
    let [parent, a, b] = &tree.branches[..] else { panic!("three branches") };
    assert!((parent.length() - params.length).abs() < 1e-9);
    assert!((a.length() - params.child_length).abs() < 1e-9);
    assert!((a.radii[0] - 4.0).abs() < 1e-12 && (b.radii[0] - 4.0).abs() < 1e-12);
    assert!((start_angle(a, b) - params.angle).abs() < 1e-9);
    assert!((start_angle(parent, a) - params.angle / 2.0).abs() < 1e-9);
}

#[test]
fn closed_y_bifurcation_is_watertight() {
    let params = YParams { triangles: 30_000, seed: 2, closed: true, ..YParams::default() };
    let tree = y_bifurcation(&params).unwrap();
    check_tree(&tree, params.triangles, 0);
    assert!(signed_volume(&tree.mesh) > 0.0, "faces outward");
}

#[test]
fn bent_asymmetric_y_bifurcation() {
    let params = YParams {
        triangles: 25_000,
        seed: 3,
        bend: 40.0,
        angle: 110.0,
        ratios: [0.9, 0.5],
        ..YParams::default()
    };
    let tree = y_bifurcation(&params).unwrap();
    check_tree(&tree, params.triangles, 3);
    assert!((tree.branches[0].length() - params.length).abs() < 1e-3);
    assert!((tree.branches[2].radii[0] - 2.5).abs() < 1e-12);
    // The children leave the parent's end tangent at ±angle / 2, in the plane of the bend.
    let t = &tree.branches[0].points;
    let n = t.len();
    // The one-sided second-order difference: the chord's half-step turn off.
    let tangent = [0, 1, 2].map(|k| 3.0 * t[n - 1][k] - 4.0 * t[n - 2][k] + t[n - 3][k]);
    let child = sub(tree.branches[1].points[1], tree.branches[1].points[0]);
    let cos = dot(tangent, child) / (norm(tangent) * norm(child));
    assert!((cos.acos().to_degrees() - 55.0).abs() < 1e-3, "{}", cos.acos().to_degrees());
    assert!(child[1].abs() < 1e-12, "in the xz plane");
}

#[test]
fn binary_tree_is_an_open_tree() {
    let params = TreeParams { triangles: 40_000, seed: 1, ..TreeParams::default() };
    let tree = binary_tree(&params).unwrap();
    check_tree(&tree, params.triangles, 5);
    assert_eq!(tree.parents, [None, Some(0), Some(0), Some(1), Some(1), Some(2), Some(2)]);
    assert_eq!(tree.junctions.len(), 3);
    for (b, t) in tree.branches.iter().enumerate() {
        let level = [0, 1, 1, 2, 2, 2, 2][b];
        let r = params.radius * params.ratio.powi(level);
        let len = params.length * params.length_ratio.powi(level);
        assert!((t.radii[0] - r).abs() < 1e-12 && (t.length() - len).abs() < 1e-9, "branch {b}");
    }
    // Each bifurcation at the angle; the grandchildren's plane turned 90° from their parent's.
    let b = &tree.branches;
    for (x, y) in [(1, 2), (3, 4), (5, 6)] {
        assert!((start_angle(&b[x], &b[y]) - params.angle).abs() < 1e-9);
    }
    let dir = |t: &Truth| sub(*t.points.last().unwrap(), t.points[0]);
    let plane = |x: usize, y: usize| cross(dir(&b[x]), dir(&b[y]));
    for (x, y) in [(3, 4), (5, 6)] {
        let (n0, n1) = (plane(1, 2), plane(x, y));
        assert!(dot(n0, n1).abs() < 1e-9 * norm(n0) * norm(n1), "planes {x},{y} not turned");
    }
}

#[test]
fn closed_binary_tree_is_watertight() {
    let params = TreeParams { triangles: 40_000, seed: 2, closed: true, ..TreeParams::default() };
    let tree = binary_tree(&params).unwrap();
    check_tree(&tree, params.triangles, 0);
    assert!(signed_volume(&tree.mesh) > 0.0, "faces outward");
}

#[test]
fn trees_are_deterministic_per_seed() {
    let params = YParams { triangles: 10_000, seed: 4, ..YParams::default() };
    let a = y_bifurcation(&params).unwrap();
    assert_eq!(a, y_bifurcation(&params).unwrap(), "same seed, same mesh and truth");
    let c = y_bifurcation(&YParams { seed: 5, ..params }).unwrap();
    assert_ne!(a.mesh, c.mesh, "another seed, another triangulation");
    assert_eq!(a.branches, c.branches, "the same truth");
}

#[test]
fn branch_locator_measures_in_branch_radii() {
    let params = TreeParams { triangles: 10_000, seed: 1, ..TreeParams::default() };
    let tree = binary_tree(&params).unwrap();
    let locator = tree.locator();
    // A point one grandchild radius off the middle of branch 4's centerline.
    let t = &tree.branches[4];
    let (mid, next) = (t.points[t.len() / 2], t.points[t.len() / 2 + 1]);
    let along = sub(next, mid);
    let off = cross(along, [0.3, 0.2, 0.9]);
    let off = off.map(|x| x / norm(off) * t.radii[0]);
    let p = [0, 1, 2].map(|k| mid[k] + off[k]);
    let at = locator.locate(p, 1.5);
    assert_eq!(at.branch, 4);
    assert!((at.distance - 1.0).abs() < 1e-9, "{at:?}");
    assert!((at.arc_length - t.arc_length[t.len() / 2]).abs() < 1e-9);
    assert_eq!(at.junction, None);
    // Next to junction 1 (the end of branch 1, radius 4): within 1.5 radii, not within 1.
    let j = tree.junctions[1];
    let q = [j[0] + 5.0, j[1], j[2]];
    assert_eq!(locator.locate(q, 1.5).junction, Some(1));
    assert_eq!(locator.locate(q, 1.0).junction, None);
    assert_eq!(locator.locate(tree.junctions[0], 0.1).junction, Some(0));
}

#[test]
fn tree_truth_csv_names_branches_and_parents() {
    let tree = y_bifurcation(&YParams { triangles: 5_000, ..YParams::default() }).unwrap();
    let csv = tree.to_csv_string();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("x,y,z,radius,arc_length,branch,parent"));
    let rows: Vec<Vec<f64>> =
        lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), tree.branches.iter().map(Truth::len).sum::<usize>());
    assert_eq!(rows[0], [0.0, 0.0, 0.0, 5.0, 0.0, 0.0, -1.0]);
    let first_child = tree.branches[0].len();
    assert_eq!(&rows[first_child][..3], &tree.junctions[0][..]);
    assert_eq!(&rows[first_child][5..], &[1.0, 0.0]);
    assert_eq!(rows.last().unwrap()[5..], [2.0, 0.0]);
}

#[test]
fn invalid_tree_parameters_are_rejected() {
    let y = YParams::default;
    let bad_y = [
        ("angle", YParams { angle: 10.0, ..y() }),
        ("angle", YParams { angle: 170.0, ..y() }),
        ("angle", YParams { angle: f64::NAN, ..y() }),
        ("ratios", YParams { ratios: [0.8, 0.3], ..y() }),
        ("ratios", YParams { ratios: [1.01, 0.8], ..y() }),
        ("radius", YParams { radius: -1.0, ..y() }),
        ("length", YParams { length: 10.0, ..y() }),
        ("child_length", YParams { child_length: 5.0, ..y() }),
        ("bend", YParams { bend: 100.0, ..y() }),
        ("bend", YParams { bend: 88.0, length: 15.0, ..y() }),
        ("triangles", YParams { triangles: 10, ..y() }),
        ("triangles", YParams { triangles: 1_500, ..y() }),
    ];
    for (name, p) in &bad_y {
        match y_bifurcation(p) {
            Err(SynthError::InvalidParameter { name: got, .. }) => assert_eq!(got, *name, "{p:?}"),
            other => panic!("{p:?}: {other:?}"),
        }
    }
    let t = TreeParams::default;
    let bad_tree = [
        ("angle", TreeParams { angle: 5.0, ..t() }),
        ("ratio", TreeParams { ratio: 0.2, ..t() }),
        ("length_ratio", TreeParams { length_ratio: 0.1, ..t() }),
        ("length_ratio", TreeParams { length_ratio: 0.3, ratio: 1.0, ..t() }),
        ("length", TreeParams { length: f64::INFINITY, ..t() }),
    ];
    for (name, p) in &bad_tree {
        match binary_tree(p) {
            Err(SynthError::InvalidParameter { name: got, .. }) => assert_eq!(got, *name, "{p:?}"),
            other => panic!("{p:?}: {other:?}"),
        }
    }
    // Children too close for their length: they would still touch at their outlets.
    let narrow = YParams { angle: 15.0, ..y() };
    assert!(matches!(
        y_bifurcation(&narrow),
        Err(SynthError::BranchesTouch { first: 1, second: 2, .. })
    ));
    // The same in a tree.
    let tree = TreeParams { angle: 15.0, ..t() };
    assert!(matches!(binary_tree(&tree), Err(SynthError::BranchesTouch { .. })));
}

/// Many seeds, angles, ratios and sizes; slow in debug: `cargo test --release -- --ignored`.
#[test]
#[ignore]
fn trees_many_seeds() {
    for seed in 0..60u64 {
        let triangles = [12_000, 25_000, 50_000][seed as usize % 3];
        let angle = [25.0, 45.0, 70.0, 110.0, 165.0][seed as usize % 5];
        let closed = seed % 2 == 1;
        let ratios = [[0.8, 0.8], [1.0, 1.0], [0.9, 0.5], [0.6, 1.0]][(seed as usize / 3) % 4];
        let bend = [0.0, 30.0, 60.0][(seed as usize / 2) % 3];
        let params = YParams {
            triangles,
            seed,
            angle,
            ratios,
            bend,
            closed,
            child_length: 50.0,
            ..YParams::default()
        };
        eprintln!("y {params:?}");
        let tree = y_bifurcation(&params).unwrap();
        check_tree(&tree, triangles, if closed { 0 } else { 3 });
        let params = TreeParams {
            triangles: 2 * triangles,
            seed,
            angle: angle.max(45.0),
            ratio: [0.8, 1.0, 0.6][seed as usize % 3],
            closed,
            ..TreeParams::default()
        };
        eprintln!("tree {params:?}");
        let tree = binary_tree(&params).unwrap();
        check_tree(&tree, 2 * triangles, if closed { 0 } else { 5 });
    }
}
