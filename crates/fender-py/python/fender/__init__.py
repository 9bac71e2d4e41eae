"""fender: reconstruction of low-speed bumper-to-bumper crashes from the quasi-static
force-deformation curve of the bumper system (SAE 2012-01-0598), in Python.

Each function runs the fender command of the same name in this process, through the same code as
the command line, and returns the command's JSON as a dict (the keys of docs/formats.md), with
time series as numpy arrays. A case is the path of a case file or a dict with the case file's
tables and keys. Options are the command's flags as keyword arguments (``--max-deformation``
is ``max_deformation=``); an option left at ``None`` takes the command's default. Bad input raises
:class:`FenderError` with the command line's one-line message. The GIL is released while a
command runs, so threads run commands in parallel.

>>> import fender
>>> round(fender.simulate("models/cases/A2.toml")["delta_v_target_mps"], 3)
1.872
"""

from __future__ import annotations

import json as _json
import os
from collections.abc import Mapping
from typing import Any, Sequence

from . import _command
from ._command import Case, OffsetRange
from ._command import PathLike as Path
from ._fender import FenderError, __version__

__all__ = [
    "FenderError",
    "Case",
    "simulate",
    "reconstruct",
    "sweep",
    "uncertainty",
    "check",
    "derive_curve",
    "diagnose",
    "merge",
    "__version__",
]



def _json_command(
    command: str,
    case: Case,
    base: Path | None,
    json: Path | None,
    options: dict[str, Any],
) -> tuple[dict[str, Any], dict[str, bytes]]:
    """Runs ``command`` on ``case`` with its JSON at ``json`` (else in memory); the JSON as a
    dict and every output kept in memory."""
    argument, served = _command.case_argument(case, base)
    options = {"json": _command.destination(f"{command}.json", json), **options}
    files = _command.run([command, argument, *_command.flags(options)], served)
    return _command.json_result(_command.output(files, f"{command}.json", json)), files


def simulate(
    case: Case,
    *,
    model: str | None = None,
    dt: float | None = None,
    suspension: str | None = None,
    trace: bool | Path = True,
    json: Path | None = None,
    report: Path | None = None,
    rrd: Path | None = None,
    base: Path | None = None,
) -> dict[str, Any]:
    """Simulates the case: ``fender simulate``.

    Args:
        case: a case file's path, or a dict with its tables and keys.
        model: ``"1d"`` (the paper's two-mass model, the default) or ``"3d"`` (rapier).
        dt: trace sampling interval, s (10 µs to 10 ms; default 2e-4).
        suspension: 3-D only: ``"sprung"`` (default) or ``"locked"``.
        trace: ``True`` adds the run's trace under ``"trace"``; a path also writes it there as
            CSV (``--trace``); ``False`` leaves it out.
        json, report, rrd: also write the JSON, the PNG report or the rerun file there.
        base: for a dict case, the folder its relative paths resolve from (default: the
            current directory).

    Returns:
        The JSON summary (``delta_v_target_mps``, ``max_deformation_m``, ``energy``, ...) and,
        with ``trace``, ``"trace"``: a dict of ``time_s`` and every channel of the run
        (``contact_force_n``, ``deformation_m``, ``bullet_accel_mps2``, ...) as numpy arrays,
        the columns of ``fender simulate --trace``.
    """
    trace_path = None if trace is True or trace is False else trace
    options: dict[str, Any] = {
        "model": model,
        "dt": dt,
        "suspension": suspension,
        "report": report,
        "rrd": rrd,
        "trace": _command.destination("trace.csv", trace_path) if trace is not False else None,
    }
    result, files = _json_command("simulate", case, base, json, options)
    if trace is not False:
        text = _command.output(files, "trace.csv", trace_path)
        result["trace"] = _command.csv_columns(text, "trace.csv")[1]
    return result


def reconstruct(
    case: Case,
    max_deformation: float,
    *,
    json: Path | None = None,
    base: Path | None = None,
) -> dict[str, Any]:
    """The impact speed that reaches ``max_deformation`` (m, from damage matching), and the
    ΔVs: ``fender reconstruct``. Returns its JSON (``impact_speed_mps``,
    ``mer_delta_v_target_mps``, ...). ``json``, ``base``: as :func:`simulate`."""
    return _json_command("reconstruct", case, base, json, {"max_deformation": max_deformation})[0]


def sweep(
    case: Case,
    *,
    vertical_offset: OffsetRange | None = None,
    lateral_offset: OffsetRange | None = None,
    suspension: str | None = None,
    force: bool = False,
    shard: str | None = None,
    out: Path | None = None,
    rrd: Path | None = None,
    base: Path | None = None,
) -> dict[str, Any]:
    """The 3-D model over a grid of bumper offsets, in parallel: ``fender sweep``.

    Args:
        vertical_offset, lateral_offset: ``"A..B:STEP"`` or ``(A, B, STEP)``, m (at least one).
        suspension: ``"sprung"`` (default) or ``"locked"``.
        force: run even when the sweep is estimated at more than an hour.
        shard: ``"K/N"``: run only shard K of N of the grid and return its partial result
            (for :func:`merge`; :mod:`fender.distributed` runs the shards on a cluster).
        out: also write ``OUT.csv``, ``OUT.json`` and ``OUT.png`` (the command's ``--out``;
            with ``shard``, only the partial ``OUT.json``).
        rrd: also write a rerun file with one recording per point.

    Returns:
        The sweep's JSON: ``case``, ``model``, ``suspension``, ``orientation_rule`` and
        ``rows``, one per point (with ``shard``, the partial result).
    """
    argument, served = _command.case_argument(case, base)
    options = {
        "vertical_offset": _command.offset_range(vertical_offset),
        "lateral_offset": _command.offset_range(lateral_offset),
        "suspension": suspension,
        "force": force,
        "shard": shard,
        "out": _command.destination("sweep", out),
        "rrd": rrd,
    }
    files = _command.run(["sweep", argument, *_command.flags(options)], served)
    json_path = None if out is None else os.fspath(out) + ".json"
    return _command.json_result(_command.output(files, "sweep.json", json_path))


def uncertainty(
    case: Case,
    *,
    samples: int | None = None,
    seed: int | None = None,
    model: str | None = None,
    max_deformation: float | None = None,
    sampler: str | None = None,
    precision: float | None = None,
    percentiles: Sequence[float] = (),
    sensitivity_samples: int | None = None,
    batch: int | None = None,
    suspension: str | None = None,
    force: bool = False,
    shard: str | None = None,
    json: Path | None = None,
    report: Path | None = None,
    rrd: Path | None = None,
    base: Path | None = None,
) -> dict[str, Any]:
    """Samples the case's ``[uncertainty]`` inputs and runs each sample: ``fender uncertainty``.

    Args:
        samples: most samples (default 10000 for 1-D, 200 for 3-D); fewer when ``precision``
            is reached first.
        seed: seed of the sampling design (default 1); the same seed gives the same result.
        model: ``"1d"`` (default) or ``"3d"``.
        max_deformation: reconstruct mode: each sample finds the impact speed that reaches this
            maximum deformation, m.
        sampler: ``"sobol"`` (Owen-scrambled Sobol, the default), ``"lhs"`` (Latin hypercube)
            or ``"mc"`` (plain Monte Carlo).
        precision: stop once every reported percentile of the target's ΔV has a 95 % interval of
            at most ± this many m/s.
        percentiles: more percentiles to report, e.g. ``(2.5, 97.5)``.
        sensitivity_samples: rows of each Sobol' matrix (0: no sensitivity analysis).
        batch: samples per batch (the precision is checked after each).
        suspension: 3-D only, as :func:`simulate`.
        force: run even when the work is estimated at more than an hour.
        shard: ``"K/N"``: run only shard K of N of the runs and return its partial result (for
            :func:`merge`; then ``report`` and ``rrd`` belong to the merge).
        json, report, rrd: also write the JSON, the PNG report or the rerun file there.

    Returns:
        The JSON result: ``inputs``, ``outputs`` (percentiles with their 95 % intervals, mean,
        sd), ``sensitivity``, ... (with ``shard``, the partial result).
    """
    options = {
        "samples": samples,
        "seed": seed,
        "model": model,
        "max_deformation": max_deformation,
        "sampler": sampler,
        "precision": precision,
        "percentile": list(percentiles),
        "sensitivity_samples": sensitivity_samples,
        "batch": batch,
        "suspension": suspension,
        "force": force,
        "shard": shard,
        "report": report,
        "rrd": rrd,
    }
    return _json_command("uncertainty", case, base, json, options)[0]


def check(case: Case, *, json: Path | None = None, base: Path | None = None) -> dict[str, Any]:
    """The consistency checks on the case's recording: ``fender check``. Returns its JSON:
    ``case`` and ``checks`` (each ``name``, ``status``, ``message``, ``figures``)."""
    return _json_command("check", case, base, json, {})[0]


def derive_curve(case: Case, *, output: Path | None = None, base: Path | None = None) -> dict[str, Any]:
    """The dynamic F-D curve of the case's recording: ``fender derive-curve``.

    The command writes a curve CSV, not JSON; the dict holds its columns and its header:
    ``deformation_m`` and ``force_n`` as numpy arrays, ``comments`` the provenance lines (the
    recording's digest and channels). ``output`` also writes the CSV there (a case can use it
    as ``bumper_system.curve``).
    """
    argument, served = _command.case_argument(case, base)
    options = {"output": _command.destination("curve.csv", output)}
    files = _command.run(["derive-curve", argument, *_command.flags(options)], served)
    comments, columns = _command.csv_columns(_command.output(files, "curve.csv", output), "curve.csv")
    return {"comments": comments, **columns}


def diagnose(
    case: Case,
    *,
    json: Path | None = None,
    report: Path | None = None,
    rrd: Path | None = None,
    base: Path | None = None,
) -> dict[str, Any]:
    """Compares the paper's model with the case's recording, names the physics it left out and
    fits it: ``fender diagnose`` (one case). Returns the diagnosis JSON (``effect``,
    ``vehicle``, ``window_s``, ``explanation``, ``fit``, ...; a discovered force's
    ``force_n`` series as numpy arrays). ``json``, ``report``, ``rrd``: also write them there."""
    return _json_command("diagnose", case, base, json, {"report": report, "rrd": rrd})[0]



#: A partial result for :func:`merge`: its bytes, its dict, or the path of its file.
Part = bytes | Mapping[str, Any] | Path


def merge(
    parts: Sequence[Part],
    *,
    case: Case | None = None,
    base: Path | None = None,
    json: Path | None = None,
    csv: Path | None = None,
    png: Path | None = None,
    rrd: Path | None = None,
) -> dict[str, Any]:
    """Combines the partial results of the N shards of one study (``shard="K/N"``), in any
    order: ``fender merge``. Returns the JSON of the one-process run (byte for byte the same
    file with ``json``).

    The merge reads the study's case again and refuses it when it changed: give ``case`` (and
    ``base``) when the shards ran on a dict case; a case file is found from the paths the
    shards were given. ``csv`` (sweep), ``png`` (the sweep's plot or the uncertainty report)
    and ``rrd`` also write those outputs there.
    """
    served: list[tuple[str, str]] = []
    if isinstance(case, Mapping):
        served = _command.case_argument(case, base)[1]
    paths: list[str] = []
    for k, part in enumerate(parts, start=1):
        if isinstance(part, (bytes, Mapping)):
            path = f"<part-{k}>.json"
            text = part.decode() if isinstance(part, bytes) else _json.dumps(part)
            served.append((path, text))
            paths.append(path)
        else:
            paths.append(os.fspath(part))
    options = {"json": _command.destination("merge.json", json), "csv": csv, "png": png, "rrd": rrd}
    files = _command.run(["merge", *paths, *_command.flags(options)], served)
    return _command.json_result(_command.output(files, "merge.json", json))
