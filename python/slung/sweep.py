"""Seeded sweeps from Python: each seed a task of an existing engine (Dask), or local threads.

``slung.sweep(scenario, seeds, client=None, out=None)`` runs the seeds as ``slung sweep``
does and returns (and with ``out=DIR`` writes) the same sweep.json content, ``per_run``
identical (``wall_time_s`` aside, a timing). With a ``dask.distributed.Client`` every seed is
one Dask task (a pure function of the scenario file, the overrides and the seed, so a task
that Dask re-runs after losing a worker gives the same entry and each seed is gathered once);
without one it uses local threads (the C++ runs release the GIL).

The scenario file must be readable by every worker (a shared file system on a cluster), and
the workers must import this same slung (PYTHONPATH).
"""

from __future__ import annotations

import json
import os
import time
from typing import Any, Iterable, Mapping

from . import _slung
from ._api import _override_text

__all__ = ["sweep", "merge"]


def _run_seed(file: str, overrides: list[str], seed: int) -> str:
    """One seed of a sweep (a Dask task): the per_run entry as JSON text."""
    from slung import _slung as core  # in a worker process

    return core._sweep_seed(file, overrides, int(seed))


def _seed_list(seeds, first_seed: int) -> list[int]:
    if isinstance(seeds, bool):
        raise TypeError("seeds: a count or a list of seeds")
    if isinstance(seeds, int):
        if seeds < 0:
            raise ValueError(f"seeds must be >= 0 (got {seeds})")
        return list(range(int(first_seed), int(first_seed) + seeds))
    out = [int(s) for s in seeds]
    if len(set(out)) != len(out):
        raise ValueError("seeds: a seed is given twice")
    if any(s < 0 for s in out):
        raise ValueError("seeds must be >= 0")
    return out


def sweep(
    scenario: str | os.PathLike,
    seeds: int | Iterable[int],
    client: Any = None,
    out: str | os.PathLike | None = None,
    set: Mapping[str, Any] | None = None,
    first_seed: int = 1,
    jobs: int | None = None,
) -> dict:
    """Run ``seeds`` (a count N: seeds first_seed .. first_seed + N - 1, or a list) of a
    scenario (a bundled name or a path; ``set`` overrides keys as ``--set``).

    Returns sweep.json as a dict: runs, successes, success_rate, success_rate_ci95 (Wilson),
    wall_time_s, per_run (in seed order). ``client``: a ``dask.distributed.Client``; None runs
    on ``jobs`` local threads (default: the CPU count).
    """
    file = os.path.abspath(_slung._resolve(os.fspath(scenario)))
    overrides = [_override_text(k, v) for k, v in (set or {}).items()]
    # Bad input fails here, before any task is sent.
    _slung._load(file, overrides, -1)
    seed_list = _seed_list(seeds, first_seed)
    t0 = time.perf_counter()
    if client is not None:
        futures = client.map(
            _run_seed,
            [file] * len(seed_list),
            [overrides] * len(seed_list),
            seed_list,
            key=[f"slung-sweep-{os.path.basename(file)}-{hash(tuple(overrides)) & 0xffffffff:x}-{s}"
                 for s in seed_list],
            retries=2,
        )
        runs = client.gather(futures)
        n_jobs = sum(int(v) for v in client.nthreads().values()) or 1
    else:
        from concurrent.futures import ThreadPoolExecutor

        n_jobs = max(1, min(jobs or (os.cpu_count() or 1), max(1, len(seed_list))))
        with ThreadPoolExecutor(max_workers=n_jobs) as ex:
            runs = list(ex.map(lambda s: _slung._sweep_seed(file, overrides, s), seed_list))
    wall = time.perf_counter() - t0
    # Exactly one entry per seed, in seed order.
    got = [json.loads(r)["seed"] for r in runs]
    if got != seed_list:
        raise RuntimeError(f"sweep: the runs returned do not match the seeds asked for ({got})")
    text = _slung._sweep_result(file, overrides, runs, wall, n_jobs, "" if out is None else os.fspath(out))
    return json.loads(text)


def merge(dirs: Iterable[str | os.PathLike], out: str | os.PathLike | None = None) -> dict:
    """``slung merge``: join the shards' sweep.json (``--shard I/K``) into the unsharded one.
    Overlapping or missing shards raise ValueError naming them."""
    return json.loads(_slung._merge([os.fspath(d) for d in dirs], "" if out is None else os.fspath(out)))
