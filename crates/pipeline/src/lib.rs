//! # lumen-pipeline
//!
//! One input from file to centerline, as `lumen extract` runs it and the Python package calls
//! it, so that both give the same centerline from the same file:
//!
//! - [`read_input`]: a mesh file as it is, or a volume (NIfTI, NRRD, MetaImage) meshed at a
//!   label or a level ([`VolumeOptions`]);
//! - [`extract`]: repair if asked, the pieces of a mesh in several (each, the largest, or
//!   chained end to end), the trunk only, resampling ([`ExtractOptions`]), with the handles
//!   counted;
//! - [`CheckReport`]: what `lumen check` reports;
//! - [`share`]: a list's share for one task of a job array.
//!
//! ```
//! use lumen_pipeline::{extract, ExtractOptions};
//! use lumen_synth::{structured_helix, HelixParams};
//!
//! let tube = structured_helix(&HelixParams::default()).unwrap();
//! let done = extract(&tube.mesh, &ExtractOptions::default()).unwrap();
//! assert_eq!(done.tree.len(), 1);
//! assert!(done.pieces.is_none());
//! ```

mod check;
mod error;
mod extract;
mod input;
mod parts;

pub use check::{CheckReport, Problem};
pub use error::PipelineError;
pub use extract::{
    describe_repair, extract, extract_with, ExtractOptions, Extraction, Pieces, Scratch, Stage,
    TINY,
};
pub use input::{is_input, is_volume, output_name, read_input, Input, VolumeOptions};
pub use parts::share;

/// An error and its causes, joined by `: ` (as `lumen` prints it).
pub fn message(err: &(dyn std::error::Error + 'static)) -> String {
    let mut out = err.to_string();
    let mut source = err.source();
    while let Some(e) = source {
        out.push_str(": ");
        out.push_str(&e.to_string());
        source = e.source();
    }
    out
}
