"""What a local Dask cluster of two worker processes costs over the one-process run, and what one
Dask task costs, on this machine: prints the timings (docs/performance.md quotes them).

    pip install "./crates/fender-py[distributed]"
    python examples/python_cluster_overhead.py        # from the repository root

Each study runs once in this process (``fender.uncertainty``) and once as shards on the cluster
(``fender.distributed.uncertainty``, the merge included); the results are checked equal. Wall
time is what a user waits; CPU is summed over this process (client and scheduler) and the two
workers, all threads.
"""

from __future__ import annotations

import resource
import statistics
import time

import fender
import fender.distributed
from dask.distributed import Client, LocalCluster

STUDY = "models/cases/A2_uncertainty.toml"


def three_d_case() -> dict:
    """A2 with an uncertain impact speed and bullet mass (the 3-D model cannot reconstruct)."""
    import tomllib

    with open("models/cases/A2.toml", "rb") as f:
        case = tomllib.load(f)
    case["uncertainty"] = {
        "bullet.impact_speed_mps": {"dist": "normal", "rel_sd": 0.05},
        "bullet.mass_kg": {"dist": "normal", "rel_sd": 0.02},
    }
    return case


def cpu_seconds(client: Client) -> float:
    """CPU of this process and of every worker process, user and system, all threads."""
    own = resource.getrusage(resource.RUSAGE_SELF)

    def worker_cpu() -> float:
        r = resource.getrusage(resource.RUSAGE_SELF)
        return r.ru_utime + r.ru_stime

    return own.ru_utime + own.ru_stime + sum(client.run(worker_cpu).values())


def timed(client: Client, work) -> tuple[object, float, float]:
    cpu0, wall0 = cpu_seconds(client), time.perf_counter()
    result = work()
    return result, time.perf_counter() - wall0, cpu_seconds(client) - cpu0


def main() -> None:
    studies = [
        ("1-D reconstruct, 10 000 samples + Sobol' indices", STUDY, None, dict(max_deformation=0.069)),
        ("3-D simulate, 200 samples, no indices", three_d_case(), "models/cases", dict(model="3d", sensitivity_samples=0)),
    ]
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            client.wait_for_workers(2)
            # One tiny task at a time, then a thousand at once: the engine's own cost per task.
            round_trips = []
            for _ in range(50):
                t0 = time.perf_counter()
                client.submit(abs, -1, pure=False).result()
                round_trips.append(time.perf_counter() - t0)
            _, wall, cpu = timed(client, lambda: client.gather(client.map(abs, range(-1000, 0), pure=False)))
            print(f"dask task round trip: median {statistics.median(round_trips) * 1e3:.1f} ms")
            print(f"1000 tiny tasks: {wall * 1e3 / 1000:.2f} ms wall, {cpu * 1e3 / 1000:.2f} ms CPU per task")
            for name, case, base, options in studies:
                one, wall1, cpu1 = timed(client, lambda: fender.uncertainty(case, base=base, **options))
                for shards in (2, 8):
                    merged, wall2, cpu2 = timed(
                        client,
                        lambda: fender.distributed.uncertainty(
                            case, client=client, shards=shards, base=base, progress=False, **options
                        ),
                    )
                    assert merged == one, "the cluster's result differs"
                    print(
                        f"{name}: one process {wall1:.2f} s wall / {cpu1:.2f} s CPU; "
                        f"{shards} shards on 2 workers {wall2:.2f} s wall / {cpu2:.2f} s CPU "
                        f"(+{wall2 - wall1:.2f} s wall, +{cpu2 - cpu1:.2f} s CPU)"
                    )


if __name__ == "__main__":
    main()
