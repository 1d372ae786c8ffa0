"""nsq.Model: the robot model, FK, Jacobians, A(q), g(q), h(q, v).

Against `nsq inspect --json` bit for bit (the same C++ code, so any difference is the binding's),
against Orocos KDL (Debian python3-pykdl, through the project's independent URDF -> KDL model in
tests/crosscheck/kdl_crosscheck.py) to the cross-check's tolerances, and against PANDA.md §6.
"""

import numpy as np
import PyKDL as kdl
import pytest

import nsq
from conftest import (PANDA_URDF, READY, assert_float_array, inspect_json, q_text,
                      random_configurations)
from kdl_crosscheck import KdlModel, UrdfModel

TOL_POSE = 1e-9     # kdl_crosscheck.py's tolerances
TOL_DYN_REL = 1e-6


@pytest.fixture(scope="module")
def kdl_panda():
    return KdlModel(UrdfModel(PANDA_URDF), ee="panda_link8")


def test_model_describes_the_panda(panda):
    assert panda.nq == 7
    assert panda.ee == "panda_link8"
    assert panda.joint_names == ["panda_joint%d" % i for i in range(1, 8)]
    assert "panda_link4" in panda.link_names
    assert panda.total_mass == pytest.approx(16.062132, abs=1e-6)
    assert panda.link_masses["panda_link4"] == pytest.approx(3.587895)
    assert panda.has_masses
    # PANDA.md §1.3: joint 4's and 6's limits, the velocity and effort limits of joints 1 and 7
    assert panda.upper_limits[3] == pytest.approx(-0.0698)
    assert panda.lower_limits[5] == pytest.approx(-0.0175)
    assert panda.velocity_limits[0] == pytest.approx(2.175)
    assert panda.effort_limits[6] == pytest.approx(12.0)
    for limits in (panda.lower_limits, panda.upper_limits, panda.velocity_limits,
                   panda.effort_limits):
        assert_float_array(limits, (7,))


def test_arrays_have_the_documented_dtype_and_shape(panda):
    q = np.array(READY)
    assert_float_array(panda.fk(q), (4, 4))
    assert_float_array(panda.fk(q, "panda_link4"), (4, 4))
    assert_float_array(panda.jacobian(q), (6, 7))
    assert_float_array(panda.point_jacobian(q, "panda_link4", [0, 0.05, 0]), (3, 7))
    assert_float_array(panda.mass_matrix(q), (7, 7))
    assert_float_array(panda.gravity(q), (7,))
    assert_float_array(panda.coriolis(q, np.ones(7)), (7,))


def test_inputs_of_any_layout_and_dtype_give_the_same_values(panda):
    q = np.array(READY)
    strided = np.zeros(14)
    strided[::2] = q
    as_float32_exact = np.array([0.0, -0.5, 0.25, -2.0, 0.0, 1.5, 0.75])
    assert np.array_equal(panda.jacobian(strided[::2]), panda.jacobian(q))
    assert np.array_equal(panda.fk(list(q)), panda.fk(q))
    assert np.array_equal(panda.gravity(as_float32_exact.astype(np.float32)),
                          panda.gravity(as_float32_exact))


def test_equals_nsq_inspect_bit_for_bit(panda):
    for q in [np.array(READY)] + random_configurations(panda, 5, seed=11):
        doc = inspect_json(PANDA_URDF, "--q", q_text(q), "--ee", "panda_link8")
        pose = panda.fk(q)
        assert pose[:3, 3].tolist() == doc["ee"]["position"]
        assert pose[:3, :3].tolist() == doc["ee"]["rotation"]
        assert pose[3].tolist() == [0.0, 0.0, 0.0, 1.0]
        assert panda.jacobian(q).tolist() == doc["ee"]["jacobian"]
        assert panda.mass_matrix(q).tolist() == doc["mass_matrix"]
        assert panda.gravity(q).tolist() == doc["gravity"]
        assert doc["joints"] == panda.joint_names
        assert doc["total_mass"] == panda.total_mass


def test_panda_reference_values(panda):
    """PANDA.md §6, computed with KDL from the project's numbers (given to 6 decimals)."""
    q = np.array(READY)
    assert np.allclose(panda.fk(q)[:3, 3], [0.306891, 0, 0.590282], atol=1e-6)
    assert np.allclose(panda.fk(q)[:3, :3], [[0.707107, -0.707107, 0], [-0.707107, -0.707107, 0],
                                             [0, 0, -1]], atol=1e-6)
    assert np.allclose(panda.fk(q, "panda_link4")[:3, 3], [-0.165109, 0, 0.614782], atol=1e-6)
    assert np.allclose(panda.gravity(q), [0, -1.771376, -0.644000, 18.573590, 0.633846, 1.693685,
                                          0], atol=1e-6)
    assert np.allclose(np.diag(panda.mass_matrix(q)), [0.461178, 1.444959, 0.878925, 0.788736,
                                                       0.027855, 0.032557, 0.004910], atol=1e-6)


def kdl_array(values):
    out = kdl.JntArray(len(values))
    for i, value in enumerate(values):
        out[i] = value
    return out


def test_equals_kdl(panda, kdl_panda):
    names = panda.joint_names
    for q in random_configurations(panda, 20, seed=5):
        joints = dict(zip(names, q))
        for link in ("panda_link4", "panda_link8"):
            frame = kdl_panda.frame(link, joints)
            pose = panda.fk(q, link)
            assert np.abs(pose[:3, 3] - [frame.p[i] for i in range(3)]).max() <= TOL_POSE
            rotation = [[frame.M[i, j] for j in range(3)] for i in range(3)]
            assert np.abs(pose[:3, :3] - rotation).max() <= TOL_POSE
            assert np.abs(panda.jacobian(q, link) - kdl_panda.jacobian(link, joints)).max() \
                <= TOL_POSE
        offset = [0.0, 0.05, 0.0]
        point = np.array(kdl_panda.jacobian("panda_link4", joints, offset))[:3]
        assert np.abs(panda.point_jacobian(q, "panda_link4", offset) - point).max() <= TOL_POSE
        mass = np.array(kdl_panda.mass_matrix(joints))
        assert np.abs(panda.mass_matrix(q) - mass).max() <= TOL_DYN_REL * np.abs(mass).max()
        gravity = np.array(kdl_panda.gravity_torque(joints))
        assert np.abs(panda.gravity(q) - gravity).max() <= TOL_DYN_REL * np.abs(gravity).max()


def test_coriolis_equals_kdl(panda, kdl_panda):
    rng = np.random.default_rng(9)
    for q in random_configurations(panda, 10, seed=6):
        v = rng.uniform(-2.0, 2.0, panda.nq)
        out = kdl.JntArray(panda.nq)
        assert kdl_panda.dyn.JntToCoriolis(kdl_array(q), kdl_array(v), out) >= 0
        coriolis = np.array([out[i] for i in range(panda.nq)])
        assert np.abs(panda.coriolis(q, v) - coriolis).max() <= \
            TOL_DYN_REL * max(np.abs(coriolis).max(), 1e-3)


def test_gravity_along_another_vector_scales(panda):
    q = random_configurations(panda, 1, seed=3)[0]
    assert np.allclose(panda.gravity(q, [0, 0, -2 * 9.81]), 2 * panda.gravity(q), rtol=1e-12,
                       atol=1e-12)
    assert np.allclose(panda.gravity(q, [0, 0, 0]), 0)


def test_locked_and_reduced_models():
    hand = nsq.Model(PANDA_URDF.replace("assets/panda/panda.urdf",
                                        "tests/data/panda_hand/panda_hand_mimic.urdf"),
                     ee="panda_link8", locked={"panda_finger_joint1": 0.02})
    assert hand.nq == 7
    assert hand.locked["panda_finger_joint1"] == 0.02
    assert "panda_finger_joint2" in hand.locked  # the mimic finger follows its master
