//! An input file: a mesh as it is, or a volume meshed at the label asked for.

use std::path::Path;

use anyhow::{Context, Result};
use lumen_pipeline::VolumeOptions;
pub use lumen_pipeline::{is_volume, Input};
use lumen_volume::{Frame, Side};

/// The options of a volume input (NIfTI, NRRD, MetaImage); a mesh input takes none.
#[derive(clap::Args, Clone, Debug)]
pub struct VolumeArgs {
    /// Volumes: mesh the voxels of label N, of the segment NAME of a .seg.nrrd, or of a
    /// TotalSegmentator class (colon, small_bowel, aorta, ...) [default: every non-zero
    /// voxel].
    #[arg(long, value_name = "N|NAME", conflicts_with = "iso")]
    pub label: Option<String>,
    /// Volumes: mesh a float volume's level set at V (a level set, a probability map).
    #[arg(long, value_name = "V", allow_negative_numbers = true)]
    pub iso: Option<f64>,
    /// With --iso: the inside is below the level (level sets) or above it (probabilities).
    #[arg(long, value_name = "below|above", default_value = "below", requires = "iso", value_parser = parse_side)]
    pub inside: SideArg,
    /// Volumes: the world frame of the surface and the centerline, ras or lps [default: the
    /// file's own: RAS for NIfTI, the `space` of NRRD, LPS for MetaImage].
    #[arg(long, value_name = "ras|lps", value_parser = parse_frame)]
    pub frame: Option<Frame>,
    /// Volumes: smooth the surface as Slicer does a segmentation's (windowed sinc, 20
    /// iterations, pass band 0.01). Off by default: on lumen-synth's voxelized tubes the
    /// centerline is nearer the truth without it.
    #[arg(long)]
    pub smooth: bool,
    /// Volumes: refuse voxel data over this many GiB (checked on the header, before reading).
    #[arg(long, value_name = "GIB", default_value_t = 4.0)]
    pub max_volume_gib: f64,
}

/// `Side`, for clap.
#[derive(Clone, Copy, Debug)]
pub struct SideArg(pub Side);

fn parse_side(s: &str) -> Result<SideArg, String> {
    Side::from_name(s).map(SideArg).ok_or_else(|| format!("`{s}`: below or above"))
}

fn parse_frame(s: &str) -> Result<Frame, String> {
    Frame::from_name(s).ok_or_else(|| format!("`{}`: ras or lps", s.to_ascii_lowercase()))
}

impl VolumeArgs {
    /// The library's options.
    pub fn options(&self) -> VolumeOptions {
        VolumeOptions {
            label: self.label.clone(),
            iso: self.iso.map(|v| (v, self.inside.0)),
            frame: self.frame,
            smooth: self.smooth,
            max_volume_gib: self.max_volume_gib,
        }
    }
}

/// Reads a mesh, or meshes a volume as `args` say.
pub fn read_input(path: &Path, args: &VolumeArgs) -> Result<Input> {
    lumen_pipeline::read_input(path, &args.options())
        .with_context(|| format!("reading {}", path.display()))
}
