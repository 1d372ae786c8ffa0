"""Shared fixtures of the Python module's tests (tests/python, ctest label `python`).

ctest runs them with Debian's /usr/bin/python3, PYTHONPATH at the module in the build tree,
NSQ_BINARY the nsq command line built beside it and NSQ_SOURCE_DIR the repository.
"""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

SOURCE_DIR = os.environ.get("NSQ_SOURCE_DIR",
                            os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..")))
NSQ_BINARY = os.environ.get("NSQ_BINARY", os.path.join(SOURCE_DIR, "build", "app", "nsq"))
PANDA_URDF = os.path.join(SOURCE_DIR, "assets", "panda", "panda.urdf")
FIG5 = os.path.join(SOURCE_DIR, "scenarios", "paper", "fig5_approach_link4.yaml")
READY = [0.0, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4]

# The project's independent KDL model of a URDF (tests/crosscheck/kdl_crosscheck.py).
sys.path.insert(0, os.path.join(SOURCE_DIR, "tests", "crosscheck"))


def source(*parts):
    return os.path.join(SOURCE_DIR, *parts)


def nsq_cli(*args, check=True):
    """Runs the nsq command line; returns the CompletedProcess (text)."""
    result = subprocess.run([NSQ_BINARY, *args], capture_output=True, text=True, cwd=SOURCE_DIR)
    if check and result.returncode != 0:
        raise AssertionError("nsq %s failed (%d): %s" % (" ".join(args), result.returncode,
                                                         result.stderr))
    return result


def cli_error(*args):
    """The message `nsq ARGS` prints on stderr, without its "nsq: " prefix, and its status."""
    result = nsq_cli(*args, check=False)
    assert result.returncode != 0, "nsq %s should have failed" % " ".join(args)
    # the error is the last line; notes about the files read may come before it
    message = result.stderr.strip().splitlines()[-1]
    assert message.startswith("nsq: "), result.stderr
    return message[len("nsq: "):], result.returncode


def inspect_json(*args):
    return json.loads(nsq_cli("inspect", *args, "--json").stdout)


def q_text(q):
    """q as `--q` takes it: shortest round-trip decimal, so both sides read the same doubles."""
    return ",".join(repr(float(x)) for x in q)


def random_configurations(model, count, seed):
    rng = np.random.default_rng(seed)
    lower, upper = model.lower_limits, model.upper_limits
    return [lower + (upper - lower) * rng.random(model.nq) for _ in range(count)]


@pytest.fixture(scope="session")
def panda():
    import nsq
    return nsq.Model(PANDA_URDF)


def assert_float_array(array, shape):
    """The module's array convention: float64, C-contiguous, the documented shape."""
    assert isinstance(array, np.ndarray)
    assert array.dtype == np.float64
    assert array.flags["C_CONTIGUOUS"]
    assert array.shape == shape
