//! Real anatomical surfaces from `../shared/data/real/`: each file judged on its own, skipped
//! out loud where it is absent (a failure with `LUMEN_REQUIRE_REAL_DATA=1`).

use glam::DVec3;
use lumen_centerline::{extract, extract_tree, CenterlineTree, Method, Options};
use lumen_test_fixtures::{
    mean_offset_in_radii, nearest_on, point_triangle_distance, real_file as real,
};

#[test]
fn open_descending_colon_extracts_with_both_methods() {
    let Some(path) = real("gca00020_colon_descending_DSJ-SF-.ply") else { return };
    let mesh = lumen_io::read_mesh(&path).unwrap();
    // The source's counts (shared/data/real/README.md: V and T, as VTK read the GCA file).
    assert_eq!((mesh.vertex_count(), mesh.face_count()), (9_421, 18_644));
    for method in [Method::Paper, Method::Planar] {
        check_colon_centerline(&mesh, method);
    }
}

fn check_colon_centerline(mesh: &lumen_mesh::Mesh, method: Method) {
    let centerline = extract(mesh, &Options { method, ..Options::default() }).unwrap();
    let (lo, hi) = mesh.bounding_box().unwrap();
    assert!(centerline.len() > 50, "{} points", centerline.len());
    for p in &centerline.points {
        for k in 0..3 {
            assert!(p[k] >= lo[k] as f64 && p[k] <= hi[k] as f64, "{p:?} outside the box");
        }
    }
    // The segment runs a long way: its centerline is longer than the box's largest side.
    let side = (0..3).map(|k| hi[k] - lo[k]).fold(0.0f32, f32::max) as f64;
    assert!(centerline.length() > side, "length {} vs box side {side}", centerline.length());
    assert!(centerline.radii.iter().all(|&r| r > 0.0 && r < side));
}

/// The accuracy issue's real-surface check: every point of the default centerline is inside
/// the surface and at least a quarter of its local radius away from the wall.
#[test]
fn descending_colon_centerline_stays_inside_away_from_the_wall() {
    let Some(path) = real("gca00020_colon_descending_DSJ-SF-.ply") else { return };
    let mesh = lumen_io::read_mesh(&path).unwrap();
    let cl = extract(&mesh, &Options::default()).unwrap();
    let tri = triangles(&mesh);
    let inside = Inside::new(&mesh);
    let last = cl.len() - 1;
    for (i, p) in cl.points.iter().map(|&p| DVec3::from(p)).enumerate() {
        // The end points lie on the caps.
        if i != 0 && i != last {
            assert!(inside.contains(p), "point {i} {p:?} is outside");
        }
        let wall = tri
            .iter()
            .map(|t| point_triangle_distance(p.to_array(), &t.map(|q| q.to_array())))
            .fold(f64::INFINITY, f64::min);
        let local = cl.section_radii[i];
        assert!(wall >= 0.25 * local, "point {i}: {wall} from the wall, local radius {local}");
    }
}

fn triangles(mesh: &lumen_mesh::Mesh) -> Vec<[DVec3; 3]> {
    let pos = |v: u32| DVec3::from(mesh.positions[v as usize].map(f64::from));
    mesh.triangles.iter().map(|t| t.map(pos)).collect()
}

/// Inside a surface, its open ends capped by fans around their centroids.
struct Inside {
    capped: Vec<[DVec3; 3]>,
}

impl Inside {
    fn new(mesh: &lumen_mesh::Mesh) -> Self {
        let pos = |v: u32| DVec3::from(mesh.positions[v as usize].map(f64::from));
        let mut capped = triangles(mesh);
        for lp in lumen_mesh::Topology::build(mesh).unwrap().boundary_loops().iter() {
            let c = lp.iter().map(|v| pos(v.0)).sum::<DVec3>() / lp.len() as f64;
            for k in 0..lp.len() {
                capped.push([c, pos(lp[k].0), pos(lp[(k + 1) % lp.len()].0)]);
            }
        }
        Self { capped }
    }

    /// Ray parity; a ray through an edge may count twice, so five directions vote.
    fn contains(&self, p: DVec3) -> bool {
        let directions = [
            DVec3::new(0.3, 0.5, 0.81),
            DVec3::new(-0.7, 0.2, 0.68),
            DVec3::new(0.1, -0.9, 0.42),
            DVec3::new(0.8, 0.6, -0.1),
            DVec3::new(-0.2, -0.3, -0.93),
        ];
        let hits = |d: DVec3| {
            self.capped.iter().filter(move |t| ray_crossing(p, d, t).is_some_and(|at| at > 0.0))
        };
        let odd = |d: &DVec3| hits(*d).count() % 2 == 1;
        directions.iter().filter(|d| odd(d)).count() >= 3
    }
}

/// Möller-Trumbore: where the line `o + t d` crosses triangle `t`, as its parameter; `None`
/// where it misses it or runs parallel to it.
fn ray_crossing(o: DVec3, d: DVec3, t: &[DVec3; 3]) -> Option<f64> {
    let (e1, e2) = (t[1] - t[0], t[2] - t[0]);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 {
        return None;
    }
    let s = o - t[0];
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = d.dot(q) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0).then(|| e2.dot(q) / det)
}

/// The authors' midline of a GCA surface, `None` where the file is absent; a file that is
/// present but unreadable fails the test.
fn midline(name: &str) -> Option<Vec<DVec3>> {
    let path = real(&format!("reference_centerlines/{name}"))?;
    let points = lumen_test_fixtures::midline(&path).unwrap_or_else(|e| panic!("{e}"));
    Some(points.into_iter().map(DVec3::from).collect())
}

fn polyline_length(points: &[DVec3]) -> f64 {
    points.windows(2).map(|w| w[0].distance(w[1])).sum()
}

/// Closed surfaces: the ends are found on the mesh alone, end to end along the authors'
/// midline; the large intestine's handle is reported and cut open. Side pouches and touching
/// loops split the front into a tree; `--trunk` gives the tube end to end.
#[test]
fn closed_intestines_run_between_the_midlines_ends() {
    // The least coverage of the midline. The small intestine's is the figure (95%);
    // the issue asks only "a usable centerline" of the large one, so its 97% is a regression
    // bound below what this count measures. Measured: 95.8% (small), 98.2% (large).
    for (surface, path, handle, least) in [
        ("gca00090_small_intestine_20k.ply", "gca00090_small_intestine_path.jsn", false, 0.95),
        ("gca00090_large_intestine_20k.ply", "gca00090_large_intestine_path.jsn", true, 0.97),
    ] {
        let (Some(mesh_path), Some(reference)) = (real(surface), midline(path)) else { continue };
        let csv =
            std::env::temp_dir().join(format!("lumen-real-{}-{surface}.csv", std::process::id()));
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_lumen"))
            .args(["extract", mesh_path.to_str().unwrap(), "--trunk", "-o", csv.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(out.status.success(), "{surface}: {}", String::from_utf8_lossy(&out.stderr));
        let stderr = String::from_utf8_lossy(&out.stderr);
        let warned = stderr.contains("1 handle(s)") && stderr.contains("1 cycle(s)");
        assert_eq!(warned, handle, "{surface}: {stderr}");
        let text = std::fs::read_to_string(&csv).unwrap();
        let rows: Vec<Vec<f64>> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        assert!(rows.iter().all(|r| r[9] == 0.0), "{surface}: one centerline");
        let points: Vec<DVec3> = rows.iter().map(|r| DVec3::new(r[0], r[1], r[2])).collect();
        let mesh = lumen_io::read_mesh(&mesh_path).unwrap();
        let inside = Inside::new(&mesh);
        // The ends are the surface's own far vertices.
        let inner = &points[1..points.len() - 1];
        let outside: Vec<usize> =
            (0..inner.len()).filter(|&i| !inside.contains(inner[i])).collect();
        assert!(outside.is_empty(), "{surface}: points {outside:?} outside");
        // Its two ends at the midline's two ends (within 2 cm), its length within 15%.
        let (a, b) = (reference[0], *reference.last().unwrap());
        let (p, q) = (points[0], *points.last().unwrap());
        let ends = (p.distance(a).max(q.distance(b))).min(p.distance(b).max(q.distance(a)));
        assert!(ends < 20.0, "{surface}: ends {ends} mm from the midline's");
        let ratio = polyline_length(&points) / polyline_length(&reference);
        assert!((0.85..1.15).contains(&ratio), "{surface}: length ratio {ratio}");
        let line: Vec<(DVec3, f64)> = points.iter().zip(&rows).map(|(&p, r)| (p, r[5])).collect();
        let covered = coverage(&reference, &line);
        assert!(covered > least, "{surface}: {covered} of the midline within half a radius");
    }
}

/// The fraction of `reference`'s length within half the local section radius of `line`
/// (the radius interpolated along the nearest segment).
fn coverage(reference: &[DVec3], line: &[(DVec3, f64)]) -> f64 {
    let lines = [line.iter().map(|&(p, r)| (p.to_array(), r)).collect::<Vec<_>>()];
    let (mut near, mut total) = (0.0, 0.0);
    for w in reference.windows(2) {
        let (p, weight) = ((w[0] + w[1]) / 2.0, w[0].distance(w[1]));
        let (d, r, _) = nearest_on(&lines, p.to_array());
        total += weight;
        if d <= 0.5 * r {
            near += weight;
        }
    }
    near / total
}

/// Every point of a tree inside its surface, and one end of a branch at each boundary loop
/// (within the loop's mean radius of its centroid).
fn check_tree(mesh: &lumen_mesh::Mesh, tree: &CenterlineTree) {
    let inside = Inside::new(mesh);
    for (b, cl) in tree.branches.iter().enumerate() {
        let n = cl.len();
        for (i, p) in cl.points.iter().enumerate() {
            // Ends at an open boundary lie on its cap.
            let at_loop = (i == 0 && tree.parents[b].is_none()) || i + 1 == n;
            assert!(at_loop || inside.contains(DVec3::from(*p)), "branch {b} point {i} {p:?}");
        }
    }
    let ends: Vec<DVec3> = (0..tree.len())
        .flat_map(|b| {
            let cl = &tree.branches[b];
            let first = tree.parents[b].is_none().then(|| cl.points[0]);
            first.into_iter().chain(cl.points.last().copied())
        })
        .map(DVec3::from)
        .collect();
    let pos = |v: lumen_mesh::VertexId| DVec3::from(mesh.position(v).map(f64::from));
    for (k, lp) in lumen_mesh::Topology::build(mesh).unwrap().boundary_loops().iter().enumerate() {
        let c = lp.iter().map(|&v| pos(v)).sum::<DVec3>() / lp.len() as f64;
        let r = lp.iter().map(|&v| pos(v).distance(c)).sum::<f64>() / lp.len() as f64;
        let near = ends.iter().map(|e| e.distance(c)).fold(f64::INFINITY, f64::min);
        assert!(near < r, "loop {k}: nearest branch end {near} from it, radius {r}");
    }
}

/// Gmsh's vessel trees: a branch ends at each of their open ends.
#[test]
fn vessel_trees_have_a_branch_end_at_every_open_end() {
    // Boundary loops as shared/data/real/README.md counts them (VTK, on the source STLs).
    for (name, loops) in [("gmsh_cerebral_tree.ply", 9), ("gmsh_aorta_patientBIG.ply", 7)] {
        let Some(path) = real(name) else { continue };
        let mesh = lumen_io::read_mesh(&path).unwrap();
        let tree = extract_tree(&mesh, &Options::default()).unwrap();
        let leaves = (0..tree.len()).filter(|&b| !tree.parents.contains(&Some(b))).count();
        assert_eq!(leaves, loops - 1, "{name}: one leaf per outlet");
        check_tree(&mesh, &tree);
    }
}

/// VMTK's aorta bifurcation, open and capped: three branches, one at each end, every point
/// inside, and away from the junction (two of its radii) and from the ends of VMTK's lines
/// (which stop short of the caps) within 10% of VMTK's radius of its centerline on average.
#[test]
fn aorta_bifurcation_follows_vmtks_centerline() {
    // VMTK's lines, with its radius at each point; where the file is absent the shapes are
    // still checked.
    let vmtk = real("reference_centerlines/vmtk_aorta-centerline.vtp").map(|path| {
        let vmtk = lumen_io::read_polydata(&path).unwrap();
        let radius = &vmtk.point_array("MaximumInscribedSphereRadius").unwrap().values;
        let lines: Vec<Vec<([f64; 3], f64)>> = vmtk
            .lines
            .iter()
            .map(|l| l.iter().map(|&i| (vmtk.points[i as usize], radius[i as usize])).collect())
            .collect();
        assert_eq!(lines.len(), 2);
        lines
    });
    for name in ["vmtk_aorta_bifurcation_open.ply", "vmtk_aorta_bifurcation_closed.ply"] {
        let Some(path) = real(name) else { continue };
        let mesh = lumen_io::read_mesh(&path).unwrap();
        let tree = extract_tree(&mesh, &Options::default()).unwrap();
        assert_eq!((tree.len(), tree.junctions.len()), (3, 1), "{name}");
        check_tree(&mesh, &tree);
        let Some(lines) = &vmtk else { continue };
        let points = tree.branches.iter().flat_map(|b| b.points.iter().copied());
        let (mean, count) = mean_offset_in_radii(lines, points, tree.junctions[0].point);
        assert!(count > 20 && mean <= 0.10, "{name}: mean {mean} of VMTK's radius over {count}");
    }
}

/// A batch over the whole folder: every file extracted and reported.
#[test]
fn batch_over_the_real_surfaces_reports_each() {
    let Some(dir) = real("") else { return };
    let out_dir = std::env::temp_dir().join(format!("lumen-real-batch-{}", std::process::id()));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_lumen"))
        .args(["extract", dir.to_str().unwrap(), "--out-dir", out_dir.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let plys = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "ply"))
        .count();
    assert_eq!(json["inputs"].as_u64(), Some(plys as u64));
    for row in json["results"].as_array().unwrap() {
        assert_eq!(row["ok"], true, "{row}");
        assert!(std::path::Path::new(row["output"].as_str().unwrap()).exists());
    }
}

/// The tool-independent measure: each midline point's radius is the median distance
/// of the surface vertices nearest it; it is covered when `line` passes within half that.
fn midline_coverage(mesh: &lumen_mesh::Mesh, midline: &[DVec3], line: &[DVec3]) -> f64 {
    let mut nearest: Vec<Vec<f64>> = vec![Vec::new(); midline.len()];
    for p in mesh.positions.iter().map(|p| DVec3::from(p.map(f64::from))) {
        let (k, d) = midline
            .iter()
            .map(|m| m.distance(p))
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        nearest[k].push(d);
    }
    let polyline = [line.iter().map(|p| (p.to_array(), 0.0)).collect::<Vec<_>>()];
    let mut covered = 0;
    for (m, ds) in midline.iter().zip(&mut nearest) {
        ds.sort_by(f64::total_cmp);
        // A point no vertex is nearest to is judged on no radius: not covered.
        let r = ds.get(ds.len() / 2).copied().unwrap_or(0.0);
        covered += usize::from(nearest_on(&polyline, m.to_array()).0 <= 0.5 * r);
    }
    covered as f64 / midline.len() as f64
}

/// GCA 00060's large intestine segment `name` and its stretch `points` of the authors'
/// midline; `None` (the test skipped) without `../shared`.
fn large_intestine_segment(
    name: &str,
    points: std::ops::RangeInclusive<usize>,
) -> Option<(lumen_mesh::Mesh, Vec<DVec3>)> {
    let surface = real(&format!("gca00060/large-intestine-{name}.vtk"))?;
    let path = real("gca00060/large_intestine_path.jsn")?;
    let midline =
        lumen_test_fixtures::midline(&path).unwrap()[points].iter().map(|&p| p.into()).collect();
    Some((lumen_io::read_mesh(&surface).unwrap(), midline))
}

/// The `--trunk` centerline of `mesh`, from its far end with `reverse`.
fn trunk_line(mesh: &lumen_mesh::Mesh, reverse: bool) -> Vec<DVec3> {
    let options = lumen_pipeline::ExtractOptions { trunk: true, reverse, ..Default::default() };
    let tree = lumen_pipeline::extract(mesh, &options).unwrap().tree;
    assert_eq!(tree.branches.len(), 1);
    tree.branches[0].points.iter().map(|&p| DVec3::from(p)).collect()
}

/// GCA 00060's caecum: a wide pouch with three openings, its inlet (the cut to the ascending
/// colon), the ileocaecal valve and the appendix orifice. The front passes beside the orifice
/// without splitting round it; the trunk must still run from the inlet to the orifice, as the
/// authors' midline does, inside the surface.
#[test]
fn the_caecums_trunk_runs_from_its_inlet_to_the_appendix_orifice() {
    // The caecum's stretch of the midline (shared/data/real/README.md).
    let Some((mesh, midline)) = large_intestine_segment("ICVc-AO", 1548..=1608) else { return };
    let line = trunk_line(&mesh, false);
    let covered = midline_coverage(&mesh, &midline, &line);
    assert!(covered >= 0.97, "{covered} of the midline covered");
    // Every segment inside, sampled at tenths (its ends are on the openings' caps).
    let inside = Inside::new(&mesh);
    for (i, w) in line.windows(2).enumerate() {
        for t in 1..10 {
            let p = w[0].lerp(w[1], t as f64 / 10.0);
            assert!(inside.contains(p), "segment {i} leaves the surface at {p}");
        }
    }
}

/// GCA 00060's ascending colon (HF+-ICVc), a short wide bag: most cuts near its two
/// oblique openings leave the tube by them, and the front passes its outlet (the cut to the
/// caecum) into a pouch beyond it. Such cuts give way to the front's rings from after its
/// first levels and before it came to the outlet: 0.804 of the midline was covered before.
#[test]
fn the_ascending_colons_trunk_takes_the_rings_where_cuts_leave_by_its_openings() {
    let Some((mesh, midline)) = large_intestine_segment("HF+-ICVc", 1394..=1551) else { return };
    let line = trunk_line(&mesh, false);
    let covered = midline_coverage(&mesh, &midline, &line);
    assert!(covered >= 0.84, "{covered} of the midline covered");
}

/// GCA 00090's `organ` intestine (`large` or `small`, 20k triangles) and its authors'
/// midline; `None` (the test skipped) without `../shared`.
fn gca00090(organ: &str) -> Option<(lumen_mesh::Mesh, Vec<DVec3>)> {
    let surface = real(&format!("gca00090_{organ}_intestine_20k.ply"))?;
    let midline = midline(&format!("gca00090_{organ}_intestine_path.jsn"))?;
    Some((lumen_io::read_mesh(&surface).unwrap(), midline))
}

/// A closed surface's direction is the far end the search happens to find first, so the
/// trunk must come out as well from either end. From the anus, GCA 00090's large
/// intestine's trunk once lost its whole ascending colon: its sections (25-30 mm) are wider
/// than the line's median, and the fork in the caecum trimmed every such point back.
#[test]
fn the_large_intestines_trunk_covers_its_midline_from_either_end() {
    let Some((mesh, midline)) = gca00090("large") else { return };
    for reverse in [false, true] {
        let line = trunk_line(&mesh, reverse);
        let covered = midline_coverage(&mesh, &midline, &line);
        // Measured: 0.960 and 0.952, from the anus 0.745 before. (The shared scorer, which
        // gives a point no vertex is nearest to its neighbours' radius: 0.966 and 0.956.)
        assert!(covered >= 0.95, "reverse {reverse}: {covered} of the midline covered");
    }
}

/// Each triangle of `mesh` split into four at its edges' midpoints: the same surface, four
/// times the triangles.
fn subdivided(mesh: &lumen_mesh::Mesh) -> lumen_mesh::Mesh {
    let mut positions: Vec<[f32; 3]> = mesh.positions.to_vec();
    let mut middle = std::collections::HashMap::new();
    let mut mid = |a: u32, b: u32, positions: &mut Vec<[f32; 3]>| {
        *middle.entry((a.min(b), a.max(b))).or_insert_with(|| {
            let (p, q) = (positions[a as usize], positions[b as usize]);
            positions.push([0, 1, 2].map(|k| (p[k] + q[k]) / 2.0));
            positions.len() as u32 - 1
        })
    };
    let mut triangles = Vec::new();
    for &[a, b, c] in mesh.triangles.iter() {
        let (ab, bc, ca) =
            (mid(a, b, &mut positions), mid(b, c, &mut positions), mid(c, a, &mut positions));
        triangles.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
    }
    lumen_mesh::Mesh::new(positions, triangles).unwrap()
}

/// GCA 00060's segment `name` as given and [`subdivided`], and how much of its midline
/// stretch `points` the trunk of each covers (scored on the surface as given).
fn covered_as_given_and_subdivided(
    name: &str,
    points: std::ops::RangeInclusive<usize>,
) -> Option<(lumen_mesh::Mesh, lumen_mesh::Mesh, [f64; 2])> {
    let (mesh, midline) = large_intestine_segment(name, points)?;
    let finer = subdivided(&mesh);
    let covered = [&mesh, &finer].map(|m| midline_coverage(&mesh, &midline, &trunk_line(m, false)));
    Some((mesh, finer, covered))
}

/// GCA 00060's transverse colon, a short bag whose sections have a second lobe beside the
/// lumen: the area centroids sat in the waist between the lobes, half a radius off the
/// authors' midline, and the coverage went with the triangulation (0.977 as given, 0.931 with
/// the triangles split in four). Through the sections' widest lobes it is the same at both.
#[test]
fn the_transverse_colons_trunk_follows_its_sections_widest_lobe_as_given_and_subdivided() {
    let Some((mesh, finer, covered)) = covered_as_given_and_subdivided("SF+-HF-", 1266..=1352)
    else {
        return;
    };
    // Measured: 0.989 at both; through the waists 0.966 and 0.920.
    assert!(covered.iter().all(|&c| c >= 0.97), "{covered:?} of the midline covered");
    assert!((covered[0] - covered[1]).abs() <= 0.01, "{covered:?}");
    let inside = Inside::new(&mesh);
    for (i, w) in trunk_line(&finer, false).windows(2).enumerate() {
        for t in 0..10 {
            let p = w[0].lerp(w[1], t as f64 / 10.0);
            assert!(i == 0 && t == 0 || inside.contains(p), "segment {i} leaves at {p}");
        }
    }
}

/// GCA 00060's rectum and sigmoid (A-DSJ): with its triangles split in four, cuts on its
/// bends were walked across into the next limb, within the 1.5 ring radii then allowed, and
/// the line crossed the bends. Such cuts give way to their rings now.
#[test]
fn the_sigmoids_trunk_covers_its_midline_as_given_and_subdivided() {
    let Some((_, _, covered)) = covered_as_given_and_subdivided("A-DSJ", 0..=914) else { return };
    // Measured: 0.992 and 0.987 (0.979 and 0.952 before the rings stood in for far cuts;
    // 0.979 and 0.987 before segments through the wall were rerouted).
    assert!(covered.iter().all(|&c| c >= 0.97), "{covered:?} of the midline covered");
    assert!((covered[0] - covered[1]).abs() <= 0.015, "{covered:?}");
}

/// GCA 00090's large intestine with its triangles split in four: a cut beside the caecum,
/// plausible for its wide ring, had its pole in lumen the line comes to 80 midline points
/// on, and the line ran out to it and back (1.134 times the midline's length). A point that
/// revisits the line elsewhere is dropped.
#[test]
fn the_large_intestines_trunk_runs_its_caecum_once_subdivided() {
    let Some((mesh, midline)) = gca00090("large") else { return };
    let line = trunk_line(&subdivided(&mesh), false);
    let ratio = polyline_length(&line) / polyline_length(&midline);
    let covered = midline_coverage(&mesh, &midline, &line);
    // Measured: 1.081 and 0.978 (1.134 and 0.971 before).
    assert!(ratio < 1.1, "length {ratio} of the midline's");
    assert!(covered >= 0.95, "{covered} of the midline covered");
}

/// GCA 00090's small intestine with its triangles split in 16: at a loop that lies beside
/// itself, the front's split put the junction where the branches' axes came nearest, between
/// the loop's two limbs and a radius off both, and the trunk lost the 130 mm of loop between.
/// Such axes do not meet, and the junction is the front's own.
#[test]
fn the_small_intestines_trunk_covers_its_midline_as_given_and_subdivided_twice() {
    let Some((mesh, midline)) = gca00090("small") else { return };
    let finer = subdivided(&subdivided(&mesh));
    let covered = [&mesh, &finer].map(|m| midline_coverage(&mesh, &midline, &trunk_line(m, false)));
    // Measured: 0.928 and 0.931; 0.909 and 0.913 before segments through the wall were
    // rerouted, and 0.909 and 0.883 before the junction rule (by the shared scorer, which
    // gives a point no vertex is nearest to its neighbours' radius, 0.967 and 0.971 now).
    assert!(covered.iter().all(|&c| c >= 0.92), "{covered:?} of the midline covered");
    assert!((covered[0] - covered[1]).abs() <= 0.01, "{covered:?}");
}

/// The first segment of `line` that meets a face of `mesh`, exactly (Möller and Trumbore),
/// other than at its ends (a closed tube's line ends on a vertex).
fn segment_through_a_face(mesh: &lumen_mesh::Mesh, line: &[DVec3]) -> Option<usize> {
    let faces = triangles(mesh);
    line.windows(2).position(|w| {
        let crosses = |t| ray_crossing(w[0], w[1] - w[0], t);
        faces.iter().any(|t| crosses(t).is_some_and(|at| (1e-9..1.0 - 1e-9).contains(&at)))
    })
}

/// Trunks whose segments cut through the wall where the cuts had failed: across a bend's
/// inner wall (the 00090 small intestine, 4 segments of 10-24 mm), out to a point in a fused
/// chamber of the sigmoid (A-DSJ, 31 mm), into the ileum's next loop (one). Each such segment
/// is rerouted through the lumen now, and none meets a face.
#[test]
fn the_trunks_segments_stay_inside_where_they_had_cut_through_the_wall() {
    let Some((sigmoid, sigmoid_midline)) = large_intestine_segment("A-DSJ", 0..=914) else {
        return;
    };
    let Some((small, _)) = gca00090("small") else { return };
    let Some(ileum) = real("gca00020_small_intestine_ileum.ply") else { return };
    let ileum = lumen_io::read_mesh(&ileum).unwrap();
    for (name, mesh) in [("A-DSJ", &sigmoid), ("00090 small", &small), ("00020 ileum", &ileum)] {
        let line = trunk_line(mesh, false);
        assert_eq!(segment_through_a_face(mesh, &line), None, "{name}: a segment leaves");
    }
    // The sigmoid's line no longer runs out to its chamber and back.
    let line = trunk_line(&sigmoid, false);
    let ratio = polyline_length(&line) / polyline_length(&sigmoid_midline);
    let covered = midline_coverage(&sigmoid, &sigmoid_midline, &line);
    // Measured: 1.043 and 0.993 (1.063 and 0.980 before).
    assert!(ratio < 1.05 && covered >= 0.99, "length {ratio}, {covered} of the midline covered");
}

/// GCA 00090's small intestine subdivided once. A junction there fell on a waisted cut's
/// centroid, which the parent alone then traded for the cut's pole: its children started 7.9
/// and 2.2 mm from its end, and the trunk ran from that end to a child's second point through
/// the wall. That segment's test for the wall looked only from the wall nearest one of its
/// ends, whose descent towards the segment's middle stopped 12 mm from it. Every branch
/// starts where its parent ends, and no trunk segment meets a face.
#[test]
fn the_small_intestines_branches_meet_at_their_junctions_subdivided() {
    let Some((mesh, _)) = gca00090("small") else { return };
    let finer = subdivided(&mesh);
    let tree = extract_tree(&finer, &Options::default()).unwrap();
    for (b, parent) in tree.parents.iter().enumerate() {
        let Some(p) = *parent else { continue };
        let (end, start) = (tree.branches[p].points.last(), tree.branches[b].points.first());
        assert_eq!(end, start, "branch {b} does not start at its parent {p}'s end");
    }
    assert_eq!(segment_through_a_face(&mesh, &trunk_line(&finer, false)), None);
}

/// The 00020 ileum with its vertices and faces renumbered (a fixed shuffle): the same trunk.
/// A cut's walk started at the seed's first edge across the plane, in the numbering's order;
/// where the plane passes the seed's faces twice that picked another loop, and this trunk
/// moved by 0.011 radii (or lost a point) under a renumbering.
#[test]
fn a_renumbered_ileum_gives_the_same_trunk() {
    let Some(path) = real("gca00020_small_intestine_ileum.ply") else { return };
    let mesh = lumen_io::read_mesh(&path).unwrap();
    let renumbered = renumbered(&mesh);
    let (a, b) = (trunk_line(&mesh, false), trunk_line(&renumbered, false));
    assert_eq!(a.len(), b.len());
    // A billionth of the ileum's radius, about 11 mm.
    let moved = a.iter().zip(&b).map(|(p, q)| p.distance(*q)).fold(0.0, f64::max);
    assert!(moved < 1e-9 * 11.0, "moved by {moved}");
}

/// `mesh` with its vertices and its faces in another order (fixed shuffles from a linear
/// congruential sequence, far from the file's): the same surface, numbered otherwise.
fn renumbered(mesh: &lumen_mesh::Mesh) -> lumen_mesh::Mesh {
    let shuffle = |n: usize, seed: u64| {
        let mut keys: Vec<(u64, usize)> = (0..n)
            .map(|i| ((i as u64 + seed).wrapping_mul(6364136223846793005).rotate_left(17), i))
            .collect();
        keys.sort_unstable();
        keys.into_iter().map(|(_, i)| i).collect::<Vec<usize>>()
    };
    let order = shuffle(mesh.positions.len(), 1);
    let mut new_index = vec![0u32; order.len()];
    order.iter().enumerate().for_each(|(new, &old)| new_index[old] = new as u32);
    let positions = order.iter().map(|&old| mesh.positions[old]).collect();
    let faces = shuffle(mesh.triangles.len(), 2);
    let triangles =
        faces.iter().map(|&f| mesh.triangles[f].map(|v| new_index[v as usize])).collect();
    lumen_mesh::Mesh::new(positions, triangles).unwrap()
}
