//! Reading and writing volumes: every format, type and byte order round trips; geometry
//! survives each format to its precision; files laid out as nibabel, pynrrd and SimpleITK
//! wrote them read to the numbers those libraries gave; the real VMTK aorta level set.

mod common;

use std::path::Path;

use common::files::{gzip, sample, zlib, Nifti, SCALARS};
use common::scratch;
use lumen_io::FileBytes;
use lumen_volume::{
    read_volume, read_volume_bytes, write_volume, Endian, Frame, ReadOptions, ScalarType, Segment,
    Volume, VolumeError, VolumeFormat, VoxelData,
};

const DIMS: [usize; 3] = [3, 4, 5];

/// 30 degrees about z, spacing 0.7 / 0.9 / 1.3, an origin.
fn oblique() -> [[f64; 4]; 3] {
    let (s, c) = 30f64.to_radians().sin_cos();
    [[c * 0.7, -s * 0.9, 0.0, -10.5], [s * 0.7, c * 0.9, 0.0, 20.25], [0.0, 0.0, 1.3, 3.0]]
}

/// A volume of DIMS holding [`sample`] values, and those values.
fn volume(
    scalar: ScalarType,
    endian: Endian,
    frame: Frame,
    m: [[f64; 4]; 3],
) -> (Volume, Vec<f64>) {
    let n = DIMS.iter().product();
    let (bytes, values) = sample(scalar, endian, n);
    let data = VoxelData::new(FileBytes::Owned(bytes), 0, scalar, endian, 1, n);
    (Volume { dims: DIMS, index_to_world: m, frame, data, segments: Vec::new() }, values)
}

fn values(v: &Volume, component: usize) -> Vec<f64> {
    let mut out = vec![0.0; v.voxel_count()];
    v.data.decode(component, 0, &mut out);
    out
}

fn max_diff(a: &[[f64; 4]; 3], b: &[[f64; 4]; 3]) -> f64 {
    a.iter().flatten().zip(b.iter().flatten()).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

fn point_diff(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max)
}

/// `m` in the other frame: rows x and y negated.
fn flipped(m: [[f64; 4]; 3]) -> [[f64; 4]; 3] {
    let mut m = m;
    for row in &mut m[..2] {
        row.iter_mut().for_each(|v| *v = -*v);
    }
    m
}

fn options() -> ReadOptions {
    ReadOptions::default()
}

#[test]
fn every_format_round_trips_every_type_in_both_byte_orders() {
    let dir = scratch("round-trip");
    for ext in ["nii", "nii.gz", "nrrd", "mha"] {
        for scalar in SCALARS {
            for endian in [Endian::Little, Endian::Big] {
                let (v, expected) = volume(scalar, endian, Frame::Lps, oblique());
                let path = dir.join(format!("v-{scalar:?}-{endian:?}.{ext}"));
                write_volume(&path, &v).unwrap();
                let r = read_volume(&path, &options()).unwrap_or_else(|e| panic!("{ext}: {e:?}"));
                let what = format!("{ext} {scalar:?} {endian:?}");
                assert_eq!(r.dims, DIMS, "{what}");
                assert_eq!(r.data.scalar(), scalar, "{what}");
                if scalar.size() > 1 {
                    assert_eq!(r.data.endian(), endian, "{what}");
                }
                assert_eq!(r.data.raw(), v.data.raw(), "{what}");
                assert_eq!(values(&r, 0), expected, "{what}");
                let frame = if ext.starts_with("nii") { Frame::Ras } else { Frame::Lps };
                assert_eq!(r.frame, frame, "{what}");
            }
        }
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn oblique_geometry_survives_nrrd_and_metaimage_exactly() {
    let dir = scratch("geometry-text");
    for frame in [Frame::Ras, Frame::Lps] {
        for ext in ["nrrd", "mha"] {
            let (v, _) = volume(ScalarType::I16, Endian::Little, frame, oblique());
            let path = dir.join(format!("g-{}.{ext}", frame.name()));
            write_volume(&path, &v).unwrap();
            let r = read_volume(&path, &options()).unwrap().into_frame(frame);
            // Shortest round-trip decimals: nothing is lost.
            assert!(
                max_diff(&r.index_to_world, &oblique()) < 1e-9,
                "{ext} {frame:?}: {:?}",
                r.index_to_world
            );
        }
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn oblique_geometry_survives_nifti_to_float_precision() {
    let dir = scratch("geometry-nifti");
    // Right- and left-handed (qfac 1 and -1), given in either frame.
    let mut left = oblique();
    (0..3).for_each(|r| left[r][2] = -left[r][2]);
    for (m, qfac) in [(oblique(), 1.0f32), (left, -1.0)] {
        for frame in [Frame::Ras, Frame::Lps] {
            let given = if frame == Frame::Ras { m } else { flipped(m) };
            let (v, _) = volume(ScalarType::F32, Endian::Big, frame, given);
            let path = dir.join("g.nii");
            write_volume(&path, &v).unwrap();
            let r = read_volume(&path, &options()).unwrap();
            assert_eq!(r.frame, Frame::Ras);
            // NIfTI-1 stores f32: the sform reads back as exactly the rounded matrix.
            let rounded = m.map(|row| row.map(|x| x as f32 as f64));
            assert!(max_diff(&r.index_to_world, &rounded) < 1e-12, "{:?}", r.index_to_world);
            assert!(max_diff(&r.index_to_world, &m) < 2e-6);
            // The qform written beside it says the same, with its qfac.
            let mut bytes = std::fs::read(&path).unwrap();
            assert_eq!(f32::from_be_bytes(bytes[76..80].try_into().unwrap()), qfac);
            bytes[254..256].copy_from_slice(&[0, 0]); // sform_code 0: the qform is used
            let q = read_volume_bytes(&bytes, VolumeFormat::Nifti, &options()).unwrap();
            assert!(max_diff(&q.index_to_world, &m) < 1e-5, "{:?}", q.index_to_world);
        }
    }
    std::fs::remove_dir_all(dir).unwrap();
}

/// The qform of [`oblique`] (30 degrees about z: quaternion (0, 0, sin 15 degrees)).
fn qform_header(two: bool, qfac: f64) -> Nifti {
    let mut h = Nifti::new([3, 4, 5], 2);
    if two {
        h = h.two();
    }
    h.qform_code = 1;
    h.quatern = [0.0, 0.0, 15f64.to_radians().sin()];
    h.qoffset = [-10.5, 20.25, 3.0];
    h.pixdim[..4].copy_from_slice(&[qfac, 0.7, 0.9, 1.3]);
    h
}

#[test]
fn nifti_qform_only_headers_built_by_hand() {
    let data = [7u8; 60];
    for qfac in [1.0, -1.0] {
        let mut expected = oblique();
        (0..3).for_each(|r| expected[r][2] *= qfac);
        // NIfTI-2 holds f64: the matrix to 1e-9.
        let bytes = qform_header(true, qfac).file(&data);
        let v = read_volume_bytes(&bytes, VolumeFormat::Nifti, &options()).unwrap();
        assert!(max_diff(&v.index_to_world, &expected) < 1e-9, "{:?}", v.index_to_world);
        assert_eq!(v.frame, Frame::Ras);
        // NIfTI-1 holds f32.
        let bytes = qform_header(false, qfac).file(&data);
        let v = read_volume_bytes(&bytes, VolumeFormat::Nifti, &options()).unwrap();
        assert!(max_diff(&v.index_to_world, &expected) < 1e-6);
    }
    // A negative pixdim is its absolute value (ITK's and nibabel's reading); qfac flips.
    let mut h = qform_header(true, 1.0);
    h.pixdim[1] = -0.7;
    h.pixdim[3] = -1.3;
    let v = read_volume_bytes(&h.file(&data), VolumeFormat::Nifti, &options()).unwrap();
    assert!(max_diff(&v.index_to_world, &oblique()) < 1e-9);
}

#[test]
fn nifti_pixdim_only_is_the_standards_method_1() {
    // nibabel 5.5.0 reads this file (no qform, no sform) with its Analyze-style fallback,
    // diag(-0.7, 0.9, 1.3) centred on the grid; the NIfTI standard's method 1, followed
    // here, is diag(pixdim) from the origin.
    let mut h = Nifti::new([3, 4, 5], 512).two();
    h.pixdim[..4].copy_from_slice(&[1.0, 0.7, -0.9, 1.3]);
    let (data, expected) = sample(ScalarType::U16, Endian::Little, 60);
    let v = read_volume_bytes(&h.file(&data), VolumeFormat::Nifti, &options()).unwrap();
    let diag = [[0.7, 0.0, 0.0, 0.0], [0.0, 0.9, 0.0, 0.0], [0.0, 0.0, 1.3, 0.0]];
    assert!(max_diff(&v.index_to_world, &diag) < 1e-12, "{:?}", v.index_to_world);
    assert_eq!(values(&v, 0), expected);
}

#[test]
fn nifti_sform_comes_before_qform_and_qform_before_pixdim() {
    let data = [0u8; 60];
    let mut h = qform_header(false, 1.0);
    h.sform_code = 2;
    h.srow = [[2.0, 0.0, 0.0, 1.0], [0.0, 3.0, 0.0, 2.0], [0.0, 0.0, 4.0, 3.0]];
    let v = read_volume_bytes(&h.file(&data), VolumeFormat::Nifti, &options()).unwrap();
    assert_eq!(v.index_to_world, h.srow);
    h.sform_code = 0;
    let v = read_volume_bytes(&h.file(&data), VolumeFormat::Nifti, &options()).unwrap();
    assert!(max_diff(&v.index_to_world, &oblique()) < 1e-6);
    h.qform_code = 0;
    let v = read_volume_bytes(&h.file(&data), VolumeFormat::Nifti, &options()).unwrap();
    assert_eq!(v.index_to_world[2], [0.0, 0.0, 1.3f32 as f64, 0.0]);
}

#[test]
fn nifti_two_big_endian_with_extensions_before_the_data() {
    let mut h = Nifti::new([3, 4, 5], 64).two();
    h.big = true;
    h.vox_offset = 1024.0;
    let (data, expected) = sample(ScalarType::F64, Endian::Big, 60);
    let bytes = h.file(&data);
    let v = read_volume_bytes(&bytes, VolumeFormat::Nifti, &options()).unwrap();
    assert_eq!((v.data.scalar(), v.data.endian()), (ScalarType::F64, Endian::Big));
    assert_eq!(values(&v, 0), expected);
    let v = read_volume_bytes(&gzip(&bytes), VolumeFormat::Nifti, &options()).unwrap();
    assert_eq!(values(&v, 0), expected);
}

#[test]
fn nifti_scaling_applies_only_when_it_changes_values() {
    // nibabel 5.5.0 stored these int16 values of a float image with scl_slope 0.008173494
    // and scl_inter 25.872095 (both f32) and read them back as these floats.
    let raw: [i16; 4] = [-976, -6576, -3186, -11036];
    let nibabel =
        [17.89476528763771, -27.876799255609512, -0.16865571960806847, -64.33058101683855];
    let mut h = Nifti::new([4, 1, 1], 4);
    h.scl_slope = 0.008173493668437004;
    h.scl_inter = 25.872095108032227;
    let data: Vec<u8> = raw.iter().flat_map(|v| v.to_le_bytes()).collect();
    let v = read_volume_bytes(&h.file(&data), VolumeFormat::Nifti, &options()).unwrap();
    let got = values(&v, 0);
    for (g, n) in got.iter().zip(nibabel) {
        assert!((g - n).abs() < 1e-9, "{got:?}");
    }
    for (slope, inter) in [(1.0, 0.0), (0.0, 5.0), (f64::NAN, 0.0)] {
        h.scl_slope = slope;
        h.scl_inter = inter;
        let v = read_volume_bytes(&h.file(&data), VolumeFormat::Nifti, &options()).unwrap();
        assert_eq!(v.data.scaling(), None, "{slope} {inter}");
        assert_eq!(values(&v, 0), raw.map(f64::from));
    }
    // Written back, the scaling goes with it.
    h.scl_slope = 2.0;
    h.scl_inter = -1.0;
    let v = read_volume_bytes(&h.file(&data), VolumeFormat::Nifti, &options()).unwrap();
    let dir = scratch("scaling");
    for ext in ["nii", "nrrd", "mha"] {
        let path = dir.join(format!("s.{ext}"));
        write_volume(&path, &v).unwrap();
        let r = read_volume(&path, &options()).unwrap();
        assert_eq!(values(&r, 0), raw.map(|x| f64::from(x) * 2.0 - 1.0), "{ext}");
    }
    std::fs::remove_dir_all(dir).unwrap();
}

/// Voxels at which the cross-checks compared positions.
const PROBE: [[f64; 3]; 4] = [[0.0, 0.0, 0.0], [1.0, 2.0, 3.0], [4.0, 3.0, 2.0], [4.0, 5.0, 6.0]];

fn assert_points(v: &Volume, expected: &[[f64; 3]], tol: f64, who: &str) {
    for (ijk, e) in PROBE.iter().zip(expected) {
        let w = v.world(*ijk);
        assert!(point_diff(w, *e) < tol, "{who}: voxel {ijk:?} at {w:?}, expected {e:?}");
    }
}

#[test]
fn nibabel_qform_with_negative_qfac() {
    // nibabel 5.5.0 set_qform of the oblique affine with its k axis flipped: pixdim[0] -1,
    // quatern (0, 0, 0.25881904) as f32, sform_code 0; its affine at PROBE (RAS):
    let nibabel = [
        [-10.5, 20.25, 3.0],
        [-10.79378219803791, 22.158845680448092, -0.8999998569488525],
        [-9.425128863587306, 23.988268501170023, 0.40000009536743164],
        [-10.32512883501304, 25.54711418941896, -4.799999713897705],
    ];
    // SimpleITK 2.5.8 (LPS) places voxel (1, 2, 3) of the same file 2e-8 mm from nibabel.
    let sitk_lps_123 = [10.79378221656469, -22.15884565532053, -0.8999998569488525];
    let mut h = Nifti::new([5, 6, 7], 4);
    h.qform_code = 1;
    h.pixdim[..4].copy_from_slice(&[-1.0, 0.7, 0.9, 1.3]);
    h.quatern = [0.0, 0.0, 0.258819043636322];
    h.qoffset = [-10.5, 20.25, 3.0];
    let (data, expected) = sample(ScalarType::I16, Endian::Little, 210);
    let v = read_volume_bytes(&h.file(&data), VolumeFormat::Nifti, &options()).unwrap();
    assert_points(&v, &nibabel, 1e-9, "nibabel");
    assert_eq!(values(&v, 0), expected);
    let lps = v.into_frame(Frame::Lps);
    assert!(point_diff(lps.world(PROBE[1]), sitk_lps_123) < 1e-6);
}

#[test]
fn nibabel_oblique_sform_big_endian_gzipped() {
    // nibabel 5.5.0, Nifti1Header(endianness='>'), set_sform(oblique, code 1), qform_code 0,
    // pixdim left at 1: its affine at PROBE. SimpleITK 2.5.8 disagrees on this file (it
    // warns of "unexpected scales in sform", the sform's column lengths not being pixdim,
    // and does not use it); the standard, nibabel and lumen use the sform.
    let nibabel = [
        [-10.5, 20.25, 3.0],
        [-10.79378217458725, 22.158845752477646, 6.8999998569488525],
        [-9.425128757953644, 23.988268613815308, 5.599999904632568],
        [-10.325128734111786, 25.547114372253418, 10.799999713897705],
    ];
    let mut h = Nifti::new([5, 6, 7], 16);
    h.big = true;
    h.sform_code = 1;
    h.srow = oblique();
    let (data, expected) = sample(ScalarType::F32, Endian::Big, 210);
    let bytes = gzip(&h.file(&data));
    let v = read_volume_bytes(&bytes, VolumeFormat::Nifti, &options()).unwrap();
    assert_points(&v, &nibabel, 1e-9, "nibabel");
    assert_eq!(v.data.endian(), Endian::Big);
    assert_eq!(values(&v, 0), expected);
}

/// The 2 x 5 x 6 x 7 layers of the pynrrd cross-check: layer fastest.
fn two_layers() -> Vec<u8> {
    let mut seg = vec![0u8; 2 * 5 * 6 * 7];
    let at = |l: usize, i: usize, j: usize, k: usize| l + 2 * (i + 5 * (j + 6 * k));
    for k in 0..7 {
        for j in 0..6 {
            for i in 0..5 {
                if (1..4).contains(&i) && (1..4).contains(&j) && (1..4).contains(&k) {
                    seg[at(0, i, j, k)] = 1;
                }
                if (2..5).contains(&i) && (2..5).contains(&j) && (2..6).contains(&k) {
                    seg[at(1, i, j, k)] = 2;
                }
            }
        }
    }
    seg[at(0, 0, 0, 0)] = 3;
    seg
}

#[test]
fn pynrrd_segmentation_with_two_layers() {
    // The header as pynrrd 1.1.3 wrote it for a (2, 5, 6, 7) uint8 array.
    let header = "NRRD0005\n# This NRRD file was generated by pynrrd\n# on 2026-12-17 09:46:07(GMT).\n\
# Complete NRRD file format specification at:\n# http://teem.sourceforge.net/nrrd/format.html\n\
type: uint8\ndimension: 4\nspace: left-posterior-superior\nsizes: 2 5 6 7\n\
space directions: none (0.60621778264910708,0.34999999999999992,0) (-0.44999999999999996,0.77942286340599487,0) (0,0,1.3)\n\
kinds: list domain domain domain\nencoding: gzip\nspace origin: (-10.5,20.25,3)\n\
Segment0_Name:=artery\nSegment0_LabelValue:=1\nSegment0_Layer:=0\nSegment0_ID:=Segment_1\n\
Segment1_Name:=vein\nSegment1_LabelValue:=2\nSegment1_Layer:=1\nSegment1_ID:=Segment_2\n\
Segment2_Name:=plaque\nSegment2_LabelValue:=3\nSegment2_Layer:=0\n\n";
    let bytes = [header.as_bytes(), &gzip(&two_layers())].concat();
    let v = read_volume_bytes(&bytes, VolumeFormat::Nrrd, &options()).unwrap();
    assert_eq!((v.dims, v.data.components(), v.frame), ([5, 6, 7], 2, Frame::Lps));
    assert!(max_diff(&v.index_to_world, &oblique()) < 1e-15);
    let seg = |name: &str, label, layer| Segment { name: name.into(), label, layer };
    assert_eq!(v.segments, [seg("artery", 1, 0), seg("vein", 2, 1), seg("plaque", 3, 0)]);
    // pynrrd's data[layer][PROBE]: [3, 1, 0, 0] and [0, 0, 2, 0].
    let at = |ijk: [f64; 3]| ijk[0] as usize + 5 * (ijk[1] as usize + 6 * ijk[2] as usize);
    let (l0, l1) = (values(&v, 0), values(&v, 1));
    assert_eq!(PROBE.map(|p| l0[at(p)]), [3.0, 1.0, 0.0, 0.0]);
    assert_eq!(PROBE.map(|p| l1[at(p)]), [0.0, 0.0, 2.0, 0.0]);
}

/// SimpleITK 2.5.8's TransformIndexToPhysicalPoint (LPS) at PROBE of its oblique image:
/// spacing 0.7 / 0.9 / 1.3, origin (-10.5, 20.25, 3), direction Ry(30) Rz(30).
const SITK_OBLIQUE_LPS: [[f64; 3]; 4] = [
    [-10.5, 20.25, 3.0],
    [-8.804422863405994, 22.15884572681199, 6.5243901834347575],
    [-8.26913429510899, 23.988268590217984, 4.714230484541327],
    [-6.448557158514988, 25.547114317029973, 9.667562584220407],
];

#[test]
fn simpleitk_metaimage_with_a_transform_matrix() {
    let (data, expected) = sample(ScalarType::I16, Endian::Little, 210);
    let z = zlib(&data);
    // The header as SimpleITK 2.5.8 wrote it, but for the compressed size.
    let header = format!(
        "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n\
CompressedData = True\nCompressedDataSize = {}\n\
TransformMatrix = 0.75000000000000011 0.49999999999999994 -0.4330127018922193 -0.4330127018922193 \
0.86602540378443871 0.24999999999999994 0.49999999999999994 0 0.86602540378443871\n\
Offset = -10.5 20.25 3\nCenterOfRotation = 0 0 0\nAnatomicalOrientation = RAI\n\
ElementSpacing = 0.69999999999999996 0.90000000000000002 1.3\nDimSize = 5 6 7\n\
ElementType = MET_SHORT\nElementDataFile = LOCAL\n",
        z.len()
    );
    let bytes = [header.as_bytes(), &z].concat();
    let v = read_volume_bytes(&bytes, VolumeFormat::MetaImage, &options()).unwrap();
    assert_eq!(v.frame, Frame::Lps);
    assert_points(&v, &SITK_OBLIQUE_LPS, 1e-9, "SimpleITK");
    assert_eq!(values(&v, 0), expected);
    // Its NRRD of the same image says the same.
    let header = "NRRD0004\ntype: short\ndimension: 3\nspace: left-posterior-superior\nsizes: 5 6 7\n\
space directions: (0.52500000000000002,0.34999999999999992,-0.30310889132455349) \
(-0.38971143170299738,0.77942286340599487,0.22499999999999995) (0.64999999999999991,0,1.1258330249197703)\n\
kinds: domain domain domain\nendian: little\nencoding: gzip\nspace origin: (-10.5,20.25,3)\n\n";
    let bytes = [header.as_bytes(), &gzip(&data)].concat();
    let v = read_volume_bytes(&bytes, VolumeFormat::Nrrd, &options()).unwrap();
    assert_points(&v, &SITK_OBLIQUE_LPS, 1e-9, "SimpleITK NRRD");
}

#[test]
fn pynrrd_detached_header_with_gzip_data() {
    // SimpleITK 2.5.8 reading pynrrd 1.1.3's detached RAS header: LPS points at PROBE.
    let sitk_lps = [
        [10.5, -20.25, 3.0],
        [10.793782217350893, -22.15884572681199, 6.9],
        [9.42512886940357, -23.988268590217984, 5.6],
        [10.32512886940357, -25.547114317029973, 10.8],
    ];
    let header = "NRRD0005\n# This NRRD file was generated by pynrrd\n# on 2026-12-17 09:46:07(GMT).\n\
# Complete NRRD file format specification at:\n# http://teem.sourceforge.net/nrrd/format.html\n\
type: double\ndimension: 3\nspace: right-anterior-superior\nsizes: 5 6 7\n\
space directions: (0.60621778264910708,0.34999999999999992,0) (-0.44999999999999996,0.77942286340599487,0) (0,0,1.3)\n\
kinds: domain domain domain\nendian: big\nencoding: gzip\nspace origin: (-10.5,20.25,3)\n\
data file: detached.raw.gz\n";
    let dir = scratch("detached-nrrd");
    let (data, expected) = sample(ScalarType::F64, Endian::Big, 210);
    std::fs::write(dir.join("detached.nhdr"), header).unwrap();
    std::fs::write(dir.join("detached.raw.gz"), gzip(&data)).unwrap();
    let v = read_volume(&dir.join("detached.nhdr"), &options()).unwrap();
    assert_eq!(v.frame, Frame::Ras);
    assert_eq!(values(&v, 0), expected);
    assert_points(&v.into_frame(Frame::Lps), &sitk_lps, 1e-9, "SimpleITK");
    // From bytes alone the data file cannot be found.
    let e = read_volume_bytes(header.as_bytes(), VolumeFormat::Nrrd, &options()).unwrap_err();
    assert!(
        matches!(&e, VolumeError::DetachedData { line: 15, file, .. } if file == "detached.raw.gz"),
        "{e:?}"
    );
    // A missing data file is named, inside the header's name.
    std::fs::remove_file(dir.join("detached.raw.gz")).unwrap();
    let e = read_volume(&dir.join("detached.nhdr"), &options()).unwrap_err();
    let VolumeError::File { path, source } = &e else { panic!("{e:?}") };
    assert!(path.ends_with("detached.nhdr"));
    assert!(
        matches!(&**source, VolumeError::File { path, .. } if path.ends_with("detached.raw.gz"))
    );
    assert!(matches!(common::inner(&e), VolumeError::Io { .. }));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn ras_and_lps_files_place_a_voxel_at_the_same_point() {
    let dir = scratch("frames");
    let (v, _) = volume(ScalarType::U8, Endian::Little, Frame::Lps, oblique());
    let points: Vec<[f64; 3]> = PROBE.iter().map(|p| v.world(*p)).collect();
    for ext in ["nii.gz", "nrrd", "mha"] {
        let path = dir.join(format!("f.{ext}"));
        write_volume(&path, &v).unwrap();
        let r = read_volume(&path, &options()).unwrap();
        let expected = if ext == "nii.gz" { Frame::Ras } else { Frame::Lps };
        assert_eq!(r.frame, expected, "{ext}");
        let r = r.into_frame(Frame::Lps);
        assert_points(&r, &points, 2e-6, ext);
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn nrrd_type_spellings_encodings_and_spaces() {
    let voxels = 2 * 2 * 2;
    let fields = |extra: &str| {
        format!("NRRD0004\ndimension: 3\nsizes: 2 2 2\nspacings: 0.5 0.75 2\n{extra}")
    };
    for (names, scalar) in [
        (&["uchar", "unsigned char", "uint8", "uint8_t"][..], ScalarType::U8),
        (&["signed char", "int8", "int8_t"], ScalarType::I8),
        (
            &["short", "short int", "signed short", "signed short int", "int16", "int16_t"],
            ScalarType::I16,
        ),
        (
            &["ushort", "unsigned short", "unsigned short int", "uint16", "uint16_t"],
            ScalarType::U16,
        ),
        (&["int", "signed int", "int32", "int32_t"], ScalarType::I32),
        (&["uint", "unsigned int", "uint32", "uint32_t"], ScalarType::U32),
        (
            &["longlong", "long long", "long long int", "signed long long", "int64", "int64_t"],
            ScalarType::I64,
        ),
        (
            &["ulonglong", "unsigned long long", "unsigned long long int", "uint64", "uint64_t"],
            ScalarType::U64,
        ),
        (&["float"], ScalarType::F32),
        (&["double"], ScalarType::F64),
    ] {
        let (data, expected) = sample(scalar, Endian::Big, voxels);
        for name in names {
            let h = fields(&format!("type: {name}\nendian: big\nencoding: raw\n\n"));
            let v =
                read_volume_bytes(&[h.as_bytes(), &data].concat(), VolumeFormat::Nrrd, &options())
                    .unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(v.data.scalar(), scalar, "{name}");
            assert_eq!(values(&v, 0), expected, "{name}");
            assert_eq!(v.frame, Frame::Lps, "no space: LPS, as ITK assumes");
            assert_eq!(v.index_to_world[1][1], 0.75);
        }
    }
    // Text, with a line and a byte to skip; gz for gzip.
    let h = fields("type: short\nencoding: txt\nline skip: 1\nbyte skip: 2\n\n");
    let v = read_volume_bytes(
        format!("{h}junk\n# -1 2 3,4 5 6 7 8\n").as_bytes(),
        VolumeFormat::Nrrd,
        &options(),
    )
    .unwrap();
    assert_eq!(values(&v, 0), [-1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
    let h = fields("type: uint8\nencoding: gz\n\n");
    let v =
        read_volume_bytes(&[h.as_bytes(), &gzip(&[9; 8])].concat(), VolumeFormat::Nrrd, &options())
            .unwrap();
    assert_eq!(values(&v, 0), [9.0; 8]);
    // byte skip -1: the data is the file's last bytes.
    let h = fields("type: uint8\nencoding: raw\nbyte skip: -1\n\n");
    let v = read_volume_bytes(
        &[h.as_bytes(), b"trailing", &[1, 2, 3, 4, 5, 6, 7, 8]].concat(),
        VolumeFormat::Nrrd,
        &options(),
    )
    .unwrap();
    assert_eq!(values(&v, 0), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
    // Spaces: RAS and LPS as they are, LAS made RAS by negating x, 3D-right-handed as ITK.
    let directions = "space directions: (1,0,0) (0,2,0) (0,0,3)\nspace origin: (10,20,30)\n";
    for (space, frame, x) in [
        ("RAS", Frame::Ras, 1.0),
        ("right-anterior-superior", Frame::Ras, 1.0),
        ("left-posterior-superior", Frame::Lps, 1.0),
        ("LPS", Frame::Lps, 1.0),
        ("left-anterior-superior", Frame::Ras, -1.0),
        ("3D-right-handed", Frame::Lps, 1.0),
    ] {
        let h = format!("NRRD0004\ndimension: 3\nsizes: 2 2 2\ntype: uint8\nencoding: raw\nspace: {space}\n{directions}\n");
        let v =
            read_volume_bytes(&[h.as_bytes(), &[0; 8]].concat(), VolumeFormat::Nrrd, &options())
                .unwrap();
        assert_eq!(v.frame, frame, "{space}");
        assert_eq!(v.index_to_world[0], [x, 0.0, 0.0, 10.0 * x], "{space}");
        assert_eq!(v.index_to_world[2], [0.0, 0.0, 3.0, 30.0], "{space}");
    }
}

#[test]
fn nrrd_detached_raw_data_and_written_segments() {
    let dir = scratch("nhdr-raw");
    let h = "NRRD0004\ntype: int16\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\ndatafile: sub/d.raw\nbyteskip: 3\n";
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let (data, expected) = sample(ScalarType::I16, Endian::Little, 8);
    std::fs::write(dir.join("a.nhdr"), h).unwrap();
    std::fs::write(dir.join("sub/d.raw"), [&b"xyz"[..], &data].concat()).unwrap();
    let v = read_volume(&dir.join("a.nhdr"), &options()).unwrap();
    assert_eq!(values(&v, 0), expected);
    // Segments go out as Slicer's pairs and come back.
    let mut v = v;
    v.segments = vec![Segment { name: "left\\right\nkidney".into(), label: 7, layer: 0 }];
    write_volume(&dir.join("s.seg.nrrd"), &v).unwrap();
    let r = read_volume(&dir.join("s.seg.nrrd"), &options()).unwrap();
    assert_eq!(r.segments, v.segments);
    assert_eq!(values(&r, 0), expected);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn metaimage_synonyms_text_data_and_detached_files() {
    let dir = scratch("mhd");
    // MET_LONG is 4 bytes in MetaIO whatever the platform; ElementByteOrderMSB, Origin and
    // Orientation are synonyms; the data file is relative to the header.
    let (data, expected) = sample(ScalarType::I32, Endian::Big, 8);
    let h = "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_LONG\n\
ElementByteOrderMSB = True\nOrigin = 1 2 3\nOrientation = 0 1 0 -1 0 0 0 0 1\nElementSpacing = 2 3 4\n\
HeaderSize = 5\nElementDataFile = d.raw\n";
    std::fs::write(dir.join("a.mhd"), h).unwrap();
    std::fs::write(dir.join("d.raw"), [&b"12345"[..], &data].concat()).unwrap();
    let v = read_volume(&dir.join("a.mhd"), &options()).unwrap();
    assert_eq!((v.data.scalar(), v.data.endian()), (ScalarType::I32, Endian::Big));
    assert_eq!(values(&v, 0), expected);
    // Axis i's direction is the i-th run of three: i along y, j along -x.
    assert_eq!(
        v.index_to_world,
        [[0.0, -3.0, 0.0, 1.0], [2.0, 0.0, 0.0, 2.0], [0.0, 0.0, 4.0, 3.0]]
    );
    // Detached compressed data, then text data after LOCAL.
    let h = "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nCompressedData = True\nElementDataFile = d.zraw\n";
    std::fs::write(dir.join("z.mhd"), h).unwrap();
    std::fs::write(dir.join("d.zraw"), zlib(&[5; 8])).unwrap();
    let v = read_volume(&dir.join("z.mhd"), &options()).unwrap();
    assert_eq!(values(&v, 0), [5.0; 8]);
    let h = "NDims = 3\nDimSize = 2 2 2\nElementType = MET_FLOAT\nBinaryData = False\nElementDataFile = LOCAL\n";
    let bytes = format!("{h}0.5 1 2 3\n4 5 6 -7.25\n");
    let v = read_volume_bytes(bytes.as_bytes(), VolumeFormat::MetaImage, &options()).unwrap();
    assert_eq!(values(&v, 0), [0.5, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, -7.25]);
    // NDims 4 with a last size of 1 is 3-D.
    let h = "NDims = 4\nDimSize = 2 2 2 1\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n";
    let v =
        read_volume_bytes(&[h.as_bytes(), &[1; 8]].concat(), VolumeFormat::MetaImage, &options())
            .unwrap();
    assert_eq!(v.dims, [2, 2, 2]);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn errors_name_the_file() {
    let dir = scratch("named");
    let path = dir.join("bad.nrrd");
    std::fs::write(&path, "NRRD0004\ntype: short\ndimension: 5\n\n").unwrap();
    let e = read_volume(&path, &options()).unwrap_err();
    assert!(matches!(&e, VolumeError::File { path: p, .. } if p == &path), "{e:?}");
    assert!(matches!(common::inner(&e), VolumeError::Header { format: "NRRD", line: 3, .. }));
    let chain = format!("{e}: {}", std::error::Error::source(&e).unwrap());
    assert!(chain.contains("bad.nrrd") && chain.contains("line 3"), "{chain}");
    let e = read_volume(&dir.join("missing.mha"), &options()).unwrap_err();
    assert!(matches!(e, VolumeError::Io { .. }), "{e:?}");
    let e = write_volume(
        &dir.join("x.vtk"),
        &volume(ScalarType::U8, Endian::Little, Frame::Ras, oblique()).0,
    );
    assert!(matches!(e, Err(VolumeError::UnknownFormat { .. })));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn real_vmtk_aorta_level_set() {
    let Some(path) = lumen_test_fixtures::real_file("volumes/vmtk_aorta_levelset.mha") else {
        return;
    };
    let v = read_volume(&path, &options()).unwrap();
    assert_eq!(v.dims, [157, 393, 34]);
    assert_eq!((v.data.scalar(), v.frame), (ScalarType::F32, Frame::Lps));
    // TransformMatrix -1 0 0 0 -1 0 0 0 1, ElementSpacing 0.878906 0.878906 1.50009,
    // Offset -156.445 -24.6094 0.
    let expected = [
        [-0.878906, 0.0, 0.0, -156.445],
        [0.0, -0.878906, 0.0, -24.6094],
        [0.0, 0.0, 1.50009, 0.0],
    ];
    assert_eq!(v.index_to_world, expected);
    let all = values(&v, 0);
    let (min, max) = all.iter().fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    // The level set is clamped at +-4 voxel sizes (4 x 0.878906 = 3.515624).
    assert_eq!((min as f32, max as f32), (-3.515624, 3.515624));
    assert_eq!(all.iter().filter(|&&x| x < 0.0).count(), 11_590);
}

#[test]
fn format_from_path_names_every_extension() {
    for (name, format) in [
        ("a.nii", VolumeFormat::Nifti),
        ("a.NII.GZ", VolumeFormat::Nifti),
        ("a.seg.nrrd", VolumeFormat::Nrrd),
        ("a.nhdr", VolumeFormat::Nrrd),
        ("a.MHA", VolumeFormat::MetaImage),
        ("a.mhd", VolumeFormat::MetaImage),
    ] {
        assert_eq!(VolumeFormat::from_path(Path::new(name)), Some(format), "{name}");
    }
    assert_eq!(VolumeFormat::from_path(Path::new("a.nrrd.gz")), None);
    assert_eq!(ReadOptions::default().max_bytes, 4 << 30);
}
