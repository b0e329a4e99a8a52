"""Shared fixtures: the repository, the command-line binary, a small fast case."""

import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]

# A taut string (H = 40 N, rho = 0.1 kg/m, l = 0.5 m: transverse period 0.05 s),
# plucked in its first mode, fixed ends: a few milliseconds of CPU per run.
STRING = """\
title = "plucked string"
[cable]
length = 0.5
mass_per_length = 0.1
axial_stiffness = 1e4
[end]
condition = "fixed"
[tension]
model = "constant"
value = 40.0
[model]
dimension = 2
elements = 6
[initial]
v = { shape = "sine", amplitude = 0.002 }
[solver]
t_end = 0.02
[output]
interval = 1e-3
shape_interval = 5e-3
probes = [0.25, 0.5]
"""


def cli_binary():
    """The `drumline` binary that `cargo test --release` / `cargo build --release` made."""
    if "DRUMLINE_BIN" in os.environ:
        return pathlib.Path(os.environ["DRUMLINE_BIN"])
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return target / "release" / "drumline"


@pytest.fixture(scope="session")
def drumline_bin():
    path = cli_binary()
    if not path.exists():
        subprocess.run(["cargo", "build", "--release", "--bin", "drumline"], cwd=REPO, check=True)
    return path


@pytest.fixture
def string_case(tmp_path):
    path = tmp_path / "string.toml"
    path.write_text(STRING)
    return path
