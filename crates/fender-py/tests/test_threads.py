"""The GIL is released while a command runs: other Python threads run meanwhile, and commands on
two threads at once give the one-thread result."""

from __future__ import annotations

import threading
import time

import fender

STUDY = "models/cases/A2_uncertainty.toml"
#: About half a second of Rust work: 40 960 1-D reconstructions (Sobol' indices included).
OPTIONS = dict(max_deformation=0.069, samples=16384, sensitivity_samples=4096)


def test_python_threads_run_while_a_command_runs():
    ticks: list[float] = []
    stop = threading.Event()

    def tick() -> None:
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    ticker = threading.Thread(target=tick)
    ticker.start()
    try:
        started = time.perf_counter()
        fender.uncertainty(STUDY, **OPTIONS)
        ended = time.perf_counter()
    finally:
        stop.set()
        ticker.join()
    # Holding the GIL, the command would leave the ticker no turn between its first and last
    # switch interval (5 ms each); released, the ticker runs throughout.
    inside = [t for t in ticks if started + 0.02 < t < ended - 0.02]
    assert ended - started > 0.1, "the command is too short to show anything"
    assert len(inside) >= 10, f"{len(inside)} ticks in {ended - started:.3f} s"


def test_commands_on_two_threads_agree_with_one():
    results: dict[str, dict] = {}

    def work(name: str) -> None:
        results[name] = fender.uncertainty(STUDY, **OPTIONS)

    threads = [threading.Thread(target=work, args=(n,)) for n in ("a", "b")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results["a"] == results["b"] == fender.uncertainty(STUDY, **OPTIONS)
