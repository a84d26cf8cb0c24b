#!/usr/bin/env bash
# Damaged files are refused, never resumed from (Serial backend; tests/scenes/vtk.toml, 151
# spheres with VTK frames, with a checkpoint every 0.02 s):
#   A. a run killed by SIGKILL after its second checkpoint; one byte of checkpoint.bin changed:
#      --resume exits 2 naming the file as damaged, offers the previous checkpoint
#      ("--resume DIR --from-previous") and leaves every file of the folder as it was; then
#      --from-previous resumes from checkpoint.bin.prev to outputs byte-identical to the
#      uninterrupted run's;
#   B. a seeded set of damaged checkpoints (cuts, changed bytes, overwritten ranges): each exits
#      2 with "is damaged", never resumes, changes nothing (ROLLDEM_DAMAGE_INPUTS, default 30);
#   C. series.csv changed inside the rows the checkpoint recorded, a .pvd collection edited, a
#      VTK frame cut: exit 2 naming the file (and line and column where it can), nothing changed;
#   D. a pack with a NaN, with and without the checksum line write_pack wrote, and one edited to
#      another valid number under its checksum: `rolldem render` exits 2 naming file, line and
#      column.
set -euo pipefail
rolldem=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
scene="$out/scene.toml"
sed 's/^vtk_every = 0.01$/vtk_every = 0.01\ncheckpoint_every = 0.02/' "$src/tests/scenes/vtk.toml" >"$scene"
grep -q '^checkpoint_every = 0.02$' "$scene" || fail "no checkpoint_every in $scene"
run() { timeout 120 "$rolldem" run "$scene" --backend serial --quiet "$@"; }
# Every file of a folder with its checksum: equal manifests = nothing changed.
manifest() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 sha256sum); }
# xor the byte at offset $2 of file $1 with $3 (default 1).
flip() {
  local b
  b=$(od -An -tu1 -j "$2" -N1 "$1" | tr -d ' ')
  printf "$(printf '\\%03o' $(((b ^ ${3:-1}) & 255)))" | dd of="$1" bs=1 seek="$2" conv=notrunc status=none
}
# Runs --resume on $1 (more flags after it) expecting exit 2 with message $2 and nothing changed.
refused() {
  local dir=$1 expect=$2 before rc
  shift 2
  before=$(manifest "$dir")
  set +e
  run --resume "$dir" "$@" 2>"$out/refused.log"
  rc=$?
  set -e
  [ "$rc" = 2 ] || { cat "$out/refused.log" >&2; fail "$dir: exit status $rc, not 2"; }
  grep -qF -- "$expect" "$out/refused.log" || { cat "$out/refused.log" >&2; fail "$dir: no '$expect'"; }
  ! grep -q "resumed" "$out/refused.log" || fail "$dir: a damaged file was resumed from"
  [ "$(manifest "$dir")" = "$before" ] || fail "$dir: a refused resume changed the folder"
}

run --out "$out/ref" 2>"$out/ref.log" || { cat "$out/ref.log" >&2; fail "the reference run failed"; }
[ -f "$out/ref/checkpoint.bin.prev" ] || fail "no previous checkpoint kept beside checkpoint.bin"

# A. killed after its second checkpoint (checkpoint.bin.prev exists), then one byte changed.
"$rolldem" run "$scene" --backend serial --quiet --out "$out/k" 2>/dev/null &
pid=$!
while [ ! -f "$out/k/checkpoint.bin.prev" ]; do
  kill -0 "$pid" 2>/dev/null || fail "the run ended before its second checkpoint"
  sleep 0.01
done
kill -KILL "$pid"
set +e; wait "$pid" 2>/dev/null; set -e
cp -a "$out/k" "$out/k0" # the intact folder, for B and C
size=$(stat -c %s "$out/k/checkpoint.bin")
flip "$out/k/checkpoint.bin" $((size / 2)) 16
refused "$out/k" "error: $out/k/checkpoint.bin is damaged: its checksum does not match its contents"
grep -q "resume from the previous checkpoint at t = [0-9.e-]* s (step [0-9]*): --resume $out/k --from-previous" "$out/refused.log" ||
  { cat "$out/refused.log" >&2; fail "A: the previous checkpoint was not offered"; }
run --resume "$out/k" --from-previous 2>"$out/p.log" || { cat "$out/p.log" >&2; fail "--from-previous failed"; }
grep -q "resumed vtk from $out/k/checkpoint.bin.prev at t = " "$out/p.log" || { cat "$out/p.log" >&2; fail "A: not resumed from the previous checkpoint"; }
[ -f "$out/k/checkpoint.bin.damaged" ] || fail "A: the damaged checkpoint was not kept aside"
n=0
while IFS= read -r f; do
  case "$f" in
  */checkpoint.bin*) continue ;;
  */summary.json)
    diff <(grep -v '"wall_seconds"\|"ns_per_particle_step"' "$out/ref/$f") \
      <(grep -v '"wall_seconds"\|"ns_per_particle_step"' "$out/k/$f") >/dev/null ||
      fail "A: $f differs from the uninterrupted run" ;;
  *) cmp -s "$out/ref/$f" "$out/k/$f" || fail "A: $f differs from the uninterrupted run" ;;
  esac
  n=$((n + 1))
done < <(cd "$out/ref" && find . -type f | sort)
echo "A: damaged checkpoint refused, folder unchanged; --from-previous: $n files identical to the uninterrupted run"

# B. A seeded set of damaged checkpoints through the command line.
RANDOM=26
inputs=${ROLLDEM_DAMAGE_INPUTS:-30}
rnd() { echo $((((RANDOM << 15) | RANDOM) % $1)); }
t0=$(date +%s%N)
for i in $(seq 1 "$inputs"); do
  rm -rf "$out/f"
  cp -a "$out/k0" "$out/f"
  f="$out/f/checkpoint.bin"
  size=$(stat -c %s "$f")
  case $((RANDOM % 3)) in
  0) truncate -s "$(rnd "$size")" "$f" ;;
  1) for j in $(seq 1 $((1 + RANDOM % 4))); do flip "$f" "$(rnd "$size")" $((1 + RANDOM % 255)); done ;;
  *) head -c $((1 + RANDOM % 64)) /dev/urandom | dd of="$f" bs=1 seek="$(rnd "$size")" conv=notrunc status=none ;;
  esac
  cmp -s "$f" "$out/k0/checkpoint.bin" && flip "$f" 100 # a change that changed nothing
  refused "$out/f" "error: $f is damaged: "
done
ms=$((($(date +%s%N) - t0) / 1000000))
echo "B: $inputs damaged checkpoints refused (exit 2, nothing changed) in $ms ms"

# C. series.csv and the VTK files a resumed run reads back.
fresh() { rm -rf "$out/c" && cp -a "$out/k0" "$out/c"; }
fresh
sed -i '3s/^0\./1./' "$out/c/series.csv" # row 2's time 0.01 made 1.01: same shape and length
! cmp -s "$out/c/series.csv" "$out/k0/series.csv" || fail "C: series.csv was not changed"
refused "$out/c" "error: $out/c/series.csv is damaged: its first "
fresh
sed -i '3s/^./x/' "$out/c/series.csv"
refused "$out/c" "error: $out/c/series.csv:3:1: damaged: "
fresh
sed -i '5s/timestep="[^"]*"/timestep="7"/' "$out/c/particles.pvd"
refused "$out/c" "error: $out/c/particles.pvd:5:"
fresh
truncate -s 100 "$out/c/vtk/particles_00001.vtp"
refused "$out/c" "error: $out/c/vtk/particles_00001.vtp is damaged"
echo "C: damaged series.csv, .pvd and .vtp files refused, nothing changed"

# D. A pack with a NaN, with write_pack's checksum line and without; a pack edited to another
# valid number, with its checksum line.
pack="$out/ref/final.csv"
tail -n 1 "$pack" | grep -q '^# checksum rolldem-hash64 [0-9a-f]\{16\}$' || fail "D: write_pack wrote no checksum line"
row=$(($(grep -n '^id,name,' "$pack" | cut -d: -f1) + 1)) # the first particle's line
sed "${row}s/^\([^,]*,[^,]*,[^,]*,[^,]*,\)[^,]*/\1nan/" "$pack" >"$out/nan_sum.csv"
sed '$d' "$out/nan_sum.csv" >"$out/nan.csv"
sed "${row}s/^\([^,]*,[^,]*,[^,]*,[^,]*,\)[^,]*/\10.0125/" "$pack" >"$out/edited.csv"
last=$(wc -l <"$pack")
for p in nan_sum nan edited; do
  set +e
  "$rolldem" render "$out/$p.csv" --out "$out/$p.png" 2>"$out/r.log"
  rc=$?
  set -e
  [ "$rc" = 2 ] || { cat "$out/r.log" >&2; fail "D: render of $p.csv: exit status $rc, not 2"; }
  [ ! -e "$out/$p.png" ] || fail "D: render of $p.csv drew it"
  case $p in
  edited) grep -q "error: $out/edited.csv:$last:27: checksum [0-9a-f]* does not match" "$out/r.log" ;;
  *) grep -q "error: $out/$p.csv:$row:[0-9]*: x: nan is not a finite number" "$out/r.log" ;;
  esac || { cat "$out/r.log" >&2; fail "D: $p.csv: no message naming file, line and column"; }
done
"$rolldem" render "$pack" --out "$out/good.png" 2>/dev/null || fail "D: the written pack does not render"
echo "D: packs with a NaN or edited under their checksum are refused by render (exit 2, file:line:column)"
echo "damaged_files: 1 passed, 0 failed"
