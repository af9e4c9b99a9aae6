#!/usr/bin/env bash
# The executable's OpenMP wait policy (apps/granjam/openmp_spin.hpp, docs/benchmarks.md "OpenMP on
# a shared machine"): with none of GOMP_SPINCOUNT, OMP_WAIT_POLICY and their _ALL forms set,
# granjam starts itself again with GOMP_SPINCOUNT=1000; a setting of the user's is kept and no
# second start happens. libgomp prints the settings it read at each start under
# OMP_DISPLAY_ENV=VERBOSE (GCC 13 and later prefix the lines with "[host] ").
# Usage: test_openmp_spin.sh PATH/TO/granjam
set -u
granjam=$1
source "$(dirname "$0")/cli_lib.sh"

# display ENV...: libgomp's display of its settings at every start of `granjam --version`.
display() {
  env -u GOMP_SPINCOUNT -u GOMP_SPINCOUNT_ALL -u OMP_WAIT_POLICY -u OMP_WAIT_POLICY_ALL OMP_DISPLAY_ENV=VERBOSE \
    "$@" "$granjam" --version 2>&1
}
# spin_counts ENV...: the GOMP_SPINCOUNT values libgomp displayed, one per start, in order.
spin_counts() {
  display "$@" | sed -n "s/^ *\(\[host\] \)\{0,1\}GOMP_SPINCOUNT = '\([0-9]*\)'.*/\2/p" | tr '\n' ' '
}

if ! display | grep -q "OPENMP DISPLAY ENVIRONMENT"; then
  echo "SKIP: the OpenMP runtime displays no settings under OMP_DISPLAY_ENV (not GNU libgomp); granjam leaves its wait policy alone"
  exit 77
fi
# Two starts: libgomp's own count at the first (300000 on most CPUs), then 1000 at the second.
default=$(spin_counts)
if [ "$(wc -w <<<"$default")" -eq 2 ] && [ "$(awk '{print $2}' <<<"$default")" = 1000 ]; then passed=$((passed + 1)); else
  fail "default start: spin counts '$default', expected two starts, the second with 1000"; fi
user=$(spin_counts GOMP_SPINCOUNT=5)
if [ "$user" = "5 " ]; then passed=$((passed + 1)); else fail "GOMP_SPINCOUNT=5: spin counts '$user', expected one start with '5 '"; fi
active=$(spin_counts OMP_WAIT_POLICY=ACTIVE)
if [ "$(wc -w <<<"$active")" -eq 1 ] && [ "$active" != "1000 " ]; then passed=$((passed + 1)); else
  fail "OMP_WAIT_POLICY=ACTIVE: spin counts '$active', expected one start with libgomp's active count"; fi
all=$(spin_counts OMP_WAIT_POLICY_ALL=PASSIVE)
if [ "$(wc -w <<<"$all")" -eq 1 ]; then passed=$((passed + 1)); else
  fail "OMP_WAIT_POLICY_ALL=PASSIVE: spin counts '$all', expected one start"; fi

# Arguments, output and exit codes pass through the second start unchanged.
env -u GOMP_SPINCOUNT -u OMP_WAIT_POLICY "$granjam" theory --dim 3 --mu 0.3 --kappa 3.76 --json >"$work/restarted.json" 2>"$err" ||
  fail "theory after the restart: $(cat "$err")"
GOMP_SPINCOUNT=1000 "$granjam" theory --dim 3 --mu 0.3 --kappa 3.76 --json >"$work/direct.json" 2>"$err" ||
  fail "theory without the restart: $(cat "$err")"
if [ -s "$work/direct.json" ] && cmp -s "$work/restarted.json" "$work/direct.json"; then passed=$((passed + 1)); else
  fail "theory output differs between the restarted and the direct start"; fi
unset GOMP_SPINCOUNT OMP_WAIT_POLICY
expect_error 2 "--phi-init" pack --dim 3 --n 300 --phi-init 0.9 -o "$work/p.h5"
[ -e "$work/p.h5" ] && fail "a refused pack left $work/p.h5"

echo "openmp spin: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
