//! The keyword options of `lumen.extract` (checked in Python) as the pipeline's options.

use lumen_centerline::{Inlet, Method};
use lumen_pipeline::{ExtractOptions, VolumeOptions};
use lumen_volume::{Frame, Side};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::mesh_error;

/// Every option of one call: extraction, volume, threads.
pub struct CallOptions {
    pub extract: ExtractOptions,
    pub volume: VolumeOptions,
    pub threads: Option<usize>,
}

/// Reads the options dict the Python wrapper builds; a value out of range is a `MeshError`
/// naming the option.
pub fn from_dict(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<CallOptions> {
    let bad = |name: &str, why: &str| mesh_error(py, format!("{name}: {why}"));
    let get = |key: &str| d.get_item(key).ok().flatten().filter(|v| !v.is_none());
    let flag = |key: &str| -> PyResult<bool> { get(key).map_or(Ok(false), |v| v.is_truthy()) };
    let method = match get("method").map(|m| m.extract::<String>()).transpose()? {
        None => Method::Planar,
        Some(name) => Method::from_name(&name)
            .ok_or_else(|| bad("method", &format!("`{name}` is not a method (planar, paper)")))?,
    };
    let inlet = match get("inlet") {
        None => None,
        Some(v) => match v.extract::<usize>() {
            Ok(n) => Some(Inlet::Loop(n)),
            Err(_) => match v.extract::<[f64; 3]>() {
                Ok(p) if p.iter().all(|c| c.is_finite()) => Some(Inlet::Near(p)),
                _ => return Err(bad("inlet", "a boundary loop number or a point (x, y, z)")),
            },
        },
    };
    let frame = match get("frame").map(|f| f.extract::<String>()).transpose()? {
        None => None,
        Some(f) => {
            Some(Frame::from_name(&f).ok_or_else(|| bad("frame", &format!("`{f}`: ras or lps")))?)
        }
    };
    let inside = match get("inside").map(|f| f.extract::<String>()).transpose()? {
        None => Side::Below,
        Some(s) => {
            Side::from_name(&s).ok_or_else(|| bad("inside", &format!("`{s}`: below or above")))?
        }
    };
    let label = get("label").map(|l| l.str().map(|s| s.to_string())).transpose()?;
    let threads = get("threads").map(|t| t.extract::<usize>()).transpose()?;
    if threads == Some(0) {
        return Err(bad("threads", "at least 1"));
    }
    let extract = ExtractOptions {
        method,
        reverse: flag("reverse")?,
        inlet,
        repair: flag("repair")?,
        weld_tolerance: get("weld_tolerance").map(|w| w.extract()).transpose()?,
        largest: flag("largest")?,
        chain: flag("chain")?,
        trunk: flag("trunk")?,
        step: get("step").map(|s| s.extract()).transpose()?,
    };
    extract.validate().map_err(|e| mesh_error(py, lumen_pipeline::message(&e)))?;
    // As the CLI refuses them: options that would be ignored.
    if extract.weld_tolerance.is_some() && !extract.repair {
        return Err(bad("weld_tolerance", "only with repair=True"));
    }
    if get("inside").is_some() && get("iso").is_none() && inside != Side::Below {
        return Err(bad("inside", "only with iso"));
    }
    let defaults = VolumeOptions::default();
    let volume = VolumeOptions {
        label,
        iso: get("iso").map(|v| v.extract::<f64>()).transpose()?.map(|v| (v, inside)),
        frame,
        smooth: flag("smooth")?,
        max_volume_gib: get("max_volume_gib")
            .map(|v| v.extract())
            .transpose()?
            .unwrap_or(defaults.max_volume_gib),
    };
    Ok(CallOptions { extract, volume, threads })
}
