#!/usr/bin/python3
"""How fast a link could leave its obstacle along the normal, against how fast the obstacle closes.

For a run folder written with a time series (`nsq run ... --out DIR`: timeseries.csv and
poses.csv), at each logged sample of the control pair (the pair the controller answered most,
poses.csv's control_point and obstacle_point) before contact: the normal n from the obstacle's
witness point to the link's, the obstacle's speed along it (n · v_obs, from its logged poses; >
0 closing) and the fastest the link's witness point can move along n with every joint within
`fraction` of its velocity limit, Σ_j |nᵀ J_j| · fraction · q̇_max,j (J the point's
translational Jacobian at the logged q). Where that capacity stays below the closing speed no
motion of the link along its normal within those limits keeps the gap: only a motion that turns
the normal (sideways) can (README, "The yield within the joint bounds").

  PYTHONPATH=build/app/python /usr/bin/python3 app/python/examples/separation_capacity.py \\
      RUN_DIR [--urdf assets/panda/panda.urdf] [--fraction 0.9] [--from T] [--every 10]
"""

import argparse
import csv
import os
import sys

import numpy as np

import nsq

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", "..", ".."))


def separation_capacity(model, q, link, point, normal, fraction=0.9):
    """m/s: the largest speed of `point` (in `link`'s frame, m) along the unit `normal` with
    every joint within `fraction` of its velocity limit, Σ_j |nᵀ J_j| fraction q̇_max,j."""
    jacobian = np.asarray(model.point_jacobian(q, link, point))
    speeds = fraction * np.asarray(model.velocity_limits)
    return float(np.abs(np.asarray(normal) @ jacobian) @ speeds)


def _rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def approach(run_dir, model, fraction=0.9, start=None):
    """Per logged sample of the control pair from `start` (s; default: the first sample with a
    control pair whose activation is above 0, else the first with a control pair) to the first
    sample in contact or at a non-positive distance: dicts with t, link, distance (m), closing
    (m/s, the obstacle's speed along the normal) and capacity (m/s)."""
    series = _rows(os.path.join(run_dir, "timeseries.csv"))
    poses = _rows(os.path.join(run_dir, "poses.csv"))
    if len(series) != len(poses):
        raise ValueError("%s: timeseries.csv and poses.csv have %d and %d samples"
                         % (run_dir, len(series), len(poses)))
    obstacles = []  # in the scenario's order, as control_obstacle counts them
    for column in poses[0]:
        if column.startswith("obstacle.") and column.endswith(".x"):
            obstacles.append(column[len("obstacle."):-len(".x")])
    n_joints = model.nq
    if start is None:
        active = [float(r["t"]) for r in series
                  if float(r.get("activation", 0) or 0) > 0 and int(r["control_link"]) >= 0]
        paired = [float(r["t"]) for r in series if int(r["control_link"]) >= 0]
        start = active[0] if active else (paired[0] if paired else float("inf"))
    out = []
    for i in range(1, len(series)):
        row, pose, last = series[i], poses[i], poses[i - 1]
        t = float(row["t"])
        if t < start - 1e-9 or int(pose["control_link"]) < 0:
            continue
        if int(row["contacts"]) > 0:
            break
        link_point = np.array([float(pose["control_point." + a]) for a in "xyz"])
        obstacle_point = np.array([float(pose["obstacle_point." + a]) for a in "xyz"])
        gap = link_point - obstacle_point
        distance = float(np.linalg.norm(gap))
        if not distance > 0.0:
            break
        normal = gap / distance
        name = obstacles[int(pose["control_obstacle"])]
        column = "obstacle." + name + "."
        moved = np.array([float(pose[column + a]) - float(last[column + a]) for a in "xyz"])
        closing = float(normal @ moved) / (t - float(last["t"]))
        q = np.array([float(row["q%d" % (j + 1)]) for j in range(n_joints)])
        link = model.link_names[int(pose["control_link"])]
        frame = np.asarray(model.fk(q, link))
        point = frame[:3, :3].T @ (link_point - frame[:3, 3])
        out.append({"t": t, "link": link, "distance": distance, "closing": closing,
                    "capacity": separation_capacity(model, q, link, point, normal, fraction)})
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir", help="a run's folder (timeseries.csv, poses.csv)")
    parser.add_argument("--urdf", default=os.path.join(REPO, "assets", "panda", "panda.urdf"))
    parser.add_argument("--fraction", type=float, default=0.9,
                        help="share of the velocity limits (the controller keeps 0.9)")
    parser.add_argument("--from", dest="start", type=float, default=None,
                        help="s; default: the first activated sample")
    parser.add_argument("--every", type=int, default=10, help="print every Nth sample")
    args = parser.parse_args()
    if not 0.0 < args.fraction <= 1.0:
        parser.error("--fraction: expected a share in (0, 1], got %g" % args.fraction)
    if args.every < 1:
        parser.error("--every: expected a positive count, got %d" % args.every)
    try:
        rows = approach(args.run_dir, nsq.Model(args.urdf), args.fraction, args.start)
    except (OSError, KeyError, ValueError) as error:
        print("separation_capacity.py: %s" % error, file=sys.stderr)
        return 1
    if not rows:
        print("separation_capacity.py: %s: no control pair before contact" % args.run_dir,
              file=sys.stderr)
        return 1
    print("t [s]  link         distance [mm]  closing [m/s]  capacity [m/s]")
    for k, r in enumerate(rows):
        if k % args.every == 0 or k == len(rows) - 1:
            print("%5.2f  %-12s %13.1f  %13.3f  %14.3f" % (r["t"], r["link"], 1000 * r["distance"],
                                                         r["closing"], r["capacity"]))
    faster = sum(r["capacity"] > r["closing"] for r in rows)
    print("%d samples: capacity %.3f-%.3f m/s, closing %.3f-%.3f m/s, capacity above closing in %d"
          % (len(rows), min(r["capacity"] for r in rows), max(r["capacity"] for r in rows),
             min(r["closing"] for r in rows), max(r["closing"] for r in rows), faster))
    return 0


if __name__ == "__main__":
    sys.exit(main())
