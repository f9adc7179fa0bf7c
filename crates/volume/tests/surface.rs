//! Label and level-set surfaces: closed, manifold, outward, where the voxels say; and the
//! centerline of voxelized tubes against their known axes.

use lumen_centerline::{extract, Options};
use lumen_mesh::{Diagnosis, Mesh, Topology};
use lumen_synth::{centerline_error, voxelize, ColonParams, HelixParams, LabelVolume, VoxelGrid};
use lumen_test_fixtures::enclosed_volume;
use lumen_volume::{surface, Frame, Selection, Side, Volume, VolumeError, VoxelData};

fn volume(v: LabelVolume) -> Volume {
    Volume {
        dims: v.dims,
        index_to_world: v.index_to_world,
        frame: Frame::Ras,
        data: VoxelData::from_u8(v.labels),
        segments: Vec::new(),
    }
}

/// Clean as `lumen check` judges it, closed, one piece of genus 0.
fn assert_clean_sphere_like(mesh: &Mesh) {
    let topology = Topology::build(mesh).unwrap();
    let d = Diagnosis::of(mesh, &topology);
    assert!(d.is_clean(), "{d:?}");
    assert!(topology.boundary_loops().is_empty());
    assert_eq!(d.components.len(), 1);
    assert_eq!(d.components[0].handles, 0);
}

/// The axis of the default lumen-synth helix (r = 5), the tube the voxelized tests use.
fn helix_truth() -> lumen_synth::Truth {
    lumen_synth::structured_helix(&HelixParams { triangles: 2_000, ..HelixParams::default() })
        .unwrap()
        .truth
}

/// Signed volume (positive when the normals point out).
fn enclosed(mesh: &Mesh) -> f64 {
    enclosed_volume(&mesh.positions, &mesh.triangles)
}

fn ball(dims: [usize; 3], m: [[f64; 4]; 3], centre: [f64; 3], r: f64) -> Volume {
    let mut labels = vec![0u8; dims.iter().product()];
    for k in 0..dims[2] {
        for j in 0..dims[1] {
            for i in 0..dims[0] {
                let p = [0, 1, 2].map(|a| {
                    m[a][0] * i as f64 + m[a][1] * j as f64 + m[a][2] * k as f64 + m[a][3]
                });
                if (0..3).map(|a| (p[a] - centre[a]).powi(2)).sum::<f64>() < r * r {
                    labels[(k * dims[1] + j) * dims[0] + i] = 3;
                }
            }
        }
    }
    volume(LabelVolume { dims, index_to_world: m, labels })
}

#[test]
fn a_labelled_ball_is_a_closed_outward_sphere() {
    // Anisotropic, and a left-handed matrix (x flipped): still outward.
    for flip in [1.0, -1.0] {
        let m = [[0.8 * flip, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.2, 0.0]];
        let centre = [14.0 * flip, 15.0, 16.0];
        let v = ball([36, 30, 27], m, centre, 10.0);
        let mesh = surface(&v, &Selection::Label { value: 3, layer: 0 }).unwrap();
        assert_clean_sphere_like(&mesh);
        // The averaged indicator's half level lies a little inside a convex wall (by about
        // the neighbourhood's variance times the curvature: 2/3 voxel² x 2/R, 1% of R here).
        let exact = 4.0 / 3.0 * std::f64::consts::PI * 1000.0;
        let ratio = enclosed(&mesh) / exact;
        assert!((0.95..1.0).contains(&ratio), "{} vs {exact}", enclosed(&mesh));
        for p in &mesh.positions {
            let r = (0..3).map(|a| (p[a] as f64 - centre[a]).powi(2)).sum::<f64>().sqrt();
            assert!((r - 10.0).abs() < 0.6, "vertex {p:?} at {r}");
        }
    }
}

#[test]
fn a_label_on_the_border_is_closed_there() {
    let m = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];
    let v = ball([20, 20, 20], m, [0.0, 10.0, 10.0], 6.0);
    assert_clean_sphere_like(&surface(&v, &Selection::NonZero).unwrap());
}

#[test]
fn an_empty_label_names_the_labels_there_are() {
    let m = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];
    let v = ball([12, 12, 12], m, [6.0, 6.0, 6.0], 3.0);
    let three = (0..12 * 12 * 12)
        .filter(|&i| {
            let mut value = [0.0];
            v.data.decode(0, i, &mut value);
            value[0] == 3.0
        })
        .count();
    let zero = 12 * 12 * 12 - three;
    let err = surface(&v, &Selection::Label { value: 7, layer: 0 }).unwrap_err();
    let text = err.to_string();
    let holds = format!("holds label 0: {zero} voxels, label 3: {three} voxels");
    assert!(text.starts_with("label 7: no voxel selected") && text.ends_with(&holds), "{text}");
}

/// Voxels that meet only at edges and corners have no surface (each one alone would be a
/// piece, and no face joins them): an error that says so and where, not an empty mesh.
#[test]
fn voxels_meeting_at_edges_and_corners_only_are_refused_saying_so() {
    let dims = [6usize, 6, 6];
    let mut labels = vec![0u8; dims.iter().product()];
    for (i, j, k) in [(2, 2, 2), (3, 3, 3), (2, 3, 4)] {
        labels[(k * dims[1] + j) * dims[0] + i] = 1;
    }
    let m = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];
    let v = volume(LabelVolume { dims, index_to_world: m, labels });
    let err = surface(&v, &Selection::NonZero).unwrap_err();
    assert!(matches!(err, VolumeError::Scattered { lo: [2, 2, 2], hi: [3, 3, 4], .. }), "{err}");
    assert!(err.to_string().contains("share a face"), "{err}");
}

#[test]
fn a_level_set_is_meshed_at_its_level() {
    // A signed distance to a sphere of radius 7, negative inside.
    let n = 24;
    let mut values = Vec::with_capacity(n * n * n);
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let p = [i, j, k].map(|x| x as f64 - 11.5);
                values.push(((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() - 7.0) as f32);
            }
        }
    }
    let v = Volume {
        dims: [n; 3],
        index_to_world: [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]],
        frame: Frame::Lps,
        data: VoxelData::from_f32(&values),
        segments: Vec::new(),
    };
    let mesh = surface(&v, &Selection::Iso { value: 0.0, inside: Side::Below }).unwrap();
    assert_clean_sphere_like(&mesh);
    for p in &mesh.positions {
        let r = p.iter().map(|&c| (c as f64 - 11.5).powi(2)).sum::<f64>().sqrt();
        assert!((r - 7.0).abs() < 0.05, "vertex {p:?} at {r}");
    }
    // Above the level is inside: the box's outside, a sphere-shaped hole in a closed box.
    let mesh = surface(&v, &Selection::Iso { value: 0.0, inside: Side::Above }).unwrap();
    let topology = Topology::build(&mesh).unwrap();
    assert!(Diagnosis::of(&mesh, &topology).is_clean());
    assert_eq!(Diagnosis::of(&mesh, &topology).components.len(), 2);
}

/// Core (2 r from the ends) error of the centerline of a voxelized tube, in radii.
fn voxel_tube_error(truth: &lumen_synth::Truth, grid: &VoxelGrid) -> lumen_synth::Errors {
    let v = volume(voxelize(std::slice::from_ref(truth), grid).unwrap());
    let mesh = surface(&v, &Selection::Label { value: grid.label as u64, layer: 0 }).unwrap();
    assert_clean_sphere_like(&mesh);
    let cl = extract(&mesh, &Options::default()).unwrap();
    let r = truth.radii.iter().sum::<f64>() / truth.radii.len() as f64;
    centerline_error(&cl.points, truth, 2.0 * r)
}

#[test]
fn voxelized_helix_at_8_voxels_per_radius() {
    let truth = helix_truth();
    let grid = VoxelGrid {
        spacing: [0.55, 0.6, 0.625],
        oblique_degrees: 30.0,
        distractors: 2,
        ..VoxelGrid::default()
    };
    let err = voxel_tube_error(&truth, &grid);
    // Measured: 0.23 / 0.47 / 0.83% of r.
    assert!(err.core.mean <= 0.005 && err.core.p95 <= 0.015 && err.core.max <= 0.03, "{err:?}");
    assert!(err.coverage >= 0.98, "{err:?}");
}

#[test]
fn voxelized_helix_at_4_voxels_per_radius() {
    let truth = helix_truth();
    let grid =
        VoxelGrid { spacing: [1.25, 1.1, 1.2], oblique_degrees: 30.0, ..VoxelGrid::default() };
    let err = voxel_tube_error(&truth, &grid);
    // Measured: 0.96 / 2.08 / 2.95% of r.
    assert!(err.core.mean <= 0.015 && err.core.p95 <= 0.04 && err.core.max <= 0.08, "{err:?}");
    assert!(err.coverage >= 0.98, "{err:?}");
}

#[test]
fn voxelized_colon_at_8_voxels_per_radius() {
    let params = ColonParams { triangles: 20_000, seed: 2, ..ColonParams::default() };
    let truth = lumen_synth::colon(&params).unwrap().truth;
    let s = params.radius / 8.0;
    let grid =
        VoxelGrid { spacing: [s, 0.9 * s, s], oblique_degrees: 30.0, ..VoxelGrid::default() };
    let err = voxel_tube_error(&truth, &grid);
    // The accuracy issue's colon limits (mean 1%, p95 3%, max 5% of r), not the volume
    // issue's 0.5 / 1.5 / 3%: the meshed colon itself is at 0.5-0.7% mean, its folds tilting
    // the cuts' tangent. Measured here: 0.71 / 1.78 / 2.45% (seed 2).
    assert!(err.core.mean <= 0.01 && err.core.p95 <= 0.03 && err.core.max <= 0.05, "{err:?}");
}

/// A vessel a voxel in radius: the average alone puts most of its voxels outside (the helix
/// came out as 8 pieces); each voxel's own side, kept where a face neighbour shares it,
/// keeps it one tube. Measured: 16.5 / 28.9 / 34.2% of r, coverage 0.998.
#[test]
fn a_vessel_a_voxel_thick_is_one_tube() {
    let truth = helix_truth();
    let grid =
        VoxelGrid { spacing: [5.0, 4.4, 4.8], oblique_degrees: 30.0, ..VoxelGrid::default() };
    let err = voxel_tube_error(&truth, &grid);
    assert!(err.core.mean <= 0.25 && err.coverage >= 0.98, "{err:?}");
}

/// Two slabs a voxel apart: the average across the gap is 18 of 27, but the gap's voxels
/// are outside with outside face neighbours, so the walls stay apart.
#[test]
fn a_gap_of_one_voxel_between_two_walls_stays_open() {
    let dims = [12usize, 12, 12];
    let mut labels = vec![0u8; dims.iter().product()];
    for k in 2..10 {
        for j in 2..10 {
            for i in (2..5).chain(6..9) {
                labels[(k * dims[1] + j) * dims[0] + i] = 1;
            }
        }
    }
    let m = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];
    let mesh =
        surface(&volume(LabelVolume { dims, index_to_world: m, labels }), &Selection::NonZero)
            .unwrap();
    let topology = Topology::build(&mesh).unwrap();
    let d = Diagnosis::of(&mesh, &topology);
    assert!(d.is_clean(), "{d:?}");
    assert_eq!(d.components.len(), 2, "{d:?}");
    assert!(d.components.iter().all(|c| c.handles == 0));
    assert!(enclosed(&mesh) > 0.0);
}

/// One mask written as NIfTI, NRRD and MetaImage (each in its own frame) and read back into
/// RAS: one centerline, to 1e-6 of its extent (NIfTI's single-precision matrix).
#[test]
fn one_mask_in_three_formats_gives_one_centerline() {
    let truth = helix_truth();
    let grid =
        VoxelGrid { spacing: [0.8, 0.7, 0.9], oblique_degrees: 30.0, ..VoxelGrid::default() };
    let v = volume(voxelize(std::slice::from_ref(&truth), &grid).unwrap());
    let dir = std::env::temp_dir().join(format!("lumen-volume-formats-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let lines: Vec<Vec<[f64; 3]>> = ["tube.nii.gz", "tube.nrrd", "tube.mha"]
        .iter()
        .map(|name| {
            let path = dir.join(name);
            lumen_volume::write_volume(&path, &v).unwrap();
            let back = lumen_volume::read_volume(&path, &lumen_volume::ReadOptions::default())
                .unwrap()
                .into_frame(Frame::Ras);
            let mesh = surface(&back, &Selection::NonZero).unwrap();
            extract(&mesh, &Options::default()).unwrap().points
        })
        .collect();
    // Relative to the centerline's extent (NIfTI keeps its matrix in single precision).
    let (lo, hi) =
        lines[0].iter().fold(([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]), |(lo, hi), p| {
            ([0, 1, 2].map(|k| lo[k].min(p[k])), [0, 1, 2].map(|k| hi[k].max(p[k])))
        });
    let extent = (0..3).map(|k| (hi[k] - lo[k]).powi(2)).sum::<f64>().sqrt();
    for other in &lines[1..] {
        assert_eq!(other.len(), lines[0].len());
        for (a, b) in lines[0].iter().zip(other) {
            let d = (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt();
            assert!(d <= 1e-6 * extent, "{a:?} vs {b:?}: {} of the extent", d / extent);
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The fast surface against a slow search: one vertex on each grid edge whose ends the
/// averaged indicator (each voxel's own side kept, below) puts on either side of 1/2, over
/// the whole padded box, and on no other edge (the other vertices are loop centres, inside a
/// cube); labels touching the border, several runs per row, a plane count that is no
/// multiple of the slab.
#[test]
fn every_crossed_edge_has_its_vertex() {
    let dims = [23usize, 17, 19];
    let mut state = 7u64;
    let mut next = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 33) as f64 / (1u64 << 31) as f64
    };
    let centres: Vec<([f64; 3], f64)> = (0..6)
        .map(|_| ([next() * 23.0, next() * 17.0, next() * 19.0], 1.5 + 3.0 * next()))
        .collect();
    let mut labels = vec![0u8; dims.iter().product()];
    for k in 0..dims[2] {
        for j in 0..dims[1] {
            for i in 0..dims[0] {
                let p = [i as f64, j as f64, k as f64];
                let hit = centres
                    .iter()
                    .any(|(c, r)| (0..3).map(|a| (p[a] - c[a]).powi(2)).sum::<f64>() < r * r);
                labels[(k * dims[1] + j) * dims[0] + i] =
                    u8::from(hit || (i + j * 3 + k * 7) % 29 == 0);
            }
        }
    }
    let at = |i: i64, j: i64, k: i64| -> f64 {
        let inside = (0..3).all(|a| [i, j, k][a] >= 0 && [i, j, k][a] < dims[a] as i64);
        if inside {
            labels[(k as usize * dims[1] + j as usize) * dims[0] + i as usize] as f64
        } else {
            0.0
        }
    };
    let field = |i: i64, j: i64, k: i64| {
        let mut sum = 0.0;
        for dk in -1..=1 {
            for dj in -1..=1 {
                for di in -1..=1 {
                    sum += at(i + di, j + dj, k + dk);
                }
            }
        }
        // The voxel's own side, where a face neighbour shares it, with the average's margin.
        let own = at(i, j, k) > 0.0;
        let faces = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)];
        let joined = faces.iter().any(|&(di, dj, dk)| (at(i + di, j + dj, k + dk) > 0.0) == own);
        let sum = match (own, joined) {
            (true, true) => sum.max(27.0 - sum),
            (false, true) => sum.min(27.0 - sum),
            _ => sum,
        };
        0.5 - sum / 27.0
    };
    // Every voxel of the volume and one beyond: the fast code's box is no bigger.
    let mut crossed = Vec::new();
    for k in -2..=dims[2] as i64 + 1 {
        for j in -2..=dims[1] as i64 + 1 {
            for i in -2..=dims[0] as i64 + 1 {
                let f0 = field(i, j, k);
                for axis in 0..3 {
                    let d = [0, 1, 2].map(|a| i64::from(a == axis));
                    if (f0 < 0.0) != (field(i + d[0], j + d[1], k + d[2]) < 0.0) {
                        crossed.push(([i, j, k], axis));
                    }
                }
            }
        }
    }
    let v = volume(LabelVolume {
        dims,
        index_to_world: [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]],
        labels,
    });
    let mesh = surface(&v, &Selection::NonZero).unwrap();
    // A vertex on a grid edge has two whole coordinates (and the third 1% of the edge or more
    // from them).
    let whole = |c: f32| (c - c.round()).abs() < 1e-4;
    let mut on_edges: Vec<([i64; 3], usize)> = mesh
        .positions
        .iter()
        .filter_map(|p| {
            let axis = (0..3).find(|&a| !whole(p[a]))?;
            (0..3)
                .all(|a| a == axis || whole(p[a]))
                .then(|| ([0, 1, 2].map(|a| p[a].floor() as i64), axis))
        })
        .collect();
    on_edges.sort();
    crossed.sort();
    assert_eq!(on_edges, crossed);
    let topology = Topology::build(&mesh).unwrap();
    assert!(Diagnosis::of(&mesh, &topology).is_clean());
    assert!(topology.boundary_loops().is_empty());
}

#[test]
fn a_level_set_with_an_infinite_background_is_meshed() {
    let n = 16;
    let mut values = Vec::with_capacity(n * n * n);
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let p = [i, j, k].map(|x| x as f64 - 7.5);
                let d = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() - 4.0;
                values.push(if d > 1.5 { f32::INFINITY } else { d as f32 });
            }
        }
    }
    let v = Volume {
        dims: [n; 3],
        index_to_world: [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]],
        frame: Frame::Ras,
        data: VoxelData::from_f32(&values),
        segments: Vec::new(),
    };
    let mesh = surface(&v, &Selection::Iso { value: 0.0, inside: Side::Below }).unwrap();
    assert_clean_sphere_like(&mesh);
    assert!(mesh.positions.iter().flatten().all(|c| c.is_finite()));
}

#[test]
fn data_that_does_not_fill_its_grid_is_refused() {
    let v = Volume {
        dims: [4, 4, 4],
        index_to_world: [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]],
        frame: Frame::Ras,
        data: VoxelData::from_u8(vec![1; 60]),
        segments: Vec::new(),
    };
    assert!(matches!(
        surface(&v, &Selection::NonZero),
        Err(lumen_volume::VolumeError::DataSize { dims: [4, 4, 4], voxels: 60 })
    ));
}

/// Smoothing takes the noise out of a ball's wall without shrinking it, and keeps the
/// triangles as they were.
#[test]
fn smoothing_evens_a_balls_wall_without_shrinking_it() {
    let m = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];
    let centre = [14.3, 15.1, 16.2];
    let mut raw = surface(&ball([30, 31, 33], m, centre, 10.0), &Selection::NonZero).unwrap();
    // Vertex noise of 0.3 voxel: the high frequencies the filter is for.
    let mut state = 5u32;
    for p in &mut raw.positions {
        for c in p.iter_mut() {
            state = state.wrapping_mul(1_103_515_245).wrapping_add(12_345);
            *c += 0.3 * ((state >> 8) as f32 / (1 << 24) as f32 - 0.5);
        }
    }
    let smooth = lumen_volume::smooth(&raw, &lumen_volume::Smoothing::default()).unwrap();
    let radii = |mesh: &Mesh| -> (f64, f64) {
        let r: Vec<f64> = mesh
            .positions
            .iter()
            .map(|p| (0..3).map(|a| (p[a] as f64 - centre[a]).powi(2)).sum::<f64>().sqrt())
            .collect();
        let mean = r.iter().sum::<f64>() / r.len() as f64;
        (mean, (r.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / r.len() as f64).sqrt())
    };
    let ((m0, s0), (m1, s1)) = (radii(&raw), radii(&smooth));
    assert!(s1 < 0.6 * s0, "roughness {s0} -> {s1}");
    assert!((m1 - m0).abs() < 0.02 * m0, "mean radius {m0} -> {m1}");
    assert_eq!(smooth.triangles, raw.triangles);
    assert_clean_sphere_like(&smooth);
}

/// White noise: about 1,700 cubes of random sign patterns, many with ambiguous faces, each
/// decided by both cubes sharing it. The surface is still closed, manifold and outward.
#[test]
fn noise_is_meshed_closed_manifold_and_outward() {
    let dims = [14usize, 11, 13];
    let mut state = 5u64;
    let values: Vec<f32> = (0..dims.iter().product::<usize>())
        .map(|_| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
        })
        .collect();
    let inside = values.iter().filter(|&&v| v < 0.0).count() as f64;
    let v = Volume {
        dims,
        index_to_world: [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]],
        frame: Frame::Ras,
        data: VoxelData::from_f32(&values),
        segments: Vec::new(),
    };
    let mesh = surface(&v, &Selection::Iso { value: 0.0, inside: Side::Below }).unwrap();
    let topology = Topology::build(&mesh).unwrap();
    let d = Diagnosis::of(&mesh, &topology);
    assert!(d.is_clean(), "{d:?}");
    assert!(topology.boundary_loops().is_empty());
    // About a unit cube of inside per inside voxel centre (0.88 here); reversed, it would be
    // negative.
    let ratio = enclosed(&mesh) / inside;
    assert!((0.5..1.5).contains(&ratio), "{} enclosed for {inside} inside voxels", enclosed(&mesh));
}
