#!/usr/bin/env bash
# clang-format (the repository's .clang-format) over every tracked C++ source.
#   bash scripts/format.sh          check: lists the files that differ, exit 1 if any
#   bash scripts/format.sh --fix    rewrite them in place
# Formatting depends on the clang-format version: this is Debian 12's (14); scripts/test.sh
# installs it when it is missing (as root).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
tool=$(command -v clang-format-14 || command -v clang-format || true)
if [ -z "$tool" ]; then
  echo "[format] clang-format not found (apt-get install clang-format)" >&2
  exit 2
fi
mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
if [ "${1:-}" = --fix ]; then
  "$tool" -i "${files[@]}"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  "$tool" --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "[format] ${#bad[@]} file(s) not formatted with $("$tool" --version | head -1):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  echo "[format] run: bash scripts/format.sh --fix" >&2
  exit 1
fi
echo "[format] ${#files[@]} files formatted"
