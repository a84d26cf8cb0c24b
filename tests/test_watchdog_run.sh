#!/usr/bin/env bash
# The run-time watchdog through the command line, on tests/scenes/unstable.toml (a deposit at
# dt = 2 Rayleigh times):
#   - the run stops with exit status 3 and a message naming step, time, particle, quantity and
#     the time step as the likely cause, with the dt / Rayleigh time ratio and the fix;
#   - the last good state is saved (failure_state.csv, finite), series.csv has only complete,
#     finite rows, nothing else is written;
#   - without the watchdog the same run writes non-finite numbers (what the watchdog prevents);
#   - at dt = "auto" the run passes, reports its checks, and its outputs are byte-identical with
#     and without the watchdog (it observes, never changes the run).
set -euo pipefail
rolldem=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
scene="$src/tests/scenes/unstable.toml"
run() { "$rolldem" run "$@" --backend serial --quiet; }
# No field of a CSV file is nan or inf (any case, any sign).
finite_csv() { ! grep -qiE '(^|,)[-+]?(nan|inf)' "$1"; }

set +e
run "$scene" --out "$out/bad" 2>"$out/bad.log"
rc=$?
set -e
[ "$rc" = 3 ] || { cat "$out/bad.log" >&2; fail "exit status $rc, not 3"; }
msg=$(grep '^error: watchdog stopped the run' "$out/bad.log") || fail "no watchdog message"
for part in 'at step [0-9]+, t = [0-9.e-]+ s' 'particle [0-9]+' \
            '(position|velocity|angular velocity|force|torque) [vwft]?[xyz] = |overlaps|outside the domain|kinetic energy' \
            'dt = 7\.5e-05 s is 2x the Rayleigh time 3\.714e-05 s' 'use dt = "auto"' \
            'saved in .*/failure_state\.csv'; do
  grep -qE -- "$part" <<<"$msg" || fail "the message lacks /$part/: $msg"
done
[ -s "$out/bad/failure_state.csv" ] || fail "no failure_state.csv"
head -n 1 "$out/bad/failure_state.csv" | grep -q '^# rolldem pack' || fail "failure_state.csv is not a pack"
finite_csv "$out/bad/failure_state.csv" || fail "failure_state.csv holds non-finite numbers"
finite_csv "$out/bad/series.csv" || fail "series.csv holds non-finite numbers"
awk -F, 'NR == 1 { n = NF } NF != n { exit 1 }' "$out/bad/series.csv" || fail "a partial row in series.csv"
extra=$(cd "$out/bad" && ls | grep -vx 'series.csv\|failure_state.csv' || true)
[ -z "$extra" ] || fail "unexpected outputs of the stopped run: $extra"
echo "unstable run: exit 3, $(($(wc -l <"$out/bad/series.csv") - 1)) finite rows, state saved"

# What the watchdog prevents: the same run unguarded reaches NaN (or inf) in its outputs.
run "$scene" --out "$out/unguarded" --no-watchdog 2>/dev/null || true
! finite_csv "$out/unguarded/series.csv" || fail "unguarded, the run stayed finite: the scene no longer tests the watchdog"

# Stable: the watchdog passes and changes nothing.
sed 's/^dt = 7.5e-5$/dt = "auto"/; s/^duration = 0.05$/duration = 0.02/' "$scene" >"$out/stable.toml"
grep -q '^dt = "auto"' "$out/stable.toml" || fail "could not make the stable scene"
run "$out/stable.toml" --out "$out/on" 2>"$out/on.log" || { cat "$out/on.log" >&2; fail "stable run failed"; }
run "$out/stable.toml" --out "$out/off" --no-watchdog 2>/dev/null || fail "stable run without watchdog failed"
grep -qE '^\[run\] watchdog: [1-9][0-9]* checks, deepest overlap' "$out/on.log" || fail "no watchdog report"
grep -q '"watchdog_checks"' "$out/on/summary.json" || fail "summary.json lacks watchdog_checks"
grep -q '"max_overlap_fraction"' "$out/on/summary.json" || fail "summary.json lacks max_overlap_fraction"
cmp -s "$out/on/series.csv" "$out/off/series.csv" || fail "the watchdog changed series.csv"
cmp -s "$out/on/final.csv" "$out/off/final.csv" 2>/dev/null || [ ! -e "$out/on/final.csv" ] ||
  fail "the watchdog changed final.csv"
echo "stable run: watchdog on and off give identical outputs"
