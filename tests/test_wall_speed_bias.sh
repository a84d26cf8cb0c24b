#!/usr/bin/env bash
# scripts/wall_speed_bias.sh on hand-made tables: the converged speed (every halving below it
# within the larger sd), the bias against the slowest speed, and the cases it must not guess
# (another scene, a speed not in the table).
#   bash tests/test_wall_speed_bias.sh SOURCE_DIR
set -euo pipefail
src=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
echo '{ "scene": "box", "steps": 1 }' > "$tmp/summary.json"
cat > "$tmp/fig5_ensemble.csv" <<'EOF'
variant,model,psi_deg,wall_speed,packs,peak_mean,peak_sd,peak_displacement_mean,jitter_m,members
a,cdt,30,0.1,3,100,1,0.001,0,independent
b,epsd,30,0.1,3,100,1,0.001,0,independent
c,cdt,0,0.1,3,10,1,0.001,0,independent
d,cdt,30,0.3,3,100,1,0.001,0,independent
f,cdt,0,0.1,3,10,1,0.001,0,independent
EOF
# a: 0.1 -> 0.05 moves by 3 sd, then within 1 sd twice: converged at and below 0.05, bias +10 %.
# b: the last halving moves by 2 sd: not converged. c: another scene's rows only.
# d: its speed is not in the table. b's members peak at the push's end at the run's speed.
# f (psi = 0): the table holds a study of its own model and, first, one of another: its own.
cat > "$tmp/table.csv" <<'EOF'
scene,variant,model,wall_speed,packs,members,distance,peak_mean,peak_sd,peak_displacement_mean,study
box,a,cdt,0.05,5,independent,0.004,94,2,0.001,t
box,a,cdt,0.1,5,independent,0.004,100,1,0.001,t
box,a,cdt,0.025,5,independent,0.004,92.5,2,0.001,t
box,a,cdt,0.0125,5,independent,0.004,90.9,1.5,0.001,t
box,b,epsd,0.1,5,independent,0.004,100,4,0.0039,t
box,b,epsd,0.05,5,independent,0.004,102,4,0.001,t
box,b,epsd,0.025,5,independent,0.004,110,4,0.001,t
other,c,cdt,0.1,5,independent,0.004,10,1,0.001,t
box,d,cdt,0.1,5,independent,0.004,100,1,0.001,t
box,d,cdt,0.05,5,independent,0.004,100,1,0.001,t
box,f,epsd,0.1,5,independent,0.004,50,1,0.001,other_model
box,f,cdt,0.1,5,independent,0.004,10,1,0.001,own_model
EOF
outp=$(bash "$src/scripts/wall_speed_bias.sh" "$tmp" "$tmp/table.csv")
echo "$outp"
section() { echo "$outp" | awk -v v="$1" '/^wall speed, / { on = index($0, "wall speed, " v " ") == 1 } on'; }
section a | grep -q "0.1 -> 0.05 m/s: -6.0 % (-3.0 sd)" || fail "a: first halving"
section a | grep -q "converged at and below 0.05 m/s" || fail "a: converged speed"
section a | grep -q "bias of V = 0.1 m/s against 0.0125 m/s: +10.0 %" || fail "a: bias"
section b | grep -q "not converged down to 0.025 m/s" || fail "b: not converged"
section b | grep -q "bias of V = 0.1 m/s against 0.025 m/s: -9.1 %" || fail "b: bias"
section b | grep -q "peak at 3.90 mm on average of a 4.00 mm push" || fail "b: the peak at the push's end"
section b | grep -q "0.1 m/s 100.0 +- 4.0 (at the push's end); 0.05 m/s 102.0 +- 4.0;" || fail "b: the end marker"
section a | grep -q "push:" && fail "a: its peaks are not at the push's end"
section c | grep -q "not measured on box" || fail "c: another scene's rows were used"
section d | grep -q "speed was not measured" || fail "d: an unmeasured speed got a bias"
section d | grep -q "bias of" && fail "d: an unmeasured speed got a bias"
section f | grep -q "study own_model" || fail "f: another model's psi = 0 study was taken"
section f | grep -q "only 0.1 m/s measured: no halving" || fail "f: one speed judged as not converged"
# No ensemble run: the single pushes' folders instead, their speed off the moved wall's last two
# series rows (w moves, f does not), their model off the kernel's name; members' own deposits
# (pack_1) are not pushes. e has no rolling resistance: the table's psi = 0 rows name a model.
rm "$tmp/fig5_ensemble.csv"
push() { # push DIR ROLLING PEAK: a single push at 0.1 m/s after a slower start
  mkdir -p "$tmp/$1"
  printf '{\n  "scene": "box/%s",\n  "kernel": "contact<friction=on,damping=on,rolling=%s,walls=moving>",\n  "peak_pressure": %s,\n  "peak_displacement": 0.001,\n  "steps": 3\n}\n' \
    "$1" "$2" "$3" > "$tmp/$1/summary.json"
  printf 't,f.disp,w.disp,w.P\n0,0,0,1\n0.01,0,0.0005,2\n0.02,0,0.0015,3\n' > "$tmp/$1/series.csv"
}
push a cdt 100
push e none 10
push pack_1 cdt 100
echo "box,e,cdt,0.1,5,independent,0.004,10,1,0.001,t" >> "$tmp/table.csv"
echo "box,e,cdt,0.05,5,independent,0.004,8,1,0.001,t" >> "$tmp/table.csv"
outp=$(bash "$src/scripts/wall_speed_bias.sh" "$tmp" "$tmp/table.csv")
echo "$outp"
echo "$outp" | grep -q "no ensemble run; the single pushes" || fail "single pushes: not said"
section a | grep -q "wall speed, a (CDT) at V = 0.1 m/s: measured" || fail "single a: its speed or model"
section a | grep -q "bias of V = 0.1 m/s against 0.0125 m/s: +10.0 %" || fail "single a: bias"
section e | grep -q "wall speed, e (no rolling resistance) at V = 0.1 m/s: measured" ||
  fail "single e: the psi = 0 rows not found"
section e | grep -q "bias of V = 0.1 m/s against 0.05 m/s: +25.0 %" || fail "single e: bias"
echo "$outp" | grep -q "pack_1" && fail "a member's deposit was taken for a push"
# Neither: says so, exit 0.
rm -r "$tmp/a" "$tmp/e"
bash "$src/scripts/wall_speed_bias.sh" "$tmp" "$tmp/table.csv" | grep -q "no ensemble run" ||
  fail "no fig5_ensemble.csv"
echo "wall_speed_bias: ok"
