#!/usr/bin/env bash
# Installs every Debian 12 package beeview needs to build, test and run.
# Idempotent: when everything is already installed it does nothing (no apt call).
# --fuzz also installs clang and libFuzzer (scripts/fuzz.sh).
# Works as root or through sudo. Uses only Debian's archive.
set -euo pipefail

PACKAGES=(
  # toolchain (a minimal Debian has none of it)
  build-essential cmake ninja-build pkg-config ca-certificates
  # libraries (see docs/ or the toolchain notes for the find_package names)
  libeigen3-dev libceres-dev libgeographiclib-dev geographiclib-tools libembree-dev
  libopenimageio-dev openimageio-tools python3-imath libpng-dev libjpeg62-turbo-dev
  libcli11-dev libgtest-dev libgmock-dev libtbb-dev libtinyobjloader-dev libtinygltf-dev libassimp-dev libbenchmark-dev
  nlohmann-json3-dev
  # field sites: GeoTIFF DEMs and orthophotos in any CRS (GDAL/PROJ)
  libgdal-dev
  pybind11-dev python3-dev python3-numpy python3-matplotlib
  ffmpeg libavcodec-dev libavformat-dev libswscale-dev
  # seasons: the local Slurm cluster of the tests (tests/slurm), Dask (docs/seasons.md)
  slurmctld slurmd slurm-client munge procps python3-distributed python3-dask
)

if [ "${1:-}" = "--fuzz" ]; then
  PACKAGES+=(clang-14 libfuzzer-14-dev libclang-rt-14-dev)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
  SUDO=()
elif command -v sudo >/dev/null 2>&1; then
  SUDO=(sudo)
else
  echo "install-deps: need root or sudo to install: ${missing[*]}" >&2
  exit 1
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get -o DPkg::Lock::Timeout=600 update
"${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=600 install -y --no-install-recommends "${missing[@]}"
