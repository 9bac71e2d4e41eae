"""Every command from Python gives the command line's JSON; failures its one line; cases as dicts."""

from __future__ import annotations

import json
import subprocess
import sys
import tomllib

import numpy as np
import pytest

import fender
from conftest import REPO, cli_json, nhtsa_case, run_cli

A2 = "models/cases/A2.toml"
A2_UNCERTAINTY = "models/cases/A2_uncertainty.toml"


def same(python: object, cli: object, where: str = "") -> None:
    """Asserts that a Python result equals the command's parsed JSON exactly (arrays element by
    element, floats bit for bit)."""
    if isinstance(python, np.ndarray):
        assert python.dtype == np.float64, where
        assert python.tolist() == (cli.tolist() if isinstance(cli, np.ndarray) else cli), where
    elif isinstance(python, dict):
        assert isinstance(cli, dict) and python.keys() == cli.keys(), f"{where}: {python.keys()} != {cli}"
        for k in python:
            same(python[k], cli[k], f"{where}.{k}")
    elif isinstance(python, list):
        assert isinstance(cli, list) and len(python) == len(cli), where
        for i, (p, c) in enumerate(zip(python, cli)):
            same(p, c, f"{where}[{i}]")
    else:
        assert python == cli and type(python) is type(cli), f"{where}: {python!r} != {cli!r}"


def test_the_issues_one_liner_prints_the_commands_figure(tmp_path):
    line = "import fender; print(fender.simulate('models/cases/A2.toml')['delta_v_target_mps'])"
    printed = subprocess.run([sys.executable, "-c", line], cwd=REPO, capture_output=True, text=True, check=True)
    cli, _ = cli_json(tmp_path, "simulate", A2)
    assert printed.stdout == f"{cli['delta_v_target_mps']!r}\n"
    table = run_cli("simulate", A2).stdout
    assert "ΔV target                             1.872 m/s" in table
    assert round(float(printed.stdout), 3) == 1.872


@pytest.mark.parametrize("model", ["1d", "3d"])
def test_simulate_is_the_commands_json_and_trace(tmp_path, model):
    result = fender.simulate(A2, model=model)
    cli, _ = cli_json(tmp_path, "simulate", A2, "--model", model)
    trace = result.pop("trace")
    same(result, cli)
    done = run_cli("simulate", A2, "--model", model, "--trace", tmp_path / "t.csv")
    assert done.returncode == 0, done.stderr
    header, *rows = (tmp_path / "t.csv").read_text().splitlines()
    assert list(trace) == header.split(",")
    table = np.array([[float(x) for x in row.split(",")] for row in rows])
    for k, name in enumerate(trace):
        assert np.array_equal(trace[name], table[:, k]), name
    assert trace["time_s"][0] == 0.0 and np.all(np.diff(trace["time_s"]) > 0)
    # The trace samples every 0.2 ms; the summary's peak is the exact one, between samples.
    peak = trace["contact_force_n"].max()
    assert peak <= result["peak_force_n"] * (1 + 1e-12) and peak == pytest.approx(result["peak_force_n"], rel=1e-3)


def test_simulate_writes_the_files_it_is_asked_for(tmp_path):
    out = {k: tmp_path / f"a2.{k}" for k in ("json", "png", "rrd", "csv")}
    result = fender.simulate(A2, json=out["json"], report=out["png"], rrd=out["rrd"], trace=out["csv"])
    _, cli_bytes = cli_json(tmp_path, "simulate", A2)
    assert out["json"].read_bytes() == cli_bytes
    assert out["png"].read_bytes()[1:4] == b"PNG" and out["rrd"].stat().st_size > 0
    assert list(result["trace"]) == out["csv"].read_text().splitlines()[0].split(",")
    assert "trace" not in fender.simulate(A2, trace=False)


def test_reconstruct(tmp_path):
    result = fender.reconstruct(A2, 0.069)
    cli, _ = cli_json(tmp_path, "reconstruct", A2, "--max-deformation", "0.069")
    same(result, cli)
    assert result["impact_speed_mps"] == pytest.approx(1.743, abs=5e-4)


def test_sweep(tmp_path):
    grid = "-0.02..0.02:0.02"
    result = fender.sweep(A2, vertical_offset=(-0.02, 0.02, 0.02))
    done = run_cli("sweep", A2, f"--vertical-offset={grid}", "--out", tmp_path / "s")
    assert done.returncode == 0, done.stderr
    same(result, json.loads((tmp_path / "s.json").read_text()))
    assert [r["vertical_offset_m"] for r in result["rows"]] == [-0.02, 0.0, 0.02]


def test_uncertainty(tmp_path):
    options = ["--max-deformation", "0.069", "--samples", "256", "--sensitivity-samples", "64"]
    result = fender.uncertainty(A2_UNCERTAINTY, max_deformation=0.069, samples=256, sensitivity_samples=64)
    _, cli_bytes = cli_json(tmp_path, "uncertainty", A2_UNCERTAINTY, *options)
    same(result, json.loads(cli_bytes))
    written = tmp_path / "py.json"
    fender.uncertainty(A2_UNCERTAINTY, max_deformation=0.069, samples=256, sensitivity_samples=64, json=written)
    assert written.read_bytes() == cli_bytes


def test_uncertainty_options_reach_the_command(tmp_path):
    result = fender.uncertainty(
        A2_UNCERTAINTY,
        max_deformation=0.069,
        samples=128,
        seed=7,
        sampler="lhs",
        percentiles=(2.5, 97.5),
        sensitivity_samples=0,
        batch=64,
    )
    args = ["--max-deformation", "0.069", "--samples", "128", "--seed", "7", "--sampler", "lhs", "--percentile", "2.5"]
    args += ["--percentile", "97.5", "--sensitivity-samples", "0", "--batch", "64"]
    cli, _ = cli_json(tmp_path, "uncertainty", A2_UNCERTAINTY, *args)
    same(result, cli)
    assert "p97.5" in result["outputs"]["delta_v_target_mps"]


def test_check(tmp_path):
    case = nhtsa_case("nhtsa-10146")
    cli, _ = cli_json(tmp_path, "check", case)
    same(fender.check(case), cli)


def test_derive_curve(tmp_path):
    case = nhtsa_case("nhtsa-10146")
    curve = fender.derive_curve(case)
    done = run_cli("derive-curve", case, "-o", tmp_path / "c.csv")
    assert done.returncode == 0, done.stderr
    lines = (tmp_path / "c.csv").read_text().splitlines()
    comments = [line[2:] for line in lines if line.startswith("# ")]
    rows = [line.split(",") for line in lines if not line.startswith("#")][1:]
    assert curve["comments"] == comments and "sha256" in " ".join(comments)
    assert curve["deformation_m"].tolist() == [float(r[0]) for r in rows]
    assert curve["force_n"].tolist() == [float(r[1]) for r in rows]
    written = tmp_path / "py.csv"
    fender.derive_curve(case, output=written)
    assert written.read_bytes() == (tmp_path / "c.csv").read_bytes()


def test_diagnose(tmp_path):
    case = nhtsa_case("nhtsa-10146")
    cli, _ = cli_json(tmp_path, "diagnose", case)
    result = fender.diagnose(case)
    same(result, cli)
    assert result["effect"] == cli["effect"]


def test_a_bad_case_raises_the_command_lines_one_line(tmp_path):
    text = (REPO / A2).read_text().replace("mass_kg = 2453.0", "mass_kg = -5.0")
    text = text.replace("../systems/A_qs.csv", str(REPO / "models/systems/A_qs.csv"))
    case = tmp_path / "bad.toml"
    case.write_text(text)
    for call, args in [
        (lambda: fender.simulate(case), ["simulate", case]),
        (lambda: fender.simulate(A2, model="4d"), ["simulate", A2, "--model=4d"]),
        (lambda: fender.reconstruct(A2, 2.0), ["reconstruct", A2, "--max-deformation=2.0"]),
        (lambda: fender.simulate("no/such.toml"), ["simulate", "no/such.toml"]),
    ]:
        done = run_cli(*args)
        assert done.returncode == 2 and done.stderr.count("\n") == 1, done.stderr
        with pytest.raises(fender.FenderError) as raised:
            call()
        assert f"fender: error: {raised.value}\n" == done.stderr
    assert fender.FenderError.__module__ == "fender" and issubclass(fender.FenderError, Exception)


def test_a_case_as_a_dict_is_the_case_file():
    with open(A2, "rb") as f:
        case = tomllib.load(f)
    same(fender.simulate(case, base="models/cases"), fender.simulate(A2))
    with open(A2_UNCERTAINTY, "rb") as f:
        study = tomllib.load(f)
    options = dict(max_deformation=0.069, samples=64, sensitivity_samples=0)
    same(fender.uncertainty(study, base="models/cases", **options), fender.uncertainty(A2_UNCERTAINTY, **options))
    case["bullet"]["impact_speed_mps"] = 2.5
    faster = fender.simulate(case, base=REPO / "models" / "cases", trace=False)
    assert faster["impact_speed_mps"] == 2.5 and faster["max_deformation_m"] > 0.0677


def test_a_bad_dict_case_names_the_key():
    with open(A2, "rb") as f:
        case = tomllib.load(f)
    case["bullet"]["mass_kg"] = None
    with pytest.raises(fender.FenderError, match=r"^<dict>\.toml, bullet\.mass_kg: a NoneType cannot be written"):
        fender.simulate(case)
    case["bullet"]["mass_kg"] = -5.0
    # The curve resolves from the current directory (the repository root) without `base`.
    with pytest.raises(fender.FenderError, match=r"^<dict>\.toml.*bullet\.mass_kg"):
        fender.simulate(case)
    case["bullet"]["mass_kg"] = 2453.0
    with pytest.raises(fender.FenderError, match=r"^\.\./systems/A_qs\.csv: file not found"):
        fender.simulate(case)
    with pytest.raises(TypeError, match="base= is for a case given as a dict"):
        fender.simulate(A2, base="models/cases")
