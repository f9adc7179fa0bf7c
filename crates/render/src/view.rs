//! The three orthographic views of a figure.

/// An orthographic view along a coordinate axis.
///
/// Each maps a point to screen coordinates `(right, up)` and a depth that grows towards the
/// viewer; `right × up` points at the viewer, so the views are not mirror images and a
/// surface's outward normals keep facing out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// Looking down -z: x to the right, y up.
    Front,
    /// Looking down +x: z to the right, y up.
    Side,
    /// Looking down -y: x to the right, z down.
    Top,
}

impl View {
    /// The views in the order they are drawn, left to right.
    pub const ALL: [View; 3] = [View::Front, View::Side, View::Top];

    /// The panel's title, naming its axes.
    pub fn title(self) -> &'static str {
        match self {
            View::Front => "front: x right, y up",
            View::Side => "side: z right, y up",
            View::Top => "top: x right, z down",
        }
    }

    /// `p` as (right, up, towards the viewer).
    #[inline]
    pub fn project(self, [x, y, z]: [f64; 3]) -> [f64; 3] {
        match self {
            View::Front => [x, y, z],
            View::Side => [z, y, -x],
            View::Top => [x, -z, y],
        }
    }

    /// [`View::project`] in single precision, for the rasteriser.
    #[inline]
    pub fn project_f32(self, [x, y, z]: [f32; 3]) -> [f32; 3] {
        match self {
            View::Front => [x, y, z],
            View::Side => [z, y, -x],
            View::Top => [x, -z, y],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// right × up must be the viewing direction towards the viewer, in world coordinates.
    #[test]
    fn every_view_is_right_handed() {
        let cross = |a: [f64; 3], b: [f64; 3]| {
            [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
        };
        for view in View::ALL {
            // The world directions of the screen axes: rows of the (orthogonal) projection.
            let row = |k: usize| {
                let e = |i: usize| {
                    let mut p = [0.0; 3];
                    p[i] = 1.0;
                    view.project(p)[k]
                };
                [e(0), e(1), e(2)]
            };
            assert_eq!(cross(row(0), row(1)), row(2), "{view:?}");
        }
    }
}
