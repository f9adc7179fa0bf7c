//! A PNG encoder for 8-bit RGB images.
//!
//! Written here over flate2 (already a dependency of the workspace) rather than pulling in
//! the `png` crate: writing is the small half of PNG (three chunks, one filter, and flate2
//! supplies both the zlib stream and the CRC-32), and the tests decode our output with the
//! `png` crate, an independent implementation.

use std::io::{self, Write};

use flate2::write::ZlibEncoder;
use flate2::{Compression, Crc};

use crate::image::Image;

const SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];

/// PNG row filter "Sub": each byte minus the one a pixel to its left, which turns the flat
/// and smoothly shaded areas of a figure into runs of zeros.
const FILTER_SUB: u8 = 1;

/// Writes `image` as a PNG (8-bit RGB, non-interlaced).
pub fn write_png(w: &mut dyn Write, image: &Image) -> io::Result<()> {
    let (width, height) = (image.width as u32, image.height as u32);
    if width == 0 || height == 0 {
        return Err(io::Error::new(io::ErrorKind::InvalidInput, "an empty image"));
    }
    w.write_all(&SIGNATURE)?;
    let mut header = Vec::with_capacity(13);
    header.extend_from_slice(&width.to_be_bytes());
    header.extend_from_slice(&height.to_be_bytes());
    // Bit depth 8, colour type 2 (RGB), deflate, adaptive filtering, no interlace.
    header.extend_from_slice(&[8, 2, 0, 0, 0]);
    chunk(w, b"IHDR", &header)?;
    // The default level: a fast one costs twice the size for a few milliseconds saved.
    let mut z = ZlibEncoder::new(Vec::new(), Compression::default());
    let mut row = Vec::with_capacity(1 + 3 * image.width);
    for line in image.pixels.chunks_exact(image.width) {
        row.clear();
        row.push(FILTER_SUB);
        let mut left = [0u8; 3];
        for p in line {
            row.extend((0..3).map(|c| p[c].wrapping_sub(left[c])));
            left = *p;
        }
        z.write_all(&row)?;
    }
    chunk(w, b"IDAT", &z.finish()?)?;
    chunk(w, b"IEND", &[])
}

/// One chunk: length, type, data, and the CRC-32 of type and data.
fn chunk(w: &mut dyn Write, kind: &[u8; 4], data: &[u8]) -> io::Result<()> {
    let len = u32::try_from(data.len())
        .map_err(|_| io::Error::new(io::ErrorKind::InvalidInput, "a PNG chunk over 4 GiB"))?;
    w.write_all(&len.to_be_bytes())?;
    w.write_all(kind)?;
    w.write_all(data)?;
    let mut crc = Crc::new();
    crc.update(kind);
    crc.update(data);
    w.write_all(&crc.sum().to_be_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_png_crate_decodes_what_we_write() {
        let mut image = Image::filled(7, 3, [10, 20, 30]);
        image.pixels[8] = [250, 0, 128];
        let mut bytes = Vec::new();
        write_png(&mut bytes, &image).unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (7, 3));
        assert_eq!(info.color_type, png::ColorType::Rgb);
        let decoded: Vec<[u8; 3]> = buf.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        assert_eq!(decoded, image.pixels);
    }
}
