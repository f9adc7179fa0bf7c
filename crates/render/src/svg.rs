//! SVG figures written by hand: the render figure and the pieces the sweep plot shares.

use std::fmt::Write;

use crate::branches::Branches;
use crate::colormap::{hex, viridis, viridis_stops};
use crate::layout::Layout;
use crate::legend::Legend;
use crate::legend::{tick_anchor, INK};

/// Segments whose colours fall in the same of this many bins are drawn as one polyline.
const COLOUR_BINS: f64 = 64.0;

/// The SVG figure: `surface_png` (the shaded surface, the layout's size) as the background,
/// and over it each panel's title, the centerline (per branch one dark `outline` polyline,
/// then polylines of one colour each along it), the colour bar and the scale bar.
pub fn figure(layout: &Layout, legend: &Legend, branches: &Branches, surface_png: &[u8]) -> String {
    let (w, h) = (layout.width, layout.height);
    let font = legend.glyph;
    let ink = hex(INK);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="Helvetica, Arial, sans-serif" font-size="{font}" fill="{ink}">"#
    );
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<image x="0" y="0" width="{w}" height="{h}" xlink:href="data:image/png;base64,{}"/>"#,
        base64(surface_png)
    );
    for panel in &layout.panels {
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}">{}</text>"#,
            panel.left,
            baseline(layout.title_top, font),
            escape(panel.view.title())
        );
    }
    centerline(&mut s, layout, legend, branches);
    legend_svg(&mut s, legend);
    s.push_str("</svg>\n");
    s
}

fn centerline(s: &mut String, layout: &Layout, legend: &Legend, branches: &Branches) {
    let width = layout.line_width;
    let outline = width + 2.0 * (0.3 * width).max(1.0);
    for panel in &layout.panels {
        let _ = writeln!(
            s,
            r#"<g class="centerline" data-view="{:?}" fill="none" stroke-linecap="round" stroke-linejoin="round">"#,
            panel.view
        );
        let pixel = |p: [f64; 3]| {
            let [x, y, _] = layout.to_pixel(panel, p);
            format!("{x:.1},{y:.1}")
        };
        for b in 0..branches.len() {
            let (points, _) = branches.branch(b);
            let list: Vec<String> = points.iter().map(|&p| pixel(p)).collect();
            let _ = writeln!(
                s,
                r#"<polyline class="outline" data-branch="{b}" stroke="{}" stroke-width="{outline:.1}" points="{}"/>"#,
                hex(INK),
                list.join(" ")
            );
        }
        for b in 0..branches.len() {
            let (points, radii) = branches.branch(b);
            // Runs of segments whose mean radius falls in one colour bin.
            let bin = |i: usize| {
                let r = 0.5 * (radii[i] + radii[(i + 1).min(points.len() - 1)]);
                (legend.position(r).clamp(0.0, 1.0) * (COLOUR_BINS - 1.0)).round()
            };
            let segments = points.len().saturating_sub(1).max(1);
            let mut start = 0;
            while start < segments {
                let level = bin(start);
                let mut end = start + 1;
                while end < segments && bin(end) == level {
                    end += 1;
                }
                let run: Vec<String> =
                    points[start..=end.min(points.len() - 1)].iter().map(|&p| pixel(p)).collect();
                let _ = writeln!(
                    s,
                    r#"<polyline class="radius" data-branch="{b}" stroke="{}" stroke-width="{width:.1}" points="{}"/>"#,
                    hex(viridis(level / (COLOUR_BINS - 1.0))),
                    run.join(" ")
                );
                start = end;
            }
        }
        s.push_str("</g>\n");
    }
}

fn legend_svg(s: &mut String, legend: &Legend) {
    let ink = hex(INK);
    let glyph = legend.glyph;
    if let Some(bar) = &legend.colour_bar {
        s.push_str(r#"<defs><linearGradient id="viridis" x1="0" x2="1" y1="0" y2="0">"#);
        for (t, c) in viridis_stops() {
            let _ = write!(s, r#"<stop offset="{t:.3}" stop-color="{}"/>"#, hex(c));
        }
        s.push_str("</linearGradient></defs>\n");
        let [x, y, w, h] = bar.rect;
        let _ = writeln!(
            s,
            r#"<rect x="{x:.1}" y="{y:.1}" width="{w:.1}" height="{h:.1}" fill="url(#viridis)" stroke="{ink}"/>"#
        );
        for (i, (tx, label)) in bar.ticks.iter().enumerate() {
            let _ = writeln!(
                s,
                r#"<line x1="{tx:.1}" y1="{:.1}" x2="{tx:.1}" y2="{:.1}" stroke="{ink}" stroke-width="2"/>"#,
                y + h,
                y + h + glyph / 3.0
            );
            let anchor =
                ["start", "middle", "end"][(2.0 * tick_anchor(i, bar.ticks.len())) as usize];
            let _ = writeln!(
                s,
                r#"<text x="{tx:.1}" y="{:.1}" text-anchor="{anchor}">{}</text>"#,
                baseline(bar.ticks_top, glyph),
                escape(label)
            );
        }
        let (title, [tx, ty]) = &bar.title;
        let _ = writeln!(
            s,
            r#"<text x="{tx:.1}" y="{:.1}">{}</text>"#,
            baseline(*ty, glyph),
            escape(title)
        );
    }
    let [x, y, w, h] = legend.scale_bar;
    let _ = writeln!(
        s,
        r#"<g class="scale-bar"><rect x="{x:.1}" y="{y:.1}" width="{w:.1}" height="{h:.1}" fill="{ink}"/>"#
    );
    for end in [x, x + w - 2.0] {
        let _ = writeln!(
            s,
            r#"<rect x="{end:.1}" y="{:.1}" width="2" height="{:.1}" fill="{ink}"/>"#,
            y - h,
            3.0 * h
        );
    }
    let (label, [_, ly]) = &legend.scale_label;
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text></g>"#,
        x + w / 2.0,
        baseline(*ly, glyph),
        escape(label)
    );
    if let Some((caption, [_, cy])) = &legend.caption {
        let _ = writeln!(
            s,
            r#"<text x="50%" y="{:.1}" text-anchor="middle">{}</text>"#,
            baseline(*cy, glyph),
            escape(caption)
        );
    }
}

/// The baseline of text of size `font` whose top is at `top` (the PNG figure's labels are
/// placed by their top; not every renderer honours `dominant-baseline`).
fn baseline(top: f64, font: f64) -> f64 {
    top + 0.85 * font
}

/// Text with the characters XML reserves escaped.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

/// Standard base64 with padding, for the embedded image (a dozen lines rather than a
/// dependency).
pub(crate) fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for group in bytes.chunks(3) {
        let n = group.iter().enumerate().fold(0u32, |n, (i, &b)| n | (b as u32) << (16 - 8 * i));
        for i in 0..4 {
            if i <= group.len() {
                out.push(ALPHABET[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_of_the_rfc_4648_examples() {
        let cases =
            [("", ""), ("f", "Zg=="), ("fo", "Zm8="), ("foo", "Zm9v"), ("foobar", "Zm9vYmFy")];
        for (plain, encoded) in cases {
            assert_eq!(base64(plain.as_bytes()), encoded);
        }
    }

    #[test]
    fn escapes_markup() {
        assert_eq!(escape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
    }
}
