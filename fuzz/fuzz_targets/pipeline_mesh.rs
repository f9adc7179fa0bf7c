//! The mesh the `pipeline` fuzz target builds from its input; shared with the test that
//! replays the committed findings (`crates/centerline/tests/fuzz_regressions.rs`).

use lumen_mesh::Mesh;

/// A ring-by-ring tube with faces dropped and vertices moved (even first byte), or a free
/// soup of triangles (odd first byte).
pub fn mesh_from(data: &[u8]) -> Option<Mesh> {
    let (&mode, rest) = data.split_first()?;
    if mode % 2 == 0 {
        // A tube of `rings` rings of `m` vertices; then bytes drop faces and move vertices.
        let (&r, rest) = rest.split_first()?;
        let (&s, rest) = rest.split_first()?;
        let (rings, m) = (2 + u32::from(r % 24), 3 + u32::from(s % 24));
        let mut positions: Vec<[f32; 3]> = (0..rings * m)
            .map(|i| {
                let t = (i % m) as f32 / m as f32 * std::f32::consts::TAU;
                [t.cos(), t.sin(), (i / m) as f32 * 0.3]
            })
            .collect();
        let mut triangles = Vec::new();
        for ring in 0..rings - 1 {
            for j in 0..m {
                let (a, b) = (ring * m + j, ring * m + (j + 1) % m);
                triangles.push([a, b, b + m]);
                triangles.push([a, b + m, a + m]);
            }
        }
        for pair in rest.chunks(2) {
            match pair {
                [op, k] if op % 3 == 0 && !triangles.is_empty() => {
                    triangles.swap_remove(*k as usize % triangles.len());
                }
                [op, k] => {
                    let v = *k as usize % positions.len();
                    positions[v][(*op % 3) as usize] += f32::from(*op as i8) / 64.0;
                }
                _ => {}
            }
        }
        Some(Mesh { positions: positions.into(), triangles: triangles.into() })
    } else {
        let (&n, rest) = rest.split_first()?;
        let n = 3 + u32::from(n % 61);
        let positions =
            (0..n).map(|i| [i as f32, (i * i % 7) as f32, (i * 3 % 5) as f32]).collect();
        let triangles = rest
            .chunks_exact(3)
            .map(|t| [u32::from(t[0]) % n, u32::from(t[1]) % n, u32::from(t[2]) % n])
            .collect();
        Some(Mesh { positions, triangles })
    }
}
