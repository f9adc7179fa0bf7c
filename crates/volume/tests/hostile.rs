//! Hostile input: files cut at every byte, counts that overflow or outrun the file, invalid
//! geometry, compressed data that lies about its size, sizes past the limit, 4-D data and
//! unknown types. Each gives its own error, with its location, and none panics or allocates
//! more than its bytes justify. Also the replay of the fuzz targets' regressions.

mod common;

use std::path::Path;

use common::files::{gzip, nifti_code, sample, zlib, Nifti};
use common::{largest_allocation, scratch};
use lumen_volume::{
    read_volume, read_volume_bytes, write_volume, Endian, Frame, ReadOptions, ScalarType, Volume,
    VolumeError, VolumeFormat, VoxelData,
};

use VolumeError as E;
use VolumeFormat::{MetaImage, Nifti as Nii, Nrrd};

#[path = "../../../fuzz/fuzz_targets/volume_checks.rs"]
mod volume_checks;

#[path = "../../../fuzz/fuzz_targets/mask_volume.rs"]
mod mask_volume;

fn read(bytes: &[u8], format: VolumeFormat) -> Result<Volume, VolumeError> {
    read_volume_bytes(bytes, format, &ReadOptions::default())
}

fn err(bytes: &[u8], format: VolumeFormat) -> VolumeError {
    match read(bytes, format) {
        Ok(v) => panic!("read {:?} voxels from a bad file", v.dims),
        Err(e) => e,
    }
}

/// 4 x 3 x 2 `i16`: 48 bytes of data.
fn data() -> Vec<u8> {
    sample(ScalarType::I16, Endian::Little, 24).0
}

fn newlines(text: &[u8]) -> u64 {
    text.iter().filter(|&&b| b == b'\n').count() as u64
}

fn nifti_error(e: &VolumeError) -> (&str, u64) {
    match e {
        E::NiftiField { field, offset, .. } => (field, *offset),
        e => panic!("expected a NIfTI field error, got {e:?}"),
    }
}

fn header_line(e: &VolumeError) -> u64 {
    match e {
        E::Header { line, .. } => *line,
        e => panic!("expected a header error, got {e:?}"),
    }
}

#[test]
fn nifti_cut_at_every_byte() {
    let file = Nifti::new([4, 3, 2], 4).file(&data());
    assert_eq!(file.len(), 400);
    for cut in 0..file.len() {
        let e = err(&file[..cut], Nii);
        let available = cut as u64;
        match cut {
            0..4 => assert!(
                matches!(e, E::Truncated { offset: 0, needed: 4, available: a, .. } if a == available),
                "{cut}: {e:?}"
            ),
            4..348 => assert!(
                matches!(&e, E::Truncated { what, offset: 0, needed: 348, available: a }
                    if *a == available && what == "NIfTI-1 header"),
                "{cut}: {e:?}"
            ),
            348..352 => assert_eq!(nifti_error(&e), ("vox_offset", 108), "{cut}"),
            _ => assert!(
                matches!(&e, E::Truncated { what, offset: 352, needed: 48, available: a }
                    if *a == available - 352 && what == "voxel data"),
                "{cut}: {e:?}"
            ),
        }
    }
    // NIfTI-2: the 540-byte header.
    let file = Nifti::new([4, 3, 2], 4).two().file(&data());
    for cut in (4..540).step_by(7) {
        let e = err(&file[..cut], Nii);
        assert!(matches!(e, E::Truncated { offset: 0, needed: 540, .. }), "{cut}: {e:?}");
    }
    // Gzipped, every cut of the stream (after its two magic bytes) is an inflation error at
    // byte 0, short of the 400 bytes.
    let gz = gzip(&Nifti::new([4, 3, 2], 4).file(&data()));
    for cut in 2..gz.len() {
        match err(&gz[..cut], Nii) {
            E::InflateShort { offset: 0, inflated, .. } => assert!(inflated < 400, "{cut}"),
            E::InflateCorrupt { offset: 0, .. } => {}
            e => panic!("{cut}: {e:?}"),
        }
    }
}

const NRRD_HEADER: &str = "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nendian: little\n\
encoding: raw\nspace: left-posterior-superior\nspace directions: (0.5,0,0) (0,0.5,0) (0,0,1.5)\n\
space origin: (1,2,3)\nkinds: domain domain domain\n\n";

#[test]
fn nrrd_cut_at_every_byte() {
    let file = [NRRD_HEADER.as_bytes(), &data()].concat();
    let end = NRRD_HEADER.len();
    assert!(read(&file, Nrrd).is_ok());
    for cut in 0..file.len() {
        let e = err(&file[..cut], Nrrd);
        if cut < end {
            let line = header_line(&e);
            assert!((1..=newlines(&file[..cut]) + 2).contains(&line), "{cut}: {e:?}");
        } else {
            assert!(
                matches!(e, E::Truncated { offset, needed: 48, available, .. }
                    if offset == end as u64 && available == (cut - end) as u64),
                "{cut}: {e:?}"
            );
        }
    }
    // gzip: cut inside the stream, an inflation error at the data's first byte.
    let header = NRRD_HEADER.replace("encoding: raw", "encoding: gzip");
    let file = [header.as_bytes(), &gzip(&data())].concat();
    for cut in header.len()..file.len() {
        match err(&file[..cut], Nrrd) {
            E::InflateShort { offset, .. } | E::InflateCorrupt { offset, .. } => {
                assert_eq!(offset, header.len() as u64, "{cut}")
            }
            e => panic!("{cut}: {e:?}"),
        }
    }
}

const MHA_HEADER: &str = "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementSpacing = 0.5 0.5 1.5\n\
Offset = 1 2 3\nTransformMatrix = 1 0 0 0 1 0 0 0 1\nElementType = MET_SHORT\nElementDataFile = LOCAL\n";

#[test]
fn metaimage_cut_at_every_byte() {
    let file = [MHA_HEADER.as_bytes(), &data()].concat();
    let end = MHA_HEADER.len();
    assert!(read(&file, MetaImage).is_ok());
    for cut in 0..file.len() {
        let e = err(&file[..cut], MetaImage);
        if cut + 1 < end {
            match &e {
                E::Header { line, .. } => {
                    assert!((1..=newlines(&file[..cut]) + 2).contains(line), "{cut}: {e:?}")
                }
                // `ElementDataFile = LOC`: a data file of that name, which bytes cannot have.
                E::DetachedData { line: 8, .. } => assert!(cut > end - 7, "{cut}"),
                e => panic!("{cut}: {e:?}"),
            }
        } else {
            // From the last line's end on (with or without its newline) the data is short.
            assert!(
                matches!(e, E::Truncated { offset, needed: 48, available, .. }
                    if offset == cut.min(end) as u64 && available == cut.saturating_sub(end) as u64),
                "{cut}: {e:?}"
            );
        }
    }
    // zlib with its size declared: the compressed bytes run out.
    let z = zlib(&data());
    let header = MHA_HEADER.replace(
        "ElementType",
        &format!("CompressedData = True\nCompressedDataSize = {}\nElementType", z.len()),
    );
    let file = [header.as_bytes(), &z].concat();
    assert!(read(&file, MetaImage).is_ok());
    for cut in header.len()..file.len() {
        let e = err(&file[..cut], MetaImage);
        assert!(
            matches!(&e, E::Truncated { what, offset, needed, available }
                if what == "compressed voxel data" && *offset == header.len() as u64
                    && *needed == z.len() as u64 && *available == (cut - header.len()) as u64),
            "{cut}: {e:?}"
        );
    }
}

#[test]
fn dimensions_that_overflow_or_outrun_the_file() {
    let big = 1i64 << 40;
    let e = err(&Nifti::new([big, big, big], 2).two().file(&[]), Nii);
    assert!(
        matches!(&e, E::DimsOverflow { dims } if dims == &[1 << 40, 1 << 40, 1 << 40]),
        "{e:?}"
    );
    let e = err(&Nifti::new([32767, 32767, 32767], nifti_code(ScalarType::I64)).file(&[]), Nii);
    assert!(matches!(e, E::TooLarge { declared, .. } if declared == 32767u64.pow(3) * 8), "{e:?}");
    let e = err(&Nifti::new([100, 100, 100], 2).file(&[0; 10]), Nii);
    assert!(
        matches!(e, E::Truncated { offset: 352, needed: 1_000_000, available: 10, .. }),
        "{e:?}"
    );

    let nrrd = |sizes: &str| {
        format!(
            "NRRD0004\ntype: uint16\nendian: big\ndimension: 3\nsizes: {sizes}\nencoding: raw\n\n"
        )
    };
    let e = err(nrrd("4294967296 4294967296 2").as_bytes(), Nrrd);
    assert!(matches!(&e, E::DimsOverflow { dims } if dims == &[1 << 32, 1 << 32, 2]), "{e:?}");
    let e = err(nrrd("18446744073709551615 1 1").as_bytes(), Nrrd);
    assert!(matches!(e, E::DimsOverflow { .. }), "{e:?}");
    let e = err(nrrd("18446744073709551616 1 1").as_bytes(), Nrrd);
    assert_eq!(header_line(&e), 5);
    let h = nrrd("100 100 10");
    let e = err(&[h.as_bytes(), &[0; 7]].concat(), Nrrd);
    assert!(matches!(e, E::Truncated { needed: 200_000, available: 7, .. }), "{e:?}");
    // A layer count multiplies in, and is named last.
    let h = "NRRD0004\ntype: uint8\ndimension: 4\nsizes: 4294967296 4294967296 4294967296 2\nkinds: list domain domain domain\nencoding: raw\n\n";
    let e = err(h.as_bytes(), Nrrd);
    assert!(
        matches!(&e, E::DimsOverflow { dims } if dims == &[1 << 32, 1 << 32, 2, 1 << 32]),
        "{e:?}"
    );

    let mha = "NDims = 3\nDimSize = 4294967296 4294967296 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n";
    assert!(matches!(err(mha.as_bytes(), MetaImage), E::DimsOverflow { .. }));
    let mha = "NDims = 3\nDimSize = 0 1 1\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n";
    assert_eq!(header_line(&err(mha.as_bytes(), MetaImage)), 2);
    let e = err(&Nifti::new([4, 0, 2], 2).file(&[]), Nii);
    assert_eq!(nifti_error(&e), ("dim[2]", 44));
}

#[test]
fn invalid_spacing_and_matrices_name_their_field_or_line() {
    let d = [0u8; 24];
    let qform = |i: usize, v: f64| {
        let mut h = Nifti::new([4, 3, 2], 2);
        h.qform_code = 1;
        h.pixdim[i] = v;
        h
    };
    for (i, v, offset) in [(2, 0.0, 84), (1, f64::NAN, 80), (3, f64::INFINITY, 88)] {
        assert_eq!(
            nifti_error(&err(&qform(i, v).file(&d), Nii)),
            (&*format!("pixdim[{i}]"), offset)
        );
        // pixdim alone is checked alike; NIfTI-2's pixdim is at 104, in f64.
        let mut h = qform(i, v);
        h.qform_code = 0;
        assert_eq!(nifti_error(&err(&h.file(&d), Nii)).1, offset);
        let h = h.two();
        assert_eq!(nifti_error(&err(&h.file(&d), Nii)).1, 104 + 8 * i as u64);
    }
    let mut h = qform(1, 1.0);
    h.quatern[1] = f64::NAN;
    assert_eq!(nifti_error(&err(&h.file(&d), Nii)), ("quatern_c", 260));
    h.quatern[1] = 0.0;
    h.qoffset[2] = f64::INFINITY;
    assert_eq!(nifti_error(&err(&h.file(&d), Nii)), ("qoffset_z", 276));

    let mut h = Nifti::new([4, 3, 2], 2);
    h.sform_code = 1;
    assert_eq!(nifti_error(&err(&h.file(&d), Nii)), ("srow_x", 280), "an all-zero sform");
    h.srow = [[1., 0., 0., 0.], [0., f64::NAN, 0., 0.], [0., 0., 1., 0.]];
    assert_eq!(nifti_error(&err(&h.file(&d), Nii)), ("srow_y", 296));
    h.srow = [[1., 0., 0., 0.], [0., 1., 0., 0.], [1., 0., 0., 0.]];
    assert_eq!(nifti_error(&err(&h.file(&d), Nii)), ("srow_x", 280), "two axes the same");
    h.srow = [[1., 0., 0., 0.], [0., 1., 0., 0.], [0., 0., f64::NAN, 0.]];
    assert_eq!(nifti_error(&err(&h.two().file(&d), Nii)), ("srow_z", 464));
    let mut h = Nifti::new([4, 3, 2], 2);
    h.scl_slope = 2.0;
    h.scl_inter = f64::NAN;
    assert_eq!(nifti_error(&err(&h.file(&d), Nii)), ("scl_inter", 116));

    let nrrd = |geometry: &str| {
        let h = format!(
            "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 3 2\nencoding: raw\n{geometry}\n\n"
        );
        [h.into_bytes(), d.to_vec()].concat()
    };
    for g in [
        "space: RAS\nspace directions: (1,0,0) (0,0,0) (0,0,1)",
        "space: RAS\nspace directions: (1,0,0) (0,nan,0) (0,0,1)",
        "space: RAS\nspace directions: (1,0,0) (0,1,0) (0,1,0)",
        "space: RAS\nspace directions: (1,0,0) (0,1) (0,0,1)",
        "space: RAS\nspace directions: (1,0,0) none (0,0,1)",
        "spaceorigin: ignored\nspacings: 0.5 0 1",
        "spaceorigin: ignored\nspacings: nan 1 1",
        "spaceorigin: ignored\nspacings: 1 1 inf",
    ] {
        assert_eq!(header_line(&err(&nrrd(g), Nrrd)), 7, "{g}");
    }
    let e = err(&nrrd("space origin: (1,nan,3)\nspacings: 1 1 1"), Nrrd);
    assert_eq!(header_line(&e), 6);
    // A negative NRRD spacing is a flipped axis.
    let v = read(&nrrd("spaceorigin: ignored\nspacings: -0.5 1 1"), Nrrd).unwrap();
    assert_eq!(v.index_to_world[0][0], -0.5);
    let e = err(&nrrd("space: scanner-xyz\nspace directions: (1,0,0) (0,1,0) (0,0,1)"), Nrrd);
    assert_eq!(header_line(&e), 6);

    let mha = |geometry: &str| {
        let h = format!("NDims = 3\nDimSize = 4 3 2\nElementType = MET_UCHAR\n{geometry}\nElementDataFile = LOCAL\n");
        [h.into_bytes(), d.to_vec()].concat()
    };
    for g in [
        "ElementSpacing = 0 1 1",
        "ElementSpacing = -1 1 1",
        "ElementSpacing = nan 1 1",
        "ElementSpacing = 1 1",
        "TransformMatrix = 0 0 0 0 0 0 0 0 0",
        "TransformMatrix = 1 0 0 1 0 0 0 0 1",
        "TransformMatrix = 1 0 0 0 1 0 0 0 nan",
        "Offset = 1 2 inf",
    ] {
        assert_eq!(header_line(&err(&mha(g), MetaImage)), 4, "{g}");
    }
}

#[test]
fn compressed_data_that_lies_about_its_size() {
    // Past the declared size.
    let file = Nifti::new([4, 3, 2], 4).file(&data());
    let e = err(&gzip(&[file.as_slice(), b"more"].concat()), Nii);
    assert!(matches!(e, E::InflateOverrun { offset: 0, declared: 400 }), "{e:?}");
    let header = NRRD_HEADER.replace("encoding: raw", "encoding: gzip");
    let at = header.len() as u64;
    let e = err(&[header.as_bytes(), &gzip(&[data(), vec![0]].concat())].concat(), Nrrd);
    assert!(matches!(e, E::InflateOverrun { offset, declared: 48 } if offset == at), "{e:?}");
    // Short of it.
    let e = err(&[header.as_bytes(), &gzip(&data()[..47])].concat(), Nrrd);
    assert!(
        matches!(e, E::InflateShort { offset, declared: 48, inflated: 47 } if offset == at),
        "{e:?}"
    );
    let mha = MHA_HEADER.replace("ElementType", "CompressedData = True\nElementType");
    let e = err(&[mha.as_bytes(), &zlib(&[data(), vec![0; 3]].concat())].concat(), MetaImage);
    assert!(matches!(e, E::InflateOverrun { declared: 48, .. }), "{e:?}");
    // More than deflate could give: refused before anything is allocated for it.
    let bomb = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1000 1000 1000\nencoding: gzip\n\n";
    let z = gzip(&[0; 100]);
    let (e, largest) = largest_allocation(|| err(&[bomb.as_bytes(), &z].concat(), Nrrd));
    assert!(
        matches!(e, E::Implausible { declared: 1_000_000_000, compressed, offset }
            if compressed == z.len() as u64 && offset == bomb.len() as u64),
        "{e:?}"
    );
    assert!(largest < 4096, "{largest} bytes allocated");
    // Not gzip at all.
    let e =
        err(&[bomb.replace("1000 1000 1000", "2 2 2").as_bytes(), b"plain bytes"].concat(), Nrrd);
    assert!(matches!(e, E::InflateCorrupt { inflated: 0, .. }), "{e:?}");
}

#[test]
fn sizes_past_the_limit_are_refused_saying_so() {
    let limited = ReadOptions { max_bytes: 1000 };
    let file = Nifti::new([10, 10, 10], 4).file(&[0; 2000]);
    let e = read_volume_bytes(&file, Nii, &limited).unwrap_err();
    assert!(matches!(e, E::TooLarge { declared: 2000, limit: 1000 }), "{e:?}");
    assert!(e.to_string().contains("max_bytes") && e.to_string().contains("raise"), "{e}");
    // The default, 4 GiB: one byte past it.
    let h = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2048 2048 1025\nencoding: raw\n\n";
    let e = err(h.as_bytes(), Nrrd);
    assert!(matches!(e, E::TooLarge { declared: 4_299_161_600, limit: 4_294_967_296 }), "{e:?}");
    // The limit counts every layer.
    let h = "NRRD0004\ntype: uint8\ndimension: 4\nsizes: 3 10 10 10\nkinds: list domain domain domain\nencoding: raw\n\n";
    let e = read_volume_bytes(h.as_bytes(), Nrrd, &ReadOptions { max_bytes: 2999 }).unwrap_err();
    assert!(matches!(e, E::TooLarge { declared: 3000, .. }), "{e:?}");
}

#[test]
fn four_dimensional_data_is_refused_with_its_dims() {
    let mut h = Nifti::new([4, 3, 2], 2);
    h.dim[0] = 4;
    h.dim[4] = 5;
    let e = err(&h.file(&[0; 120]), Nii);
    assert_eq!(nifti_error(&e), ("dim[4]", 48));
    assert!(e.to_string().contains("4-D data where 3-D is meant: dims 4 x 3 x 2 x 5"), "{e}");
    // Trailing dimensions of 1 are 3-D.
    h.dim[4] = 1;
    assert_eq!(read(&h.file(&[0; 24]), Nii).unwrap().dims, [4, 3, 2]);
    h.dim[0] = 5;
    h.dim[5] = 3;
    assert_eq!(nifti_error(&err(&h.file(&[0; 72]), Nii)), ("dim[5]", 50));
    h.dim[0] = 2;
    assert_eq!(nifti_error(&err(&h.file(&[0; 72]), Nii)), ("dim[0]", 40));
    h.dim[0] = 9;
    assert_eq!(nifti_error(&err(&h.file(&[0; 72]), Nii)), ("dim[0]", 40));

    let nrrd = |sizes: &str, kinds: &str| {
        format!("NRRD0004\ntype: uint8\ndimension: 4\nsizes: {sizes}\nkinds: {kinds}\nencoding: raw\n\n")
    };
    for (sizes, kinds) in [
        ("4 3 2 5", "domain domain domain domain"),
        ("4 3 2 5", "domain domain domain list"),
        ("4 3 2 5", "list list domain domain"),
    ] {
        let e = err(nrrd(sizes, kinds).as_bytes(), Nrrd);
        assert_eq!(header_line(&e), 3, "{kinds}");
        assert!(e.to_string().contains("4-D data where 3-D is meant: sizes 4 3 2 5"), "{e}");
    }
    let e = err(b"NRRD0004\ntype: uint8\ndimension: 5\nsizes: 1 1 1 1 1\nencoding: raw\n\n", Nrrd);
    assert_eq!(header_line(&e), 3);
    let mha = "NDims = 4\nDimSize = 4 3 2 5\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n";
    let e = err(mha.as_bytes(), MetaImage);
    assert_eq!(header_line(&e), 2);
    assert!(e.to_string().contains("4-D data where 3-D is meant"), "{e}");
}

#[test]
fn unknown_types_and_other_unsupported_headers() {
    for (code, name) in [(128, "RGB24"), (32, "complex64"), (0, "unknown"), (1536, "float128")] {
        let e = err(&Nifti::new([4, 3, 2], code).file(&[0; 400]), Nii);
        assert_eq!(nifti_error(&e), ("datatype", 70));
        assert!(e.to_string().contains(&format!("datatype {code} ({name})")), "{e}");
        let e = err(&Nifti::new([4, 3, 2], code).two().file(&[0; 400]), Nii);
        assert_eq!(nifti_error(&e), ("datatype", 12));
    }
    let mut h = Nifti::new([4, 3, 2], 2);
    h.magic = *b"ni1\0";
    assert_eq!(nifti_error(&err(&h.file(&[0; 24]), Nii)), ("magic", 344));
    h.magic = *b"abcd";
    assert_eq!(nifti_error(&err(&h.file(&[0; 24]), Nii)), ("magic", 344));
    for bad in [100.0, 352.5, f64::NAN, 10_000.0] {
        let mut h = Nifti::new([4, 3, 2], 2);
        let file = h.file(&[0; 24]);
        h.vox_offset = bad;
        let mut bytes = h.header();
        bytes.truncate(352);
        bytes.extend_from_slice(&file[352..]);
        assert_eq!(nifti_error(&err(&bytes, Nii)), ("vox_offset", 108), "{bad}");
    }
    assert_eq!(nifti_error(&err(b"NRRD0004\n\0\0\0\0", Nii)), ("sizeof_hdr", 0));

    let nrrd =
        |field: &str| format!("NRRD0004\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n{field}\n\n");
    for (field, line) in
        [("type: block", 5), ("type: long double", 5), ("type: uint8\nencoding: hex", 5)]
    {
        let bytes = nrrd(field).replacen(
            "encoding: raw\ntype: uint8\nencoding",
            "type: uint8\nencoding",
            1,
        );
        assert_eq!(header_line(&err(bytes.as_bytes(), Nrrd)), line, "{field}");
    }
    let e = err(nrrd("type: short").as_bytes(), Nrrd);
    assert!(e.to_string().contains("endian"), "{e}");
    assert_eq!(header_line(&e), 5, "the type line, which needs the endian");
    let e = err(
        nrrd("type: short\nendian: little\nbyte skip: -1").replace("raw", "gzip").as_bytes(),
        Nrrd,
    );
    assert_eq!(header_line(&e), 7);
    let e = err(nrrd("type: uint8\ndata file: LIST").as_bytes(), Nrrd);
    assert_eq!(header_line(&e), 6);

    let mha =
        |field: &str| format!("NDims = 3\nDimSize = 2 2 2\n{field}\nElementDataFile = LOCAL\n");
    for field in
        ["ElementType = MET_STRING", "ElementType = MET_UCHAR\nElementNumberOfChannels = 3"]
    {
        let line = if field.contains("Channels") { 4 } else { 3 };
        assert_eq!(header_line(&err(mha(field).as_bytes(), MetaImage)), line, "{field}");
    }
    let e = err(b"NDims = 3\nDimSize = 2 2 2\n", MetaImage);
    assert_eq!(header_line(&e), 3, "no ElementDataFile");
}

#[test]
fn small_hostile_files_allocate_little() {
    let gz = |n: usize| gzip(&vec![0; n]);
    let lying_nrrd = |sizes: &str, encoding: &str, data: &[u8]| {
        let h = format!(
            "NRRD0004\ntype: uint8\ndimension: 3\nsizes: {sizes}\nencoding: {encoding}\n\n"
        );
        [h.as_bytes(), data].concat()
    };
    let mut inflating = Vec::new();
    let mut plain = Vec::new();
    // Raw and text data that is not there: nothing is allocated for it.
    plain.push((lying_nrrd("1000 1000 1000", "raw", &[1; 100]), Nrrd));
    plain.push((lying_nrrd("1000 1000 100", "ascii", b"1 2 3"), Nrrd));
    plain.push((Nifti::new([1000, 1000, 100], 16).file(&[0; 8]), Nii));
    let mha =
        "NDims = 3\nDimSize = 1000 1000 1000\nElementType = MET_DOUBLE\nElementDataFile = LOCAL\n";
    plain.push((mha.as_bytes().to_vec(), MetaImage));
    // Compressed data that claims more than it holds, plausible or not: the buffer grows only
    // as data arrives.
    inflating.push((lying_nrrd("1000 1000 1000", "gzip", &gz(100)), Nrrd));
    inflating.push((lying_nrrd("100 100 10", "gzip", &gz(100)), Nrrd));
    inflating.push((gzip(&Nifti::new([100, 100, 10], 2).file(&[0; 10])), Nii));
    let mha = "NDims = 3\nDimSize = 100 100 10\nElementType = MET_UCHAR\nCompressedData = True\nElementDataFile = LOCAL\n";
    inflating.push(([mha.as_bytes(), &zlib(&[0; 50])].concat(), MetaImage));
    for (list, bound) in [(plain, 4096), (inflating, 64 * 1024)] {
        for (bytes, format) in list {
            assert!(bytes.len() < 400, "{} bytes", bytes.len());
            let (result, largest) = largest_allocation(|| read(&bytes, format));
            assert!(result.is_err(), "{format:?}");
            // The inflater's own window and tables (zlib-rs or miniz) are most of the bound.
            assert!(largest < bound, "{format:?}: {largest} bytes allocated, for {result:?}");
        }
    }
}

#[test]
fn uncompressed_voxels_are_mapped_and_compressed_ones_inflated_once() {
    let dir = scratch("mapped");
    let n = 64 * 64 * 64;
    let data = VoxelData::new(
        lumen_io::FileBytes::Owned(vec![7; n * 4]),
        0,
        ScalarType::F32,
        Endian::Little,
        1,
        n,
    );
    let v = Volume {
        dims: [64; 3],
        index_to_world: [[1., 0., 0., 0.], [0., 1., 0., 0.], [0., 0., 1., 0.]],
        frame: Frame::Ras,
        data,
        segments: vec![],
    };
    for ext in ["nii", "nrrd", "mha", "nii.gz"] {
        let path = dir.join(format!("m.{ext}"));
        write_volume(&path, &v).unwrap();
        let (r, largest) =
            largest_allocation(|| read_volume(&path, &ReadOptions::default()).unwrap());
        assert_eq!(r.data.raw(), v.data.raw(), "{ext}");
        if ext == "nii" {
            assert!(largest < 16 * 1024, "{ext}: {largest} bytes allocated for a mapped file");
        } else {
            // One buffer of exactly the voxel data; nothing larger.
            assert_eq!(largest, n * 4, "{ext}");
        }
    }
    std::fs::remove_dir_all(dir).unwrap();
}

/// Found by `cargo fuzz run nifti` (`fuzz/regressions/nifti/pixdim_product_underflows`): a
/// NIfTI-2 pixdim-only header with voxels of 5.8e-270 by 2.3e-106 by 1.3 mm, each size finite
/// and non-zero, read as a matrix whose determinant underflowed to zero.
#[test]
fn pixdim_product_underflows() {
    let mut h = Nifti::new([5, 6, 7], 2).two();
    h.pixdim[1..4].copy_from_slice(&[5.807235933148871e-270, 2.315797907984433e-106, 1.3]);
    assert_eq!(nifti_error(&err(&h.file(&[0; 210]), Nii)), ("pixdim[1]", 112));
    h.qform_code = 1;
    assert_eq!(nifti_error(&err(&h.file(&[0; 210]), Nii)), ("pixdim[1]", 112));
    let found = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/regressions/nifti/pixdim_product_underflows");
    let e = err(&std::fs::read(found).unwrap(), Nii);
    assert_eq!(nifti_error(&e), ("pixdim[1]", 112));
    // The same in NRRD's spacings.
    let h = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nspacings: 1e-200 1e-200 1\nencoding: raw\n\n\0";
    assert_eq!(header_line(&err(h.as_bytes(), Nrrd)), 5);
}

/// Every file in `fuzz/regressions/<target>/` (crashes the fuzzers found, once fixed) keeps
/// the fuzz targets' invariants.
#[test]
fn fuzz_regressions_replay() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/regressions");
    let mut replayed = 0;
    for (target, format) in [("nifti", Nii), ("nrrd", Nrrd), ("metaimage", MetaImage)] {
        // A target without findings has no folder.
        let Ok(entries) = std::fs::read_dir(root.join(target)) else { continue };
        for entry in entries {
            let bytes = std::fs::read(entry.unwrap().path()).unwrap();
            let most = match format {
                Nii => volume_checks::nifti_bound(&bytes),
                _ => volume_checks::text_format_bound(&bytes),
            };
            volume_checks::check(&bytes, format, most);
            replayed += 1;
        }
    }
    if let Ok(entries) = std::fs::read_dir(root.join("mask")) {
        for entry in entries {
            mask_volume::check(&std::fs::read(entry.unwrap().path()).unwrap());
            replayed += 1;
        }
    }
    assert!(replayed >= 1, "no findings under {}", root.display());
}

/// Found by `cargo fuzz run mask` (`fuzz/regressions/mask/lone_voxel`): one voxel of its
/// label meshed to no triangles at all, an empty surface written without a word. It is now
/// refused, naming its box.
#[test]
fn a_lone_voxel_is_refused_not_meshed_empty() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/regressions/mask");
    let (volume, selection) =
        mask_volume::volume_from(&std::fs::read(root.join("lone_voxel")).unwrap()).unwrap();
    let e = lumen_volume::surface(&volume, &selection).unwrap_err();
    assert!(matches!(e, E::Scattered { lo: [1, 0, 0], hi: [1, 0, 0], .. }), "{e}");
}
