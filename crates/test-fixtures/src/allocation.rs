//! An allocation probe, so a test can bound the largest allocation a reader makes. A test
//! binary installs it with [`install_allocation_probe!`](crate::install_allocation_probe).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, recording each thread's largest request.
pub struct AllocationProbe;

thread_local! {
    static LARGEST: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: every call is forwarded unchanged to the system allocator.
unsafe impl GlobalAlloc for AllocationProbe {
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

/// Runs `f` and returns its result with the largest allocation it made on this thread (zero
/// where the probe is not the binary's allocator).
pub fn largest_allocation<T>(f: impl FnOnce() -> T) -> (T, usize) {
    LARGEST.with(|l| l.set(0));
    let out = f();
    (out, LARGEST.with(|l| l.get()))
}

/// Makes [`AllocationProbe`] this test binary's allocator, with a test that it sees an
/// allocation: the bounds put on [`largest_allocation`] mean something only while it is.
#[macro_export]
macro_rules! install_allocation_probe {
    () => {
        #[global_allocator]
        static PROBE: $crate::AllocationProbe = $crate::AllocationProbe;

        #[test]
        fn the_probe_sees_an_allocation() {
            let (v, largest) = $crate::largest_allocation(|| vec![1u8; 1 << 20]);
            assert_eq!((v.len(), largest), (1 << 20, 1 << 20));
        }
    };
}
