//! CT segmentation volumes for lumen: label volumes and level sets read from NIfTI, NRRD and
//! MetaImage files, and the selected label's surface as a watertight, manifold, consistently
//! oriented triangle mesh in world millimetres, ready for the centerline.
//!
//! A [`Volume`] is the grid (`dims`), its placement (`index_to_world`, in a [`Frame`]) and the
//! values ([`VoxelData`]: memory-mapped or inflated bytes, decoded a run at a time).
#![deny(missing_docs)]

mod error;
mod select;
mod surface;
mod volume;

pub use error::VolumeError;
pub use select::{Selection, Side, TOTALSEGMENTATOR};
pub use surface::surface;
pub use volume::{Endian, Frame, ScalarType, Segment, Volume, VoxelData};
