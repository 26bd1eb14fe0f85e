#!/usr/bin/env bash
# Installs the build tree at $1 into a temporary prefix, builds the consumer project against
# it with find_package(drillkit), and runs it on the sample model: it must print 0.4889. The
# manual page and the bash completion must be installed too.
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
# The manual page and the bash completion, generated from the binary's own commands.
grep -q '^\.SH EXIT STATUS' "$work/prefix/share/man/man1/drillkit.1"
grep -q 'complete -o filenames -F _drillkit drillkit' \
  "$work/prefix/share/bash-completion/completions/drillkit"
printed=$("$work/build/consumer" "$source_dir/samples/models/delta-mine-1990.json")
[ "$printed" = "0.4889" ] || { echo "consumer printed '$printed', expected 0.4889" >&2; exit 1; }
echo "install: find_package(drillkit) consumer built and read the model"
