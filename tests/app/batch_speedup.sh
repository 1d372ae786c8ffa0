#!/bin/sh
# Measures how much faster `nsq batch` finishes the scripted approaches with 2 jobs than with
# 1 (the issue asks for at least 1.7x on a 2-core machine). Not part of ctest: the measurement
# needs an otherwise idle machine. Usage: tests/app/batch_speedup.sh [NSQ [REPEATS]]
# (default build/app/nsq, 3 repeats); prints each pair of timings with its ratio, then the
# speed-up of the best times and the median of the pairs' ratios.
set -eu
here=$(cd "$(dirname "$0")/../.." && pwd)
nsq=${1:-$here/build/app/nsq}
repeats=${2:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

seconds() {  # seconds JOBS: wall time of one batch run with JOBS workers
  start=$(date +%s.%N)
  "$nsq" batch "$here"/scenarios/approaches/*.yaml --jobs "$1" --out "$out/j$1" >/dev/null
  end=$(date +%s.%N)
  echo "$start $end" | awk '{printf "%.3f", $2 - $1}'
}

best1=; best2=; ratios=
i=1
while [ "$i" -le "$repeats" ]; do
  t1=$(seconds 1); t2=$(seconds 2)
  ratio=$(echo "$t1 $t2" | awk '{printf "%.2f", $1 / $2}')
  echo "run $i: 1 job ${t1} s, 2 jobs ${t2} s, ratio ${ratio}"
  best1=$(echo "${best1:-$t1} $t1" | awk '{print ($2 < $1) ? $2 : $1}')
  best2=$(echo "${best2:-$t2} $t2" | awk '{print ($2 < $1) ? $2 : $1}')
  ratios="$ratios $ratio"
  i=$((i + 1))
done
cmp -s "$out/j1/summary.csv" "$out/j2/summary.csv" || { echo "summary.csv differs between 1 and 2 jobs"; exit 1; }
median=$(echo $ratios | tr ' ' '\n' | sort -n | awk '{r[NR] = $1} END {print (NR % 2) ? r[(NR + 1) / 2] : (r[NR / 2] + r[NR / 2 + 1]) / 2}')
echo "$best1 $best2 $median" |
  awk '{printf "best: 1 job %.3f s, 2 jobs %.3f s, speed-up %.2fx; median of the ratios %.2fx\n", $1, $2, $1 / $2, $3}'
