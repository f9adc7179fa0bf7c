//! Writing a file so that readers see the old version or the complete new one, never a part.

use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::IoError;

/// Large enough that a system call moves plenty; small enough to be the system allocator's
/// (the binary's `HugePages` maps and populates buffers from 256 KiB, and most outputs, a
/// centerline of a few hundred points, would fill a few pages of a 1 MiB one).
const BUFFER: usize = 64 << 10;

/// Writes `path` by running `write` on a buffered temporary file in the same directory and
/// renaming it over `path` once complete. On any error the temporary is removed and an
/// existing `path` is left as it was.
///
/// The data is not fsynced: the rename keeps a concurrent reader from seeing a partial file,
/// which is what matters for outputs that can be regenerated.
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), IoError> {
    let temp = temp_path(path);
    let file = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&temp)
        .map_err(|e| IoError::io(&temp, e))?;
    let result = fill(file, write).and_then(|()| fs::rename(&temp, path));
    result.map_err(|e| {
        let _ = fs::remove_file(&temp);
        IoError::io(path, e)
    })
}

fn fill(file: File, write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> io::Result<()> {
    let mut out = BufWriter::with_capacity(BUFFER, file);
    write(&mut out)?;
    out.into_inner().map_err(|e| e.into_error())?;
    Ok(())
}

/// `.NAME.tmp-PID-N` next to the target: same filesystem, so the rename is atomic.
fn temp_path(path: &Path) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    dir.join(format!(".{name}.tmp-{}-{n}", std::process::id()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("lumen-io-atomic-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn replaces_the_target_and_leaves_no_temporary() {
        let dir = scratch("ok");
        let target = dir.join("out.csv");
        fs::write(&target, "old").unwrap();
        write_atomic(&target, |w| w.write_all(b"new")).unwrap();
        assert_eq!(fs::read_to_string(&target).unwrap(), "new");
        assert_eq!(entries(&dir), ["out.csv"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failing_writer_keeps_the_old_file() {
        let dir = scratch("fail");
        let target = dir.join("out.csv");
        fs::write(&target, "old").unwrap();
        let err = write_atomic(&target, |w| {
            w.write_all(&vec![b'x'; 3 * BUFFER])?; // some of it reaches the temporary file
            Err(io::Error::other("disk on fire"))
        })
        .unwrap_err();
        assert!(matches!(err, IoError::Io { .. }), "{err}");
        assert_eq!(fs::read_to_string(&target).unwrap(), "old");
        assert_eq!(entries(&dir), ["out.csv"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn missing_directory_is_an_error_naming_the_path() {
        let dir = scratch("missing");
        let target = dir.join("no/such/dir/out.csv");
        let err = write_atomic(&target, |w| w.write_all(b"x")).unwrap_err();
        assert!(matches!(err, IoError::Io { .. }), "{err}");
        assert_eq!(entries(&dir), Vec::<String>::new());
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn bare_file_names_go_in_the_current_directory() {
        assert_eq!(temp_path(Path::new("m.ply")).parent(), Some(Path::new(".")));
    }
}
