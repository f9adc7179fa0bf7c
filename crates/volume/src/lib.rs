//! CT segmentation volumes for lumen: label volumes and level sets read from NIfTI, NRRD and
//! MetaImage files, and the selected label's surface as a watertight, manifold, consistently
//! oriented triangle mesh in world millimetres, ready for the centerline.
//!
//! A [`Volume`] is the grid (`dims`), its placement (`index_to_world`, in a [`Frame`]) and the
//! values ([`VoxelData`]: memory-mapped or inflated bytes, decoded a run at a time).
//!
//! # Reading and writing
//!
//! [`read_volume`] reads NIfTI-1 and NIfTI-2 (`.nii`, `.nii.gz`, either byte order), NRRD
//! (`.nrrd`, Slicer's `.seg.nrrd` with its segments and layers, `.nhdr` with a detached raw,
//! gzip or text data file) and MetaImage (`.mha`, `.mhd` with its `.raw` or `.zraw`), the
//! format chosen by [`VolumeFormat::from_path`]. Coordinates stay in the file's frame:
//! NIfTI's RAS, MetaImage's LPS, NRRD's `space`; [`Volume::into_frame`] converts. NIfTI's
//! geometry is the sform, else the qform, else pixdim, as the standard orders them.
//! Uncompressed voxels are memory-mapped and never copied; compressed ones are inflated once
//! into a buffer of exactly the declared size, after refusing a size past
//! [`ReadOptions::max_bytes`] (4 GiB by default) or past what deflate could produce from the
//! compressed bytes (1032 to 1). Every count is checked against the bytes there are before
//! anything is allocated, and bad input is a [`VolumeError`] naming the header line, NIfTI
//! field or byte offset, never a panic. The NIfTI reader is lumen's own: the `nifti` crate
//! is reported to panic on valid headers (negative pixdim, odd qfac) and brings ndarray and
//! nalgebra. [`write_volume`] writes `.nii`/`.nii.gz`, `.nrrd` and `.mha`.
//!
//! ```no_run
//! use lumen_volume::{read_volume, Frame, ReadOptions};
//!
//! let ct = read_volume("aorta.seg.nrrd".as_ref(), &ReadOptions::default())?;
//! let ct = ct.into_frame(Frame::Ras);
//! println!("{:?} voxels, first at {:?} mm (RAS)", ct.dims, ct.world([0.0; 3]));
//! # Ok::<(), lumen_volume::VolumeError>(())
//! ```
#![deny(missing_docs)]

mod error;
mod inflate;
mod marching_cubes;
mod metaimage;
mod nifti;
mod nrrd;
mod read;
mod request;
mod select;
mod smooth;
mod surface;
mod volume;
mod write;

pub use error::VolumeError;
pub use read::{read_volume, read_volume_bytes, ReadOptions, VolumeFormat};
pub use request::{surface_of_file, SurfaceRequest, VolumeSurface};
pub use select::{Selection, Side, TOTALSEGMENTATOR};
pub use smooth::{smooth, Smoothing};
pub use surface::surface;
pub use volume::{Endian, Frame, ScalarType, Segment, Volume, VoxelData};
pub use write::write_volume;
