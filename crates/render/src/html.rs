//! An interactive 3D view as one self-contained HTML file: the surface and the centerline in
//! WebGL, with no network needed when it is opened (`file://` works).
//!
//! The page (`view.html`) reads its data from a JSON block this writes into it: the surface
//! (reduced for display above [`HtmlStyle::max_triangles`], by vertex clustering) and the
//! centerline's branches, radii and section radii, as base64 little-endian buffers.

use lumen_mesh::Mesh;

use crate::branches::Branches;
use crate::colormap::{hex, viridis_stops};
use crate::decimate::decimate;
use crate::error::RenderError;
use crate::svg::{base64, escape};

/// The page, with `/*LUMEN_DATA*/` where the data goes.
const TEMPLATE: &str = include_str!("view.html");

/// Triangles kept for display by default: a few MB of page that any browser shows at once.
pub const DISPLAY_TRIANGLES: usize = 300_000;

/// What the page says and how much surface it carries.
#[derive(Clone, Debug)]
pub struct HtmlStyle {
    /// The heading: the mesh and the centerline's source.
    pub title: String,
    /// Unit of the mesh's lengths, as the info box and colour bar name it.
    pub units: String,
    /// Above this many triangles the surface is reduced for display.
    pub max_triangles: usize,
}

/// What a page holds, for the summary line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HtmlView {
    /// Triangles of the mesh given.
    pub triangles: usize,
    /// Triangles in the page.
    pub shown: usize,
}

/// The page for `mesh` and `branches`.
pub fn view_html(
    mesh: &Mesh,
    branches: &Branches,
    style: &HtmlStyle,
) -> Result<(String, HtmlView), RenderError> {
    if mesh.face_count() == 0 {
        return Err(RenderError::EmptyMesh);
    }
    if let Some(vertex) = mesh.positions.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return Err(RenderError::NonFiniteVertex { vertex });
    }
    let (shown, cell) = decimate(mesh, style.max_triangles);
    let note = match cell {
        None => format!("{} triangles", mesh.face_count()),
        Some(h) => format!(
            "surface reduced for display from {} to {} triangles ({:.1}% of them; vertices \
             merged on a {h:.3} {} grid)",
            mesh.face_count(),
            shown.face_count(),
            100.0 * shown.face_count() as f64 / mesh.face_count() as f64,
            style.units
        ),
    };
    let f32s = |v: &mut dyn Iterator<Item = f32>| {
        base64(&v.flat_map(f32::to_le_bytes).collect::<Vec<u8>>())
    };
    let positions = f32s(&mut shown.positions.iter().flatten().copied());
    let indices = base64(
        &shown.triangles.iter().flatten().flat_map(|i| i.to_le_bytes()).collect::<Vec<u8>>(),
    );
    let points = f32s(&mut branches.points.iter().flatten().map(|&c| c as f32));
    let radius = f32s(&mut branches.radii.iter().map(|&r| r as f32));
    let section = (branches.section_radii.len() == branches.points.len()
        && !branches.points.is_empty())
    .then(|| f32s(&mut branches.section_radii.iter().map(|&r| r as f32)));
    let stops: Vec<_> = viridis_stops().map(|(t, c)| serde_json::json!([t, hex(c)])).collect();
    let data = serde_json::json!({
        "title": style.title,
        "units": style.units,
        "note": note,
        "positions": positions,
        "indices": indices,
        "points": points,
        "radius": radius,
        "section": section,
        "offsets": branches.offsets,
        "viridis": stops,
    });
    // No `<` at all inside the script block (`</script>` or `<!--` in a file name would end
    // or change it): JSON spells it `\u003c`.
    let json = data.to_string().replace('<', "\\u003c");
    let page = TEMPLATE.replacen("/*LUMEN_DATA*/", &json, 1).replacen(
        "<!--LUMEN_TITLE-->",
        &escape(&style.title),
        1,
    );
    Ok((page, HtmlView { triangles: mesh.face_count(), shown: shown.face_count() }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_page_carries_the_data_and_says_how_much_was_reduced() {
        let tube = lumen_synth::structured_helix(&lumen_synth::HelixParams {
            triangles: 40_000,
            ..Default::default()
        })
        .unwrap();
        let mut branches = Branches::new();
        branches.points = tube.truth.points.clone();
        branches.radii = tube.truth.radii.clone();
        branches.close_branch();
        let style =
            HtmlStyle { title: "helix <1>".into(), units: "mm".into(), max_triangles: 10_000 };
        let (page, view) = view_html(&tube.mesh, &branches, &style).unwrap();
        assert!(view.shown <= 10_000 && view.triangles == tube.mesh.face_count());
        assert!(page.contains("helix &lt;1&gt;") && !page.contains("/*LUMEN_DATA*/"));
        assert!(page.contains("surface reduced for display from"));
        assert!(!page.contains("http://") && !page.contains("https://"), "no network");
        let full = HtmlStyle { max_triangles: DISPLAY_TRIANGLES, ..style };
        let (page, view) = view_html(&tube.mesh, &branches, &full).unwrap();
        assert_eq!(view.shown, view.triangles);
        assert!(!page.contains("reduced for display"));
        assert!(matches!(
            view_html(&Mesh::default(), &branches, &full),
            Err(RenderError::EmptyMesh)
        ));
    }
}
