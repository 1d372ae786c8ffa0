#!/bin/sh
# Writes the Fig. 5 scenario (scenarios/paper/fig5_approach_link4.yaml) with COUNT obstacles in
# all: its sphere and COUNT - 1 static ones 1.2-1.8 m from the base, far beyond rho_0 = 0.15 m
# and out of the arm's reach (README "Performance": a run's cost against far obstacles).
#   tests/bench/far_obstacles.sh COUNT OUT.yaml && nsq run OUT.yaml --mode projected
# The far obstacles cycle through the box, rock and sphere meshes; obstacle i sits at radius
# 1.2 + 0.1 (i mod 7) m, azimuth i times the golden angle (2.39996 rad), height 0.1 (i mod 9) m.
set -eu
if [ $# -ne 2 ]; then
  echo "usage: $0 COUNT OUT.yaml (COUNT >= 1 obstacles in all)" >&2
  exit 2
fi
count=$1
out=$2
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
case $count in
  '' | *[!0-9]*) echo "$0: COUNT must be a whole number >= 1, got '$count'" >&2; exit 2 ;;
esac
if [ "$count" -lt 1 ]; then
  echo "$0: COUNT must be >= 1, got $count" >&2
  exit 2
fi
sed -e "s#\.\./\.\./assets#$source_dir/assets#g" \
  -e "s#^name: fig5_approach_link4#name: fig5_far_obstacles_$count#" \
  "$source_dir/scenarios/paper/fig5_approach_link4.yaml" > "$out"
awk -v count="$count" -v assets="$source_dir/assets/obstacles" 'BEGIN {
  split("box rock sphere", meshes, " ");
  for (i = 1; i < count; ++i) {
    r = 1.2 + 0.1 * (i % 7);
    a = 2.39996 * i;
    printf "  - name: far_%d\n", i;
    printf "    mesh: %s/%s.obj\n", assets, meshes[1 + i % 3];
    printf "    pose: {position: [%.4f, %.4f, %.4f]}\n", r * cos(a), r * sin(a), 0.1 * (i % 9);
  }
}' >> "$out"
