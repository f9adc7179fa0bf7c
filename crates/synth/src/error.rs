//! The errors of generating a test mesh.

use thiserror::Error;

/// Why a tube could not be generated.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum SynthError {
    /// A parameter is out of its valid range (or makes the tube touch itself).
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter's field name.
        name: &'static str,
        /// The value given (or derived from it, for a combination of fields).
        value: f64,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// The seeded random curve could not be made self-avoiding within the attempt budget.
    #[error("no self-avoiding curve found for seed {seed} after {attempts} attempts")]
    CurveNotFound {
        /// The seed given.
        seed: u64,
        /// How many curves were drawn and rejected.
        attempts: u32,
    },
    /// Two branches of a tree come too close away from any junction they share: their walls
    /// must stay half the smallest radius apart, and branches meeting at a junction must part
    /// before their far ends (lengthen the branches, widen the angle or thin the children).
    #[error(
        "branches {first} and {second} touch away from their junction (walls {gap} apart; \
         lengthen the branches, widen the angle or lower the ratio)"
    )]
    BranchesTouch {
        /// The lower branch index.
        first: usize,
        /// The higher branch index.
        second: usize,
        /// The least distance found between their walls (negative: they overlap).
        gap: f64,
    },
    /// A generated tree's mesh came out with other topology than its shape's (a thin branch
    /// broken off or a narrow gap bridged by too coarse a grid): raise the triangle count.
    #[error(
        "the tree's mesh has {loops} boundary loops and Euler characteristic {euler}, not \
         {expected_loops} and {expected_euler} (too coarse a grid: raise triangles)"
    )]
    WrongTopology {
        /// Boundary loops found.
        loops: usize,
        /// Euler characteristic found.
        euler: i64,
        /// Boundary loops of the shape: one per open end.
        expected_loops: usize,
        /// Euler characteristic of the shape: 2 less one per open end.
        expected_euler: i64,
    },
    /// The requested mesh needs more grid cells or vertices than the u32 / key ranges hold.
    #[error("{what} exceeds the supported range ({count})")]
    TooLarge {
        /// What overflowed.
        what: &'static str,
        /// The offending count.
        count: u64,
    },
}

/// Returns `InvalidParameter` unless `ok`.
pub(crate) fn check(
    ok: bool,
    name: &'static str,
    value: f64,
    reason: &'static str,
) -> Result<(), SynthError> {
    if ok {
        Ok(())
    } else {
        Err(SynthError::InvalidParameter { name, value, reason })
    }
}

/// Checks a requested triangle count against the generators' range, [1000, 4e8].
pub(crate) fn check_triangles(triangles: usize) -> Result<(), SynthError> {
    let t = triangles as f64;
    check(triangles >= 1_000, "triangles", t, "must be at least 1000")?;
    check(triangles <= 400_000_000, "triangles", t, "must be at most 4e8")
}
