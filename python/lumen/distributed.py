"""A cohort on a cluster: `process_file` over many files with Dask or Ray.

>>> from dask.distributed import Client                      # doctest: +SKIP
>>> rows = lumen.distributed.map(paths, "out/", client=Client("tcp://scheduler:8786"))  # doctest: +SKIP
>>> [r["input"] for r in rows if not r["ok"]]                 # doctest: +SKIP

Each task runs lumen on one thread (``threads=1``: the scheduler gives each worker its own
core), failures of the input come back as rows, not exceptions, and a task lost with its
worker is run again (Dask's scheduler does it up to ``distributed.scheduler.allowed-failures``
times, 3 by default; Ray up to ``retries`` times; on Dask ``retries`` also reruns a task that
raised, say for memory); the output of a finished task is kept, so nothing is written twice.
"""

from __future__ import annotations

import os
import uuid
from typing import Any, Dict, Iterable, List, Optional

from .cohort import FORMATS, output_path, process_file


def map(
    paths: Iterable["os.PathLike[str] | str"],
    out_dir: "os.PathLike[str] | str",
    *,
    client: Any = None,
    engine: str = "dask",
    format: str = "vtp",
    retries: int = 3,
    **options: Any,
) -> List[Dict[str, Any]]:
    """Runs `lumen.process_file(path, out_dir, format, **options)` for every path, one
    task per file, and returns the rows in the order of `paths`.

    - ``engine="dask"``: on `client` (a ``distributed.Client``; default: the current one,
      ``distributed.get_client()``).
    - ``engine="ray"``: as Ray tasks of one CPU each (``ray.init()`` first, or it starts a
      local Ray); `client` is unused.
    """
    paths = [os.fspath(p) for p in paths]
    out_dir = os.fspath(out_dir)
    format = format.lstrip(".").lower()
    if format not in FORMATS:
        raise ValueError(f"format {format!r}: one of {', '.join(FORMATS)}")
    # Two inputs with one name would write one output: refused before anything runs, as
    # `lumen extract --out-dir` refuses them.
    seen: Dict[str, str] = {}
    for p in paths:
        out = output_path(p, out_dir, format)
        if seen.setdefault(out, p) != p:
            raise ValueError(f"{seen[out]} and {p} would both write {out}")
    options.setdefault("threads", 1)
    if engine == "dask":
        return _dask(paths, out_dir, client, format, retries, options)
    if engine == "ray":
        return _ray(paths, out_dir, format, retries, options)
    raise ValueError(f"engine {engine!r}: 'dask' or 'ray'")


def _dask(
    paths: List[str],
    out_dir: str,
    client: Optional[Any],
    format: str,
    retries: int,
    options: Dict[str, Any],
) -> List[Dict[str, Any]]:
    if client is None:
        from distributed import get_client

        client = get_client()
    # Keys name the file (the dashboard shows them) and this call: a key already on the
    # scheduler would hand back that call's result.
    call = uuid.uuid4().hex[:8]
    futures = [
        client.submit(
            process_file,
            path,
            out_dir,
            format,
            key=f"lumen-{call}-{i}-{os.path.basename(path)}",
            pure=False,
            retries=retries,
            **options,
        )
        for i, path in enumerate(paths)
    ]
    return client.gather(futures)


def _ray(
    paths: List[str], out_dir: str, format: str, retries: int, options: Dict[str, Any]
) -> List[Dict[str, Any]]:
    import ray

    if not ray.is_initialized():
        ray.init()
    task = ray.remote(num_cpus=1, max_retries=retries)(process_file)
    return ray.get([task.remote(p, out_dir, format, **options) for p in paths])
