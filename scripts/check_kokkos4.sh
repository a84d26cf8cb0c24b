#!/usr/bin/env bash
# rolldem against a current Kokkos 4.x: builds the Kokkos 4.6.01 release source that developers'
# and CI's machines keep beside the repository (../shared/kokkos/, see its README; or the
# tarball named by ROLLDEM_KOKKOS4_SOURCE) with Serial + OpenMP into .cache/kokkos-4.6.01
# (reused when present), builds rolldem against it into build-kokkos4/ and runs the tests not
# labelled slow. Without that source (a user's machine) it says that it skipped the check.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
src=${ROLLDEM_KOKKOS4_SOURCE:-$here/../shared/kokkos/kokkos-4.6.01.tar.xz}
if [ ! -f "$src" ]; then
  echo "[kokkos4] no Kokkos 4.x source at $src: the Kokkos 4.x check is skipped"
  exit 0
fi
if [ -f "$(dirname "$src")/SHA256SUMS" ]; then
  (cd "$(dirname "$src")" && grep -F " $(basename "$src")" SHA256SUMS | sha256sum --quiet -c -)
fi
name=$(basename "$src")
name=${name%.tar.*} # the release's top folder, as its tarball is packed
prefix=$here/.cache/$name
if [ ! -f "$prefix/.complete" ]; then
  echo "[kokkos4] building $name (Serial + OpenMP) into $prefix"
  work=$here/.cache/$name-build
  rm -rf "$work" "$prefix"
  mkdir -p "$work"
  tar -xf "$src" -C "$work"
  cmake -S "$work/$name" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_INSTALL_PREFIX="$prefix" -DKokkos_ENABLE_SERIAL=ON -DKokkos_ENABLE_OPENMP=ON \
    -DKokkos_ENABLE_TESTS=OFF -DKokkos_ENABLE_EXAMPLES=OFF >/dev/null
  cmake --build "$work/build" -j"$(nproc)" >/dev/null
  cmake --install "$work/build" >/dev/null
  rm -rf "$work"
  touch "$prefix/.complete"
fi
echo "[kokkos4] building rolldem against $name"
# Double and mixed only: the Kokkos API in use is the same in every precision, and mixed has both
# scalar types in its kernels; float's two more translation units would add ~4 min to CI.
ROLLDEM_BUILD_DIR="$here/build-kokkos4" bash "$here/scripts/build.sh" -DKokkos_ROOT="$prefix" \
  -DROLLDEM_PRECISIONS="double;mixed"
(cd "$here/build-kokkos4" && ctest --output-on-failure -j1 -LE slow)
echo "[kokkos4] rolldem builds and passes its tests against $name"
