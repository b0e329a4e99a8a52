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


def _number(cell):
    """A cell of the library's table as a number (an empty cell: NaN)."""
    try:
        return int(cell)
    except ValueError:
        return float(cell) if cell else math.nan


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
    row["t_reached"] = result.summary.get("t_reached")
    # The run's statistics as `drumline sweep` tabulates them (one definition, in the
    # library: the tension statistics of its summary, the tension channels' max, min,
    # mean and std and the body's largest horizontal offset, from output.statistics_from).
    for name, cell in result._cells.items():
        if name in ("status", "message", "wall_seconds"):
            continue
        row[name] = _number(cell)
    return row


def sweep(case, grid, client=None, method=None, threads=None):
    """Run ``case`` (a :class:`drumline.Case`, a path or TOML text) at every point of
    ``grid`` (``{"key.path": [values...]}``: the Cartesian product) and return one row
    per run as a pandas DataFrame: ``run``, one column per key, ``status``
    (``ok``/``failed``/``refused``), ``message``, ``wall_seconds``, ``steps``,
    ``t_reached``, ``duration_s``, the run's ``tension_statistics.*`` from its summary,
    and per tension channel ``N@P.max``, ``.min``, ``.mean``, ``.std`` and the body's
    largest horizontal offset ``offset.max``, over the samples from the case's
    ``output.statistics_from`` on: the columns of ``drumline sweep``'s ``sweep.csv``,
    computed by the same code.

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
