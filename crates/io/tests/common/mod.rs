//! Shared by the integration tests: an allocation probe, so a test can bound the largest
//! allocation a reader makes, and a small open tube.

use lumen_mesh::Mesh;

#[global_allocator]
static PROBE: lumen_test_fixtures::AllocationProbe = lumen_test_fixtures::AllocationProbe;

pub use lumen_test_fixtures::largest_allocation;

/// The bounds the tests put on `largest_allocation` mean something only while the probe is
/// this binary's allocator.
#[test]
fn the_probe_sees_an_allocation() {
    let (v, largest) = largest_allocation(|| vec![1u8; 1 << 20]);
    assert_eq!((v.len(), largest), (1 << 20, 1 << 20));
}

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
