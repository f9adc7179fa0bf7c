//! A centerline as drawn: its branches as polylines with a radius per point.

use lumen_centerline::CenterlineTree;

/// The branches of a centerline in flat buffers: branch `b` is points
/// `offsets[b]..offsets[b + 1]` of `points` and `radii`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Branches {
    /// Every branch's points, branch after branch.
    pub points: Vec<[f64; 3]>,
    /// The radius at each point.
    pub radii: Vec<f64>,
    /// The cross-section's radius at each point, where the source has it (an extraction, a
    /// CSV or PLY from `lumen extract`); empty otherwise.
    pub section_radii: Vec<f64>,
    /// Where each branch starts in `points`, and one past the last point.
    pub offsets: Vec<usize>,
}

impl Branches {
    /// No branches.
    pub fn new() -> Self {
        Self { points: Vec::new(), radii: Vec::new(), section_radii: Vec::new(), offsets: vec![0] }
    }

    /// The branches of an extracted tree, in its order.
    pub fn from_tree(tree: &CenterlineTree) -> Self {
        let mut out = Self::new();
        for cl in &tree.branches {
            out.points.extend_from_slice(&cl.points);
            out.radii.extend_from_slice(&cl.radii);
            out.section_radii.extend_from_slice(&cl.section_radii);
            out.close_branch();
        }
        out
    }

    /// Ends the branch being filled (an empty one is dropped).
    pub fn close_branch(&mut self) {
        if self.points.len() > *self.offsets.last().expect("offsets start with 0") {
            self.offsets.push(self.points.len());
        }
    }

    /// Number of branches.
    pub fn len(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Whether there is no branch.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Branch `b`: its points and radii.
    pub fn branch(&self, b: usize) -> (&[[f64; 3]], &[f64]) {
        let range = self.offsets[b]..self.offsets[b + 1];
        (&self.points[range.clone()], &self.radii[range])
    }

    /// The smallest and largest radius, if there is a point.
    pub fn radius_range(&self) -> Option<(f64, f64)> {
        let first = *self.radii.first()?;
        Some(self.radii.iter().fold((first, first), |(lo, hi), &r| (lo.min(r), hi.max(r))))
    }
}
