//! NRRD `.nrrd`: a NRRD0004 header in the volume's frame, segments as Slicer's pairs, and
//! gzip-encoded values.

use std::io::{self, Write};

use flate2::write::GzEncoder;

use super::{num, stored, write_values};
use crate::{Endian, Frame, ScalarType, Volume};

pub(super) fn write(w: &mut dyn Write, volume: &Volume) -> io::Result<()> {
    let (scalar, endian) = stored(&volume.data);
    let m = volume.index_to_world;
    let space = match volume.frame {
        Frame::Ras => "right-anterior-superior",
        Frame::Lps => "left-posterior-superior",
    };
    let column = |c: usize| format!("({},{},{})", num(m[0][c]), num(m[1][c]), num(m[2][c]));
    let [nx, ny, nz] = volume.dims;
    let mut h = String::from("NRRD0004\n# Complete NRRD file format specification at:\n");
    h += "# http://teem.sourceforge.net/nrrd/format.html\n";
    h += &format!("type: {}\ndimension: 3\nspace: {space}\n", type_name(scalar));
    h += &format!("sizes: {nx} {ny} {nz}\n");
    h += &format!("space directions: {} {} {}\n", column(0), column(1), column(2));
    h += "kinds: domain domain domain\n";
    if scalar.size() > 1 {
        h += if endian == Endian::Big { "endian: big\n" } else { "endian: little\n" };
    }
    h += "encoding: gzip\n";
    h += &format!("space origin: ({},{},{})\n", num(m[0][3]), num(m[1][3]), num(m[2][3]));
    for (n, s) in volume.segments.iter().enumerate() {
        let name = s.name.replace('\\', "\\\\").replace('\n', "\\n");
        h += &format!("Segment{n}_Name:={name}\nSegment{n}_LabelValue:={}\n", s.label);
        h += &format!("Segment{n}_Layer:={}\n", s.layer);
    }
    h += "\n";
    w.write_all(h.as_bytes())?;
    let mut z = GzEncoder::new(w, flate2::Compression::default());
    write_values(&mut z, &volume.data)?;
    z.finish()?;
    Ok(())
}

fn type_name(scalar: ScalarType) -> &'static str {
    match scalar {
        ScalarType::U8 => "uint8",
        ScalarType::I8 => "int8",
        ScalarType::U16 => "uint16",
        ScalarType::I16 => "int16",
        ScalarType::U32 => "uint32",
        ScalarType::I32 => "int32",
        ScalarType::U64 => "uint64",
        ScalarType::I64 => "int64",
        ScalarType::F32 => "float",
        ScalarType::F64 => "double",
    }
}
