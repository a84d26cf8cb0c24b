#!/usr/bin/env bash
# Bad input through the command line: every broken scene of tests/scenes/bad (syntax errors,
# wrong types, unknown keys, missing materials, nonsense values, overlapping or out-of-box
# particles, empty scenes, counts that cannot fit in memory, ...) makes `rolldem run` exit with
# status 2, print "error: FILE:LINE:COL: key: what" (the file's "# expect:" text, at its
# "# at:" place), and write nothing: the output folder is not even created.
# (test_scene checks the same corpus through the parser API; this checks what a user sees.)
set -euo pipefail
rolldem=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

n=0
for file in "$src"/tests/scenes/bad/*.toml; do
  name=$(basename "$file" .toml)
  expect=$(sed -n '1s/^# expect: //p' "$file")
  [ -n "$expect" ] || fail "$name: first line must be '# expect: ...'"
  prefix="error: $file:"
  at=$(sed -n '2,3s/^# at: //p' "$file")
  [ -z "$at" ] || prefix+="$at: "
  flags=()
  if sed -n '2,3p' "$file" | grep -qx '# quick'; then flags+=(--quick); fi
  set +e
  "$rolldem" run "$file" "${flags[@]}" --out "$out/$name" --backend serial --quiet 2>"$out/err" >/dev/null
  rc=$?
  set -e
  [ "$rc" = 2 ] || { cat "$out/err" >&2; fail "$name: exit status $rc, not 2"; }
  first=$(head -n 1 "$out/err")
  [[ "$first" == "$prefix"* ]] || fail "$name: message does not start with '$prefix': $first"
  grep -qF -- "$expect" "$out/err" || fail "$name: message lacks '$expect': $first"
  [ ! -e "$out/$name" ] || fail "$name: the output folder was created"
  n=$((n + 1))
done
[ "$n" -ge 180 ] || fail "only $n bad scenes"

# A backend this build lacks: exit 2, a message that says which are built (and, for CUDA, how
# to get it), nothing written; `rolldem --version` lists the same backends.
backends=$("$rolldem" --version | sed -n 's/^Kokkos [0-9.]*; backends: //p')
[ -n "$backends" ] || fail "--version lists no backends"
for b in cuda hip; do
  case ", $backends," in *", $b,"*) continue ;; esac
  set +e
  "$rolldem" run "$src/examples/rolling_sphere.toml" --backend "$b" --out "$out/$b" 2>"$out/err" >/dev/null
  rc=$?
  set -e
  [ "$rc" = 2 ] || fail "--backend $b: exit status $rc, not 2"
  grep -qF "(built in: " "$out/err" || fail "--backend $b: no list of the built backends: $(cat "$out/err")"
  [ "$b" != cuda ] || grep -qF "built without the CUDA backend" "$out/err" || fail "--backend cuda: $(cat "$out/err")"
  [ ! -e "$out/$b" ] || fail "--backend $b: the output folder was created"
done
echo "$n bad scenes: exit status 2, message naming the place, nothing written"
