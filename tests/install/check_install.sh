#!/usr/bin/env bash
# Installs the build tree at $1 into a temporary prefix, builds the consumer project against
# it with find_package(drillkit), and runs it on the sample model: it must print 0.4889.
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
cmake -S "$source_dir/tests/install/consumer" -B "$work/build" \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/build" >/dev/null
test -x "$work/prefix/bin/drillkit"
"$work/prefix/bin/drillkit" --version
printed=$("$work/build/consumer" "$source_dir/samples/models/delta-mine-1990.json")
[ "$printed" = "0.4889" ] || { echo "consumer printed '$printed', expected 0.4889" >&2; exit 1; }
echo "install: find_package(drillkit) consumer built and read the model"
