#!/usr/bin/env bash
# Installs the Debian packages sgf-mc needs to build, test and plot, and only those that are missing.
# Idempotent and quick when nothing is missing (one dpkg-query, no apt-get at all).
# Works as root and, for a normal user, through sudo.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  openmpi-bin libopenmpi-dev
  libeigen3-dev
  libhdf5-openmpi-dev hdf5-tools
  libgsl-dev
  libmetis-dev
  libyaml-cpp-dev
  libcli11-dev
  nlohmann-json3-dev
  libfmt-dev libspdlog-dev
  libgtest-dev libgmock-dev
  libbenchmark-dev
  gnuplot-nox
  python3 python3-h5py python3-numpy
  slurm-wlm munge               # the job-script test runs a single-node Slurm of its own
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

if [[ $(id -u) -eq 0 ]]; then
  sudo=()
elif command -v sudo >/dev/null 2>&1; then
  sudo=(sudo)
else
  echo "install-deps: missing packages (${missing[*]}) and neither root nor sudo is available" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
