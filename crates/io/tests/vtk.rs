//! The VTK readers: every flavour of legacy `.vtk` and XML `.vtp` written here by hand reads
//! back as the mesh lumen wrote as PLY; skipped sections, strips and polygons; truncation at
//! every byte; absurd counts; bad indices; and the real files in `../shared/data/real`
//! (each skipped out loud where it is absent).

use std::io::Write as _;
use std::path::PathBuf;

use lumen_io::{
    read_mesh, read_mesh_bytes, read_polydata, read_polydata_bytes, write_mesh_to, Format, IoError,
    MeshEncoding,
};
use lumen_mesh::Mesh;
use lumen_test_fixtures::real_file;

mod common;
use common::largest_allocation;

// ---------------------------------------------------------------------------------------
// The mesh: an open tube written by lumen as PLY and read back.

fn tube(around: u32, rings: u32) -> Mesh {
    // Flattened and shifted, so a swapped axis or a lost offset shows.
    let mut mesh = common::tube(around, rings);
    for p in &mut mesh.positions {
        *p = [p[0] * 1.7, p[1] * 0.3 + 0.1, p[2] * 0.74 - 0.26];
    }
    let mut ply = Vec::new();
    write_mesh_to(&mut ply, MeshEncoding::PlyBinaryLittleEndian, &mesh).unwrap();
    read_mesh_bytes(&ply, Format::Ply).unwrap()
}

fn points(mesh: &Mesh) -> Vec<[f64; 3]> {
    mesh.positions.iter().map(|p| p.map(f64::from)).collect()
}

fn cells(mesh: &Mesh) -> Vec<Vec<u32>> {
    mesh.triangles.iter().map(|t| t.to_vec()).collect()
}

// ---------------------------------------------------------------------------------------
// A legacy VTK writer, ASCII or binary, either cell layout, with optional extra sections.

#[derive(Clone, Copy, Debug)]
struct Legacy {
    binary: bool,
    /// VTK 5.1 `OFFSETS` / `CONNECTIVITY` cells, else the classic layout.
    modern: bool,
    points: &'static str,
    /// Dataset field data, `METADATA`, `VERTICES`, `LINES` and point and cell attributes.
    extras: bool,
}

/// Big-endian (binary) or text values of a legacy type.
fn legacy_values(out: &mut Vec<u8>, binary: bool, ty: &str, values: &[f64]) {
    if !binary {
        for (i, v) in values.iter().enumerate() {
            let sep = if i % 9 == 8 { "\n" } else { " " };
            out.extend_from_slice(format!("{v}{sep}").as_bytes());
        }
        out.push(b'\n');
        return;
    }
    for &v in values {
        match ty {
            "unsigned_char" => out.push(v as u8),
            "short" => out.extend_from_slice(&(v as i16).to_be_bytes()),
            "int" | "vtkIdType" => out.extend_from_slice(&(v as i32).to_be_bytes()),
            "long" | "vtktypeint64" => out.extend_from_slice(&(v as i64).to_be_bytes()),
            "float" => out.extend_from_slice(&(v as f32).to_be_bytes()),
            "double" => out.extend_from_slice(&v.to_be_bytes()),
            _ => panic!("type {ty}"),
        }
    }
    out.push(b'\n');
}

fn legacy_cells(out: &mut Vec<u8>, o: Legacy, section: &str, cells: &[Vec<u32>]) {
    let size: usize = cells.iter().map(|c| c.len()).sum();
    if o.modern {
        out.extend_from_slice(
            format!("{section} {} {size}\nOFFSETS vtktypeint64\n", cells.len() + 1).as_bytes(),
        );
        let mut offsets = vec![0.0];
        for c in cells {
            offsets.push(offsets.last().unwrap() + c.len() as f64);
        }
        legacy_values(out, o.binary, "vtktypeint64", &offsets);
        out.extend_from_slice(b"CONNECTIVITY vtktypeint64\n");
        let flat: Vec<f64> = cells.iter().flatten().map(|&v| v as f64).collect();
        legacy_values(out, o.binary, "vtktypeint64", &flat);
    } else {
        out.extend_from_slice(
            format!("{section} {} {}\n", cells.len(), size + cells.len()).as_bytes(),
        );
        let flat: Vec<f64> = cells
            .iter()
            .flat_map(|c| std::iter::once(c.len() as f64).chain(c.iter().map(|&v| v as f64)))
            .collect();
        legacy_values(out, o.binary, "int", &flat);
    }
}

fn legacy(o: Legacy, points: &[[f64; 3]], sections: &[(&str, Vec<Vec<u32>>)]) -> Vec<u8> {
    let version = if o.modern { "5.1" } else { "3.0" };
    let encoding = if o.binary { "BINARY" } else { "ASCII" };
    let mut out = format!(
        "# vtk DataFile Version {version}\nwritten by a test\n{encoding}\nDATASET POLYDATA\n"
    )
    .into_bytes();
    let n = points.len();
    if o.extras {
        out.extend_from_slice(b"FIELD FieldData 2\nTIME 1 1 double\n");
        legacy_values(&mut out, o.binary, "double", &[0.5]);
        out.extend_from_slice(b"CYCLE 1 1 int\n");
        legacy_values(&mut out, o.binary, "int", &[3.0]);
    }
    out.extend_from_slice(format!("POINTS {n} {}\n", o.points).as_bytes());
    let flat: Vec<f64> = points.iter().flatten().copied().collect();
    legacy_values(&mut out, o.binary, o.points, &flat);
    if o.extras {
        out.extend_from_slice(
            b"METADATA\nINFORMATION 1\nNAME L2_NORM_RANGE LOCATION vtkDataArray\nDATA 2 0 1\n\n",
        );
        legacy_cells(&mut out, o, "VERTICES", &[vec![0], vec![1, 2]]);
        legacy_cells(&mut out, o, "LINES", &[vec![0, 1, 2], vec![2, 3]]);
    }
    for (section, cells) in sections {
        legacy_cells(&mut out, o, section, cells);
    }
    if o.extras {
        let cell_count = sections.iter().map(|(_, c)| c.len()).sum::<usize>() + 4;
        let ramp = |k: usize| (0..k).map(|i| i as f64 * 0.25).collect::<Vec<f64>>();
        out.extend_from_slice(
            format!("CELL_DATA {cell_count}\nSCALARS cell_id int 1\nLOOKUP_TABLE default\n")
                .as_bytes(),
        );
        legacy_values(&mut out, o.binary, "int", &ramp(cell_count));
        out.extend_from_slice(b"VECTORS cell_vec double\n");
        legacy_values(&mut out, o.binary, "double", &ramp(3 * cell_count));
        out.extend_from_slice(
            format!("POINT_DATA {n}\nSCALARS radius float\nLOOKUP_TABLE default\n").as_bytes(),
        );
        legacy_values(&mut out, o.binary, "float", &ramp(n));
        out.extend_from_slice(b"NORMALS Normals float\n");
        legacy_values(&mut out, o.binary, "float", &ramp(3 * n));
        out.extend_from_slice(b"METADATA\nINFORMATION 0\n\n");
        out.extend_from_slice(b"TEXTURE_COORDINATES uv 2 double\n");
        legacy_values(&mut out, o.binary, "double", &ramp(2 * n));
        out.extend_from_slice(b"LOOKUP_TABLE my_table 2\n");
        let lut = if o.binary { "unsigned_char" } else { "float" };
        legacy_values(&mut out, o.binary, lut, &[0.0, 0.5, 1.0, 1.0, 1.0, 0.0, 0.0, 1.0]);
        out.extend_from_slice(format!("FIELD FieldData 2\nEdge%20Array 2 {n} short\n").as_bytes());
        legacy_values(
            &mut out,
            o.binary,
            "short",
            &ramp(2 * n).iter().map(|v| v * 4.0).collect::<Vec<_>>(),
        );
        out.extend_from_slice(format!("PCoord 1 {n} double\n").as_bytes());
        legacy_values(&mut out, o.binary, "double", &ramp(n));
    }
    out
}

// ---------------------------------------------------------------------------------------
// A VTP writer: every format and encoding, either byte order, both header types.

#[derive(Clone, Copy, Debug, PartialEq)]
enum Encoding {
    Ascii,
    Binary,
    AppendedRaw,
    AppendedBase64,
}

#[derive(Clone, Copy, Debug)]
struct Vtp {
    encoding: Encoding,
    zlib: bool,
    header64: bool,
    big: bool,
    points: &'static str,
    indices: &'static str,
}

const VTP: Vtp = Vtp {
    encoding: Encoding::Binary,
    zlib: false,
    header64: false,
    big: false,
    points: "Float32",
    indices: "Int64",
};

struct Piece<'a> {
    points: &'a [[f64; 3]],
    cells: Vec<(&'static str, Vec<Vec<u32>>)>,
    point_data: Vec<(&'static str, usize, Vec<f64>)>,
}

fn base64(bytes: &[u8]) -> String {
    const ABC: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = u32::from(b[0]) << 16 | u32::from(b[1]) << 8 | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                s.push(ABC[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

fn typed(values: &[f64], ty: &str, big: bool) -> Vec<u8> {
    let mut out = Vec::new();
    macro_rules! put {
        ($t:ty) => {
            for &v in values {
                let v = v as $t;
                out.extend_from_slice(&if big { v.to_be_bytes() } else { v.to_le_bytes() });
            }
        };
    }
    match ty {
        "Int8" => put!(i8),
        "UInt8" => put!(u8),
        "Int16" => put!(i16),
        "UInt16" => put!(u16),
        "Int32" => put!(i32),
        "UInt32" => put!(u32),
        "Int64" => put!(i64),
        "UInt64" => put!(u64),
        "Float32" => put!(f32),
        "Float64" => put!(f64),
        _ => panic!("type {ty}"),
    }
    out
}

/// Header and data as separate byte runs (VTK base64-encodes them apart).
fn binary_runs(data: &[u8], o: Vtp) -> Vec<Vec<u8>> {
    let word = |v: usize| -> Vec<u8> {
        match (o.header64, o.big) {
            (false, false) => (v as u32).to_le_bytes().to_vec(),
            (false, true) => (v as u32).to_be_bytes().to_vec(),
            (true, false) => (v as u64).to_le_bytes().to_vec(),
            (true, true) => (v as u64).to_be_bytes().to_vec(),
        }
    };
    if !o.zlib {
        return vec![word(data.len()), data.to_vec()];
    }
    // Small blocks, so that arrays take several and a partial last one.
    const BLOCK: usize = 40;
    let blocks: Vec<Vec<u8>> = data
        .chunks(BLOCK)
        .map(|b| {
            let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
            z.write_all(b).unwrap();
            z.finish().unwrap()
        })
        .collect();
    let mut header = word(blocks.len());
    header.extend(word(BLOCK));
    header.extend(word(data.len() % BLOCK));
    for b in &blocks {
        header.extend(word(b.len()));
    }
    vec![header, blocks.concat()]
}

fn vtp(pieces: &[Piece<'_>], o: Vtp) -> Vec<u8> {
    let order = if o.big { "BigEndian" } else { "LittleEndian" };
    let header = if o.header64 { "UInt64" } else { "UInt32" };
    let compressor = if o.zlib { r#" compressor="vtkZLibDataCompressor""# } else { "" };
    let mut s = format!(
        "<?xml version=\"1.0\"?>\n<!-- written by a test -->\n<VTKFile header_type=\"{header}\" \
         type=\"PolyData\"{compressor} version=\"1.0\" byte_order='{order}'>\n  <PolyData>\n"
    );
    let mut appended: Vec<u8> = Vec::new();
    let mut array = |s: &mut String, ty: &str, name: &str, components: usize, values: &[f64]| {
        let format = match o.encoding {
            Encoding::Ascii => "ascii",
            Encoding::Binary => "binary",
            _ => "appended",
        };
        let offset = if format == "appended" {
            format!(" offset=\"{}\"", appended.len())
        } else {
            String::new()
        };
        *s += &format!(
            "        <DataArray type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{components}\" \
             format=\"{format}\"{offset}"
        );
        let runs = binary_runs(&typed(values, ty, o.big), o);
        match o.encoding {
            Encoding::Ascii => {
                *s += ">\n          ";
                for v in values {
                    *s += &format!("{v} ");
                }
                *s += "\n        </DataArray>\n";
            }
            Encoding::Binary => {
                // VTK's way: header and data padded apart; 64-bit files get one run, the
                // way other writers do it.
                let text = if o.header64 {
                    base64(&runs.concat())
                } else {
                    runs.iter().map(|r| base64(r)).collect()
                };
                *s += &format!(">\n          {text}\n        </DataArray>\n");
            }
            Encoding::AppendedRaw => {
                appended.extend(runs.concat());
                *s += "/>\n";
            }
            Encoding::AppendedBase64 => {
                let text: String = runs.iter().map(|r| base64(r)).collect();
                appended.extend(text.bytes());
                *s += "/>\n";
            }
        }
    };
    for piece in pieces {
        let count =
            |tag: &str| piece.cells.iter().find(|(t, _)| *t == tag).map_or(0, |(_, c)| c.len());
        s += &format!(
            "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"{}\"\n      \
             NumberOfStrips=\"{}\" NumberOfPolys=\"{}\">\n",
            piece.points.len(),
            count("Verts"),
            count("Lines"),
            count("Strips"),
            count("Polys")
        );
        s += "      <PointData Scalars=\"radius\">\n";
        for (name, components, values) in &piece.point_data {
            array(&mut s, "Float64", name, *components, values);
        }
        s += "      </PointData>\n      <CellData/>\n      <Points>\n";
        let flat: Vec<f64> = piece.points.iter().flatten().copied().collect();
        array(&mut s, o.points, "Points", 3, &flat);
        s += "      </Points>\n";
        for tag in ["Verts", "Lines", "Strips", "Polys"] {
            let cells =
                piece.cells.iter().find(|(t, _)| *t == tag).map_or(&[][..], |(_, c)| &c[..]);
            s += &format!("      <{tag}>\n");
            let mut offsets = Vec::new();
            let mut end = 0.0;
            for c in cells {
                end += c.len() as f64;
                offsets.push(end);
            }
            let flat: Vec<f64> = cells.iter().flatten().map(|&v| v as f64).collect();
            // Offsets first: VTK finds arrays by name, not place.
            array(&mut s, o.indices, "offsets", 1, &offsets);
            array(&mut s, o.indices, "connectivity", 1, &flat);
            s += &format!("      </{tag}>\n");
        }
        s += "    </Piece>\n";
    }
    s += "  </PolyData>\n";
    let mut out = s.into_bytes();
    if matches!(o.encoding, Encoding::AppendedRaw | Encoding::AppendedBase64) {
        let encoding = if o.encoding == Encoding::AppendedRaw { "raw" } else { "base64" };
        out.extend_from_slice(format!("  <AppendedData encoding=\"{encoding}\">\n   _").as_bytes());
        out.extend_from_slice(&appended);
        out.extend_from_slice(b"\n  </AppendedData>\n");
    }
    out.extend_from_slice(b"</VTKFile>\n");
    out
}

fn mesh_piece(mesh: &Mesh, points: &[[f64; 3]]) -> Piece<'static> {
    // Leaked so that pieces can borrow: a few kilobytes per test.
    let points: &'static [[f64; 3]] = Box::leak(points.to_vec().into_boxed_slice());
    let n = points.len();
    Piece {
        points,
        cells: vec![
            ("Polys", cells(mesh)),
            ("Lines", vec![vec![0, 1, 2], vec![3, 2]]),
            ("Verts", vec![vec![1]]),
        ],
        point_data: vec![
            ("radius", 1, (0..n).map(|i| i as f64 / 8.0).collect()),
            ("Normals", 3, (0..3 * n).map(|i| -(i as f64)).collect()),
        ],
    }
}

// ---------------------------------------------------------------------------------------
// Round trips.

#[test]
fn legacy_flavours_read_as_the_ply() {
    let mesh = tube(9, 5);
    let p = points(&mesh);
    let sections = [("POLYGONS", cells(&mesh))];
    for binary in [false, true] {
        for modern in [false, true] {
            for ty in ["float", "double"] {
                for extras in [false, true] {
                    let o = Legacy { binary, modern, points: ty, extras };
                    let bytes = legacy(o, &p, &sections);
                    let back = read_mesh_bytes(&bytes, Format::Vtk)
                        .unwrap_or_else(|e| panic!("{o:?}: {e}"));
                    assert_eq!(back, mesh, "{o:?}");
                    let data = read_polydata_bytes(&bytes, Format::Vtk).unwrap();
                    assert_eq!(data.polys.len(), mesh.triangles.len());
                    if extras {
                        let lines: Vec<&[u32]> = data.lines.iter().collect();
                        assert_eq!(lines, [&[0, 1, 2][..], &[2, 3]], "{o:?}");
                        assert_eq!(data.verts.len(), 2);
                        let names: Vec<(&str, usize)> = data
                            .point_data
                            .iter()
                            .map(|a| (a.name.as_str(), a.components))
                            .collect();
                        assert_eq!(
                            names,
                            [
                                ("radius", 1),
                                ("Normals", 3),
                                ("uv", 2),
                                ("Edge Array", 2),
                                ("PCoord", 1)
                            ],
                            "{o:?}"
                        );
                        let radius = data.point_array("radius").unwrap();
                        assert_eq!(radius.values.len(), p.len());
                        assert_eq!(radius.values[3], 0.75);
                        assert_eq!(data.point_array("Edge Array").unwrap().values[5], 5.0);
                        assert_eq!(
                            data.point_array("uv").unwrap().tuples().nth(2),
                            Some(&[1.0, 1.25][..])
                        );
                    }
                }
            }
        }
    }
    // Integer coordinates.
    let square =
        Mesh::new(vec![[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [2.0, 3.0, 0.0]], vec![[0, 1, 2]])
            .unwrap();
    for binary in [false, true] {
        let o = Legacy { binary, modern: false, points: "int", extras: false };
        let bytes = legacy(o, &points(&square), &[("POLYGONS", cells(&square))]);
        assert_eq!(read_mesh_bytes(&bytes, Format::Vtk).unwrap(), square);
    }
}

#[test]
fn vtp_flavours_read_as_the_ply() {
    let mesh = tube(9, 5);
    let p = points(&mesh);
    let piece = [mesh_piece(&mesh, &p)];
    let mut flavours = 0;
    for encoding in
        [Encoding::Ascii, Encoding::Binary, Encoding::AppendedRaw, Encoding::AppendedBase64]
    {
        for zlib in [false, true] {
            for header64 in [false, true] {
                for big in [false, true] {
                    if encoding == Encoding::Ascii && (zlib || header64) {
                        continue; // no binary headers in ASCII arrays
                    }
                    for (points, indices) in
                        [("Float32", "Int64"), ("Float64", "Int32"), ("Float32", "UInt16")]
                    {
                        let o = Vtp { encoding, zlib, header64, big, points, indices };
                        let bytes = vtp(&piece, o);
                        let back = read_mesh_bytes(&bytes, Format::Vtp)
                            .unwrap_or_else(|e| panic!("{o:?}: {e}"));
                        assert_eq!(back, mesh, "{o:?}");
                        let data = read_polydata_bytes(&bytes, Format::Vtp).unwrap();
                        assert_eq!(data.points, p, "{o:?}");
                        let lines: Vec<&[u32]> = data.lines.iter().collect();
                        assert_eq!(lines, [&[0, 1, 2][..], &[3, 2]], "{o:?}");
                        assert_eq!(data.verts.group(0), [1]);
                        assert_eq!(
                            data.point_array("radius").unwrap().values,
                            piece[0].point_data[0].2
                        );
                        let normals = data.point_array("Normals").unwrap();
                        assert_eq!((normals.components, normals.values.len()), (3, 3 * p.len()));
                        flavours += 1;
                    }
                }
            }
        }
    }
    assert_eq!(flavours, 3 * (2 + 3 * 8));
}

#[test]
fn vtp_pieces_are_concatenated() {
    let mesh = tube(6, 4);
    let p = points(&mesh);
    let half = mesh.triangles.len() / 2;
    let mut a = mesh_piece(&mesh, &p);
    let mut b = mesh_piece(&mesh, &p);
    a.cells[0].1.truncate(half);
    b.cells[0].1.drain(..half);
    b.point_data.truncate(1); // Normals only in the first piece: dropped
    for encoding in [Encoding::Ascii, Encoding::AppendedRaw] {
        let bytes = vtp(&[a.clone_piece(), b.clone_piece()], Vtp { encoding, ..VTP });
        let back = read_mesh_bytes(&bytes, Format::Vtp).unwrap();
        let n = p.len() as u32;
        let expected: Vec<[u32; 3]> = mesh.triangles[..half]
            .iter()
            .copied()
            .chain(mesh.triangles[half..].iter().map(|t| t.map(|v| v + n)))
            .collect();
        assert_eq!(back.triangles, expected);
        assert_eq!(back.positions.len(), 2 * p.len());
        let data = read_polydata_bytes(&bytes, Format::Vtp).unwrap();
        assert_eq!(data.lines.len(), 4);
        assert_eq!(data.lines.group(2), [n, n + 1, n + 2]);
        let names: Vec<&str> = data.point_data.iter().map(|a| a.name.as_str()).collect();
        assert_eq!(names, ["radius"]);
        assert_eq!(data.point_data[0].values.len(), 2 * p.len());
    }
}

impl Piece<'_> {
    fn clone_piece(&self) -> Piece<'_> {
        Piece {
            points: self.points,
            cells: self.cells.clone(),
            point_data: self.point_data.clone(),
        }
    }
}

#[test]
fn strips_and_polygons_are_triangulated() {
    let p: Vec<[f64; 3]> = (0..7).map(|i| [i as f64, (i * i) as f64, 1.0]).collect();
    let polys = vec![vec![0, 1, 2, 3, 4], vec![4, 5, 6]];
    let strips = vec![vec![0, 1, 2, 3, 4, 5], vec![6, 5, 4]];
    let expected = vec![
        [0, 1, 2],
        [0, 2, 3],
        [0, 3, 4],
        [4, 5, 6], // fans
        [0, 1, 2],
        [2, 1, 3],
        [2, 3, 4],
        [4, 3, 5],
        [6, 5, 4], // strips, every other flipped
    ];
    let sections = [("POLYGONS", polys.clone()), ("TRIANGLE_STRIPS", strips.clone())];
    for binary in [false, true] {
        for modern in [false, true] {
            let o = Legacy { binary, modern, points: "float", extras: false };
            let m = read_mesh_bytes(&legacy(o, &p, &sections), Format::Vtk).unwrap();
            assert_eq!(m.triangles, expected, "{o:?}");
        }
    }
    let piece =
        Piece { points: &p, cells: vec![("Polys", polys), ("Strips", strips)], point_data: vec![] };
    for encoding in [Encoding::Ascii, Encoding::Binary] {
        let m = read_mesh_bytes(&vtp(&[piece.clone_piece()], Vtp { encoding, ..VTP }), Format::Vtp)
            .unwrap();
        assert_eq!(m.triangles, expected, "{encoding:?}");
    }
}

#[test]
fn unstructured_grids_of_surface_and_line_cells() {
    let grid = b"# vtk DataFile Version 2.0\ngrid\nASCII\nDATASET UNSTRUCTURED_GRID\n\
POINTS 5 double\n0 0 0 1 0 0 1 1 0 0 1 0 2 2 2\n\
CELLS 6 23\n3 0 1 2\n4 0 1 2 3\n2 3 4\n1 4\n4 0 1 3 2\n3 1 2 4\n\
CELL_TYPES 6\n5\n9\n3\n1\n8\n4\nPOINT_DATA 5\nSCALARS r double\nLOOKUP_TABLE default\n1 2 3 4 5\n";
    let m = read_mesh_bytes(grid, Format::Vtk).unwrap();
    assert_eq!(m.triangles, vec![[0, 1, 2], [0, 1, 2], [0, 2, 3], [0, 1, 2], [0, 2, 3]]);
    let data = read_polydata_bytes(grid, Format::Vtk).unwrap();
    let lines: Vec<&[u32]> = data.lines.iter().collect();
    assert_eq!(lines, [&[3, 4][..], &[1, 2, 4]]);
    assert_eq!(data.verts.group(0), [4]);
    assert_eq!(data.point_array("r").unwrap().values, [1.0, 2.0, 3.0, 4.0, 5.0]);
    // A tetrahedron is no surface cell.
    let tet = b"# vtk DataFile Version 2.0\ngrid\nASCII\nDATASET UNSTRUCTURED_GRID\n\
POINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n";
    let e = read_mesh_bytes(tet, Format::Vtk);
    assert!(matches!(e, Err(IoError::Unsupported { line: 10, .. })), "{e:?}");
    let other = b"# vtk DataFile Version 2.0\nimage\nASCII\nDATASET STRUCTURED_POINTS\n";
    assert!(matches!(
        read_mesh_bytes(other, Format::Vtk),
        Err(IoError::Unsupported { line: 4, .. })
    ));
    let vtu = b"<VTKFile type=\"UnstructuredGrid\"><UnstructuredGrid/></VTKFile>";
    assert!(matches!(read_mesh_bytes(vtu, Format::Vtp), Err(IoError::Unsupported { line: 1, .. })));
}

#[test]
fn gzipped_vtk_and_vtp_files() {
    let mesh = tube(6, 3);
    let p = points(&mesh);
    let dir = scratch("gzip");
    let gz = |bytes: &[u8]| {
        let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
        e.write_all(bytes).unwrap();
        e.finish().unwrap()
    };
    let vtk = legacy(
        Legacy { binary: true, modern: false, points: "float", extras: true },
        &p,
        &[("POLYGONS", cells(&mesh))],
    );
    let vtp = vtp(&[mesh_piece(&mesh, &p)], Vtp { zlib: true, ..VTP });
    for (name, bytes) in
        [("m.vtk.gz", gz(&vtk)), ("m.VTP.gz", gz(&vtp)), ("m.vtk", vtk), ("m.vtp", vtp)]
    {
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap();
        assert_eq!(read_mesh(&path).unwrap(), mesh, "{name}");
        let data = read_polydata(&path).unwrap();
        assert_eq!(data.lines.len(), 2, "{name}");
        assert!(data.point_array("radius").is_some(), "{name}");
    }
    // PLY reads as polydata too: its triangles as polygons.
    let ply = dir.join("m.ply");
    lumen_io::write_mesh(&ply, &mesh).unwrap();
    let data = read_polydata(&ply).unwrap();
    assert_eq!(data.to_mesh().unwrap(), mesh);
    assert!(matches!(
        lumen_io::write_mesh(&dir.join("m.vtk"), &mesh),
        Err(IoError::UnknownFormat { .. })
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lumen-io-vtk-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

// ---------------------------------------------------------------------------------------
// Hostile input.

/// A small ASCII POLYDATA file: the header, then `$body`.
macro_rules! ascii_vtk {
    ($body:literal) => {
        concat!("# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\n", $body).as_bytes()
    };
}

/// Whether an error is one a cut file may give (never a panic, never something else).
fn cut_error(e: &IoError) -> bool {
    matches!(
        e,
        IoError::Truncated { .. }
            | IoError::Malformed { .. }
            | IoError::CountTooLarge { .. }
            | IoError::CellOutOfRange { .. }
            | IoError::Unsupported { .. }
    )
}

/// Whether `cut` falls in a `METADATA` block, which ends at a blank line or at the end.
fn in_metadata(bytes: &[u8], cut: usize) -> bool {
    let before = &bytes[..cut];
    let Some(start) = before.windows(9).rposition(|w| w == b"METADATA\n") else { return false };
    !before[start..].windows(2).any(|w| w == b"\n\n")
}

#[test]
fn truncated_binary_vtk_at_every_byte() {
    let mesh = tube(4, 3);
    let p = points(&mesh);
    for (modern, extras) in [(false, false), (true, false), (false, true)] {
        let o = Legacy { binary: true, modern, points: "double", extras };
        let bytes = legacy(
            o,
            &p,
            &[("POLYGONS", cells(&mesh)), ("TRIANGLE_STRIPS", vec![vec![0, 1, 2, 3]])],
        );
        assert!(read_polydata_bytes(&bytes, Format::Vtk).is_ok());
        let mut whole = 0;
        for cut in 0..bytes.len() {
            match read_polydata_bytes(&bytes[..cut], Format::Vtk) {
                // Legacy files have no end marker: a cut between sections, or in a section's
                // keyword line (`CELL_DATA 21` cut to `CELL_DATA 2`), or in a METADATA block,
                // leaves a smaller file. A cut in binary data never does.
                Ok(data) => {
                    let line = &bytes
                        [bytes[..cut].iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1)..cut];
                    let keyword_line = !matches!(line.first(), Some(b) if !b.is_ascii_uppercase())
                        && line.iter().all(|b| b.is_ascii_graphic() || *b == b' ');
                    let rest = &bytes[cut..];
                    let next =
                        rest.iter().position(|b| !b.is_ascii_whitespace()).unwrap_or(rest.len());
                    let boundary = rest[..next].contains(&b'\n')
                        && !matches!(rest.get(next), Some(b) if !b.is_ascii_uppercase());
                    let text = String::from_utf8_lossy(line);
                    let ok = boundary || keyword_line || in_metadata(&bytes, cut);
                    assert!(ok, "{o:?} cut {cut} after {text:?}");
                    assert!(data.polys.len() <= mesh.triangles.len());
                    whole += 1;
                }
                Err(e) => assert!(cut_error(&e), "cut {cut}: {e}"),
            }
        }
        assert!(whole * 4 < bytes.len(), "{whole} cuts of {} read as files", bytes.len());
    }
}

#[test]
fn truncated_vtp_at_every_byte() {
    let mesh = tube(4, 3);
    let p = points(&mesh);
    let piece = [mesh_piece(&mesh, &p)];
    for o in [
        Vtp { encoding: Encoding::AppendedRaw, ..VTP },
        Vtp { encoding: Encoding::Binary, zlib: true, ..VTP },
        Vtp { encoding: Encoding::AppendedBase64, zlib: true, header64: true, big: true, ..VTP },
    ] {
        let bytes = vtp(&piece, o);
        assert!(read_polydata_bytes(&bytes, Format::Vtp).is_ok());
        for cut in 0..bytes.len() - 1 {
            match read_polydata_bytes(&bytes[..cut], Format::Vtp) {
                Ok(_) => panic!("{o:?} cut at {cut} of {} reads", bytes.len()),
                Err(e) => assert!(cut_error(&e), "{o:?} cut at {cut}: {e}"),
            }
        }
    }
}

#[test]
fn absurd_counts_fail_fast_without_allocating() {
    let check = |bytes: &[u8], format: Format| {
        let (result, largest) = largest_allocation(|| read_polydata_bytes(bytes, format));
        assert!(
            largest < 100_000,
            "allocated {largest} bytes for {}",
            String::from_utf8_lossy(&bytes[..bytes.len().min(200)])
        );
        result.map(|_| ()).unwrap_err()
    };
    let head =
        |encoding: &str| format!("# vtk DataFile Version 3.0\nx\n{encoding}\nDATASET POLYDATA\n");
    for encoding in ["ASCII", "BINARY"] {
        let mut b = format!("{}POINTS 5000000000 float\n", head(encoding)).into_bytes();
        b.resize(b.len() + 200, b'0');
        assert!(matches!(
            check(&b, Format::Vtk),
            IoError::CountTooLarge { count: 5_000_000_000, .. }
        ));
        let mut b = format!("{}POINTS 400000000 float\n", head(encoding)).into_bytes();
        b.resize(b.len() + 200, b' ');
        let e = check(&b, Format::Vtk);
        assert!(
            matches!(e, IoError::CountTooLarge { .. } | IoError::Truncated { index: 16, .. }),
            "{e}"
        );
        for cells in [
            "POLYGONS 3 4000000000",
            "POLYGONS 4000000000 4000000000",
            "LINES 2000000000 9000000000000000000",
        ] {
            let mut b = format!("{}POINTS 0 float\n{cells}\n", head(encoding)).into_bytes();
            b.resize(b.len() + 200, b'1');
            let e = check(&b, Format::Vtk);
            assert!(
                matches!(
                    e,
                    IoError::CountTooLarge { .. }
                        | IoError::Truncated { .. }
                        | IoError::Malformed { .. }
                ),
                "{e}"
            );
        }
        let modern = format!(
            "{}POINTS 0 float\nPOLYGONS 3000000000 9000000000\nOFFSETS vtktypeint64\n0 0 0\n",
            head(encoding)
        );
        check(modern.as_bytes(), Format::Vtk);
        let scalars = format!(
            "{}POINTS 1 float\n0 0 0\nPOINT_DATA 1\nSCALARS s float 2000000000\n\
             LOOKUP_TABLE default\n0 0 0 0\n",
            head(encoding)
        );
        check(scalars.as_bytes(), Format::Vtk);
        let field = format!("{}FIELD f 4000000000\na 1 1 float\n0\n", head(encoding));
        check(field.as_bytes(), Format::Vtk);
    }
    // XML: counts in attributes, and in binary headers.
    let mesh = tube(4, 3);
    let p = points(&mesh);
    let piece = [mesh_piece(&mesh, &p)];
    for o in [VTP, Vtp { encoding: Encoding::Ascii, ..VTP }, Vtp { zlib: true, ..VTP }] {
        let text = String::from_utf8(vtp(&piece, o)).unwrap();
        for (from, to) in [
            ("NumberOfPoints=\"12\"", "NumberOfPoints=\"4000000000\""),
            ("NumberOfPoints=\"12\"", "NumberOfPoints=\"400000000\""),
            ("NumberOfPolys=\"16\"", "NumberOfPolys=\"3000000000\""),
            ("NumberOfComponents=\"3\"", "NumberOfComponents=\"300000000000000\""),
        ] {
            assert!(text.contains(from));
            check(text.replacen(from, to, 1).as_bytes(), Format::Vtp);
        }
    }
    // A byte count of 2^60, and a block table of 2^31 blocks or of huge blocks.
    let words = |w: &[u64]| -> String {
        base64(&w.iter().flat_map(|v| v.to_le_bytes()).collect::<Vec<u8>>())
    };
    for (compressor, payload) in [
        ("", words(&[1 << 60])),
        (" compressor=\"vtkZLibDataCompressor\"", words(&[1 << 31, 1 << 15, 0])),
        (" compressor=\"vtkZLibDataCompressor\"", words(&[1, 1 << 40, 0, 10])),
        (" compressor=\"vtkZLibDataCompressor\"", words(&[2, 1 << 20, 1 << 20, 16, 16])),
    ] {
        let xml = format!(
            "<VTKFile type=\"PolyData\" header_type=\"UInt64\"{compressor}><PolyData>\
             <Piece NumberOfPoints=\"87381\"><Points><DataArray type=\"Float32\" \
             NumberOfComponents=\"3\" format=\"binary\">{payload}AAAAAAAAAAAAAAAAAAAA</DataArray>\
             </Points></Piece></PolyData></VTKFile>"
        );
        let e = check(xml.as_bytes(), Format::Vtp);
        assert!(matches!(e, IoError::Truncated { .. } | IoError::Malformed { .. }), "{e}");
    }
}

#[test]
fn bad_indices_name_the_cell() {
    let mesh = tube(5, 3);
    let p = points(&mesh);
    let n = p.len() as i64;
    let mut polys = cells(&mesh);
    polys[7][1] = n as u32;
    for binary in [false, true] {
        for modern in [false, true] {
            let o = Legacy { binary, modern, points: "float", extras: false };
            let bytes = legacy(o, &p, &[("POLYGONS", polys.clone())]);
            match read_mesh_bytes(&bytes, Format::Vtk) {
                Err(IoError::CellOutOfRange {
                    section: "POLYGONS",
                    cell: 7,
                    point,
                    point_count,
                }) => {
                    assert_eq!((point, point_count), (n, n as u64));
                }
                other => panic!("{o:?}: {other:?}"),
            }
        }
    }
    let ascii = ascii_vtk!(
        "POINTS 3 float\n0 0 0 1 0 0 0 1 0\n\
LINES 2 5\n2 0 1\n1 -1\n"
    );
    assert!(matches!(
        read_polydata_bytes(ascii, Format::Vtk),
        Err(IoError::CellOutOfRange { section: "LINES", cell: 1, point: -1, point_count: 3 })
    ));
    let mut piece = mesh_piece(&mesh, &p);
    piece.cells[0].1 = polys;
    for encoding in [Encoding::Ascii, Encoding::AppendedRaw] {
        let bytes = vtp(&[piece.clone_piece()], Vtp { encoding, ..VTP });
        match read_mesh_bytes(&bytes, Format::Vtp) {
            Err(IoError::CellOutOfRange { section: "Polys", cell: 7, point, .. }) => {
                assert_eq!(point, n)
            }
            other => panic!("{other:?}"),
        }
    }
    // A polygon of two points is no face.
    let two = ascii_vtk!(
        "POINTS 3 float\n0 0 0 1 0 0 0 1 0\n\
POLYGONS 2 7\n3 0 1 2\n2 0 1\n"
    );
    assert!(matches!(
        read_mesh_bytes(two, Format::Vtk),
        Err(IoError::BadFace { face: 1, count: 2 })
    ));
}

#[test]
fn malformed_files_name_their_line() {
    let cases: &[(&[u8], u64)] = &[
        (ascii_vtk!("POINTS 1 flaot\n0 0 0\n"), 5),
        (ascii_vtk!("POINTS 1 float\n0 zero 0\n"), 6),
        (ascii_vtk!("POINTS 1 float\n0 0 0\nPOLYGON 1 4\n"), 7),
        (b"# vtk DataFile Version 3.0\nx\nTEXT\n", 3),
        (
            ascii_vtk!(
                "POINTS 3 float\n0 0 0 1 0 0 0 1 0\n\
POLYGONS 1 5\n3 0 1 2 1\n"
            ),
            8,
        ),
        (
            ascii_vtk!(
                "POINTS 0 float\n\
POLYGONS 2 3\nOFFSETS vtktypeint64\n0 3\nCONNECTIVITY float\n"
            ),
            9,
        ),
        (
            ascii_vtk!(
                "POINTS 0 float\n\
POLYGONS 2 2\nOFFSETS vtktypeint64\n0 3\nCONNECTIVITY int\n"
            ),
            8,
        ),
        (b"not vtk\n", 1),
    ];
    for (bytes, line) in cases {
        match read_mesh_bytes(bytes, Format::Vtk) {
            Err(IoError::Malformed { line: l, .. }) => {
                assert_eq!(l, *line, "{}", String::from_utf8_lossy(bytes))
            }
            other => panic!("{}: {other:?}", String::from_utf8_lossy(bytes)),
        }
    }
    let mesh = tube(4, 2);
    let p = points(&mesh);
    let text =
        String::from_utf8(vtp(&[mesh_piece(&mesh, &p)], Vtp { encoding: Encoding::Ascii, ..VTP }))
            .unwrap();
    let bad_number = text.replacen("0.125 ", "0.1x25 ", 1);
    let line = bad_number.lines().position(|l| l.contains("0.1x25")).unwrap() as u64 + 1;
    match read_mesh_bytes(bad_number.as_bytes(), Format::Vtp) {
        // Point data is not read for a mesh; read_polydata reads it.
        Ok(_) => {}
        other => panic!("{other:?}"),
    }
    match read_polydata_bytes(bad_number.as_bytes(), Format::Vtp) {
        Err(IoError::Malformed { line: l, .. }) => assert_eq!(l, line),
        other => panic!("{other:?}"),
    }
    let unclosed = text.replacen("</Points>", "", 1);
    assert!(matches!(
        read_mesh_bytes(unclosed.as_bytes(), Format::Vtp),
        Err(IoError::Malformed { .. })
    ));
    let lz4 = text.replacen("<VTKFile", "<VTKFile compressor=\"vtkLZ4DataCompressor\"", 1);
    assert!(matches!(
        read_mesh_bytes(lz4.as_bytes(), Format::Vtp),
        Err(IoError::Unsupported { line: 3, .. })
    ));
}

// ---------------------------------------------------------------------------------------
// Real files, each skipped out loud where it is absent (`lumen_test_fixtures::real_file`).

#[test]
fn real_legacy_meshes_match_their_ply_twins() {
    // The four GCA surfaces, whose PLYs are conversions of these VTK files
    // (shared/data/real/README.md).
    for name in [
        "gca00020_colon_descending_DSJ-SF-",
        "gca00020_small_intestine_ileum",
        "gca00090_large_intestine_20k",
        "gca00090_small_intestine_20k",
    ] {
        let (Some(path), Some(twin)) =
            (real_file(&format!("originals/{name}.vtk")), real_file(&format!("{name}.ply")))
        else {
            continue;
        };
        let (vtk, ply) = (read_mesh(&path).unwrap(), read_mesh(&twin).unwrap());
        assert_eq!(vtk.positions.len(), ply.positions.len(), "{}", path.display());
        assert_eq!(vtk.triangles, ply.triangles, "{}", path.display());
        // Both are the file's float coordinates, parsed once.
        assert_eq!(vtk.positions, ply.positions, "{}", path.display());
    }
}

/// Each reference centerline against the counts in its own header (quoted beside each).
#[test]
fn real_reference_centerlines() {
    if let Some(path) = real_file("reference_centerlines/vmtk_aorta-centerline.vtp") {
        let vmtk = read_polydata(&path).unwrap();
        // `<Piece NumberOfPoints="409" ... NumberOfLines="2">`.
        assert_eq!((vmtk.lines.len(), vmtk.points.len()), (2, 409));
        assert_eq!(vmtk.lines.values().len(), 409);
        let radius = vmtk.point_array("MaximumInscribedSphereRadius").unwrap();
        assert_eq!((radius.components, radius.values.len()), (1, 409));
        let sample = &radius.values[..5];
        assert!(radius.values.iter().all(|&r| (2.7..7.6).contains(&r)), "{sample:?}");
        // `<DataArray ... Name="EdgeArray" NumberOfComponents="2">`.
        assert_eq!(vmtk.point_array("EdgeArray").unwrap().components, 2);
        assert!(vmtk.polys.is_empty() && vmtk.strips.is_empty());
        // Read as meshes, centerlines are points without triangles.
        let m = read_mesh(&path).unwrap();
        assert_eq!((m.positions.len(), m.triangles.len()), (409, 0));
    }

    if let Some(path) = real_file("reference_centerlines/gmsh_centerlinesCEREBRAL.vtk") {
        let cerebral = read_polydata(&path).unwrap();
        // `POINTS 12545 float`, `LINES 8 12553`: 8 cells of 12,553 words, a count each.
        assert_eq!((cerebral.lines.len(), cerebral.points.len()), (8, 12_545));
        assert_eq!(cerebral.lines.values().len(), 12_553 - 8);
        let radius = cerebral.point_array("MaximumInscribedSphereRadius").unwrap();
        assert_eq!(radius.values.len(), 12_545);
        assert_eq!(cerebral.point_array("EdgeArray").unwrap().components, 2);
    }

    if let Some(path) = real_file("reference_centerlines/gmsh_centerlinesPATIENT.vtk") {
        // An unstructured grid of two-point line cells: `POINTS 5808 double`,
        // `CELLS 5802 17406` (5,802 cells of 3 words), the first cell `2 672 671`.
        let patient = read_polydata(&path).unwrap();
        assert_eq!((patient.lines.len(), patient.points.len()), (5802, 5808));
        assert!(patient.lines.iter().all(|l| l.len() == 2));
        assert_eq!(patient.lines.group(0), [672, 671]);
    }
}
