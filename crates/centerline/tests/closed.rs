//! Tubes with fewer than two open ends: closed by caps, or blind at one end. The ends are
//! found on the mesh alone.

use glam::DVec3;
use lumen_centerline::{extract, Options};
use lumen_mesh::{Mesh, Topology};
use lumen_synth::{centerline_error, irregular_helix, HelixParams};

/// Closes the boundary loops `which` (indices into the loop list) with a fan round a new
/// vertex half a radius out from the loop's centroid along the tube, a blunt cap.
fn cap(mesh: &mut Mesh, which: &[usize], radius: f64) {
    let topology = Topology::build(mesh).unwrap();
    let loops: Vec<Vec<u32>> =
        topology.boundary_loops().iter().map(|l| l.iter().map(|v| v.0).collect()).collect();
    let pos = |m: &Mesh, v: u32| DVec3::from(m.positions[v as usize].map(f64::from));
    let all: DVec3 = mesh.positions.iter().map(|p| DVec3::from(p.map(f64::from))).sum::<DVec3>()
        / mesh.vertex_count() as f64;
    for &k in which {
        let lp = &loops[k];
        let c = lp.iter().map(|&v| pos(mesh, v)).sum::<DVec3>() / lp.len() as f64;
        // Newell's normal, turned away from the tube's bulk.
        let mut n = (0..lp.len())
            .map(|i| (pos(mesh, lp[i]) - c).cross(pos(mesh, lp[(i + 1) % lp.len()]) - c))
            .sum::<DVec3>()
            .normalize();
        if n.dot(c - all) < 0.0 {
            n = -n;
        }
        let apex = c + n * (0.5 * radius);
        mesh.positions.push(apex.as_vec3().to_array());
        let a = mesh.vertex_count() as u32 - 1;
        // The boundary runs one way round the hole; the fan's faces run the other way.
        for i in 0..lp.len() {
            mesh.triangles.push([lp[(i + 1) % lp.len()], lp[i], a]);
        }
    }
}

fn helix() -> (HelixParams, lumen_synth::Tube) {
    let params = HelixParams { triangles: 20_000, seed: 3, ..HelixParams::default() };
    let tube = irregular_helix(&params).unwrap();
    (params, tube)
}

/// Distance from `p` to the nearer of the truth's two ends.
fn to_ends(p: [f64; 3], truth: &lumen_synth::Truth) -> [f64; 2] {
    let (a, b) = (truth.points[0], *truth.points.last().unwrap());
    [a, b].map(|q| DVec3::from(p).distance(DVec3::from(q)))
}

#[test]
fn closed_tube_is_extracted_end_to_end() {
    let (params, mut tube) = helix();
    cap(&mut tube.mesh, &[0, 1], params.radius);
    assert!(Topology::build(&tube.mesh).unwrap().boundary_loops().is_empty());
    let cl = extract(&tube.mesh, &Options::default()).unwrap();
    let r = params.radius;
    // Each end of the centerline within 1.5 r of a different true end (the caps add 0.5 r).
    let (first, last) =
        (to_ends(cl.points[0], &tube.truth), to_ends(*cl.points.last().unwrap(), &tube.truth));
    let near = |d: [f64; 2], k: usize| d[k] <= 1.5 * r;
    assert!(
        (near(first, 0) && near(last, 1)) || (near(first, 1) && near(last, 0)),
        "ends {first:?} {last:?}"
    );
    // The core, 2 r inside the true ends, to the accuracy issue's limits for 5k-50k.
    let err = centerline_error(&cl.points, &tube.truth, 2.0 * r);
    assert!(err.core.mean <= 0.0075, "{err:?}");
    assert!(err.core.p95 <= 0.015, "{err:?}");
    assert!(err.core.max <= 0.02, "{err:?}");
}

#[test]
fn blind_ended_tube_finds_its_far_end() {
    let (params, mut tube) = helix();
    cap(&mut tube.mesh, &[1], params.radius);
    assert_eq!(Topology::build(&tube.mesh).unwrap().boundary_loops().len(), 1);
    let cl = extract(&tube.mesh, &Options::default()).unwrap();
    let r = params.radius;
    let (first, last) =
        (to_ends(cl.points[0], &tube.truth), to_ends(*cl.points.last().unwrap(), &tube.truth));
    // It starts at the open end and runs to the capped one.
    assert!(
        first.iter().any(|&d| d <= 1.5 * r) && last.iter().any(|&d| d <= 1.5 * r),
        "{first:?} {last:?}"
    );
    assert!(DVec3::from(cl.points[0]).distance(DVec3::from(*cl.points.last().unwrap())) > 10.0 * r);
    let err = centerline_error(&cl.points, &tube.truth, 2.0 * r);
    assert!(err.core.mean <= 0.0075 && err.core.max <= 0.02, "{err:?}");
}
