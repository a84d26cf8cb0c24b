#!/usr/bin/env bash
# profiles.csv from the command line (Serial backend), with tests/scenes/profiles.toml (a small
# periodic chute with [profiles] along z, 8 bins):
#   - the file has the documented header and one row per (series row, bin), every row complete;
#     the same scene without [profiles] writes none (and removes an older run's);
#   - a run stopped by SIGTERM, and one killed by SIGKILL after a checkpoint with a row cut off
#     in mid-write, resume to profiles.csv and series.csv byte-identical to the uninterrupted run;
#   - a resume whose profiles.csv was changed in its recorded part is refused (exit 2) before
#     series.csv is cut.
set -euo pipefail
rolldem=$1
src=$2
scene="$src/tests/scenes/profiles.toml"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
run() { "$rolldem" run "$1" --backend serial --quiet "${@:2}"; }

run "$scene" --out "$out/ref" 2>"$out/ref.log" || { cat "$out/ref.log" >&2; fail "the run failed"; }
p="$out/ref/profiles.csv"
[ -f "$p" ] || fail "no profiles.csv"
header="time,bin,z_lo,z_hi,solid_fraction,density,vx,vy,vz,temperature"
header+=",contact_xx,contact_yy,contact_zz,contact_xy,contact_xz,contact_yz,contact_yx,contact_zx,contact_zy"
header+=",kinetic_xx,kinetic_yy,kinetic_zz,kinetic_xy,kinetic_xz,kinetic_yz"
[ "$(head -1 "$p")" = "$header" ] || fail "profiles.csv header: $(head -1 "$p")"
series_rows=$(($(wc -l < "$out/ref/series.csv") - 1))
rows=$(($(wc -l < "$p") - 1))
[ "$rows" = $((8 * series_rows)) ] || fail "$rows rows in profiles.csv for $series_rows series rows x 8 bins"
awk -F, 'NR > 1 && (NF != 25 || $2 != (NR - 2) % 8) { exit 1 }' "$p" || fail "a row is incomplete or out of order"
# Every series row's time appears in 8 rows; the bins tile [0, 0.016].
diff <(awk -F, 'NR > 1 { print $1 }' "$out/ref/series.csv") <(awk -F, 'NR > 1 && $2 == 0 { print $1 }' "$p") >/dev/null ||
  fail "profiles.csv's times are not series.csv's"
awk -F, 'NR == 2 && $3 != 0 { exit 1 } NR == 9 && $4 != 0.016 { exit 1 }' "$p" || fail "the bins do not tile [0, 0.016]"
# The poured spheres end on the floor: the lowest bin is dense and compressed (sigma_zz > 0).
awk -F, -v last="$(tail -1 "$p" | cut -d, -f1)" '$1 == last && $2 == 0 { if ($5 > 0.2 && $13 > 0) ok = 1 } END { exit !ok }' "$p" ||
  fail "the bottom bin at the end is not a compressed pack: $(tail -8 "$p" | head -1)"
echo "profiles.csv: $rows rows, header as documented"

sed '/^\[profiles\]/,$d' "$scene" > "$out/plain.toml"
mkdir -p "$out/plain"
echo stale > "$out/plain/profiles.csv"
run "$out/plain.toml" --out "$out/plain" 2>/dev/null || fail "the scene without [profiles] failed"
[ -f "$out/plain/series.csv" ] || fail "the scene without [profiles] wrote no series.csv"
[ ! -e "$out/plain/profiles.csv" ] || fail "a scene without [profiles] left a profiles.csv"
echo "without [profiles]: no profiles.csv"

# Waits until file $2 has more than $3 lines (and file $4, if given, exists) while process $1 runs.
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
same() {
  for f in series.csv profiles.csv; do
    cmp -s "$out/ref/$f" "$1/$f" || fail "$1/$f differs from the uninterrupted run"
  done
  echo "$1: series.csv and profiles.csv identical to the uninterrupted run"
}

# SIGTERM: a checkpoint at the end of the current step, exit 143, then --resume.
"$rolldem" run "$scene" --backend serial --quiet --out "$out/a" 2>"$out/a.log" &
pid=$!
wait_for "$pid" "$out/a/series.csv" 12
kill -TERM "$pid"
set +e; wait "$pid" 2>/dev/null; rc=$?; set -e
[ "$rc" = 143 ] || { cat "$out/a.log" >&2; fail "SIGTERM: exit status $rc, not 143"; }
run "$scene" --resume "$out/a" 2>"$out/a2.log" || { cat "$out/a2.log" >&2; fail "resume after SIGTERM failed"; }
grep -q "resumed profiles from" "$out/a2.log" || { cat "$out/a2.log" >&2; fail "A: the run did not resume"; }
same "$out/a"

# SIGKILL after the first periodic checkpoint; a profiles row cut off in mid-write.
"$rolldem" run "$scene" --backend serial --quiet --out "$out/b" 2>/dev/null &
pid=$!
wait_for "$pid" "$out/b/series.csv" 8 "$out/b/checkpoint.bin"
kill -KILL "$pid"
set +e; wait "$pid" 2>/dev/null; set -e
printf '0.0123,3,0.004,0.006,0.5' >> "$out/b/profiles.csv"
run "$scene" --resume "$out/b" 2>"$out/b2.log" || { cat "$out/b2.log" >&2; fail "resume after SIGKILL failed"; }
grep -q "resumed profiles from" "$out/b2.log" || { cat "$out/b2.log" >&2; fail "B: the run did not resume"; }
same "$out/b"
# A damaged profiles.csv is refused before anything is changed (exit 2): series.csv is not cut.
"$rolldem" run "$scene" --backend serial --quiet --out "$out/c" 2>/dev/null &
pid=$!
wait_for "$pid" "$out/c/series.csv" 8 "$out/c/checkpoint.bin"
kill -KILL "$pid"
set +e; wait "$pid" 2>/dev/null; set -e
sed -i '3s/^0,1,/0,2,/' "$out/c/profiles.csv" # a recorded row changed
cp "$out/c/series.csv" "$out/c/series.before"
set +e; run "$scene" --resume "$out/c" 2>"$out/c2.log"; rc=$?; set -e
[ "$rc" = 2 ] || { cat "$out/c2.log" >&2; fail "a damaged profiles.csv: exit status $rc, not 2"; }
grep -q "profiles.csv" "$out/c2.log" || { cat "$out/c2.log" >&2; fail "the refusal does not name profiles.csv"; }
cmp -s "$out/c/series.csv" "$out/c/series.before" || fail "the refused resume changed series.csv"
echo "a damaged profiles.csv: refused ($(grep -o 'profiles.csv[^;]*' "$out/c2.log" | head -1))"
echo "profiles_run: 1 passed, 0 failed"
