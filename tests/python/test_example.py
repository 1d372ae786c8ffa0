"""The Q-map example (app/python/examples/quality_map.py): its grid is nsq.null_space_quality
cell by cell, and it writes a PNG."""

import os
import subprocess
import sys

import numpy as np
import pytest

import nsq
from conftest import READY, source

sys.path.insert(0, source("app", "python", "examples"))
import quality_map  # noqa: E402


def test_grid_cells_are_the_quality_there(panda):
    values_a, values_b, grid = quality_map.quality_grid(panda, READY, (1, 2), 5)
    assert grid.shape == (5, 5)
    assert values_a[0] == panda.lower_limits[1] and values_b[-1] == panda.upper_limits[2]
    q = np.array(READY)
    q[1], q[2] = values_a[3], values_b[1]
    assert grid[1, 3] == nsq.null_space_quality(panda, q, "panda_link4").quality


def test_example_writes_a_png(tmp_path):
    out = tmp_path / "map.png"
    result = subprocess.run([sys.executable, source("app", "python", "examples", "quality_map.py"),
                             "--steps", "9", "--out", str(out)], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert "wrote" in result.stdout
    with open(out, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
