//! Fuzzes both VTK readers, legacy and XML, told apart by content (XML starts with `<`):
//! any bytes must give an error, or polydata whose cells index its points and whose arrays
//! hold a tuple per point, and whose surface is exactly what the mesh reader gives.
#![no_main]

use libfuzzer_sys::fuzz_target;
use lumen_io::{read_mesh_bytes, read_polydata_bytes, Format};

/// Deflate inflates at most 1032 bytes per byte: zlib-compressed XML arrays may hold that
/// much more than the file, and no more.
const ZLIB_RATIO: usize = 1032;

fuzz_target!(|data: &[u8]| {
    let xml = data.iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'<');
    let format = if xml { Format::Vtp } else { Format::Vtk };
    // Every point, index and triangle costs at least a byte of input, uncompressed.
    let budget = if xml { ZLIB_RATIO * data.len() } else { data.len() };
    let polydata = read_polydata_bytes(data, format);
    let mesh = read_mesh_bytes(data, format);
    if let Ok(p) = &polydata {
        let n = p.points.len();
        assert!(n <= budget, "{n} points from {} bytes", data.len());
        for cells in [&p.verts, &p.lines, &p.polys, &p.strips] {
            assert!(cells.values().iter().all(|&v| (v as usize) < n));
            assert!(cells.values().len() <= budget);
        }
        for a in &p.point_data {
            assert!(a.components >= 1);
            assert_eq!(a.values.len(), n * a.components, "array {}", a.name);
        }
        // Reading the surface only checks less, so it succeeds wherever the whole read
        // does, unless the triangles themselves are bad; and it finds the same ones.
        match (&mesh, p.to_mesh()) {
            (Ok(m), Ok(from_polydata)) => assert_eq!(m, &from_polydata),
            (Err(_), Err(_)) => {}
            (m, from_polydata) => panic!("mesh {m:?}, from polydata {from_polydata:?}"),
        }
    }
    if let Ok(m) = &mesh {
        m.validate().unwrap();
        assert!(m.positions.iter().flatten().all(|c| c.is_finite()));
        assert!(
            m.triangles.len() <= budget,
            "{} triangles from {} bytes",
            m.triangles.len(),
            data.len()
        );
    }
});
