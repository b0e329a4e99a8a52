"""What a run computed, as pandas and xarray objects."""

from __future__ import annotations

import numpy as np
import pandas as pd

PROBES_CSV = "probes.csv"
SHAPE_CSV = "shape.csv"


def _columns(raw_table):
    names, columns = raw_table
    # Little-endian f64 bytes from the native module: the library's numbers, unrounded.
    return names, [np.frombuffer(c, dtype="<f8") for c in columns]


class Result:
    """One run: ``probes`` (pandas DataFrame, the columns of ``probes.csv``), ``units``
    (column -> SI unit, also in ``probes.attrs["units"]``), ``shape`` (xarray Dataset,
    time x node), ``shape_table`` (the long table of ``shape.csv``), ``summary`` (the
    ``summary.json`` content as a dict), ``warnings`` and ``dir`` (the output directory,
    when one was asked for)."""

    def __init__(self, raw):
        import json

        summary_json, probes, shape, warnings, out, cells = raw
        self.summary = json.loads(summary_json)
        # The run's row as `drumline sweep` tabulates it (computed by the library).
        self._cells = dict(cells)
        self.warnings = list(warnings)
        self.dir = out
        names, cols = _columns(probes)
        self.probes = pd.DataFrame(dict(zip(names, cols)), columns=names)
        units = self.summary.get("columns", {})
        self.units = {c["name"]: c["unit"] for c in units.get(PROBES_CSV, [])}
        self.probes.attrs["units"] = dict(self.units)
        self.probes.attrs["title"] = self.summary.get("title", "")
        self.shape_units = {c["name"]: c["unit"] for c in units.get(SHAPE_CSV, [])}
        names, cols = _columns(shape)
        self.shape_table = pd.DataFrame(dict(zip(names, cols)), columns=names)
        self.shape_table.attrs["units"] = dict(self.shape_units)
        self._shape = None

    @property
    def status(self):
        """``"ok"``, ``"failed"`` or ``"interrupted"``."""
        return self.summary["status"]

    @property
    def shape(self):
        """The cable's shape snapshots as an xarray Dataset: ``y``, ``z`` [m] and
        ``tension`` [N] over ``(t, node)``, with the coordinates ``t`` [s], ``node``,
        ``xi`` (``x/l``, per node) and ``x`` [m] (each node's depth below the drum, per
        time and node). (One mesh per run: the table is rectangular.)"""
        if self._shape is None:
            self._shape = _shape_dataset(self.shape_table, self.shape_units, self.summary)
        return self._shape

    def __repr__(self):
        s = self.summary
        return (
            f"<drumline.Result {s['method']} {s['status']}: t = {s['t_reached']} of "
            f"{s['t_end']} s, {len(self.probes)} samples>"
        )


def _shape_dataset(table, units, summary):
    import xarray as xr

    n_nodes = summary["elements"] + 1
    rows = len(table)
    if rows % n_nodes:
        raise ValueError(f"shape table of {rows} rows is not whole snapshots of {n_nodes} nodes")
    n_t = rows // n_nodes
    t = table["t"].to_numpy()[::n_nodes]
    xi = table["xi"].to_numpy()[:n_nodes]
    node = table["node"].to_numpy()[:n_nodes].astype(np.int64)

    def grid(name):
        return table[name].to_numpy().reshape(n_t, n_nodes)

    def var(name):
        return (("t", "node"), grid(name), {"units": units.get(name, "")})

    return xr.Dataset(
        {name: var(name) for name in ("y", "z", "tension")},
        coords={
            "t": ("t", t, {"units": units.get("t", "s")}),
            "node": ("node", node),
            "xi": ("node", xi, {"units": "1", "long_name": "x/l"}),
            "x": var("x"),
        },
        attrs={"title": summary.get("title", ""), "method": summary.get("method", "")},
    )
