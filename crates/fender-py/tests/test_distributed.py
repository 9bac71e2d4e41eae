"""fender.distributed on a local Dask cluster of two worker processes: the merged result is the
one-process command's output, byte for byte, and the shards ran in both workers."""

from __future__ import annotations

import json
import os
import tomllib

import pytest

import fender
from conftest import REPO, cli_json, run_cli

try:
    from dask.distributed import Client, LocalCluster, get_task_stream

    import fender.distributed
except ImportError:
    if os.environ.get("CI"):
        raise
    pytest.skip("dask.distributed is not installed (pip install './crates/fender-py[test]')", allow_module_level=True)

STUDY = "models/cases/A2_uncertainty.toml"
A2 = "models/cases/A2.toml"


@pytest.fixture(scope="module")
def client():
    """Two worker processes of one thread each; no dashboard (no port to compete for)."""
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            client.wait_for_workers(2)
            yield client


def workers_used(stream) -> set[str]:
    return {task["worker"] for task in stream.data}


@pytest.mark.parametrize("shards", [1, 2, 7])
def test_uncertainty_1d_is_the_one_process_file(client, tmp_path, shards):
    options = ["--max-deformation", "0.069", "--samples", "4096"]
    _, one_process = cli_json(tmp_path, "uncertainty", STUDY, *options)
    merged = tmp_path / "merged.json"
    with get_task_stream(client) as stream:
        result = fender.distributed.uncertainty(
            STUDY, client=client, shards=shards, max_deformation=0.069, samples=4096, json=merged
        )
    assert merged.read_bytes() == one_process
    assert result == json.loads(one_process)
    assert len(stream.data) == shards
    if shards > 1:
        assert len(workers_used(stream)) == 2


def test_uncertainty_3d_is_the_one_process_file(client, tmp_path):
    # A2 simulated in 3-D with an uncertain impact speed and bullet mass.
    case = tmp_path / "A2_3d.toml"
    curve = REPO / "models" / "systems" / "A_qs.csv"
    text = (REPO / A2).read_text().replace("../systems/A_qs.csv", str(curve))
    text += '\n[uncertainty]\n"bullet.impact_speed_mps" = { dist = "normal", rel_sd = 0.05 }\n'
    text += '"bullet.mass_kg" = { dist = "normal", rel_sd = 0.02 }\n'
    case.write_text(text)
    _, one_process = cli_json(tmp_path, "uncertainty", case, "--model", "3d", "--samples", "64", "--sensitivity-samples", "8")
    merged = tmp_path / "merged.json"
    fender.distributed.uncertainty(case, client=client, shards=3, model="3d", samples=64, sensitivity_samples=8, json=merged)
    assert merged.read_bytes() == one_process
    assert json.loads(one_process)["model"] == "3d"


def test_sweep_3d_is_the_one_process_files(client, tmp_path):
    grid = "-0.04..0.04:0.02"
    done = run_cli("sweep", A2, f"--vertical-offset={grid}", "--out", tmp_path / "one")
    assert done.returncode == 0, done.stderr
    with get_task_stream(client) as stream:
        result = fender.distributed.sweep(A2, client=client, shards=2, vertical_offset=grid, out=tmp_path / "merged")
    for ext in ("json", "csv", "png"):
        assert (tmp_path / f"merged.{ext}").read_bytes() == (tmp_path / f"one.{ext}").read_bytes(), ext
    assert len(result["rows"]) == 5 and len(workers_used(stream)) == 2


def test_the_progress_bar_and_a_refused_study(client, capsys):
    fender.distributed.uncertainty(STUDY, client=client, shards=3, progress=True, max_deformation=0.069, samples=256)
    err = capsys.readouterr().err
    assert err.endswith("\n") and err.count("\n") == 1, "one bar, redrawn in place, ended once"
    assert err.rstrip("\n").split("\r")[-1].startswith("fender uncertainty [" + "=" * 40 + "] 3/3 shards")
    # A shard's refusal comes back from the worker as the command line's one line.
    # (The driver gives the workers the case's absolute path.)
    done = run_cli("uncertainty", REPO / STUDY, "--samples=256", "--shard=1/3", "--json", "-")
    assert done.returncode == 2
    with pytest.raises(fender.FenderError) as raised:
        fender.distributed.uncertainty(STUDY, client=client, shards=3, samples=256)
    assert f"fender: error: {raised.value}\n" == done.stderr


def test_a_dict_case_travels_with_the_tasks(client):
    with open(STUDY, "rb") as f:
        case = tomllib.load(f)
    options = dict(max_deformation=0.069, samples=512, sensitivity_samples=64)
    merged = fender.distributed.uncertainty(case, client=client, shards=3, base="models/cases", **options)
    assert merged == fender.uncertainty(case, base="models/cases", **options)


def test_shards_and_merge_from_python_are_the_commands(tmp_path):
    options = dict(max_deformation=0.069, samples=1024, sensitivity_samples=64)
    parts = [fender.uncertainty(STUDY, shard=f"{k}/3", **options) for k in (3, 1, 2)]
    assert {p["kind"] for p in parts} == {"fender-partial"}
    merged = fender.merge(parts, json=tmp_path / "m.json")
    _, one_process = cli_json(tmp_path, "uncertainty", STUDY, "--max-deformation=0.069", "--samples=1024", "--sensitivity-samples=64")
    assert (tmp_path / "m.json").read_bytes() == one_process and merged == json.loads(one_process)
    with pytest.raises(fender.FenderError, match="shard"):
        fender.merge(parts[:2])
