"""The Python result of a case equals the command line's files for the same case, bit
for bit. The files print every float in its shortest round-trip decimal form, so
reading them back with a correctly rounding parser (Python's ``float``) gives the same
bits as the library computed; the Python side gets those f64s unconverted."""

import json
import subprocess

import numpy as np
import pandas as pd
import pytest

import drumline


def bits(frame):
    return frame.to_numpy(dtype=np.float64).view(np.uint64)


def read_csv(path):
    """A CSV of numbers, every field parsed by ``float`` (correctly rounded)."""
    header, *rows = path.read_text().splitlines()
    names = header.split(",")
    values = np.array([[float(x) for x in row.split(",")] for row in rows], dtype=np.float64)
    return pd.DataFrame(values.reshape(len(rows), len(names)), columns=names)


@pytest.mark.parametrize("method", ["rk45", "cvode", "ida", "arkode"])
def test_result_equals_the_cli_files(tmp_path, string_case, drumline_bin, method):
    out = tmp_path / "cli"
    subprocess.run(
        [drumline_bin, "run", string_case, "--method", method, "--out", out, "--quiet"],
        check=True,
    )
    result = drumline.run(string_case, method=method)
    probes = read_csv(out / "probes.csv")
    assert list(result.probes.columns) == list(probes.columns)
    assert np.array_equal(bits(result.probes), bits(probes))
    shape = read_csv(out / "shape.csv")
    assert list(result.shape_table.columns) == list(shape.columns)
    assert np.array_equal(bits(result.shape_table), bits(shape))
    summary = json.loads((out / "summary.json").read_text())
    # Everything but the measured wall time (and what only the file records).
    for s in (summary, result.summary):
        s.pop("wall_seconds")
    assert {k: v for k, v in summary.items() if k in result.summary} == result.summary
    assert result.summary["method"] == method
    assert result.summary["samples"] == len(probes) == 21
    # The units, as summary.json lists them.
    assert result.units["N@0"] == "N" and result.units["v@0.5"] == "m"
    assert result.probes.attrs["units"] == result.units


def test_shape_dataset_is_the_shape_table(string_case):
    r = drumline.run(string_case)
    ds = r.shape
    # Snapshots at 0, 5, 10, 15, 20 ms of the 7 nodes of 6 elements.
    assert ds.sizes == {"t": 5, "node": 7}
    assert np.array_equal(ds["t"].to_numpy(), [0.0, 0.005, 0.01, 0.015, 0.02])
    assert np.array_equal(ds["xi"].to_numpy(), np.arange(7) / 6)
    table = r.shape_table
    row = table[(table["t"] == 0.01) & (table["node"] == 3)].iloc[0]
    assert ds["tension"].sel(t=0.01, node=3).item() == row["tension"]
    assert ds["x"].sel(t=0.01, node=3).item() == row["x"]
    assert ds["y"].attrs["units"] == "m"


def test_out_writes_the_files_and_returns_the_same(tmp_path, string_case):
    out = tmp_path / "run"
    on_disk = drumline.run(string_case, out=out)
    in_memory = drumline.run(string_case)
    assert (out / "probes.csv").exists() and on_disk.dir == str(out)
    assert in_memory.dir is None
    assert np.array_equal(bits(on_disk.probes), bits(in_memory.probes))


def test_auto_lets_the_case_choose_and_says_why(string_case):
    """``method="auto"`` overrides a case that names its method: the estimate chooses,
    and the summary records the choice and the reason."""
    r = drumline.run(string_case, method="auto")
    assert r.summary["method"] in {"rk45", "cvode", "ida", "arkode"}
    assert r.summary["method_reason"]
    named = drumline.run(string_case, method="rk45")
    assert named.summary.get("method_reason") is None
