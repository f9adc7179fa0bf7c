//! Pictures of a surface and its centerline (`lumen render`) and of the validation sweep
//! (`lumen validate --plot`).
//!
//! A figure is three orthographic [`View`]s side by side at one common scale, laid out by
//! [`Layout`]. The surface is drawn by a z-buffer rasteriser ([`raster`]) into an [`Image`]
//! with flat Lambert shading; the centerline ([`Branches`], read by [`read_branches`]) is
//! drawn over it coloured by radius ([`colormap`]), with a colour bar and a scale bar
//! ([`Legend`]). [`png`] and [`svg`] write the result.
//!
//! [`view_html`] writes an interactive view instead: one HTML file drawing the surface and
//! the centerline with WebGL (orbit, zoom, pan, a click on the line for its values).

mod branches;
mod centerline_file;
pub mod colormap;
mod decimate;
mod error;
mod figure;
mod font;
mod html;
mod image;
pub mod layout;
mod legend;
pub mod png;
pub mod raster;
pub mod svg;
mod sweep_plot;
mod view;

pub use branches::Branches;
pub use centerline_file::read_branches;
pub use error::RenderError;
pub use figure::{figure_png, figure_svg, Style};
pub use html::{view_html, HtmlStyle, HtmlView, DISPLAY_TRIANGLES};
pub use image::Image;
pub use layout::Layout;
pub use legend::Legend;
pub use sweep_plot::{sweep_svg, Series};
pub use view::View;
