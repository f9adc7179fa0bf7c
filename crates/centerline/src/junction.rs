//! Where branches meet: the junction point from the branches' own axes, and the branches
//! trimmed back to it.

use glam::{DMat3, DVec3};
use lumen_mesh::{Mesh, Topology};

use crate::inscribed::wall_distance;
use crate::raw_line::RawLine;

/// The junction of a parent and its children: where their axes meet, if they do (each within
/// half its radius of the point), near the split and well inside the parent (at least half
/// its radius from the nearest wall vertex: the axes of real branches meet in the parent's
/// lumen); else the first of the front's last piece before the split and the parent's points
/// back from there that is.
pub(crate) fn junction(
    mesh: &Mesh,
    topology: &Topology,
    parent: &RawLine,
    children: &[&RawLine],
) -> DVec3 {
    let n = parent.points.len();
    let split = parent.points[n - 1];
    // A parent with no inner points left (two forks in a row) goes by its narrowest child.
    let r = match inner_median(parent) {
        0.0 => children.iter().map(|c| inner_median(c)).fold(f64::INFINITY, f64::min),
        r => r,
    };
    let seeds = parent.walls.last().map_or(&[][..], Vec::as_slice);
    let inside = |j: &DVec3| wall_distance(mesh, topology, *j, seeds.iter().copied()) >= 0.5 * r;
    let axes = junction_point(parent, children).filter(|j| j.distance(split) < 3.0 * r);
    axes.into_iter().chain(parent.points.iter().rev().copied()).find(inside).unwrap_or(split)
}

/// The point nearest (least squares) to the axes of a parent and its children near the fork,
/// or `None` when the axes are too near parallel to pin it down or pass each other.
///
/// The front splits past the fork itself, where the two children's walls part (for children
/// of radius r at half-angle α, r / sin α beyond it), and the parent's last sections there
/// span both children. The junction is instead taken where the branches' axes meet: each
/// axis is a line through its branch's points a little way from the split (the parent's from
/// 2 to 5 radii before its end, each child's from 0.5 to 3.5 radii after its start).
fn junction_point(parent: &RawLine, children: &[&RawLine]) -> Option<DVec3> {
    let mut lines = vec![(axis(parent, true)?, inner_median(parent))];
    for child in children {
        lines.push((axis(child, false)?, inner_median(child)));
    }
    // Σ (I - d dᵀ) J = Σ (I - d dᵀ) c over the lines (c, d).
    let (mut m, mut rhs) = (DMat3::ZERO, DVec3::ZERO);
    for &((c, d), _) in &lines {
        let p = DMat3::IDENTITY - outer(d, d);
        m += p;
        rhs += p * c;
    }
    // Parallel axes leave the system singular along them.
    let scale = m.col(0).length() + m.col(1).length() + m.col(2).length();
    if m.determinant().abs() < 1e-6 * scale.powi(3) {
        return None;
    }
    let j = m.inverse() * rhs;
    // Axes that pass each other (a bowel's loop beside itself, whose bend split the front)
    // meet nowhere: the least-squares point lies between them, off every branch.
    let meet = lines.iter().all(|&((c, d), r)| (j - c).reject_from(d).length() <= MEET * r);
    meet.then_some(j)
}

/// How far, in its branch's radii, each axis may pass from the junction they give: on the
/// lumen-synth forks and the VMTK and Gmsh vessels at most 0.33; on the GCA 00090 small
/// intestine's loops 1.2 to 2.5.
const MEET: f64 = 0.5;

/// A branch's axis near one of its ends (`at_end`: the last point, else the first): the
/// mean of its inner points in the window and the direction from the nearer half's mean to
/// the farther half's, pointing away from that end.
fn axis(line: &RawLine, at_end: bool) -> Option<(DVec3, DVec3)> {
    let n = line.points.len();
    if n < 4 {
        return None;
    }
    let inner = inner_from(n, at_end);
    let r = inner_median(line);
    let (lo, hi) = if at_end { (2.0 * r, 5.0 * r) } else { (0.5 * r, 3.5 * r) };
    let from = if at_end { line.points[n - 1] } else { line.points[0] };
    let mut window: Vec<DVec3> = Vec::new();
    let mut s = 0.0;
    let mut prev = from;
    for &i in &inner {
        s += line.points[i].distance(prev);
        prev = line.points[i];
        if s >= lo && s <= hi {
            window.push(line.points[i]);
        }
    }
    // A short branch: all of it.
    if window.len() < 4 {
        window = inner.iter().map(|&i| line.points[i]).collect();
    }
    if window.len() < 2 {
        return None;
    }
    let half = window.len() / 2;
    let mean = |ps: &[DVec3]| ps.iter().copied().sum::<DVec3>() / ps.len() as f64;
    let d = (mean(&window[half..]) - mean(&window[..half])).try_normalize()?;
    Some((mean(&window), d))
}

/// Trims a parent's end and its children's starts back to the junction `j` and joins them
/// there. From the junction's side, each branch loses its points while they are nearer `j`
/// than its own radius or than the split was (the front's last piece before it), or while
/// their sections are much wider than the branch's median (sections across the fork, which
/// span several branches); the parent also its points at or beyond `j` along its axis, each
/// child those behind it near the fork (within the split's reach and a radius of `j`: farther
/// back, a child that turns round, as a bowel does past a side pouch, is still its own tube).
/// The junction takes the radius and section area of the nearest point
/// kept and the wall-search seeds of the parent's last section.
pub(crate) fn join(parent: &mut RawLine, children: &mut [&mut RawLine], j: DVec3) {
    let n = parent.points.len();
    let seeds = parent.walls.last().cloned().unwrap_or_default();
    let reach = parent.points[n - 1].distance(j);
    let d = parent_direction(parent, j);
    let kept = trimmed(parent, j, reach, true, |p| (p - j).dot(d) < 0.0);
    truncate(parent, 0..kept);
    let r = parent.radii.last().copied().unwrap_or(0.0);
    let area = parent.areas.last().copied().unwrap_or(0.0);
    parent.insert(parent.points.len(), j, r, area, seeds.clone());
    untilted(parent);
    for child in children.iter_mut() {
        let n = child.points.len();
        // The child's own direction near the fork (its far end may lie anywhere).
        let away = axis(child, false).map_or(child.points[n - 1] - j, |(_, d)| d);
        let dropped = n - trimmed(child, j, reach, false, |p| (p - j).dot(away) > 0.0);
        truncate(child, dropped..n);
        let r = child.radii.first().copied().unwrap_or(0.0);
        let area = child.areas.first().copied().unwrap_or(0.0);
        child.insert(0, j, r, area, seeds.clone());
        untilted(child);
    }
}

/// How many of a branch's points to keep, counted from its far end: its junction end
/// (`at_end`: the last point, else the first) goes, and so does each point from there on
/// while it is near `j`, on the wrong side of it near the fork, or across the fork (wider
/// than the branch and reaching `j`). (On the wrong side but farther from `j` than the split
/// and a radius is the tube itself: a parent whose junction its axes put off to one side lost
/// every point, and its line became one chord, 99 mm long on GCA 00090's small intestine at
/// 16 times its triangles. Wide but not reaching `j` is the tube too: a colon's ascending
/// part, wider than its median, went whole at the caecum's fork.)
fn trimmed(
    line: &RawLine,
    j: DVec3,
    reach: f64,
    at_end: bool,
    on_side: impl Fn(DVec3) -> bool,
) -> usize {
    let n = line.points.len();
    let median_r = inner_median(line);
    let near = median_r.max(reach);
    let mut dropped = 1;
    for i in inner_from(n, at_end) {
        let p = line.points[i];
        let d = p.distance(j);
        let behind = !on_side(p) && d < reach + median_r;
        // A section wider than the branch spans the fork only where it reaches it.
        let wide = line.radii[i] > WIDE * median_r && d < reach + line.radii[i];
        if d < near || behind || wide {
            dropped += 1;
        } else {
            break;
        }
    }
    n - dropped
}

/// A section this many times the branch's median radius spans more than the branch.
const WIDE: f64 = 1.25;

/// A fork widens the sections on one side, up to several radii from it, which the final
/// smoothing's tilt correction (a wall sloping alike all round, as folds do) does not
/// describe: the branches that meet at a junction are smoothed without it.
fn untilted(line: &mut RawLine) {
    line.normals.fill(DVec3::ZERO);
}

fn truncate(line: &mut RawLine, keep: std::ops::Range<usize>) {
    line.points = line.points[keep.clone()].to_vec();
    line.radii = line.radii[keep.clone()].to_vec();
    line.areas = line.areas[keep.clone()].to_vec();
    line.walls = line.walls[keep.clone()].to_vec();
    line.normals = line.normals[keep].to_vec();
}

/// The parent's direction of travel into the junction.
fn parent_direction(parent: &RawLine, j: DVec3) -> DVec3 {
    axis(parent, true)
        .map(|(_, d)| -d)
        .or_else(|| (j - parent.points[0]).try_normalize())
        .unwrap_or(DVec3::Z)
}

fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// The inner indices of a line of `n` points, from its last (`at_end`) or its first.
fn inner_from(n: usize, at_end: bool) -> Vec<usize> {
    if at_end {
        (1..n - 1).rev().collect()
    } else {
        (1..n - 1).collect()
    }
}

/// Median radius of a line's inner points (its ends are a loop, a ring or a junction).
fn inner_median(line: &RawLine) -> f64 {
    let n = line.radii.len();
    median(line.radii[1..(n - 1).max(1)].to_vec())
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A straight line along x, radius 5, every 2.
    fn line(n: usize) -> RawLine {
        RawLine::through((0..n).map(|i| DVec3::new(2.0 * i as f64, 0.0, 0.0)).collect(), 5.0)
    }

    #[test]
    fn a_branch_keeps_its_points_beyond_the_forks_reach_whatever_side_they_are_on() {
        let parent = line(51);
        // A junction 10 off the split at x = 100: every point counts as on the wrong side.
        let j = DVec3::new(100.0, 10.0, 0.0);
        let kept = trimmed(&parent, j, 10.0, true, |_| false);
        // Those within the split's reach and a radius (15) of j go, the rest stay.
        let far = (0..51).filter(|&i| parent.points[i].distance(j) >= 15.0).count();
        assert_eq!(kept, far);
        assert!(kept > 40);
        // On the right side, only those nearer than the reach go.
        let near = (0..51).filter(|&i| parent.points[i].distance(j) >= 10.0).count();
        assert_eq!(trimmed(&parent, j, 10.0, true, |_| true), near.min(50));
    }

    #[test]
    fn axes_that_pass_each_other_give_no_junction() {
        // The parent runs along x to x = 100; a child leaves its end at 40 degrees to it.
        let parent = line(51);
        let child = |lift: f64| {
            let d = DVec3::new(40f64.to_radians().cos(), 40f64.to_radians().sin(), 0.0);
            RawLine::through(
                (0..30).map(|i| DVec3::new(100.0, 0.0, lift) + d * (2 * i) as f64).collect(),
                5.0,
            )
        };
        // In the parent's plane the axes meet at the child's start.
        let j = junction_point(&parent, &[&child(0.0)]).expect("the axes meet");
        assert!(j.distance(DVec3::new(100.0, 0.0, 0.0)) < 1e-9, "{j}");
        // Two radii above it they pass each other: the nearest point is a radius from both.
        assert_eq!(junction_point(&parent, &[&child(10.0)]), None);
    }

    #[test]
    fn a_wide_stretch_before_a_fork_is_trimmed_only_where_it_reaches_the_fork() {
        // The last 20 points of 51 are twice the branch's median radius (a caecum at the end
        // of a colon); the fork is at the last point.
        let mut parent = line(51);
        parent.radii[31..].fill(10.0);
        let j = parent.points[50];
        let kept = trimmed(&parent, j, 0.0, true, |_| true);
        // Only the wide points whose section reaches j (within their radius of it) go.
        let reaching = (31..51).filter(|&i| parent.points[i].distance(j) < 10.0).count();
        assert_eq!(kept, 51 - reaching.max(1));
        assert!(kept > 40, "{kept}");
    }
}
