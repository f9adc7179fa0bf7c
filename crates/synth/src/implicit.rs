//! What the iso-surface extraction needs of a field: its sign, where its zero set can be, and
//! how fast it can change. [`OneTube`] is the field of one tube around a curve; the union of
//! several is in `union.rs`.

use glam::DVec3;

use crate::field::{CurveField, TubeCurve};
use crate::isosurface::Band;

/// A field value at a point and the curve parameter that gave it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Probe {
    /// The computed value: exact near the surface, never below the exact field.
    pub value: f64,
    /// Curve parameter of the closest point, carried to the surface vertices (the end planes
    /// and the vertex order use it).
    pub param: f64,
    /// How far `value` may exceed the exact field here: `value - slack` is a lower bound.
    pub slack: f64,
}

/// Sample points whose balls cover the zero set: every surface point lies within `outer` of
/// some sample, and no point within `inner` of a sample is on it (the inside of the tube).
pub(crate) struct Cover<'a> {
    pub samples: &'a [DVec3],
    pub outer: f64,
    pub inner: f64,
}

/// A signed field, negative inside, whose zero set is a closed surface.
///
/// Queries go through a per-block `Local` state prepared for the block's neighbourhood; the
/// values must depend only on the query point (not on the block), so a grid vertex evaluated
/// from two blocks gets the same value and the surface stays watertight. A field may depend on
/// the grid spacing (a blend about a cell wide), which is given with the state and the covers.
pub(crate) trait Implicit: Sync {
    /// Per-block query state.
    type Local: Send;
    /// A fresh query state for a grid of spacing `spacing`.
    fn local(&self, spacing: f64) -> Self::Local;
    /// The balls the candidate blocks are drawn from, for a grid of spacing `spacing`.
    fn covers(&self, spacing: f64) -> Vec<Cover<'_>>;
    /// Prepares `local` for queries within `reach` of `center`.
    fn prepare(&self, center: DVec3, reach: f64, local: &mut Self::Local);
    /// The field at `p`, with a lower bound, for pruning the octree.
    fn probe(&self, p: DVec3, local: &Self::Local) -> Probe;
    /// The field at `p` and its curve parameter, for placing surface vertices.
    fn value(&self, p: DVec3, local: &Self::Local) -> (f64, f64);
    /// A bound on `|f(q) - f(p)| / |q - p|` for `|q - p| <= reach`, where `p` has (snapped)
    /// value `value` and parameter `param`; infinity when there is none.
    fn lipschitz(&self, value: f64, param: f64, reach: f64) -> f64;
}

/// The tube `dist(p, curve) = radius` around one curve.
pub(crate) struct OneTube<'a, C: TubeCurve> {
    pub field: CurveField<'a, C>,
    pub band: Band,
    /// The largest gap between consecutive samples.
    gap: f64,
    /// How much a query farther than `band.exact_within` from the curve may over-estimate.
    far_slack: f64,
}

impl<'a, C: TubeCurve> OneTube<'a, C> {
    pub(crate) fn new(field: CurveField<'a, C>, band: Band) -> Self {
        let gap = field.gap();
        let far_slack = 0.5 * gap + (band.r_max - band.r_min);
        Self { field, band, gap, far_slack }
    }

    /// The largest gap between consecutive curve samples.
    pub(crate) fn gap(&self) -> f64 {
        self.gap
    }
}

impl<C: TubeCurve> Implicit for OneTube<'_, C> {
    /// Indices of the curve samples that can be nearest within the block.
    type Local = Vec<u32>;

    fn local(&self, _spacing: f64) -> Vec<u32> {
        Vec::new()
    }

    fn covers(&self, _spacing: f64) -> Vec<Cover<'_>> {
        vec![Cover {
            samples: self.field.samples(),
            outer: self.band.r_max + 0.5 * self.gap,
            inner: self.band.r_min,
        }]
    }

    fn prepare(&self, center: DVec3, reach: f64, local: &mut Vec<u32>) {
        self.field.candidates(center, reach, local);
    }

    fn probe(&self, p: DVec3, local: &Vec<u32>) -> Probe {
        let c = self.field.closest(p, local);
        let slack = if c.dist > self.band.exact_within { self.far_slack } else { 0.0 };
        Probe { value: c.dist - self.field.curve.radius(c.t), param: c.t, slack }
    }

    fn value(&self, p: DVec3, local: &Vec<u32>) -> (f64, f64) {
        self.field.value(p, local)
    }

    fn lipschitz(&self, value: f64, param: f64, reach: f64) -> f64 {
        // The radius slope near the closest point, where that point is known exactly.
        let slope = if value + self.field.curve.radius(param) <= self.band.exact_within {
            self.field.curve.radius_slope_near(param, self.band.reach_s(reach))
        } else {
            self.band.radius_slope
        };
        self.band.lipschitz(reach, slope)
    }
}
