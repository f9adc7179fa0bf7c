//! One mesh to its centerline tree, with the choices `lumen extract` offers: repair first,
//! pieces (each, the largest, or chained), the trunk only, resampling.

use lumen_centerline::{
    chained, extract_tree, extract_tree_with_topology, merge_pieces, CenterlineError,
    CenterlineTree, Inlet, Method, Options,
};
use lumen_mesh::{repair, Components, Mesh, RepairOptions, RepairReport, Topology, VertexId};

use crate::PipelineError;

/// The options of one extraction; the default is `lumen extract MESH` with no flags.
#[derive(Clone, Debug, PartialEq)]
pub struct ExtractOptions {
    pub method: Method,
    /// Swap inlet and outlet.
    pub reverse: bool,
    /// Start from this boundary loop or the end nearest this point.
    pub inlet: Option<Inlet>,
    /// Repair what is safe to repair first (weld, drop degenerate and duplicated faces and
    /// tiny components).
    pub repair: bool,
    /// With `repair`, weld vertices closer than this; `None`: exact duplicates only.
    pub weld_tolerance: Option<f32>,
    /// Of a mesh in several pieces, only the largest.
    pub largest: bool,
    /// Of a mesh in several pieces, the pieces' trunks joined end to end into one path.
    pub chain: bool,
    /// Of a branching result, only the trunk (one per piece).
    pub trunk: bool,
    /// Resample at this uniform arc length.
    pub step: Option<f64>,
}

impl Default for ExtractOptions {
    fn default() -> Self {
        Self {
            method: Method::Planar,
            reverse: false,
            inlet: None,
            repair: false,
            weld_tolerance: None,
            largest: false,
            chain: false,
            trunk: false,
            step: None,
        }
    }
}

impl ExtractOptions {
    /// Checks the values that have a range, before any input is read.
    pub fn validate(&self) -> Result<(), PipelineError> {
        if let Some(step) = self.step.filter(|s| !(s.is_finite() && *s > 0.0)) {
            return Err(PipelineError::Option {
                option: "--step",
                value: step.to_string(),
                message: "must be a positive distance",
            });
        }
        if self.chain && self.largest {
            return Err(PipelineError::Option {
                option: "--chain",
                value: "with --largest".into(),
                message: "chains all the pieces; --largest keeps one",
            });
        }
        if let Some(w) = self.weld_tolerance.filter(|w| !(w.is_finite() && *w >= 0.0)) {
            return Err(PipelineError::Option {
                option: "--weld-tolerance",
                value: w.to_string(),
                message: "must be a distance",
            });
        }
        Ok(())
    }
}

/// A piece under this fraction of the largest one's triangles is skipped (and counted).
pub const TINY: f64 = 0.01;

/// What became of a mesh's pieces.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Pieces {
    /// Triangle counts of the pieces extracted, largest first.
    pub sizes: Vec<usize>,
    /// Pieces skipped as tiny (under [`TINY`] of the largest).
    pub tiny: usize,
    /// Pieces dropped as the same tube again (a doubled shell).
    pub doubled: usize,
    /// Whether they were chained into one path.
    pub chained: bool,
}

/// An extraction's result.
#[derive(Debug)]
pub struct Extraction {
    pub tree: CenterlineTree,
    /// `None` for a mesh in one piece.
    pub pieces: Option<Pieces>,
    /// Handles (genus) of a one-piece surface; their cycles were cut where narrowest.
    pub handles: usize,
    /// What `repair` changed, when asked.
    pub repair: Option<RepairReport>,
    /// The buffers built on the way (the repaired mesh, the topology), handed back so that
    /// a process about to exit can skip freeing them.
    pub scratch: Scratch,
}

impl Extraction {
    /// What `lumen extract` prints on stderr: what the repair changed, and a warning for
    /// handles.
    pub fn notes(&self) -> Vec<String> {
        let mut notes: Vec<String> = self.repair.iter().map(describe_repair).collect();
        // A closed colon often has a spurious tunnel where two loops touch; the extraction
        // cuts it open where it is narrowest.
        if self.handles > 0 {
            notes.push(format!(
                "warning: the surface has {h} handle(s) (genus {h}), such as a tunnel where two \
                 parts touch; {} cycle(s) round them cut at the narrowest place (`lumen check` \
                 for more)",
                self.tree.cycles_cut,
                h = self.handles
            ));
        }
        notes
    }
}

/// See [`Extraction::scratch`].
#[derive(Debug, Default)]
pub struct Scratch {
    pub repaired: Option<Mesh>,
    pub topology: Option<Topology>,
}

/// A stage of [`extract_with`], for a progress display.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    Repairing,
    /// Extracting from this many triangles.
    Extracting(usize),
}

/// Extracts `mesh`'s centerline tree as `options` say.
pub fn extract(mesh: &Mesh, options: &ExtractOptions) -> Result<Extraction, PipelineError> {
    extract_with(mesh, options, &mut |_| {})
}

/// [`extract`], telling `stage` what it starts.
pub fn extract_with(
    mesh: &Mesh,
    options: &ExtractOptions,
    stage: &mut dyn FnMut(Stage),
) -> Result<Extraction, PipelineError> {
    options.validate()?;
    let mut scratch = Scratch::default();
    let mut report = None;
    if options.repair {
        stage(Stage::Repairing);
        let tolerance = options.weld_tolerance.unwrap_or(0.0);
        let repair_options = RepairOptions { weld_tolerance: tolerance, ..Default::default() };
        let (repaired, r) = repair(mesh, &repair_options).map_err(PipelineError::Repair)?;
        report = Some(r);
        scratch.repaired = Some(repaired);
    }
    let mesh = scratch.repaired.as_ref().unwrap_or(mesh);
    stage(Stage::Extracting(mesh.face_count()));
    let centerline_options =
        Options { method: options.method, reverse: options.reverse, inlet: options.inlet };
    let topology = Topology::build(mesh).map_err(CenterlineError::from)?;
    // One tube is the common case: components are only counted when it is not one (or only
    // the largest is wanted).
    let split = || -> Result<_, PipelineError> {
        let (tree, mut pieces) = extract_pieces(mesh, &centerline_options, options.largest)?;
        pieces.chained = options.chain;
        Ok((tree, Some(pieces)))
    };
    let (mut tree, pieces) = if options.largest && Components::build(mesh).count() > 1 {
        split()?
    } else {
        match extract_tree_with_topology(mesh, &topology, &centerline_options) {
            Ok(tree) => (tree, None),
            Err(CenterlineError::UnsupportedTopology { components, .. }) if components > 1 => {
                split()?
            }
            Err(e) => return Err(e.into()),
        }
    };
    if options.chain && pieces.is_some() {
        tree = chained(&tree);
    } else if options.trunk {
        tree = tree.trunks();
    }
    if let Some(step) = options.step {
        for cl in &mut tree.branches {
            *cl = cl.resampled(step)?;
        }
    }
    let handles = if pieces.is_none() { handles(mesh, &topology) } else { 0 };
    scratch.topology = Some(topology);
    Ok(Extraction { tree, pieces, handles, repair: report, scratch })
}

/// Handles of a one-piece surface, from its Euler characteristic V - E + F = 2 - 2g - b.
fn handles(mesh: &Mesh, topology: &Topology) -> usize {
    let vertices =
        (0..mesh.vertex_count() as u32).filter(|&v| topology.is_used(VertexId(v))).count() as i64;
    let faces = (mesh.face_count() - topology.degenerate_faces().len()) as i64;
    let euler = vertices - topology.edge_count() as i64 + faces;
    // A loop through a vertex twice (two holes meeting at a corner) bounds two holes.
    let loops = topology.boundary_loops();
    let holes: usize = (0..loops.len())
        .map(|l| {
            let mut vs = loops.group(l).to_vec();
            let n = vs.len();
            vs.sort_unstable();
            vs.dedup();
            1 + n - vs.len()
        })
        .sum();
    ((2 - holes as i64 - euler) / 2).max(0) as usize
}

/// Each piece over the tiny threshold (only the largest with `largest`) extracted on its own.
fn extract_pieces(
    mesh: &Mesh,
    options: &Options,
    largest: bool,
) -> Result<(CenterlineTree, Pieces), PipelineError> {
    let mut pieces = Components::build(mesh).pieces(mesh);
    let biggest = pieces.first().map_or(0, |p| p.face_count());
    let count = pieces.len();
    pieces.retain(|p| p.face_count() as f64 >= TINY * biggest as f64);
    let tiny = count - pieces.len();
    if largest {
        pieces.truncate(1);
    }
    let mut trees = Vec::with_capacity(pieces.len());
    for (i, piece) in pieces.iter().enumerate() {
        let tree = extract_tree(piece, options).map_err(|source| PipelineError::Piece {
            piece: i + 1,
            count,
            triangles: piece.face_count(),
            source,
        })?;
        trees.push(tree);
    }
    let (forest, doubled) = merge_pieces(trees);
    let sizes = pieces.iter().map(|p| p.face_count()).collect();
    Ok((forest, Pieces { sizes, tiny, doubled, chained: false }))
}

/// What a repair changed, in one line.
pub fn describe_repair(r: &RepairReport) -> String {
    if r.is_empty() {
        return "repair: nothing to change".into();
    }
    let parts: Vec<String> = [
        (r.welded_vertices, "vertices welded"),
        (r.degenerate_faces, "degenerate faces dropped"),
        (r.duplicate_faces, "duplicated faces dropped"),
        (r.tiny_components, "tiny components dropped"),
        (r.tiny_component_faces, "faces in them"),
        (r.unused_vertices, "unused vertices removed"),
    ]
    .iter()
    .filter(|(n, _)| *n > 0)
    .map(|(n, what)| format!("{n} {what}"))
    .collect();
    format!("repair: {}", parts.join(", "))
}
