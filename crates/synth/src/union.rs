//! The union of several tubes, the solid of a branching tree, with a chamfer about a grid cell
//! wide where sibling tubes meet:
//!
//! `F = min(min_k f_k, min_g (f_g1 + f_g2) / 2 - δ)`, `f_g1 <= f_g2` the two least of the
//! fields of the tubes in sibling group `g`.
//!
//! Why not the sharp `min_k f_k`: where two siblings leave their junction at a small angle the
//! outside between their walls is a wedge as sharp as that angle, and wherever it is thinner
//! than a tetrahedron's longest edge (√3 h) tetrahedra bridge it in patches, punching handles
//! into the surface. A smooth min still narrows to a point. The chamfer fills the wedge exactly
//! where it is narrower than 2δ (there `f_g1 + f_g2`, the wall-to-wall width, is below 2δ)
//! right across, so what is left is at least 2δ > √3 h wide, and it meets the walls at creases
//! of 90° or more. Only siblings: a child meets its parent's end sphere at an outside angle of
//! 180° - acos(ratio) >= 108°, no narrow wedge, and a chamfer would lift such shallow creases
//! by up to δ. Away from the crotches the surface is exactly the union, every vertex at its
//! branch's radius from its axis. `F` is the min of 1-Lipschitz functions (and means of two),
//! so the octree's bound carries over.

use glam::DVec3;

use crate::field::TubeCurve;
use crate::implicit::{Cover, Implicit, OneTube, Probe};

/// The chamfer's half-width δ, in grid cells: the channel left is 2δ = 2 h > √3 h wide.
const CHAMFER_CELLS: f64 = 1.0;

/// The union of tubes around curves of one type.
pub(crate) struct TubeUnion<'a, C: TubeCurve> {
    parts: Vec<OneTube<'a, C>>,
    /// The sibling group of each part (`None`: no chamfer); a group's parts are consecutive.
    groups: Vec<Option<usize>>,
    /// Added to part `k`'s curve parameter: the parts' domains laid end to end, so a parameter
    /// names its part and its place along it (the end planes' zones and the vertex order rely
    /// on that).
    offsets: Vec<f64>,
}

/// The query state of a block: every part's candidate samples, which parts can matter
/// anywhere in the block, and the chamfer's half-width.
pub(crate) struct UnionLocal {
    cands: Vec<Vec<u32>>,
    active: Vec<usize>,
    chamfer: f64,
}

/// Folds the parts' values, in part order, into the chamfered union: the least value and its
/// parameter, and each sibling group's two least values.
struct Fold {
    chamfer: f64,
    least: f64,
    param: f64,
    group: Option<usize>,
    two: [f64; 2],
    /// The least chamfer term of the groups done.
    blended: f64,
}

impl Fold {
    fn new(chamfer: f64) -> Self {
        Self {
            chamfer,
            least: f64::INFINITY,
            param: f64::NAN,
            group: None,
            two: [f64::INFINITY; 2],
            blended: f64::INFINITY,
        }
    }

    fn push(&mut self, f: f64, param: f64, group: Option<usize>) {
        // Strictly less: ties go to the lowest part, whichever block asks.
        if f < self.least {
            self.least = f;
            self.param = param;
        }
        if group != self.group {
            self.end_group();
            self.group = group;
        }
        if group.is_some() {
            if f < self.two[0] {
                self.two = [f, self.two[0]];
            } else if f < self.two[1] {
                self.two[1] = f;
            }
        }
    }

    fn end_group(&mut self) {
        let term = 0.5 * (self.two[0] + self.two[1]) - self.chamfer;
        self.blended = self.blended.min(term);
        self.two = [f64::INFINITY; 2];
    }

    /// The chamfered union and the least value's parameter.
    fn finish(mut self) -> (f64, f64) {
        self.end_group();
        (self.least.min(self.blended), self.param)
    }
}

impl<'a, C: TubeCurve> TubeUnion<'a, C> {
    /// The union of `parts`; parts of one sibling group (`groups`) are chamfered together and
    /// must be consecutive.
    pub(crate) fn new(parts: Vec<OneTube<'a, C>>, groups: Vec<Option<usize>>) -> Self {
        assert_eq!(parts.len(), groups.len(), "one group per part");
        let mut runs = groups.clone();
        runs.dedup();
        let mut ids: Vec<usize> = runs.into_iter().flatten().collect();
        let n = ids.len();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), n, "a sibling group's parts must be consecutive");
        let mut offsets = Vec::with_capacity(parts.len());
        let mut next = 0.0;
        for part in &parts {
            let (t0, t1) = part.field.curve.domain();
            offsets.push(next - t0);
            // A unit of parameter between parts keeps their ranges apart.
            next += t1 - t0 + 1.0;
        }
        Self { parts, groups, offsets }
    }

    /// The union's parameter of part `part`'s curve parameter `t`.
    pub(crate) fn param(&self, part: usize, t: f64) -> f64 {
        self.offsets[part] + t
    }

    /// The chamfer's half-width on a grid of spacing `spacing`.
    pub(crate) fn chamfer(spacing: f64) -> f64 {
        CHAMFER_CELLS * spacing
    }
}

impl<C: TubeCurve> Implicit for TubeUnion<'_, C> {
    type Local = UnionLocal;

    fn local(&self, spacing: f64) -> UnionLocal {
        UnionLocal {
            cands: vec![Vec::new(); self.parts.len()],
            active: Vec::new(),
            chamfer: Self::chamfer(spacing),
        }
    }

    /// The tubes' covers, widened by the chamfer (its surface is within δ of a wall).
    fn covers(&self, spacing: f64) -> Vec<Cover<'_>> {
        let chamfer = Self::chamfer(spacing);
        self.parts
            .iter()
            .flat_map(|p| p.covers(spacing))
            .map(|c| Cover { outer: c.outer + chamfer, ..c })
            .collect()
    }

    /// Drops the parts that cannot matter anywhere within `reach` of `center`, so a query
    /// costs about one tube's. For `p` there, part `k`'s computed value is at most
    /// `nearest_k + reach - r_min` (its nearest sample is a candidate) and at least
    /// `nearest_k - gap - reach - r_max` (no curve point is farther than a gap from a sample).
    /// A part whose least value exceeds some part's greatest by 2δ changes neither the least
    /// value nor any chamfer term below it, so the value at `p` is the same whichever block
    /// asks.
    fn prepare(&self, center: DVec3, reach: f64, local: &mut UnionLocal) {
        let mut lowest_upper = f64::INFINITY;
        let mut lower = Vec::with_capacity(self.parts.len());
        for (part, cands) in self.parts.iter().zip(&mut local.cands) {
            let nearest = part.field.candidates(center, reach, cands);
            lowest_upper = lowest_upper.min(nearest + reach - part.band.r_min);
            lower.push(nearest - part.gap() - reach - part.band.r_max);
        }
        let limit = lowest_upper + 2.0 * local.chamfer;
        local.active.clear();
        local.active.extend((0..self.parts.len()).filter(|&k| lower[k] <= limit));
    }

    fn probe(&self, p: DVec3, local: &UnionLocal) -> Probe {
        let (mut value, mut lower) = (Fold::new(local.chamfer), Fold::new(local.chamfer));
        for &k in &local.active {
            let probe = self.parts[k].probe(p, &local.cands[k]);
            value.push(probe.value, self.param(k, probe.param), self.groups[k]);
            lower.push(probe.value - probe.slack, 0.0, self.groups[k]);
        }
        let (value, param) = value.finish();
        // The chamfered union grows with every argument, so lower bounds give a lower bound.
        let (lower, _) = lower.finish();
        Probe { value, param, slack: (value - lower).max(0.0) }
    }

    fn value(&self, p: DVec3, local: &UnionLocal) -> (f64, f64) {
        let mut fold = Fold::new(local.chamfer);
        for &k in &local.active {
            let (f, t) = self.parts[k].value(p, &local.cands[k]);
            fold.push(f, self.param(k, t), self.groups[k]);
        }
        fold.finish()
    }

    /// The min of fields (and the mean of two) is as Lipschitz as the steepest of them.
    fn lipschitz(&self, _value: f64, _param: f64, reach: f64) -> f64 {
        self.parts.iter().map(|p| p.band.lipschitz(reach, p.band.radius_slope)).fold(0.0, f64::max)
    }
}
