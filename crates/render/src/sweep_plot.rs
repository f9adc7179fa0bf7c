//! The density sweep of `lumen validate` as a log-log SVG plot, like the paper's Figure 10:
//! centerline error in % of the tube radius against the triangle count, one series per
//! method.

use std::fmt::Write;

use crate::colormap::hex;
use crate::svg::escape;

/// One method's errors over the sweep.
#[derive(Clone, Debug)]
pub struct Series {
    /// The legend's name for it.
    pub name: String,
    /// Its colour.
    pub colour: [u8; 3],
    /// Per mesh: triangle count, mean error and 95th percentile error (both in % of r).
    pub points: Vec<[f64; 3]>,
}

const WIDTH: f64 = 960.0;
const HEIGHT: f64 = 500.0;
/// The plot area's left, top, right and bottom edges; the legend goes right of it, clear of
/// the data.
const LEFT: f64 = 84.0;
const TOP: f64 = 48.0;
const RIGHT: f64 = WIDTH - 220.0;
const BOTTOM: f64 = HEIGHT - 64.0;

/// The plot, titled `title`: per series a solid line through the mean errors and a dashed
/// one through the 95th percentiles, on log axes spanning whole decades.
pub fn sweep_svg(title: &str, series: &[Series]) -> String {
    let values = |i: usize| series.iter().flat_map(move |s| s.points.iter().map(move |p| p[i]));
    let xs = decades(values(0));
    let ys = decades(values(1).chain(values(2)));
    let x_of = |v: f64| LEFT + (v.log10() - xs.0) / (xs.1 - xs.0) * (RIGHT - LEFT);
    let y_of = |v: f64| BOTTOM - (v.log10() - ys.0) / (ys.1 - ys.0) * (BOTTOM - TOP);

    let mut s = String::new();
    let _ = writeln!(
        s,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="Helvetica, Arial, sans-serif" font-size="13" fill="#222">"##
    );
    let _ = writeln!(s, r#"<rect width="{WIDTH}" height="{HEIGHT}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="24" text-anchor="middle" font-size="15">{}</text>"#,
        WIDTH / 2.0,
        escape(title)
    );
    // Grid and ticks: a line per decade, short ticks at 2..9 times it.
    s.push_str(r##"<g class="axes" stroke="#222" stroke-width="1">"##);
    s.push('\n');
    for (lo, hi, horizontal) in [(xs.0, xs.1, true), (ys.0, ys.1, false)] {
        for decade in lo as i32..=hi as i32 {
            for m in 1..10 {
                let v = m as f64 * 10f64.powi(decade);
                if v.log10() > hi + 1e-9 {
                    break;
                }
                let major = m == 1;
                let len = if major { 7.0 } else { 4.0 };
                if horizontal {
                    let x = x_of(v);
                    if major {
                        grid(&mut s, x, TOP, x, BOTTOM);
                    }
                    let _ = writeln!(
                        s,
                        r#"<line x1="{x:.1}" y1="{BOTTOM}" x2="{x:.1}" y2="{:.1}"/>"#,
                        BOTTOM + len
                    );
                } else {
                    let y = y_of(v);
                    if major {
                        grid(&mut s, LEFT, y, RIGHT, y);
                    }
                    let _ = writeln!(
                        s,
                        r#"<line x1="{:.1}" y1="{y:.1}" x2="{LEFT}" y2="{y:.1}"/>"#,
                        LEFT - len
                    );
                }
            }
        }
    }
    let _ = writeln!(
        s,
        r#"<rect x="{LEFT}" y="{TOP}" width="{:.1}" height="{:.1}" fill="none"/></g>"#,
        RIGHT - LEFT,
        BOTTOM - TOP
    );
    for decade in xs.0 as i32..=xs.1 as i32 {
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            x_of(10f64.powi(decade)),
            BOTTOM + 24.0,
            count_label(decade)
        );
    }
    for decade in ys.0 as i32..=ys.1 as i32 {
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end" dominant-baseline="middle">{}</text>"#,
            LEFT - 10.0,
            y_of(10f64.powi(decade)),
            percent_label(decade)
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">triangles</text>"#,
        (LEFT + RIGHT) / 2.0,
        HEIGHT - 18.0
    );
    let _ = writeln!(
        s,
        r#"<text transform="translate(22 {:.1}) rotate(-90)" text-anchor="middle">error (% of r)</text>"#,
        (TOP + BOTTOM) / 2.0
    );

    for sr in series {
        let colour = hex(sr.colour);
        let _ = writeln!(s, r#"<g class="series" data-name="{}">"#, escape(&sr.name));
        for (i, dash) in [(1, ""), (2, r#" stroke-dasharray="6 4""#)] {
            let points: Vec<String> = sr
                .points
                .iter()
                .filter(|p| p[0] > 0.0 && p[i] > 0.0)
                .map(|p| format!("{:.1},{:.1}", x_of(p[0]), y_of(p[i])))
                .collect();
            let _ = writeln!(
                s,
                r#"<polyline fill="none" stroke="{colour}" stroke-width="2"{dash} points="{}"/>"#,
                points.join(" ")
            );
        }
        for p in sr.points.iter().filter(|p| p[0] > 0.0 && p[1] > 0.0) {
            let _ = writeln!(
                s,
                r#"<circle cx="{:.1}" cy="{:.1}" r="3.5" fill="{colour}"/>"#,
                x_of(p[0]),
                y_of(p[1])
            );
        }
        s.push_str("</g>\n");
    }
    legend(&mut s, series);
    s.push_str("</svg>\n");
    s
}

fn grid(s: &mut String, x1: f64, y1: f64, x2: f64, y2: f64) {
    let _ = writeln!(
        s,
        r##"<line x1="{x1:.1}" y1="{y1:.1}" x2="{x2:.1}" y2="{y2:.1}" stroke="#ddd"/>"##
    );
}

/// The series' names and line styles, right of the plot's top.
fn legend(s: &mut String, series: &[Series]) {
    let rows: Vec<(String, String, &str)> = series
        .iter()
        .map(|sr| (escape(&sr.name), hex(sr.colour), ""))
        .chain([
            ("mean".to_string(), "#222".to_string(), ""),
            ("95th percentile".to_string(), "#222".to_string(), r#" stroke-dasharray="6 4""#),
        ])
        .collect();
    let (w, line) = (190.0, 20.0);
    let (x, y) = (RIGHT + 16.0, TOP);
    let _ = writeln!(
        s,
        r##"<g class="legend"><rect x="{x:.1}" y="{y:.1}" width="{w}" height="{:.1}" fill="white" stroke="#999"/>"##,
        rows.len() as f64 * line + 8.0
    );
    for (i, (name, colour, dash)) in rows.iter().enumerate() {
        let ly = y + 4.0 + line * (i as f64 + 0.5);
        let _ = writeln!(
            s,
            r#"<line x1="{:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{colour}" stroke-width="2"{dash}/>"#,
            x + 10.0,
            x + 40.0
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{ly:.1}" dominant-baseline="middle">{name}</text>"#,
            x + 50.0
        );
    }
    s.push_str("</g>\n");
}

/// The whole decades (as powers of ten) that contain every positive value, give or take a
/// few percent; one decade above 1 if there is none.
fn decades(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| *v > 0.0 && v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if lo > hi {
        return (0.0, 1.0);
    }
    // A value a few percent past a decade (a mesh of 1.02M triangles) does not open another.
    const SLACK: f64 = 0.02;
    let (a, b) = ((lo.log10() + SLACK).floor(), (hi.log10() - SLACK).ceil());
    (a, if b > a { b } else { a + 1.0 })
}

/// `1k`, `10k`, `1M` for 10^3, 10^4, 10^6.
fn count_label(decade: i32) -> String {
    match decade {
        d if d >= 9 => format!("{}G", 10i64.pow(d as u32 - 9)),
        d if d >= 6 => format!("{}M", 10i64.pow(d as u32 - 6)),
        d if d >= 3 => format!("{}k", 10i64.pow(d as u32 - 3)),
        d if d >= 0 => 10i64.pow(d as u32).to_string(),
        d => format!("1e{d}"),
    }
}

/// `0.01`, `1`, `100` for 10^-2, 10^0, 10^2.
fn percent_label(decade: i32) -> String {
    if decade >= 0 {
        10i64.pow(decade as u32).to_string()
    } else {
        format!("{:.*}", (-decade) as usize, 10f64.powi(decade))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_and_decades() {
        assert_eq!(count_label(3), "1k");
        assert_eq!(count_label(6), "1M");
        assert_eq!(count_label(5), "100k");
        assert_eq!(percent_label(-2), "0.01");
        assert_eq!(percent_label(1), "10");
        assert_eq!(decades([5000.0, 1e6].into_iter()), (3.0, 6.0));
        assert_eq!(decades([0.018, 25.0].into_iter()), (-2.0, 2.0));
        assert_eq!(decades([10.0].into_iter()), (1.0, 2.0));
        assert_eq!(decades([4736.0, 1_020_139.0].into_iter()), (3.0, 6.0));
        assert_eq!(decades(std::iter::empty()), (0.0, 1.0));
    }

    #[test]
    fn one_group_per_series() {
        let series = [
            Series {
                name: "paper".into(),
                colour: [200, 0, 0],
                points: vec![[5e3, 14.7, 25.2], [1e4, 11.9, 23.0]],
            },
            Series {
                name: "planar <default>".into(),
                colour: [0, 0, 200],
                points: vec![[5e3, 0.05, 0.12], [1e4, 0.03, 0.07]],
            },
        ];
        let svg = sweep_svg("sweep", &series);
        assert!(svg.starts_with("<svg"));
        assert_eq!(svg.matches(r#"<g class="series""#).count(), 2);
        assert!(svg.contains("planar &lt;default&gt;"));
        assert!(svg.trim_end().ends_with("</svg>"));
    }
}
