//! Slicer's segmentation key-value pairs (`Segment3_Name:=aorta`, `Segment3_LabelValue:=4`,
//! `Segment3_Layer:=1`) as [`Segment`]s, in segment order.

use std::collections::BTreeMap;

use super::header::{error, Entry};
use crate::{Segment, VolumeError};

/// The segments the pairs describe; `components` is the layers the file has.
///
/// Files from before Slicer 4.11 give neither label value nor layer: then each segment is
/// value 1 of its own layer (the N of `SegmentN`) in a layered file, and value 1 of the only
/// layer otherwise.
pub(super) fn segments(
    key_values: &[(String, Entry)],
    components: usize,
) -> Result<Vec<Segment>, VolumeError> {
    struct Partial {
        /// The first line about the segment.
        line: u64,
        name: Option<String>,
        label: Option<u64>,
        layer: Option<usize>,
    }
    let mut found: BTreeMap<u64, Partial> = BTreeMap::new();
    for (key, entry) in key_values {
        let Some((n, property)) = key.strip_prefix("Segment").and_then(|k| k.split_once('_'))
        else {
            continue;
        };
        let Ok(n) = n.parse::<u64>() else { continue };
        if !matches!(property, "Name" | "LabelValue" | "Layer") {
            continue;
        }
        let value = entry.value.trim();
        let number = |what: &str| {
            value.parse::<u64>().map_err(|_| {
                error(
                    entry.line,
                    format!("{key}: `{}` is not a {what}", super::header::shown(value)),
                )
            })
        };
        let partial = found.entry(n).or_insert_with(|| Partial {
            line: entry.line,
            name: None,
            label: None,
            layer: None,
        });
        match property {
            "Name" => partial.name = Some(entry.value.clone()),
            "LabelValue" => partial.label = Some(number("label value")?),
            "Layer" => {
                let layer = number("layer number")?;
                partial.layer = Some(layer as usize);
                if layer >= components as u64 {
                    return Err(error(
                        entry.line,
                        format!("{key}: layer {layer}, but the file has {components} layer(s)"),
                    ));
                }
            }
            _ => {}
        }
    }
    found
        .into_iter()
        .map(|(n, p)| {
            let layer = match p.layer {
                Some(layer) => layer,
                None if components > 1 => {
                    usize::try_from(n).ok().filter(|&l| l < components).ok_or_else(|| {
                        error(
                            p.line,
                            format!("Segment{n} names no layer, and there is no layer {n}"),
                        )
                    })?
                }
                None => 0,
            };
            Ok(Segment {
                name: p.name.unwrap_or_else(|| format!("Segment{n}")),
                label: p.label.unwrap_or(1),
                layer,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pairs(list: &[(&str, &str)]) -> Vec<(String, Entry)> {
        list.iter()
            .enumerate()
            .map(|(i, (k, v))| (k.to_string(), Entry { value: v.to_string(), line: i as u64 + 10 }))
            .collect()
    }

    #[test]
    fn segments_in_order_with_layers() {
        let kv = pairs(&[
            ("Segment1_Name", "vein"),
            ("Segment1_LabelValue", "2"),
            ("Segment1_Layer", "1"),
            ("Segment0_Name", "artery"),
            ("Segment0_LabelValue", "1"),
            ("Segment0_Layer", "0"),
            ("Segment0_Color", "1 0 0"),
            ("SegmentationNotAKey", "x"),
        ]);
        let s = segments(&kv, 2).unwrap();
        assert_eq!(
            s,
            [
                Segment { name: "artery".into(), label: 1, layer: 0 },
                Segment { name: "vein".into(), label: 2, layer: 1 }
            ]
        );
        let e = segments(&kv, 1).unwrap_err();
        assert!(matches!(e, VolumeError::Header { line: 12, .. }), "{e}");
        let e = segments(&pairs(&[("Segment0_LabelValue", "-1")]), 1).unwrap_err();
        assert!(matches!(e, VolumeError::Header { line: 10, .. }), "{e}");
    }

    #[test]
    fn old_files_have_a_layer_per_segment() {
        let kv = pairs(&[("Segment0_Name", "a"), ("Segment1_Name", "b")]);
        let s = segments(&kv, 2).unwrap();
        assert_eq!((s[0].layer, s[1].layer, s[1].label), (0, 1, 1));
        assert_eq!(segments(&kv, 1).unwrap()[1].layer, 0);
    }
}
