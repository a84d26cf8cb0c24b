#!/usr/bin/env bash
# Interrupted runs resume without losing or changing anything (Serial backend): the small
# retaining-wall scene tests/scenes/resume.toml (pack, then two pushes as variants) is run once
# uninterrupted, then
#   A. stopped by SIGTERM during the shared stages (exit 143), resumed with --resume;
#   B. killed by SIGKILL during a push (only the last periodic checkpoint exists; a partly
#      written row is appended to series.csv as a kill in mid-write would leave it), resumed;
#   C. a `--variant psi30` run stopped by SIGINT (exit 130), resumed with --variant psi30;
# and every output (series.csv, packs, final states, PNG frames and stills, VTK frames and .pvd
# files, summary.json apart from its wall times) must be byte-identical to the uninterrupted run.
# Then: resuming a finished run changes nothing, and resuming with a changed scene file is
# refused (exit 2).
# Interruptions are placed by watching series.csv grow, not by timing, so a slow or busy machine
# changes only where a run is stopped.
set -euo pipefail
rolldem=$1
src=$2
scene="$src/tests/scenes/resume.toml"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
run() { "$rolldem" run "$scene" --backend serial --quiet "$@"; }
# In the background; pid = rolldem's own process id (the signals must reach it, not a subshell).
start() {
  local log=$1
  shift
  "$rolldem" run "$scene" --backend serial --quiet "$@" 2>"$log" &
  pid=$!
}

# Waits until file $2 has more than $3 lines (and file $4, if given, exists) while process $1
# runs; fails if the process ends first.
wait_for() {
  local pid=$1 file=$2 rows=$3 also=${4:-}
  while kill -0 "$pid" 2>/dev/null; do
    if [ -f "$file" ] && [ "$(wc -l < "$file")" -gt "$rows" ] && { [ -z "$also" ] || [ -f "$also" ]; }; then
      return 0
    fi
    sleep 0.01
  done
  fail "the run ended before $file had $rows rows"
}

# Every file of the reference run exists in $1 with the same bytes (summary.json: without
# the wall-time lines; checkpoint.bin and checkpoint.bin.prev are not results).
same_as_ref() {
  local dir=$1 n=0
  while IFS= read -r f; do
    case "$f" in
    */checkpoint.bin*) continue ;;
    */summary.json)
      diff <(grep -v '"wall_seconds"\|"ns_per_particle_step"' "$out/ref/$f") \
           <(grep -v '"wall_seconds"\|"ns_per_particle_step"' "$dir/$f") >/dev/null ||
        fail "$dir/$f differs from the uninterrupted run" ;;
    *) cmp -s "$out/ref/$f" "$dir/$f" || fail "$dir/$f differs from the uninterrupted run" ;;
    esac
    n=$((n + 1))
  done < <(cd "$out/ref" && find . -type f | sort)
  echo "$dir: $n files identical to the uninterrupted run"
}

run --out "$out/ref" 2>/dev/null
[ -s "$out/ref/psi30/final.csv" ] || fail "the reference run wrote no final state"
[ "$(ls "$out/ref/psi0/frames" | wc -l)" -ge 5 ] || fail "the reference run wrote too few frames"
[ "$(grep -c DataSet "$out/ref/psi0/particles.pvd")" -ge 5 ] || fail "the reference run wrote too few VTK frames"

# A. SIGTERM during the deposit: a checkpoint at the end of the current step, exit 143.
start "$out/a.log" --out "$out/a"
wait_for "$pid" "$out/a/series.csv" 40
kill -TERM "$pid"
set +e; wait "$pid" 2>/dev/null; rc=$?; set -e
[ "$rc" = 143 ] || { cat "$out/a.log" >&2; fail "SIGTERM: exit status $rc, not 143"; }
grep -q "stopped by SIGTERM at t = .*checkpoint $out/a/checkpoint.bin" "$out/a.log" ||
  fail "SIGTERM: no message naming the checkpoint"
grep -q -- "continue with: rolldem run .* --resume $out/a" "$out/a.log" || fail "SIGTERM: no resume hint"
awk -F, 'NR == 1 { n = NF } NF != n { exit 1 }' "$out/a/series.csv" || fail "SIGTERM: a partial row in series.csv"
[ ! -e "$out/a/pack.csv" ] || fail "SIGTERM: stopped run already has a pack"
run --resume "$out/a" 2>"$out/a2.log" || { cat "$out/a2.log" >&2; fail "resume after SIGTERM failed"; }
grep -q "resumed resume from $out/a/checkpoint.bin" "$out/a2.log" || fail "A: the run did not resume"
same_as_ref "$out/a"

# B. SIGKILL during the first push, after its first periodic checkpoint (every 0.01 s).
start /dev/null --out "$out/b"
wait_for "$pid" "$out/b/psi0/series.csv" 7 "$out/b/psi0/checkpoint.bin"
kill -KILL "$pid"
set +e; wait "$pid" 2>/dev/null; rc=$?; set -e
[ "$rc" = 137 ] || fail "SIGKILL: exit status $rc, not 137"
rows=$(($(wc -l < "$out/b/psi0/series.csv") - 1))
printf '0.0123456,0,1.5' >> "$out/b/psi0/series.csv"  # a row cut off in mid-write
run --resume "$out/b" 2>"$out/b2.log" || { cat "$out/b2.log" >&2; fail "resume after SIGKILL failed"; }
grep -q "complete in $out/b " "$out/b2.log" || fail "B: the finished shared stages were not skipped"
kept=$(sed -n 's|.*resumed resume/psi0 from .* continues after its row \([0-9]*\)$|\1|p' "$out/b2.log")
[ -n "$kept" ] || { cat "$out/b2.log" >&2; fail "B: psi0 did not resume from its checkpoint"; }
echo "B: killed with $rows rows in psi0/series.csv; resumed after row $kept"
same_as_ref "$out/b"

# C. `--variant psi30` from a saved pack, stopped by SIGINT, resumed with the same flag.
mkdir -p "$out/c"
cp "$out/ref/pack.csv" "$out/c/"
start "$out/c.log" --out "$out/c" --variant psi30
wait_for "$pid" "$out/c/psi30/series.csv" 20
kill -INT "$pid"
set +e; wait "$pid" 2>/dev/null; rc=$?; set -e
[ "$rc" = 130 ] || { cat "$out/c.log" >&2; fail "SIGINT: exit status $rc, not 130"; }
grep -q -- "--resume $out/c --variant psi30" "$out/c.log" || fail "SIGINT: the resume hint lacks --variant"
run --resume "$out/c" --variant psi30 2>"$out/c2.log" || { cat "$out/c2.log" >&2; fail "resume of --variant failed"; }
grep -q "resumed resume/psi30 from $out/c/psi30/checkpoint.bin" "$out/c2.log" || fail "C: psi30 did not resume"
for f in psi30/series.csv psi30/final.csv fig3_layers_psi30.png fig4_uz_psi30.png; do
  cmp -s "$out/ref/$f" "$out/c/$f" || fail "C: $f differs from the uninterrupted run"
done
for f in "$out"/ref/psi30/frames/*.png; do
  cmp -s "$f" "$out/c/psi30/frames/$(basename "$f")" || fail "C: frame $(basename "$f") differs"
done
echo "$out/c: --variant psi30 resumed identically"

# A finished run resumes to nothing; a changed scene file is refused.
run --resume "$out/a" 2>"$out/a3.log" || fail "resuming a finished run failed"
[ "$(grep -c 'is complete in' "$out/a3.log")" = 3 ] || fail "a finished run was not skipped"
[ -z "$(find "$out/a" -newer "$out/a3.log")" ] || fail "resuming a finished run rewrote files"
sed 's/restitution = 0.75/restitution = 0.7/' "$scene" > "$out/resume.toml"
set +e; "$rolldem" run "$out/resume.toml" --resume "$out/a" --backend serial --quiet 2>"$out/e.log"; rc=$?; set -e
[ "$rc" = 2 ] || fail "resuming with a changed scene: exit status $rc, not 2"
grep -q "written for another version of scene" "$out/e.log" || { cat "$out/e.log" >&2; fail "no clear message for a changed scene"; }
echo "resume: 1 passed, 0 failed"
