#!/usr/bin/env bash
# The GPU-ready check (issue 28): builds Kokkos 4.6.01 with its CUDA backend (Serial + OpenMP +
# CUDA, architecture KOKKOS_CUDA_ARCH, default HOPPER90 = sm_90, the H100s this project's GPU
# machines carry) from the release source beside the repository (../shared/kokkos/, or the
# tarball named by ROLLDEM_KOKKOS4_SOURCE), patched for nvcc 13 by
# scripts/patches/kokkos-4.6.01-cuda13.patch, into .cache/kokkos-4.6.01-cuda (reused when
# present); then compiles rolldem against it with nvcc into build-cuda/ and fails on any compile
# error, or on any warning in rolldem's own code. It runs nothing: this machine has no GPU
# (scripts/gpu_run.sh runs it on one).
#   bash scripts/check_cuda_build.sh [CMAKE_ARGS...]     (ROLLDEM_CUDA_BUILD_DIR: default build-cuda/)
# CMake runs the project with the host compiler and Kokkos's kokkos_launch_compiler, which hands
# only the translation units that use Kokkos to nvcc_wrapper (scene/'s toml++ does not survive
# nvcc's host pass). Double precision, with the tests (every kernel test runs on CUDA on a GPU
# machine: they must compile here); scripts/gpu_run.sh adds the other precisions.
# Needs nvcc (CUDA 13 here: /usr/local/cuda/bin/nvcc, or NVCC/CUDA_HOME). Not part of .ci/run:
# its time is in docs/timings.md.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
src=${ROLLDEM_KOKKOS4_SOURCE:-$here/../shared/kokkos/kokkos-4.6.01.tar.xz}
arch=${KOKKOS_CUDA_ARCH:-HOPPER90}
cuda_home=${CUDA_HOME:-/usr/local/cuda}
export PATH="$cuda_home/bin:$PATH"
command -v nvcc >/dev/null || { echo "[cuda] no nvcc (set CUDA_HOME)"; exit 2; }
[ -f "$src" ] || { echo "[cuda] no Kokkos 4.6.01 source at $src"; exit 2; }
name=$(basename "$src"); name=${name%.tar.*}
prefix=$here/.cache/$name-cuda-$arch
patchfile=$here/scripts/patches/$name-cuda13.patch
jobs=${ROLLDEM_CUDA_JOBS:-$(nproc)}
# nvcc_wrapper's own default, sm_70, is refused by nvcc 13: the patch lets this name the arch.
case $arch in
  HOPPER90) sm=sm_90 ;; AMPERE80) sm=sm_80 ;; AMPERE86) sm=sm_86 ;; ADA89) sm=sm_89 ;;
  BLACKWELL100) sm=sm_100 ;; BLACKWELL120) sm=sm_120 ;;
  *) echo "[cuda] KOKKOS_CUDA_ARCH=$arch: name its sm_XX in NVCC_WRAPPER_DEFAULT_ARCH"; sm=${NVCC_WRAPPER_DEFAULT_ARCH:?} ;;
esac
export NVCC_WRAPPER_DEFAULT_ARCH=$sm
if [ ! -f "$prefix/.complete" ]; then
  echo "[cuda] building $name (Serial + OpenMP + CUDA, Kokkos_ARCH_$arch) into $prefix"
  work=$here/.cache/$name-cuda-build
  rm -rf "$work" "$prefix"
  mkdir -p "$work"
  tar -xf "$src" -C "$work"
  if [ -f "$patchfile" ]; then
    (cd "$work/$name" && patch -p1 --quiet < "$patchfile")
  fi
  cmake -S "$work/$name" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_CXX_COMPILER="$work/$name/bin/nvcc_wrapper" \
    -DCMAKE_CXX_STANDARD=17 -DKokkos_ENABLE_SERIAL=ON -DKokkos_ENABLE_OPENMP=ON \
    -DKokkos_ENABLE_CUDA=ON "-DKokkos_ARCH_$arch=ON" \
    -DKokkos_ENABLE_TESTS=OFF -DKokkos_ENABLE_EXAMPLES=OFF >/dev/null
  cmake --build "$work/build" -j"$jobs" >/dev/null
  cmake --install "$work/build" >/dev/null
  rm -rf "$work"
  touch "$prefix/.complete"
fi
echo "[cuda] Kokkos with CUDA in $prefix"

build=${ROLLDEM_CUDA_BUILD_DIR:-$here/build-cuda}
log=$build/cuda_build.log
mkdir -p "$build"
echo "[cuda] configuring rolldem in $build"
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DKokkos_ROOT="$prefix" \
  -DROLLDEM_PRECISIONS=double -DROLLDEM_NATIVE=OFF -DROLLDEM_ENABLE_TESTS=ON "$@" > "$build/configure.log" ||
  { cat "$build/configure.log"; exit 1; }
grep -q "Enabled Kokkos devices:.*CUDA" "$build/configure.log" ||
  { echo "[cuda] the Kokkos in $prefix has no CUDA"; exit 1; }
echo "[cuda] compiling rolldem with nvcc (log: $log)"
status=0
cmake --build "$build" -j"$jobs" -- -k 0 > "$log" 2>&1 || status=$? # -k 0: every error at once
# Warnings in rolldem's own files (nvcc's "file(line): warning", gcc's "file:line:col: warning"),
# not in the system's or Kokkos's headers.
own=$(grep -E "^$here/(kernels|setup|app|render|scene|validate|bench|tests)/[^ :(]+[:(][0-9]+[):].*(warning|error)" "$log" |
  sort -u || true)
if [ -n "$own" ]; then
  echo "[cuda] errors or warnings in rolldem's code:"
  echo "$own" | head -50
  exit 1
fi
if [ "$status" != 0 ]; then
  echo "[cuda] the build failed:"
  grep -E "error|FAILED" "$log" | head -30
  exit 1
fi
# (Counted, not grep -q: an early exit would break nm's pipe under pipefail.)
cuda_symbols=$(nm -C "$build/kernels/librolldem_core.a" 2>/dev/null | grep -c "Simulation<Kokkos::Cuda" || true)
[ "$cuda_symbols" -gt 0 ] || { echo "[cuda] no Simulation<Kokkos::Cuda> in librolldem_core.a"; exit 1; }
echo "[cuda] rolldem compiles for CUDA ($arch, $sm) without a warning in its code: $build/app/rolldem"
