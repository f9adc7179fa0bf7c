//! The real-data folder, and skipping out loud.

use std::io::Write;
use std::path::PathBuf;

/// The folder of real data: `LUMEN_REAL_DATA`, else `../shared/data/real` beside the checkout.
pub fn real_data_dir() -> PathBuf {
    std::env::var_os("LUMEN_REAL_DATA").map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/real")
    })
}

/// Whether `LUMEN_REQUIRE_REAL_DATA=1`: an absent file is then a failure, not a skip.
pub fn real_data_required() -> bool {
    std::env::var_os("LUMEN_REQUIRE_REAL_DATA").is_some_and(|v| v == "1")
}

/// The real-data file `name` (a path relative to [`real_data_dir`]; `""` is the folder
/// itself), or `None` after a skip line saying which file is missing.
///
/// # Panics
///
/// When the file is absent and [`real_data_required`].
pub fn real_file(name: &str) -> Option<PathBuf> {
    let path = real_data_dir().join(name);
    if path.exists() {
        return Some(path);
    }
    let why = format!("{} not found", path.display());
    assert!(!real_data_required(), "{why} (LUMEN_REQUIRE_REAL_DATA=1)");
    skip(&why);
    None
}

/// Prints `skipped: TEST: why` straight to the process's stderr: the harness captures the
/// output of passing tests' `eprintln!`, and a skip must be seen.
pub fn skip(why: &str) {
    let thread = std::thread::current();
    let test = thread.name().unwrap_or("a test");
    let line = format!(
        "skipped: {test}: {why} (LUMEN_REAL_DATA names the folder; \
         LUMEN_REQUIRE_REAL_DATA=1 makes this a failure)\n"
    );
    // Nothing to do if stderr itself is gone.
    let _ = std::io::stderr().lock().write_all(line.as_bytes());
}
