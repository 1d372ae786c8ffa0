#!/bin/sh
# A process whose meshes all come from the disk caches does not load assimp; one that must read
# a mesh file does (collision/assimp_reader.hpp). Run by ctest as
#   tests/app/lazy_assimp.sh NSQ SOURCE_DIR
# with a fresh cache folder: the first `nsq validate` reads the Panda's and the obstacle's
# meshes through the reader module (and fills the caches), the second reads none.
set -eu
nsq=$1
root=$2
scenario=$root/scenarios/paper/fig5_approach_link4.yaml
cache=$(mktemp -d)
trap 'rm -rf "$cache"' EXIT
export NSQ_CACHE_DIR="$cache"
first=$(LD_DEBUG=files "$nsq" validate "$scenario" 2>&1 | grep -c 'file=.*libassimp' || true)
second=$(LD_DEBUG=files "$nsq" validate "$scenario" 2>&1 | grep -c 'file=.*libassimp' || true)
echo "libassimp loaded: $first time(s) with an empty cache, $second time(s) with a warm one"
[ "$first" -gt 0 ] || { echo "FAIL: the reader never loaded assimp"; exit 1; }
[ "$second" -eq 0 ] || { echo "FAIL: assimp was loaded although every mesh was cached"; exit 1; }
