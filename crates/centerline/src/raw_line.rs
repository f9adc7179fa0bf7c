//! A centerline as the planar cuts leave it, before the final smoothing: shared by the cuts
//! (`planar`), the chords that fill their gaps (`chords`) and the junctions (`junction`).

use glam::DVec3;
use lumen_mesh::VertexId;

/// Refined points before the final smoothing, ends included: with the mean section radius of
/// each and the vertices its wall distance search starts from.
#[derive(Clone, Debug, Default)]
pub(crate) struct RawLine {
    pub points: Vec<DVec3>,
    pub radii: Vec<f64>,
    pub areas: Vec<f64>,
    pub walls: Vec<Vec<VertexId>>,
    /// The normal each point's cut was made with (zero where there was none: the ends, the
    /// chords' cuts, the branches that meet at a fork).
    pub normals: Vec<DVec3>,
    /// The (centroid, pole) of each cut whose centroid lies outside its section: `finish`
    /// puts the pole in its place. (The junctions' axes are fitted to the centroids.)
    pub crescents: Vec<(DVec3, DVec3)>,
}
