#!/usr/bin/env bash
# Installs the Debian packages drillkit builds with (only those missing), then configures
# and builds drillkit in build/ (Release). Idempotent; non-interactive; needs root (or sudo)
# only when something is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libsndfile1-dev libfftw3-dev
  libgtest-dev libgmock-dev libcli11-dev nlohmann-json3-dev libpugixml-dev
  gnuplot-nox
  python3-numpy python3-scipy
  pybind11-dev python3-dev python3-pandas python3-pytest python3-matplotlib
  chromium
  clang libclang-rt-14-dev
  slurm-wlm munge
  libsqlite3-dev sqlite3
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -q
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)"
