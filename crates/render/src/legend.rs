//! The colour bar of the radius and the scale bar, placed in the band under the panels.

use crate::colormap::viridis;
use crate::font::{draw_text, text_height, text_width};
use crate::image::Image;
use crate::layout::Layout;

/// Ink for labels and bars.
pub const INK: [u8; 3] = [34, 34, 34];

/// The colour bar: a gradient from `lo` to `hi`, labelled at its ends and middle.
#[derive(Clone, Debug)]
pub struct ColourBar {
    /// Its rectangle: left, top, width, height in pixels.
    pub rect: [f64; 4],
    /// The radius at its left and right ends.
    pub range: (f64, f64),
    /// Tick labels and their pixel columns.
    pub ticks: Vec<(f64, String)>,
    /// Top of the tick labels.
    pub ticks_top: f64,
    /// The title above the bar and its top left corner.
    pub title: (String, [f64; 2]),
}

/// What the legend holds and where.
#[derive(Clone, Debug)]
pub struct Legend {
    /// The colour bar, if the centerline has radii that vary.
    pub colour_bar: Option<ColourBar>,
    /// The scale bar: left, top, width, height in pixels.
    pub scale_bar: [f64; 4],
    /// The scale bar's label and its top left corner.
    pub scale_label: (String, [f64; 2]),
    /// A line of text in the middle of the band (the input's name), and its top left corner.
    pub caption: Option<(String, [f64; 2])>,
    /// Line height of the labels.
    pub glyph: f64,
}

impl Legend {
    /// The legend of a figure whose centerline's radii span `radii` (`None`: no colour
    /// bar), lengths in `units`.
    pub fn new(layout: &Layout, radii: Option<(f64, f64)>, units: &str, caption: &str) -> Self {
        let k = layout.text_scale;
        let glyph = text_height(k) as f64;
        let top = layout.legend_top;
        let left = layout.panels[0].left;
        let bar_top = top + 1.5 * glyph;
        let colour_bar = radii.map(|range| {
            let width = (layout.width as f64 / 4.0).round();
            let rect = [left, bar_top, width, 1.5 * glyph];
            let (lo, hi) = range;
            let decimals = decimals(lo.abs().max(hi.abs()));
            let ticks = [0.0, 0.5, 1.0]
                .map(|t| (left + t * width, format!("{:.*}", decimals, lo + t * (hi - lo))))
                .to_vec();
            let title = (format!("centerline radius ({units})"), [left, top]);
            ColourBar { rect, range, ticks, ticks_top: bar_top + 2.0 * glyph, title }
        });
        let right = layout.width as f64 - layout.margin;
        let length = round_length(layout.width as f64 / 8.0 / layout.scale);
        let pixels = length * layout.scale;
        let scale_bar = [right - pixels, bar_top, pixels, 0.5 * glyph];
        let label = format!("{} {units}", format_length(length));
        let label_left = right - pixels / 2.0 - text_width(&label, k) as f64 / 2.0;
        let scale_label = (label, [label_left.min(right - text_width("0", k) as f64), top]);
        let caption = (!caption.is_empty()).then(|| {
            let x = (layout.width as f64 - text_width(caption, k) as f64) / 2.0;
            (caption.to_string(), [x.max(left), bar_top + 3.5 * glyph])
        });
        Self { colour_bar, scale_bar, scale_label, caption, glyph }
    }

    /// Where `r` falls on the colour scale, 0 to 1.
    pub fn position(&self, r: f64) -> f64 {
        match &self.colour_bar {
            Some(ColourBar { range: (lo, hi), .. }) if hi > lo => (r - lo) / (hi - lo),
            _ => 0.5,
        }
    }

    /// Paints the legend into a PNG figure.
    pub fn paint(&self, image: &mut Image, text_scale: usize) {
        if let Some(bar) = &self.colour_bar {
            let [x, y, w, h] = bar.rect;
            for i in 0..w as usize {
                let t = (i as f64 + 0.5) / w;
                image.fill_rect(x + i as f64, y, x + i as f64 + 1.0, y + h, viridis(t));
            }
            frame(image, bar.rect);
            for (i, (tx, label)) in bar.ticks.iter().enumerate() {
                image.fill_rect(tx - 1.0, y + h, tx + 1.0, y + h + self.glyph / 3.0, INK);
                let anchor = tick_anchor(i, bar.ticks.len());
                let lx = tx - anchor * text_width(label, text_scale) as f64;
                draw_text(image, lx, bar.ticks_top, label, text_scale, INK);
            }
            let (title, [tx, ty]) = &bar.title;
            draw_text(image, *tx, *ty, title, text_scale, INK);
        }
        let [x, y, w, h] = self.scale_bar;
        image.fill_rect(x, y, x + w, y + h, INK);
        // End ticks, so the bar's ends are read as the measure.
        for end in [x, x + w - 2.0] {
            image.fill_rect(end, y - h, end + 2.0, y + 2.0 * h, INK);
        }
        let (label, [lx, ly]) = &self.scale_label;
        draw_text(image, *lx, *ly, label, text_scale, INK);
        if let Some((caption, [cx, cy])) = &self.caption {
            draw_text(image, *cx, *cy, caption, text_scale, INK);
        }
    }
}

/// Where a tick's label sits on it, as a fraction of the label's width: the end labels
/// inside the bar's span, the others centred.
pub fn tick_anchor(i: usize, count: usize) -> f64 {
    match i {
        0 => 0.0,
        i if i + 1 == count => 1.0,
        _ => 0.5,
    }
}

/// A one-pixel frame just outside `rect`.
fn frame(image: &mut Image, [x, y, w, h]: [f64; 4]) {
    image.fill_rect(x - 1.0, y - 1.0, x + w + 1.0, y, INK);
    image.fill_rect(x - 1.0, y + h, x + w + 1.0, y + h + 1.0, INK);
    image.fill_rect(x - 1.0, y, x, y + h, INK);
    image.fill_rect(x + w, y, x + w + 1.0, y + h, INK);
}

/// Decimals that show about three significant digits of numbers up to `magnitude`.
pub fn decimals(magnitude: f64) -> usize {
    if magnitude.is_nan() || magnitude <= 0.0 {
        return 2;
    }
    (2 - magnitude.log10().floor() as i64).clamp(0, 6) as usize
}

/// The largest 1, 2 or 5 times a power of ten that is at most `at_most`.
pub fn round_length(at_most: f64) -> f64 {
    if !at_most.is_finite() || at_most <= 0.0 {
        return 1.0;
    }
    let power = 10f64.powf(at_most.log10().floor());
    let mantissa = at_most / power;
    let m = if mantissa >= 5.0 {
        5.0
    } else if mantissa >= 2.0 {
        2.0
    } else {
        1.0
    };
    m * power
}

/// A round length without trailing zeros: `20`, `0.5`.
pub fn format_length(length: f64) -> String {
    let s = format!("{length:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_lengths() {
        assert_eq!(round_length(37.0), 20.0);
        assert_eq!(round_length(50.0), 50.0);
        assert_eq!(round_length(9.99), 5.0);
        assert_eq!(round_length(0.13), 0.1);
        assert_eq!(format_length(round_length(0.31)), "0.2");
        assert_eq!(format_length(100.0), "100");
        assert_eq!((decimals(18.7), decimals(5.03), decimals(150.0)), (1, 2, 0));
    }
}
