//! Bounded inflation of gzip or zlib data: into a buffer of exactly the declared size, after
//! refusing a size the compressed bytes could not hold, and refusing a stream that ends short
//! of it or runs past it.
//!
//! The mesh readers' 64x rule does not apply here: label volumes are mostly zeros and compress
//! 100 to 1000 times, so the only sound bound is deflate's own.

use std::io::Read;

use flate2::bufread::{MultiGzDecoder, ZlibDecoder};

use crate::VolumeError;

/// Deflate's best case: a 258-byte match in about 2 bits gives 1032 bytes per input byte.
pub(crate) const DEFLATE_RATIO: u64 = 1032;

/// Headers, trailers and a final partial block: tiny streams inflate past the ratio.
const SLACK: u64 = 1024;

/// The output buffer grows to the declared size as data arrives, from at most this (or four
/// times the input), so a header that lies about the size costs at most `TRUSTED` times what
/// its stream inflated.
const INITIAL: usize = 4 * 1024;

/// Zeroed and filled a chunk at a time: zeroing costs one pass over the output.
const CHUNK: usize = 1 << 20;

/// The buffer doubles until the stream has given this fraction (1 / TRUSTED) of its declared
/// size, then takes the rest at once.
const TRUSTED: usize = 16;

/// A gzip or zlib stream (told apart by gzip's magic bytes), read in exact amounts.
pub(crate) struct Inflater<'a> {
    decoder: Decoder<'a>,
    /// Where the compressed bytes start in the file, for errors.
    offset: u64,
    compressed: u64,
    inflated: u64,
    /// The stream's declared inflated size, once known.
    declared: u64,
}

enum Decoder<'a> {
    // Every member: bgzip and concatenated streams are several.
    Gzip(MultiGzDecoder<&'a [u8]>),
    Zlib(ZlibDecoder<&'a [u8]>),
}

impl<'a> Inflater<'a> {
    /// Inflates `compressed`, which starts at byte `offset` of its file.
    pub(crate) fn new(compressed: &'a [u8], offset: u64) -> Self {
        let decoder = if compressed.starts_with(&[0x1f, 0x8b]) {
            Decoder::Gzip(MultiGzDecoder::new(compressed))
        } else {
            Decoder::Zlib(ZlibDecoder::new(compressed))
        };
        Self { decoder, offset, compressed: compressed.len() as u64, inflated: 0, declared: 0 }
    }

    /// Declares the stream's whole inflated size, refusing one that deflate cannot produce
    /// from the compressed bytes there are.
    pub(crate) fn expect(&mut self, declared: u64) -> Result<(), VolumeError> {
        check_plausible(declared, self.compressed, self.offset)?;
        self.declared = declared;
        Ok(())
    }

    /// Fills `buf` entirely.
    pub(crate) fn read_exact(&mut self, buf: &mut [u8]) -> Result<(), VolumeError> {
        let mut filled = 0;
        while filled < buf.len() {
            let got = self.read(&mut buf[filled..])?;
            if got == 0 {
                return Err(self.short((buf.len() - filled) as u64));
            }
            filled += got;
        }
        Ok(())
    }

    /// Discards the next `n` bytes.
    pub(crate) fn skip(&mut self, mut n: u64) -> Result<(), VolumeError> {
        let mut scratch = [0u8; 4096];
        while n > 0 {
            let want = n.min(scratch.len() as u64) as usize;
            self.read_exact(&mut scratch[..want])?;
            n -= want as u64;
        }
        Ok(())
    }

    /// The next `n` bytes, in a buffer of capacity exactly `n`.
    pub(crate) fn read_vec(&mut self, n: usize) -> Result<Vec<u8>, VolumeError> {
        let first = n.min(INITIAL.max(self.compressed.saturating_mul(4) as usize));
        let mut out = Vec::with_capacity(first);
        while out.len() < n {
            if out.len() == out.capacity() {
                // Doubling copies and faults in about the whole buffer again; once a stream
                // has given a 16th of what it declares, it is taken at its word.
                let grow = match out.len() >= n / TRUSTED {
                    true => n - out.len(),
                    false => (n - out.len()).min(out.capacity().max(64 * 1024)),
                };
                out.reserve_exact(grow);
            }
            let start = out.len();
            let end = out.capacity().min(n).min(start + CHUNK);
            out.resize(end, 0);
            self.read_exact(&mut out[start..end])?;
        }
        Ok(out)
    }

    /// Checks that the stream ends here.
    pub(crate) fn finish(mut self) -> Result<(), VolumeError> {
        let mut one = [0u8; 1];
        if self.read(&mut one)? > 0 {
            return Err(VolumeError::InflateOverrun {
                offset: self.offset,
                declared: self.declared,
            });
        }
        Ok(())
    }

    fn read(&mut self, buf: &mut [u8]) -> Result<usize, VolumeError> {
        let got = match &mut self.decoder {
            Decoder::Gzip(d) => d.read(buf),
            Decoder::Zlib(d) => d.read(buf),
        };
        let got = got.map_err(|e| VolumeError::InflateCorrupt {
            offset: self.offset,
            inflated: self.inflated,
            message: e.to_string(),
        })?;
        self.inflated += got as u64;
        Ok(got)
    }

    /// The stream ended with `missing` bytes still wanted.
    fn short(&self, missing: u64) -> VolumeError {
        VolumeError::InflateShort {
            offset: self.offset,
            declared: self.declared.max(self.inflated + missing),
            inflated: self.inflated,
        }
    }
}

/// Refuses `declared` inflated bytes from `compressed` bytes (at byte `offset` of the file)
/// where deflate cannot produce that many.
pub(crate) fn check_plausible(
    declared: u64,
    compressed: u64,
    offset: u64,
) -> Result<(), VolumeError> {
    if declared > compressed.saturating_mul(DEFLATE_RATIO).saturating_add(SLACK) {
        return Err(VolumeError::Implausible { declared, compressed, offset });
    }
    Ok(())
}

/// The `len` bytes that `compressed` (at byte `offset` of its file) inflates to after the
/// first `skip`, the stream ending exactly there.
pub(crate) fn inflate_exact(
    compressed: &[u8],
    offset: u64,
    skip: u64,
    len: usize,
) -> Result<Vec<u8>, VolumeError> {
    let declared = skip.saturating_add(len as u64);
    // Before the decoder allocates its window: a bomb costs nothing.
    check_plausible(declared, compressed.len() as u64, offset)?;
    let mut inflater = Inflater::new(compressed, offset);
    inflater.expect(declared)?;
    inflater.skip(skip)?;
    let out = inflater.read_vec(len)?;
    inflater.finish()?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use std::io::Write;

    use super::*;

    fn gzip(data: &[u8]) -> Vec<u8> {
        let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
        e.write_all(data).unwrap();
        e.finish().unwrap()
    }

    fn zlib(data: &[u8]) -> Vec<u8> {
        let mut e = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::best());
        e.write_all(data).unwrap();
        e.finish().unwrap()
    }

    #[test]
    fn exact_sizes_inflate_from_either_wrapper() {
        let data: Vec<u8> = (0..300_000u32).map(|i| (i % 251) as u8).collect();
        for c in [gzip(&data), zlib(&data)] {
            let out = inflate_exact(&c, 7, 0, data.len()).unwrap();
            assert_eq!(out, data);
            assert_eq!(out.capacity(), data.len());
            assert_eq!(inflate_exact(&c, 7, 10, data.len() - 10).unwrap(), data[10..]);
        }
    }

    #[test]
    fn short_long_and_corrupt_streams_are_refused_with_counts() {
        let data = vec![3u8; 1000];
        let c = zlib(&data);
        let e = inflate_exact(&c, 5, 0, 1001).unwrap_err();
        assert!(
            matches!(e, VolumeError::InflateShort { offset: 5, declared: 1001, inflated: 1000 }),
            "{e:?}"
        );
        let e = inflate_exact(&c, 5, 0, 999).unwrap_err();
        assert!(matches!(e, VolumeError::InflateOverrun { offset: 5, declared: 999 }), "{e:?}");
        let mut bad = c.clone();
        bad[4] ^= 0xff;
        let e = inflate_exact(&bad, 5, 0, 1000).unwrap_err();
        assert!(matches!(e, VolumeError::InflateCorrupt { offset: 5, .. }), "{e:?}");
    }

    #[test]
    fn deflate_ratio_bounds_the_declared_size() {
        // A million zeros deflate to about a kilobyte: near the ratio, and still accepted.
        let data = vec![0u8; 1_000_000];
        let c = zlib(&data);
        assert!(inflate_exact(&c, 0, 0, data.len()).is_ok());
        let most = c.len() as u64 * DEFLATE_RATIO + SLACK;
        let e = inflate_exact(&c, 0, 0, most as usize + 1).unwrap_err();
        assert!(matches!(e, VolumeError::Implausible { declared, .. } if declared == most + 1));
    }
}
