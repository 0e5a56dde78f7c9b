"""Sweeps of the Rust closed loop on dask.distributed: one task per (parameter set, condition).

Each task calls ``sealdrag._core.run_point`` (src/assess/point.rs), which runs the condition
through the same closed loop and verdict as ``sealdrag assess``; nothing here is physics.
"""

from __future__ import annotations

import atexit
import itertools
import json
import os
import sys
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import pandas as pd

from . import _core

# FMU points keep their loaded FMUs for the next point (one load per process); unload them and
# remove their unzipped copies when the interpreter (a worker too) exits.
atexit.register(_core.release_fmus)

# The columns of `sealdrag assess --json` kept per row (docs/assessment.md), beside the verdict.
EXTRA_COLUMNS = (
    "clearance_double_mm",
    "piston_advance_mm",
    "residual_pressure_mpa",
    "peak_pressure_mpa",
    "steady",
)


def param_names() -> list[str]:
    """Every name a sweep may set (seal, hydraulics, vehicle parameters, ``temperature_c``)."""
    return list(_core.param_names())


def point_defaults() -> dict[str, float]:
    """The run defaults of ``sealdrag assess`` that :func:`sweep` takes when given None:
    ``step_s`` [s], ``max_settle_s`` [s] and ``temperature_c`` [degC]."""
    return dict(_core.point_defaults())


def conditions_json(conditions: Any = None) -> str:
    """The JSON text of a conditions file from ``conditions``: None (the built-in Table 5
    conditions), a path to a conditions file, a conditions-file dict, or a list of condition
    dicts. It is checked by the Rust reader (ValueError naming the field if it is wrong)."""
    if conditions is None:
        text = _core.builtin_conditions_json()
    elif isinstance(conditions, (str, os.PathLike)):
        text = Path(conditions).read_text()
    elif isinstance(conditions, Mapping):
        text = json.dumps(dict(conditions))
    else:
        text = json.dumps({"source": "sealdrag.sweep", "conditions": list(conditions)})
    _core.condition_names(text)
    return text


def grid_rows(grid: Mapping[str, Sequence[float]]) -> list[dict[str, float]]:
    """The full-factorial product of ``grid`` (name -> values), first name slowest."""
    names = list(grid)
    for n in names:
        if isinstance(grid[n], (str, bytes)) or not len(grid[n]):
            raise ValueError(f"grid[{n!r}]: expected a non-empty list of numbers")
    return [dict(zip(names, map(float, vs))) for vs in itertools.product(*grid.values())]


def sample_rows(samples: Any) -> list[dict[str, float]]:
    """Parameter sets from a DataFrame or an iterable of dicts (every value a number)."""
    if isinstance(samples, pd.DataFrame):
        records: Iterable[Mapping] = samples.to_dict("records")
    else:
        records = samples
    return [{str(k): float(v) for k, v in r.items()} for r in records]


def _point(settings, text, index, options):
    """One task on a worker: the assess row of one (parameter set, condition), or the error of
    a loop that failed (a sweep of a thousand samples should not stop at one)."""
    try:
        return json.loads(_core.run_point(list(settings), text, index, **options))
    except RuntimeError as e:  # the loop failed; a ValueError (bad input) propagates
        return {"error": str(e)}


def _client(scheduler, n_workers):
    """(client, cluster-or-None): the given scheduler address, else a LocalCluster of
    ``n_workers`` single-threaded processes (the loop holds no GIL, but one process per core
    keeps workers independent)."""
    from dask.distributed import Client, LocalCluster

    if scheduler is not None:
        return Client(scheduler), None
    cluster = LocalCluster(
        n_workers=n_workers, threads_per_worker=1, processes=True, dashboard_address=None
    )
    return Client(cluster), cluster


def sweep(
    grid: Mapping[str, Sequence[float]] | None = None,
    samples: Any = None,
    conditions: Any = None,
    scheduler: Any = None,
    *,
    n_workers: int | None = None,
    step_s: float | None = None,
    max_settle_s: float | None = None,
    temperature_c: float | None = None,
    backend: str = "in-process",
    fmu_dir: str | os.PathLike | None = None,
    progress: bool = True,
) -> pd.DataFrame:
    """Run every parameter set on every condition through the Rust closed loop, on Dask.

    grid: name -> list of values, run as a full factorial. samples: a table (DataFrame or
    list of dicts) of parameter sets, e.g. from :func:`sealdrag.monte_carlo`. Both given: the
    grid is crossed with each sample. Neither: one run at the defaults. Names are those of
    ``sealdrag params`` (and ``temperature_c``); a wrong one raises ValueError with the close
    matches before anything runs.

    conditions: see :func:`conditions_json` (default: the paper's Table 5 conditions).
    scheduler: None (a LocalCluster of ``n_workers``, default the CPU count), an address such
    as ``"tcp://host:8786"`` (its workers need this package installed), or a
    ``dask.distributed.Client``.
    step_s, max_settle_s, temperature_c: ``sealdrag assess --step/--max-settle/--temperature``;
    None takes that command's default (:func:`point_defaults`).
    backend: "in-process" (default; the models called directly, the same numbers as the
    FMUs) or "fmu" with ``fmu_dir`` holding SealDrag.fmu and BrakeHydraulics.fmu.

    Returns one row per (sample, condition): ``sample``, the parameters, ``condition``,
    ``drag``, ``drag_reason``, ``drag_torque_nm``, a few more indices (EXTRA_COLUMNS) and
    ``error`` (None, or why that loop failed: its verdict columns are then empty).
    """
    rows = grid_rows(grid) if grid else [{}]
    if samples is not None:
        rows = [{**s, **g} for s in sample_rows(samples) for g in rows]
    for r in rows:  # every set, so a bad value fails here and not on a worker
        _core.check_settings(list(r.items()))
    text = conditions_json(conditions)
    names = _core.condition_names(text)
    given = dict(step_s=step_s, max_settle_s=max_settle_s, temperature_c=temperature_c)
    options = {k: v for k, v in given.items() if v is not None}
    options.update(backend=backend, fmu_dir=None if fmu_dir is None else str(fmu_dir))
    tasks = [(k, c) for k in range(len(rows)) for c in range(len(names))]

    from dask.distributed import Client, as_completed

    if isinstance(scheduler, Client):
        client, cluster, own = scheduler, None, False
    else:
        client, cluster = _client(scheduler, n_workers or os.cpu_count() or 1)
        own = True
    try:
        futures = [client.submit(_point, tuple(rows[k].items()), text, c, options, pure=False)
                   for k, c in tasks]
        index = {f.key: i for i, f in enumerate(futures)}
        results: list[dict] = [{}] * len(futures)
        done = as_completed(futures)
        if progress:
            from tqdm import tqdm

            done = tqdm(done, total=len(futures), desc="sealdrag sweep", unit="run",
                        file=sys.stderr)
        for f in done:
            results[index[f.key]] = f.result()
    finally:
        if own:
            client.close()
            if cluster is not None:
                cluster.close()
    return _frame(rows, names, tasks, results)


def _frame(rows, names, tasks, results) -> pd.DataFrame:
    params = list(dict.fromkeys(n for r in rows for n in r))
    out = []
    for (k, c), res in zip(tasks, results):
        row: dict[str, Any] = {"sample": k, **{p: rows[k].get(p) for p in params},
                               "condition": names[c]}
        row["drag"] = res.get("drag")
        row["drag_reason"] = res.get("drag_reason")
        row["drag_torque_nm"] = res.get("drag_torque_nm")
        for e in EXTRA_COLUMNS:
            row[e] = res.get(e)
        row["error"] = res.get("error")
        out.append(row)
    df = pd.DataFrame(out)
    df["drag"] = df["drag"].astype("boolean")
    return df
