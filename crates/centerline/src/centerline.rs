//! The result: a polyline of section centroids with a radius per point.

use std::fmt;

use crate::error::CenterlineError;

/// Which algorithm produced a centerline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Method {
    /// The published 3D-MCE: breadth-first rings and their vertex centroids.
    Paper,
    /// The rings refined by planar cuts normal to the centerline (lumen's default).
    Planar,
}

impl Method {
    /// The name used on the command line and in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Method::Paper => "paper",
            Method::Planar => "planar",
        }
    }

    /// The method named `name` (as [`Method::name`] spells it).
    pub fn from_name(name: &str) -> Option<Self> {
        [Method::Planar, Method::Paper].into_iter().find(|m| m.name() == name)
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A centerline ordered from inlet to outlet, one entry per point in each buffer.
#[derive(Clone, Debug, PartialEq)]
pub struct Centerline {
    /// Point positions.
    pub points: Vec<[f64; 3]>,
    /// Radius at each point. `planar`: the maximum inscribed sphere's radius, the distance
    /// from the point to the nearest surface vertex (as VMTK's MaximumInscribedSphereRadius;
    /// on a coarse mesh the flat faces between the vertices come a few percent nearer).
    /// `paper`: the mean distance of the section's vertices to the centroid, as the paper
    /// defines it.
    pub radii: Vec<f64>,
    /// Mean radius of each point's section: the mean distance of the section's boundary to
    /// its centroid (`planar`: the cut's points moved onto the wall, weighted by length;
    /// `paper`: the ring's vertices).
    pub section_radii: Vec<f64>,
    /// Area of each point's section (`planar`: the cut's, bounded by the wall; at an end its
    /// loop's polygon; `paper`, which has no polygon: π times the section radius squared).
    pub section_areas: Vec<f64>,
    /// Arc length from the first point along the polyline.
    pub arc_length: Vec<f64>,
    /// Unit tangent at each point, towards the outlet.
    pub tangents: Vec<[f64; 3]>,
    /// The algorithm that produced it.
    pub method: Method,
}

impl Centerline {
    /// Builds a centerline whose section radii are its radii.
    pub fn new(points: Vec<[f64; 3]>, radii: Vec<f64>, method: Method) -> Self {
        let section_radii = radii.clone();
        Self::with_section_radii(points, radii, section_radii, method)
    }

    /// Builds a centerline from points and both radii, computing arc length and tangents.
    pub fn with_section_radii(
        points: Vec<[f64; 3]>,
        radii: Vec<f64>,
        section_radii: Vec<f64>,
        method: Method,
    ) -> Self {
        debug_assert_eq!(points.len(), radii.len());
        debug_assert_eq!(points.len(), section_radii.len());
        let section_areas = section_radii.iter().map(|r| std::f64::consts::PI * r * r).collect();
        let mut arc_length = Vec::with_capacity(points.len());
        let mut s = 0.0;
        for (i, p) in points.iter().enumerate() {
            if i > 0 {
                s += distance(points[i - 1], *p);
            }
            arc_length.push(s);
        }
        let tangents = tangents(&points);
        Self { points, radii, section_radii, section_areas, arc_length, tangents, method }
    }

    /// The same centerline with measured section areas, one per point.
    pub fn with_section_areas(self, section_areas: Vec<f64>) -> Self {
        debug_assert_eq!(self.points.len(), section_areas.len());
        Self { section_areas, ..self }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether it has no points.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Total length along the polyline.
    pub fn length(&self) -> f64 {
        self.arc_length.last().copied().unwrap_or(0.0)
    }

    /// `parts` end to end, each `(line, skip)` without its first `skip` points (a point it
    /// shares with the part before); `None` for no parts.
    pub(crate) fn concatenated(parts: &[(&Centerline, usize)]) -> Option<Self> {
        let (first, _) = parts.first()?;
        let (mut points, mut radii, mut section_radii) = (Vec::new(), Vec::new(), Vec::new());
        let mut areas = Vec::new();
        for &(cl, skip) in parts {
            points.extend_from_slice(cl.points.get(skip..).unwrap_or_default());
            radii.extend_from_slice(cl.radii.get(skip..).unwrap_or_default());
            section_radii.extend_from_slice(cl.section_radii.get(skip..).unwrap_or_default());
            areas.extend_from_slice(cl.section_areas.get(skip..).unwrap_or_default());
        }
        Some(
            Self::with_section_radii(points, radii, section_radii, first.method)
                .with_section_areas(areas),
        )
    }

    /// The same centerline run the other way, from outlet to inlet.
    pub fn reversed(&self) -> Self {
        let rev = |v: &[f64]| v.iter().rev().copied().collect();
        let points = self.points.iter().rev().copied().collect();
        Self::with_section_radii(points, rev(&self.radii), rev(&self.section_radii), self.method)
            .with_section_areas(rev(&self.section_areas))
    }

    /// The centerline resampled at uniform arc length `step`: points at 0, step, 2 step, ...
    /// and the last point, everything interpolated linearly along the polyline.
    pub fn resampled(&self, step: f64) -> Result<Self, CenterlineError> {
        if !(step.is_finite() && step > 0.0) {
            return Err(CenterlineError::InvalidParameter {
                name: "step",
                value: step,
                reason: "must be finite and > 0",
            });
        }
        let total = self.length();
        // Bounded by the caller's step, so refuse a count that would not fit in memory.
        let count = (total / step).floor();
        if count > 1e8 {
            return Err(CenterlineError::InvalidParameter {
                name: "step",
                value: step,
                reason: "gives more than 100 million points",
            });
        }
        let mut targets: Vec<f64> = (0..=count as usize).map(|j| j as f64 * step).collect();
        if self.len() > 1 && total - targets.last().copied().unwrap_or(0.0) > 1e-9 * total {
            targets.push(total);
        }
        if self.is_empty() {
            targets.clear();
        }
        let (mut points, mut radii, mut section_radii) = (Vec::new(), Vec::new(), Vec::new());
        let mut areas = Vec::new();
        let mut i = 0;
        for s in targets {
            while i + 2 < self.len() && self.arc_length[i + 1] < s {
                i += 1;
            }
            let (p, r, q, area) = if self.len() == 1 {
                (self.points[0], self.radii[0], self.section_radii[0], self.section_areas[0])
            } else {
                let (s0, s1) = (self.arc_length[i], self.arc_length[i + 1]);
                let w = if s1 > s0 { ((s - s0) / (s1 - s0)).clamp(0.0, 1.0) } else { 0.0 };
                // Exact at the ends, so the first and last points are kept bit for bit.
                let lerp = |a: f64, b: f64| match w {
                    0.0 => a,
                    1.0 => b,
                    _ => a + (b - a) * w,
                };
                let (a, b) = (self.points[i], self.points[i + 1]);
                (
                    [lerp(a[0], b[0]), lerp(a[1], b[1]), lerp(a[2], b[2])],
                    lerp(self.radii[i], self.radii[i + 1]),
                    lerp(self.section_radii[i], self.section_radii[i + 1]),
                    lerp(self.section_areas[i], self.section_areas[i + 1]),
                )
            };
            points.push(p);
            radii.push(r);
            section_radii.push(q);
            areas.push(area);
        }
        Ok(Self::with_section_radii(points, radii, section_radii, self.method)
            .with_section_areas(areas))
    }
}

/// Unit tangents: the direction from the previous point to the next (one-sided at the
/// ends), which on a polyline with even spacing is the chord's direction and is exact on
/// circular arcs.
fn tangents(points: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let n = points.len();
    let mut out = Vec::with_capacity(n);
    let mut last = [0.0, 0.0, 1.0];
    for i in 0..n {
        let (a, b) = (points[i.saturating_sub(1)], points[(i + 1).min(n - 1)]);
        let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if len > 0.0 && len.is_finite() {
            last = d.map(|c| c / len);
        }
        out.push(last);
    }
    out
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}
