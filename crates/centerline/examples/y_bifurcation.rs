//! The centerline tree of a synthetic Y bifurcation, against the centerlines it was built
//! around: `cargo run --release -p lumen-centerline --example y_bifurcation [TRIANGLES]`.

use lumen_centerline::{extract_tree, Options};
use lumen_synth::{y_bifurcation, YParams};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let triangles = std::env::args().nth(1).map_or(Ok(100_000), |n| n.parse())?;
    let tube = y_bifurcation(&YParams { triangles, ..YParams::default() })?;
    let tree = extract_tree(&tube.mesh, &Options::default())?;
    println!(
        "{} triangles: {} branches, {} junctions (truth: {}, {})",
        tube.mesh.face_count(),
        tree.len(),
        tree.junctions.len(),
        tube.branches.len(),
        tube.junctions.len()
    );
    let locator = tube.locator();
    for (b, cl) in tree.branches.iter().enumerate() {
        let worst = cl
            .points
            .iter()
            .map(|&p| locator.locate(p, 1.5))
            .filter(|at| at.junction.is_none())
            .map(|at| at.distance)
            .fold(0.0, f64::max);
        let shape = cl.branch_geometry();
        println!(
            "branch {b} (parent {:?}): {} points, length {:.2}, tortuosity {:.4}, \
             farthest from the truth {:.3}% of r (outside 1.5 r of a junction)",
            tree.parents[b],
            cl.len(),
            shape.length,
            shape.tortuosity,
            100.0 * worst
        );
    }
    for j in &tree.junctions {
        let truth = tube.junctions[0];
        let d = (0..3).map(|k| (j.point[k] - truth[k]).powi(2)).sum::<f64>().sqrt();
        println!("junction at {:.3?}: {:.3} from the true one", j.point, d);
    }
    Ok(())
}
