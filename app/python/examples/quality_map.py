#!/usr/bin/python3
"""A map of the null-space quality Q at link 4's origin over a grid of two joint angles.

The Panda holds its flange's 6-D pose (the primary task); at each cell the two joints take
the grid's values, the others stay at the ready pose, and nsq.null_space_quality gives Q
(eq. 12) under the kinematic projector. matplotlib draws the map to a PNG, the ready pose
marked (Q = 0.157584 there, PANDA.md §6).

  PYTHONPATH=build/app/python /usr/bin/python3 app/python/examples/quality_map.py \\
      [--joints 2,3] [--steps 81] [--kind kinematic] [--out quality_map_link4.png]
"""

import argparse
import os

import numpy as np

import nsq

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
READY = np.array([0.0, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4])


def quality_grid(model, q, joints, steps, kind="kinematic", link="panda_link4"):
    """Q over joints (a, b) (0-based), each over its limits in `steps` values, the others at
    q: the two axes' values (rad) and Q, shape (steps, steps), rows along b, columns along a."""
    a, b = joints
    values_a = np.linspace(model.lower_limits[a], model.upper_limits[a], steps)
    values_b = np.linspace(model.lower_limits[b], model.upper_limits[b], steps)
    grid = np.empty((steps, steps))
    cell = np.array(q, dtype=float)
    for j, qb in enumerate(values_b):
        for i, qa in enumerate(values_a):
            cell[a], cell[b] = qa, qb
            grid[j, i] = nsq.null_space_quality(model, cell, link, kind=kind).quality
    return values_a, values_b, grid


def draw(values_a, values_b, grid, joints, q, ready_quality, out, kind):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a, b = joints
    fig, ax = plt.subplots(figsize=(5.6, 4.4), dpi=100)
    mesh = ax.pcolormesh(values_a, values_b, grid, shading="auto", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label="Q at link 4's origin [m/rad]")
    ax.plot(q[a], q[b], marker="+", color="white", markersize=14, mew=2,
            label="ready pose (Q = %.6f)" % ready_quality)
    ax.set_xlabel("q%d [rad]" % (a + 1))
    ax.set_ylabel("q%d [rad]" % (b + 1))
    ax.set_title("Null-space quality, Panda, flange held (%s projector)" % kind, fontsize=10)
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--joints", default="2,3", help="two joints, 1-based (default 2,3)")
    parser.add_argument("--steps", type=int, default=81, help="values per joint (default 81)")
    parser.add_argument("--kind", default="kinematic", help="kinematic, dynamic")
    parser.add_argument("--out", default=os.path.join(HERE, "quality_map_link4.png"))
    args = parser.parse_args()
    joints = tuple(int(j) - 1 for j in args.joints.split(","))
    model = nsq.Model(os.path.join(REPO, "assets", "panda", "panda.urdf"))
    values_a, values_b, grid = quality_grid(model, READY, joints, args.steps, args.kind)
    ready = nsq.null_space_quality(model, READY, "panda_link4", kind=args.kind).quality
    draw(values_a, values_b, grid, joints, READY, ready, args.out, args.kind)
    print("Q over q%d x q%d (%d x %d cells): min %.6f, max %.6f; wrote %s"
          % (joints[0] + 1, joints[1] + 1, args.steps, args.steps, grid.min(), grid.max(),
             args.out))


if __name__ == "__main__":
    main()
