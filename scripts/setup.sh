#!/usr/bin/env bash
# Installs what rolldem needs on Debian 12 and provides Kokkos (Serial + OpenMP)
# built from Debian's trilinos *source* package into .cache/kokkos (reused when present).
# Why from source: Debian's binary libtrilinos-kokkos-dev is Serial-only and its CMake
# package config points at a non-existent include path.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cache="$here/.cache"
prefix="$cache/kokkos"

pkgs=(build-essential cmake ninja-build pkg-config dpkg-dev xz-utils
      libeigen3-dev libosmesa6-dev libpng-dev libgtest-dev libgmock-dev
      libtomlplusplus-dev libcli11-dev libfmt-dev libbenchmark-dev
      libfreetype-dev fonts-dejavu-core gnuplot-nox libopenmpi-dev openmpi-bin)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "[setup] installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if [ -f "$prefix/.complete" ]; then
  echo "[setup] Kokkos found in $prefix"
  exit 0
fi

# A deb-src list derived from the machine's own sources (same URIs, suites, keys).
src_list=/etc/apt/sources.list.d/rolldem-src.sources
if ! grep -qs '^Types:.*deb-src' /etc/apt/sources.list.d/*.sources /etc/apt/sources.list 2>/dev/null; then
  sed -e 's/^Types:.*/Types: deb-src/' /etc/apt/sources.list.d/debian.sources > "$src_list"
  apt-get update -qq
fi

work="$cache/trilinos-src"
mkdir -p "$work"
cd "$work"
if ! ls trilinos_*.orig*.tar.* >/dev/null 2>&1; then
  echo "[setup] downloading the trilinos source package"
  apt-get source --download-only -qq trilinos
fi
orig=$(ls trilinos_*.orig*.tar.* | head -n1)
if [ ! -d kokkos-src ]; then
  echo "[setup] extracting packages/kokkos from $orig"
  rm -rf extract && mkdir extract
  tar -xf "$orig" -C extract --wildcards '*/packages/kokkos/*'
  mv extract/*/packages/kokkos kokkos-src
  rm -rf extract
fi
echo "[setup] building Kokkos (Serial + OpenMP)"
cmake -S kokkos-src -B kokkos-build -G Ninja \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$prefix" \
  -DCMAKE_POSITION_INDEPENDENT_CODE=ON -DCMAKE_CXX_STANDARD=17 \
  -DKokkos_ENABLE_SERIAL=ON -DKokkos_ENABLE_OPENMP=ON \
  -DKokkos_ENABLE_TESTS=OFF -DKokkos_ENABLE_EXAMPLES=OFF >/dev/null
cmake --build kokkos-build -j"$(nproc)" >/dev/null
cmake --install kokkos-build >/dev/null
touch "$prefix/.complete"
echo "[setup] Kokkos installed in $prefix"
