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


# The separation-capacity example (app/python/examples/separation_capacity.py).
import separation_capacity  # noqa: E402


def test_separation_capacity_is_the_closed_form_on_joint_1(panda):
    # A point 0.1 m from joint 1's axis on link 1 moves along y at 0.1 m/rad, with joint 1 only.
    q = np.zeros(7)
    along_y = separation_capacity.separation_capacity(panda, q, "panda_link1", (0.1, 0, 0),
                                                      (0, 1, 0), 0.9)
    assert along_y == pytest.approx(0.1 * 0.9 * panda.velocity_limits[0], rel=1e-12)
    assert separation_capacity.separation_capacity(
        panda, q, "panda_link1", (0.1, 0, 0), (0, 0, 1)) == pytest.approx(0.0, abs=1e-12)
    tilted = np.array([0, 1, 1]) / np.sqrt(2)
    assert separation_capacity.separation_capacity(
        panda, q, "panda_link1", (0.1, 0, 0), tilted, 0.9) == pytest.approx(along_y / np.sqrt(2))


def test_separation_capacity_of_a_run(tmp_path):
    # The crook approach (a sphere at 10 cm/s, safety priority), cut short: from activation on
    # the sphere closes along the normal at no more than its speed, and at first at most of it.
    scenario = nsq.load_scenario(source("tests", "data", "scenarios", "held",
                                        "crook_carry_over.yaml"), {"simulation.duration": 2.6})
    nsq.run(scenario, "projected", out=str(tmp_path))
    rows = separation_capacity.approach(str(tmp_path), scenario.model)
    assert len(rows) > 10
    assert all(r["closing"] <= 0.1 + 1e-6 and r["capacity"] >= 0 for r in rows)
    assert rows[0]["closing"] > 0.05
    assert rows[0]["link"] in ("panda_link4", "panda_link5")
    script = source("app", "python", "examples", "separation_capacity.py")
    result = subprocess.run([sys.executable, script, str(tmp_path)], capture_output=True,
                            text=True)
    assert result.returncode == 0, result.stderr
    assert "capacity above closing in" in result.stdout
    missing = subprocess.run([sys.executable, script, str(tmp_path / "nowhere")],
                             capture_output=True, text=True)
    assert missing.returncode == 1
    assert "nowhere" in missing.stderr
