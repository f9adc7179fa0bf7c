//! A mesh reduced for display: vertex clustering on a grid (Rossignac and Borrel), which
//! keeps the shape to about one cell and costs one pass.

use std::collections::HashMap;

use lumen_mesh::Mesh;

/// `mesh` with about `target` triangles at most, and the cell size used (`None`: it was
/// under `target` and is returned as it is).
pub fn decimate(mesh: &Mesh, target: usize) -> (Mesh, Option<f64>) {
    if mesh.face_count() <= target || target == 0 {
        return (mesh.clone(), None);
    }
    let mean_edge = mean_edge(mesh);
    // Clustering at cell h keeps about (edge / h)^2 of the vertices, and the triangles
    // follow; a few shrinking steps land under the target.
    let mut h = mean_edge * (mesh.face_count() as f64 / target as f64).sqrt();
    loop {
        let reduced = cluster(mesh, h);
        if reduced.face_count() <= target {
            return (reduced, Some(h));
        }
        h *= 1.25;
    }
}

fn mean_edge(mesh: &Mesh) -> f64 {
    let step = (mesh.face_count() / 10_000).max(1);
    let (mut sum, mut n) = (0.0, 0usize);
    for t in mesh.triangles.iter().step_by(step) {
        for k in 0..3 {
            let (a, b) = (mesh.positions[t[k] as usize], mesh.positions[t[(k + 1) % 3] as usize]);
            let d: f32 = (0..3).map(|i| (a[i] - b[i]) * (a[i] - b[i])).sum();
            sum += f64::from(d).sqrt();
            n += 1;
        }
    }
    if n == 0 {
        1.0
    } else {
        (sum / n as f64).max(f64::MIN_POSITIVE)
    }
}

/// One vertex per occupied cell of side `h`, at the mean of its vertices; triangles whose
/// corners fall in fewer than three cells are dropped.
fn cluster(mesh: &Mesh, h: f64) -> Mesh {
    let mut cell_of: HashMap<[i64; 3], u32> = HashMap::new();
    let mut sums: Vec<[f64; 4]> = Vec::new();
    let remap: Vec<u32> = mesh
        .positions
        .iter()
        .map(|p| {
            let key = p.map(|c| (f64::from(c) / h).floor() as i64);
            let id = *cell_of.entry(key).or_insert_with(|| {
                sums.push([0.0; 4]);
                (sums.len() - 1) as u32
            });
            let s = &mut sums[id as usize];
            for k in 0..3 {
                s[k] += f64::from(p[k]);
            }
            s[3] += 1.0;
            id
        })
        .collect();
    let positions = sums.iter().map(|s| [0, 1, 2].map(|k| (s[k] / s[3]) as f32)).collect();
    let triangles = mesh
        .triangles
        .iter()
        .map(|t| t.map(|v| remap[v as usize]))
        .filter(|[a, b, c]| a != b && b != c && a != c)
        .collect();
    Mesh { positions, triangles }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_large_mesh_comes_under_the_target_and_keeps_its_extent() {
        let tube = lumen_synth::structured_helix(&lumen_synth::HelixParams {
            triangles: 200_000,
            ..Default::default()
        })
        .unwrap();
        let (small, h) = decimate(&tube.mesh, 20_000);
        assert!(h.is_some());
        assert!(
            small.face_count() <= 20_000 && small.face_count() > 5_000,
            "{}",
            small.face_count()
        );
        let (lo, hi) = tube.mesh.bounding_box().unwrap();
        let (slo, shi) = small.bounding_box().unwrap();
        for k in 0..3 {
            assert!((lo[k] - slo[k]).abs() < 1.0 && (hi[k] - shi[k]).abs() < 1.0);
        }
        let (same, none) = decimate(&small, 1_000_000);
        assert!(none.is_none() && same == small);
    }
}
