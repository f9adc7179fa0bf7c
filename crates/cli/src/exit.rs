//! Exit codes: 0 done, 2 bad input or usage, 1 internal error (and `lumen check`: 3 when it
//! found problems).

use std::process::ExitCode;

/// Bad input is anything a library rejected about the user's files or parameters; anything
/// else is our fault.
pub fn code_for(err: &anyhow::Error) -> ExitCode {
    let bad_input = err.chain().any(|e| {
        e.is::<lumen_io::IoError>()
            || e.is::<lumen_mesh::MeshError>()
            || e.is::<lumen_centerline::CenterlineError>()
            || e.is::<lumen_synth::SynthError>()
            || e.is::<lumen_volume::VolumeError>()
            || e.is::<lumen_pipeline::PipelineError>()
            || e.is::<BadInput>()
    });
    ExitCode::from(if bad_input { 2 } else { 1 })
}

/// A usage problem found by the command itself (for example an output path equal to the input).
#[derive(Debug)]
pub struct BadInput(pub String);

impl std::fmt::Display for BadInput {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}
