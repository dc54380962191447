#!/usr/bin/env bash
# Checks that every *.h and *.cc under src/ and tests/ is formatted as .clang-format says.
#
#   tests/format/check_format.sh [REPO_DIR]     (default: the repository holding this script)
#
# Exit 0 when every file is formatted, 1 when some are not (clang-format names each file, line
# and the change it wants), 2 when clang-format is missing. CLANG_FORMAT selects the binary
# (default clang-format; the style is written for clang-format 14, Debian 12's). To reformat:
#   clang-format -i $(git ls-files 'src/*.h' 'src/*.cc' 'tests/*.h' 'tests/*.cc')
set -euo pipefail

repo=${1:-$(cd "$(dirname "$0")/../.." && pwd)}
clang_format=${CLANG_FORMAT:-clang-format}
if ! command -v "$clang_format" > /dev/null; then
  echo "check_format.sh: $clang_format not found (apt-get install clang-format)" >&2
  exit 2
fi
cd "$repo"
if [[ ! -f .clang-format ]]; then
  echo "check_format.sh: no .clang-format in $repo" >&2
  exit 2
fi

mapfile -d '' files < <(find src tests -type f \( -name '*.h' -o -name '*.cc' \) -print0 | sort -z)
# One clang-format run over every file (a process per file took 20 s); it reports each place
# that differs as "FILE:LINE:COL: error: code should be clang-formatted".
if report=$("$clang_format" --style=file --dry-run -Werror "${files[@]}" 2>&1); then
  echo "check_format.sh: all ${#files[@]} files formatted"
  exit 0
fi
# The first place that differs in each file, in clang-format's words (file:line:column, the line).
printf '%s\n' "$report" | awk -F: '/: error: / && !seen[$1]++ {print; getline; print}' >&2
unformatted=$(printf '%s\n' "$report" | awk -F: '/: error: / {print $1}' | sort -u | wc -l)
echo "check_format.sh: $unformatted of ${#files[@]} files are not formatted as .clang-format says" >&2
exit 1
