#!/usr/bin/env bash
# check_format.sh: every C++ and C file of the repository against .clang-format (Google style, 100
# columns). Lists the files clang-format would change and exits 1; --fix rewrites them instead.
# Run by ./flip test before the tests.
set -euo pipefail
cd "$(dirname "$0")/.."

fix=0
if [[ "${1:-}" == --fix ]]; then
  fix=1
elif [[ $# -gt 0 ]]; then
  echo "usage: tools/check_format.sh [--fix]" >&2
  exit 2
fi
mapfile -t files < <(git ls-files -co --exclude-standard '*.cpp' '*.hpp' '*.h' '*.c' | sort)
if ((fix)); then
  clang-format -i "${files[@]}"
  echo "check_format: formatted ${#files[@]} files"
  exit 0
fi
# One clang-format for all files: it names each file it would change in its diagnostics.
mapfile -t bad < <(clang-format --dry-run "${files[@]}" 2>&1 |
  sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: warning: code should be clang-formatted.*/\1/p' | sort -u)
if ((${#bad[@]} > 0)); then
  echo "check_format: ${#bad[@]} file(s) differ from .clang-format (tools/check_format.sh --fix):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files match .clang-format"
