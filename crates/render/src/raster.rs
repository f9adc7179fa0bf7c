//! The surface in the three panels: a z-buffer rasteriser and flat Lambert shading.
//!
//! Rasterising records, per pixel, only the nearest face and its depth, packed into one
//! `u64` (depth in the high half, ordered as an unsigned integer; face + 1 in the low half)
//! so that the triangles can be drawn in parallel with an atomic maximum and no locks;
//! shading then runs once per pixel from the winning face's normal (deferred shading).

use std::sync::atomic::{AtomicU64, Ordering};

use lumen_mesh::Mesh;
use rayon::prelude::*;

use crate::image::Image;
use crate::layout::Layout;

/// No surface at this pixel.
pub const EMPTY: u64 = 0;

/// The background of figures.
pub const BACKGROUND: [u8; 3] = [255, 255, 255];

/// Triangles per parallel task.
const CHUNK: usize = 8192;

/// The nearest face and its depth at every pixel of a figure drawn `factor` times larger
/// than `layout` (row after row; [`EMPTY`] where there is no surface).
pub fn nearest_faces(mesh: &Mesh, layout: &Layout, factor: usize) -> Vec<u64> {
    let (width, height) = (layout.width * factor, layout.height * factor);
    let cells: Vec<AtomicU64> = (0..width * height).map(|_| AtomicU64::new(EMPTY)).collect();
    let f = factor as f32;
    let scale = layout.scale as f32 * f;
    let maps = layout.panels.map(|p| (p.view, p.origin_x as f32 * f, p.origin_y as f32 * f));
    let positions = &mesh.positions;
    mesh.triangles.par_chunks(CHUNK).enumerate().for_each(|(chunk, triangles)| {
        for (i, tri) in triangles.iter().enumerate() {
            let face = (chunk * CHUNK + i) as u64 + 1;
            for &(view, ox, oy) in &maps {
                let corner = |v: u32| {
                    let [u, w, d] = view.project_f32(positions[v as usize]);
                    [ox + u * scale, oy - w * scale, d]
                };
                let t = [corner(tri[0]), corner(tri[1]), corner(tri[2])];
                draw_triangle(&cells, width, height, t, face);
            }
        }
    });
    cells.into_iter().map(AtomicU64::into_inner).collect()
}

/// Writes `face` at every pixel whose centre lies in the triangle `t` (pixel x, pixel y,
/// depth) and where it is nearer than what is there.
#[inline]
fn draw_triangle(cells: &[AtomicU64], width: usize, height: usize, t: [[f32; 3]; 3], face: u64) {
    let [a, b, c] = t;
    let area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    // Edge-on (or degenerate, or not finite): nothing to see.
    if area.is_nan() || area.abs() <= 1e-12 {
        return;
    }
    let sign = area.signum();
    let xs = [a[0], b[0], c[0]];
    let ys = [a[1], b[1], c[1]];
    let lo_x = (xs.iter().cloned().fold(f32::INFINITY, f32::min) - 0.5).ceil().max(0.0);
    let hi_x = (xs.iter().cloned().fold(f32::NEG_INFINITY, f32::max) - 0.5).floor();
    let lo_y = (ys.iter().cloned().fold(f32::INFINITY, f32::min) - 0.5).ceil().max(0.0);
    let hi_y = (ys.iter().cloned().fold(f32::NEG_INFINITY, f32::max) - 0.5).floor();
    if hi_x < lo_x || hi_y < lo_y {
        return;
    }
    let (hi_x, hi_y) = (hi_x.min(width as f32 - 1.0), hi_y.min(height as f32 - 1.0));
    let edge = |p: [f32; 3], q: [f32; 3], x: f32, y: f32| {
        sign * ((q[0] - p[0]) * (y - p[1]) - (q[1] - p[1]) * (x - p[0]))
    };
    let inv = 1.0 / area.abs();
    for y in lo_y as usize..=hi_y as usize {
        let py = y as f32 + 0.5;
        for x in lo_x as usize..=hi_x as usize {
            let px = x as f32 + 0.5;
            let (wa, wb, wc) = (edge(b, c, px, py), edge(c, a, px, py), edge(a, b, px, py));
            // Inclusive on every edge: a pixel centre on a shared edge is drawn by both
            // triangles rather than by neither.
            if wa >= 0.0 && wb >= 0.0 && wc >= 0.0 {
                let depth = (wa * a[2] + wb * b[2] + wc * c[2]) * inv;
                let key = (ordered(depth) as u64) << 32 | face;
                let cell = &cells[y * width + x];
                // Most hidden fragments stop at this plain load.
                if cell.load(Ordering::Relaxed) < key {
                    cell.fetch_max(key, Ordering::Relaxed);
                }
            }
        }
    }
}

/// `depth` as a `u32` whose unsigned order is the float's order (never 0 for a finite one).
#[inline]
fn ordered(depth: f32) -> u32 {
    let bits = depth.to_bits();
    if bits >> 31 == 1 {
        !bits
    } else {
        bits | 1 << 31
    }
}

/// The inverse of `ordered`, for a packed key.
#[inline]
pub fn depth_of(key: u64) -> f32 {
    let bits = (key >> 32) as u32;
    f32::from_bits(if bits >> 31 == 1 { bits & !(1 << 31) } else { !bits })
}

/// The face of a packed key, if any.
#[inline]
pub fn face_of(key: u64) -> Option<usize> {
    let face = key as u32;
    (face != 0).then(|| face as usize - 1)
}

/// How the surface is lit and coloured.
#[derive(Clone, Copy, Debug)]
pub struct Shading {
    /// The outside of the surface.
    pub front: [f32; 3],
    /// The inside, seen through an open end.
    pub back: [f32; 3],
    /// Light from every direction, 0 to 1.
    pub ambient: f32,
    /// The direction towards the main light, in view coordinates (right, up, towards the
    /// viewer).
    pub light: [f32; 3],
    /// A weaker light from the opposite side, so the shadowed side of a tube keeps its shape.
    pub fill_light: [f32; 3],
    /// The fill light's strength relative to the main light's.
    pub fill: f32,
    /// How much the farthest surface is darkened relative to the nearest, 0 to 1.
    pub depth_cue: f32,
    /// A depth step over this (in mesh units) between neighbouring pixels is drawn as an
    /// outline, as is the edge against the background.
    pub crease: f32,
    /// The colour of outlines.
    pub outline: [f32; 3],
    /// Whether the faces are wound with their normals pointing in, so that the side seen
    /// against the winding is the outside.
    pub inward: bool,
}

impl Default for Shading {
    fn default() -> Self {
        Self {
            front: [0.86, 0.85, 0.83],
            back: [0.88, 0.78, 0.72],
            ambient: 0.25,
            light: normalized([-0.35, 0.45, 1.0]),
            fill_light: normalized([0.5, -0.6, 0.6]),
            fill: 0.3,
            depth_cue: 0.3,
            crease: 1.0,
            outline: [0.25, 0.25, 0.27],
            inward: false,
        }
    }
}

/// Shades the faces found by [`nearest_faces`] into an image `factor` times the layout's
/// size.
pub fn shade(
    mesh: &Mesh,
    layout: &Layout,
    factor: usize,
    nearest: &[u64],
    shading: &Shading,
) -> Image {
    let (width, height) = (layout.width * factor, layout.height * factor);
    // Which panel each column belongs to (they are side by side), and each panel's depth
    // range for the depth cue.
    let column_panel: Vec<usize> = (0..width)
        .map(|x| {
            let x = x as f64 / factor as f64;
            let inside = layout.panels.iter().position(|p| x >= p.left && x < p.left + p.width);
            inside.unwrap_or(0)
        })
        .collect();
    let depth_ranges = layout.panels.map(|p| {
        let (lo, hi) = layout.bounds;
        let d = [lo, hi].map(|c| p.view.project(c)[2]);
        (d[0].min(d[1]) as f32, d[0].max(d[1]) as f32)
    });
    // Outlines a pixel of the finished figure wide.
    let reach = factor;
    // Whether the pixel (x, y) at `depth` borders, along a row or column, the background or
    // a surface farther than the crease behind it.
    let is_edge = |x: usize, y: usize, depth: f32| {
        let behind = |key: u64| key == EMPTY || depth_of(key) < depth - shading.crease;
        (1..=reach).any(|d| {
            (x >= d && behind(nearest[y * width + x - d]))
                || (x + d < width && behind(nearest[y * width + x + d]))
                || (y >= d && behind(nearest[(y - d) * width + x]))
                || (y + d < height && behind(nearest[(y + d) * width + x]))
        })
    };
    let mut image = Image::filled(width, height, BACKGROUND);
    image.pixels.par_chunks_mut(width).enumerate().for_each(|(y, row)| {
        for (x, out) in row.iter_mut().enumerate() {
            let key = nearest[y * width + x];
            let Some(face) = face_of(key) else { continue };
            let panel = &layout.panels[column_panel[x]];
            let [a, b, c] = mesh.triangles[face].map(|v| mesh.positions[v as usize]);
            let (e1, e2) = (sub(b, a), sub(c, a));
            let mut n = normalized(panel.view.project_f32(cross(e1, e2)));
            // Seen from the back: light that side as if it faced us.
            let back = n[2] < 0.0;
            if back {
                n = n.map(|v| -v);
            }
            let inside = back != shading.inward;
            let lambert =
                dot(n, shading.light).max(0.0) + shading.fill * dot(n, shading.fill_light).max(0.0);
            let depth = depth_of(key);
            let (near_lo, near_hi) = depth_ranges[column_panel[x]];
            let far = if near_hi > near_lo { (near_hi - depth) / (near_hi - near_lo) } else { 0.0 };
            let cue = 1.0 - shading.depth_cue * far.clamp(0.0, 1.0);
            let light = (shading.ambient + (1.0 - shading.ambient) * lambert).min(1.0) * cue;
            let base = if inside { shading.back } else { shading.front };
            let mut colour = base.map(|c| c * light);
            if is_edge(x, y, depth) {
                colour = shading.outline;
            }
            *out = colour.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8);
        }
    });
    image
}

/// Whether most of the surface is wound with its normals pointing in: the signed volume it
/// encloses about its bounding box's centre is negative (exact for a closed surface, and a
/// good guess for a tube with open ends).
pub fn wound_inward(mesh: &Mesh, centre: [f64; 3]) -> bool {
    let volume: f64 = mesh
        .triangles
        .par_iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| {
                let p = mesh.positions[v as usize];
                [p[0] as f64 - centre[0], p[1] as f64 - centre[1], p[2] as f64 - centre[2]]
            });
            a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                + a[2] * (b[0] * c[1] - b[1] * c[0])
        })
        .sum();
    volume < 0.0
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn normalized(v: [f32; 3]) -> [f32; 3] {
    let len = dot(v, v).sqrt();
    if len > 0.0 {
        v.map(|c| c / len)
    } else {
        [0.0, 0.0, 1.0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn winding_of_a_tetrahedron() {
        let positions = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let outward = vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
        let inward: Vec<[u32; 3]> = outward.iter().map(|&[a, b, c]| [a, c, b]).collect();
        let centre = [0.25; 3];
        assert!(!wound_inward(&Mesh::new(positions.clone(), outward).unwrap(), centre));
        assert!(wound_inward(&Mesh::new(positions, inward).unwrap(), centre));
    }

    #[test]
    fn depth_keys_keep_the_order_of_depths() {
        let depths = [-1e30f32, -2.5, -0.0, 0.0, 1e-20, 3.0, 7e20];
        for w in depths.windows(2) {
            assert!(ordered(w[0]) <= ordered(w[1]), "{w:?}");
        }
        for d in depths {
            let key = (ordered(d) as u64) << 32 | 5;
            assert_eq!(depth_of(key), d);
            assert_eq!(face_of(key), Some(4));
        }
        assert!(depths.iter().all(|&d| ordered(d) != 0));
    }

    /// Two squares at different depths over the same pixels: the nearer one is drawn, and
    /// a square's pixels are all covered (no cracks along its diagonal).
    #[test]
    fn the_nearer_surface_wins_and_shared_edges_have_no_cracks() {
        let positions = vec![
            [0.0, 0.0, 0.0],
            [10.0, 0.0, 0.0],
            [10.0, 10.0, 0.0],
            [0.0, 10.0, 0.0],
            [0.0, 0.0, 5.0],
            [10.0, 0.0, 5.0],
            [10.0, 10.0, 5.0],
            [0.0, 10.0, 5.0],
        ];
        let triangles = vec![[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]];
        let mesh = Mesh::new(positions, triangles).unwrap();
        let layout = Layout::new(600, [0.0; 3], [10.0, 10.0, 5.0]).unwrap();
        let nearest = nearest_faces(&mesh, &layout, 1);
        let front = &layout.panels[0];
        let [x0, y0, _] = layout.to_pixel(front, [0.0, 10.0, 0.0]);
        let [x1, y1, _] = layout.to_pixel(front, [10.0, 0.0, 0.0]);
        let mut seen = 0;
        for y in y0.ceil() as usize..y1.floor() as usize {
            for x in x0.ceil() as usize..x1.floor() as usize {
                let face = face_of(nearest[y * layout.width + x]);
                assert!(matches!(face, Some(2 | 3)), "({x}, {y}): {face:?}");
                seen += 1;
            }
        }
        assert!(seen > 100);
    }
}
