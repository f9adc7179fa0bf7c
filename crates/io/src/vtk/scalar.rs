//! The number types of VTK data arrays, by their legacy and XML names, and how one value is
//! decoded from text or from bytes of either order.

/// A VTK scalar type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Scalar {
    /// Legacy `bit`: packed eight to a byte in binary files, most significant bit first.
    Bit,
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    I64,
    U64,
    F32,
    F64,
}

impl Scalar {
    /// The type of a legacy type name (`float`, `unsigned_int`, `vtktypeint64`, ...; VTK
    /// lowercases them, so any case). `None` for unknown names and for strings.
    pub(crate) fn legacy(name: &str) -> Option<Self> {
        Some(match name.to_ascii_lowercase().as_str() {
            "bit" => Self::Bit,
            "char" | "signed_char" | "vtktypeint8" => Self::I8,
            "unsigned_char" | "vtktypeuint8" => Self::U8,
            "short" | "vtktypeint16" => Self::I16,
            "unsigned_short" | "vtktypeuint16" => Self::U16,
            // VTK writes vtkIdType as int in legacy files, whatever its build's id size.
            "int" | "vtkidtype" | "vtktypeint32" => Self::I32,
            "unsigned_int" | "vtktypeuint32" => Self::U32,
            // `long` is what LP64 systems (Linux, macOS), where VTK files come from, write.
            "long" | "vtktypeint64" => Self::I64,
            "unsigned_long" | "vtktypeuint64" => Self::U64,
            "float" | "vtktypefloat32" => Self::F32,
            "double" | "vtktypefloat64" => Self::F64,
            _ => return None,
        })
    }

    /// The type of an XML `type` attribute (`Float32`, `Int64`, ...).
    pub(crate) fn xml(name: &str) -> Option<Self> {
        Some(match name {
            "Int8" => Self::I8,
            "UInt8" => Self::U8,
            "Int16" => Self::I16,
            "UInt16" => Self::U16,
            "Int32" => Self::I32,
            "UInt32" => Self::U32,
            "Int64" => Self::I64,
            "UInt64" => Self::U64,
            "Float32" => Self::F32,
            "Float64" => Self::F64,
            _ => return None,
        })
    }

    /// Bytes per value in binary data; 1 for bits, which are packed and sized apart.
    pub(crate) fn size(self) -> usize {
        match self {
            Self::Bit | Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::I64 | Self::U64 | Self::F64 => 8,
        }
    }

    /// Bytes that `count` binary values take.
    pub(crate) fn bytes_for(self, count: u64) -> u64 {
        match self {
            Self::Bit => count.div_ceil(8),
            other => count.saturating_mul(other.size() as u64),
        }
    }

    pub(crate) fn is_integer(self) -> bool {
        !matches!(self, Self::F32 | Self::F64)
    }
}

/// A value type the readers decode into: `f64` for coordinates and attributes, `i64` for
/// indices and offsets (exact, where an `f64` would round past 2^53).
pub(crate) trait Value: Copy {
    /// Whether only integer types may be decoded into it.
    const INTEGER: bool;
    /// Parses an ASCII token of type `ty`; `None` if it is not one.
    fn parse(token: &[u8], ty: Scalar) -> Option<Self>;
    /// Decodes one value of type `ty` (not `Bit`) from the front of `b`, which holds at least
    /// `ty.size()` bytes.
    fn decode(b: &[u8], ty: Scalar, big: bool) -> Self;
    /// A bit of a bit array.
    fn bit(set: bool) -> Self;
}

macro_rules! get {
    ($b:expr, $big:expr, $t:ty) => {{
        let a: [u8; size_of::<$t>()] = $b[..size_of::<$t>()].try_into().unwrap();
        if $big {
            <$t>::from_be_bytes(a)
        } else {
            <$t>::from_le_bytes(a)
        }
    }};
}

impl Value for f64 {
    const INTEGER: bool = false;

    fn parse(token: &[u8], ty: Scalar) -> Option<Self> {
        let s = std::str::from_utf8(token).ok()?;
        match ty {
            // Parsed as the declared f32, as VTK does, so that narrowing back is exact.
            Scalar::F32 => s.parse::<f32>().ok().map(f64::from),
            Scalar::F64 => s.parse().ok(),
            _ => s.parse::<i64>().ok().map(|v| v as f64),
        }
    }

    #[inline]
    fn decode(b: &[u8], ty: Scalar, big: bool) -> Self {
        match ty {
            Scalar::Bit => unreachable!("bits are unpacked by the caller"),
            Scalar::I8 => b[0] as i8 as f64,
            Scalar::U8 => b[0] as f64,
            Scalar::I16 => get!(b, big, i16) as f64,
            Scalar::U16 => get!(b, big, u16) as f64,
            Scalar::I32 => get!(b, big, i32) as f64,
            Scalar::U32 => get!(b, big, u32) as f64,
            Scalar::I64 => get!(b, big, i64) as f64,
            Scalar::U64 => get!(b, big, u64) as f64,
            Scalar::F32 => get!(b, big, f32) as f64,
            Scalar::F64 => get!(b, big, f64),
        }
    }

    fn bit(set: bool) -> Self {
        f64::from(u8::from(set))
    }
}

impl Value for i64 {
    const INTEGER: bool = true;

    fn parse(token: &[u8], ty: Scalar) -> Option<Self> {
        debug_assert!(ty.is_integer(), "callers check index types");
        let s = std::str::from_utf8(token).ok()?;
        // A u64 past i64's range is out of range as an index anyway.
        s.parse::<i64>().ok().or_else(|| s.parse::<u64>().ok().map(|_| i64::MAX))
    }

    #[inline]
    fn decode(b: &[u8], ty: Scalar, big: bool) -> Self {
        match ty {
            Scalar::I8 => b[0] as i8 as i64,
            Scalar::U8 => b[0] as i64,
            Scalar::I16 => get!(b, big, i16) as i64,
            Scalar::U16 => get!(b, big, u16) as i64,
            Scalar::I32 => get!(b, big, i32) as i64,
            Scalar::U32 => get!(b, big, u32) as i64,
            Scalar::I64 => get!(b, big, i64),
            Scalar::U64 => i64::try_from(get!(b, big, u64)).unwrap_or(i64::MAX),
            Scalar::Bit | Scalar::F32 | Scalar::F64 => unreachable!("callers check index types"),
        }
    }

    fn bit(set: bool) -> Self {
        i64::from(set)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_decoding() {
        assert_eq!(Scalar::legacy("FLOAT"), Some(Scalar::F32));
        assert_eq!(Scalar::legacy("vtkIdType"), Some(Scalar::I32));
        assert_eq!(Scalar::legacy("string"), None);
        assert_eq!(Scalar::xml("UInt64"), Some(Scalar::U64));
        assert_eq!(Scalar::xml("Float"), None);
        assert_eq!(Scalar::Bit.bytes_for(9), 2);
        assert_eq!(f64::decode(&1.5f32.to_be_bytes(), Scalar::F32, true), 1.5);
        assert_eq!(i64::decode(&(-3i16).to_le_bytes(), Scalar::I16, false), -3);
        assert_eq!(i64::decode(&u64::MAX.to_le_bytes(), Scalar::U64, false), i64::MAX);
        assert_eq!(f64::parse(b"0.1", Scalar::F32), Some(f64::from(0.1f32)));
        assert_eq!(i64::parse(b"18446744073709551615", Scalar::U64), Some(i64::MAX));
        assert_eq!(i64::parse(b"1.0", Scalar::I32), None);
    }
}
