//! A whole file as bytes: memory-mapped when that pays, read into memory otherwise.

use std::fs::File;
use std::io::Read;
use std::ops::Deref;
use std::path::Path;

use memmap2::Mmap;

use crate::IoError;

/// Below this size reading is as fast as mapping and avoids the mmap syscalls.
const MAP_THRESHOLD: u64 = 64 * 1024;

/// The contents of a file, either memory-mapped or read into a buffer.
///
/// Dereferences to `[u8]`. Readers parse straight from these bytes, so a mapped file is
/// decoded without first being copied.
#[derive(Debug)]
pub enum FileBytes {
    /// A read-only memory map of the whole file.
    Mapped(Mmap),
    /// The file read into memory (small files, pipes and other non-regular files, or when
    /// mapping failed).
    Owned(Vec<u8>),
}

impl FileBytes {
    /// Opens `path`, mapping it if it is a regular file of at least 64 KiB.
    ///
    /// A mapped file that another process truncates or rewrites while it is being read can
    /// yield garbage or, on truncation, a SIGBUS; like ripgrep we accept that risk for the
    /// speed, since mesh files are not normally edited in place while being loaded.
    pub fn open(path: &Path) -> Result<Self, IoError> {
        let mut file = File::open(path).map_err(|e| IoError::io(path, e))?;
        let meta = file.metadata().map_err(|e| IoError::io(path, e))?;
        if meta.is_file() && meta.len() >= MAP_THRESHOLD {
            // SAFETY: the map is read-only and private to this process; the remaining hazard
            // is another process modifying the file underneath us (see the doc comment),
            // which can corrupt what we read but not memory we own.
            // Not populated: the kernel maps the pages round each fault 16 at a time, and the
            // binary PLY and STL readers decode on every thread, each faulting in its own part
            // (one populating call maps the whole file on one thread; docs/performance.md).
            if let Ok(map) = unsafe { memmap2::MmapOptions::new().map(&file) } {
                #[cfg(unix)]
                {
                    // Only a hint; failure changes nothing but read-ahead.
                    let _ = map.advise(memmap2::Advice::Sequential);
                }
                return Ok(Self::Mapped(map));
            }
        }
        let mut buf = Vec::new();
        if meta.is_file() {
            // The length is a hint only: the file may change size while we read it.
            buf.reserve(usize::try_from(meta.len()).unwrap_or(0));
        }
        file.read_to_end(&mut buf).map_err(|e| IoError::io(path, e))?;
        Ok(Self::Owned(buf))
    }

    /// Whether the bytes come from a memory map.
    pub fn is_mapped(&self) -> bool {
        matches!(self, Self::Mapped(_))
    }
}

impl Deref for FileBytes {
    type Target = [u8];

    fn deref(&self) -> &[u8] {
        match self {
            Self::Mapped(map) => map,
            Self::Owned(buf) => buf,
        }
    }
}

impl AsRef<[u8]> for FileBytes {
    fn as_ref(&self) -> &[u8] {
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_files_are_read_and_large_ones_mapped() {
        let dir = std::env::temp_dir().join(format!("lumen-io-mmap-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let small = dir.join("small.bin");
        let large = dir.join("large.bin");
        std::fs::write(&small, b"abc").unwrap();
        let big: Vec<u8> = (0..MAP_THRESHOLD as usize + 10).map(|i| i as u8).collect();
        std::fs::write(&large, &big).unwrap();
        let s = FileBytes::open(&small).unwrap();
        assert!(!s.is_mapped());
        assert_eq!(&*s, b"abc");
        let l = FileBytes::open(&large).unwrap();
        assert!(l.is_mapped());
        assert_eq!(&*l, &big[..]);
        assert!(matches!(FileBytes::open(&dir.join("missing")), Err(IoError::Io { .. })));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
