# Shared by the CLI contract scripts (sourced after `set -u; granjam=$1`): the counters, scratch
# files out and err, a scratch directory work (all removed on exit), fail and expect_error.
python=/usr/bin/python3
passed=0
failed=0
out=$(mktemp)
err=$(mktemp)
work=$(mktemp -d)
trap 'rm -rf "$out" "$err" "$work"' EXIT

fail() { echo "FAIL: $*"; failed=$((failed + 1)); }

# expect_error CODE NEEDLE ARGS...: exit code CODE, one stderr line containing NEEDLE, empty stdout.
expect_error() {
  local code=$1 needle=$2
  shift 2
  "$granjam" "$@" >"$out" 2>"$err"
  local rc=$?
  if [ "$rc" -ne "$code" ]; then fail "'$*' exited $rc, expected $code ($(head -c 300 "$err"))"; return; fi
  if [ "$(wc -l <"$err")" -ne 1 ]; then fail "'$*' printed $(wc -l <"$err") lines on stderr"; return; fi
  if ! grep -q -F -- "$needle" "$err"; then fail "'$*' message lacks '$needle': $(cat "$err")"; return; fi
  if [ -s "$out" ]; then fail "'$*' wrote to stdout on error"; return; fi
  passed=$((passed + 1))
}

# require_program PROGRAM PACKAGE: exit 77 (CTest: skipped) with a message when PROGRAM is missing.
require_program() {
  if ! command -v "$1" >/dev/null 2>&1; then
    echo "SKIP: '$1' (Debian package $2) is not installed; .ci/run installs it with apt-get when it can. Not checked: $3"
    exit 77
  fi
}
