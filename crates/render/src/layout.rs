//! Where things go in a figure: three panels side by side at one scale, titles above them,
//! the colour bar and scale bar below.

use crate::error::RenderError;
use crate::font::{text_height, text_width};
use crate::view::View;

/// The narrowest figure, in pixels: below it the labels no longer fit.
pub const MIN_WIDTH: usize = 300;
/// The widest figure, in pixels (the rasteriser keeps a 32 MiB buffer per 1000 of width).
pub const MAX_WIDTH: usize = 8000;

/// The height of the panels at most, as a fraction of the width: a tall thin mesh is drawn
/// smaller rather than as a strip.
const MAX_PANEL_HEIGHT: f64 = 0.8;

/// One panel: its view and the map from the view's (right, up) to figure pixels.
#[derive(Clone, Copy, Debug)]
pub struct Panel {
    /// What it shows.
    pub view: View,
    /// Left edge of the panel, in pixels (the title starts here).
    pub left: f64,
    /// Width of the panel, in pixels.
    pub width: f64,
    /// Pixel column of right = 0.
    pub origin_x: f64,
    /// Pixel row of up = 0.
    pub origin_y: f64,
}

/// The geometry of a figure of three views of a bounding box.
#[derive(Clone, Debug)]
pub struct Layout {
    /// Figure width in pixels.
    pub width: usize,
    /// Figure height in pixels.
    pub height: usize,
    /// Pixels per unit of length, the same in every panel.
    pub scale: f64,
    /// The panels, left to right.
    pub panels: [Panel; 3],
    /// Top of the panel titles.
    pub title_top: f64,
    /// Top of the band below the panels that holds the legend.
    pub legend_top: f64,
    /// Pixels per font pixel of the bitmap labels.
    pub text_scale: usize,
    /// Outer margin, in pixels.
    pub margin: f64,
    /// Width of the centerline's coloured line, in pixels.
    pub line_width: f64,
    /// The bounding box's smallest and largest corner.
    pub bounds: ([f64; 3], [f64; 3]),
}

impl Layout {
    /// Lays out a figure `width` pixels wide showing the box `lo`..`hi`.
    pub fn new(width: usize, lo: [f64; 3], hi: [f64; 3]) -> Result<Self, RenderError> {
        if !(MIN_WIDTH..=MAX_WIDTH).contains(&width) {
            return Err(RenderError::Width { width, min: MIN_WIDTH, max: MAX_WIDTH });
        }
        let w = width as f64;
        let text_scale = ((w / 900.0).round() as usize).max(1);
        let glyph = text_height(text_scale) as f64;
        let margin = (w / 60.0).max(8.0).round();
        let gap = margin;
        let line_width = (w / 300.0).max(2.0);
        // Room inside a panel for the centerline's outline where it reaches the box's edge.
        let pad = line_width;

        // A flat mesh still gets some extent in every direction.
        let size = [0, 1, 2].map(|i| hi[i] - lo[i]);
        let floor = size.iter().cloned().fold(0.0, f64::max).max(1e-9) * 1e-3;
        let size = size.map(|s| s.max(floor));
        let extents = View::ALL.map(|v| {
            let e = v.project(size).map(f64::abs);
            (e[0], e[1])
        });
        // A title and some space before the next one.
        let titles = View::ALL
            .map(|v| (text_width(v.title(), text_scale) + 2 * text_height(text_scale)) as f64);

        // Panels take the width their content needs at the common scale, or their title's
        // if wider; solving for the scale with the title-wide ones fixed.
        let available = w - 2.0 * margin - 2.0 * gap;
        let mut scale = available / extents.iter().map(|e| e.0 + 2.0 * pad).sum::<f64>();
        for _ in 0..3 {
            let narrow: Vec<bool> =
                (0..3).map(|i| extents[i].0 * scale + 2.0 * pad < titles[i]).collect();
            let fixed: f64 = (0..3).filter(|&i| narrow[i]).map(|i| titles[i]).sum();
            let content: f64 = (0..3).filter(|&i| !narrow[i]).map(|i| extents[i].0).sum();
            let pads = 2.0 * pad * narrow.iter().filter(|n| !**n).count() as f64;
            if content > 0.0 {
                scale = ((available - fixed - pads) / content).max(1e-12);
            }
        }
        let tallest = extents.iter().map(|e| e.1).fold(0.0, f64::max);
        scale = scale.min(MAX_PANEL_HEIGHT * w / tallest);

        let widths: [f64; 3] =
            std::array::from_fn(|i| (extents[i].0 * scale + 2.0 * pad).max(titles[i]));
        // What the height cap left over goes evenly into the margins and gaps.
        let spare = (available - widths.iter().sum::<f64>()).max(0.0) / 4.0;
        let title_top = (margin / 2.0).round();
        let panels_top = title_top + glyph + margin / 2.0;
        let panel_height = tallest * scale + 2.0 * pad;
        let mut left = margin + spare;
        let panels = std::array::from_fn(|i| {
            let view = View::ALL[i];
            let (eu, ev) = extents[i];
            // The box's projected corner of least right and most up, centred in the panel.
            let p = [lo, hi].map(|c| view.project(c));
            let (umin, vmax) = (p[0][0].min(p[1][0]), p[0][1].max(p[1][1]));
            let panel = Panel {
                view,
                left,
                width: widths[i],
                origin_x: left + (widths[i] - eu * scale) / 2.0 - umin * scale,
                origin_y: panels_top + (panel_height - ev * scale) / 2.0 + vmax * scale,
            };
            left += widths[i] + gap + spare;
            panel
        });
        let panels_bottom = panels_top + panel_height;
        let legend_top = panels_bottom + margin / 2.0;
        // Label row, bar, tick labels, caption (see `Legend`).
        let legend_height = 6.5 * glyph + margin / 2.0;
        let height = (legend_top + legend_height).ceil() as usize;
        Ok(Self {
            width,
            height,
            scale,
            panels,
            title_top,
            legend_top,
            text_scale,
            margin,
            line_width,
            bounds: (lo, hi),
        })
    }

    /// Where `p` falls in `panel`: pixel column, pixel row, and depth (towards the viewer).
    #[inline]
    pub fn to_pixel(&self, panel: &Panel, p: [f64; 3]) -> [f64; 3] {
        let [u, v, d] = panel.view.project(p);
        [panel.origin_x + u * self.scale, panel.origin_y - v * self.scale, d]
    }

    /// The length of the box's diagonal.
    pub fn diagonal(&self) -> f64 {
        let (lo, hi) = self.bounds;
        (0..3).map(|i| (hi[i] - lo[i]).powi(2)).sum::<f64>().sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panels_fit_side_by_side_and_hold_the_box() {
        let (lo, hi) = ([-30.0, -30.0, 0.0], [30.0, 30.0, 150.0]);
        let layout = Layout::new(1800, lo, hi).unwrap();
        assert_eq!(layout.width, 1800);
        let mut right_edge = 0.0;
        for panel in &layout.panels {
            assert!(panel.left >= right_edge);
            right_edge = panel.left + panel.width;
            for corner in [lo, hi, [lo[0], hi[1], lo[2]], [hi[0], lo[1], hi[2]]] {
                let [x, y, _] = layout.to_pixel(panel, corner);
                assert!(x >= panel.left - 1e-6 && x <= right_edge + 1e-6, "{panel:?}: {x}");
                assert!(y > layout.title_top + 8.0 && y < layout.legend_top);
            }
        }
        assert!(right_edge <= 1800.0 - layout.margin + 1e-6);
        assert!(layout.legend_top < layout.height as f64);
    }

    #[test]
    fn flat_and_tall_boxes_and_bad_widths() {
        assert!(Layout::new(600, [0.0; 3], [10.0, 10.0, 0.0]).is_ok());
        let tall = Layout::new(1000, [0.0; 3], [1.0, 1000.0, 1.0]).unwrap();
        assert!(tall.legend_top - tall.title_top <= 0.8 * 1000.0 + 60.0);
        assert!(matches!(Layout::new(10, [0.0; 3], [1.0; 3]), Err(RenderError::Width { .. })));
    }
}
