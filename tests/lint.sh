#!/usr/bin/env bash
# The house style on the whole tree (CONTRIBUTING.md): clang-format (.clang-format) on every
# C++ file of the checkout, then clang-tidy (.clang-tidy) on every project translation unit of
# build-lint/compile_commands.json (the generated protobuf code left out). Exit 1 on any finding.
#   bash tests/lint.sh [--format-only] [--fix]
# --fix rewrites the files: clang-format -i, and clang-tidy's fixes where a check has one.
# clang-tidy takes about 10 s of CPU per translation unit (Eigen and gRPC headers), so the whole
# tree takes minutes; it is not part of tests/run.sh, whose format check (the CTest test
# clang_format) is the fast half of this script.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
format_only=0 fix=0
for arg in "$@"; do
  case "$arg" in
    --format-only) format_only=1 ;;
    --fix) fix=1 ;;
    *) echo "usage: bash tests/lint.sh [--format-only] [--fix]" >&2; exit 2 ;;
  esac
done
missing=()
command -v clang-format >/dev/null || missing+=(clang-format)
[ "$format_only" = 1 ] || command -v run-clang-tidy >/dev/null || missing+=(clang-tidy)
if [ ${#missing[@]} -gt 0 ]; then
  sudo=; [ "$(id -u)" = 0 ] || sudo=sudo
  $sudo apt-get install -y --no-install-recommends "${missing[@]}" >/dev/null
fi

# Tracked and new (not ignored) files that exist: a change under way may have deleted some.
mapfile -t files < <(git ls-files --cached --others --exclude-standard '*.cc' '*.h' |
  while read -r f; do [ -f "$f" ] && echo "$f"; done)
if [ "$fix" = 1 ]; then
  clang-format -i "${files[@]}"
else
  clang-format --dry-run --Werror "${files[@]}"
fi
echo "clang-format: ${#files[@]} files clean"
[ "$format_only" = 1 ] && exit 0

# A build tree of its own without unity batches, so that compile_commands.json names every source
# file (the main build compiles them 16 to a unit).
cmake -S . -B build-lint -DCMAKE_BUILD_TYPE=Release -DPUMATUNE_UNITY_BUILD=OFF >/dev/null
# The generated protobuf code is made by the build; the tidy run needs its headers.
cmake --build build-lint -j"$(nproc)" --target pumatune_proto >/dev/null
args=(-p build-lint -quiet -j "$(nproc)")
[ "$fix" = 1 ] && args+=(-fix -format)
# Every project source but the generated ones under build/.
run-clang-tidy "${args[@]}" "^$root/(worker|server|client|tests)/.*\.cc$"
echo "clang-tidy: clean"
