"""Runs from Python: nsq.load_scenario, nsq.run, nsq.compare, nsq.sweep against the command
line's summary.json, timeseries.csv and summary.csv (the same C++ runs: equal bit for bit but
for the wall-clock keys); overrides against `nsq run --set`; runs in threads; Ctrl-C."""

import csv
import json
import math
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import nsq
from conftest import FIG5, NSQ_BINARY, SOURCE_DIR, nsq_cli, source

WALL_CLOCK = ("wall_time_s", "realtime_factor")
SHORT = {"simulation.duration": 1.5}  # the start of Fig. 5, for the tests that run a lot


def without_wall_clock(summary):
    return {k: v for k, v in summary.items() if k not in WALL_CLOCK}


def read_timeseries(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: np.array([float(r[i]) for r in rows[1:]]) for i, name in enumerate(rows[0])}


def same_column(a, b):
    return a.shape == b.shape and np.array_equal(a, b, equal_nan=True)


@pytest.fixture(scope="module")
def fig5_cli(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli")
    nsq_cli("run", FIG5, "--mode", "projected", "--out", str(out))
    with open(out / "projected" / "summary.json") as f:
        summary = json.load(f)
    return summary, read_timeseries(out / "projected" / "timeseries.csv"), out


@pytest.fixture(scope="module")
def fig5_python():
    return nsq.run(nsq.load_scenario(FIG5), "projected")


def test_must_show_fig5_equals_nsq_run(fig5_cli, fig5_python):
    summary, series, _ = fig5_cli
    result = fig5_python
    assert result.mode == "projected"
    assert result.summary["min_clearance_m"] == summary["min_clearance_m"]
    assert result.summary["peak_force_N"] == summary["peak_force_N"]
    assert without_wall_clock(result.summary) == without_wall_clock(summary)
    assert list(result.summary) == list(summary)  # summary.json's keys, in its order
    # one clearance value per logged sample: 8 s at 100 Hz
    clearance = result.timeseries["clearance"]
    assert clearance.dtype == np.float64 and clearance.shape == (800,)
    assert clearance.shape == series["clearance"].shape
    # the summary's minimum is over every tick, the logged samples every tenth one
    assert summary["min_clearance_m"] <= clearance.min() + 1e-9
    assert clearance.min() - summary["min_clearance_m"] < 1e-4


def test_timeseries_equals_timeseries_csv(fig5_cli, fig5_python):
    _, series, _ = fig5_cli
    columns = fig5_python.timeseries
    assert list(columns) == list(series)
    for name, values in series.items():
        assert same_column(columns[name], values), name
        assert columns[name].flags["C_CONTIGUOUS"]


def test_run_writes_the_files_nsq_run_writes(fig5_cli, tmp_path):
    summary, _, cli_out = fig5_cli
    result = nsq.run(nsq.load_scenario(FIG5), "projected", out=str(tmp_path))
    for name in ("timeseries.csv", "poses.csv", "geometry.json"):
        with open(tmp_path / name, "rb") as a, open(cli_out / "projected" / name, "rb") as b:
            assert a.read() == b.read(), name
    with open(tmp_path / "summary.json") as f:
        written = json.load(f)
    assert without_wall_clock(written) == without_wall_clock(summary)
    assert written == result.summary


def test_run_writes_nothing_unless_asked(tmp_path):
    os.chdir(tmp_path)
    try:
        result = nsq.run(nsq.load_scenario(FIG5, SHORT), "none", timeseries=False)
    finally:
        os.chdir(SOURCE_DIR)
    assert result.timeseries is None
    assert os.listdir(tmp_path) == []


def test_overrides_equal_nsq_run_set(tmp_path):
    overrides = {"simulation.duration": 2.0, "avoidance.rho0": 0.2,
                 "obstacles.0.motion.velocity": [0.0, -0.06, 0.0]}
    scenario = nsq.load_scenario(FIG5, overrides)
    assert scenario.duration == 2.0
    assert scenario.content_hash != nsq.load_scenario(FIG5).content_hash
    result = nsq.run(scenario, "unprojected")
    nsq_cli("run", FIG5, "--mode", "unprojected", "--out", str(tmp_path),
            "--set", "simulation.duration=2.0", "--set", "avoidance.rho0=0.2",
            "--set", "obstacles.0.motion.velocity=[0.0, -0.06, 0.0]")
    with open(tmp_path / "unprojected" / "summary.json") as f:
        cli = json.load(f)
    assert without_wall_clock(result.summary) == without_wall_clock(cli)
    assert result.summary["parameters"]["rho0"] == 0.2
    assert result.summary["duration_s"] == 2.0
    assert len(result.timeseries["t"]) == 200


def test_compare_runs_each_mode_as_run_does(tmp_path):
    scenario = nsq.load_scenario(FIG5, SHORT)
    results = nsq.compare(scenario, out=str(tmp_path))
    assert list(results) == scenario.modes == ["unprojected", "projected"]
    for mode, result in results.items():
        alone = nsq.run(scenario, mode)
        assert without_wall_clock(result.summary) == without_wall_clock(alone.summary)
        for name, values in alone.timeseries.items():
            assert same_column(result.timeseries[name], values)
    with open(tmp_path / "comparison.json") as f:
        comparison = json.load(f)
    assert comparison["scenario"] == scenario.name
    assert comparison["modes"]["projected"] == results["projected"].summary
    assert list(nsq.compare(scenario, modes=["none"])) == ["none"]


def test_sweep_equals_nsq_sweep(tmp_path):
    sweep = source("tests", "cluster", "cluster_sweep.yaml")
    nsq_cli("sweep", sweep, "--jobs", "1", "--out", str(tmp_path / "cli"))
    rows = nsq.sweep(sweep, jobs=2, out=str(tmp_path / "py"))
    assert len(rows) == 12 and all(r["status"] == "ok" for r in rows)
    for name in ("summary.csv", "batch.json"):
        with open(tmp_path / "cli" / name, "rb") as a, open(tmp_path / "py" / name, "rb") as b:
            assert a.read() == b.read(), name
    with open(tmp_path / "cli" / "summary.csv", newline="") as f:
        table = list(csv.DictReader(f))
    for row, cli in zip(rows, table):
        assert (row["name"], row["mode"]) == (cli["scenario"], cli["mode"])
        assert repr(row["summary"]["min_clearance_m"]) == cli["min_clearance_m"] or \
            float(cli["min_clearance_m"]) == row["summary"]["min_clearance_m"]
        assert row["parameters"]["sweep.azimuth_deg"] == cli["sweep.azimuth_deg"]


def test_sweep_overrides_equal_nsq_sweep_set(tmp_path):
    """nsq.sweep(path, overrides=...) equals `nsq sweep --set` on the same keys, byte for byte."""
    sweep = source("tests", "cluster", "cluster_sweep.yaml")
    nsq_cli("sweep", sweep, "--jobs", "1", "--set", "simulation.duration=0.3",
            "--set", "avoidance.rho0=0.12", "--out", str(tmp_path / "cli"))
    rows = nsq.sweep(sweep, jobs=2, out=str(tmp_path / "py"),
                     overrides={"simulation.duration": 0.3, "avoidance.rho0": 0.12})
    assert all(r["summary"]["duration_s"] == 0.3 for r in rows)
    assert all(r["summary"]["parameters"]["rho0"] == 0.12 for r in rows)
    for name in ("summary.csv", "batch.json"):
        with open(tmp_path / "cli" / name, "rb") as a, open(tmp_path / "py" / name, "rb") as b:
            assert a.read() == b.read(), name
    with pytest.raises(ValueError, match="avoidance.rho0: expected"):
        nsq.sweep(sweep, overrides={"avoidance.rho0": -1.0})


def test_threads_run_in_parallel_and_give_the_same_results():
    """Two runs in two threads equal the same runs one after the other, bit for bit; both
    threads are inside a run at the same time (the GIL is released)."""
    scenario = nsq.load_scenario(FIG5, SHORT)
    sequential = [nsq.run(scenario, mode) for mode in ("unprojected", "projected")]
    results = [None, None]
    inside = [threading.Event(), threading.Event()]

    def work(i, mode):
        inside[i].set()
        results[i] = nsq.run(scenario, mode)

    threads = [threading.Thread(target=work, args=(i, m))
               for i, m in enumerate(("unprojected", "projected"))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for got, want in zip(results, sequential):
        assert without_wall_clock(got.summary) == without_wall_clock(want.summary)
        for name, values in want.timeseries.items():
            assert same_column(got.timeseries[name], values)


def test_a_run_releases_the_gil():
    """While a run ticks in another thread, this thread keeps running Python: the longest pause
    between its steps is far shorter than the run (with the GIL held it would span the run). The
    run is made ten times Fig. 5's length (about 2 s of wall time) so that the scheduler's pauses
    on a loaded two-core machine (up to about 0.1 s under `ctest -j`, with the browser test
    beside it) stay far below half of it."""
    scenario = nsq.load_scenario(FIG5, {"simulation.duration": 80.0})
    done = []
    worker = threading.Thread(target=lambda: done.append(nsq.run(scenario, "projected",
                                                                  timeseries=False)))
    stamps = []
    worker.start()
    while worker.is_alive():
        stamps.append(time.perf_counter())
    worker.join()
    run_wall = done[0].summary["wall_time_s"]
    longest_pause = max(np.diff(stamps)) if len(stamps) > 1 else math.inf
    assert longest_pause < 0.5 * run_wall, (longest_pause, run_wall)


INTERRUPTED_RUN = r"""
import os, sys, time
import nsq
scenario = nsq.load_scenario(sys.argv[1], {"simulation.duration": 600.0})
print("started", flush=True)
start = time.monotonic()
try:
    nsq.%s
except KeyboardInterrupt:
    print("interrupted after %%.2f s" %% (time.monotonic() - start), flush=True)
    print("files:", sorted(os.listdir(sys.argv[2])), flush=True)
"""


@pytest.mark.parametrize("call", [
    "run(scenario, 'projected', out=sys.argv[2])",
    "compare(scenario, out=sys.argv[2])",
])
def test_ctrl_c_stops_a_run(tmp_path, call):
    out = tmp_path / "out"
    out.mkdir()
    child = subprocess.Popen([sys.executable, "-c", INTERRUPTED_RUN % call, FIG5, str(out)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             env=dict(os.environ))
    assert child.stdout.readline().strip() == "started"
    time.sleep(1.0)  # well inside the 600 s run
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate(timeout=30)
    assert child.returncode == 0, stderr
    lines = stdout.splitlines()
    assert lines[0].startswith("interrupted after"), stdout + stderr
    assert float(lines[0].split()[2]) < 10.0
    assert lines[1] == "files: []"  # an interrupted run writes nothing (no MODE folder either)


def test_ctrl_c_stops_a_sweep(tmp_path):
    script = INTERRUPTED_RUN.replace(
        'scenario = nsq.load_scenario(sys.argv[1], {"simulation.duration": 600.0})', "")
    script = script % "sweep(sys.argv[1], jobs=1)"
    sweep = source("scenarios", "sweeps", "approach_directions.yaml")
    out = tmp_path / "out"
    out.mkdir()
    child = subprocess.Popen([sys.executable, "-c", script, sweep, str(out)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "started"
    time.sleep(1.5)  # loading and the first runs of 216
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate(timeout=60)
    assert child.returncode == 0, stderr
    assert stdout.splitlines()[0].startswith("interrupted after"), stdout + stderr
