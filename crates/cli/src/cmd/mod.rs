//! One module per subcommand.

pub mod batch;
pub mod bench;
pub mod check;
pub mod extract;
pub mod info;
pub mod render;
pub mod surface;
pub mod synth;
pub mod validate;
