//! Integration tests of lumen-io: round trips through every encoding, PLY layout
//! variations, error kinds with their locations, truncation at every byte, and the writers.

use std::fs;
use std::path::{Path, PathBuf};

use lumen_centerline::{Centerline, CenterlineTree, Method};
use lumen_io::{
    read_mesh, read_mesh_bytes, write_centerline, write_centerline_to, write_mesh, write_mesh_to,
    write_tree_to, CenterlineFormat, Format, InputCounts, IoError, MeshEncoding,
};
use lumen_mesh::Mesh;
use proptest::prelude::*;

mod common;
use common::{largest_allocation, tube};

// ---------------------------------------------------------------------------------------
// Test meshes, built in code.

fn encode(mesh: &Mesh, encoding: MeshEncoding) -> Vec<u8> {
    let mut out = Vec::new();
    write_mesh_to(&mut out, encoding, mesh).unwrap();
    out
}

/// Whether two meshes have the same triangles corner by corner, whatever the numbering.
fn same_geometry(a: &Mesh, b: &Mesh) -> bool {
    a.triangles.len() == b.triangles.len()
        && a.triangles
            .iter()
            .zip(&b.triangles)
            .all(|(s, t)| (0..3).all(|k| a.positions[s[k] as usize] == b.positions[t[k] as usize]))
}

// ---------------------------------------------------------------------------------------
// A PLY encoder for arbitrary layouts, independent of the crate's writers.

#[derive(Clone, Copy, PartialEq)]
enum Enc {
    Ascii,
    Le,
    Be,
}

#[derive(Clone, Copy)]
enum P {
    /// A scalar: type, name.
    S(&'static str, &'static str),
    /// A list: count type, item type, name.
    L(&'static str, &'static str, &'static str),
}

#[derive(Clone)]
enum Val {
    S(f64),
    L(Vec<f64>),
}

struct El {
    name: &'static str,
    props: Vec<P>,
    records: Vec<Vec<Val>>,
}

fn put(out: &mut Vec<u8>, enc: Enc, ty: &str, v: f64) {
    macro_rules! b {
        ($t:ty) => {
            if enc == Enc::Le {
                out.extend_from_slice(&(v as $t).to_le_bytes())
            } else {
                out.extend_from_slice(&(v as $t).to_be_bytes())
            }
        };
    }
    if enc == Enc::Ascii {
        out.extend_from_slice(format!("{v} ").as_bytes());
        return;
    }
    match ty {
        "char" | "int8" => b!(i8),
        "uchar" | "uint8" => b!(u8),
        "short" | "int16" => b!(i16),
        "ushort" | "uint16" => b!(u16),
        "int" | "int32" => b!(i32),
        "uint" | "uint32" => b!(u32),
        "float" | "float32" => b!(f32),
        "double" | "float64" => b!(f64),
        _ => panic!("type {ty}"),
    }
}

fn ply_bytes(enc: Enc, elements: &[El]) -> Vec<u8> {
    let format = match enc {
        Enc::Ascii => "ascii",
        Enc::Le => "binary_little_endian",
        Enc::Be => "binary_big_endian",
    };
    let mut out = format!("ply\nformat {format} 1.0\ncomment test\nobj_info generated\n");
    for e in elements {
        out += &format!("element {} {}\n", e.name, e.records.len());
        for p in &e.props {
            out += &match p {
                P::S(t, n) => format!("property {t} {n}\n"),
                P::L(c, i, n) => format!("property list {c} {i} {n}\n"),
            };
        }
    }
    out += "end_header\n";
    let mut out = out.into_bytes();
    for e in elements {
        for r in &e.records {
            for (p, v) in e.props.iter().zip(r) {
                match (p, v) {
                    (P::S(t, _), Val::S(x)) => put(&mut out, enc, t, *x),
                    (P::L(c, i, _), Val::L(xs)) => {
                        put(&mut out, enc, c, xs.len() as f64);
                        for x in xs {
                            put(&mut out, enc, i, *x);
                        }
                    }
                    _ => panic!("value does not match property"),
                }
            }
            if enc == Enc::Ascii {
                out.push(b'\n');
            }
        }
    }
    out
}

fn vertex_element(mesh: &Mesh, props: &[P]) -> El {
    let records = mesh
        .positions
        .iter()
        .map(|p| {
            props
                .iter()
                .map(|q| match q {
                    P::S(_, "x") => Val::S(p[0] as f64),
                    P::S(_, "y") => Val::S(p[1] as f64),
                    P::S(_, "z") => Val::S(p[2] as f64),
                    P::S(..) => Val::S(7.0),
                    P::L(..) => Val::L(vec![1.0, 2.0]),
                })
                .collect()
        })
        .collect();
    El { name: "vertex", props: props.to_vec(), records }
}

fn face_element(polygons: &[Vec<u32>], props: &[P]) -> El {
    let records = polygons
        .iter()
        .map(|f| {
            props
                .iter()
                .map(|q| match q {
                    P::L(_, _, "vertex_indices" | "vertex_index") => {
                        Val::L(f.iter().map(|&v| v as f64).collect())
                    }
                    P::S(..) => Val::S(1.0),
                    P::L(..) => Val::L(vec![5.0]),
                })
                .collect()
        })
        .collect();
    El { name: "face", props: props.to_vec(), records }
}

fn polygons(mesh: &Mesh) -> Vec<Vec<u32>> {
    mesh.triangles.iter().map(|t| t.to_vec()).collect()
}

fn extra_element(name: &'static str, n: usize) -> El {
    let props = vec![P::S("ushort", "id"), P::L("uint", "short", "refs"), P::S("double", "w")];
    let records =
        (0..n).map(|i| vec![Val::S(i as f64), Val::L(vec![1.0; i % 4]), Val::S(0.5)]).collect();
    El { name, props, records }
}

const XYZ: [P; 3] = [P::S("float", "x"), P::S("float", "y"), P::S("float", "z")];
const FAST_FACE: P = P::L("uchar", "int", "vertex_indices");

// ---------------------------------------------------------------------------------------
// Round trips.

#[test]
fn round_trip_every_encoding() {
    let mesh = tube(12, 6);
    for (encoding, format) in [
        (MeshEncoding::PlyBinaryLittleEndian, Format::Ply),
        (MeshEncoding::PlyBinaryBigEndian, Format::Ply),
        (MeshEncoding::PlyAscii, Format::Ply),
        (MeshEncoding::Obj, Format::Obj),
        (MeshEncoding::Vtp, Format::Vtp),
    ] {
        let back = read_mesh_bytes(&encode(&mesh, encoding), format).unwrap();
        assert_eq!(back, mesh, "{encoding:?}");
    }
    for encoding in [MeshEncoding::StlBinary, MeshEncoding::StlAscii] {
        let back = read_mesh_bytes(&encode(&mesh, encoding), Format::Stl).unwrap();
        // Welding restores shared vertices: the tube's positions are all distinct, and
        // first-appearance numbering happens to match it.
        assert_eq!(back.positions.len(), mesh.positions.len(), "{encoding:?}");
        assert!(same_geometry(&back, &mesh), "{encoding:?}");
    }
}

#[test]
fn round_trip_through_files() {
    let dir = scratch("files");
    let mesh = tube(10, 4);
    for name in ["m.ply", "m.PLY", "m.stl", "m.obj", "m.vtp"] {
        let path = dir.join(name);
        write_mesh(&path, &mesh).unwrap();
        let back = read_mesh(&path).unwrap();
        assert!(same_geometry(&back, &mesh), "{name}");
    }
    // Big enough to be memory-mapped.
    let big = tube(100, 100);
    let path = dir.join("big.ply");
    write_mesh(&path, &big).unwrap();
    assert!(fs::metadata(&path).unwrap().len() > 64 * 1024);
    assert_eq!(read_mesh(&path).unwrap(), big);
    assert!(matches!(write_mesh(&dir.join("m.off"), &mesh), Err(IoError::UnknownFormat { .. })));
    assert!(matches!(read_mesh(&dir.join("missing.ply")), Err(IoError::Io { .. })));
    assert_eq!(leftovers(&dir), 0);
    fs::remove_dir_all(&dir).unwrap();
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Any valid mesh survives every encoding; the bulk fast path agrees with the general
    /// decoder on the same data laid out differently.
    #[test]
    fn random_meshes_round_trip(
        positions in prop::collection::vec(prop::array::uniform3(-1e6f32..1e6), 3..40),
        raw in prop::collection::vec(prop::array::uniform3(0u32..1000), 0..60),
    ) {
        let n = positions.len() as u32;
        let triangles: Vec<[u32; 3]> = raw.iter().map(|t| t.map(|v| v % n)).collect();
        let mesh = Mesh::new(positions, triangles).unwrap();
        for (encoding, format) in [
            (MeshEncoding::PlyBinaryLittleEndian, Format::Ply),
            (MeshEncoding::PlyBinaryBigEndian, Format::Ply),
            (MeshEncoding::PlyAscii, Format::Ply),
            (MeshEncoding::Obj, Format::Obj),
            (MeshEncoding::Vtp, Format::Vtp),
        ] {
            prop_assert_eq!(&read_mesh_bytes(&encode(&mesh, encoding), format).unwrap(), &mesh);
        }
        let general = ply_bytes(Enc::Le, &[
            vertex_element(&mesh, &[XYZ[0], XYZ[1], XYZ[2], P::S("uchar", "flag")]),
            face_element(&polygons(&mesh), &[P::L("uchar", "uint", "vertex_indices")]),
        ]);
        prop_assert_eq!(&read_mesh_bytes(&general, Format::Ply).unwrap(), &mesh);
        let stl = read_mesh_bytes(&encode(&mesh, MeshEncoding::StlBinary), Format::Stl).unwrap();
        prop_assert!(same_geometry(&stl, &mesh));
        // Welding by exact position: as many vertices as distinct positions in use.
        let mut used: Vec<[u32; 3]> = mesh.triangles.iter().flatten()
            .map(|&v| mesh.positions[v as usize].map(f32::to_bits)).collect();
        used.sort();
        used.dedup();
        prop_assert_eq!(stl.positions.len(), used.len());
    }
}

// ---------------------------------------------------------------------------------------
// PLY layouts.

#[test]
fn property_order_types_and_encodings() {
    let mesh = tube(8, 3);
    let orders = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];
    for enc in [Enc::Le, Enc::Be, Enc::Ascii] {
        for ty in ["float", "float32", "double", "float64"] {
            for order in orders {
                let axes = [P::S(ty, "x"), P::S(ty, "y"), P::S(ty, "z")];
                let props = vec![
                    P::S("uchar", "red"),
                    axes[order[0]],
                    P::L("uchar", "float", "texcoord"),
                    axes[order[1]],
                    P::S("double", "nx"),
                    axes[order[2]],
                    P::S("char", "tag"),
                ];
                let bytes = ply_bytes(
                    enc,
                    &[vertex_element(&mesh, &props), face_element(&polygons(&mesh), &[FAST_FACE])],
                );
                let back = read_mesh_bytes(&bytes, Format::Ply).unwrap();
                assert_eq!(back, mesh, "{ty} {order:?}");
            }
        }
    }
}

#[test]
fn count_and_index_types_and_extra_properties() {
    let mesh = tube(8, 3);
    let counts = ["char", "uchar", "short", "ushort", "int", "uint", "int8", "uint8", "int16"];
    let items = ["short", "ushort", "int", "uint", "int16", "uint16", "int32", "uint32"];
    for enc in [Enc::Le, Enc::Be, Enc::Ascii] {
        for count in counts {
            for item in items {
                for name in ["vertex_indices", "vertex_index"] {
                    let face = [
                        P::S("int", "material"),
                        P::L(count, item, name),
                        P::L("uchar", "float", "texcoord"),
                        P::S("uchar", "flags"),
                    ];
                    let bytes = ply_bytes(
                        enc,
                        &[vertex_element(&mesh, &XYZ), face_element(&polygons(&mesh), &face)],
                    );
                    let back = read_mesh_bytes(&bytes, Format::Ply).unwrap();
                    assert_eq!(back, mesh, "{count} {item} {name}");
                }
            }
        }
    }
}

#[test]
fn other_elements_before_between_and_after_are_skipped() {
    let mesh = tube(8, 3);
    for enc in [Enc::Le, Enc::Be, Enc::Ascii] {
        let fixed = El {
            name: "camera",
            props: vec![P::S("float", "fov"), P::S("int", "w")],
            records: vec![vec![Val::S(1.0), Val::S(640.0)]; 3],
        };
        let empty = El { name: "nothing", props: vec![], records: vec![] };
        let bytes = ply_bytes(
            enc,
            &[
                fixed,
                extra_element("material", 5),
                vertex_element(&mesh, &XYZ),
                extra_element("between", 7),
                empty,
                face_element(&polygons(&mesh), &[FAST_FACE]),
                extra_element("edge", 4),
            ],
        );
        assert_eq!(read_mesh_bytes(&bytes, Format::Ply).unwrap(), mesh);
        // Faces before vertices are legal too.
        let bytes = ply_bytes(
            enc,
            &[
                face_element(&polygons(&mesh), &[FAST_FACE]),
                extra_element("between", 3),
                vertex_element(&mesh, &XYZ),
            ],
        );
        assert_eq!(read_mesh_bytes(&bytes, Format::Ply).unwrap(), mesh);
    }
}

#[test]
fn polygons_are_fan_triangulated_also_amid_fast_triangles() {
    let positions: Vec<[f32; 3]> =
        (0..6).map(|i| [i as f32, (i * i) as f32, 0.0]).collect::<Vec<_>>();
    let mesh = Mesh::new(positions.clone(), vec![]).unwrap();
    let faces = vec![vec![0, 1, 2], vec![0, 1, 2, 3], vec![1, 2, 3], vec![0, 1, 2, 3, 4, 5]];
    let expected =
        vec![[0, 1, 2], [0, 1, 2], [0, 2, 3], [1, 2, 3], [0, 1, 2], [0, 2, 3], [0, 3, 4]];
    let expected = [expected, vec![[0, 4, 5]]].concat();
    for enc in [Enc::Le, Enc::Be, Enc::Ascii] {
        let bytes =
            ply_bytes(enc, &[vertex_element(&mesh, &XYZ), face_element(&faces, &[FAST_FACE])]);
        let back = read_mesh_bytes(&bytes, Format::Ply).unwrap();
        assert_eq!(back.positions, positions);
        assert_eq!(back.triangles, expected);
    }
}

#[test]
fn header_with_crlf_line_endings() {
    let mesh = tube(6, 2);
    let bytes = encode(&mesh, MeshEncoding::PlyBinaryLittleEndian);
    let end = find(&bytes, b"end_header\n") + b"end_header\n".len();
    let header = String::from_utf8(bytes[..end].to_vec()).unwrap().replace('\n', "\r\n");
    let crlf = [header.as_bytes(), &bytes[end..]].concat();
    assert_eq!(read_mesh_bytes(&crlf, Format::Ply).unwrap(), mesh);
    let ascii = String::from_utf8(encode(&mesh, MeshEncoding::PlyAscii)).unwrap();
    let ascii = ascii.replace('\n', "\r\n");
    assert_eq!(read_mesh_bytes(ascii.as_bytes(), Format::Ply).unwrap(), mesh);
}

#[test]
fn obj_face_syntaxes() {
    let obj = b"mtllib a.mtl\no thing\nv 0 0 0\nv 1 0 0 1\nv 1 1 0\nv 0 1 0\n\
vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n\n# comment\ng side\ns 1\nusemtl red\n\
f 1 2 3\nf 1/1 3/3 4/2\nf 1//1 2//1 3//1\nf 1/1/1 2/2/1 3/3/1\nf -4 -3 -2 -1\nf -4/1/1 -2//1 -1/2\n";
    let m = read_mesh_bytes(obj, Format::Obj).unwrap();
    assert_eq!(m.positions.len(), 4);
    assert_eq!(
        m.triangles,
        vec![[0, 1, 2], [0, 2, 3], [0, 1, 2], [0, 1, 2], [0, 1, 2], [0, 2, 3], [0, 2, 3]]
    );
}

// ---------------------------------------------------------------------------------------
// Errors.

fn find(haystack: &[u8], needle: &[u8]) -> usize {
    haystack.windows(needle.len()).position(|w| w == needle).unwrap()
}

fn data_start(ply: &[u8]) -> usize {
    find(ply, b"end_header\n") + b"end_header\n".len()
}

#[test]
fn truncated_binary_ply_at_every_byte() {
    let mesh = tube(5, 3);
    let general = ply_bytes(
        Enc::Be,
        &[
            extra_element("material", 3),
            vertex_element(&mesh, &[P::S("double", "z"), P::S("float", "x"), P::S("short", "y")]),
            face_element(&polygons(&mesh), &[P::L("ushort", "uint", "vertex_indices")]),
        ],
    );
    for bytes in [encode(&mesh, MeshEncoding::PlyBinaryLittleEndian), general] {
        let start = data_start(&bytes);
        assert!(read_mesh_bytes(&bytes, Format::Ply).is_ok());
        for cut in 0..bytes.len() {
            match read_mesh_bytes(&bytes[..cut], Format::Ply) {
                Err(IoError::Header { .. }) if cut < start => {}
                Err(IoError::Truncated { offset, .. }) if cut >= start => {
                    assert!(offset as usize <= cut && offset as usize >= start, "cut {cut}");
                }
                other => panic!("cut at {cut} (data starts at {start}): {other:?}"),
            }
        }
    }
}

#[test]
fn truncated_binary_stl_names_the_triangle() {
    let mesh = tube(5, 3);
    // Binary STL cut inside the triangle records says which triangle ran out.
    let stl = encode(&mesh, MeshEncoding::StlBinary);
    match read_mesh_bytes(&stl[..84 + 50 * 7 + 20], Format::Stl) {
        Err(IoError::Truncated { index: 7, offset: 434, .. }) => {}
        other => panic!("{other:?}"),
    }
}

#[test]
fn absurd_counts_fail_fast_without_allocating() {
    let binary = |format: &str, count: u64| {
        let mut b = format!(
            "ply\nformat {format} 1.0\nelement vertex {count}\nproperty float x\n\
property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n\
end_header\n"
        )
        .into_bytes();
        b.resize(200, 0);
        b
    };
    let (result, largest) = largest_allocation(|| {
        read_mesh_bytes(&binary("binary_little_endian", 4e9 as u64), Format::Ply)
    });
    // Binary data that stops early is truncation, reported at the first missing record.
    match &result {
        Err(IoError::Truncated { element, index: 1, offset: 190 }) if element == "vertex" => {}
        other => panic!("{other:?}"),
    }
    assert!(largest < 10_000, "allocated {largest} bytes");
    let (result, largest) = largest_allocation(|| {
        read_mesh_bytes(&binary("binary_big_endian", 5e9 as u64), Format::Ply)
    });
    assert!(matches!(result, Err(IoError::CountTooLarge { count: 5_000_000_000, .. })));
    assert!(largest < 10_000, "allocated {largest} bytes");
    let (result, largest) =
        largest_allocation(|| read_mesh_bytes(&binary("ascii", 4e9 as u64), Format::Ply));
    assert!(matches!(result, Err(IoError::CountTooLarge { count: 4_000_000_000, .. })));
    assert!(largest < 10_000, "allocated {largest} bytes");

    // Faces: 4e9 declared, two present.
    let mut faces = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n\
property float y\nproperty float z\nelement face 4000000000\n\
property list uchar int vertex_indices\nend_header\n"
        .to_vec();
    faces.extend_from_slice(&[0; 36]);
    let triangle: Vec<u8> = [3u8].into_iter().chain((0..3i32).flat_map(i32::to_le_bytes)).collect();
    faces.extend_from_slice(&triangle.repeat(2));
    let (result, largest) = largest_allocation(|| read_mesh_bytes(&faces, Format::Ply));
    assert!(matches!(result, Err(IoError::Truncated { index: 2, .. })), "{result:?}");
    assert!(largest < 10_000, "allocated {largest} bytes");

    // STL claiming 4e9 triangles in 200 bytes.
    let mut stl = vec![0u8; 200];
    stl[80..84].copy_from_slice(&4_000_000_000u32.to_le_bytes());
    let (result, largest) = largest_allocation(|| read_mesh_bytes(&stl, Format::Stl));
    assert!(matches!(result, Err(IoError::Truncated { index: 2, .. })), "{result:?}");
    assert!(largest < 10_000, "allocated {largest} bytes");

    // A list length of 4e9 inside an element that is only skipped.
    let mut list = b"ply\nformat binary_little_endian 1.0\nelement junk 1\n\
property list uint uchar stuff\nelement vertex 0\nproperty float x\nproperty float y\n\
property float z\nend_header\n"
        .to_vec();
    list.extend_from_slice(&4_000_000_000u32.to_le_bytes());
    let result = read_mesh_bytes(&list, Format::Ply);
    assert!(matches!(result, Err(IoError::Truncated { index: 0, .. })), "{result:?}");
}

#[test]
fn out_of_range_and_negative_indices_name_the_face() {
    let mesh = tube(6, 3);
    let mut faces = polygons(&mesh);
    let n = mesh.positions.len() as i64;
    faces[5] = vec![0, 1, n as u32];
    for enc in [Enc::Le, Enc::Be, Enc::Ascii] {
        for face in [FAST_FACE, P::L("uchar", "uint", "vertex_indices")] {
            let bytes =
                ply_bytes(enc, &[vertex_element(&mesh, &XYZ), face_element(&faces, &[face])]);
            match read_mesh_bytes(&bytes, Format::Ply) {
                Err(IoError::IndexOutOfRange { face: 5, vertex, vertex_count }) => {
                    assert_eq!((vertex, vertex_count), (n, n as u64));
                }
                other => panic!("{other:?}"),
            }
        }
    }
    let mut bytes = ply_bytes(
        Enc::Le,
        &[vertex_element(&mesh, &XYZ), face_element(&polygons(&mesh), &[FAST_FACE])],
    );
    let at = data_start(&bytes) + 12 * mesh.positions.len() + 13 * 3 + 5;
    bytes[at..at + 4].copy_from_slice(&(-2i32).to_le_bytes());
    assert!(matches!(
        read_mesh_bytes(&bytes, Format::Ply),
        Err(IoError::IndexOutOfRange { face: 3, vertex: -2, .. })
    ));
    let ascii = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n\
0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 -1 2\n";
    assert!(matches!(
        read_mesh_bytes(ascii, Format::Ply),
        Err(IoError::IndexOutOfRange { face: 1, vertex: -1, vertex_count: 3 })
    ));
}

#[test]
fn faces_with_fewer_than_three_vertices() {
    let mesh = tube(6, 3);
    let mut faces = polygons(&mesh);
    faces[2] = vec![0, 1];
    for enc in [Enc::Le, Enc::Be, Enc::Ascii] {
        let bytes =
            ply_bytes(enc, &[vertex_element(&mesh, &XYZ), face_element(&faces, &[FAST_FACE])]);
        assert!(matches!(
            read_mesh_bytes(&bytes, Format::Ply),
            Err(IoError::BadFace { face: 2, count: 2 })
        ));
    }
}

#[test]
fn non_finite_coordinates_name_the_vertex_or_triangle() {
    let mut mesh = tube(6, 3);
    mesh.positions[4][1] = f32::NAN;
    for encoding in [MeshEncoding::PlyBinaryLittleEndian, MeshEncoding::PlyAscii] {
        assert!(matches!(
            read_mesh_bytes(&encode(&mesh, encoding), Format::Ply),
            Err(IoError::NonFinite { element: "vertex", index: 4, .. })
        ));
    }
    assert!(matches!(
        read_mesh_bytes(&encode(&mesh, MeshEncoding::Obj), Format::Obj),
        Err(IoError::NonFinite { element: "vertex", index: 4, .. })
    ));
    let first = mesh.triangles.iter().position(|t| t.contains(&4)).unwrap() as u64;
    for encoding in [MeshEncoding::StlBinary, MeshEncoding::StlAscii] {
        match read_mesh_bytes(&encode(&mesh, encoding), Format::Stl) {
            Err(IoError::NonFinite { element: "triangle", index, .. }) => assert_eq!(index, first),
            other => panic!("{other:?}"),
        }
    }
    // Doubles beyond f32 range are not finite once narrowed.
    let tiny = Mesh::new(vec![[0.0; 3]; 3], vec![[0, 1, 2]]).unwrap();
    let mut el =
        vertex_element(&tiny, &[P::S("double", "x"), P::S("double", "y"), P::S("double", "z")]);
    el.records[2][0] = Val::S(1e300);
    let bytes = ply_bytes(Enc::Le, &[el]);
    assert!(matches!(
        read_mesh_bytes(&bytes, Format::Ply),
        Err(IoError::NonFinite { element: "vertex", index: 2, .. })
    ));
}

#[test]
fn wrong_magic_and_garbage() {
    assert!(matches!(
        read_mesh_bytes(b"PLY\nformat ascii 1.0\nend_header\n", Format::Ply),
        Err(IoError::Header { line: 1, .. })
    ));
    assert!(matches!(read_mesh_bytes(b"", Format::Ply), Err(IoError::Header { line: 1, .. })));
    assert!(matches!(read_mesh_bytes(b"", Format::Stl), Err(IoError::Truncated { .. })));
    assert_eq!(read_mesh_bytes(b"", Format::Obj).unwrap(), Mesh::default());
    // Deterministic pseudo-random bytes, also spliced after valid headers.
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut noise = |n: usize| -> Vec<u8> {
        (0..n)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                state as u8
            })
            .collect()
    };
    let mesh = tube(5, 3);
    let ply = encode(&mesh, MeshEncoding::PlyBinaryLittleEndian);
    let ascii = encode(&mesh, MeshEncoding::PlyAscii);
    for round in 0..200 {
        let junk = noise(1 + round * 7);
        for format in [Format::Ply, Format::Stl, Format::Obj] {
            let _ = read_mesh_bytes(&junk, format);
        }
        for valid in [&ply, &ascii] {
            let spliced = [&valid[..data_start(valid)], &junk[..]].concat();
            if let Ok(m) = read_mesh_bytes(&spliced, Format::Ply) {
                m.validate().unwrap();
            }
        }
        let mut stl = b"solid ".to_vec();
        stl.extend_from_slice(&junk);
        let _ = read_mesh_bytes(&stl, Format::Stl);
    }
}

// ---------------------------------------------------------------------------------------
// Centerline writers and atomic writes.

fn centerline() -> Centerline {
    let points: Vec<[f64; 3]> = (0..5).map(|i| [0.0, 0.0, i as f64 * 0.5]).collect();
    Centerline::new(points, vec![1.0, 1.1, 1.2, 1.1, 1.0], Method::Paper)
}

const INPUT: InputCounts = InputCounts { vertices: 120, triangles: 236, frame: None };

fn to_string(format: CenterlineFormat, cl: &Centerline) -> String {
    let mut out = Vec::new();
    write_centerline_to(&mut out, format, cl, &INPUT).unwrap();
    String::from_utf8(out).unwrap()
}

#[test]
fn centerline_csv() {
    let csv = to_string(CenterlineFormat::Csv, &centerline());
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "x,y,z,radius,arc_length,section_radius,tx,ty,tz,branch,parent,curvature,torsion,\
         section_area"
    );
    assert_eq!(lines.len(), 6);
    // A straight line: no curvature, no torsion.
    assert_eq!(lines[1], format!("0,0,0,1,0,1,0,0,1,0,-1,0,0,{}", std::f64::consts::PI));
    assert_eq!(lines[5], format!("0,0,2,1,2,1,0,0,1,0,-1,0,0,{}", std::f64::consts::PI));
}

#[test]
fn several_centerlines_are_branches_with_root_parents() {
    let (a, b) = (centerline(), centerline());
    let mut csv = Vec::new();
    let input = InputCounts::default();
    write_tree_to(
        &mut csv,
        CenterlineFormat::Csv,
        &CenterlineTree::roots(vec![a.clone(), b.clone()]),
        &input,
    )
    .unwrap();
    let csv = String::from_utf8(csv).unwrap();
    let column = |k: usize| -> Vec<String> {
        csv.lines().skip(1).map(|l| l.split(',').nth(k).unwrap().to_string()).collect()
    };
    assert_eq!(column(9), ["0", "0", "0", "0", "0", "1", "1", "1", "1", "1"]);
    assert!(column(10).iter().all(|p| p == "-1"));
    let mut ply = Vec::new();
    write_tree_to(
        &mut ply,
        CenterlineFormat::Ply,
        &CenterlineTree::roots(vec![a.clone(), b.clone()]),
        &input,
    )
    .unwrap();
    let ply = String::from_utf8(ply).unwrap();
    // Eight edges: four within each branch, none across.
    assert!(ply.contains("element vertex 10") && ply.contains("element edge 8"), "{ply}");
    assert!(!ply.lines().any(|l| l == "4 5"));
    let mut json = Vec::new();
    write_tree_to(&mut json, CenterlineFormat::Json, &CenterlineTree::roots(vec![a, b]), &input)
        .unwrap();
    let json: serde_json::Value = serde_json::from_slice(&json).unwrap();
    assert_eq!(json["branches"].as_array().unwrap().len(), 2);
    assert_eq!(json["branches"][1]["parent"], -1);
    assert_eq!(json["summary"]["branch_count"], 2);
    assert_eq!(json["summary"]["point_count"], 10);
}

#[test]
fn centerline_json_has_points_radii_and_summary() {
    let json: serde_json::Value =
        serde_json::from_str(&to_string(CenterlineFormat::Json, &centerline())).unwrap();
    assert_eq!(json["points"].as_array().unwrap().len(), 5);
    assert_eq!(json["points"][4], serde_json::json!([0.0, 0.0, 2.0]));
    assert_eq!(json["radii"][2], 1.2);
    let s = &json["summary"];
    assert_eq!(s["length"], 2.0);
    assert_eq!(s["point_count"], 5);
    assert_eq!(s["method"], "paper");
    assert_eq!(s["input"]["vertices"], 120);
    assert_eq!(s["input"]["triangles"], 236);
    // A straight branch: its length, no tortuosity, no curvature.
    let g = &s["branch_geometry"][0];
    assert_eq!((g["length"].as_f64(), g["tortuosity"].as_f64()), (Some(2.0), Some(0.0)));
    assert_eq!(g["mean_curvature"].as_f64(), Some(0.0));
}

#[test]
fn centerline_ply_reads_back_as_points_with_edges() {
    let ply = to_string(CenterlineFormat::Ply, &centerline());
    assert!(ply.contains("property int branch\nelement edge 4\n"), "{ply}");
    assert!(ply.ends_with("2 3\n3 4\n"));
    let m = read_mesh_bytes(ply.as_bytes(), Format::Ply).unwrap();
    assert_eq!(m.positions.len(), 5);
    assert_eq!(m.positions[4], [0.0, 0.0, 2.0]);
    assert!(m.triangles.is_empty());
    let empty = to_string(CenterlineFormat::Ply, &Centerline::new(vec![], vec![], Method::Paper));
    assert!(empty.contains("element vertex 0\n") && empty.contains("element edge 0\n"));
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lumen-io-test-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// Temporary files left behind in `dir`.
fn leftovers(dir: &Path) -> usize {
    fs::read_dir(dir)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().file_name().to_string_lossy().contains(".tmp-"))
        .count()
}

#[test]
fn centerline_files_are_written_atomically() {
    let dir = scratch("centerline");
    let cl = centerline();
    for name in ["c.csv", "c.JSON", "c.ply"] {
        write_centerline(&dir.join(name), &cl, &INPUT).unwrap();
    }
    assert!(fs::read_to_string(dir.join("c.csv")).unwrap().starts_with("x,y,z,radius"));
    assert_eq!(leftovers(&dir), 0);

    // A writer that fails keeps the old file and cleans up.
    let broken = Centerline { radii: vec![1.0], ..cl.clone() };
    let target = dir.join("c.csv");
    let before = fs::read(&target).unwrap();
    assert!(matches!(write_centerline(&target, &broken, &INPUT), Err(IoError::Io { .. })));
    assert_eq!(fs::read(&target).unwrap(), before);
    assert_eq!(leftovers(&dir), 0);

    let missing = dir.join("no/such/dir/c.csv");
    assert!(matches!(write_centerline(&missing, &cl, &INPUT), Err(IoError::Io { .. })));
    assert!(matches!(
        write_centerline(&dir.join("c.txt"), &cl, &INPUT),
        Err(IoError::UnknownFormat { .. })
    ));
    assert_eq!(leftovers(&dir), 0);
    fs::remove_dir_all(&dir).unwrap();
}

// ---------------------------------------------------------------------------------------
// Throughput (run with `cargo test --release -p lumen-io -- --ignored --nocapture`).

#[test]
#[ignore = "timing; run in release"]
fn ply_load_throughput() {
    let dir = scratch("throughput");
    let mesh = tube(740, 740); // ~548k vertices, ~1.09M triangles: ~20.8 MB of binary PLY
    let path = dir.join("tube.ply");
    write_mesh(&path, &mesh).unwrap();
    let size = fs::metadata(&path).unwrap().len() as f64;
    let time = |f: &dyn Fn()| {
        (0..10)
            .map(|_| {
                let t = std::time::Instant::now();
                f();
                t.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min)
    };
    let load =
        time(&|| assert_eq!(read_mesh(&path).unwrap().triangles.len(), mesh.triangles.len()));
    let bytes = fs::read(&path).unwrap();
    let decode = time(&|| {
        read_mesh_bytes(&bytes, Format::Ply).unwrap();
    });
    let write = time(&|| write_mesh(&path, &mesh).unwrap());
    let mb = size / 1e6;
    println!(
        "binary PLY {mb:.1} MB: read_mesh {:.0} MB/s ({:.1} ms), decode from memory {:.0} MB/s, \
write_mesh {:.0} MB/s",
        mb / load,
        load * 1e3,
        mb / decode,
        mb / write
    );
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn truncated_text_and_stl_give_the_documented_kinds() {
    let mesh = tube(5, 3);
    let full = mesh.triangles.len();
    let cases = [
        (encode(&mesh, MeshEncoding::PlyAscii), Format::Ply),
        (encode(&mesh, MeshEncoding::Obj), Format::Obj),
        (encode(&mesh, MeshEncoding::StlBinary), Format::Stl),
        (encode(&mesh, MeshEncoding::StlAscii), Format::Stl),
    ];
    for (bytes, format) in cases {
        let mut kinds = std::collections::BTreeMap::new();
        for cut in 0..bytes.len() {
            let kind = match read_mesh_bytes(&bytes[..cut], format) {
                // Only a format without counts (OBJ, ASCII STL) can end early and still be a
                // mesh, a prefix of the whole; ASCII PLY only when the cut is in its last line
                // (a number cut short there reads as the shorter number).
                Ok(m) => {
                    let countless = matches!(format, Format::Obj) || bytes.starts_with(b"solid");
                    let last_line = !bytes[cut..bytes.len() - 1].contains(&b'\n');
                    assert!(countless || last_line, "{format:?} cut at {cut}");
                    assert!(m.triangles.len() <= full && (countless || m.triangles.len() == full));
                    "mesh"
                }
                Err(IoError::Truncated { .. }) => "truncated",
                Err(IoError::Header { .. }) => "header",
                Err(IoError::CountTooLarge { .. }) => "count too large",
                Err(IoError::Parse { .. }) => "parse",
                Err(IoError::BadFace { .. }) => "bad face",
                Err(IoError::IndexOutOfRange { .. }) => "index",
                Err(e) => panic!("{format:?} cut at {cut}: {e}"),
            };
            *kinds.entry(kind).or_insert(0) += 1;
        }
        // Every cut of a binary file is an error; of a text one, most are.
        let meshes = kinds.get("mesh").copied().unwrap_or(0);
        let binary = matches!(format, Format::Stl) && !bytes.starts_with(b"solid");
        assert!(
            if binary { meshes == 0 } else { meshes * 2 < bytes.len() },
            "{format:?}: {kinds:?}"
        );
    }
}

#[test]
fn centerline_swc_and_obj_hold_every_branch() {
    let (a, b) = (centerline(), centerline());
    let input = InputCounts::default();
    let mut swc = Vec::new();
    write_tree_to(
        &mut swc,
        CenterlineFormat::Swc,
        &CenterlineTree::roots(vec![a.clone(), b.clone()]),
        &input,
    )
    .unwrap();
    let rows: Vec<Vec<f64>> = String::from_utf8(swc)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split(' ').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 10);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r[0], (i + 1) as f64);
        // A root at each branch's first point, else the point before.
        let parent = if i % 5 == 0 { -1.0 } else { i as f64 };
        assert_eq!(r[6], parent, "row {i}");
        assert_eq!(r[5], a.radii[i % 5]);
    }
    let mut obj = Vec::new();
    write_tree_to(&mut obj, CenterlineFormat::Obj, &CenterlineTree::roots(vec![a, b]), &input)
        .unwrap();
    let text = String::from_utf8(obj).unwrap();
    assert_eq!(text.lines().filter(|l| l.starts_with("v ")).count(), 10);
    let lines: Vec<&str> = text.lines().filter(|l| l.starts_with("l ")).collect();
    assert_eq!(lines, ["l 1 2 3 4 5", "l 6 7 8 9 10"]);
    // lumen's own OBJ reader takes the points back (and no faces).
    let m = read_mesh_bytes(text.as_bytes(), Format::Obj).unwrap();
    assert_eq!((m.positions.len(), m.triangles.len()), (10, 0));
}

#[test]
fn gzipped_files_read_as_their_contents_and_bombs_are_refused() {
    use std::io::Write as _;
    let gzip = |bytes: &[u8]| {
        let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
        e.write_all(bytes).unwrap();
        e.finish().unwrap()
    };
    let mesh = tube(5, 3);
    for (name, encoding) in
        [("m.ply.gz", MeshEncoding::PlyAscii), ("m.stl.gz", MeshEncoding::StlBinary)]
    {
        let path = scratch("gzip").join(name);
        std::fs::write(&path, gzip(&encode(&mesh, encoding))).unwrap();
        let plain = read_mesh_bytes(&encode(&mesh, encoding), Format::from_path(&path).unwrap());
        assert_eq!(read_mesh(&path).unwrap(), plain.unwrap(), "{name}");
    }
    // Ten megabytes of zeros inflate a thousandfold.
    let bomb = scratch("gzip-bomb").join("bomb.obj.gz");
    std::fs::write(&bomb, gzip(&vec![0u8; 10 << 20])).unwrap();
    match read_mesh(&bomb) {
        Err(IoError::Inflated { limit, .. }) => assert!(limit < 2 << 20),
        other => panic!("{other:?}"),
    }
    // Not gzip at all.
    let fake = scratch("gzip-fake").join("fake.ply.gz");
    std::fs::write(&fake, b"ply\nformat ascii 1.0\n").unwrap();
    assert!(matches!(read_mesh(&fake), Err(IoError::Io { .. })));
}

/// A parent and a child meeting at the parent's last point.
fn small_tree() -> CenterlineTree {
    let parent = centerline();
    let child: Vec<[f64; 3]> =
        (0..4).map(|i| [i as f64 * 0.4, 0.0, 2.0 + i as f64 * 0.3]).collect();
    let child = Centerline::new(child, vec![0.8, 0.7, 0.7, 0.6], Method::Planar);
    CenterlineTree {
        branches: vec![parent, child],
        parents: vec![None, Some(0)],
        junctions: vec![lumen_centerline::Junction {
            point: [0.0, 0.0, 2.0],
            parent: 0,
            children: vec![1],
        }],
        cycles_cut: 0,
        open_ends: vec![false, true],
    }
}

#[test]
fn vtp_centerline_reads_back_as_vtk_polydata() {
    let tree = small_tree();
    let mut out = Vec::new();
    write_tree_to(&mut out, CenterlineFormat::Vtp, &tree, &INPUT).unwrap();
    let text = String::from_utf8(out.clone()).unwrap();
    assert!(text.starts_with("<?xml") && text.contains("<VTKFile type=\"PolyData\""));
    for name in ["CenterlineIds", "ParentIds", "Length", "Tortuosity"] {
        assert!(text.contains(&format!("Name=\"{name}\"")), "{name}");
    }
    let data = lumen_io::read_polydata_bytes(&out, Format::Vtp).unwrap();
    let points: Vec<[f64; 3]> = tree.branches.iter().flat_map(|b| b.points.clone()).collect();
    assert_eq!(data.points, points);
    let lines: Vec<Vec<u32>> = data.lines.iter().map(|l| l.to_vec()).collect();
    assert_eq!(lines, [vec![0, 1, 2, 3, 4], vec![5, 6, 7, 8]]);
    let radii: Vec<f64> = tree.branches.iter().flat_map(|b| b.radii.clone()).collect();
    assert_eq!(data.point_array("MaximumInscribedSphereRadius").unwrap().values, radii);
    let abscissas: Vec<f64> = tree.branches.iter().flat_map(|b| b.arc_length.clone()).collect();
    assert_eq!(data.point_array("Abscissas").unwrap().values, abscissas);
    let tangent = data.point_array("FrenetTangent").unwrap();
    assert_eq!((tangent.components, tangent.values.len()), (3, 27));
    // The parent is straight; the child is too, so neither bends.
    assert!(data.point_array("Curvature").unwrap().values.iter().all(|k| k.abs() < 1e-9));
}

#[test]
fn markups_have_a_curve_per_branch_with_radii() {
    assert_eq!(
        CenterlineFormat::from_path(std::path::Path::new("a/cl.MRK.json")),
        Some(CenterlineFormat::Markups)
    );
    let mut out = Vec::new();
    write_tree_to(&mut out, CenterlineFormat::Markups, &small_tree(), &INPUT).unwrap();
    let json: serde_json::Value = serde_json::from_slice(&out).unwrap();
    let curves = json["markups"].as_array().unwrap();
    assert_eq!(curves.len(), 2);
    assert_eq!(curves[1]["type"], "Curve");
    assert_eq!(curves[1]["controlPoints"].as_array().unwrap().len(), 4);
    assert_eq!(curves[1]["controlPoints"][0]["position"], serde_json::json!([0.0, 0.0, 2.0]));
    assert_eq!(curves[1]["measurements"][0]["name"], "Radius");
    assert_eq!(curves[1]["measurements"][0]["controlPointValues"][3], 0.6);
}

#[test]
fn a_mesh_written_in_a_frame_says_so_and_reads_back_the_same() {
    let dir = scratch("frames");
    let mesh = tube(10, 4);
    for name in ["m.ply", "m.stl", "m.obj", "m.vtp"] {
        let path = dir.join(name);
        lumen_io::write_mesh_in_frame(&path, &mesh, Some("RAS")).unwrap();
        assert_eq!(lumen_io::declared_frame(&path), Some("RAS"), "{name}");
        assert!(same_geometry(&read_mesh(&path).unwrap(), &mesh), "{name}");
        lumen_io::write_mesh_in_frame(&path, &mesh, Some("LPS")).unwrap();
        assert_eq!(lumen_io::declared_frame(&path), Some("LPS"), "{name}");
        write_mesh(&path, &mesh).unwrap();
        assert_eq!(lumen_io::declared_frame(&path), None, "{name}");
    }
    // Slicer's ASCII STL and OBJ headers.
    fs::write(dir.join("s.stl"), "solid SPACE=LPS\nendsolid\n").unwrap();
    assert_eq!(lumen_io::declared_frame(&dir.join("s.stl")), Some("LPS"));
    fs::write(dir.join("s.obj"), "# a model\n# SPACE=RAS\nv 0 0 0\n# SPACE=LPS\n").unwrap();
    assert_eq!(lumen_io::declared_frame(&dir.join("s.obj")), Some("RAS"));
    fs::remove_dir_all(&dir).unwrap();
}
