"""``drumline.sweep``: one case over a grid of key values, on threads or on a Dask
``distributed`` client (the same code runs on a cluster through dask-jobqueue)."""

from __future__ import annotations

import itertools
import math
import time

import numpy as np


def _points(grid):
    """The Cartesian product of ``grid`` (``{key: [v1, v2, ...]}``), in key order,
    the last key varying fastest (as ``drumline sweep --grid``)."""
    keys = list(grid)
    values = [list(v) if isinstance(v, (list, tuple, np.ndarray)) else [v] for v in grid.values()]
    return keys, [dict(zip(keys, combo)) for combo in itertools.product(*values)]


def _row(case, point, index, method):
    """Run one grid point and make its row of the table (nothing raised: a failed run
    gets its status and message)."""
    from . import CaseError, SolverError, run

    row = {"run": index, **point}
    start = time.perf_counter()
    try:
        result = run(case.with_(point), method=method)
        status, message = "ok", ""
    except SolverError as e:
        result, status, message = e.result, "failed", str(e)
    except CaseError as e:
        result, status, message = None, "refused", str(e)
    row["status"] = status
    row["message"] = message
    row["wall_seconds"] = time.perf_counter() - start
    if result is None:
        return row
    s = result.summary
    row["steps"] = s.get("steps")
    row["t_reached"] = s.get("t_reached")
    # The run's own statistics, copied from its summary (whatever numbers it has there).
    for name, value in (s.get("tension_statistics") or {}).items():
        if isinstance(value, (int, float)):
            row[f"tension_statistics.{name}"] = value
    probes = result.probes
    for column in probes.columns:
        if column.startswith("N@"):
            x = probes[column].to_numpy()
            row[f"{column}.max"] = float(np.max(x)) if len(x) else math.nan
            row[f"{column}.min"] = float(np.min(x)) if len(x) else math.nan
            row[f"{column}.mean"] = float(np.mean(x)) if len(x) else math.nan
            row[f"{column}.std"] = float(np.std(x)) if len(x) else math.nan
    if {"y@end", "z@end"} <= set(probes.columns) and len(probes):
        y = probes["y@end"].to_numpy() - probes["y@end"].iloc[0]
        z = probes["z@end"].to_numpy() - probes["z@end"].iloc[0]
        row["offset@end.max"] = float(np.max(np.hypot(y, z)))
    return row


def sweep(case, grid, client=None, method=None, threads=None):
    """Run ``case`` (a :class:`drumline.Case`, a path or TOML text) at every point of
    ``grid`` (``{"key.path": [values...]}``: the Cartesian product) and return one row
    per run as a pandas DataFrame: ``run``, one column per key, ``status``
    (``ok``/``failed``/``refused``), ``message``, ``wall_seconds``, ``steps``,
    ``t_reached``, the run's ``tension_statistics`` from its summary, and per tension
    channel ``N@P.max``, ``.min``, ``.mean``, ``.std`` over the samples, and the lower
    end's largest horizontal offset from its start ``offset@end.max``.

    With ``client`` (a ``dask.distributed.Client``) each run is a task on the cluster;
    otherwise runs go on ``threads`` Python threads (default: the CPU count; a run
    releases the GIL)."""
    import pandas as pd

    from . import _case

    case = _case(case)
    keys, points = _points(grid)
    if client is not None:
        futures = [client.submit(_row, case, p, i, method, pure=False) for i, p in enumerate(points)]
        rows = client.gather(futures)
    else:
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(max_workers=threads) as pool:
            rows = list(pool.map(lambda ip: _row(case, ip[1], ip[0], method), enumerate(points)))
    table = pd.DataFrame(rows)
    return table.sort_values("run", ignore_index=True)
