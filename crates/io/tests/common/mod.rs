//! Shared by the integration tests: an allocation probe, so a test can bound the largest
//! allocation a reader makes, and a small open tube.

use lumen_mesh::Mesh;

lumen_test_fixtures::install_allocation_probe!();

pub use lumen_test_fixtures::largest_allocation;

/// An open tube: `around` vertices per ring, `rings` rings.
pub fn tube(around: u32, rings: u32) -> Mesh {
    let mut positions = Vec::new();
    for r in 0..rings {
        for a in 0..around {
            let t = a as f32 / around as f32 * std::f32::consts::TAU;
            positions.push([t.cos(), t.sin(), r as f32 * 0.5 - 1.0]);
        }
    }
    let mut triangles = Vec::new();
    for r in 0..rings - 1 {
        for a in 0..around {
            let (i, j) = (r * around + a, r * around + (a + 1) % around);
            triangles.push([i, j, j + around]);
            triangles.push([i, j + around, i + around]);
        }
    }
    Mesh::new(positions, triangles).unwrap()
}
