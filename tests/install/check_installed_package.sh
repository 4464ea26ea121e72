#!/usr/bin/env bash
# usage: check_installed_package.sh BUILD_DIR SOURCE_DIR SCRATCH_DIR
set -euo pipefail
build=$1 source=$2 scratch=$3
rm -rf "$scratch"
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
cmake -S "$source/examples" -B "$scratch/examples" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$scratch/prefix" >/dev/null
cmake --build "$scratch/examples" -j 2 >/dev/null
# The example must run from the installed tree alone (hands found under share/).
"$scratch/examples/robot_loop" "$source/examples/scenes/bottle.json"
