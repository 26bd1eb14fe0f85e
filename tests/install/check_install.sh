#!/usr/bin/env bash
# Installs the build tree at $1 into a temporary prefix, builds the consumer project against
# it with find_package(drillkit), and runs it on the sample model: it must print 0.4889. Then
# the consumer fits the sample logs through the installed library stages, and its model must
# equal the one `drillkit fit` writes from the same logs to the last digit (all but the
# provenance). The manual page and the bash completion must be installed too.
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
logs=("$source_dir"/samples/logs/{actuator-steps,feed-steps-five-rocks,speed-steps-five-rocks}.flac)
strata=$source_dir/samples/strata/synthetic-test-bench.json
base=$source_dir/samples/models/delta-mine-1990.json
"$work/build/consumer" "$base" "$strata" "${logs[@]}" >"$work/library.json"
"$work/prefix/bin/drillkit" fit "${logs[@]}" --strata "$strata" --base "$base" \
  -o "$work/cli.json" >/dev/null
/usr/bin/python3 - "$work/library.json" "$work/cli.json" <<'PY'
import json, sys
library, cli = (json.load(open(path)) for path in sys.argv[1:])
for model in (library, cli):
    model.pop("provenance")
if library != cli:
    sys.exit("the library's model differs from drillkit fit's")
PY
# The Python module, installed under the prefix's dist-packages, imports from there.
site=$(/usr/bin/python3 -c 'import sys; print("lib/python%d.%d/dist-packages" % sys.version_info[:2])')
printed=$(PYTHONPATH="$work/prefix/$site" /usr/bin/python3 -c '
import sys, drillkit
assert drillkit.__file__.startswith(sys.argv[1]), drillkit.__file__
print(drillkit.load_model(sys.argv[2])["rocks"]["sandy_shale"]["penetration_rate"]["x"])' \
  "$work/prefix" "$base")
[ "$printed" = "0.4889" ] || { echo "the installed module printed '$printed'" >&2; exit 1; }
echo "install: find_package(drillkit) consumer built, read the model, and fitted the logs as fit does; the Python module imports from the prefix"
