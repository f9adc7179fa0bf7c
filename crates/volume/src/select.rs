//! What to mesh: a label (by value or by name), every non-zero voxel, or a level set.

use crate::{Volume, VolumeError};

/// Which voxels are inside.
#[derive(Clone, Debug, PartialEq)]
pub enum Selection {
    /// Every voxel whose value is not zero (in any layer of a layered segmentation).
    NonZero,
    /// The voxels of one label value, in one layer (0 for a 3-D file).
    Label {
        /// The label value.
        value: u64,
        /// The layer (component) holding it.
        layer: usize,
    },
    /// A float volume's level set at `value`: inside where the value is below it (a level
    /// set, negative inside) or above it (a probability map).
    Iso {
        /// The level.
        value: f64,
        /// Which side is inside.
        inside: Side,
    },
}

/// The inside of a level set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Values below the level are inside (level sets, signed distances).
    Below,
    /// Values above it are inside (probability maps).
    Above,
}

impl Side {
    /// `below` or `above`.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "below" => Some(Side::Below),
            "above" => Some(Side::Above),
            _ => None,
        }
    }
}

/// The tubular classes of TotalSegmentator v2's `total` task and their label values
/// (`totalsegmentator/map_to_binary.py`, `class_map["total"]`).
pub const TOTALSEGMENTATOR: [(&str, u64); 22] = [
    ("esophagus", 15),
    ("trachea", 16),
    ("small_bowel", 18),
    ("duodenum", 19),
    ("colon", 20),
    ("aorta", 52),
    ("pulmonary_vein", 53),
    ("brachiocephalic_trunk", 54),
    ("subclavian_artery_right", 55),
    ("subclavian_artery_left", 56),
    ("common_carotid_artery_right", 57),
    ("common_carotid_artery_left", 58),
    ("brachiocephalic_vein_left", 59),
    ("brachiocephalic_vein_right", 60),
    ("superior_vena_cava", 62),
    ("inferior_vena_cava", 63),
    ("portal_vein_and_splenic_vein", 64),
    ("iliac_artery_left", 65),
    ("iliac_artery_right", 66),
    ("iliac_vena_left", 67),
    ("iliac_vena_right", 68),
    ("spinal_cord", 79),
];

impl Selection {
    /// The selection `--label SPEC` names: a label value, a segment of a Slicer segmentation
    /// (by name, case-insensitively), or a TotalSegmentator class name.
    pub fn label(volume: &Volume, spec: &str) -> Result<Self, VolumeError> {
        let spec = spec.trim();
        if let Ok(value) = spec.parse::<u64>() {
            return Ok(Selection::Label { value, layer: 0 });
        }
        if let Some(s) = volume.segments.iter().find(|s| s.name.eq_ignore_ascii_case(spec)) {
            return Ok(Selection::Label { value: s.label, layer: s.layer });
        }
        if let Some(&(_, value)) =
            TOTALSEGMENTATOR.iter().find(|(name, _)| name.eq_ignore_ascii_case(spec))
        {
            return Ok(Selection::Label { value, layer: 0 });
        }
        let names: Vec<&str> = volume.segments.iter().map(|s| s.name.as_str()).collect();
        Err(VolumeError::UnknownLabel {
            name: spec.to_string(),
            segments: if names.is_empty() { "none".into() } else { names.join(", ") },
        })
    }

    /// The default for a volume: every non-zero voxel of a label volume; a float volume
    /// needs `--iso`.
    pub fn default_for(volume: &Volume) -> Result<Self, VolumeError> {
        if volume.data.scalar().is_float() {
            return Err(VolumeError::BadSelection(
                "a float volume (a level set or a probability map): give the level with --iso V"
                    .into(),
            ));
        }
        Ok(Selection::NonZero)
    }

    /// Checks that the selection fits the volume (its layer exists).
    pub(crate) fn check(&self, volume: &Volume) -> Result<(), VolumeError> {
        match *self {
            Selection::Label { layer, .. } if layer >= volume.data.components() => {
                Err(VolumeError::BadSelection(format!(
                    "layer {layer}: the volume has {} layer(s)",
                    volume.data.components()
                )))
            }
            Selection::Iso { value, .. } if !value.is_finite() => {
                Err(VolumeError::BadSelection(format!("--iso {value}: not a finite level")))
            }
            _ => Ok(()),
        }
    }

    /// How the user would say it, for messages.
    pub fn describe(&self) -> String {
        match self {
            Selection::NonZero => "non-zero voxels".into(),
            Selection::Label { value, layer: 0 } => format!("label {value}"),
            Selection::Label { value, layer } => format!("label {value} of layer {layer}"),
            Selection::Iso { value, inside: Side::Below } => format!("below iso {value}"),
            Selection::Iso { value, inside: Side::Above } => format!("above iso {value}"),
        }
    }
}
