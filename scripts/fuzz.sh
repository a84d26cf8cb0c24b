#!/usr/bin/env bash
# Fuzzes the scene parser: builds fuzz/ with clang into build-fuzz (libFuzzer, ASan, UBSan) and
# runs it for ROLLDEM_FUZZ_SECONDS (default 45) from a corpus seeded with every scene file of
# tests/ and examples/. Fails if libFuzzer finds an input that crashes, hangs (> 10 s) or throws
# anything but a SceneError; the input is then kept as build-fuzz/crash-* (or timeout-*, oom-*).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ROLLDEM_FUZZ_BUILD_DIR:-$here/build-fuzz}
cxx=${ROLLDEM_FUZZ_CXX:-$(command -v clang++-14 || command -v clang++ || true)}
[ -n "$cxx" ] || { echo "fuzz.sh: no clang++ (apt-get install clang-14)" >&2; exit 2; }
cmake -S "$here/fuzz" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" >/dev/null
cmake --build "$build"
corpus="$build/corpus"
mkdir -p "$corpus"
cp "$here"/tests/scenes/*.toml "$here"/tests/scenes/bad/*.toml "$here"/examples/*.toml "$corpus/"
"$build/fuzz_scene" -max_total_time="${ROLLDEM_FUZZ_SECONDS:-45}" -timeout=10 -rss_limit_mb=2048 \
  -max_len=16384 -dict="$here/fuzz/scene.dict" -artifact_prefix="$build/" -print_final_stats=1 \
  "$corpus" 2>"$build/fuzz.log" || { tail -n 60 "$build/fuzz.log" >&2; exit 1; }
grep -E '^stat::number_of_executed_units|^Done' "$build/fuzz.log" | sed 's/^/[fuzz] /'
