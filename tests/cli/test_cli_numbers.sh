#!/usr/bin/env bash
# How the command line reads numbers: every spelling of infinity for --mu and none of overflow,
# NaN or a negative; subnormal and negative-zero friction; seeds above 2^64 - 1 refused instead of
# saturated; --threads bounded; impact speeds the positions cannot resolve, and a tangential
# velocity that carries the grains past each other, refused with the option named; a mistyped
# subcommand and a directory for a campaign file named as such.
# Usage: test_cli_numbers.sh PATH/TO/granjam
set -u
granjam=$1
source "$(dirname "$0")/cli_lib.sh"

# mu as the theory reads it back: inf in every spelling, -0 as 0, a subnormal as itself.
for spelling in inf INF Inf +inf infinity Infinity +INFINITY 1e-310 -0 0.3; do
  if "$granjam" theory --dim 3 --kappa 3.43 --json --mu="$spelling" >"$out" 2>"$err" &&
    $python -c '
import json, math, sys
text, mu = sys.argv[2], json.load(open(sys.argv[1]))["mu"]
if "inf" in text.lower():
    assert mu == "inf", mu
else:
    assert mu == float(text) and math.copysign(1.0, mu) == 1.0, mu
' "$out" "$spelling"; then
    passed=$((passed + 1))
  else
    fail "--mu $spelling: $(cat "$err") $(head -c 200 "$out")"
  fi
done
for bad in 1e400 nan -inf -1 "0.3 " 0x; do
  expect_error 2 "--mu" theory --dim 3 --kappa 3.43 --mu="$bad"
done

# Seeds: 2^64 - 1 is the largest; above it the conversion saturated and two seeds named one run.
expect_error 2 "--seed" simulate --seed 18446744073709551616
expect_error 2 "--seed" simulate --seed 99999999999999999999
expect_error 2 "--seed" pack --n 100 --pressure 1e5 --seed 000018446744073709551616 -o "$work/p.h5"
if "$granjam" pack --n 100 --pressure 1e5 --seed 18446744073709551615 -o "$work/p.h5" --check >"$out" 2>"$err"; then
  passed=$((passed + 1))
else
  fail "pack --seed 2^64-1 --check: $(cat "$err")"
fi

# --threads: at most 8 per core.
expect_error 2 "--threads" pack --n 100 --pressure 1e5 --threads 100000000 -o "$work/p.h5" --check
expect_error 2 "--threads" simulate --n 100 --threads 100000

# impact: the Hertz peak overlap must be resolvable and below half the radius; a tangential
# velocity that parts the grains in a step is no collision.
expect_error 2 "--normal-velocity" impact --normal-velocity 1e-300
expect_error 2 "--normal-velocity" impact --normal-velocity 1e5
expect_error 2 "--tangential-velocity" impact --tangential-velocity 1e8 --mu 0.5
# An empty output path is called one (it was "directory '.' does not exist").
expect_error 2 "--output: must name a file (got '')" pack --n 100 --pressure 1e5 -o ""
# A mistyped subcommand is named; a directory given as a campaign file is called one.
expect_error 2 "unknown subcommand 'pakc'" pakc --n 100
expect_error 2 "is a directory" sweep "$work"
[ -e "$work/p.h5" ] && fail "a refused or checked run wrote '$work/p.h5'" || passed=$((passed + 1))

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
