//! An RGB raster and the few drawing operations figures need.

/// An 8-bit RGB image, rows top to bottom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// `width * height` pixels, row after row.
    pub pixels: Vec<[u8; 3]>,
}

impl Image {
    /// An image of one colour.
    pub fn filled(width: usize, height: usize, colour: [u8; 3]) -> Self {
        Self { width, height, pixels: vec![colour; width * height] }
    }

    /// The pixel at column `x`, row `y`.
    #[cfg(test)]
    pub fn pixel(&self, x: usize, y: usize) -> [u8; 3] {
        self.pixels[y * self.width + x]
    }

    /// Paints the rectangle `[x0, x1) × [y0, y1)` (clipped to the image).
    pub fn fill_rect(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, colour: [u8; 3]) {
        let (xa, xb) = (self.clip_x(x0), self.clip_x(x1));
        for y in self.clip_y(y0)..self.clip_y(y1) {
            self.pixels[y * self.width + xa..y * self.width + xb].fill(colour);
        }
    }

    /// Paints the points within `half_width` of the segment `a`-`b` (a capsule, so that
    /// consecutive segments join round), in the colour `colour(t)` of the nearest point
    /// `a + t (b - a)`.
    pub fn capsule(
        &mut self,
        a: [f64; 2],
        b: [f64; 2],
        half_width: f64,
        colour: impl Fn(f64) -> [u8; 3],
    ) {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dy * dy;
        let (x0, x1) = (a[0].min(b[0]) - half_width, a[0].max(b[0]) + half_width);
        let (y0, y1) = (a[1].min(b[1]) - half_width, a[1].max(b[1]) + half_width);
        let r2 = half_width * half_width;
        for y in self.clip_y(y0)..self.clip_y(y1 + 1.0) {
            let py = y as f64 + 0.5;
            for x in self.clip_x(x0)..self.clip_x(x1 + 1.0) {
                let px = x as f64 + 0.5;
                let t = if len2 > 0.0 {
                    (((px - a[0]) * dx + (py - a[1]) * dy) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let (ex, ey) = (px - a[0] - t * dx, py - a[1] - t * dy);
                if ex * ex + ey * ey <= r2 {
                    self.pixels[y * self.width + x] = colour(t);
                }
            }
        }
    }

    /// The image `factor` times smaller, each pixel the mean of a `factor × factor` block:
    /// drawing at a multiple of the size and shrinking smooths the edges.
    pub fn downsampled(&self, factor: usize) -> Image {
        let (width, height) = (self.width / factor, self.height / factor);
        let n = (factor * factor) as u32;
        let mut pixels = Vec::with_capacity(width * height);
        for y in 0..height {
            for x in 0..width {
                let mut sum = [0u32; 3];
                for sy in 0..factor {
                    let row = (y * factor + sy) * self.width + x * factor;
                    for p in &self.pixels[row..row + factor] {
                        for c in 0..3 {
                            sum[c] += p[c] as u32;
                        }
                    }
                }
                pixels.push(sum.map(|s| ((s + n / 2) / n) as u8));
            }
        }
        Image { width, height, pixels }
    }

    fn clip_x(&self, x: f64) -> usize {
        x.clamp(0.0, self.width as f64) as usize
    }

    fn clip_y(&self, y: f64) -> usize {
        y.clamp(0.0, self.height as f64) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn capsule_covers_its_segment_and_not_beyond() {
        let mut im = Image::filled(20, 10, [255; 3]);
        im.capsule([3.0, 5.0], [16.0, 5.0], 1.5, |t| [(t * 255.0) as u8, 0, 0]);
        assert_eq!(im.pixel(2, 4), [0, 0, 0]);
        assert_eq!(im.pixel(16, 5)[0], 255);
        assert_eq!(im.pixel(10, 1), [255; 3]);
        assert_eq!(im.pixel(19, 5), [255; 3]);
    }

    #[test]
    fn downsampling_averages_blocks() {
        let mut im = Image::filled(4, 2, [0; 3]);
        im.fill_rect(0.0, 0.0, 1.0, 2.0, [200; 3]);
        let small = im.downsampled(2);
        assert_eq!((small.width, small.height), (2, 1));
        assert_eq!(small.pixels, vec![[100; 3], [0; 3]]);
    }
}
