#!/bin/sh
# Checks C++ layout against .clang-format (clang-format-14): lists every file whose layout
# differs and how many lines clang-format would change in it, then the totals. Exit 0 when
# every file is formatted, 1 when some are not, 2 when clang-format-14 is missing or no file is
# found.
#   tools/check-format.sh              every .cpp/.h/.cpp.in under lib, apps, tests,
#                                      python_bindings
#   tools/check-format.sh FILE...      only these
#   tools/check-format.sh --fix [FILE...]  rewrite them in place instead (the lead's one-off)
set -eu
cd "$(dirname "$0")/.."
FORMAT=${CLANG_FORMAT:-clang-format-14}
if ! command -v "$FORMAT" >/dev/null 2>&1; then
    echo "check-format: $FORMAT not found (Debian package clang-format-14)" >&2
    exit 2
fi
fix=0
if [ "${1:-}" = "--fix" ]; then
    fix=1
    shift
fi
if [ "$#" -eq 0 ]; then
    # find, not git ls-files: the fresh machine of the README's test command has no git, and an
    # empty list would make clang-format read standard input and pass without checking a file.
    set -- $(find lib apps tests python_bindings -type f \
                  \( -name '*.cpp' -o -name '*.h' -o -name '*.cpp.in' \) | LC_ALL=C sort)
    if [ "$#" -eq 0 ]; then
        echo "check-format: no C++ files found under lib, apps, tests, python_bindings" >&2
        exit 2
    fi
fi
if [ "$fix" -eq 1 ]; then
    "$FORMAT" -i --style=file "$@"
    exit 0
fi
# One clang-format process for the whole tree first (1.4 s against 17 s for one per file);
# only when something differs, one per file to say where and how much.
if "$FORMAT" --dry-run -Werror --style=file "$@" 2>/dev/null; then
    echo "check-format: all $# files formatted"
    exit 0
fi
files=0
lines=0
for f in "$@"; do
    n=$("$FORMAT" --style=file --assume-filename="${f%.in}" < "$f" | diff "$f" - | grep -c '^>' || true)
    if [ "$n" -gt 0 ]; then
        echo "$f: $n lines"
        files=$((files + 1))
        lines=$((lines + n))
    fi
done
if [ "$files" -gt 0 ]; then
    echo "check-format: $files of $# files need formatting ($lines lines would change)"
    exit 1
fi
echo "check-format: all $# files formatted"
