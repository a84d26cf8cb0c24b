#!/usr/bin/env bash
# A scene with [[variants]] reuses the pack its output folder holds when the packing stages are
# unchanged (the pack's "# recipe" line), and packs again when they changed, with --repack, or
# when the pack has no recipe. Uses the small tests/scenes/resume.toml (Serial backend).
set -euo pipefail
rolldem=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cp "$src/tests/scenes/resume.toml" "$work/scene.toml"
pack() { "$rolldem" run "$work/scene.toml" --backend serial --quiet --shared-only --out "$work/out" "$@" 2>&1; }
reused() { grep -q "reusing the pack" <<<"$1"; }

log=$(pack)
reused "$log" && fail "first run reused a pack that did not exist"
grep -q '^# recipe [0-9a-f]\{16\}$' "$work/out/pack.csv" || fail "the pack has no recipe line"
cp "$work/out/pack.csv" "$work/first.csv"

log=$(pack)
reused "$log" || fail "unchanged scene: the pack was made again"
cmp -s "$work/out/pack.csv" "$work/first.csv" || fail "reusing changed the pack"

# A change after the pack (the push's wall speed) and a comment: still the same pack.
sed -i 's/^wall_velocity = \[-0.05, 0.0, 0.0\]/wall_velocity = [-0.1, 0.0, 0.0]/' "$work/scene.toml"
grep -q 'wall_velocity = \[-0.1, 0.0, 0.0\]' "$work/scene.toml" || fail "the test's edit did not apply"
echo "# a comment" >>"$work/scene.toml"
log=$(pack)
reused "$log" || fail "a push-only change made the pack again"

# --resume of that folder: nothing of the packing stages to continue (the reuse removed their
# checkpoint of the older file), so the matching pack is reused, not refused.
log=$("$rolldem" run "$work/scene.toml" --backend serial --quiet --shared-only --resume "$work/out" 2>&1) ||
  fail "--resume after a reuse failed: $log"
reused "$log" || fail "--resume after a reuse did not reuse the pack"

log=$(pack --repack)
reused "$log" && fail "--repack reused the pack"
cmp -s "$work/out/pack.csv" "$work/first.csv" || fail "packing again gave another pack"

# A change in a packing stage: packed again, and the new pack has another recipe.
sed -i 's/^remove_above = 0.01$/remove_above = 0.009/' "$work/scene.toml"
grep -q '^remove_above = 0.009$' "$work/scene.toml" || fail "the test's edit did not apply"
log=$(pack)
reused "$log" && fail "a changed packing stage reused the old pack"
[ "$(grep '^# recipe' "$work/out/pack.csv")" != "$(grep '^# recipe' "$work/first.csv")" ] ||
  fail "the recipe did not change with the packing stage"

# A pack without a recipe line (older versions) is made again.
sed -i '/^# recipe /d' "$work/out/pack.csv"
log=$(pack)
reused "$log" && fail "a pack without a recipe was reused"
echo "pack reuse: ok"
