//! `lumen render MESH [CENTERLINE] -o view.{png,svg,html}`

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use lumen_centerline::Method;
use lumen_io::write_atomic;
use lumen_pipeline::{extract, ExtractOptions};

use crate::cmd::extract::{parse_method, refuse_overwriting_input};
use crate::exit::BadInput;
use crate::input::{read_input, VolumeArgs};
use crate::progress::Progress;
use lumen_render::{
    figure_png, figure_svg, png, read_branches, view_html, Branches, HtmlStyle, RenderError, Style,
    DISPLAY_TRIANGLES,
};

/// Arguments of `lumen render`.
#[derive(clap::Args)]
#[command(after_help = "Examples:\n  lumen render colon.ply colon_centerline.csv -o colon.png\n  \
                        lumen render colon.ply -o colon.png            (extracts the centerline)\n  \
                        lumen render aorta.vtp aorta.json -o aorta.svg --size 2400\n  \
                        lumen render scan.stl vmtk_centerline.vtp -o scan.png --units cm\n  \
                        lumen render colon.ply colon_centerline.csv -o colon.html   (3D, in a browser)")]
pub struct Args {
    /// Input mesh: .ply, .stl, .obj, .vtk or .vtp (also .gz), or a volume: .nii, .nii.gz,
    /// .nrrd, .nhdr, .mha or .mhd (meshed at --label or --iso).
    mesh: PathBuf,
    #[command(flatten)]
    volume_args: VolumeArgs,
    /// Centerline to draw over it: .csv, .json or .ply as `lumen extract` writes them, or a
    /// VMTK-style .vtp / .vtk [default: extracted from MESH].
    centerline: Option<PathBuf>,
    /// Output image: .png, .svg (the shaded surface embedded as an image, the centerline
    /// and labels as vectors) or .html (an interactive 3D view in one file: WebGL, nothing
    /// fetched, opens from file://).
    #[arg(short, long)]
    output: PathBuf,
    /// Image width in pixels (the height follows from the mesh's shape).
    #[arg(long, value_name = "W", default_value_t = 1800)]
    size: usize,
    /// Unit of the mesh's lengths, as the scale bar and colour bar name it.
    #[arg(long, default_value = "mm")]
    units: String,
    /// Algorithm of the extraction when no CENTERLINE is given (see `lumen extract`).
    #[arg(long, default_value = "planar", value_parser = parse_method)]
    method: Method,
    /// .html: above this many triangles the surface is reduced for display (the page says
    /// by how much).
    #[arg(long, value_name = "N", default_value_t = DISPLAY_TRIANGLES)]
    display_triangles: usize,
    /// Print nothing on success.
    #[arg(short, long)]
    quiet: bool,
}

/// The image formats we write.
#[derive(Clone, Copy)]
enum Format {
    Png,
    Svg,
    Html,
}

pub fn run(args: Args) -> Result<()> {
    let start = Instant::now();
    let format = match args.output.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("png") => Format::Png,
        Some(e) if e.eq_ignore_ascii_case("svg") => Format::Svg,
        Some(e) if e.eq_ignore_ascii_case("html") || e.eq_ignore_ascii_case("htm") => Format::Html,
        _ => return Err(bad(RenderError::UnknownImageFormat { path: args.output.clone() })),
    };
    let (min, max) = (lumen_render::layout::MIN_WIDTH, lumen_render::layout::MAX_WIDTH);
    if !matches!(format, Format::Html) && !(min..=max).contains(&args.size) {
        return Err(bad(RenderError::Width { width: args.size, min, max }));
    }
    refuse_overwriting_input(&args.mesh, &args.output)?;
    if let Some(cl) = &args.centerline {
        refuse_overwriting_input(cl, &args.output)?;
    }
    let progress = Progress::start(format!("reading {}", args.mesh.display()), args.quiet);
    let input = read_input(&args.mesh, &args.volume_args)?;
    let mesh = input.mesh;
    if mesh.face_count() == 0 {
        return Err(bad(RenderError::EmptyMesh)).with_context(|| args.mesh.display().to_string());
    }
    let (branches, source) = match &args.centerline {
        Some(path) => {
            let mut branches = read_branches(path).map_err(bad)?;
            // A centerline written in the other frame is mirrored back onto the surface.
            let surface = input.frame.map(|f| f.name());
            if let (Some(surface), Some(line)) = (surface, lumen_io::declared_frame(path)) {
                if surface != line {
                    for p in &mut branches.points {
                        (p[0], p[1]) = (-p[0], -p[1]);
                    }
                }
            }
            (branches, file_name(path))
        }
        None => {
            progress.stage(format!("extracting the centerline of {} triangles", mesh.face_count()));
            let options = ExtractOptions { method: args.method, ..ExtractOptions::default() };
            let done = extract(&mesh, &options)
                .with_context(|| format!("extracting {}", args.mesh.display()))?;
            (Branches::from_tree(&done.tree), format!("extracted, method {}", args.method))
        }
    };
    progress.stage(format!("drawing {} triangles", mesh.face_count()));
    let style = Style {
        width: args.size,
        units: args.units.clone(),
        caption: format!(
            "{}: {} triangles; centerline {source}, {} branch{}",
            file_name(&args.mesh),
            mesh.face_count(),
            branches.len(),
            if branches.len() == 1 { "" } else { "es" }
        ),
    };
    let what = match format {
        Format::Png => {
            let image = figure_png(&mesh, &branches, &style).map_err(bad)?;
            write_atomic(&args.output, |w| png::write_png(w, &image))?;
            format!("{} x {}", image.width, image.height)
        }
        Format::Svg => {
            let svg = figure_svg(&mesh, &branches, &style).map_err(bad)?;
            write_atomic(&args.output, |w| w.write_all(svg.as_bytes()))?;
            format!("{} x {}", args.size, svg_height(&svg))
        }
        Format::Html => {
            let html_style = HtmlStyle {
                title: style.caption.clone(),
                units: style.units.clone(),
                max_triangles: args.display_triangles.max(1),
            };
            let (page, view) = view_html(&mesh, &branches, &html_style).map_err(bad)?;
            write_atomic(&args.output, |w| w.write_all(page.as_bytes()))?;
            match view.shown == view.triangles {
                true => "WebGL".to_string(),
                false => format!("WebGL, {} triangles shown", view.shown),
            }
        }
    };
    drop(progress);
    if !args.quiet {
        println!(
            "{}: {} triangles, {} centerline branch{} -> {} ({what}) in {:.0} ms",
            args.mesh.display(),
            mesh.face_count(),
            branches.len(),
            if branches.len() == 1 { "" } else { "es" },
            args.output.display(),
            start.elapsed().as_secs_f64() * 1e3
        );
    }
    Ok(())
}

/// A figure error as the binary reports it: read and write failures as they are, the rest
/// as bad input (exit code 2).
fn bad(e: RenderError) -> anyhow::Error {
    match e {
        RenderError::Io(io) => io.into(),
        e => BadInput(e.to_string()).into(),
    }
}

fn file_name(path: &Path) -> String {
    path.file_name()
        .map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned())
}

/// The `height` attribute of an SVG we wrote, for the summary line.
fn svg_height(svg: &str) -> usize {
    svg.split_once("height=\"")
        .and_then(|(_, rest)| rest.split('"').next())
        .and_then(|h| h.parse().ok())
        .unwrap_or(0)
}
