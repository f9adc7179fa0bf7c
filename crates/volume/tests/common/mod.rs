//! Shared by the integration tests: an allocation probe, so a test can bound the largest
//! allocation a reader makes; files built byte by byte (`files`); scratch folders.

// Each test binary uses part of this.
#![allow(dead_code, unused_imports)]

pub mod files;

use std::path::PathBuf;

use lumen_volume::VolumeError;

lumen_test_fixtures::install_allocation_probe!();

pub use lumen_test_fixtures::largest_allocation;

/// The error inside any [`VolumeError::File`] wrappers.
pub fn inner(e: &VolumeError) -> &VolumeError {
    match e {
        VolumeError::File { source, .. } => inner(source),
        e => e,
    }
}

/// An empty folder of its own for a test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lumen-volume-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
