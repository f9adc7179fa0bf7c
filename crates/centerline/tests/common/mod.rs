//! Helpers shared by the centerline crate's integration tests (not every test binary uses
//! every one).
#![allow(dead_code)]

use lumen_mesh::Mesh;

/// Greatest common divisor.
pub fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// `mesh` with vertex `v` renumbered `v * step mod n`: the same surface, another numbering.
pub fn renumbered(mesh: &Mesh, step: u64) -> Mesh {
    let n = mesh.positions.len() as u64;
    assert_eq!(gcd(step, n), 1, "{step} does not permute {n} vertices");
    let perm: Vec<u32> = (0..n).map(|v| (v * step % n) as u32).collect();
    let mut positions = vec![[0f32; 3]; n as usize];
    for (v, &w) in perm.iter().enumerate() {
        positions[w as usize] = mesh.positions[v];
    }
    let triangles: Vec<[u32; 3]> =
        mesh.triangles.iter().map(|t| t.map(|v| perm[v as usize])).collect();
    Mesh { positions: positions.into(), triangles: triangles.into() }
}
