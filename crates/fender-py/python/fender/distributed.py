"""Large studies on a Dask cluster: ``uncertainty`` and ``sweep`` run as shards on the workers and
are merged into the result of the one-process run, byte for byte.

A study of T runs is cut into N shards of contiguous runs (``fender uncertainty … --shard K/N``);
each shard is one Dask task that runs in a worker's process through this package, and ``fender
merge`` combines the N partial results on the client. The merged JSON is the one-process
command's, for any N and any placement of the tasks.

    >>> from dask.distributed import Client
    >>> import fender.distributed
    >>> client = Client("tcp://scheduler-host:8786")        # or Client(LocalCluster(...))
    >>> study = fender.distributed.uncertainty("/shared/cases/A2_uncertainty.toml", client=client,
    ...                                        max_deformation=0.069, samples=100_000)

Requirements: every worker has this package installed (the same version as the client: the
merge refuses parts of another fender version), and reads the case and its files at the same
path as the client (a shared file system; relative case paths are made absolute on the client).
A case given as a dict travels with the tasks; its relative paths resolve from ``base`` on the
workers. One task costs Dask several milliseconds (docs/performance.md); the default of two
shards per worker thread keeps a study of seconds of work per shard far above that.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Mapping
from typing import Any, Callable

from . import _command, merge
from ._command import Case

__all__ = ["uncertainty", "sweep", "run_shards"]

#: Shards per worker thread when ``shards`` is not given: a second task per thread evens out
#: workers of unequal speed at little cost.
SHARDS_PER_THREAD = 2


def uncertainty(
    case: Case,
    *,
    client: Any = None,
    shards: int | None = None,
    progress: bool | None = None,
    json: _command.PathLike | None = None,
    report: _command.PathLike | None = None,
    rrd: _command.PathLike | None = None,
    base: _command.PathLike | None = None,
    **options: Any,
) -> dict[str, Any]:
    """:func:`fender.uncertainty` as ``shards`` tasks on ``client``, merged.

    Args:
        case: a case file's path, or a dict (then ``base`` as in :func:`fender.simulate`).
        client: a ``dask.distributed.Client``; ``None`` connects to the scheduler that Dask's
            configuration names (``DASK_SCHEDULER_ADDRESS``), else starts a local cluster.
        shards: how many tasks (default: two per worker thread).
        progress: draw a progress bar on stderr (default: when stderr is a terminal).
        json, report, rrd: also write the merged JSON, the PNG report or the rerun file there.
        options: the options of :func:`fender.uncertainty` (``samples``, ``seed``, ``model``,
            ``max_deformation``, ...), the same for every shard.

    Returns:
        The merged JSON, as :func:`fender.uncertainty` returns it.
    """
    outputs = {"json": json, "png": report, "rrd": rrd}
    return run_shards("uncertainty", case, client, shards, progress, base, options, outputs)


def sweep(
    case: Case,
    *,
    client: Any = None,
    shards: int | None = None,
    progress: bool | None = None,
    out: _command.PathLike | None = None,
    rrd: _command.PathLike | None = None,
    base: _command.PathLike | None = None,
    **options: Any,
) -> dict[str, Any]:
    """:func:`fender.sweep` as ``shards`` tasks on ``client``, merged. ``out`` also writes
    ``OUT.json``, ``OUT.csv`` and ``OUT.png``; ``rrd`` a rerun file with one recording per point.
    ``options``: those of :func:`fender.sweep` (``vertical_offset``, ``lateral_offset``,
    ``suspension``, ``force``); the rest as :func:`uncertainty`."""
    prefix = None if out is None else os.fspath(out)
    outputs = {
        "json": None if prefix is None else prefix + ".json",
        "csv": None if prefix is None else prefix + ".csv",
        "png": None if prefix is None else prefix + ".png",
        "rrd": rrd,
    }
    options = {k: _command.offset_range(v) if k.endswith("_offset") else v for k, v in options.items()}
    return run_shards("sweep", case, client, shards, progress, base, options, outputs)


def run_shards(
    command: str,
    case: Case,
    client: Any,
    shards: int | None,
    progress: bool | None,
    base: _command.PathLike | None,
    options: Mapping[str, Any],
    outputs: Mapping[str, _command.PathLike | None],
) -> dict[str, Any]:
    """Runs ``command`` on ``case`` as shards on ``client`` and merges them (the merge's
    ``outputs``, by its flag name, also written where given)."""
    case, base = _portable(case, base)
    owned = client is None
    if owned:
        from dask.distributed import Client

        client = Client()
    try:
        count = shards if shards is not None else SHARDS_PER_THREAD * sum(client.nthreads().values())
        if count < 1:
            raise ValueError(f"shards must be at least 1, not {count}")
        futures = [
            client.submit(shard_partial, command, case, base, k, count, dict(options), pure=False)
            for k in range(1, count + 1)
        ]
        from dask.distributed import as_completed

        show = _bar(f"fender {command}", count, sys.stderr.isatty() if progress is None else progress)
        for done, _ in enumerate(as_completed(futures), start=1):
            show(done)
        parts = client.gather(futures)
    finally:
        if owned:
            client.close()
    return merge(parts, case=case, base=base, **outputs)


def _portable(case: Case, base: _command.PathLike | None) -> tuple[Case, str | None]:
    """The case and base as the workers must see them: paths made absolute (a worker's current
    directory is not the client's)."""
    if isinstance(case, Mapping):
        return dict(case), os.path.abspath(base if base is not None else os.getcwd())
    return os.path.abspath(case), None


def shard_partial(
    command: str, case: Case, base: str | None, index: int, count: int, options: Mapping[str, Any]
) -> bytes:
    """Runs shard ``index`` of ``count`` of ``command`` on ``case`` in this process (a worker's);
    the partial result's bytes."""
    argument, served = _command.case_argument(case, base)
    flags = dict(options, shard=f"{index}/{count}")
    if command == "sweep":
        flags["out"] = f"{_command.MEMORY}/part"
    else:
        flags["json"] = f"{_command.MEMORY}/part.json"
    files = _command.run([command, argument, *_command.flags(flags)], served)
    return files[f"{_command.MEMORY}/part.json"]


def _bar(title: str, total: int, enabled: bool) -> Callable[[int], None]:
    """A progress bar on stderr: ``show(done)`` redraws it; the last call ends the line."""
    started = time.perf_counter()

    def show(done: int) -> None:
        if not enabled:
            return
        elapsed = time.perf_counter() - started
        eta = elapsed / done * (total - done)
        filled = round(40 * done / total)
        line = f"\r{title} [{'=' * filled}{' ' * (40 - filled)}] {done}/{total} shards, {elapsed:.1f} s elapsed, eta {eta:.1f} s"
        sys.stderr.write(line + ("\n" if done == total else ""))
        sys.stderr.flush()

    return show
