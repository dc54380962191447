# Shared by the sweep shell tests: source it, don't run it.

fail() { echo "FAIL: $*"; exit 1; }

# A results.csv without its time_* columns (the tests' rows have no quoted
# cells, so plain comma splitting is enough).
untimed() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) keep[i] = ($i !~ /^time_/) }
           { line = ""; for (i = 1; i <= NF; i++) if (keep[i]) line = line $i ","; print line }' "$1"
}

# expect_exit CODE PATTERN COMMAND...: the command exits with CODE and its
# output matches PATTERN (grep).
expect_exit() {
  local want=$1 pattern=$2 output code
  shift 2
  set +e
  output=$("$@" 2>&1)
  code=$?
  set -e
  if [ "$code" -ne "$want" ] || ! grep -q -- "$pattern" <<< "$output"; then
    fail "'$*' exited $code (want $want) with: $output"
  fi
}
