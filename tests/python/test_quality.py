"""The paper's quantities: projectors (eq. 3, 17-19), null-space quality (eq. 7-13), the
singularity type, the projected force (eq. 14) and the repulsive field (eq. 16).

Against `nsq inspect --point --json` bit for bit, PANDA.md §6's reference values, and the
properties that define each quantity.
"""

import numpy as np
import pytest

import nsq
from conftest import (PANDA_URDF, READY, assert_float_array, inspect_json, q_text,
                      random_configurations)

STIFFNESS = [600.0, 600.0, 600.0, 600.0, 250.0, 150.0, 50.0]


def test_must_show_quality_at_link4_ready_pose(panda):
    """PANDA.md §6: Q = 0.157584 at the ready pose, link 4's origin, kinematic projector."""
    quality = nsq.null_space_quality(panda, READY, "panda_link4", kind="kinematic")
    assert round(quality.quality, 6) == 0.157584
    assert quality.rank == 1
    assert np.allclose(np.abs(quality.directions), [[0, 1, 0]], atol=1e-9)
    dynamic = nsq.null_space_quality(panda, READY, "panda_link4", kind="dynamic")
    assert round(dynamic.quality, 6) == 0.187340
    assert np.allclose(np.abs(dynamic.directions), [[0, 1, 0]], atol=1e-9)
    offset = nsq.null_space_quality(panda, READY, "panda_link4", point=[0, 0.05, 0])
    assert round(offset.quality, 6) == 0.138008
    assert round(offset.manipulability, 6) == 0.002321


def test_quality_arrays(panda):
    quality = nsq.null_space_quality(panda, READY, "panda_link4")
    assert_float_array(quality.sigma, (1,))
    assert_float_array(quality.axes, (1, 3))
    assert_float_array(quality.directions, (1, 3))
    assert_float_array(quality.null_jacobian_transpose, (7, 3))
    projector = nsq.projector(panda, READY)
    assert_float_array(projector.matrix, (7, 7))
    assert_float_array(projector.joint_basis, (7, 1))
    assert_float_array(projector.torque_basis, (7, 1))
    assert_float_array(projector.task_sigma, (6,))
    report = nsq.singularity(panda, READY, "panda_link4", point=[0, 0.05, 0])
    assert_float_array(report.dot_products, (1, 3))
    force = nsq.projected_force(quality, [1.0, 2.0, 3.0])
    assert_float_array(force.force, (3,))
    assert_float_array(nsq.repulsive_force(0.1, [0, 0, 1]), (3,))


@pytest.mark.parametrize("kind", ["kinematic", "dynamic", "stiffness"])
def test_equals_nsq_inspect_point_bit_for_bit(panda, kind):
    extra = ["--stiffness", ",".join(repr(k) for k in STIFFNESS)] if kind == "stiffness" else []
    stiffness = STIFFNESS if kind == "stiffness" else None
    for q in [np.array(READY)] + random_configurations(panda, 3, seed=21):
        doc = inspect_json(PANDA_URDF, "--q", q_text(q), "--point", "panda_link4", "--offset",
                           "0,0.05,0", "--projector", kind, *extra)
        quality = nsq.null_space_quality(panda, q, "panda_link4", point=[0, 0.05, 0], kind=kind,
                                         stiffness=stiffness)
        assert quality.quality == doc["nsq"]["quality"]
        assert quality.sigma.tolist() == doc["nsq"]["sigma"]
        assert quality.directions.tolist() == doc["nsq"]["directions"]
        assert quality.manipulability == doc["nsq"]["manipulability"]
        assert quality.rank == doc["nsq"]["rank"]
        report = nsq.singularity(panda, q, "panda_link4", point=[0, 0.05, 0], kind=kind,
                                 stiffness=stiffness)
        assert report.type == doc["nsq"]["singularity"]
        assert report.dot_products.tolist() == doc["nsq"]["basis_alignment"]
        assert panda.point_jacobian(q, "panda_link4", [0, 0.05, 0]).tolist() == \
            doc["point"]["jacobian"]


def test_projectors_are_null_space_projectors(panda):
    for q in random_configurations(panda, 10, seed=4):
        j_p = panda.jacobian(q)
        a = panda.mass_matrix(q)
        kinematic = nsq.projector(panda, q, "kinematic").matrix
        dynamic = nsq.projector(panda, q, "dynamic").matrix
        stiffness = nsq.projector(panda, q, "stiffness", stiffness=np.diag(STIFFNESS)).matrix
        for n in (kinematic, dynamic, stiffness):
            assert np.abs(n @ n - n).max() < 1e-10          # idempotent
            assert np.abs(n @ j_p.T).max() < 1e-10          # N_P^T J_P^T = 0
        assert np.abs(kinematic - kinematic.T).max() < 1e-12  # symmetric (eq. 3)
        assert np.abs(j_p @ np.linalg.solve(a, dynamic)).max() < 1e-9     # J A^-1 N^T = 0
        assert np.abs(j_p @ np.linalg.solve(np.diag(STIFFNESS), stiffness)).max() < 1e-9
        # eq. 3 typed in: I - J^T (J^T)^+
        assert np.abs(kinematic - (np.eye(7) - j_p.T @ np.linalg.pinv(j_p.T))).max() < 1e-10


def test_quality_is_the_product_of_the_null_projected_jacobians_singular_values(panda):
    for q in random_configurations(panda, 10, seed=8):
        n = nsq.projector(panda, q, "kinematic").matrix
        j_s = panda.point_jacobian(q, "panda_link4", [0.0, 0.05, 0.0])
        sigma = np.linalg.svd(n @ j_s.T, compute_uv=False)
        quality = nsq.null_space_quality(panda, q, "panda_link4", point=[0, 0.05, 0])
        assert quality.quality == pytest.approx(sigma[0], rel=1e-9)  # k = 1
        assert quality.manipulability == pytest.approx(np.sqrt(np.linalg.det(j_s @ j_s.T)),
                                                       rel=1e-6)
        # the controllable direction is J_S z for z spanning null(J_P) (PANDA.md §6)
        z = nsq.projector(panda, q).joint_basis[:, 0]
        direction = j_s @ z / np.linalg.norm(j_s @ z)
        assert abs(abs(direction @ quality.directions[0]) - 1.0) < 1e-9


def test_singularity_types(panda):
    assert nsq.singularity(panda, READY, "panda_link4", point=[0, 0.05, 0]).type == "none"
    # link 1's origin lies on joint 1's axis: no joint moves it, J_S = 0 (type 1, Q = 0)
    report = nsq.singularity(panda, READY, "panda_link1")
    assert report.type == "type1"
    assert report.secondary_sigma == 0.0 and report.null_sigma == 0.0


def test_projected_force_keeps_the_magnitude_along_the_direction(panda):
    quality = nsq.null_space_quality(panda, READY, "panda_link4")
    v = quality.directions[0]
    desired = np.array([0.3, 2.0, -1.0])
    result = nsq.projected_force(quality, desired)
    assert np.linalg.norm(result.force) == pytest.approx(np.linalg.norm(desired), rel=1e-12)
    assert np.allclose(np.cross(result.force, v), 0, atol=1e-12)
    assert result.force @ desired > 0  # on the side that agrees with the desired force
    assert result.scale == 1.0 and result.directions_used == 1
    # inside the sign band (nearly perpendicular) the force ramps down
    perpendicular = np.cross(v, [0, 0, 1.0]) + 0.01 * v
    ramped = nsq.projected_force(quality, perpendicular, sign_band=0.05)
    assert ramped.scale < 1.0
    assert ramped.alignment == pytest.approx(abs(perpendicular @ v) / np.linalg.norm(perpendicular))


def test_repulsive_field_closed_form():
    mu, rho0, rho_min = 0.002, 0.15, 0.005
    normal = np.array([0.0, 0.6, 0.8])
    for rho in (0.01, 0.05, 0.1, 0.149):
        magnitude = mu * (1 / rho - 1 / rho0) / rho ** 2
        assert nsq.repulsive_magnitude(rho) == pytest.approx(magnitude, rel=1e-12)
        assert np.allclose(nsq.repulsive_force(rho, normal), magnitude * normal, rtol=1e-12)
    assert nsq.repulsive_magnitude(0.15) == 0.0
    assert nsq.repulsive_magnitude(0.3) == 0.0
    floor = mu * (1 / rho_min - 1 / rho0) / rho_min ** 2
    assert nsq.repulsive_magnitude(0.001) == pytest.approx(floor, rel=1e-12)
    assert nsq.repulsive_magnitude(-0.01) == pytest.approx(floor, rel=1e-12)
    assert nsq.repulsive_magnitude(0.05, gain=0.004, rho0=0.2) == \
        pytest.approx(0.004 * (1 / 0.05 - 1 / 0.2) / 0.05 ** 2, rel=1e-12)
