//! Turning an extracted surface into the output mesh: largest component, vertex order.

use lumen_mesh::Mesh;
use rayon::prelude::*;

use crate::isosurface::Surface;

fn find(parent: &mut [u32], mut v: u32) -> u32 {
    while parent[v as usize] != v {
        let p = parent[v as usize];
        parent[v as usize] = parent[p as usize]; // path halving
        v = p;
    }
    v
}

/// Keeps the connected component with the most triangles (stray fragments, should any survive
/// the cut), drops unused vertices, numbers vertices by their curve parameter (so the start
/// loop comes first and neighbours are close in memory) and orders triangles by their first
/// vertex. Positions are rounded to f32.
pub(crate) fn into_mesh(surface: Surface) -> Mesh {
    let Surface { positions, params, triangles } = surface;
    let n = positions.len();
    let mut parent: Vec<u32> = (0..n as u32).collect();
    for t in &triangles {
        let a = find(&mut parent, t[0]);
        for &v in &t[1..] {
            let b = find(&mut parent, v);
            if a != b {
                parent[b as usize] = a;
            }
        }
    }
    let roots: Vec<u32> = triangles.iter().map(|t| find(&mut parent, t[0])).collect();
    let mut size = vec![0u32; n];
    for &r in &roots {
        size[r as usize] += 1;
    }
    let biggest =
        (0..n as u32).max_by_key(|&r| (size[r as usize], std::cmp::Reverse(r))).unwrap_or(0);
    let triangles: Vec<[u32; 3]> =
        triangles.into_iter().zip(roots).filter(|&(_, r)| r == biggest).map(|(t, _)| t).collect();

    let mut used = vec![false; n];
    for t in &triangles {
        for &v in t {
            used[v as usize] = true;
        }
    }
    let mut order: Vec<u32> = (0..n as u32).filter(|&v| used[v as usize]).collect();
    // Stable, so ties keep the (deterministic) extraction order.
    order.par_sort_by(|&a, &b| params[a as usize].total_cmp(&params[b as usize]));
    let mut new_id = vec![u32::MAX; n];
    for (i, &v) in order.iter().enumerate() {
        new_id[v as usize] = i as u32;
    }
    let positions: Vec<[f32; 3]> = order
        .par_iter()
        .map(|&v| {
            let p = positions[v as usize];
            [p.x as f32, p.y as f32, p.z as f32]
        })
        .collect();
    let mut triangles: Vec<[u32; 3]> =
        triangles.into_par_iter().map(|t| t.map(|v| new_id[v as usize])).collect();
    triangles.par_sort_by_key(|t| *t.iter().min().expect("three vertices"));
    Mesh { positions: positions.into(), triangles: triangles.into() }
}
