"""Modes and comparisons from Python."""

import math

import numpy as np

import drumline


def test_modes_of_the_string_are_its_harmonics(string_case):
    modes = drumline.modes(string_case, count=4)
    # Fixed ends, H = 40 N, rho = 0.1 kg/m, l = 0.5 m: f_k = k sqrt(H / rho) / (2 l) = 20 k Hz
    # transverse (in v and w: 2-D); 6 linear elements are within 3% for k <= 2.
    transverse = modes[modes["kind"] == "transverse"].sort_values("frequency_hz")
    f1 = transverse["frequency_hz"].iloc[0]
    assert abs(f1 - 20.0) < 0.03 * 20.0
    assert transverse["continuum_hz"].iloc[0] == 20.0 or math.isclose(transverse["continuum_hz"].iloc[0], 20.0)
    assert modes.attrs["elements"] == 6


def test_compare_two_methods(string_case, tmp_path):
    c = drumline.compare(string_case, ["rk45", "cvode"], out=tmp_path)
    assert c.failed == []
    assert set(c.results) == {"rk45", "cvode"}
    assert (tmp_path / "rk45" / "probes.csv").exists()
    v = {m: r.probes["v@0.5"].to_numpy() for m, r in c.results.items()}
    d = np.max(np.abs(v["rk45"] - v["cvode"]))
    table = c.table()
    row = table[table["channel"] == "v@0.5"].iloc[0]
    assert row["max_abs_diff"] == d
    # Both meet their tolerances on a 2 mm pluck: agreement far below 1% of it.
    assert d < 0.01 * 0.002
