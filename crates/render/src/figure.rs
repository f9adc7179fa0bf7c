//! A figure: the shaded surface in three views, the centerline over it, titles and legend.

use lumen_mesh::Mesh;

use crate::branches::Branches;
use crate::colormap::viridis;
use crate::error::RenderError;
use crate::font::draw_text;
use crate::image::Image;
use crate::layout::Layout;
use crate::legend::Legend;
use crate::legend::INK;
use crate::raster::{nearest_faces, shade, wound_inward, Shading};
use crate::{png, svg};

/// The surface and the centerline are drawn this many times larger and shrunk, which
/// smooths their edges (4 samples per pixel).
const SUPERSAMPLE: usize = 2;

/// The outline under the centerline, each side, in pixels per pixel of line width.
const OUTLINE: f64 = 0.3;

/// What a figure looks like apart from its data.
#[derive(Clone, Debug)]
pub struct Style {
    /// Width in pixels.
    pub width: usize,
    /// The unit of length, for the scale bar and colour bar (`mm`).
    pub units: String,
    /// A line under the panels, such as the input's name (empty: none).
    pub caption: String,
}

/// The figure as a raster image, everything drawn into it.
pub fn figure_png(mesh: &Mesh, branches: &Branches, style: &Style) -> Result<Image, RenderError> {
    let (layout, legend) = scene(mesh, branches, style)?;
    let mut image = surface(mesh, branches, &layout, |big| {
        centerline(big, &layout, &legend, branches, SUPERSAMPLE as f64)
    });
    for panel in &layout.panels {
        let (x, y) = (panel.left, layout.title_top);
        draw_text(&mut image, x, y, panel.view.title(), layout.text_scale, INK);
    }
    legend.paint(&mut image, layout.text_scale);
    Ok(image)
}

/// The figure as SVG: the shaded surface as an embedded PNG (its size does not grow with the
/// triangle count, and it looks as the PNG figure does), and the centerline, titles and
/// legend as vectors over it.
pub fn figure_svg(mesh: &Mesh, branches: &Branches, style: &Style) -> Result<String, RenderError> {
    let (layout, legend) = scene(mesh, branches, style)?;
    let image = surface(mesh, branches, &layout, |_| {});
    let mut bytes = Vec::new();
    png::write_png(&mut bytes, &image).expect("writing to memory");
    Ok(svg::figure(&layout, &legend, branches, &bytes))
}

/// The layout and legend for a mesh and its centerline.
fn scene(mesh: &Mesh, branches: &Branches, style: &Style) -> Result<(Layout, Legend), RenderError> {
    if mesh.face_count() == 0 {
        return Err(RenderError::EmptyMesh);
    }
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    let mut grow = |p: [f64; 3]| {
        for c in 0..3 {
            lo[c] = lo[c].min(p[c]);
            hi[c] = hi[c].max(p[c]);
        }
    };
    // Only vertices of faces count: an unused far-away vertex would shrink the picture.
    let mut used = vec![false; mesh.vertex_count()];
    for &v in mesh.triangles.iter().flatten() {
        used[v as usize] = true;
    }
    for (vertex, p) in mesh.positions.iter().enumerate().filter(|&(v, _)| used[v]) {
        if !p.iter().all(|c| c.is_finite()) {
            return Err(RenderError::NonFiniteVertex { vertex });
        }
        grow(p.map(f64::from));
    }
    // The readers let only finite centerline points through.
    branches.points.iter().for_each(|&p| grow(p));
    let layout = Layout::new(style.width, lo, hi)?;
    let radii = branches.radius_range().filter(|&(_, hi)| hi > 0.0).map(|(lo, hi)| {
        // A constant radius still gets a bar, centred on it.
        let spread = (0.05 * hi).max(hi - lo) - (hi - lo);
        (lo - spread / 2.0, hi + spread / 2.0)
    });
    let legend = Legend::new(&layout, radii, &style.units, &style.caption);
    Ok((layout, legend))
}

/// The shaded surface at the layout's size, with `draw` run on the larger image first.
fn surface(
    mesh: &Mesh,
    branches: &Branches,
    layout: &Layout,
    draw: impl FnOnce(&mut Image),
) -> Image {
    // Outlines where one part of the tube passes in front of another: half the typical
    // radius separates that from the curvature of one wall.
    let mut radii: Vec<f64> = branches.radii.iter().copied().filter(|r| *r > 0.0).collect();
    radii.sort_by(f64::total_cmp);
    let typical = radii.get(radii.len() / 2).copied();
    let crease =
        typical.map_or(0.02 * layout.diagonal(), |r| (0.5 * r).min(0.05 * layout.diagonal()));
    let (lo, hi) = layout.bounds;
    let centre = std::array::from_fn(|i| 0.5 * (lo[i] + hi[i]));
    let inward = wound_inward(mesh, centre);
    let shading = Shading { crease: crease as f32, inward, ..Shading::default() };
    let nearest = nearest_faces(mesh, layout, SUPERSAMPLE);
    let mut big = shade(mesh, layout, SUPERSAMPLE, &nearest, &shading);
    drop(nearest);
    draw(&mut big);
    big.downsampled(SUPERSAMPLE)
}

/// Draws every branch in every panel, `factor` times the layout's size: first all the dark
/// outlines, then the coloured lines, so no outline crosses another branch's colour.
fn centerline(
    image: &mut Image,
    layout: &Layout,
    legend: &Legend,
    branches: &Branches,
    factor: f64,
) {
    let half = layout.line_width * factor / 2.0;
    let outline = half + (OUTLINE * layout.line_width).max(1.0) * factor;
    for colour_pass in [false, true] {
        for panel in &layout.panels {
            for b in 0..branches.len() {
                let (points, radii) = branches.branch(b);
                let pixel = |i: usize| {
                    let [x, y, _] = layout.to_pixel(panel, points[i]);
                    [x * factor, y * factor]
                };
                let segments = (0..points.len().saturating_sub(1)).map(|i| (i, i + 1));
                let single = (points.len() == 1).then_some((0, 0));
                for (i, j) in segments.chain(single) {
                    let (a, c) = (pixel(i), pixel(j));
                    if colour_pass {
                        let (ra, rb) = (radii[i], radii[j]);
                        image.capsule(a, c, half, |t| viridis(legend.position(ra + t * (rb - ra))));
                    } else {
                        image.capsule(a, c, outline, |_| INK);
                    }
                }
            }
        }
    }
}
