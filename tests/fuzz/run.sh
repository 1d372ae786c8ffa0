#!/bin/sh
# Runs the fuzz targets one after the other (one job each): `make fuzz` calls it as
#   tests/fuzz/run.sh BUILD_DIR SECONDS TARGET...
# Each target starts from its committed seeds (tests/fuzz/corpus/TARGET/) and the corpus it grew
# before (BUILD_DIR/corpus/TARGET/), with its dictionary, for SECONDS; anything found is written
# to BUILD_DIR/findings/ and makes the script fail.
set -eu
build=$1
seconds=$2
shift 2
fuzz=$build/tests/fuzz
root=$(cd "$(dirname "$0")/../.." && pwd)
export LSAN_OPTIONS="suppressions=$root/tests/lsan.supp"
# ASan's defaults hold 256 MiB of freed memory back (so that every allocation touches fresh
# pages) and fill the first 4 KiB of each allocation; with a 16 MiB quarantine and no fill the
# readers' targets run about twice as fast here. A use after free is still caught while the
# freed block is among the last 16 MiB freed (one input's worth many times over).
export ASAN_OPTIONS="quarantine_size_mb=16:max_malloc_fill_size=0"
# Mutated meshes are prepared once each: no disk cache of their geometry (collision/
# mesh_preparation.hpp), which would otherwise fill the user's cache folder.
export NSQ_CACHE_DIR=off
mkdir -p "$build/findings"
for target in "$@"; do
  case $target in
    scenario_text | sweep) dict=yaml ;;
    *) dict=$target ;;
  esac
  corpus=$build/corpus/$target
  fresh=$build/corpus/$target.new
  rm -rf "$fresh"
  mkdir -p "$corpus" "$fresh"
  cp "$root/tests/fuzz/corpus/$target/"* "$corpus/"
  binary=$fuzz/fuzz_$target
  # assimp's PLY reader leaks on many mutated files (suppressed in tests/lsan.supp: nsq never
  # holds that memory), and libFuzzer's check after each input that frees less than it
  # allocates then scans the whole heap, two thirds of fuzz_mesh's time; for that target the
  # leak check is LSan's at exit instead (the same suppressions), which fails the run on any
  # other leak.
  leaks=1
  [ "$target" = mesh ] && leaks=0
  echo "== $(basename "$binary") for $seconds s"
  "$binary" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 -max_len=65536 \
    -detect_leaks="$leaks" -print_final_stats=1 -dict="$root/tests/fuzz/$dict.dict" \
    -artifact_prefix="$build/findings/$target-" "$fresh" "$corpus"
  find "$fresh" -type f -exec mv {} "$corpus/" \;
  rm -rf "$fresh"
done
