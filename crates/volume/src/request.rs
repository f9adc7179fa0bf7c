//! A volume file to a surface in one call, as the command line asks for it.

use std::path::Path;

use lumen_mesh::Mesh;

use crate::select::{Selection, Side};
use crate::{read_volume, smooth, surface, Frame, ReadOptions, Smoothing, VolumeError};

/// What to mesh of a volume file, and in which frame, as a user says it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SurfaceRequest {
    /// `--label N|NAME`; `None` is every non-zero voxel of a label volume.
    pub label: Option<String>,
    /// `--iso V` and which side is inside.
    pub iso: Option<(f64, Side)>,
    /// The frame of the output; `None` keeps the file's own.
    pub frame: Option<Frame>,
    /// Windowed-sinc smoothing of the surface, if any.
    pub smooth: Option<Smoothing>,
    /// Read limits.
    pub read: ReadOptions,
}

/// A meshed volume: its surface, in `frame`.
#[derive(Debug)]
pub struct VolumeSurface {
    /// The surface, in world millimetres.
    pub mesh: Mesh,
    /// The frame of its coordinates.
    pub frame: Frame,
    /// What was meshed, as [`Selection::describe`] says it.
    pub selection: String,
    /// The volume's voxel counts.
    pub dims: [usize; 3],
}

/// Reads the volume at `path` and meshes what `request` selects.
pub fn surface_of_file(
    path: &Path,
    request: &SurfaceRequest,
) -> Result<VolumeSurface, VolumeError> {
    let volume = read_volume(path, &request.read)?;
    let volume = match request.frame {
        Some(frame) => volume.into_frame(frame),
        None => volume,
    };
    let selection = match (&request.label, request.iso) {
        (Some(_), Some(_)) => {
            return Err(VolumeError::BadSelection("--label and --iso: give one".into()))
        }
        (Some(label), None) => Selection::label(&volume, label)?,
        (None, Some((value, inside))) => Selection::Iso { value, inside },
        (None, None) => Selection::default_for(&volume)?,
    };
    let mut mesh = surface(&volume, &selection)?;
    if let Some(smoothing) = &request.smooth {
        mesh = smooth(&mesh, smoothing)?;
    }
    Ok(VolumeSurface {
        mesh,
        frame: volume.frame,
        selection: selection.describe(),
        dims: volume.dims,
    })
}
