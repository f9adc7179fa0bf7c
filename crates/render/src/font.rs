//! Text in PNG figures: the public-domain 8x8 bitmap font of `font8x8`, scaled by whole
//! pixels so that it stays sharp (SVG figures use real text instead).

use crate::image::Image;

/// Glyph cell size in font pixels.
const CELL: usize = 8;

/// The width in pixels of `text` at `scale` pixels per font pixel.
pub fn text_width(text: &str, scale: usize) -> usize {
    text.chars().count() * CELL * scale
}

/// The height of a line of text.
pub fn text_height(scale: usize) -> usize {
    CELL * scale
}

/// Draws `text` with its top left corner at `(x, y)`; characters outside ASCII are drawn as
/// `?`.
pub fn draw_text(image: &mut Image, x: f64, y: f64, text: &str, scale: usize, colour: [u8; 3]) {
    let (x, y) = (x.round(), y.round());
    for (i, c) in text.chars().enumerate() {
        let code = if c.is_ascii() { c as usize } else { '?' as usize };
        let glyph = font8x8::legacy::BASIC_LEGACY[code];
        let left = x + (i * CELL * scale) as f64;
        for (row, bits) in glyph.iter().enumerate() {
            for col in 0..CELL {
                // Bit 0 is the leftmost pixel of a row.
                if bits >> col & 1 == 1 {
                    let (px, py) = (left + (col * scale) as f64, y + (row * scale) as f64);
                    image.fill_rect(px, py, px + scale as f64, py + scale as f64, colour);
                }
            }
        }
    }
}
