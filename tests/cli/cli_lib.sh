# Shared by the CLI contract scripts (sourced): counters, fail, expect_error. The caller sets
# granjam, out, err, passed and failed.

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
