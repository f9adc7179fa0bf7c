//! Shared by the integration tests: an allocation probe, so a test can bound the largest
//! allocation a reader makes, and a small open tube.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use lumen_mesh::Mesh;

struct Probe;

thread_local! {
    static LARGEST: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Probe {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = LARGEST.try_with(|l| l.set(l.get().max(layout.size())));
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let _ = LARGEST.try_with(|l| l.set(l.get().max(layout.size())));
        // SAFETY: as above.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = LARGEST.try_with(|l| l.set(l.get().max(new_size)));
        // SAFETY: as above.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as above.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static PROBE: Probe = Probe;

/// Runs `f` and returns its result with the largest allocation it made.
pub fn largest_allocation<T>(f: impl FnOnce() -> T) -> (T, usize) {
    LARGEST.with(|l| l.set(0));
    let out = f();
    (out, LARGEST.with(|l| l.get()))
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
