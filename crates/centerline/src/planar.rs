//! The default method: the paper's sections refined by planar cuts normal to the centerline.

use glam::DVec3;
use lumen_mesh::{Mesh, Topology, VertexId};
use rayon::prelude::*;

use crate::centerline::{Centerline, Method};
use crate::chords::fill_chords;
use crate::clustering::EndSections;
use crate::inscribed::nearest_vertex;
use crate::plane_cut::{
    cut_polygon_listed, lobe_centre, polygon_centroid, polygon_contains, polygon_pole,
    polygon_section, radii_about, Plane,
};
use crate::raw_line::RawLine;
use crate::reroute::{reroute, Line};
use crate::revisits::drop_revisits;
use crate::sections::Sections;
use crate::smooth::{smooth, smooth_tilted};
use crate::wall::wall_section;

/// How many times the cuts are re-aimed along the tangent of the previous pass.
const PASSES: usize = 3;
/// Half-widths, in local radii, of the smoothing of the points the tangents are taken from
/// and of the output points (chosen on the lumen-synth helices and colon; see docs/method.md).
const TANGENT_SMOOTHING: f64 = 1.0;
const POINT_SMOOTHING: f64 = 2.0;
/// A cut's centroid whose distance from the wall is under this many equivalent radii
/// (sqrt(area / π)) is in a waist of its section; the section's pole replaces it where the
/// pole is `CLEARER` times as far from the wall. A circle's centroid is one radius from it, an
/// ellipse's of aspect 4 half an equivalent radius (and its pole is its centre); on the
/// real colons in `../shared`, poles taken below 0.5 came nearer the authors' midlines three
/// times as often as not, and from 0.5 to 0.7 less often than not (docs/accuracy.md).
const WAIST_CLEARANCE: f64 = 0.5;
/// How much farther from the wall than the centroid a waisted section's pole must be.
const CLEARER: f64 = 1.25;
/// How far from its ring's centroid, in ring radii, a cut's centroid may lie. Farther, the
/// cut is of another stretch: the passes walked it away across a tight bend or into the
/// fused limb of a U-turn, and the ring, the front's own section there, is the better point
/// (where it is clear of the wall; see `Surface::cut`). Away from the ends the same holds
/// from the point the cut was aimed at.
const RING_REACH: f64 = 0.75;
/// Within this many ring radii (along the rings' centroids) of a run's end, a boundary loop's
/// or a fork's, the rings are skewed against the sections (an oblique opening, the pieces of
/// a splitting front): a cut may lie up to `END_REACH` ring radii from its ring, and one
/// farther is dropped, not replaced by its ring, except next to a closed tube's far end (a
/// single vertex, round which the rings are the cap's).
const END_RADII: f64 = 4.0;
const END_REACH: f64 = 1.5;
/// The front's levels from the inlet before its rings stand in for cuts that leave by an
/// opening: the first copy the inlet's shape, and a notch in it (a face a repair dropped at
/// the rim) lasts a level or two (a lumen-synth colon with one face in 50 dropped, `messy.rs`:
/// its rings from the third level are 0.11 r off the clean mesh's line, from the fourth
/// within 0.1 r).
const RAGGED_LEVELS: usize = 6;
/// A ring's centroid replaces a cut only where its nearest wall vertex is at least this many
/// ring radii away: a ring across a bend or a fork can have its centroid at the wall or
/// beyond it.
const RING_CLEARANCE: f64 = 0.5;
/// Largest move of an output point by the tilt correction, in local radii: on the
/// lumen-synth colons from 100k triangles up every correction is below it, and it bounds
/// what a noisy radius profile can do (on the 20k colon with its wall moved 0.2 mm out, the
/// correction without this limit moved the line by 0.1 r; with it, by 0.02 r, as the plain
/// fit does).
const TILT_LIMIT: f64 = 0.01;

/// Refines the breadth-first sections into cross-sections normal to the centerline.
///
/// Breadth-first rings tilt on bends (the front on the inner wall runs ahead) and their vertex
/// mean follows vertex density. Here each ring only supplies a starting point and a seed
/// vertex: the tube is cut by the plane through that point normal to the current tangent
/// estimate, the cut's polygon is walked face to face from the seed, and the area centroid of
/// the section that the smooth wall through it bounds (see `wall_section`) becomes the new
/// point. The tangent is then re-estimated from the new points (smoothed by
/// local quadratics) and the cuts repeated; the final points are smoothed the same way. The
/// ends are the centroids of the boundary loops. A cut that is open (the plane leaves the
/// tube near an end) or implausible (far from its ring, much longer or much smaller than the
/// ring) is dropped. Each cut visits only the faces on its loop, so the cost stays O(V + E).
pub fn planar_centerline(
    mesh: &Mesh,
    topology: &Topology,
    ends: &EndSections,
    sections: &Sections,
) -> Centerline {
    let (inlet, outlet) = (End::Loop(&ends.inlet), End::Loop(&ends.outlet));
    finish(mesh, topology, refine(mesh, topology, sections, inlet, outlet, &[]))
}

/// One end of a run of sections.
#[derive(Clone, Copy, Debug)]
pub(crate) enum End<'a> {
    /// A boundary loop (or a cap's tip, a single vertex): its section is the polygon.
    Loop(&'a [VertexId]),
    /// A piece of the front (a branch's end at a fork): its vertices' centroid.
    Ring(&'a [VertexId]),
}

impl<'a> End<'a> {
    fn vertices(self) -> &'a [VertexId] {
        match self {
            End::Loop(vs) | End::Ring(vs) => vs,
        }
    }

    /// Centroid, mean radius and area (a ring has no polygon: π r²).
    fn section(self, mesh: &Mesh) -> (DVec3, f64, f64) {
        match self {
            End::Loop(vs) => loop_section(mesh, vs),
            End::Ring(vs) => {
                let (c, r) = ring(mesh, vs);
                (c, r, std::f64::consts::PI * r * r)
            }
        }
    }
}

/// The planar cuts along `sections` (whose first and last are `start` and `end`) on the
/// surface less the vertices marked in `blocked` (none if it is empty): a cut crossing an
/// edge of theirs is dropped, as it runs through a handle cut open there.
pub(crate) fn refine(
    mesh: &Mesh,
    topology: &Topology,
    sections: &Sections,
    start: End<'_>,
    end: End<'_>,
    blocked: &[bool],
) -> RawLine {
    let rings: Vec<(DVec3, f64)> = (0..sections.len())
        .into_par_iter()
        .with_min_len(64)
        .map(|k| ring(mesh, sections.as_csr().group(k)))
        .collect();
    let inlet = start.section(mesh);
    let outlet = end.section(mesh);

    // Each station keeps its current point, or None once dropped.
    let stations = stations(&rings);
    let mut arc = vec![0.0; rings.len()];
    for k in 1..rings.len() {
        arc[k] = arc[k - 1] + rings[k].0.distance(rings[k - 1].0);
    }
    let total = arc.last().copied().unwrap_or(0.0);
    let tip = |e: End<'_>| matches!(e, End::Loop(vs) if vs.len() == 1);
    let opening = |e: End<'_>| matches!(e, End::Loop(vs) if vs.len() > 1);
    // A cut lost by an opening near it (the plane leaves the tube by it) gives way to its
    // ring if the front made that ring `RAGGED_LEVELS` or more from the run's start and
    // before it came to the outlet (after, its rings wrap round the outlet or run into a
    // pouch beyond).
    let came_to_outlet = came_to(topology, sections, end);
    let may_stand_in =
        |k: usize| k >= RAGGED_LEVELS && came_to_outlet.is_none_or(|first| k < first);
    // Per ring: how far from it a cut may lie, and whether the ring may stand in for one
    // farther.
    let reach = |k: usize| {
        let nearer = if arc[k] < total - arc[k] { start } else { end };
        match arc[k].min(total - arc[k]) > END_RADII * rings[k].1 {
            true => {
                Reach { radii: RING_REACH, ring_instead: true, of_aim: true, ring_if_lost: false }
            }
            false => Reach {
                radii: END_REACH,
                ring_instead: tip(nearer),
                of_aim: false,
                ring_if_lost: opening(nearer) && may_stand_in(k),
            },
        }
    };
    let mut points: Vec<Option<DVec3>> = stations.iter().map(|&k| Some(rings[k].0)).collect();
    let mut radii: Vec<f64> = stations.iter().map(|&k| rings[k].1).collect();
    let mut areas: Vec<f64> = vec![0.0; stations.len()];
    // The vertex of each station's last cut nearest its centroid: where the search for its
    // wall distance starts.
    let mut wall_vertices: Vec<Option<VertexId>> = vec![None; stations.len()];
    let mut crescents = Vec::new();
    // The normal of each station's last cut, for the final smoothing's tilt correction.
    let mut normals = vec![DVec3::ZERO; stations.len()];
    let surface = Surface { mesh, topology, blocked };
    for pass in 0..PASSES {
        let last = pass + 1 == PASSES;
        let kept: Vec<usize> = (0..points.len()).filter(|&i| points[i].is_some()).collect();
        let line = polyline(inlet.0, &points, outlet.0);
        let kept_radii: Vec<f64> = kept.iter().map(|&i| radii[i]).collect();
        let line_radii: Vec<f64> =
            [inlet.1].into_iter().chain(kept_radii.iter().copied()).chain([outlet.1]).collect();
        // Tangents from the points smoothed over a radius either way: each point's cut
        // scatters it by a little, and a chord's direction magnifies that.
        let line = smooth(&line, &line_radii, TANGENT_SMOOTHING, false);
        let tangents = tangents(&line, &kept_radii);
        // The cuts of one pass are independent; each is a chain of dependent loads around
        // its loop, so two threads nearly halve the pass.
        let cuts: Vec<Option<Cut>> = kept
            .par_iter()
            .zip(&tangents)
            .map(|(&i, &(t, bend))| {
                let k = stations[i];
                let plane = Plane { origin: points[i].expect("kept"), normal: t };
                let section = sections.as_csr().group(k);
                surface.cut(section, rings[k], reach(k), plane, bend, last)
            })
            .collect();
        for ((&i, cut), &(t, _)) in kept.iter().zip(cuts).zip(&tangents) {
            if last {
                normals[i] = t;
            }
            match cut {
                Some(cut) => {
                    if let Some(pole) = cut.pole {
                        crescents.push((cut.centroid, pole));
                    }
                    points[i] = Some(cut.centroid);
                    radii[i] = cut.radius;
                    areas[i] = cut.area;
                    wall_vertices[i] = cut.wall;
                }
                None => points[i] = None,
            }
        }
    }

    let kept = points.iter().zip(radii).zip(areas).zip(wall_vertices).zip(normals);
    let kept = kept.filter_map(|((((p, r), a), w), t)| p.map(|p| (p, r, a, w, t)));
    let mut raw = RawLine {
        crescents,
        points: vec![inlet.0],
        radii: vec![inlet.1],
        areas: vec![inlet.2],
        walls: vec![start.vertices().to_vec()],
        normals: vec![DVec3::ZERO],
    };
    for (p, r, a, w, t) in kept {
        raw.normals.push(t);
        raw.points.push(p);
        raw.radii.push(r);
        raw.areas.push(a);
        raw.walls.push(w.into_iter().collect());
    }
    raw.points.push(outlet.0);
    raw.radii.push(outlet.1);
    raw.areas.push(outlet.2);
    raw.walls.push(end.vertices().to_vec());
    raw.normals.push(DVec3::ZERO);
    raw
}

/// The inner rings a cut is made at: a quarter of a radius apart along the ring centroids
/// (closer cuts add points, not accuracy).
fn stations(rings: &[(DVec3, f64)]) -> Vec<usize> {
    let mut stations = Vec::new();
    let mut travelled = 0.0;
    let inner = 1..rings.len().saturating_sub(1);
    for (k, pair) in rings.windows(2).enumerate().map(|(i, w)| (i + 1, w)) {
        if !inner.contains(&k) {
            continue;
        }
        travelled += pair[0].0.distance(pair[1].0);
        if travelled >= 0.25 * pair[1].1 {
            stations.push(k);
            travelled = 0.0;
        }
    }
    stations
}

/// The first of `sections` (less the last, the loop itself) with a vertex beside `end`'s
/// loop, found from the last back: where the front came to that opening. After it the
/// front's rings wrap round the loop, or run into a pouch beyond it. `None` for an end that is
/// not an opening.
fn came_to(topology: &Topology, sections: &Sections, end: End<'_>) -> Option<usize> {
    let End::Loop(vs) = end else { return None };
    if vs.len() < 2 {
        return None;
    }
    let held: ahash::AHashSet<VertexId> = vs.iter().copied().collect();
    let csr = sections.as_csr();
    let beside =
        |k: usize| csr.group(k).iter().any(|&v| topology.neighbours(v).any(|w| held.contains(&w)));
    let mut first = None;
    for k in (0..sections.len().saturating_sub(1)).rev() {
        match beside(k) {
            true => first = Some(k),
            false if first.is_some() => break,
            false => {}
        }
    }
    first
}

/// The surface the cuts are made on: a cut crossing an edge of a `blocked` vertex is
/// dropped (none if it is empty).
struct Surface<'a> {
    mesh: &'a Mesh,
    topology: &'a Topology,
    blocked: &'a [bool],
}

impl Surface<'_> {
    /// The cut of `plane` through the section `section` (whose ring is `ring`): its
    /// centroid, wall-aware, and (in the `last` pass) its radii and wall vertex; `None`
    /// where the cut is lost or implausible. A cut that is plausible but for lying beyond
    /// `reach` of its ring (or of the plane's origin, where `reach` says so) gives way to the
    /// ring's centroid where `reach` allows and that centroid is clear of the wall.
    fn cut(
        &self,
        section: &[VertexId],
        ring: (DVec3, f64),
        reach: Reach,
        plane: Plane,
        bend: DVec3,
        last: bool,
    ) -> Option<Cut> {
        let Surface { mesh, topology, blocked } = *self;
        let pos = |v: VertexId| DVec3::from(mesh.position(v).map(f64::from));
        let (p, t) = (plane.origin, plane.normal);
        let seed = section
            .iter()
            .copied()
            .min_by(|&a, &b| (pos(a) - p).dot(t).abs().total_cmp(&(pos(b) - p).dot(t).abs()))?;
        let ring_r = ring.1;
        let max_faces = 64 + 8 * section.len();
        // Room for the cut at once (grown from nothing it was copied a dozen times), but not
        // for the widest levels' at once: a buffer from 256 KiB would be populated whole.
        let mut edges = Vec::with_capacity((2 * section.len() + 16).min(4096));
        // The ring's centroid, for a cut it stands in for, where it is clear of the wall.
        let ring_cut = || {
            let clear = nearest_vertex(mesh, topology, ring.0, [seed])
                .is_some_and(|(_, d)| d >= RING_CLEARANCE * ring_r);
            let area = std::f64::consts::PI * ring_r * ring_r;
            let cut = Cut { centroid: ring.0, radius: ring_r, area, wall: Some(seed), pole: None };
            clear.then_some(cut)
        };
        let mut distances = Vec::with_capacity(edges.capacity());
        let wall = Some((bend, &mut distances));
        let Some(mut polygon) =
            cut_polygon_listed(mesh, topology, &plane, seed, max_faces, Some(&mut edges), wall)
        else {
            // Lost: near an opening, the plane leaves the tube by it.
            return if reach.ring_if_lost { ring_cut() } else { None };
        };
        if !blocked.is_empty() && edges.iter().flatten().any(|&v| blocked[v as usize]) {
            return None;
        }
        let (mut centroid, mut area, perimeter) = polygon_centroid(&polygon, t)?;
        // The chords cut inside the wall, unevenly around the section. The wall section is
        // taken about the cut's origin, the last pass's point: the passes re-centre it.
        if let Some(wall) = wall_section(&plane, &mut polygon, &distances, area) {
            (centroid, area) = wall;
        }
        let equivalent = (area / std::f64::consts::PI).sqrt();
        // A cut much longer than its ring (the plane ran along the wall) or much smaller (it
        // caught a pocket of the wall, not the lumen), or far from it (below).
        let sized = perimeter < 4.0 * std::f64::consts::TAU * ring_r
            && equivalent > 0.3 * ring_r
            && equivalent < 3.0 * ring_r;
        if !sized {
            return None;
        }
        // Away from the ends a cut may not jump from the point it was aimed at (the pass
        // before's) either: on a tight bend a plane tilted by that pass's points cuts a long
        // oblique section whose centroid can lie across the bend yet within reach of the
        // ring, and the next pass's tangents then follow it.
        let jumped = reach.of_aim && centroid.distance(p) >= reach.radii * ring_r;
        if centroid.distance(ring.0) >= reach.radii * ring_r || jumped {
            return if reach.ring_instead { ring_cut() } else { None };
        }
        if !last {
            return Some(Cut { centroid, radius: equivalent, area, wall: None, pole: None });
        }
        // The radii only for the cuts that are kept.
        let (clearance, mean) = radii_about(&polygon, centroid);
        let nearest = edges.iter().flatten().copied().min_by(|&a, &b| {
            let d = |v: u32| pos(VertexId(v)).distance_squared(centroid);
            d(a).total_cmp(&d(b))
        });
        // A bent, flattened lumen's section is a crescent, and its area centroid can lie
        // outside it: the output point is then the section's pole. A section with a waist (a
        // pocket or a second lobe beside the lumen) has its centroid in the waist, close to
        // the wall: where some point is markedly clearer, the line runs through that one, the
        // centre of about the largest inscribed circle, as medial-axis centerlines do.
        let pole = if !polygon_contains(&polygon, t, centroid) {
            Some(polygon_pole(&polygon, t)?.0)
        } else if clearance < WAIST_CLEARANCE * equivalent {
            let pole = polygon_pole(&polygon, t).filter(|&(_, c)| c > CLEARER * clearance);
            pole.map(|(q, _)| q)
        } else {
            None
        };
        // A section that also spans a neighbouring limb (a U-turn whose limbs the surface
        // fuses) has its centroid between the two, outside the empty circle about the point
        // the cut was aimed at: the line keeps to that point's lobe, its centre by a climb.
        // (The distance to the wall changes by at most the distance moved, so a centroid
        // nearer `p` than half its own clearance is inside that circle, and most cuts skip
        // the test.)
        let pole = pole.or_else(|| {
            if 2.0 * centroid.distance(p) < clearance {
                return None;
            }
            let c = polygon_contains(&polygon, t, p).then(|| radii_about(&polygon, p).0)?;
            (centroid.distance(p) > c).then(|| lobe_centre(&polygon, t, p, c))
        });
        Some(Cut { centroid, radius: mean, area, wall: nearest.map(VertexId), pole })
    }
}

/// The refined points smoothed, kept in the bounding box, any segment that still passes
/// through the wall rerouted through the lumen, with their inscribed radii.
pub(crate) fn finish(mesh: &Mesh, topology: &Topology, mut raw: RawLine) -> Centerline {
    fill_chords(mesh, topology, &mut raw);
    // Inner points only: an end is an opening's centroid or a junction, which a junction's
    // other branches start or end at too (it can be a cut's centroid, kept by `join`).
    let inner = 1..raw.points.len().saturating_sub(1);
    for &(centroid, pole) in &raw.crescents {
        if let Some(k) = raw.points[inner.clone()].iter().position(|p| *p == centroid) {
            // A pole does not move with its cut's tilt as a centroid does.
            (raw.points[k + 1], raw.normals[k + 1]) = (pole, DVec3::ZERO);
        }
    }
    drop_revisits(&mut raw);
    // The points themselves smoothed over two radii either way: on folds and on coarse
    // meshes the cuts' errors alternate from station to station and average out, and on a
    // fold's flank a cut shifts with any tilt of its plane, so the fit takes that shift in
    // and the flanks count for less.
    let points = raw.points;
    let normals = raw.normals;
    debug_assert_eq!(points.len(), normals.len());
    // The fit that takes each cut's tilt shift in (see `tilt_sensitivity`) moves a point
    // from the plain fit's by the error it models, a fraction of a percent of the radius on
    // the synthetic colons; where the radius profile is noisy (a coarse mesh, a collapsed
    // real lumen) it asks for more, and is held to TILT_LIMIT.
    let plain = smooth(&points, &raw.radii, POINT_SMOOTHING, true);
    let tilt = tilt_sensitivity(&points, &raw.radii, &normals);
    let out_points: Vec<DVec3> = if tilt.iter().all(|&d| d == 0.0) {
        plain
    } else {
        let tilted =
            smooth_tilted(&points, &raw.radii, POINT_SMOOTHING, true, Some((&tilt, &normals)));
        (0..points.len())
            .map(|i| match tilted[i] == points[i] {
                // No tilted fit there (too few neighbours, or one pulled far off).
                true => plain[i],
                false => {
                    plain[i] + (tilted[i] - plain[i]).clamp_length_max(TILT_LIMIT * raw.radii[i])
                }
            })
            .collect()
    };
    // On a real tube every point is a radius inside the walls; on a pathological mesh (a
    // spike, an end folded over itself) smoothing could overshoot, and no point may leave
    // the mesh's bounding box.
    let (lo, hi) = mesh.bounding_box().map_or((DVec3::ZERO, DVec3::ZERO), |(lo, hi)| {
        (DVec3::from(lo.map(f64::from)), DVec3::from(hi.map(f64::from)))
    });
    let mut out_points: Vec<DVec3> = out_points.iter().map(|p| p.clamp(lo, hi)).collect();
    let nearest = |points: &[DVec3], walls: &[Vec<VertexId>]| -> Vec<_> {
        points
            .par_iter()
            .zip(walls)
            .map(|(&p, w)| nearest_vertex(mesh, topology, p, w.iter().copied()))
            .collect()
    };
    let mut near = nearest(&out_points, &raw.walls);
    // Last, so that nothing after it can take a segment through the wall again.
    let line = Line {
        points: &mut out_points,
        radii: &mut raw.radii,
        areas: &mut raw.areas,
        walls: &mut raw.walls,
    };
    if reroute(mesh, topology, line, &near) {
        // A path through a surface that does not close it (a soup) can leave the box too.
        out_points.iter_mut().for_each(|p| *p = p.clamp(lo, hi));
        near = nearest(&out_points, &raw.walls);
    }
    let inscribed = near.iter().map(|n| n.map_or(f64::INFINITY, |(_, d)| d)).collect();
    let points = out_points.iter().map(|p| p.to_array()).collect();
    Centerline::with_section_radii(points, inscribed, raw.radii, Method::Planar)
        .with_section_areas(raw.areas)
}

/// Per point, how far its cut's centroid moves sideways per radian of tilt of its plane,
/// along the tilt: `-r r'` on a wall whose radius `r` changes by `r'` per unit length alike
/// all round (a fold's flank: the tilted plane meets the wall nearer the axis on one side and
/// farther on the other), `r'` taken over two points either way (half a radius between
/// stations); zero for a point with no cut normal.
fn tilt_sensitivity(points: &[DVec3], radii: &[f64], normals: &[DVec3]) -> Vec<f64> {
    const SPAN: usize = 2;
    let n = points.len();
    let mut s = vec![0.0; n];
    for i in 1..n {
        s[i] = s[i - 1] + points[i].distance(points[i - 1]);
    }
    (0..n)
        .map(|j| {
            let (a, b) = (j.saturating_sub(SPAN).max(1), (j + SPAN).min(n.saturating_sub(2)));
            if normals[j] == DVec3::ZERO || b <= a || s[b] <= s[a] {
                return 0.0;
            }
            -radii[j] * (radii[b] - radii[a]) / (s[b] - s[a])
        })
        .collect()
}

/// A station's cut: its centroid, mean (or, before the last pass, equivalent) radius, area,
/// the vertex its wall distance search starts from and, for a crescent, its pole (last pass
/// only).
struct Cut {
    centroid: DVec3,
    radius: f64,
    area: f64,
    wall: Option<VertexId>,
    pole: Option<DVec3>,
}

/// How far from its ring a station's cut may lie (`RING_REACH`, `END_REACH`).
#[derive(Clone, Copy, Debug)]
struct Reach {
    /// In ring radii.
    radii: f64,
    /// Whether the ring's centroid stands in for a cut beyond that.
    ring_instead: bool,
    /// Whether the cut is also held to that reach of the point it was aimed at.
    of_aim: bool,
    /// Whether the ring stands in for a cut that is lost (near an opening: the plane leaves
    /// the tube by it).
    ring_if_lost: bool,
}

/// Inlet point, the kept stations, outlet point.
fn polyline(inlet: DVec3, points: &[Option<DVec3>], outlet: DVec3) -> Vec<DVec3> {
    let mut line = vec![inlet];
    line.extend(points.iter().flatten());
    line.push(outlet);
    line
}

/// Unit tangent and curvature vector at each inner point of `line` (excluding its two ends;
/// `radii` has one entry per inner point), from the points one local radius behind and
/// ahead: the chord between them and their second difference. Long enough to average out the
/// scatter of neighbouring points, short enough to follow the bends.
fn tangents(line: &[DVec3], radii: &[f64]) -> Vec<(DVec3, DVec3)> {
    let mut s = vec![0.0; line.len()];
    for i in 1..line.len() {
        s[i] = s[i - 1] + line[i].distance(line[i - 1]);
    }
    let at = |target: f64| {
        let target = target.clamp(0.0, s[line.len() - 1]);
        let i = s.partition_point(|&x| x < target).clamp(1, line.len() - 1);
        let w = if s[i] > s[i - 1] { (target - s[i - 1]) / (s[i] - s[i - 1]) } else { 0.0 };
        line[i - 1].lerp(line[i], w)
    };
    (1..line.len() - 1)
        .map(|i| {
            let h = radii[i - 1];
            let (ahead, behind) = (at(s[i] + h), at(s[i] - h));
            let t = (ahead - behind).try_normalize().unwrap_or(DVec3::Z);
            // The second difference over the spans actually there (shorter near the ends).
            let (a, b) = (s[i] - (s[i] - h).max(0.0), (s[i] + h).min(s[line.len() - 1]) - s[i]);
            let bend = if a > 0.0 && b > 0.0 {
                2.0 * ((behind - line[i]) * b + (ahead - line[i]) * a) / (a * b * (a + b))
            } else {
                DVec3::ZERO
            };
            (t, bend - t * bend.dot(t))
        })
        .collect()
}

/// Centroid and mean distance from it of a set of vertices.
pub(crate) fn ring(mesh: &Mesh, vs: &[VertexId]) -> (DVec3, f64) {
    let pos = |v: VertexId| DVec3::from(mesh.position(v).map(f64::from));
    let c = vs.iter().map(|&v| pos(v)).sum::<DVec3>() / vs.len() as f64;
    (c, vs.iter().map(|&v| pos(v).distance(c)).sum::<f64>() / vs.len() as f64)
}

/// Centroid, mean radius and area of a boundary loop, as a polygon in its mean plane.
pub(crate) fn loop_section(mesh: &Mesh, lp: &[VertexId]) -> (DVec3, f64, f64) {
    let pts: Vec<DVec3> =
        lp.iter().map(|&v| DVec3::from(mesh.position(v).map(f64::from))).collect();
    let mean = pts.iter().copied().sum::<DVec3>() / pts.len() as f64;
    // Newell's normal of the (possibly non-planar) loop.
    let normal = (0..pts.len())
        .map(|i| (pts[i] - mean).cross(pts[(i + 1) % pts.len()] - mean))
        .sum::<DVec3>()
        .try_normalize();
    match normal.and_then(|n| polygon_section(&pts, n)) {
        Some(c) => (c.centroid, c.mean_radius, c.area),
        None => {
            let r = pts.iter().map(|p| p.distance(mean)).sum::<f64>() / pts.len() as f64;
            (mean, r, std::f64::consts::PI * r * r)
        }
    }
}

#[cfg(test)]
mod tests {
    use lumen_mesh::Topology;
    use lumen_synth::{irregular_helix, HelixParams};

    use super::*;
    use crate::clustering::{end_sections, EndSections};
    use crate::sections::sections;

    /// An irregular helix of 20k triangles, its topology, ends and front.
    fn helix_front() -> (HelixParams, Mesh, Topology, EndSections, Sections) {
        let params = HelixParams { triangles: 20_000, seed: 3, ..HelixParams::default() };
        let mesh = irregular_helix(&params).unwrap().mesh;
        let topology = Topology::build(&mesh).unwrap();
        let ends = end_sections(&mesh, topology.boundary_loops(), false);
        let s = sections(&mesh, &topology, &ends);
        (params, mesh, topology, ends, s)
    }

    #[test]
    fn a_cut_lost_by_an_opening_the_front_is_coming_to_gives_way_to_its_ring() {
        let (params, mesh, topology, ends, s) = helix_front();
        let mesh = &mesh;
        let group = |k: usize| s.as_csr().group(k);
        // Where the front comes to the outlet (held back after its last ring): the first
        // ring beside it, by a plain search.
        let beside = |k: usize| {
            group(k).iter().any(|&v| topology.neighbours(v).any(|w| ends.outlet.contains(&w)))
        };
        let first = came_to(&topology, &s, End::Loop(&ends.outlet));
        assert_eq!(first, (0..s.len() - 1).find(|&k| beside(k)));
        let k = first.unwrap() - 1;
        let here = ring(mesh, group(k));
        assert!(here.0.distance(ring(mesh, &ends.outlet).0) < 2.0 * params.radius);
        // The ring before it, the plane through it turned nearly along the tube: the cut runs
        // out by the opening.
        let t = (ring(mesh, group(k + 2)).0 - ring(mesh, group(k - 2)).0).normalize();
        let plane =
            Plane { origin: here.0, normal: (t * 0.1 + t.any_orthonormal_vector()).normalize() };
        let surface = Surface { mesh, topology: &topology, blocked: &[] };
        let reach =
            Reach { radii: END_REACH, ring_instead: false, of_aim: false, ring_if_lost: true };
        let cut = |reach: Reach| surface.cut(group(k), here, reach, plane, DVec3::ZERO, true);
        assert!(cut(Reach { ring_if_lost: false, ..reach }).is_none());
        assert_eq!(cut(reach).unwrap().centroid, here.0);
    }

    #[test]
    fn a_cut_far_from_where_it_was_aimed_gives_way_to_its_ring() {
        let (_, mesh, topology, _, s) = helix_front();
        let mesh = &mesh;
        let k = s.len() / 2;
        let group = |k: usize| s.as_csr().group(k);
        let here = ring(mesh, group(k));
        let t = (ring(mesh, group(k + 4)).0 - ring(mesh, group(k - 4)).0).normalize();
        let side = t.any_orthonormal_vector();
        let surface = Surface { mesh, topology: &topology, blocked: &[] };
        let mid =
            Reach { radii: RING_REACH, ring_instead: true, of_aim: true, ring_if_lost: false };
        let cut = |offset: f64, reach: Reach| {
            let plane = Plane { origin: here.0 + side * offset * here.1, normal: t };
            surface.cut(group(k), here, reach, plane, DVec3::ZERO, true).unwrap()
        };
        // Aimed near the axis, or far off it where the aim does not count: the cut's centroid,
        // near the axis.
        for c in [cut(0.2, mid), cut(0.85, Reach { of_aim: false, ..mid })] {
            assert!(c.centroid != here.0 && c.centroid.distance(here.0) < 0.2 * here.1);
        }
        // Aimed 0.85 radii off the axis: the centroid is as far from that, and the ring stands
        // in.
        assert_eq!(cut(0.85, mid).centroid, here.0);
    }
}
