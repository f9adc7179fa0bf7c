//! Bench fixtures: lumen-synth meshes written once to a cache directory and reused, so every
//! bench (and `lumen bench`) reads the same files; and the harness `lumen bench` runs:
//! [`stages`] (a mesh's stages and whole process), [`volume_run`] (a label volume, against
//! kimimaro), [`baseline`] (this build against another, interleaved), with [`timing`].
#![deny(missing_docs)]

pub mod baseline;
pub mod stages;
pub mod timing;
pub mod volume_run;

pub use timing::{Error, Result};

use std::path::{Path, PathBuf};

use lumen_synth::{colon, irregular_helix, structured_helix, ColonParams, HelixParams};

/// A synthetic mesh the benches read.
#[derive(Clone, Copy, Debug)]
pub enum Fixture {
    /// The paper's helix (a = 25, b = 12, r = 5, two turns), ring-by-ring.
    StructuredHelix,
    /// The same helix triangulated like a CT segmentation.
    IrregularHelix,
    /// The colon-like tube (seed 1).
    Colon,
}

/// The colon sizes every stage is measured at.
pub const COLON_SIZES: [usize; 3] = [100_000, 1_000_000, 4_000_000];

impl Fixture {
    fn name(self) -> &'static str {
        match self {
            Fixture::StructuredHelix => "helix_structured",
            Fixture::IrregularHelix => "helix_irregular",
            Fixture::Colon => "colon",
        }
    }
}

/// Where fixtures live: `$LUMEN_BENCH_CACHE`, or `bench-cache/` at the workspace root.
pub fn cache_dir() -> PathBuf {
    std::env::var_os("LUMEN_BENCH_CACHE").map(PathBuf::from).unwrap_or_else(|| {
        Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().join("bench-cache")
    })
}

/// The path of `fixture` at about `triangles` triangles in `ext` format ("ply" or "stl"),
/// generating it with lumen-synth on first use.
pub fn fixture(fixture: Fixture, triangles: usize, ext: &str) -> PathBuf {
    let dir = cache_dir();
    std::fs::create_dir_all(&dir).expect("creating the bench cache directory");
    // Same names as `lumen bench`, so the two share a cache.
    let path = match fixture {
        Fixture::Colon => dir.join(format!("colon_{triangles}_s1.{ext}")),
        _ => dir.join(format!("{}_{triangles}.{ext}", fixture.name())),
    };
    if !path.exists() {
        let tube = match fixture {
            Fixture::StructuredHelix => {
                structured_helix(&HelixParams { triangles, ..HelixParams::default() })
            }
            Fixture::IrregularHelix => {
                irregular_helix(&HelixParams { triangles, ..HelixParams::default() })
            }
            Fixture::Colon => colon(&ColonParams { triangles, seed: 1, ..ColonParams::default() }),
        }
        .expect("generating a bench fixture");
        lumen_io::write_mesh(&path, &tube.mesh).expect("writing a bench fixture");
    }
    path
}

/// The CT-sized label volume (512 x 512 x 400 u8, a colon in 1.5% of it) as `ext` ("nii.gz"
/// or "nii"), made on first use; the same file `lumen bench --volume` reads.
pub fn volume_fixture(ext: &str) -> PathBuf {
    let dir = cache_dir();
    std::fs::create_dir_all(&dir).expect("creating the bench cache directory");
    let path = dir.join(format!("colon_512x512x400_s1.{ext}"));
    if !path.exists() {
        let colon = lumen_synth::ct_colon([512, 512, 400], 0.015, 1).expect("the bench volume");
        let volume = lumen_volume::Volume {
            dims: colon.dims,
            index_to_world: colon.index_to_world,
            frame: lumen_volume::Frame::Ras,
            data: lumen_volume::VoxelData::from_u8(colon.labels),
            segments: Vec::new(),
        };
        lumen_volume::write_volume(&path, &volume).expect("writing the bench volume");
    }
    path
}

/// A short label for a size: "100k", "1M", "4M".
pub fn label(triangles: usize) -> String {
    if triangles >= 1_000_000 && triangles.is_multiple_of(1_000_000) {
        format!("{}M", triangles / 1_000_000)
    } else {
        format!("{}k", triangles / 1000)
    }
}
