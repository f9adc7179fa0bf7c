//! Accuracy metrics of an extracted centerline against the truth.
//!
//! - [`centerline_error`]: distances to the truth in tube radii, overall and in the core, and
//!   how much of the truth is covered.
//! - [`circle_fit_xy`] and [`pitch_fit`]: the helix parameters a centerline implies, with 95%
//!   confidence intervals, to compare with the generating [`crate::HelixParams`].

mod centerline_error;
mod circle_fit;
mod pitch_fit;
pub(crate) mod polyline;

pub use centerline_error::{centerline_error, ErrorStats, Errors};
pub use circle_fit::{circle_fit_xy, CircleFit};
pub use pitch_fit::{pitch_fit, PitchFit};
