//! `lumen render` and `lumen validate --plot` end to end: the pictures are decoded and
//! their pixels checked.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use lumen_synth::{irregular_helix, HelixParams};

fn lumen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lumen")).args(args).output().expect("running lumen")
}

fn ok(out: &Output) {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lumen-render-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn s(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// A 20k-triangle irregular helix (x, y in -30..30, z in 0..151) and its extracted
/// centerline CSV; made once per name.
fn helix(name: &str) -> (PathBuf, PathBuf) {
    let mesh = scratch(&format!("{name}.ply"));
    let csv = scratch(&format!("{name}.csv"));
    let tube =
        irregular_helix(&HelixParams { triangles: 20_000, ..HelixParams::default() }).unwrap();
    lumen_io::write_mesh(&mesh, &tube.mesh).unwrap();
    ok(&lumen(&["extract", s(&mesh), "-o", s(&csv), "-q"]));
    (mesh, csv)
}

/// A decoded RGB image.
struct Picture {
    width: usize,
    height: usize,
    pixels: Vec<[u8; 3]>,
}

fn decode(path: &Path) -> Picture {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut reader = png::Decoder::new(file).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    let pixels = buf[..info.buffer_size()].chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    Picture { width: info.width as usize, height: info.height as usize, pixels }
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Kind {
    Background,
    /// The grey shaded surface (and its outlines).
    Surface,
    /// A colour of the radius colormap: the centerline (or the colour bar).
    Colour,
    /// Text, the centerline's outline, the scale bar (all drawn in (34, 34, 34)).
    Dark,
}

fn kind([r, g, b]: [u8; 3]) -> Kind {
    let (hi, lo) = (r.max(g).max(b) as i32, r.min(g).min(b) as i32);
    let mean = (r as i32 + g as i32 + b as i32) / 3;
    if (r, g, b) == (255, 255, 255) {
        Kind::Background
    } else if hi - lo >= 70 {
        Kind::Colour
    } else if hi - lo < 45 && mean >= 45 {
        Kind::Surface
    } else {
        Kind::Dark
    }
}

impl Picture {
    fn kind(&self, x: usize, y: usize) -> Kind {
        kind(self.pixels[y * self.width + x])
    }

    /// The panels' rows (those holding surface) and each panel's columns: runs of columns
    /// with surface, split where 10 or more columns have none.
    fn panels(&self) -> ((usize, usize), Vec<(usize, usize)>) {
        let rows: Vec<usize> = (0..self.height)
            .filter(|&y| (0..self.width).any(|x| self.kind(x, y) == Kind::Surface))
            .collect();
        let (top, bottom) = (rows[0], *rows.last().unwrap());
        let columns: Vec<usize> = (0..self.width)
            .filter(|&x| (top..=bottom).any(|y| self.kind(x, y) == Kind::Surface))
            .collect();
        let mut panels = vec![(columns[0], columns[0])];
        for &x in &columns[1..] {
            let last = panels.last_mut().unwrap();
            if x - last.1 >= 10 {
                panels.push((x, x));
            } else {
                last.1 = x;
            }
        }
        ((top, bottom), panels)
    }

    /// Whether the coloured pixel (x, y) is inside the surface's silhouette: in each of the
    /// four directions, past the line (its colours, its outline and their blend into the
    /// surface), the picture is still surface.
    fn inside_silhouette(
        &self,
        x: usize,
        y: usize,
        rows: (usize, usize),
        cols: (usize, usize),
    ) -> bool {
        [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)].iter().all(|&(dx, dy)| {
            let (mut px, mut py) = (x as i64, y as i64);
            let mut past = 0;
            loop {
                px += dx;
                py += dy;
                let within = px >= cols.0 as i64
                    && px <= cols.1 as i64
                    && py >= rows.0 as i64
                    && py <= rows.1 as i64;
                if !within {
                    return false;
                }
                match self.kind(px as usize, py as usize) {
                    Kind::Background => return false,
                    Kind::Colour | Kind::Dark => past = 0,
                    // Two pixels clear of the line's blend, the surface is what is there.
                    Kind::Surface if past == 2 => return true,
                    Kind::Surface => past += 1,
                }
            }
        })
    }
}

/// Three panels, each with a plausible share of surface and with centerline pixels nearly
/// all inside the surface's silhouette.
fn check_figure(path: &Path, width: usize) {
    let picture = decode(path);
    assert_eq!(picture.width, width);
    let (rows, panels) = picture.panels();
    assert_eq!(panels.len(), 3, "panels (column ranges): {panels:?}");
    for (i, &cols) in panels.iter().enumerate() {
        // This panel's own rows: the tallest panel sets `rows`.
        let own: Vec<usize> = (rows.0..=rows.1)
            .filter(|&y| (cols.0..=cols.1).any(|x| picture.kind(x, y) == Kind::Surface))
            .collect();
        let rows = (own[0], *own.last().unwrap());
        let (mut surface, mut colour, mut inside) = (0usize, 0usize, 0usize);
        for y in rows.0..=rows.1 {
            for x in cols.0..=cols.1 {
                match picture.kind(x, y) {
                    Kind::Surface => surface += 1,
                    Kind::Colour => {
                        colour += 1;
                        inside += usize::from(picture.inside_silhouette(x, y, rows, cols));
                    }
                    _ => {}
                }
            }
        }
        let area = (rows.1 - rows.0 + 1) * (cols.1 - cols.0 + 1);
        let share = (surface + colour) as f64 / area as f64;
        eprintln!("{}: panel {i}: surface {share:.2} of {area} px, {colour} centerline px, {inside} inside", path.display());
        assert!((0.1..0.95).contains(&share), "panel {i}: surface covers {share:.2}");
        assert!(colour > 200, "panel {i}: {colour} centerline pixels");
        // The round caps reach past the tube's open ends.
        assert!(inside as f64 >= 0.95 * colour as f64, "panel {i}: {inside} of {colour} inside");
    }
}

#[test]
fn helix_png_shows_three_panels_with_the_centerline_inside_the_surface() {
    let (mesh, csv) = helix("helix_png");
    let png = scratch("helix.png");
    let out = lumen(&["render", s(&mesh), s(&csv), "-o", s(&png), "--size", "900"]);
    ok(&out);
    assert!(String::from_utf8_lossy(&out.stdout).contains("900 x"), "{out:?}");
    check_figure(&png, 900);
}

#[test]
fn svg_has_one_outlined_polyline_per_branch_in_each_panel() {
    let (mesh, csv) = helix("helix_svg");
    // Without a centerline it is extracted: one branch.
    let svg = scratch("helix.svg");
    ok(&lumen(&["render", s(&mesh), "-o", s(&svg), "--size", "900", "-q"]));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"), "{}", &text[..80]);
    assert!(text.trim_end().ends_with("</svg>"));
    assert_eq!(text.matches("<image ").count(), 1);
    assert!(text.contains("data:image/png;base64,"));
    assert_eq!(text.matches(r#"class="outline""#).count(), 3);
    assert!(text.matches(r#"class="radius""#).count() >= 3);

    // The same centerline cut into two branches, as the `branch` column says.
    let rows: Vec<String> =
        std::fs::read_to_string(&csv).unwrap().lines().map(String::from).collect();
    let half = rows.len() / 2;
    // (Without the geometry columns after `parent`: older files lack them.)
    let mut two = vec![rows[0].split(',').take(11).collect::<Vec<_>>().join(",")];
    for (i, row) in rows.iter().enumerate().skip(1) {
        let fields: Vec<&str> = row.split(',').collect();
        let (branch, parent) = if i <= half { ("0", "-1") } else { ("1", "0") };
        two.push(format!("{},{branch},{parent}", fields[..9].join(",")));
        if i == half {
            two.push(format!("{},1,0", fields[..9].join(",")));
        }
    }
    let two_csv = scratch("helix_two.csv");
    std::fs::write(&two_csv, two.join("\n") + "\n").unwrap();
    let svg2 = scratch("helix_two.svg");
    ok(&lumen(&["render", s(&mesh), s(&two_csv), "-o", s(&svg2), "--size", "900", "-q"]));
    let text = std::fs::read_to_string(&svg2).unwrap();
    assert_eq!(text.matches(r#"class="outline""#).count(), 6);
    assert_eq!(text.matches(r#"class="outline" data-branch="1""#).count(), 3);
}

#[test]
fn json_and_ply_centerlines_draw_like_csv() {
    let (mesh, csv) = helix("helix_formats");
    let draw = |cl: &Path, name: &str| {
        let svg = scratch(&format!("helix_formats_{name}.svg"));
        ok(&lumen(&["render", s(&mesh), s(cl), "-o", s(&svg), "--size", "600", "-q"]));
        // Every line but the caption, which names the centerline file.
        let text = std::fs::read_to_string(&svg).unwrap();
        text.lines()
            .filter(|l| !l.contains(cl.file_name().unwrap().to_str().unwrap()))
            .map(String::from)
            .collect::<Vec<_>>()
    };
    let from_csv = draw(&csv, "csv");
    assert_eq!(from_csv.iter().filter(|l| l.contains(r#"class="outline""#)).count(), 3);
    for ext in ["json", "ply"] {
        let cl = scratch(&format!("helix_formats_cl.{ext}"));
        ok(&lumen(&["extract", s(&mesh), "-o", s(&cl), "-q"]));
        let other = draw(&cl, ext);
        assert_eq!(other.len(), from_csv.len(), "{ext}: lines");
        let differ = other.iter().zip(&from_csv).position(|(a, b)| a != b);
        assert_eq!(differ, None, "{ext} draws otherwise than the CSV");
    }
}

#[test]
fn bad_inputs_are_exit_code_2_naming_the_problem() {
    let (mesh, _) = helix("helix_bad");
    let png = scratch("bad.png");
    let bad_csv = scratch("bad.csv");
    std::fs::write(&bad_csv, "x,y,z,radius\n0,0,0,1\n1,2,oops,1\n").unwrap();
    let out = lumen(&["render", s(&mesh), s(&bad_csv), "-o", s(&png)]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("line 3") && stderr.contains("oops"), "{stderr}");
    assert!(!png.exists());

    let short = scratch("short.csv");
    std::fs::write(&short, "x,y,z,radius\n0,0,0,1\n1,2\n").unwrap();
    let out = lumen(&["render", s(&mesh), s(&short), "-o", s(&png)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("line 3"));

    let empty_cl = scratch("empty.csv");
    std::fs::write(&empty_cl, "x,y,z,radius\n").unwrap();
    let out = lumen(&["render", s(&mesh), s(&empty_cl), "-o", s(&png)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no centerline points"));

    let empty = scratch("empty.ply");
    std::fs::write(
        &empty,
        "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n\
         property float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n",
    )
    .unwrap();
    let out = lumen(&["render", s(&empty), s(&bad_csv), "-o", s(&png)]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");

    for (args, message) in [
        (vec!["-o", "view.jpg"], "unknown image format"),
        (vec!["-o", s(&png), "--size", "20"], "--size 20"),
    ] {
        let mut all = vec!["render", s(&mesh)];
        all.extend(args);
        let out = lumen(&all);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(message), "{stderr}");
    }
}

#[test]
fn validate_plot_draws_both_methods() {
    let plot = scratch("sweep.svg");
    ok(&lumen(&["validate", "--max-triangles", "10000", "--plot", s(&plot), "-q"]));
    let text = std::fs::read_to_string(&plot).unwrap();
    assert!(text.starts_with("<svg"));
    assert_eq!(text.matches(r#"<g class="series""#).count(), 2);
    assert!(text.contains("paper") && text.contains("planar"));
    // Two densities, each a marker on the mean line.
    assert_eq!(text.matches("<circle").count(), 4);
    assert!(text.contains("triangles") && text.contains("% of r"));

    let out = lumen(&["validate", "--max-triangles", "5000", "--plot", "sweep.png"]);
    assert_eq!(out.status.code(), Some(2));

    // The same tables as Markdown: a header, a rule and one row per mesh and method.
    let out = lumen(&["validate", "--max-triangles", "5000", "--markdown", "-q"]);
    ok(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    let tables: Vec<&str> = text.split("### ").skip(1).collect();
    assert_eq!(tables.len(), 3, "{text}");
    for table in tables {
        let rows: Vec<&str> = table.lines().filter(|l| l.starts_with('|')).collect();
        assert!(rows[0].starts_with("| mesh | method |") && rows[1].starts_with("|---|"));
        assert!(rows[2..].iter().all(|r| r.matches('|').count() == 13), "{table}");
        assert!(rows.len() > 2);
    }
}

#[test]
fn real_open_colon_renders_with_its_centerline() {
    let Some(mesh) = lumen_test_fixtures::real_file("gca00020_colon_descending_DSJ-SF-.ply") else {
        return;
    };
    let png = scratch("colon.png");
    ok(&lumen(&["render", s(&mesh), "-o", s(&png), "--size", "1200", "-q"]));
    check_figure(&png, 1200);
}
