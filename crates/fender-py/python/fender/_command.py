"""How a Python call becomes a fender command line, and how its outputs come back.

A call runs the command line itself, in process: the case (a path, or a dict served from memory
as case-file TOML), the keyword options as the command's flags, and the outputs the call returns
written below the virtual folder ``<memory>/``, so the bytes are the command's own. Outputs the
caller names (``report=``, ``rrd=``, ``json=``) are written to disk by the command, as the
command line writes them.
"""

from __future__ import annotations

import json as _json
import os
from collections.abc import Mapping, Sequence
from typing import Any, Union

import numpy as np

from . import _fender

#: A case: the path of a case file, or a dict with the case file's tables and keys.
Case = Union[str, "os.PathLike[str]", Mapping[str, Any]]

#: A file's path.
PathLike = Union[str, "os.PathLike[str]"]

#: A sweep range: ``"A..B:STEP"`` or ``(A, B, STEP)``, in metres.
OffsetRange = Union[str, Sequence[float]]

#: The virtual folder of the outputs a command hands back instead of writing.
MEMORY = "<memory>"

#: The file name a dict case is served under (in ``base``, else the current directory).
DICT_CASE = "<dict>.toml"


def flags(options: Mapping[str, Any]) -> list[str]:
    """The command-line flags of keyword options: ``dt=1e-4`` gives ``--dt=0.0001``.

    ``None`` and ``False`` leave the flag out (the command's default), ``True`` gives the bare
    flag, a list or tuple repeats it, a path-like gives its path. Underscores become dashes.
    """
    out: list[str] = []
    for name, value in options.items():
        flag = "--" + name.replace("_", "-")
        if value is None or value is False:
            continue
        if value is True:
            out.append(flag)
        elif isinstance(value, (list, tuple)):
            out.extend(f"{flag}={_text(v)}" for v in value)
        else:
            out.append(f"{flag}={_text(value)}")
    return out


def _text(value: Any) -> str:
    """A flag's value as the command line reads it (floats in Python's shortest exact form)."""
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    return str(value)


def offset_range(value: OffsetRange | None) -> str | None:
    """A sweep range as the command line's ``A..B:STEP``."""
    if value is None or isinstance(value, str):
        return value
    low, high, step = value
    return f"{low}..{high}:{step}"


def case_argument(case: Case, base: PathLike | None) -> tuple[str, list[tuple[str, str]]]:
    """The case's command-line argument and the files to serve from memory for it.

    A dict is written as case-file TOML and served as ``<dict>.toml`` in ``base`` (default: the
    current directory), so its relative paths (``curve``, ``urdf``, ``recording.file``) resolve
    from there, as a case file's resolve from its folder.
    """
    if isinstance(case, Mapping):
        path = os.path.join(os.fspath(base), DICT_CASE) if base is not None else DICT_CASE
        return path, [(path, _fender.case_toml(dict(case), path))]
    if base is not None:
        raise TypeError("base= is for a case given as a dict; a case file's paths resolve from its folder")
    if not isinstance(case, (str, os.PathLike)):
        raise TypeError(f"case must be a path or a dict, not {type(case).__name__}")
    return os.fspath(case), []


def run(command: list[str], served: Sequence[tuple[str, str]] = ()) -> dict[str, bytes]:
    """Runs the command line ``command`` (without ``fender``) in process; the outputs below
    ``<memory>/`` by path. Raises :class:`fender.FenderError` with the command's message."""
    return _fender.run(command, list(served))


def output(files: Mapping[str, bytes], name: str, written_to: PathLike | None) -> bytes:
    """The bytes of an output: kept in memory as ``<memory>/name``, or read back from the file
    ``written_to`` the command wrote."""
    if written_to is not None:
        with open(written_to, "rb") as f:
            return f.read()
    return files[f"{MEMORY}/{name}"]


def destination(name: str, written_to: PathLike | None) -> str:
    """Where the command writes an output: the caller's path, else ``<memory>/name``."""
    return os.fspath(written_to) if written_to is not None else f"{MEMORY}/{name}"


def json_result(text: bytes) -> dict[str, Any]:
    """A command's JSON as a dict, with its time series as numpy arrays (:func:`series_arrays`)."""
    return series_arrays(_json.loads(text))


def series_arrays(value: Any) -> Any:
    """``value`` with every time series as float64 numpy arrays: in each object that holds a
    ``time_s`` list, ``time_s`` and every other list of numbers as long as it."""
    if isinstance(value, dict):
        value = {k: series_arrays(v) for k, v in value.items()}
        times = value.get("time_s")
        if isinstance(times, list) and all(_is_number(t) for t in times):
            for k, v in value.items():
                if isinstance(v, list) and len(v) == len(times) and all(_is_number(x) for x in v):
                    value[k] = np.asarray(v, dtype=np.float64)
        return value
    if isinstance(value, list):
        return [series_arrays(v) for v in value]
    return value


def _is_number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def csv_columns(text: bytes, name: str) -> tuple[list[str], dict[str, np.ndarray]]:
    """A numeric CSV output's ``#`` comment lines and its columns as float64 numpy arrays
    (parsed in Rust, exactly as the command wrote them)."""
    comments, columns = _fender.csv_columns(text, name)
    return comments, {column: np.frombuffer(values, dtype=np.float64).copy() for column, values in columns}
