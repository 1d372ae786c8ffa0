"""Every error path raises a Python exception carrying the command line's message:
FileNotFoundError for a file that is not there, ValueError for a bad file or argument."""

import glob
import os

import numpy as np
import pytest

import nsq
from conftest import FIG5, PANDA_URDF, READY, cli_error, q_text, source

BAD_SCENARIOS = sorted(glob.glob(source("tests", "data", "scenarios", "bad", "*.yaml")))
BAD_URDFS = sorted(glob.glob(source("tests", "data", "urdf", "bad", "*.urdf")))


def test_missing_scenario_is_file_not_found_with_the_cli_message():
    path = source("scenarios", "no_such_file.yaml")
    message, status = cli_error("validate", path)
    with pytest.raises(FileNotFoundError) as error:
        nsq.load_scenario(path)
    assert str(error.value) == message


@pytest.mark.parametrize("path", BAD_SCENARIOS, ids=os.path.basename)
def test_bad_scenario_is_value_error_with_the_cli_message(path):
    message, status = cli_error("validate", path)
    assert status in (1, 2)
    with pytest.raises(ValueError) as error:
        nsq.load_scenario(path)
    assert str(error.value) == message


def test_missing_urdf_is_file_not_found_with_the_cli_message():
    path = source("assets", "no_such_robot.urdf")
    message, _ = cli_error("inspect", path, "--q", q_text(READY))
    with pytest.raises(FileNotFoundError) as error:
        nsq.Model(path)
    assert str(error.value) == message


# `nsq inspect` refuses an arm without redundancy; a Model is any robot (its quality has k = 0).
NO_REDUNDANCY = source("tests", "data", "urdf", "bad", "no_redundancy.urdf")


@pytest.mark.parametrize("path", [p for p in BAD_URDFS if p != NO_REDUNDANCY],
                         ids=os.path.basename)
def test_bad_urdf_raises_with_the_cli_message(path):
    message, _ = cli_error("inspect", path, "--q", q_text(READY))
    with pytest.raises(ValueError) as error:
        nsq.Model(path)
    assert str(error.value) == message


def test_an_arm_without_redundancy_loads_with_no_null_space():
    model = nsq.Model(NO_REDUNDANCY)
    assert model.nq <= 6
    assert nsq.projector(model, np.zeros(model.nq)).null_dimension == model.nq - \
        nsq.projector(model, np.zeros(model.nq)).task_rank


def test_missing_mesh_is_file_not_found_with_the_cli_message(panda):
    mesh = source("assets", "obstacles", "no_such_mesh.obj")
    message, _ = cli_error("inspect", PANDA_URDF, "--q", q_text(READY), "--obstacle", mesh,
                           "--obstacle-pose", "0,0,0")
    with pytest.raises(FileNotFoundError) as error:
        nsq.Scene(panda, [mesh])
    assert str(error.value) == message


def test_bad_arguments_are_value_errors(panda):
    q = np.array(READY)
    cases = [
        (lambda: panda.fk(q[:6]), "q: expected shape (7,)"),
        (lambda: panda.fk(np.zeros((7, 1))), "got (7, 1)"),
        (lambda: panda.fk([0, 0, 0, np.nan, 0, 0, 0]), "entry 3 is not a finite number"),
        (lambda: panda.fk("seven"), "q: expected"),
        (lambda: panda.fk(q, "no_link"), "frame: no link named 'no_link'"),
        (lambda: panda.point_jacobian(q, "panda_link4", [0, 0]), "point: expected shape (3,)"),
        (lambda: panda.coriolis(q, q[:3]), "v: expected shape (7,)"),
        (lambda: panda.gravity(q, [0, 0]), "gravity: expected shape (3,)"),
        (lambda: nsq.projector(panda, q, "other"), "kind: expected 'kinematic', 'dynamic'"),
        (lambda: nsq.projector(panda, q, "stiffness"), "expected the joint stiffness"),
        (lambda: nsq.projector(panda, q, "stiffness", stiffness=[1.0] * 6), "stiffness"),
        (lambda: nsq.projector(panda, q, "stiffness", stiffness=-np.eye(7)), "stiffness"),
        (lambda: nsq.projector(panda, q, "kinematic", stiffness=[1.0] * 7), "only used with"),
        (lambda: nsq.null_space_quality(panda, q, "no_link"), "link: no link named"),
        (lambda: nsq.null_space_quality(panda, q, "panda_link4", ee="no_link"), "ee: no link"),
        (lambda: nsq.projected_force(nsq.null_space_quality(panda, q, "panda_link4"), [1, 2]),
         "force: expected shape (3,)"),
        (lambda: nsq.repulsive_force(0.1, [0, 0, 1], rho0=0.001), "rho_min"),
        (lambda: nsq.Scene(panda, [source("assets", "obstacles", "sphere.obj")]).distances(q, []),
         "poses: expected one pose per obstacle"),
        (lambda: nsq.Scene(panda, [source("assets", "obstacles", "sphere.obj")]).distances(
            q, [[1, 2]]), "poses[0]: expected shape (4, 4)"),
        (lambda: nsq.Scene(panda, [source("assets", "obstacles", "sphere.obj")], scales=[0.0]),
         "scales[0]: must be > 0"),
        (lambda: nsq.Model(PANDA_URDF, ee="no_link"), "no_link"),
        (lambda: nsq.Model(PANDA_URDF, locked={"panda_joint1": 0.0}), "panda_joint1"),
    ]
    for call, expected in cases:
        with pytest.raises(ValueError) as error:
            call()
        assert expected in str(error.value), (expected, str(error.value))


def test_bad_run_arguments_and_overrides_are_value_errors():
    scenario = nsq.load_scenario(FIG5, {"simulation.duration": 0.1})
    with pytest.raises(ValueError, match="mode: 'sideways' is not a mode"):
        nsq.run(scenario, "sideways")
    with pytest.raises(ValueError, match="modes: 'none' is given twice"):
        nsq.compare(scenario, modes=["none", "none"])
    with pytest.raises(ValueError, match="jobs: expected at least 1"):
        nsq.sweep(source("tests", "cluster", "cluster_sweep.yaml"), jobs=0)
    with pytest.raises(FileNotFoundError, match="no such sweep file"):
        nsq.sweep(source("no_such_sweep.yaml"))
    # an overridden value is checked as the file's own would be, with the CLI's message
    message, _ = cli_error("validate", FIG5, "--set", "simulation.dt=0")
    with pytest.raises(ValueError) as error:
        nsq.load_scenario(FIG5, {"simulation.dt": 0})
    assert str(error.value) == message and "simulation.dt" in message
    for overrides, expected in [
        ({"simulation.durations": 1.0}, "unknown key"),
        ({"obstacles.5.scale": 1.0}, "override 'obstacles.5.scale': '5' is not an index"),
        ({"name.first": "x"}, "descends into a value that is not a mapping"),
        ({"simulation..dt": 0.001}, "empty part"),
    ]:
        with pytest.raises(ValueError) as error:
            nsq.load_scenario(FIG5, overrides)
        assert expected in str(error.value), (expected, str(error.value))
        message, _ = cli_error("validate", FIG5, "--set",
                               "%s=%s" % (next(iter(overrides)), next(iter(overrides.values()))))
        assert str(error.value) == message
