//! An allocator for programs that build big flat buffers: the system's for small
//! allocations, and for big ones a mapping of their own, on huge pages where it can hold one.
//!
//! A million-triangle mesh and its topology live in a few dozen buffers of megabytes, each
//! touched for the first time by one pass. With 4 KiB pages the kernel takes a fault, and
//! zeroes a page, every 4 KiB of that pass (about 3 us a fault on a virtual machine). Asked
//! for transparent huge pages (`madvise(MADV_HUGEPAGE)`), a fault maps 2 MiB, but only where
//! a whole aligned 2 MiB lies inside the mapping. The system allocator places a buffer
//! anywhere, and once it has freed a big one it serves the next from its heap: a u32 per
//! vertex of the 1M colon (2.04 MB) never held an aligned 2 MiB, and the 1M extraction
//! took 8,000 faults. So a buffer of 2 MiB or more is mapped here at a 2 MiB boundary, its
//! length rounded up to whole huge pages where that wastes little (a 16th of it, or 512
//! KiB): the 1M extraction takes 450 faults. A buffer from 256 KiB that holds no huge page
//! is mapped populated (`MADV_POPULATE_WRITE`), one call in place of a fault a page, at
//! about half the cost. Where the kernel's transparent huge pages are off (`never`) the
//! advice does nothing, and where it cannot populate the pages fault in as before.

use std::alloc::{GlobalAlloc, Layout, System};

/// The system allocator for allocations under 256 KiB; on Linux, bigger ones mapped on
/// their own at a 2 MiB boundary, on transparent huge pages where they hold one (elsewhere
/// it is the system allocator). Install it in a binary with
/// `#[global_allocator] static A: lumen_mesh::HugePages = lumen_mesh::HugePages;`.
pub struct HugePages;

/// The size of a huge page on x86-64 and of the common arm64 configuration.
const HUGE: usize = 2 << 20;
const PAGE: usize = 4096;
/// The smallest allocation mapped here: below it a mapping's system calls cost more than
/// its faults.
const SMALLEST: usize = 256 << 10;

/// Whether an allocation is mapped here rather than by the system allocator.
fn mapped(layout: Layout) -> bool {
    cfg!(target_os = "linux") && layout.size() >= SMALLEST && layout.align() <= HUGE
}

/// The length of the mapping for `size` bytes: whole huge pages where that adds at most a
/// 16th of the size or 512 KiB, so that peak memory grows by little, else whole pages. (A
/// u32 per vertex of the 1M colon is 2.04 MB, 2.6% short of 2 MiB; a u32 per half-edge of
/// the 150k colon is 1.82 MB.)
fn mapping_len(size: usize) -> usize {
    let huge = size.next_multiple_of(HUGE);
    if huge - size <= (size / 16).max(HUGE / 4) {
        huge
    } else {
        size.next_multiple_of(PAGE)
    }
}

#[cfg(target_os = "linux")]
mod map {
    use super::{mapping_len, HUGE};
    use libc::c_void;

    /// An unadvised zeroed mapping of `len` bytes (a multiple of the page) at a 2 MiB
    /// boundary, or null.
    fn reserve(len: usize) -> *mut u8 {
        let Some(span) = len.checked_add(HUGE) else { return std::ptr::null_mut() };
        let prot = libc::PROT_READ | libc::PROT_WRITE;
        let flags = libc::MAP_PRIVATE | libc::MAP_ANONYMOUS;
        // SAFETY: a fresh private anonymous mapping; only the pieces of it before the
        // boundary and after `len` bytes from there are unmapped.
        unsafe {
            let base = libc::mmap(std::ptr::null_mut(), span, prot, flags, -1, 0);
            if base == libc::MAP_FAILED {
                return std::ptr::null_mut();
            }
            let base = base as usize;
            let start = base.next_multiple_of(HUGE);
            if start > base {
                libc::munmap(base as *mut c_void, start - base);
            }
            let end = start + len;
            if base + span > end {
                libc::munmap(end as *mut c_void, base + span - end);
            }
            start as *mut u8
        }
    }

    /// Huge pages for a mapping that holds one.
    ///
    /// # Safety
    /// `ptr` is a mapping of this allocator's, `len` bytes long.
    unsafe fn advise_huge(ptr: *mut u8, len: usize) {
        if len >= HUGE {
            // SAFETY: the caller's contract; the advice changes how pages are backed, not
            // their contents, and a failure leaves them as they were.
            unsafe { libc::madvise(ptr as *mut c_void, len, libc::MADV_HUGEPAGE) };
        }
    }

    /// A zeroed mapping for `size` bytes, or null.
    pub fn alloc(size: usize) -> *mut u8 {
        let len = mapping_len(size);
        let ptr = reserve(len);
        if ptr.is_null() {
            return ptr;
        }
        if len >= HUGE {
            // SAFETY: just mapped, `len` bytes.
            unsafe { advise_huge(ptr, len) };
        } else {
            // SAFETY: as above; populating writes zeroes the kernel would have faulted in,
            // and a kernel without it (before 5.14) refuses, leaving them to fault.
            unsafe { libc::madvise(ptr as *mut c_void, len, libc::MADV_POPULATE_WRITE) };
        }
        ptr
    }

    /// # Safety
    /// `ptr` came from [`alloc`] or [`realloc`] for `size` bytes.
    pub unsafe fn dealloc(ptr: *mut u8, size: usize) {
        // SAFETY: the caller's contract: the whole mapping.
        unsafe { libc::munmap(ptr as *mut c_void, mapping_len(size)) };
    }

    /// The mapping for `old` bytes at `ptr` resized to `new`, or null (the old one kept).
    ///
    /// # Safety
    /// `ptr` came from [`alloc`] or [`realloc`] for `old` bytes; `new` is mapped here too.
    pub unsafe fn realloc(ptr: *mut u8, old: usize, new: usize) -> *mut u8 {
        let (old_len, new_len) = (mapping_len(old), mapping_len(new));
        if new_len <= old_len {
            if new_len < old_len {
                // SAFETY: the tail of the caller's mapping, past what it keeps.
                unsafe { libc::munmap(ptr.add(new_len) as *mut c_void, old_len - new_len) };
            }
            return ptr;
        }
        // The pages move to a new aligned mapping rather than being copied (and a Vec's
        // doubled capacity is not populated: it may never be used).
        let to = reserve(new_len);
        if to.is_null() {
            return to;
        }
        let flags = libc::MREMAP_MAYMOVE | libc::MREMAP_FIXED;
        // SAFETY: both are this allocator's mappings: the old pages replace the start of
        // the new one, which is `new_len` long, and the old mapping is gone after; if the
        // kernel refuses, the bytes are copied and the old mapping freed.
        unsafe {
            let moved =
                libc::mremap(ptr as *mut c_void, old_len, new_len, flags, to as *mut c_void);
            if moved == libc::MAP_FAILED {
                std::ptr::copy_nonoverlapping(ptr, to, old);
                dealloc(ptr, old);
            }
            advise_huge(to, new_len);
        }
        to
    }
}

#[cfg(not(target_os = "linux"))]
mod map {
    pub fn alloc(_: usize) -> *mut u8 {
        unreachable!("mapped only on Linux")
    }
    pub unsafe fn dealloc(_: *mut u8, _: usize) {
        unreachable!("mapped only on Linux")
    }
    pub unsafe fn realloc(_: *mut u8, _: usize, _: usize) -> *mut u8 {
        unreachable!("mapped only on Linux")
    }
}

// SAFETY: small allocations are the system allocator's with the same arguments; big ones
// are mappings of their own, zeroed by the kernel and at a 2 MiB boundary (which satisfies
// every alignment `mapped` admits), freed and resized only through `map`, and whether an
// allocation is mapped depends on its layout alone.
unsafe impl GlobalAlloc for HugePages {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if mapped(layout) {
            return map::alloc(layout.size());
        }
        // SAFETY: the caller's contract, passed on.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if mapped(layout) {
            return map::alloc(layout.size());
        }
        // SAFETY: the caller's contract, passed on.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        if mapped(layout) {
            // SAFETY: a mapped layout was allocated by `map` with this size.
            return unsafe { map::dealloc(ptr, layout.size()) };
        }
        // SAFETY: the caller's contract, passed on.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: the caller's contract: the new size with the old alignment is a layout.
        let new_layout = unsafe { Layout::from_size_align_unchecked(new_size, layout.align()) };
        match (mapped(layout), mapped(new_layout)) {
            // SAFETY: both are mapped sizes and the pointer is this allocator's mapping.
            (true, true) => unsafe { map::realloc(ptr, layout.size(), new_size) },
            // SAFETY: the caller's contract, passed on.
            (false, false) => unsafe { System.realloc(ptr, layout, new_size) },
            _ => {
                // SAFETY: a fresh allocation of the new layout; the bytes both hold are
                // copied, then the old one is freed with its own layout.
                unsafe {
                    let new = self.alloc(new_layout);
                    if !new.is_null() {
                        std::ptr::copy_nonoverlapping(ptr, new, layout.size().min(new_size));
                        self.dealloc(ptr, layout);
                    }
                    new
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn allocates_reads_back_grows_and_shrinks_as_the_system_allocator() {
        let a = HugePages;
        // Either side of each threshold: the system's, mapped and populated, rounded up to
        // a huge page, on huge pages with a tail of small ones.
        let sizes = [16, SMALLEST - 1, SMALLEST, HUGE - HUGE / 4, HUGE - 1, HUGE, 3 * HUGE + 5];
        for size in sizes {
            for new in [2 * size, size / 3 + 1] {
                let layout = Layout::from_size_align(size, 64).unwrap();
                // SAFETY: non-zero sizes; each pointer is freed once with its layout.
                unsafe {
                    let p = a.alloc_zeroed(layout);
                    assert!(!p.is_null() && (p as usize).is_multiple_of(64));
                    if mapped(layout) {
                        assert!((p as usize).is_multiple_of(HUGE), "{size} bytes at {p:?}");
                    }
                    assert!(std::slice::from_raw_parts(p, size).iter().all(|&b| b == 0));
                    p.write_bytes(7, size);
                    let q = a.realloc(p, layout, new);
                    let kept = std::slice::from_raw_parts(q, size.min(new));
                    assert!(kept.iter().all(|&b| b == 7), "{size} bytes to {new}");
                    q.write_bytes(9, new);
                    a.dealloc(q, Layout::from_size_align(new, 64).unwrap());
                }
            }
        }
    }

    #[test]
    fn a_mapping_is_rounded_up_to_huge_pages_only_where_that_wastes_little() {
        // A u32 per vertex of the 1M colon, and per half-edge of the 150k one.
        assert_eq!(mapping_len(510_634 * 4), HUGE);
        assert_eq!(mapping_len(455_343 * 4), HUGE);
        // Just past whole huge pages another would waste nearly 2 MiB: whole small pages.
        assert_eq!(mapping_len(3 * HUGE + 5), 3 * HUGE + PAGE);
        assert_eq!(mapping_len(SMALLEST), SMALLEST);
        for size in [SMALLEST, HUGE - HUGE / 4, HUGE + 1, 100 * HUGE + 1] {
            let len = mapping_len(size);
            assert!(len >= size && len - size <= (size / 16).max(HUGE / 4), "{size}");
        }
    }
}
