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

impl RawLine {
    /// Puts a point at `i` with its radius, section area and wall seeds, and no cut normal.
    pub fn insert(&mut self, i: usize, point: DVec3, radius: f64, area: f64, wall: Vec<VertexId>) {
        self.points.insert(i, point);
        self.radii.insert(i, radius);
        self.areas.insert(i, area);
        self.walls.insert(i, wall);
        self.normals.insert(i, DVec3::ZERO);
    }

    /// A line through `points`, each of radius `radius`, with no sections, walls or cut
    /// normals: for tests of what is done with the points.
    #[cfg(test)]
    pub fn through(points: Vec<DVec3>, radius: f64) -> Self {
        let n = points.len();
        RawLine {
            points,
            radii: vec![radius; n],
            areas: vec![0.0; n],
            walls: vec![Vec::new(); n],
            normals: vec![DVec3::ZERO; n],
            crescents: Vec::new(),
        }
    }

    /// Takes point `i` off the line.
    pub fn remove(&mut self, i: usize) {
        self.points.remove(i);
        self.radii.remove(i);
        self.areas.remove(i);
        self.walls.remove(i);
        self.normals.remove(i);
    }

    /// The points from `k` on, taken off this line (the crescents go to both: each line
    /// finds its own by position).
    pub fn split_off(&mut self, k: usize) -> RawLine {
        RawLine {
            points: self.points.split_off(k),
            radii: self.radii.split_off(k),
            areas: self.areas.split_off(k),
            walls: self.walls.split_off(k),
            normals: self.normals.split_off(k),
            crescents: self.crescents.clone(),
        }
    }
}
