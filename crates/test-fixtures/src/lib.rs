//! For lumen's tests only: where the real anatomical surfaces are, and what a test does when
//! they are not there.
//!
//! The real data (surfaces, reference midlines, volumes) is not in the repository: it sits in
//! `../shared/data/real/` beside the checkout, or wherever `LUMEN_REAL_DATA` points. A test
//! asks [`real_file`] for each file it reads. Where a file is absent the test is skipped
//! out loud: a `skipped:` line goes to the terminal past the test harness's capture, so
//! `cargo test` shows it among the passes. With `LUMEN_REQUIRE_REAL_DATA=1` (as `.ci/run`
//! sets it) an absent file fails the test instead. A file that is present but unreadable is
//! never a skip: [`midline`] returns an error that the test turns into a failure.
//!
//! [`SurfaceDistance`] and [`voxelize_surface`] are slow, obvious geometry to check meshes
//! and volumes against; [`AllocationProbe`] bounds what a reader allocates
//! ([`install_allocation_probe!`]).
//!
//! ```no_run
//! let Some(path) = lumen_test_fixtures::real_file("gmsh_cerebral_tree.ply") else { return };
//! let midline = lumen_test_fixtures::real_file("reference_centerlines/x.jsn")
//!     .map(|p| lumen_test_fixtures::midline(&p).unwrap());
//! # let _ = (path, midline);
//! ```

#![deny(missing_docs)]

mod allocation;
mod geometry;
mod midline;
mod real;

pub use allocation::{largest_allocation, AllocationProbe};
pub use geometry::{
    enclosed_volume, grid_matrix, mean_offset_in_radii, nearest_on, point_triangle_distance,
    voxelize_surface, SurfaceDistance,
};
pub use midline::{midline, parse_midline};
pub use real::{real_data_dir, real_data_required, real_file, skip};
