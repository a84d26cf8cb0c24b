#!/usr/bin/env bash
# `mpirun -np N rolldem run` end to end (docs/mpi.md), oversubscribed on a small machine:
# 1. the retaining wall's --quick scene on 2 ranks: pack, three pushes, frames and stills, written
#    once into the output folder (the other rank's scratch folder gone); summary.json lists both
#    ranks, whose particles add up to the pack's; P rises in every push.
# 2. the psi = 30 push from that one pack as an ensemble of 6 (the pack and 5 copies jittered by
#    1e-9 m) on 1 rank and on 2: the mean peak pressures agree within 3 standard errors of their
#    difference (Welch), and each mean lies within the other's spread (the push is chaotic: the
#    two runs are different members of one distribution, not the same curve).
# 3. the psi = 0 push on 4 ranks (grid 4 x 1 x 1).
# 4. three rolling spheres on 2 ranks against one rank: the probes bit for bit.
# 5. the first scene (400 spheres, VTK frames) on 2 ranks: its VTK frame at t = 0 byte-identical
#    to one rank's (the same state, gathered), every frame with every particle and contact counts.
# 6. checkpoints across rank counts (2 -> 1, 2 -> 4, 1 -> 2, 2 -> 2) on the rolling spheres;
# 7. SIGTERM on 2 ranks, resumed on 4.
# About 80 s.
set -euo pipefail
rolldem=$1
mpirun=${2:-mpirun}
src=$3
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 \
  OMP_WAIT_POLICY=passive OMP_PROC_BIND=false OMPI_MCA_btl_vader_single_copy_mechanism=none \
  OMPI_MCA_rmaps_base_oversubscribe=1 KOKKOS_DISABLE_WARNINGS=1
fail() { echo "mpi_run: FAIL: $*" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
scene=$src/examples/retaining_wall.toml
before=$(find /tmp -maxdepth 1 -name 'rolldem-rank-*' | wc -l)

# 1. The whole quick scene on 2 ranks.
"$mpirun" -np 2 "$rolldem" run "$scene" --quick --out "$work/two" --backend serial --quiet \
  2> "$work/two.log" || { cat "$work/two.log"; fail "2 ranks: exit status $?"; }
for f in pack.csv summary.json series.csv fig3_layers_psi30.png fig4_uz_psi0.png \
         psi0/series.csv psi30/series.csv psi30/final.csv psi30/summary.json psi30/frames/layers_00000.png; do
  [ -s "$work/two/$f" ] || fail "2 ranks: missing $f"
done
[ "$(find /tmp -maxdepth 1 -name 'rolldem-rank-*' | wc -l)" = "$before" ] || fail "a scratch folder was left in /tmp"
particles=$(awk '/^# particles/ { print $3; exit }' "$work/two/pack.csv")
python3 - "$work/two/psi30/summary.json" "$particles" <<'PY' || fail "2 ranks: summary.json"
import json, sys
s = json.load(open(sys.argv[1]))
ranks = s["ranks"]
assert len(ranks) == 2, ranks
assert s["ranks_grid"] == [2, 1, 1], s["ranks_grid"]
assert sum(r["owned"] for r in ranks) == int(sys.argv[2]) == s["particles"], (ranks, sys.argv[2])
assert all(r["ghosts"] > 0 and r["contacts"] > 0 for r in ranks), ranks
print("2 ranks: %d particles, ranks %s" % (s["particles"], ranks))
PY
[ "$(($(wc -l < "$work/two/psi30/final.csv")))" -gt "$particles" ] || fail "final.csv lacks particles"
for v in psi0 psi30 psi30_epsd; do
  awk -F, -v v="$v" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    NR == 2 { p0 = $c["gamma.P"] } { if ($c["gamma.P"] > pmax) pmax = $c["gamma.P"] }
    END { if (!(pmax > 2 * p0)) { print "FAIL: " v ": P did not rise"; exit 1 }
          printf "2 ranks: %s: peak P %.4g N/m\n", v, pmax }' "$work/two/$v/series.csv"
done

# 2. One pack, an ensemble on 1 rank and on 2.
for n in 1 2; do
  mkdir -p "$work/e$n"
  cp "$work/two/pack.csv" "$work/e$n/"
done
"$rolldem" run "$scene" --quick --out "$work/e1" --variant psi30 --ensemble 6 --backend serial --quiet 2> "$work/e1.log" \
  || { cat "$work/e1.log"; fail "ensemble on 1 rank"; }
"$mpirun" -np 2 "$rolldem" run "$scene" --quick --out "$work/e2" --variant psi30 --ensemble 6 --backend serial --quiet \
  2> "$work/e2.log" || { cat "$work/e2.log"; fail "ensemble on 2 ranks"; }
python3 - "$work/e1/psi30/ensemble.csv" "$work/e2/psi30/ensemble.csv" <<'PY' || fail "ensembles differ"
import csv, math, sys
rows = [next(csv.DictReader(open(f))) for f in sys.argv[1:]]
(m1, s1, n1), (m2, s2, n2) = [(float(r["peak_mean"]), float(r["peak_sd"]), int(r["packs"])) for r in rows]
se = math.sqrt(s1 * s1 / n1 + s2 * s2 / n2)
print("psi30 peak P: 1 rank %.1f +- %.1f, 2 ranks %.1f +- %.1f N/m (%d members each): difference %.2f standard errors"
      % (m1, s1, m2, s2, n1, abs(m1 - m2) / se))
assert abs(m1 - m2) <= 3 * se, "means differ by more than 3 standard errors"
assert abs(m1 - m2) <= max(s1, s2), "a mean is outside the other's spread"
PY

# 3. Four ranks.
mkdir -p "$work/four"
cp "$work/two/pack.csv" "$work/four/"
"$mpirun" -np 4 "$rolldem" run "$scene" --quick --out "$work/four" --variant psi0 --backend serial --quiet \
  2> "$work/four.log" || { cat "$work/four.log"; fail "4 ranks"; }
grep -q '"ranks_grid": \[4, 1, 1\]' "$work/four/psi0/summary.json" || fail "4 ranks: grid"
[ -s "$work/four/psi0/series.csv" ] || fail "4 ranks: no series.csv"
echo "4 ranks: $(grep -o '"peak_pressure": [0-9.]*' "$work/four/psi0/summary.json")"

# 4. The rolling spheres (examples/rolling_sphere.toml: three spheres apart) on 2 ranks: every
#    probe column bit for bit as on one rank; the sums over ranks (kinetic energy, floor force)
#    within 1e-15 relative (their order of addition differs).
"$rolldem" run "$src/examples/rolling_sphere.toml" --out "$work/rs1" --quiet 2> /dev/null
"$mpirun" -np 2 "$rolldem" run "$src/examples/rolling_sphere.toml" --out "$work/rs2" --quiet \
  2> "$work/rs2.log" || { cat "$work/rs2.log"; fail "rolling spheres on 2 ranks"; }
python3 - "$work/rs1/series.csv" "$work/rs2/series.csv" <<'PY' || fail "rolling spheres differ"
import csv, sys
a, b = [list(csv.reader(open(f))) for f in sys.argv[1:]]
assert a[0] == b[0] and len(a) == len(b), "columns or rows differ"
worst = {}
for ra, rb in zip(a[1:], b[1:]):
    for name, x, y in zip(a[0], ra, rb):
        if x != y:
            x, y = float(x), float(y)
            worst[name] = max(worst.get(name, 0), abs(x - y) / max(abs(x), abs(y)))
probes = [c for c in a[0] if c.startswith("psi")]
assert not any(c in worst for c in probes), "probe columns differ: %s" % worst
assert all(r <= 1e-15 for r in worst.values()), worst
print("rolling spheres on 2 ranks: %d rows, %d probe columns bit for bit; sums within %s"
      % (len(a) - 1, len(probes), ", ".join("%s %.1e" % kv for kv in sorted(worst.items())) or "0"))
PY

# 5. VTK on 2 ranks.
"$rolldem" run "$src/examples/first_scene.toml" --out "$work/fs1" --quiet 2> /dev/null
"$mpirun" -np 2 "$rolldem" run "$src/examples/first_scene.toml" --out "$work/fs2" --quiet \
  2> "$work/fs2.log" || { cat "$work/fs2.log"; fail "first scene on 2 ranks"; }
cmp "$work/fs1/vtk/particles_00000.vtp" "$work/fs2/vtk/particles_00000.vtp" \
  || fail "the VTK frame at t = 0 differs from one rank's"
# The deposit settles a little earlier or later on 2 ranks (chaotic), so the frame count may
# differ; each run's collection lists its own frames, each of all 400 spheres.
python3 - "$work/fs2" <<'PY' || fail "VTK frames on 2 ranks"
import os, re, sys
d = sys.argv[1]
frames = sorted(f for f in os.listdir(d + "/vtk") if f.startswith("particles_"))
listed = re.findall(r'file="vtk/(particles_\d+\.vtp)"', open(d + "/particles.pvd").read())
assert listed == frames and len(frames) > 2, (listed, frames)
for f in frames:
    text = open(os.path.join(d, "vtk", f), encoding="latin-1").read()
    assert int(re.search(r'NumberOfPoints="(\d+)"', text).group(1)) == 400, f
print("VTK on 2 ranks: frame 0 byte-identical to one rank's; %d frames listed, each of 400 points"
      % len(frames))
PY

# 6. Checkpoints across rank counts: the rolling spheres with a checkpoint at t = 1 s of 1.5. A
#    finished run keeps its last real checkpoint as checkpoint.bin.prev beside the finished
#    marker, so putting it back is a crash just after that checkpoint. Written on 2 ranks (the
#    whole form), resumed on 1 and on 4; written on 1 rank (the single-rank form), resumed on 2:
#    every probe column bit for bit as the uninterrupted one-rank run. Written on 2, resumed on 2:
#    series.csv byte-identical to the uninterrupted 2-rank run.
rs="$work/rs_ck.toml"
sed 's/^every = 0.001$/every = 0.001\ncheckpoint_every = 1.0/' "$src/examples/rolling_sphere.toml" > "$rs"
grep -q '^checkpoint_every = 1.0$' "$rs" || fail "could not add checkpoint_every to the rolling spheres"
"$rolldem" run "$rs" --out "$work/ck1" --quiet 2> /dev/null
"$mpirun" -np 2 "$rolldem" run "$rs" --out "$work/ck2" --quiet 2> /dev/null
resume_copy() { # from, to, ranks
  cp -r "$1" "$2"
  mv "$2/checkpoint.bin.prev" "$2/checkpoint.bin"
  local status=0
  if [ "$3" = 1 ]; then
    "$rolldem" run "$rs" --resume "$2" 2> "$2.log" || status=$?
  else
    "$mpirun" -np "$3" "$rolldem" run "$rs" --resume "$2" 2> "$2.log" || status=$?
  fi
  [ "$status" = 0 ] || { cat "$2.log"; fail "$2: resumed on $3 rank(s): exit status $status"; }
  grep -q "resumed rolling_sphere from .* at t = 1.0" "$2.log" || { cat "$2.log"; fail "$2 did not resume at t = 1 s"; }
}
resume_copy "$work/ck2" "$work/ck2to1" 1
resume_copy "$work/ck2" "$work/ck2to4" 4
resume_copy "$work/ck2" "$work/ck2to2" 2
resume_copy "$work/ck1" "$work/ck1to2" 2
cmp "$work/ck2/series.csv" "$work/ck2to2/series.csv" ||
  fail "written on 2 ranks, resumed on 2: series.csv differs from the uninterrupted 2-rank run"
python3 - "$work/ck1/series.csv" "$work/ck2to1/series.csv" "$work/ck2to4/series.csv" \
  "$work/ck1to2/series.csv" <<'PY' || fail "resumed rolling spheres differ"
import csv, sys
ref = list(csv.reader(open(sys.argv[1])))
probes = [i for i, c in enumerate(ref[0]) if c.startswith("psi")]
assert probes
for path in sys.argv[2:]:
    got = list(csv.reader(open(path)))
    assert got[0] == ref[0] and len(got) == len(ref), path + ": columns or rows differ"
    bad = [r for r, (a, b) in enumerate(zip(ref, got)) if any(a[i] != b[i] for i in probes)]
    assert not bad, "%s: probe columns differ from row %d on" % (path, bad[0])
print("checkpoints across rank counts: 2 -> 1, 2 -> 4, 1 -> 2 give %d rows x %d probe columns bit "
      "for bit as one rank; 2 -> 2 byte-identical to 2 ranks" % (len(ref) - 1, len(probes)))
PY

# 7. SIGTERM to mpirun during the quick scene's deposit on 2 ranks: every rank stops at the same
#    step after writing its part of one checkpoint (the largest signal and "due" are agreed over
#    the ranks), no scratch folder is left; resumed on 4 ranks, the pack is finished.
sig="$work/sig"
"$mpirun" -np 2 "$rolldem" run "$scene" --quick --shared-only --out "$sig" --backend serial \
  --quiet 2> "$sig.log" &
pid=$!
while kill -0 "$pid" 2> /dev/null; do
  [ -f "$sig/series.csv" ] && [ "$(wc -l < "$sig/series.csv")" -gt 60 ] && break
  sleep 0.05
done
kill -TERM "$pid" 2> /dev/null || fail "the deposit on 2 ranks ended before the signal"
status=0
wait "$pid" || status=$?
[ "$status" != 0 ] || fail "2 ranks stopped by SIGTERM: exit status 0"
grep -q "stopped by SIGTERM at t = .*: checkpoint" "$sig.log" || { cat "$sig.log"; fail "no checkpoint on SIGTERM"; }
[ -s "$sig/checkpoint.bin" ] || fail "no checkpoint.bin after SIGTERM"
[ ! -f "$sig/pack.csv" ] || fail "the pack was written before the signal"
[ "$(find /tmp -maxdepth 1 -name 'rolldem-rank-*' | wc -l)" = "$before" ] || fail "SIGTERM left a scratch folder in /tmp"
"$mpirun" -np 4 "$rolldem" run "$scene" --quick --shared-only --resume "$sig" --backend serial \
  --quiet 2> "$sig.resume.log" || { cat "$sig.resume.log"; fail "resumed on 4 ranks"; }
grep -q "resumed retaining_wall_quick" "$sig.resume.log" || fail "not resumed on 4 ranks"
[ "$(awk '/^# particles/ { print $3; exit }' "$sig/pack.csv")" -gt 1000 ] || fail "resumed on 4 ranks: no pack"
echo "SIGTERM on 2 ranks: $(grep -o 'stopped by SIGTERM at t = [^:]*' "$sig.log"); resumed on 4 ranks, pack written"
echo "mpi_run: all passed"
