//! One module per subcommand.

pub mod batch;
pub mod bench;
mod bench_baseline;
mod bench_volume;
pub mod check;
pub mod extract;
pub mod info;
pub mod render;
pub mod surface;
pub mod synth;
pub mod validate;
