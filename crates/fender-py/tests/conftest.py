"""Shared helpers of the fender Python tests: the repository, the `fender` binary to compare
with, and the shared NHTSA data (skipped when absent, a failure under CI)."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

#: The repository root (the tests run from there, so case paths read as in the README).
REPO = Path(__file__).resolve().parents[3]


def fender_binary() -> Path:
    """The `fender` command built from this repository (``FENDER_BIN`` overrides)."""
    path = Path(os.environ.get("FENDER_BIN", REPO / "target" / "release" / "fender"))
    if not path.exists():
        pytest.fail(f"no fender binary at {path}: run `cargo build --release` or set FENDER_BIN")
    return path


def run_cli(*args: str | os.PathLike[str]) -> subprocess.CompletedProcess[str]:
    """Runs `fender ARGS` from the repository root; its status, stdout and stderr."""
    return subprocess.run(
        [fender_binary(), *map(os.fspath, args)], cwd=REPO, capture_output=True, text=True, check=False
    )


def cli_json(tmp_path: Path, *args: str, flag: str = "--json") -> tuple[dict, bytes]:
    """Runs `fender ARGS FLAG OUT.json`; the JSON as a dict and its bytes."""
    out = tmp_path / "cli.json"
    done = run_cli(*args, flag, out)
    assert done.returncode == 0, done.stderr
    data = out.read_bytes()
    return json.loads(data), data


def nhtsa_case(name: str) -> Path:
    """The case `models/cases/NAME.toml` whose recording is in ../shared; skipped when the data
    is absent (a failure under CI, which always has ../shared beside the clone)."""
    marker = REPO.parent / "shared" / "data" / "nhtsa-10146" / "v10146.EV5"
    if not marker.exists():
        if os.environ.get("CI"):
            pytest.fail(f"CI: the NHTSA 10146 data is missing at {marker.parent}")
        pytest.skip(f"../shared not found ({marker.parent})")
    return REPO / "models" / "cases" / f"{name}.toml"


@pytest.fixture(autouse=True)
def _from_the_repository(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every test runs from the repository root."""
    monkeypatch.chdir(REPO)
