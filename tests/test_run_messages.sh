#!/usr/bin/env bash
# What `rolldem run` tells its user on stderr, against what it writes: each stage's line names
# the contact kernel its steps use (a push's `walls=moving`, as summary.json says of the last
# stage, though the wall starts moving only at the stage's first step); every finished folder
# keeps its small checkpoint.bin (docs/outputs.md); a valid but implausible value (a density
# typed in g/cm^3) is a warning with its file:line:column and a hint, printed before the run,
# which then runs (exit 0). About 5 s.
#   bash tests/test_run_messages.sh ROLLDEM SOURCE_DIR
set -euo pipefail
rolldem=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cd "$out"

# The stages scene, quick: shared stages deposit and trim, then two variants each pushing a wall.
"$rolldem" run "$src/tests/scenes/stages.toml" --quick --out run --quiet --backend serial \
  2> run.log || { cat run.log >&2; fail "the run failed"; }
kernel_of() { sed -n 's/^  "kernel": "\(.*\)",$/\1/p' "$1"; }
stage_kernels() { sed -n "s/^\[$1\] stage [0-9]*: .*, kernel \(contact<.*>\)$/\1/p" run.log; }
pushes=$(stage_kernels push | sort -u)
[ "$(stage_kernels push | wc -l)" = 2 ] || { cat run.log >&2; fail "not two [push] stage lines"; }
[ "$(printf '%s\n' "$pushes" | wc -l)" = 1 ] || fail "the two pushes print different kernels: $pushes"
[[ "$pushes" == *",walls=moving>" ]] || fail "the push's stage line says $pushes, not walls=moving"
for v in baseline psi0; do
  [ "$(kernel_of "run/$v/summary.json")" = "$pushes" ] ||
    fail "$v: summary.json's kernel $(kernel_of "run/$v/summary.json") is not the printed $pushes"
done
# Stages that move no wall print (and run) the fixed-wall kernel; the shared part's summary
# names its last stage's.
[[ "$(stage_kernels deposit)" == *",walls=fixed>" ]] || fail "deposit: $(stage_kernels deposit)"
[ "$(kernel_of run/summary.json)" = "$(stage_kernels trim)" ] ||
  fail "the shared summary.json's kernel is not the [trim] stage's printed one"
# Each finished folder keeps a header-only checkpoint.bin, which --resume reads to skip it.
for d in run run/baseline run/psi0; do
  size=$(stat -c %s "$d/checkpoint.bin" 2> /dev/null || echo none)
  [ "$size" != none ] && [ "$size" -lt 1024 ] || fail "$d/checkpoint.bin: $size bytes"
done
"$rolldem" run "$src/tests/scenes/stages.toml" --quick --resume run --quiet --backend serial \
  2> resume.log || { cat resume.log >&2; fail "the resume failed"; }
[ "$(grep -c 'is complete in .* (its checkpoint says finished)' resume.log)" = 3 ] ||
  { cat resume.log >&2; fail "--resume did not skip the three finished parts"; }
! grep -q '^warning:' run.log || { cat run.log >&2; fail "warnings for a plausible scene"; }

# 2.65 (g/cm^3) for 2650 kg/m^3: a warning at the key, the hint, then the run, exit 0.
sed -e '0,/^density = .*/s//density = 2.65/' -e 's/^duration = 1.5$/duration = 0.002/' \
  "$src/tests/scenes/good.toml" > g.toml
grep -qx 'duration = 0.002' g.toml || fail "good.toml has no 'duration = 1.5' line any more"
line=$(grep -n '^density = 2.65$' g.toml | cut -d: -f1)
"$rolldem" run g.toml --out g --quiet --backend serial 2> g.log || { cat g.log >&2; fail "g.toml did not run"; }
expected="warning: g.toml:$line:11: materials[0].density: 2.65 kg/m^3 is outside the plausible densities [100, 25000] kg/m^3 (the time step scales with its square root); 2.65 looks like g/cm^3: 2650 kg/m^3?"
[ "$(head -n 1 g.log)" = "$expected" ] || { cat g.log >&2; fail "the first line is not the warning"; }
[ "$(grep -c '^warning:' g.log)" = 1 ] || { cat g.log >&2; fail "not one warning"; }
[ -s g/summary.json ] || fail "the warned scene did not finish"
echo "run_messages: ok"
