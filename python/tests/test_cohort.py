"""Cohorts: process_file, Dask and Ray maps, and the CLI's shares for job arrays."""

import os

import pytest

import lumen
from conftest import run, write_ply


@pytest.fixture(scope="module")
def cohort(tmp_path_factory):
    """20 meshes, one of them a broken file."""
    d = tmp_path_factory.mktemp("cohort")
    paths = []
    for i in range(20):
        path = d / f"case{i:02d}.ply"
        if i == 13:
            path.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n")
        else:
            v, f, _ = lumen.synth.helix(triangles=6_000, seed=i + 1)
            write_ply(path, v, f)
        paths.append(str(path))
    return paths


def test_process_file_is_idempotent_and_returns_errors(cohort, tmp_path):
    row = lumen.process_file(cohort[0], tmp_path, format="csv")
    assert row["status"] == "done" and row["ok"] and row["summary"]["branch_count"] == 1
    assert os.path.exists(row["output"]) and row["output"].endswith("case00_centerline.csv")
    written = os.path.getmtime(row["output"])
    again = lumen.process_file(cohort[0], tmp_path, format="csv")
    assert again["status"] == "kept" and os.path.getmtime(again["output"]) == written
    bad = lumen.process_file(cohort[13], tmp_path)
    assert bad["status"] == "failed" and not bad["ok"] and "case13.ply" in bad["error"]
    assert not os.path.exists(tmp_path / "case13_centerline.vtp")
    redone = lumen.process_file(cohort[0], tmp_path, format="csv", overwrite=True, step=2.0)
    assert redone["status"] == "done"
    assert redone["summary"]["point_count"] != row["summary"]["point_count"]


def test_map_refuses_two_inputs_with_one_output_name(cohort, tmp_path):
    twin = tmp_path / "elsewhere"
    twin.mkdir()
    copy = twin / os.path.basename(cohort[0])
    copy.write_bytes(open(cohort[0], "rb").read())
    with pytest.raises(ValueError, match="would both write"):
        lumen.distributed.map([cohort[0], str(copy)], tmp_path / "out", client=object())
    with pytest.raises(ValueError, match="format"):
        lumen.distributed.map(cohort, tmp_path / "out", client=object(), format="png")


def check_rows(rows, cohort, out_dir, ext):
    assert [r["input"] for r in rows] == cohort
    failed = [r for r in rows if not r["ok"]]
    assert [r["input"] for r in failed] == [cohort[13]]
    assert "case13.ply" in failed[0]["error"]
    outputs = sorted(os.listdir(out_dir))
    assert len(outputs) == 19 == len({r["output"] for r in rows if r["ok"]})
    assert all(o.endswith(f"_centerline.{ext}") for o in outputs)


def test_dask_local_cluster(cohort, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            rows = lumen.distributed.map(cohort, tmp_path, client=client, format="vtp")
            check_rows(rows, cohort, tmp_path, "vtp")
            # A second run over the same directory keeps every output.
            again = lumen.distributed.map(cohort, tmp_path, client=client, format="vtp")
            assert {r["status"] for r in again if r["ok"]} == {"kept"}


def die_once_on(doomed, marker):
    """A worker's setup: its first task for `doomed` ends the worker process mid-task."""

    def setup():
        import lumen.cohort

        real = lumen.cohort.process_file

        def process_file(path, *args, **kwargs):
            if path == doomed and not os.path.exists(marker):
                open(marker, "w").close()
                os._exit(1)
            return real(path, *args, **kwargs)

        lumen.cohort.process_file = process_file

    return setup


def check_rerun(rows, cohort, out, marker):
    assert os.path.exists(marker)
    check_rows(rows, cohort, out, "csv")
    assert rows[5]["ok"] and rows[5]["status"] == "done"


def test_dask_runs_a_task_again_when_its_worker_is_lost(cohort, tmp_path):
    distributed = pytest.importorskip("distributed")
    marker, out = str(tmp_path / "killed"), tmp_path / "out"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            client.run(die_once_on(cohort[5], marker))
            rows = lumen.distributed.map(cohort, out, client=client, format="csv")
    check_rerun(rows, cohort, out, marker)


def test_ray(cohort, tmp_path):
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, ignore_reinit_error=True)
    try:
        rows = lumen.distributed.map(cohort, tmp_path, engine="ray", format="csv")
        check_rows(rows, cohort, tmp_path, "csv")
    finally:
        ray.shutdown()


def test_ray_runs_a_task_again_when_its_worker_is_lost(cohort, tmp_path):
    ray = pytest.importorskip("ray")
    marker, out = str(tmp_path / "killed"), tmp_path / "out"
    setup = die_once_on(cohort[5], marker)
    ray.init(num_cpus=2, include_dashboard=False, runtime_env={"worker_process_setup_hook": setup})
    try:
        rows = lumen.distributed.map(cohort, out, engine="ray", format="csv")
    finally:
        ray.shutdown()
    check_rerun(rows, cohort, out, marker)


def test_cli_shares_cover_every_file_once(cohort, lumen_bin, tmp_path):
    listing = tmp_path / "cohort.txt"
    listing.write_text("# the cohort\n" + "\n".join(cohort) + "\n\n")
    seen = []
    for part in range(3):
        out = tmp_path / f"part{part}"
        result = run(lumen_bin, "extract", "--list", listing, "--num-parts", 3, "--part-id", part,
                     "--out-dir", out, "--json", check=False)
        import json

        rows = json.loads(result.stdout)["results"]
        seen += [r["input"] for r in rows]
        assert result.returncode == (2 if any(not r["ok"] for r in rows) else 0)
        assert len(os.listdir(out)) == sum(r["ok"] for r in rows)
    assert sorted(seen) == sorted(cohort) and len(seen) == len(set(seen))
    bad = run(lumen_bin, "extract", "--list", listing, "--num-parts", 3, "--part-id", 3,
              "--out-dir", tmp_path / "x", check=False)
    assert bad.returncode == 2 and "--part-id" in bad.stderr
