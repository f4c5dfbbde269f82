#!/usr/bin/env bash
# The C++ files formatted with the repository's .clang-format (Debian's clang-format, which
# scripts/install-deps.sh installs).
#   bash scripts/format.sh          reformat every C++ file in place
#   bash scripts/format.sh --check  change nothing; exit 1 naming each file that is not
#                                   formatted (CI runs this)
# The files are the tracked *.cpp and *.hpp, except tests/layers/bad/ (a tree made to break the
# layer rule, whose line numbers its test checks).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-}
case "$mode" in
  ""|--check) ;;
  *) echo "format.sh: unknown argument '$mode' (none, or --check)" >&2; exit 2 ;;
esac
if ! command -v clang-format >/dev/null; then
  echo "format.sh: clang-format is missing: run bash scripts/install-deps.sh" >&2
  exit 2
fi
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' | grep -v '^tests/layers/bad/')
if [ "$mode" = "--check" ]; then
  if ! clang-format --dry-run -Werror "${files[@]}"; then
    echo "format.sh: the files above are not formatted: run bash scripts/format.sh" >&2
    exit 1
  fi
  echo "format.sh: ${#files[@]} C++ files formatted"
else
  clang-format -i "${files[@]}"
fi
