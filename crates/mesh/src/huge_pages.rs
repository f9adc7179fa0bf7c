//! An allocator for programs that build big flat buffers: the system's for small
//! allocations, and for big ones a mapping of their own, on huge pages where it can hold one.
//!
//! A million-triangle mesh and its topology live in a few dozen buffers of megabytes, each
//! touched for the first time by one pass. With 4 KiB pages the kernel takes a fault, and
//! zeroes a page, every 4 KiB of that pass (about 3 us a fault on a virtual machine). Asked
//! for transparent huge pages (`madvise(MADV_HUGEPAGE)`), a fault maps 2 MiB, but only where
//! a whole aligned 2 MiB lies inside the mapping. The system allocator places a buffer
//! anywhere, and once it has freed a big one it serves the next from its heap: a u32 per
//! vertex of the 1M colon (2.04 MB) never held an aligned 2 MiB, and the 1M extraction took
//! 8,000 faults. So every buffer of 256 KiB or more is mapped here at a 2 MiB boundary, its
//! length rounded up to whole huge pages where that wastes little (the larger of a 16th of
//! it and 512 KiB), and a mapping of 2 MiB or more is advised huge pages: the 1M extraction
//! takes about 300 faults. A smaller mapping is populated (`MADV_POPULATE_WRITE`), one call
//! in place of a fault a page, at about half the cost. Where the kernel's transparent huge
//! pages are off (`never`) the advice does nothing, and where it cannot populate the pages
//! fault in as before. Only with 4 KiB pages (x86-64, most arm64 kernels): with larger ones
//! a huge page is not 2 MiB, and everything is the system allocator's.

use std::alloc::{GlobalAlloc, Layout, System};

/// The system allocator for allocations under 256 KiB or aligned to more than 2 MiB; on
/// Linux with 4 KiB pages, the others mapped on their own at a 2 MiB boundary, on
/// transparent huge pages where they hold one (elsewhere it is the system allocator).
/// Install it in a binary with
/// `#[global_allocator] static A: lumen_mesh::HugePages = lumen_mesh::HugePages;`.
pub struct HugePages;

/// The size of a huge page with 4 KiB pages, on x86-64 and arm64.
const HUGE: usize = 2 << 20;
#[cfg_attr(not(target_os = "linux"), allow(dead_code))]
const PAGE: usize = 4096;
/// The smallest allocation mapped here (each mapping costs up to three system calls; the
/// many small buffers stay with the system allocator).
const SMALLEST: usize = 256 << 10;

/// Whether an allocation is mapped here rather than by the system allocator (which depends
/// on its layout alone, so every call for one allocation goes the same way).
fn mapped(layout: Layout) -> bool {
    layout.size() >= SMALLEST && layout.align() <= HUGE && map::available()
}

/// The length of the mapping for `size` bytes: whole huge pages where that adds at most the
/// larger of a 16th of the size and 512 KiB, so that peak memory grows by little, else whole
/// pages. (A u32 per vertex of the 1M colon is 2.04 MB, 2.6% short of 2 MiB; a u32 per
/// half-edge of the 150k colon is 1.82 MB.)
#[cfg_attr(not(target_os = "linux"), allow(dead_code))]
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
    use std::sync::OnceLock;

    use super::{mapping_len, HUGE, PAGE};
    use libc::c_void;

    /// Whether the pages are 4 KiB, which the mappings' lengths and 2 MiB huge pages assume
    /// (asked of the system once).
    pub fn available() -> bool {
        static FOUR_KIB: OnceLock<bool> = OnceLock::new();
        // SAFETY: sysconf reads a system constant (and allocates nothing).
        *FOUR_KIB
            .get_or_init(|| unsafe { libc::sysconf(libc::_SC_PAGESIZE) } == PAGE as libc::c_long)
    }

    /// Unmaps `len` bytes at `ptr`. It fails only where splitting a mapping would pass the
    /// system's count of mappings, and then the pages stay mapped: a leak, not an error.
    ///
    /// # Safety
    /// The range is this allocator's, page-aligned, and nothing uses it after.
    unsafe fn unmap(ptr: usize, len: usize) {
        // SAFETY: the caller's contract.
        let failed = unsafe { libc::munmap(ptr as *mut c_void, len) } != 0;
        debug_assert!(!failed, "munmap of {len} bytes at {ptr:#x} failed");
    }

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
                unmap(base, start - base);
            }
            let end = start + len;
            if base + span > end {
                unmap(end, base + span - end);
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

    /// A zeroed mapping for `size` bytes, or null; `populate` where the caller will fill it
    /// (not a grown Vec's new capacity, which may never be used).
    pub fn alloc(size: usize, populate: bool) -> *mut u8 {
        let len = mapping_len(size);
        let ptr = reserve(len);
        if ptr.is_null() {
            return ptr;
        }
        if len >= HUGE {
            // SAFETY: just mapped, `len` bytes.
            unsafe { advise_huge(ptr, len) };
        } else if populate {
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
        unsafe { unmap(ptr as usize, mapping_len(size)) };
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
                unsafe { unmap(ptr as usize + new_len, old_len - new_len) };
            }
            return ptr;
        }
        // The pages move to a new aligned mapping rather than being copied.
        let to = reserve(new_len);
        if to.is_null() {
            return to;
        }
        let flags = libc::MREMAP_MAYMOVE | libc::MREMAP_FIXED;
        // SAFETY: both are this allocator's mappings: the old pages replace the new one,
        // which is `new_len` long, and the old mapping is gone after.
        let moved =
            unsafe { libc::mremap(ptr as *mut c_void, old_len, new_len, flags, to as *mut c_void) };
        if moved != libc::MAP_FAILED {
            // SAFETY: `to` is the mapping now, `new_len` long.
            unsafe { advise_huge(to, new_len) };
            return to;
        }
        // A failed move may have unmapped `to` already, and another thread may map there
        // since: it is left alone (at worst a reservation never touched), and the bytes go to
        // a fresh mapping.
        let fresh = alloc(new, false);
        if !fresh.is_null() {
            // SAFETY: `old` bytes of the old mapping, into a new one of `new` > `old` bytes;
            // the old one is then freed whole.
            unsafe {
                std::ptr::copy_nonoverlapping(ptr, fresh, old);
                dealloc(ptr, old);
            }
        }
        fresh
    }
}

#[cfg(not(target_os = "linux"))]
mod map {
    pub fn available() -> bool {
        false
    }
    pub fn alloc(_: usize, _: bool) -> *mut u8 {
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
            return map::alloc(layout.size(), true);
        }
        // SAFETY: the caller's contract, passed on.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if mapped(layout) {
            return map::alloc(layout.size(), true);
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
        let new = match (mapped(layout), mapped(new_layout)) {
            // SAFETY: both are mapped sizes and the pointer is this allocator's mapping.
            (true, true) => return unsafe { map::realloc(ptr, layout.size(), new_size) },
            // SAFETY: the caller's contract, passed on.
            (false, false) => return unsafe { System.realloc(ptr, layout, new_size) },
            // A Vec grown past 256 KiB: its new capacity is not populated.
            (false, true) => map::alloc(new_size, false),
            // SAFETY: a valid layout of non-zero size (it is smaller than a mapped one).
            (true, false) => unsafe { System.alloc(new_layout) },
        };
        if !new.is_null() {
            // SAFETY: a fresh allocation of the new layout; the bytes both hold are copied,
            // then the old one is freed with its own layout.
            unsafe {
                std::ptr::copy_nonoverlapping(ptr, new, layout.size().min(new_size));
                self.dealloc(ptr, layout);
            }
        }
        new
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn allocates_reads_back_grows_and_shrinks_as_the_system_allocator() {
        let a = HugePages;
        let align = |p: *mut u8, size: usize| {
            let mapped = mapped(Layout::from_size_align(size, 64).unwrap());
            assert!(!p.is_null() && (p as usize).is_multiple_of(if mapped { HUGE } else { 64 }));
        };
        // Either side of each threshold: the system's, mapped and populated, rounded up to
        // a huge page, on huge pages with a tail of small ones; each grown, shrunk by a little
        // (within its mapping's length where that is rounded up) and below it, then grown
        // again.
        let sizes = [16, SMALLEST - 1, SMALLEST, HUGE - HUGE / 4, HUGE - 1, HUGE, 3 * HUGE + 5];
        for size in sizes {
            let layout = Layout::from_size_align(size, 64).unwrap();
            // SAFETY: non-zero sizes; each pointer is used within its size and freed once,
            // with its last layout.
            unsafe {
                let mut p = a.alloc_zeroed(layout);
                align(p, size);
                assert!(std::slice::from_raw_parts(p, size).iter().all(|&b| b == 0));
                p.write_bytes(7, size);
                let mut held = size;
                for new in [2 * size, 2 * size - size / 32, size - size / 8, size / 3 + 1, 3 * size]
                {
                    p = a.realloc(p, Layout::from_size_align(held, 64).unwrap(), new);
                    align(p, new);
                    let kept = std::slice::from_raw_parts(p, held.min(new));
                    assert!(kept.iter().all(|&b| b == 7), "{size} bytes to {new}");
                    p.write_bytes(7, new);
                    held = new;
                }
                a.dealloc(p, Layout::from_size_align(held, 64).unwrap());
            }
        }
    }

    #[test]
    fn a_mapping_is_rounded_up_to_huge_pages_only_where_that_wastes_little() {
        // A u32 per vertex of the 1M colon, and per half-edge of the 150k one.
        assert_eq!(mapping_len(510_634 * 4), HUGE);
        assert_eq!(mapping_len(455_343 * 4), HUGE);
        // 512 KiB short of a huge page is rounded up, a byte more is not.
        assert_eq!(mapping_len(HUGE - HUGE / 4), HUGE);
        assert_eq!(mapping_len(HUGE - HUGE / 4 - 1), HUGE - HUGE / 4);
        // Just past whole huge pages another would waste nearly 2 MiB: whole small pages.
        assert_eq!(mapping_len(3 * HUGE + 5), 3 * HUGE + PAGE);
        let mut last = 0;
        for size in (SMALLEST..40 * HUGE).step_by(PAGE + 1) {
            let len = mapping_len(size);
            assert!(len >= size && len.is_multiple_of(PAGE) && len >= last, "{size}");
            last = len;
        }
    }
}
