"""nsq.Scene: link-obstacle signed distances with witness points, against
`nsq inspect --obstacle --json` bit for bit and the geometry of the result."""

import numpy as np
import pytest

import nsq
from conftest import PANDA_URDF, READY, assert_float_array, inspect_json, q_text, source

SPHERE = source("assets", "obstacles", "sphere.obj")
BOX = source("assets", "obstacles", "box.stl")


def test_equals_nsq_inspect_bit_for_bit(panda):
    q = np.array(READY)
    poses = [[-0.16, -0.2, 0.6], [0.3, 0.2, 0.3, 0.1, -0.2, 0.4]]
    doc = inspect_json(PANDA_URDF, "--q", q_text(q), "--obstacle", SPHERE, "--obstacle-pose",
                       ",".join(repr(x) for x in poses[0]), "--obstacle", BOX, "--obstacle-pose",
                       ",".join(repr(x) for x in poses[1]), "--obstacle-scale", "1.5",
                       "--obstacle-scale", "0.5")
    scene = nsq.Scene(panda, [SPHERE, BOX], scales=[1.5, 0.5])
    pairs = scene.distances(q, poses)
    assert len(pairs) == len(doc["distances"]) > 0
    for got, want in zip(pairs, doc["distances"]):
        assert got["link"] == want["link"] and got["obstacle"] == want["obstacle"]
        assert got["distance"] == want["distance"]
        for key in ("p_link", "p_obstacle", "normal"):
            assert_float_array(got[key], (3,))
            assert got[key].tolist() == want[key]


def test_witness_points_are_the_distance_apart(panda):
    scene = nsq.Scene(panda, [SPHERE])
    for y in (-0.3, -0.2, -0.12):
        for pair in scene.distances(READY, [[-0.165109, y, 0.614782]]):
            gap = pair["p_link"] - pair["p_obstacle"]
            assert np.linalg.norm(gap) == pytest.approx(abs(pair["distance"]), abs=1e-9)
            if pair["distance"] > 1e-6:
                assert np.allclose(gap / pair["distance"], pair["normal"], atol=1e-9)


def test_a_4x4_pose_equals_its_position(panda):
    scene = nsq.Scene(panda, [SPHERE])
    pose = np.eye(4)
    pose[:3, 3] = [0.1, -0.25, 0.5]
    by_matrix = scene.distances(READY, [pose])
    by_position = scene.distances(READY, [[0.1, -0.25, 0.5]])
    assert [p["distance"] for p in by_matrix] == [p["distance"] for p in by_position]


def test_sphere_moving_away_gains_exactly_its_displacement(panda):
    """The sphere (r 5 cm) straight out from link 4's nearest point: the distance grows by the
    displacement along the normal (a convex pair, far from everything else)."""
    scene = nsq.Scene(panda, [SPHERE])
    start = np.array([-0.165109, -0.25, 0.614782])
    near = {p["link"]: p for p in scene.distances(READY, [start])}["panda_link4"]
    moved = start + 0.05 * near["normal"] * -1.0  # away from the link, along -normal
    far = {p["link"]: p for p in scene.distances(READY, [moved])}["panda_link4"]
    assert far["distance"] - near["distance"] == pytest.approx(0.05, abs=2e-3)
