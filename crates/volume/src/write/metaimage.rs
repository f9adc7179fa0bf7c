//! MetaImage `.mha`: the header in LPS (ITK's frame) and the values zlib-compressed, the
//! compressed size in the header (so the data is compressed first, into memory).

use std::io::{self, Write};

use flate2::write::ZlibEncoder;

use super::{matrix_in, num, spacing_and_directions, stored, write_values};
use crate::{Endian, Frame, ScalarType, Volume};

pub(super) fn write(w: &mut dyn Write, volume: &Volume) -> io::Result<()> {
    let (scalar, endian) = stored(&volume.data);
    let mut z = ZlibEncoder::new(Vec::new(), flate2::Compression::default());
    write_values(&mut z, &volume.data)?;
    let data = z.finish()?;
    let m = matrix_in(volume, Frame::Lps);
    let (spacing, directions) = spacing_and_directions(&m);
    let list = |v: &[f64]| v.iter().map(|&x| num(x)).collect::<Vec<_>>().join(" ");
    let [nx, ny, nz] = volume.dims;
    let msb = if endian == Endian::Big { "True" } else { "False" };
    let mut h = String::from("ObjectType = Image\nNDims = 3\nBinaryData = True\n");
    h += &format!("BinaryDataByteOrderMSB = {msb}\nCompressedData = True\n");
    h += &format!("CompressedDataSize = {}\n", data.len());
    // ITK reads each run of three as one axis's direction.
    h += &format!("TransformMatrix = {}\n", list(directions.as_flattened()));
    h += &format!("Offset = {}\n", list(&[m[0][3], m[1][3], m[2][3]]));
    h += "CenterOfRotation = 0 0 0\n";
    h += &format!("ElementSpacing = {}\n", list(&spacing));
    h += &format!("DimSize = {nx} {ny} {nz}\n");
    h += &format!("ElementType = {}\nElementDataFile = LOCAL\n", type_name(scalar));
    w.write_all(h.as_bytes())?;
    w.write_all(&data)
}

fn type_name(scalar: ScalarType) -> &'static str {
    match scalar {
        ScalarType::U8 => "MET_UCHAR",
        ScalarType::I8 => "MET_CHAR",
        ScalarType::U16 => "MET_USHORT",
        ScalarType::I16 => "MET_SHORT",
        ScalarType::U32 => "MET_UINT",
        ScalarType::I32 => "MET_INT",
        ScalarType::U64 => "MET_ULONG_LONG",
        ScalarType::I64 => "MET_LONG_LONG",
        ScalarType::F32 => "MET_FLOAT",
        ScalarType::F64 => "MET_DOUBLE",
    }
}
