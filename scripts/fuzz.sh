#!/usr/bin/env bash
# Fuzzes the scene parser: builds fuzz/ with clang into build-fuzz (libFuzzer, ASan, UBSan), runs
# every input of fuzz/regressions/ (inputs that once broke it) and then fuzzes from a corpus seeded
# with every scene file of tests/ and examples/. Fails if an input crashes, hangs (> 10 s) or
# throws anything but a SceneError; libFuzzer keeps it as build-fuzz/crash-* (or timeout-*, oom-*)
# -- copy it into fuzz/regressions/ once fixed.
#   ROLLDEM_FUZZ_RUNS=N    a reproducible session: N inputs from seed ROLLDEM_FUZZ_SEED (default 1),
#                          what CI runs, so a red CI is never a roll of the dice
#   otherwise              ROLLDEM_FUZZ_SECONDS (default 45) of open-ended fuzzing, random seed,
#                          then ROLLDEM_FUZZ_CHECKPOINTS (default 60000) damaged checkpoints from
#                          a random seed if the main build has fuzz_checkpoint (fuzz/fuzz_checkpoint.cpp)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ROLLDEM_FUZZ_BUILD_DIR:-$here/build-fuzz}
cxx=${ROLLDEM_FUZZ_CXX:-$(command -v clang++-14 || command -v clang++ || true)}
[ -n "$cxx" ] || { echo "fuzz.sh: no clang++ (apt-get install clang-14)" >&2; exit 2; }
cmake -S "$here/fuzz" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" >/dev/null
cmake --build "$build"
"$build/fuzz_scene" "$here"/fuzz/regressions/* >"$build/regressions.log" 2>&1 ||
  { tail -n 40 "$build/regressions.log" >&2; echo "fuzz.sh: a fuzz/regressions input fails again" >&2; exit 1; }
echo "[fuzz] $(ls "$here"/fuzz/regressions | wc -l) regression inputs pass"
corpus="$build/corpus"
rm -rf "$corpus" && mkdir -p "$corpus"
cp "$here"/tests/scenes/*.toml "$here"/tests/scenes/bad/*.toml "$here"/examples/*.toml \
  "$here"/fuzz/regressions/* "$corpus/"
if [ -n "${ROLLDEM_FUZZ_RUNS:-}" ]; then
  budget=(-runs="$ROLLDEM_FUZZ_RUNS" -seed="${ROLLDEM_FUZZ_SEED:-1}" -max_total_time=600)
else
  budget=(-max_total_time="${ROLLDEM_FUZZ_SECONDS:-45}")
fi
"$build/fuzz_scene" "${budget[@]}" -timeout=10 -rss_limit_mb=2048 \
  -max_len=16384 -dict="$here/fuzz/scene.dict" -artifact_prefix="$build/" -print_final_stats=1 \
  "$corpus" 2>"$build/fuzz.log" || { tail -n 60 "$build/fuzz.log" >&2; exit 1; }
grep -E '^stat::number_of_executed_units|^Done' "$build/fuzz.log" | sed 's/^/[fuzz] /'
# The checkpoint reader's fuzzer is built by the main build (it needs Kokkos; CTest runs its fixed,
# seeded set): open-ended sessions also run it from a random seed when that build has it.
checkpoint_fuzzer=${ROLLDEM_BUILD_DIR:-$here/build}/tests/fuzz_checkpoint
if [ -z "${ROLLDEM_FUZZ_RUNS:-}" ] && [ -x "$checkpoint_fuzzer" ]; then
  "$checkpoint_fuzzer" "$here/tests/scenes/vtk.toml" "${ROLLDEM_FUZZ_CHECKPOINTS:-60000}" \
    "${ROLLDEM_FUZZ_SEED:-$RANDOM$RANDOM}" "$build/checkpoint" | sed 's/^/[fuzz] /'
fi
