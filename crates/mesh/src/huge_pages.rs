//! An allocator for programs that build big flat buffers: the system's, with every
//! allocation of 2 MiB or more marked for transparent huge pages.
//!
//! A million-triangle mesh and its topology live in a few dozen buffers of megabytes, each
//! touched for the first time by one pass. With 4 KiB pages the kernel takes a fault, and
//! zeroes a page, every 4 KiB of that pass: on the 1M colon 13% of `lumen extract`'s
//! time went to page faults. Asked for huge pages (`madvise(MADV_HUGEPAGE)`, what glibc's
//! `glibc.malloc.hugetlb=1` tunable does), a fault maps 2 MiB. Where the kernel's
//! transparent huge pages are off (`never`) the advice does nothing; where they are
//! `always` it was done already. Small allocations are left alone: the advice costs a
//! system call.

use std::alloc::{GlobalAlloc, Layout, System};

/// The system allocator, with allocations of 2 MiB or more advised to use
/// transparent huge pages (Linux; elsewhere it is the system allocator). Install it in a
/// binary with `#[global_allocator] static A: lumen_mesh::HugePages = lumen_mesh::HugePages;`.
pub struct HugePages;

/// The size of a huge page on x86-64 and of the common arm64 configuration: smaller
/// allocations cannot hold one.
const HUGE: usize = 2 << 20;

#[cfg(target_os = "linux")]
fn advise(ptr: *mut u8, size: usize) {
    if ptr.is_null() || size < HUGE {
        return;
    }
    // madvise wants a page-aligned start; the kernel applies huge pages to the 2 MiB-aligned
    // stretches inside the range.
    const PAGE: usize = 4096;
    let start = (ptr as usize).next_multiple_of(PAGE);
    let end = (ptr as usize + size) & !(PAGE - 1);
    if end > start {
        // SAFETY: the range lies inside an allocation just made; MADV_HUGEPAGE changes how
        // its pages are backed, not their contents, and a failure leaves them as they were.
        unsafe {
            libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn advise(_ptr: *mut u8, _size: usize) {}

// SAFETY: every call is the system allocator's with the same arguments; `advise` only adds
// a hint on memory the call returned.
unsafe impl GlobalAlloc for HugePages {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the caller's contract, passed on.
        let ptr = unsafe { System.alloc(layout) };
        advise(ptr, layout.size());
        ptr
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the caller's contract, passed on.
        let ptr = unsafe { System.alloc_zeroed(layout) };
        advise(ptr, layout.size());
        ptr
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract, passed on.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: the caller's contract, passed on.
        let new = unsafe { System.realloc(ptr, layout, new_size) };
        if new_size > layout.size() {
            advise(new, new_size);
        }
        new
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn allocates_reads_back_and_grows_as_the_system_allocator() {
        let a = HugePages;
        for size in [16, HUGE - 1, HUGE, 3 * HUGE + 5] {
            let layout = Layout::from_size_align(size, 64).unwrap();
            // SAFETY: a non-zero size; each pointer is freed once with its layout.
            unsafe {
                let p = a.alloc_zeroed(layout);
                assert!(!p.is_null() && (p as usize).is_multiple_of(64));
                assert!(std::slice::from_raw_parts(p, size).iter().all(|&b| b == 0));
                p.write_bytes(7, size);
                let q = a.realloc(p, layout, 2 * size);
                assert!(std::slice::from_raw_parts(q, size).iter().all(|&b| b == 7));
                a.dealloc(q, Layout::from_size_align(2 * size, 64).unwrap());
            }
        }
    }
}
