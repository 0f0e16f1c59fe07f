#!/usr/bin/env bash
# Checks or applies the tree's C++ formatting (.clang-format at the root) on every tracked C++ file.
#
#   tests/style/format.sh --check   exit 1 and list the files clang-format would change (tests/ci.sh runs this)
#   tests/style/format.sh --fix     format those files in place
#
# The files: the tracked .h/.cpp under app/, renderer/, tests/ and third_party/, and the C++/GLSL bridge headers
# shaders/shared/*.h. GLSL is left out (see .clang-format). The rules were set with Debian 12's clang-format 14
# (./setup.sh installs it); another major version may format some lines differently, so the script says when it
# runs a different one. CLANG_FORMAT names another binary (default: clang-format on PATH).
set -euo pipefail
cd "$(dirname "$0")/../.."

usage() { echo "usage: $0 --check | --fix" >&2; exit 2; }
[[ $# -eq 1 ]] || usage
mode=$1
[[ "$mode" == --check || "$mode" == --fix ]] || usage

cf=${CLANG_FORMAT:-clang-format}
if ! command -v "$cf" >/dev/null; then
    echo "format.sh: $cf not found (./setup.sh installs Debian 12's clang-format 14)" >&2
    exit 1
fi
version=$("$cf" --version)
if [[ ! "$version" =~ version\ 14\. ]]; then
    echo "format.sh: note: the rules were set with clang-format 14; this is: $version" >&2
fi

mapfile -t files < <(git ls-files -- 'app/*.h' 'app/*.cpp' 'renderer/*.h' 'renderer/*.cpp' 'tests/*.h' \
    'tests/*.cpp' 'third_party/*.h' 'third_party/*.cpp' 'shaders/shared/*.h')
existing=()
for f in "${files[@]}"; do [[ -f "$f" ]] && existing+=("$f"); done
[[ ${#existing[@]} -gt 0 ]] || { echo "format.sh: no C++ files found (not a git checkout?)" >&2; exit 1; }

if [[ "$mode" == --fix ]]; then
    printf '%s\0' "${existing[@]}" | xargs -0 -n 32 "$cf" -i --style=file
    echo "format.sh: formatted ${#existing[@]} files"
    exit 0
fi

# --check: clang-format reports each violation as FILE:LINE:COL: error: code should be clang-formatted.
rc=0
out=$(printf '%s\0' "${existing[@]}" | xargs -0 -n 32 "$cf" --dry-run --Werror --style=file 2>&1) || rc=$?
# (the quoted source lines that follow are dropped by keeping only names of the files checked).
unformatted=$(sed -nE 's/^(.*):[0-9]+:[0-9]+: error: code should be clang-formatted.*/\1/p' <<<"$out" |
    grep -Fx -f <(printf '%s\n' "${existing[@]}") | sort -u || true)
if [[ $rc -ne 0 && -z "$unformatted" ]]; then
    echo "format.sh: $cf failed:" >&2
    head -n 20 <<<"$out" >&2
    exit 1
fi
if [[ -n "$unformatted" ]]; then
    count=$(printf '%s\n' "$unformatted" | wc -l)
    echo "format.sh: $count of ${#existing[@]} C++ files are not clang-formatted (fix: tests/style/format.sh --fix):" >&2
    sed 's/^/  /' <<<"$unformatted" >&2
    exit 1
fi
echo "format.sh: all ${#existing[@]} C++ files are clang-formatted"
