//! The entry point: a mesh in, a centerline out.

use glam::DVec3;
use lumen_mesh::{Components, Csr, Mesh, Topology, VertexId};
use rayon::prelude::*;

use crate::centerline::{Centerline, Method};
use crate::centroids::centroid_centerline;
use crate::clustering::perimeter;
use crate::clustering::{end_sections, EndSections};
use crate::error::CenterlineError;
use crate::far_ends::{far_ends_avoiding, hops};
use crate::front_tree::{front_tree, FrontTree};
use crate::holes;
use crate::junction::{join, junction};
use crate::planar::{finish, loop_section, refine, ring, End};
use crate::plane_cut::segment_fraction;
use crate::raw_line::RawLine;
use crate::sections::joined_sections;
use crate::tree::{CenterlineTree, Junction};

/// How to extract a centerline.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// The algorithm.
    pub method: Method,
    /// Swap inlet and outlet (of a surface with two ends; a tree's inlet is chosen with
    /// `inlet`).
    pub reverse: bool,
    /// Which end the centerline starts from (by default the longer boundary loop, or the
    /// open end of a blind tube); applied before `reverse`.
    pub inlet: Option<Inlet>,
}

impl Default for Options {
    fn default() -> Self {
        Self { method: Method::Planar, reverse: false, inlet: None }
    }
}

/// A choice of inlet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Inlet {
    /// The end containing boundary loop N (in the order of `Topology::boundary_loops`).
    Loop(usize),
    /// The end whose centroid is nearest this point.
    Near([f64; 3]),
}

/// `ends` with the end `choice` names as the inlet.
fn choose(
    mesh: &Mesh,
    loops: &Csr<VertexId>,
    ends: EndSections,
    choice: Inlet,
) -> Result<EndSections, CenterlineError> {
    let centroid = |vs: &[VertexId]| ring(mesh, vs).0.to_array();
    let swap = match choice {
        Inlet::Loop(n) => {
            let Some(&first) = (n < loops.len()).then(|| loops.group(n).first()).flatten() else {
                return Err(CenterlineError::InvalidParameter {
                    name: "inlet",
                    value: n as f64,
                    reason: "no such boundary loop (they are numbered from 0)",
                });
            };
            !ends.inlet.contains(&first)
        }
        Inlet::Near(p) => {
            let d = |q: [f64; 3]| (0..3).map(|k| (q[k] - p[k]).powi(2)).sum::<f64>();
            d(centroid(&ends.outlet)) < d(centroid(&ends.inlet))
        }
    };
    Ok(if swap { EndSections { inlet: ends.outlet, outlet: ends.inlet } } else { ends })
}

/// Extracts the centerline of a non-branching tubular mesh whose topology is already built
/// (a [`CenterlineError::Branching`] error if it branches: see [`extract_tree_with_topology`]).
pub fn extract_with_topology(
    mesh: &Mesh,
    topology: &Topology,
    options: &Options,
) -> Result<Centerline, CenterlineError> {
    let mut tree = extract_tree_with_topology(mesh, topology, options)?;
    match tree.branches.len() {
        1 => Ok(tree.branches.pop().expect("one branch")),
        branches => Err(CenterlineError::Branching { branches }),
    }
}

/// Builds the topology of `mesh` and extracts its centerline (see [`extract_with_topology`]).
pub fn extract(mesh: &Mesh, options: &Options) -> Result<Centerline, CenterlineError> {
    let topology = Topology::build(mesh)?;
    extract_with_topology(mesh, &topology, options)
}

/// Builds the topology of `mesh` and extracts its centerline tree (see
/// [`extract_tree_with_topology`]).
pub fn extract_tree(mesh: &Mesh, options: &Options) -> Result<CenterlineTree, CenterlineError> {
    let topology = Topology::build(mesh)?;
    extract_tree_with_topology(mesh, &topology, options)
}

/// Extracts the centerline tree of a connected tubular mesh, branching or not.
///
/// The front runs from the inlet: the longer of two boundary loops, the largest (longest)
/// of more, or the diameter's end on a closed surface; the other loops are its outlets. Where
/// the front splits (its breadth-first level breaks into pieces) the branch ends and its children
/// start, each refined on its own; the junction is where their axes meet. A non-branching
/// tube is one branch, the same as [`extract_with_topology`] gives.
///
/// A fin (a face standing on an edge, its rim a loop) is dropped, and a loop of a few
/// vertices that is a hole in a wall rather than an opening of the tube (a face a repair
/// dropped) is closed by a fan first.
pub fn extract_tree_with_topology(
    mesh: &Mesh,
    topology: &Topology,
    options: &Options,
) -> Result<CenterlineTree, CenterlineError> {
    if mesh.triangles.is_empty() {
        return Err(CenterlineError::EmptyMesh);
    }
    let loops = crate::external_vertices(topology);
    // A loop named as the inlet is an opening whatever its size.
    let named = match options.inlet {
        Some(Inlet::Loop(n)) => Some(n),
        _ => None,
    };
    let small = |loops: &Csr<VertexId>| -> Vec<usize> {
        (0..loops.len())
            .filter(|&l| loops.group(l).len() <= holes::SMALL_LOOP && Some(l) != named)
            .collect()
    };
    // Fins off, until none is left (a face can stand on a fin).
    let mut trimmed: Option<(Mesh, Topology)> = None;
    loop {
        let (m, t) = trimmed.as_ref().map_or((mesh, topology), |(m, t)| (m, t));
        let fins = holes::fins(m, t, t.boundary_loops(), &small(t.boundary_loops()));
        if fins.is_empty() {
            break;
        }
        let m = holes::without(m, &fins)?;
        let t = Topology::build(&m)?;
        trimmed = Some((m, t));
    }
    if let Some((trimmed, t)) = trimmed {
        // The named loop found again by a vertex of it: the fins' rims leave the numbering.
        let inlet = match named {
            Some(n) if n < loops.len() => {
                let v = loops.group(n)[0];
                let left = t.boundary_loops();
                let Some(l) = (0..left.len()).find(|&l| left.group(l).contains(&v)) else {
                    return Err(CenterlineError::InvalidParameter {
                        name: "inlet",
                        value: n as f64,
                        reason:
                            "that boundary loop is the rim of a fin (a face standing on an edge)",
                    });
                };
                Some(Inlet::Loop(l))
            }
            _ => options.inlet,
        };
        return extract_tree_with_topology(&trimmed, &t, &Options { inlet, ..options.clone() });
    }
    let fill = holes::holes_among(mesh, topology, loops, &small(loops));
    if fill.is_empty() {
        return extract_as_is(mesh, topology, options);
    }
    let patched = holes::filled(mesh, loops, &fill)?;
    let patched_topology = Topology::build(&patched)?;
    // The named loop's number among the loops left open.
    let inlet = match options.inlet {
        Some(Inlet::Loop(n)) => Some(Inlet::Loop(n - fill.iter().filter(|&&l| l < n).count())),
        other => other,
    };
    extract_as_is(&patched, &patched_topology, &Options { inlet, ..options.clone() })
        .or_else(|_| extract_as_is(mesh, topology, options))
}

/// [`extract_tree_with_topology`] with every boundary loop an opening.
fn extract_as_is(
    mesh: &Mesh,
    topology: &Topology,
    options: &Options,
) -> Result<CenterlineTree, CenterlineError> {
    let loops = crate::external_vertices(topology);
    let unsupported = || unsupported(mesh, loops, options.method);
    // The ends and the front on the surface less `blocked`.
    let run = |ends: EndSections, outlets: Vec<Vec<VertexId>>, blocked: &[bool]| {
        let (sections, joins) = joined_sections(mesh, topology, &ends, blocked);
        // The front reaches every vertex on a face exactly when the mesh is one component.
        let on_faces = (0..mesh.vertex_count() as u32).filter(|&v| {
            topology.is_used(VertexId(v)) && !blocked.get(v as usize).copied().unwrap_or(false)
        });
        if sections.vertex_count() != on_faces.count() {
            return Err(unsupported());
        }
        let outlet_refs: Vec<&[VertexId]> = outlets.iter().map(Vec::as_slice).collect();
        let front = front_tree(mesh, topology, &sections, joins, &outlet_refs, blocked);
        if front.unreached_outlets > 0 {
            return Err(unsupported());
        }
        Ok((ends, outlets, sections, front))
    };
    let (ends, outlets) = ends_and_outlets(mesh, topology, loops, options, &[])?;
    let (mut ends, mut outlets, mut sections, mut front) = run(ends, outlets, &[])?;
    // A handle is cut open at its narrowest piece and the front run again: the tube is then
    // not cut in two where the front met itself, nor the far ends of a closed surface found
    // by a short cut through the handle.
    let mut cycles_cut = front.meetings;
    let mut blocked = Vec::new();
    if !front.cuts.is_empty() {
        let mut cuts = std::mem::take(&mut front.cuts);
        // The narrowest piece the front finds depends on where it comes from: reaching a
        // short tunnel from both sides at once, it never has the tunnel's girth as a piece of
        // its own. So the front from the other end is asked too, and the narrower cuts taken.
        // (Not with several loops: fronts from several outlets meet at every fork.)
        if loops.len() <= 2 {
            let back = EndSections { inlet: ends.outlet.clone(), outlet: ends.inlet.clone() };
            let (s, joins) = joined_sections(mesh, topology, &back, &[]);
            let other = front_tree(mesh, topology, &s, joins, &[&back.outlet], &[]).cuts;
            let girth = |cuts: &[Vec<VertexId>]| cuts.iter().map(|c| ring(mesh, c).1).sum::<f64>();
            if other.len() == cuts.len() && girth(&other) < girth(&cuts) {
                cuts = other;
            }
        }
        blocked = vec![false; mesh.vertex_count()];
        cuts.iter().flatten().for_each(|v| blocked[v.idx()] = true);
        if loops.len() < 2 {
            // The ends move only if the cut makes the surface markedly longer between them:
            // else a wide end (a rectum) could trade its tip for a point on its side.
            let (new, new_outlets) = ends_and_outlets(mesh, topology, loops, options, &blocked)?;
            let length = |e: &EndSections| hops(mesh, topology, &e.inlet, &e.outlet, &blocked);
            if length(&new).unwrap_or(0) as f64 > MOVE_ENDS * length(&ends).unwrap_or(0) as f64 {
                (ends, outlets) = (new, new_outlets);
            }
        }
        (ends, outlets, sections, front) = run(ends, outlets, &blocked)?;
        cycles_cut = cuts.len() + front.meetings;
    }
    let outlet_refs: Vec<&[VertexId]> = outlets.iter().map(Vec::as_slice).collect();
    if front.len() == 1 && loops.len() <= 2 {
        let cl = match options.method {
            Method::Paper => centroid_centerline(mesh, &sections, Method::Paper),
            Method::Planar => {
                let (inlet, outlet) = (End::Loop(&ends.inlet), End::Loop(&ends.outlet));
                finish(mesh, topology, refine(mesh, topology, &sections, inlet, outlet, &blocked))
            }
        };
        let open_ends = vec![loops.len() == 2];
        return Ok(CenterlineTree { cycles_cut, open_ends, ..CenterlineTree::single(cl) });
    }
    let mut tree =
        branch_tree(mesh, topology, &ends, &outlet_refs, front, options.method, &blocked);
    if loops.len() < 2 {
        // The outlet is a far end found on the surface, not an opening.
        tree.open_ends.fill(false);
    }
    if let (true, None, Some(root)) = (loops.is_empty(), options.inlet, tree.branches.first()) {
        // Far ends by hops are only about a diameter: the tree's own longest path, where it
        // is longer by more than the tube's radius there, starts at its ends.
        let radius = root.section_radii.iter().sum::<f64>() / root.len().max(1) as f64;
        tree = tree.rooted_at_longest_path(radius);
    }
    Ok(CenterlineTree { cycles_cut, ..tree })
}

/// The error for a surface the method cannot take: how many loops and pieces it has.
fn unsupported(mesh: &Mesh, loops: &Csr<VertexId>, method: Method) -> CenterlineError {
    CenterlineError::UnsupportedTopology {
        method: method.name(),
        boundary_loops: loops.len(),
        components: Components::build(mesh).count(),
    }
}

/// How much longer (in hops) a cut handle must make the surface between its new far ends than
/// between the old ones for the ends to move.
const MOVE_ENDS: f64 = 1.25;

/// The inlet and outlets of the surface less `blocked` (see [`extract_tree_with_topology`]).
fn ends_and_outlets(
    mesh: &Mesh,
    topology: &Topology,
    loops: &Csr<VertexId>,
    options: &Options,
    blocked: &[bool],
) -> Result<(EndSections, Vec<Vec<VertexId>>), CenterlineError> {
    let unsupported = || unsupported(mesh, loops, options.method);
    Ok(match loops.len() {
        0..=2 => {
            let ends = match loops.len() {
                2 => end_sections(mesh, loops, false),
                _ => far_ends_avoiding(mesh, topology, loops, false, blocked)
                    .ok_or_else(unsupported)?,
            };
            let ends = match options.inlet {
                Some(choice) => choose(mesh, loops, ends, choice)?,
                None => ends,
            };
            let ends = if options.reverse {
                EndSections { inlet: ends.outlet, outlet: ends.inlet }
            } else {
                ends
            };
            let outlets = vec![ends.outlet.clone()];
            (ends, outlets)
        }
        _ => {
            let inlet = match options.inlet {
                Some(choice) => choose_loop(mesh, loops, choice)?,
                None => (0..loops.len())
                    .max_by(|&a, &b| {
                        perimeter(mesh, loops.group(a)).total_cmp(&perimeter(mesh, loops.group(b)))
                    })
                    .expect("loops"),
            };
            let outlets: Vec<Vec<VertexId>> =
                (0..loops.len()).filter(|&i| i != inlet).map(|i| loops.group(i).to_vec()).collect();
            let ends = EndSections { inlet: loops.group(inlet).to_vec(), outlet: outlets.concat() };
            (ends, outlets)
        }
    })
}

/// The front's branches refined one by one and joined at their junctions.
fn branch_tree(
    mesh: &Mesh,
    topology: &Topology,
    ends: &EndSections,
    outlets: &[&[VertexId]],
    front: FrontTree,
    method: Method,
    blocked: &[bool],
) -> CenterlineTree {
    let mut raws: Vec<RawLine> = (0..front.len())
        .into_par_iter()
        .map(|b| {
            let b = &front.branch(b, outlets);
            let csr = b.sections.as_csr();
            match method {
                Method::Paper => {
                    let cl = centroid_centerline(mesh, &b.sections, Method::Paper);
                    let points = cl.points.iter().map(|&p| DVec3::from(p)).collect();
                    let walls = vec![Vec::new(); cl.len()];
                    RawLine {
                        normals: vec![DVec3::ZERO; cl.len()],
                        walls,
                        points,
                        radii: cl.radii,
                        areas: cl.section_areas,
                        crescents: Vec::new(),
                    }
                }
                Method::Planar => {
                    let start = match b.parent {
                        None => End::Loop(&ends.inlet),
                        Some(_) => End::Ring(csr.group(0)),
                    };
                    let end = match b.outlet {
                        Some(j) => End::Loop(outlets[j]),
                        None => End::Ring(csr.group(csr.len() - 1)),
                    };
                    refine(mesh, topology, &b.sections, start, end, blocked)
                }
            }
        })
        .collect();
    let mut parents = front.parents.clone();
    let mut open_ends: Vec<bool> = (0..front.len()).map(|b| front.ends_at(b).is_some()).collect();
    let mut junctions = Vec::new();
    for p in 0..raws.len() {
        let children: Vec<usize> = (0..raws.len()).filter(|&c| parents[c] == Some(p)).collect();
        if children.is_empty() {
            continue;
        }
        let mut taken: Vec<RawLine> =
            children.iter().map(|&c| std::mem::take(&mut raws[c])).collect();
        let refs: Vec<&RawLine> = taken.iter().collect();
        let point = junction(mesh, topology, &raws[p], &refs);
        let mut muts: Vec<&mut RawLine> = taken.iter_mut().collect();
        join(&mut raws[p], &mut muts, point);
        for (&c, raw) in children.iter().zip(taken) {
            raws[c] = raw;
        }
        junctions.push(Junction { point: point.to_array(), parent: p, children });
    }
    if !front.sides.is_empty() {
        let sides = SideBranches { mesh, front: &front, outlets };
        sides.cut_in(&mut raws, &mut parents, &mut junctions, &mut open_ends);
    }
    let branches = raws
        .into_par_iter()
        .map(|raw| match method {
            Method::Paper => Centerline::new(
                raw.points.iter().map(|p| p.to_array()).collect(),
                raw.radii,
                Method::Paper,
            )
            .with_section_areas(raw.areas),
            Method::Planar => finish(mesh, topology, raw),
        })
        .collect();
    CenterlineTree { branches, parents, junctions, cycles_cut: front.meetings, open_ends }
}

/// The branches to the outlets the front passed beside, cut into the lines it did make.
struct SideBranches<'a> {
    mesh: &'a Mesh,
    front: &'a FrontTree,
    outlets: &'a [&'a [VertexId]],
}

impl SideBranches<'_> {
    /// Each side outlet's branch: the line it leaves is split at its point nearest the
    /// front's piece beside the outlet (the rest, with the line's children, is a new child),
    /// and the outlet's branch runs from there to the loop's centroid. The lines themselves
    /// are as they were refined, whole. Renumbered parents first.
    fn cut_in(
        &self,
        raws: &mut Vec<RawLine>,
        parents: &mut Vec<Option<usize>>,
        junctions: &mut Vec<Junction>,
        open_ends: &mut Vec<bool>,
    ) {
        // Where on its line each leaves: the point of the polyline nearest the piece's
        // centroid (segment, fraction); latest first along each line, so that the earlier
        // ones still find the line's head.
        let mut at: Vec<(usize, usize, f64, usize)> = self
            .front
            .sides
            .iter()
            .map(|s| {
                let c = ring(self.mesh, self.front.piece(s.piece)).0;
                let pts = &raws[s.branch].points;
                let on = |i: usize| {
                    let t = segment_fraction(c, pts[i], pts[i + 1]);
                    (i, t, pts[i].lerp(pts[i + 1], t).distance(c))
                };
                let (i, t, _) = (0..pts.len().saturating_sub(1))
                    .map(on)
                    .min_by(|x, y| x.2.total_cmp(&y.2))
                    .unwrap_or((0, 1.0, 0.0));
                (s.branch, i, t, s.outlet)
            })
            .collect();
        at.sort_by(|x, y| x.0.cmp(&y.0).then(y.1.cmp(&x.1)).then(y.2.total_cmp(&x.2)));
        for (b, i, t, j) in at {
            let line = &mut raws[b];
            if line.points.len() < 2 {
                continue;
            }
            // The point itself (never the line's first), put on the line where it falls
            // between two.
            let k = if t < 1e-9 {
                i.max(1)
            } else if t > 1.0 - 1e-9 {
                i + 1
            } else {
                let lerp = |x: f64, y: f64| x + (y - x) * t;
                let p = line.points[i].lerp(line.points[i + 1], t);
                let (r, a) = (
                    lerp(line.radii[i], line.radii[i + 1]),
                    lerp(line.areas[i], line.areas[i + 1]),
                );
                let w = line.walls[if t < 0.5 { i } else { i + 1 }].clone();
                line.insert(i + 1, p, r, a, w);
                i + 1
            };
            let n = raws[b].points.len();
            if k + 1 < n {
                let head = &mut raws[b];
                let tail = head.split_off(k);
                // The split point ends the head and starts the tail.
                let p = tail.points[0];
                head.insert(k, p, tail.radii[0], tail.areas[0], tail.walls[0].clone());
                let t = raws.len();
                raws.push(tail);
                parents.iter_mut().filter(|q| **q == Some(b)).for_each(|q| *q = Some(t));
                junctions.iter_mut().filter(|jn| jn.parent == b).for_each(|jn| jn.parent = t);
                parents.push(Some(b));
                let open = std::mem::replace(&mut open_ends[b], false);
                open_ends.push(open);
                junctions.push(Junction { point: p.to_array(), parent: b, children: vec![t] });
            }
            let head = &raws[b];
            let last = head.points.len() - 1;
            let (c, r, a) = loop_section(self.mesh, self.outlets[j]);
            let side = RawLine {
                points: vec![head.points[last], c],
                radii: vec![head.radii[last], r],
                areas: vec![head.areas[last], a],
                walls: vec![head.walls[last].clone(), self.outlets[j].to_vec()],
                normals: vec![DVec3::ZERO; 2],
                crescents: Vec::new(),
            };
            let s = raws.len();
            let point = side.points[0].to_array();
            raws.push(side);
            parents.push(Some(b));
            open_ends.push(true);
            match junctions.iter_mut().find(|jn| jn.parent == b) {
                Some(jn) => jn.children.push(s),
                None => junctions.push(Junction { point, parent: b, children: vec![s] }),
            }
        }
        // Parents before children: breadth first from the roots.
        let mut children = vec![Vec::new(); raws.len()];
        for (c, p) in parents.iter().enumerate() {
            if let Some(p) = *p {
                children[p].push(c);
            }
        }
        let mut order: Vec<usize> = (0..raws.len()).filter(|&b| parents[b].is_none()).collect();
        let mut next = 0;
        while next < order.len() {
            let b = order[next];
            order.extend_from_slice(&children[b]);
            next += 1;
        }
        let mut index = vec![0; raws.len()];
        for (i, &b) in order.iter().enumerate() {
            index[b] = i;
        }
        let mut old: Vec<Option<RawLine>> = raws.drain(..).map(Some).collect();
        raws.extend(order.iter().map(|&b| old[b].take().expect("each once")));
        *parents = order.iter().map(|&b| parents[b].map(|p| index[p])).collect();
        *open_ends = order.iter().map(|&b| open_ends[b]).collect();
        for jn in junctions.iter_mut() {
            jn.parent = index[jn.parent];
            jn.children.iter_mut().for_each(|c| *c = index[*c]);
        }
    }
}

/// The boundary loop `choice` names.
fn choose_loop(
    mesh: &Mesh,
    loops: &Csr<VertexId>,
    choice: Inlet,
) -> Result<usize, CenterlineError> {
    match choice {
        Inlet::Loop(n) if n < loops.len() => Ok(n),
        Inlet::Loop(n) => Err(CenterlineError::InvalidParameter {
            name: "inlet",
            value: n as f64,
            reason: "no such boundary loop (they are numbered from 0)",
        }),
        Inlet::Near(p) => {
            let p = DVec3::from(p);
            let d = |i: usize| ring(mesh, loops.group(i)).0.distance_squared(p);
            Ok((0..loops.len()).min_by(|&a, &b| d(a).total_cmp(&d(b))).expect("loops"))
        }
    }
}
