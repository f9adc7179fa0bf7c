"""One file of a cohort, for any scheduler: an idempotent task that never raises for bad
input."""

from __future__ import annotations

import os
import time
from typing import Any, Dict

from . import _lumen
from .errors import LumenError

FORMATS = ("csv", "ply", "json", "swc", "obj", "vtp", "mrk.json")


def output_path(path: "os.PathLike[str] | str", out_dir: "os.PathLike[str] | str", format: str) -> str:
    """Where `process_file` writes `path`'s centerline: ``OUT_DIR/NAME_centerline.FORMAT``,
    the name `lumen extract --out-dir` gives it."""
    return os.path.join(os.fspath(out_dir), _lumen.output_name(os.fspath(path), format))


def process_file(
    path: "os.PathLike[str] | str",
    out_dir: "os.PathLike[str] | str",
    format: str = "vtp",
    overwrite: bool = False,
    **options: Any,
) -> Dict[str, Any]:
    """Extracts `path` into `out_dir` (see `output_path`) and returns one row: ``input``,
    ``output``, ``status`` (``"done"``, ``"kept"`` or ``"failed"``), ``ok``, ``seconds``,
    ``summary`` (the JSON summary as a dict, None when kept) and ``error`` (the message,
    for bad input).

    Idempotent: an output newer than its input is kept, so a retried or repeated task writes
    nothing twice (``overwrite=True`` extracts again, for a run with other options: the
    check is by time only); the writer replaces the output atomically, so a task killed
    mid-way leaves no partial file. The options are `lumen.extract`'s.
    """
    from . import extract

    format = format.lstrip(".").lower()
    if format not in FORMATS:
        raise ValueError(f"format {format!r}: one of {', '.join(FORMATS)}")
    path = os.fspath(path)
    output = output_path(path, out_dir, format)
    row: Dict[str, Any] = {"input": path, "output": output, "summary": None, "error": None}
    start = time.perf_counter()
    try:
        fresh = os.path.exists(output) and os.path.getmtime(output) >= os.path.getmtime(path)
        if fresh and not overwrite:
            row.update(status="kept", ok=True)
        else:
            os.makedirs(os.fspath(out_dir), exist_ok=True)
            cl = extract(path, **options)
            cl.save(output)
            row.update(status="done", ok=True, summary=cl.summary)
    except (LumenError, OSError) as e:
        # Bad input (MeshError), or a bug in lumen: either way this file's row, not the end
        # of the whole cohort.
        row.update(status="failed", ok=False, output=None, error=str(e))
    row["seconds"] = time.perf_counter() - start
    return row


__all__ = ["process_file", "output_path", "FORMATS"]
