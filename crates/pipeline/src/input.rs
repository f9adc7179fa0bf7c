//! An input file: a mesh as it is, or a volume meshed at the label asked for.

use std::path::{Path, PathBuf};

use lumen_io::Format;
use lumen_mesh::Mesh;
use lumen_volume::{
    surface_of_file, Frame, ReadOptions, Side, Smoothing, SurfaceRequest, VolumeFormat,
};

use crate::PipelineError;

/// What to mesh of a volume input (NIfTI, NRRD, MetaImage); a mesh input takes none of it.
#[derive(Clone, Debug, PartialEq)]
pub struct VolumeOptions {
    /// Label N, a `.seg.nrrd` segment's name or a TotalSegmentator class; `None` with no
    /// `iso`: every non-zero voxel.
    pub label: Option<String>,
    /// A float volume's level set at this value, and which side of it is inside.
    pub iso: Option<(f64, Side)>,
    /// The world frame of the output; `None`: the file's own.
    pub frame: Option<Frame>,
    /// Slicer's windowed-sinc smoothing of the surface (off by default: on lumen-synth's
    /// voxelized tubes the centerline is nearer the truth without it).
    pub smooth: bool,
    /// Voxel data over this many GiB is refused on the header, before reading.
    pub max_volume_gib: f64,
}

impl Default for VolumeOptions {
    fn default() -> Self {
        Self { label: None, iso: None, frame: None, smooth: false, max_volume_gib: 4.0 }
    }
}

impl VolumeOptions {
    /// Whether any option asks for something of a volume (a mesh takes none).
    pub fn any(&self) -> bool {
        self.label.is_some() || self.iso.is_some() || self.frame.is_some() || self.smooth
    }
}

/// Whether `path` names a volume file (by its extension).
pub fn is_volume(path: &Path) -> bool {
    VolumeFormat::from_path(path).is_some()
}

/// Whether `path` names a file lumen reads: a mesh or a volume (by its extension).
pub fn is_input(path: &Path) -> bool {
    Format::from_path(path).is_some() || is_volume(path)
}

/// A read input: its triangles, and the frame its coordinates are in.
#[derive(Debug)]
pub struct Input {
    pub mesh: Mesh,
    /// A volume's frame, or the one a mesh file names; `None` when the file names none.
    pub frame: Option<Frame>,
}

/// Reads a mesh, or meshes a volume as `options` say.
pub fn read_input(path: &Path, options: &VolumeOptions) -> Result<Input, PipelineError> {
    if !is_volume(path) {
        if options.any() {
            return Err(PipelineError::VolumeOptionsOnMesh { path: path.into() });
        }
        let mesh = lumen_io::read_mesh(path)?;
        let frame = lumen_io::declared_frame(path).and_then(Frame::from_name);
        return Ok(Input { mesh, frame });
    }
    let gib = options.max_volume_gib;
    if !(gib.is_finite() && gib > 0.0) {
        return Err(PipelineError::Option {
            option: "--max-volume-gib",
            value: gib.to_string(),
            message: "must be positive",
        });
    }
    let request = SurfaceRequest {
        label: options.label.clone(),
        iso: options.iso,
        frame: options.frame,
        smooth: options.smooth.then(Smoothing::default),
        read: ReadOptions { max_bytes: (gib * (1u64 << 30) as f64) as u64 },
    };
    let surface = surface_of_file(path, &request)?;
    Ok(Input { mesh: surface.mesh, frame: Some(surface.frame) })
}

/// `NAME_centerline.EXT` for mesh `NAME.ply` (or `NAME.ply.gz`, or volume `NAME.nii.gz` or
/// `NAME.seg.nrrd`), without a directory.
pub fn output_name(input: &Path, ext: &str) -> PathBuf {
    let name = input.file_name().map(|s| s.to_string_lossy().into_owned());
    let name = name.as_deref().unwrap_or("mesh");
    let name = name.strip_suffix(".gz").or(name.strip_suffix(".GZ")).unwrap_or(name);
    let stem = Path::new(name).file_stem().map(|s| s.to_string_lossy().into_owned());
    // Slicer's `NAME.seg.nrrd` is NAME's segmentation.
    let stem = stem.as_deref().map(|s| s.strip_suffix(".seg").unwrap_or(s));
    PathBuf::from(format!("{}_centerline.{ext}", stem.unwrap_or("mesh")))
}
