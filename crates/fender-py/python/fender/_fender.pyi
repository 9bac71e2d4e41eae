"""Type stubs of the extension module ``fender._fender`` (Rust, PyO3)."""

from collections.abc import Sequence
from os import PathLike
from typing import Any

__version__: str

class FenderError(Exception):
    """A fender command refused its input or failed; the message is the command line's one line
    (what is wrong, where, how to fix it)."""

def run(args: Sequence[str], served: Sequence[tuple[str | PathLike[str], str]] = ...) -> dict[str, bytes]:
    """Runs the command line ``args`` (without ``fender``) in process, the GIL released; the
    outputs written below ``<memory>/``, by path."""

def case_toml(case: dict[str, Any], path: str | PathLike[str]) -> str:
    """The case-file TOML of a case dict; ``path`` names it in messages."""

def csv_columns(text: bytes, name: str | PathLike[str]) -> tuple[list[str], list[tuple[str, bytes]]]:
    """A numeric CSV's ``#`` comment lines and its columns, each a name and native float64
    bytes (``numpy.frombuffer``)."""
