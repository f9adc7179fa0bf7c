//! Regression tests: inputs that once broke a reader, named after what broke, plus a replay
//! of the fuzz seed corpus so the seeds stay valid files.
//!
//! The 60 s `cargo fuzz run ply` session (and 30 s each of stl and obj, and 300 s, 2.9
//! million runs, of vtk) found nothing yet; each future finding goes here, shrunk, as its
//! own test.

use std::path::Path;

use lumen_io::{read_mesh_bytes, Format, IoError};

/// Every named seed in `fuzz/corpus/<target>/` (files with a format's extension; libFuzzer's
/// own additions are bare hashes) reads as a valid mesh.
#[test]
fn fuzz_seeds_are_valid_meshes() {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus");
    let mut seen = 0;
    for dir in ["ply", "stl", "obj", "vtk"] {
        let Ok(entries) = std::fs::read_dir(corpus.join(dir)) else { continue };
        for entry in entries {
            let path = entry.unwrap().path();
            let Some(format) = Format::from_path(&path) else { continue };
            let bytes = std::fs::read(&path).unwrap();
            let mesh = read_mesh_bytes(&bytes, format)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert!(!mesh.triangles.is_empty(), "{}", path.display());
            seen += 1;
        }
    }
    assert!(seen == 0 || seen >= 16, "only {seen} seeds found");
}

/// The VTK seeds also read whole, lines and point arrays included.
#[test]
fn vtk_fuzz_seeds_are_valid_polydata() {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/vtk");
    let Ok(entries) = std::fs::read_dir(corpus) else { return };
    for entry in entries {
        let path = entry.unwrap().path();
        let Some(format) = Format::from_path(&path) else { continue };
        let bytes = std::fs::read(&path).unwrap();
        let data = lumen_io::read_polydata_bytes(&bytes, format)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(data.points.len(), 4, "{}", path.display());
        let mesh = data.to_mesh().unwrap();
        assert_eq!(mesh, read_mesh_bytes(&bytes, format).unwrap(), "{}", path.display());
        assert_eq!(mesh.triangles.len(), 4, "{}", path.display());
    }
}

/// A vertex element whose x, y, z are not the last of its properties in file order, with a
/// list among them, once produced positions before z was read (found by the layout tests).
#[test]
fn vertex_with_list_and_z_before_y() {
    let ply = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n\
property list uchar uchar junk\nproperty float z\nproperty float y\nelement face 1\n\
property list uchar int vertex_indices\nend_header\n";
    let mut bytes = ply.to_vec();
    for (x, y, z) in [(0f32, 1f32, 2f32), (3., 4., 5.), (6., 7., 8.)] {
        bytes.extend_from_slice(&x.to_le_bytes());
        bytes.extend_from_slice(&[1, 9]);
        bytes.extend_from_slice(&z.to_le_bytes());
        bytes.extend_from_slice(&y.to_le_bytes());
    }
    bytes.push(3);
    for v in 0..3i32 {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    let mesh = read_mesh_bytes(&bytes, Format::Ply).unwrap();
    assert_eq!(mesh.positions, vec![[0., 1., 2.], [3., 4., 5.], [6., 7., 8.]]);
}

/// A skipped element with no properties and a huge count must not loop over its records.
#[test]
fn empty_element_with_huge_count_is_instant() {
    for format in ["ascii", "binary_little_endian"] {
        let ply = format!(
            "ply\nformat {format} 1.0\nelement nothing 18000000000000000000\nelement vertex 0\n\
property float x\nproperty float y\nproperty float z\nend_header\n"
        );
        let start = std::time::Instant::now();
        assert!(read_mesh_bytes(ply.as_bytes(), Format::Ply).unwrap().positions.is_empty());
        assert!(start.elapsed().as_secs_f64() < 0.5);
    }
}

/// A negative list length in an element that is only skipped names the element.
#[test]
fn negative_list_length_in_skipped_element() {
    let mut ply = b"ply\nformat binary_little_endian 1.0\nelement junk 1\n\
property list char uchar stuff\nelement vertex 0\nproperty float x\nproperty float y\n\
property float z\nend_header\n"
        .to_vec();
    ply.push(0xff);
    match read_mesh_bytes(&ply, Format::Ply) {
        Err(IoError::BadListCount { element, index: 0, count: -1, .. }) if element == "junk" => {}
        other => panic!("{other:?}"),
    }
}
