#!/usr/bin/env bash
# Checks that two rolldem binaries give byte-identical Serial results: the refactoring rule
# "results bit-identical on Serial" (docs/design.md). Runs each binary on the same scenes with
# --backend serial and compares every output file (series.csv, packs, final states, PNG frames
# and stills, summary.json without its wall-clock lines).
#   bash scripts/check_identical.sh OLD_BIN NEW_BIN [WORKDIR]
# OLD_BIN is typically a build of the commit before the change (git worktree + build.sh).
# Exit 0 when everything matches, 1 otherwise (the differing files are listed). OLD_BIN's
# outputs are kept in ${ROLLDEM_IDENTICAL_CACHE:-/tmp/rolldem-identical}/<its sha256> and reused.
set -euo pipefail
old=$1
new=$2
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
work=${3:-$(mktemp -d)}
mkdir -p "$work/new"
# name|arguments after `run` (paths relative to the source tree)
cases=(
  "rolling_sphere|examples/rolling_sphere.toml"
  "stages|tests/scenes/stages.toml"
  "resume|tests/scenes/resume.toml"
  "retaining_wall_quick|examples/retaining_wall.toml --quick"
)
cache=${ROLLDEM_IDENTICAL_CACHE:-/tmp/rolldem-identical}/$(sha256sum "$old" | cut -c1-16)
mkdir -p "$cache"
status=0
for c in "${cases[@]}"; do
  name=${c%%|*}
  args=${c#*|}
  for which in old new; do
    bin=$old
    out="$cache/$name"
    if [ "$which" = new ]; then
      bin=$new
      out="$work/new/$name"
    elif [ -f "$cache/$name.done" ]; then
      continue
    fi
    rm -rf "$out"
    # shellcheck disable=SC2086  # args is a word list
    # A run may stop on purpose (the watchdog's exit 3): its status is compared like a file.
    rc=0
    (cd "$src" && "$bin" run $args --out "$out" --backend serial --quiet) >"$work/$which-$name.log" 2>&1 || rc=$?
    mkdir -p "$out"
    echo "$rc" >"$out/exit_status"
    # Wall-clock figures differ between any two runs: drop them before comparing.
    find "$out" -name summary.json -exec sed -i -E '/"(wall_seconds|ns_per_particle_step)"/d' {} +
    [ "$which" = old ] && touch "$cache/$name.done"
  done
  (cd "$cache/$name" && find . -type f ! -name 'checkpoint.bin*' | sort) >"$work/$name.old.list"
  (cd "$work/new/$name" && find . -type f ! -name 'checkpoint.bin*' | sort) >"$work/$name.new.list"
  if ! diff -q "$work/$name.old.list" "$work/$name.new.list" >/dev/null; then
    echo "DIFF: $name writes other files:"
    diff "$work/$name.old.list" "$work/$name.new.list" || true
    status=1
  fi
  files=0
  while read -r f; do
    [ -f "$work/new/$name/$f" ] || continue
    files=$((files + 1))
    if ! cmp -s "$cache/$name/$f" "$work/new/$name/$f"; then
      echo "DIFF: $name/$f"
      status=1
    fi
  done <"$work/$name.old.list"
  echo "$name: $files files compared"
done
[ "$status" = 0 ] && echo "identical: every output of every case matches byte for byte"
exit "$status"
