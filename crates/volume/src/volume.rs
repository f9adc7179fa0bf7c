//! A volume in memory: its grid, where the grid lies in the world, and its voxel values.

use lumen_io::FileBytes;

/// The world frame a file's coordinates are in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Frame {
    /// x to the patient's right, y anterior, z superior (NIfTI's, and Slicer's in memory).
    Ras,
    /// x to the patient's left, y posterior, z superior (DICOM's, ITK's, NRRD's and
    /// MetaImage's usual `space`).
    Lps,
}

impl Frame {
    /// The frame's name as files and Slicer spell it: `RAS` or `LPS`.
    pub fn name(self) -> &'static str {
        match self {
            Frame::Ras => "RAS",
            Frame::Lps => "LPS",
        }
    }

    /// The frame named `name`, in any case (`ras`, `LPS`, ...).
    pub fn from_name(name: &str) -> Option<Self> {
        [Frame::Ras, Frame::Lps].into_iter().find(|f| f.name().eq_ignore_ascii_case(name))
    }
}

/// How one voxel value is stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScalarType {
    /// `u8`.
    U8,
    /// `i8`.
    I8,
    /// `u16`.
    U16,
    /// `i16`.
    I16,
    /// `u32`.
    U32,
    /// `i32`.
    I32,
    /// `u64`.
    U64,
    /// `i64`.
    I64,
    /// `f32`.
    F32,
    /// `f64`.
    F64,
}

impl ScalarType {
    /// Bytes per value.
    pub fn size(self) -> usize {
        match self {
            ScalarType::U8 | ScalarType::I8 => 1,
            ScalarType::U16 | ScalarType::I16 => 2,
            ScalarType::U32 | ScalarType::I32 | ScalarType::F32 => 4,
            ScalarType::U64 | ScalarType::I64 | ScalarType::F64 => 8,
        }
    }

    /// Whether the values are floating point (a level set or a probability map, not labels).
    pub fn is_float(self) -> bool {
        matches!(self, ScalarType::F32 | ScalarType::F64)
    }
}

/// Byte order of multi-byte values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Endian {
    /// Least significant byte first.
    Little,
    /// Most significant byte first.
    Big,
}

/// The voxel values: raw bytes as stored (memory-mapped from the file, or inflated into
/// memory), decoded a run at a time so that no second copy of the volume is ever made.
///
/// Values are stored x fastest, then y, then z; with `components > 1` (a layered Slicer
/// segmentation) each voxel holds that many values in a row.
#[derive(Debug)]
pub struct VoxelData {
    bytes: FileBytes,
    offset: usize,
    scalar: ScalarType,
    endian: Endian,
    components: usize,
    voxels: usize,
    /// `(slope, intercept)` applied to every decoded value (NIfTI's scl_slope, scl_inter).
    scaling: Option<(f64, f64)>,
}

impl VoxelData {
    /// `voxels * components` values of `scalar` starting at `offset` in `bytes`.
    ///
    /// # Panics
    /// If the bytes are fewer than the values need (readers check that first and say so).
    pub fn new(
        bytes: FileBytes,
        offset: usize,
        scalar: ScalarType,
        endian: Endian,
        components: usize,
        voxels: usize,
    ) -> Self {
        let need = voxels
            .checked_mul(components)
            .and_then(|n| n.checked_mul(scalar.size()))
            .and_then(|n| n.checked_add(offset))
            .expect("the voxel count fits in memory");
        assert!(need <= bytes.len(), "{need} bytes of voxels, {} available", bytes.len());
        Self { bytes, offset, scalar, endian, components, voxels, scaling: None }
    }

    /// The same values, decoded as `value * slope + intercept` (NIfTI's `scl_slope` and
    /// `scl_inter`); the stored bytes are unchanged.
    pub fn with_scaling(mut self, slope: f64, intercept: f64) -> Self {
        self.scaling = Some((slope, intercept));
        self
    }

    /// The `(slope, intercept)` that [`decode`](Self::decode) applies, if any.
    pub fn scaling(&self) -> Option<(f64, f64)> {
        self.scaling
    }

    /// Values in memory, native order, as for a volume built in memory.
    pub fn from_u8(values: Vec<u8>) -> Self {
        let voxels = values.len();
        Self::new(FileBytes::Owned(values), 0, ScalarType::U8, Endian::Little, 1, voxels)
    }

    /// `f32` values in memory.
    pub fn from_f32(values: &[f32]) -> Self {
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        Self::new(FileBytes::Owned(bytes), 0, ScalarType::F32, Endian::Little, 1, values.len())
    }

    /// How each value is stored.
    pub fn scalar(&self) -> ScalarType {
        self.scalar
    }

    /// Their byte order.
    pub fn endian(&self) -> Endian {
        self.endian
    }

    /// Values per voxel (1 but for a layered segmentation).
    pub fn components(&self) -> usize {
        self.components
    }

    /// Number of voxels.
    pub fn voxels(&self) -> usize {
        self.voxels
    }

    /// The stored bytes of every value, in file order.
    pub fn raw(&self) -> &[u8] {
        let len = self.voxels * self.components * self.scalar.size();
        &self.bytes[self.offset..self.offset + len]
    }

    /// Decodes component `component` of the `out.len()` voxels from voxel `start` on, scaled
    /// when [`scaling`](Self::scaling) is set.
    ///
    /// # Panics
    /// If the run goes past the last voxel or `component` is out of range.
    pub fn decode(&self, component: usize, start: usize, out: &mut [f64]) {
        assert!(component < self.components && start + out.len() <= self.voxels);
        let size = self.scalar.size();
        let stride = size * self.components;
        let base = self.offset + (start * self.components + component) * size;
        let bytes = &self.bytes[base..base + stride * out.len().saturating_sub(1) + size];
        macro_rules! run {
            ($t:ty, $n:expr) => {{
                for (i, o) in out.iter_mut().enumerate() {
                    let b: [u8; $n] = bytes[i * stride..i * stride + $n].try_into().unwrap();
                    *o = match self.endian {
                        Endian::Little => <$t>::from_le_bytes(b),
                        Endian::Big => <$t>::from_be_bytes(b),
                    } as f64;
                }
            }};
        }
        match self.scalar {
            ScalarType::U8 => run!(u8, 1),
            ScalarType::I8 => run!(i8, 1),
            ScalarType::U16 => run!(u16, 2),
            ScalarType::I16 => run!(i16, 2),
            ScalarType::U32 => run!(u32, 4),
            ScalarType::I32 => run!(i32, 4),
            ScalarType::U64 => run!(u64, 8),
            ScalarType::I64 => run!(i64, 8),
            ScalarType::F32 => run!(f32, 4),
            ScalarType::F64 => run!(f64, 8),
        }
        if let Some((slope, intercept)) = self.scaling {
            for o in out.iter_mut() {
                *o = *o * slope + intercept;
            }
        }
    }
}

/// A named segment of a Slicer segmentation: which value of which layer it is.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// `SegmentN_Name`.
    pub name: String,
    /// `SegmentN_LabelValue`.
    pub label: u64,
    /// `SegmentN_Layer`: the component holding it (0 for a 3-D file).
    pub layer: usize,
}

/// A 3-D image: `dims` voxels along i, j, k, placed in the world by `index_to_world`.
///
/// `index_to_world` is the 3 x 4 affine taking voxel indices `(i, j, k)` (voxel centres at
/// integers) to world millimetres in `frame`: direction cosines times spacing in the first
/// three columns, the origin (the centre of voxel 0) in the last.
#[derive(Debug)]
pub struct Volume {
    /// Voxels along i (fastest in memory), j and k.
    pub dims: [usize; 3],
    /// Index to world, rows x, y, z.
    pub index_to_world: [[f64; 4]; 3],
    /// The frame the world coordinates are in.
    pub frame: Frame,
    /// The values.
    pub data: VoxelData,
    /// Named segments (Slicer `.seg.nrrd`); empty for other files.
    pub segments: Vec<Segment>,
}

impl Volume {
    /// Number of voxels.
    pub fn voxel_count(&self) -> usize {
        self.dims.iter().product()
    }

    /// World position of voxel index `(i, j, k)` (fractional indices allowed).
    pub fn world(&self, ijk: [f64; 3]) -> [f64; 3] {
        let m = &self.index_to_world;
        [0, 1, 2].map(|r| m[r][0] * ijk[0] + m[r][1] * ijk[1] + m[r][2] * ijk[2] + m[r][3])
    }

    /// The same volume with its world coordinates in `frame` (RAS and LPS differ by the
    /// sign of x and y).
    pub fn into_frame(mut self, frame: Frame) -> Self {
        if frame != self.frame {
            for row in &mut self.index_to_world[..2] {
                for c in row.iter_mut() {
                    *c = -*c;
                }
            }
            self.frame = frame;
        }
        self
    }

    /// Voxel spacing along i, j and k: the lengths of the matrix's columns.
    pub fn spacing(&self) -> [f64; 3] {
        let m = &self.index_to_world;
        [0, 1, 2].map(|c| (m[0][c].powi(2) + m[1][c].powi(2) + m[2][c].powi(2)).sqrt())
    }
}

/// The determinant of a 3 x 3 matrix (rows or columns alike): its sign is the handedness of
/// the axes, its size their volume.
pub(crate) fn det3(m: [[f64; 3]; 3]) -> f64 {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}
