#!/usr/bin/env bash
# Command-line contract of granjam analyze and granjam reproduce: tables and summary.json from
# real (tiny) packings, bad input exits 2 with one line naming the option or file and writes
# nothing; reproduce lists its recipe and refuses bad options before any work.
# Usage: test_cli_analysis.sh PATH/TO/granjam
set -u
granjam=$1
source "$(dirname "$0")/cli_lib.sh"

# Three small packings: two at mu = 0.3, one at mu = inf (3D), one 2D.
for spec in "0.3 1" "0.3 2" "inf 1"; do
  set -- $spec
  "$granjam" pack --n 120 --mu "$1" --seed "$2" --pressure 1e6 --quiet --threads 1 -o "$work/p_$1_$2.h5" >/dev/null ||
    fail "pack mu=$1 seed=$2"
done
"$granjam" pack --dim 2 --n 120 --mu 0.3 --pressure 100 --quiet --threads 1 -o "$work/disks.h5" >/dev/null || fail "pack 2D"

if "$granjam" analyze "$work"/p_*.h5 --out "$work/an" --json >"$out" 2>"$err" &&
  $python -c '
import csv, json, math, os, sys
j = json.load(open(sys.argv[1])); d = sys.argv[2]
assert j == json.load(open(os.path.join(d, "summary.json")))
assert j["dim"] == 3 and [g["name"] for g in j["groups"]] == ["mu_0.3", "mu_inf"], j["groups"]
assert j["kappa_inf"]["source"] == "measured at mu = inf"
g = j["groups"][0]
assert g["mu"] == 0.3 and len(g["packings"]) == 2 and g["error_method"] == "jackknife over 2 packings"
k = g["fits"]["kappa"]; assert k["value"] > 1 and k["error"] > 0, k
assert j["groups"][1]["error_method"].startswith("bootstrap")
assert j["groups"][1]["mu"] == "inf" and j["groups"][1]["fits"]["sliding_fraction"]["0.001"]["value"] == 0
for name in ["force_ratio", "normal_force", "tangential_force", "joint_force", "force_angle", "angle_cumulative"]:
    rows = list(csv.DictReader(open(os.path.join(d, "mu_0.3", name + ".csv"))))
    assert rows, name
# The densities of P(f_n) integrate to the fraction of contacts inside the bins (<= 1).
rows = list(csv.DictReader(open(os.path.join(d, "mu_0.3", "normal_force.csv"))))
total = sum(float(r["density"]) * (float(r["f_n_hi"]) - float(r["f_n_lo"])) for r in rows)
assert 0.9 < total <= 1 + 1e-12, total
c = list(csv.DictReader(open(os.path.join(d, "coordination.csv"))))
assert [r["mu"] for r in c] == ["0.29999999999999999", "inf"], c
' "$out" "$work/an"; then
  passed=$((passed + 1))
else
  fail "analyze --json: $(cat "$err") $(head -c 300 "$out")"
fi
# Two values of mu that agree to six digits are two groups with two folders: each folder holds its
# own packing's contacts (with '{:g}' names the second group's tables overwrote the first's).
cp "$work/p_0.3_1.h5" "$work/close_a.h5"
cp "$work/p_0.3_2.h5" "$work/close_b.h5"
if $python -c '
import h5py, sys
with h5py.File(sys.argv[1], "r+") as f:
    f.attrs["mu"] = 0.3000001
' "$work/close_b.h5" && "$granjam" analyze "$work/close_a.h5" "$work/close_b.h5" --out "$work/an_close" --json >"$out" 2>"$err" &&
  $python -c '
import csv, json, os, sys
j, d = json.load(open(sys.argv[1])), sys.argv[2]
names = [g["name"] for g in j["groups"]]
assert names == ["mu_0.3", "mu_0.3000001"], names
for name, path in zip(names, sys.argv[3:]):
    g = j["groups"][names.index(name)]
    assert [p["file"] for p in g["packings"]] == [path], g["packings"]
    rows = list(csv.DictReader(open(os.path.join(d, name, "normal_force.csv"))))
    counted = sum(int(float(r["count"])) for r in rows)
    # the force bins end at f_n = 6 <F_n>: a few backbone contacts of the group may lie beyond
    assert 0.95 * g["packings"][0]["backbone_contacts"] <= counted <= g["packings"][0]["backbone_contacts"], (name, counted)
' "$out" "$work/an_close" "$work/close_a.h5" "$work/close_b.h5"; then
  passed=$((passed + 1))
else
  fail "analyze of two close mu: $(cat "$err") $(head -c 300 "$out")"
fi
# The same inputs give the same bits.
"$granjam" analyze "$work"/p_*.h5 --out "$work/an2" >/dev/null 2>&1
if cmp -s "$work/an/mu_0.3/force_ratio.csv" "$work/an2/mu_0.3/force_ratio.csv" &&
  [ "$(grep -v granjam_version "$work/an/summary.json")" = "$(grep -v granjam_version "$work/an2/summary.json")" ]; then
  passed=$((passed + 1))
else
  fail "analyze is not reproducible"
fi

touch "$work/not_a_packing.h5" "$work/plain_file"
expect_error 2 "packings" analyze --out "$work/bad"
expect_error 2 "--out" analyze "$work/p_0.3_1.h5"
expect_error 2 "missing.h5" analyze "$work/missing.h5" --out "$work/bad"
expect_error 2 "not_a_packing.h5" analyze "$work/not_a_packing.h5" --out "$work/bad"
expect_error 2 "disks.h5" analyze "$work/p_0.3_1.h5" "$work/disks.h5" --out "$work/bad"
expect_error 2 "--out" analyze "$work/p_0.3_1.h5" --out "$work/plain_file"
expect_error 2 "--out" analyze "$work/p_0.3_1.h5" --out /nonexistent/dir/an
expect_error 2 "--kappa-inf" analyze "$work/p_0.3_1.h5" --out "$work/bad" --kappa-inf 0
expect_error 2 "--bootstrap" analyze "$work/p_0.3_1.h5" --out "$work/bad" --bootstrap -1
expect_error 2 "--sliding-tolerance" analyze "$work/p_0.3_1.h5" --out "$work/bad" --sliding-tolerance 1.5
expect_error 2 "--sliding-tolerance" analyze "$work/p_0.3_1.h5" --out "$work/bad" --sliding-tolerance 0.001,0.0010000001
expect_error 2 "--bootstrap" analyze "$work/p_0.3_1.h5" --out "$work/bad" --bootstrap 100000
expect_error 2 "given twice" analyze "$work/p_0.3_1.h5" "$work/./p_0.3_1.h5" --out "$work/bad"
# A packing that is not static (the last state of a pack run that hit --max-steps) is refused,
# and analysed on request.
cp "$work/p_0.3_1.h5" "$work/not_static.h5"
$python -c '
import h5py, numpy, sys
with h5py.File(sys.argv[1], "r+") as f:
    f.attrs["static_reached"] = numpy.int64(0)
' "$work/not_static.h5" || fail "could not write static_reached = 0"
expect_error 2 "not_static.h5" analyze "$work/not_static.h5" --out "$work/bad"
if "$granjam" analyze "$work/not_static.h5" --include-not-static --out "$work/an_not_static" >/dev/null 2>"$err"; then
  passed=$((passed + 1))
else
  fail "analyze --include-not-static: $(cat "$err")"
fi
expect_error 2 "--angle-bins" analyze "$work/p_0.3_1.h5" --out "$work/bad" --angle-bins 0
expect_error 2 "--rattler-min-contacts" analyze "$work/p_0.3_1.h5" --out "$work/bad" --rattler-min-contacts 0
if [ -e "$work/bad" ]; then fail "analyze wrote '$work/bad' on bad input"; else passed=$((passed + 1)); fi

# reproduce: the quick recipe's packings, and its option checks.
if "$granjam" reproduce --out "$work/rq" --dry-run >"$out" 2>"$err" && [ "$(grep -c -- '--jamming' "$out")" -ge 20 ] &&
  grep -q -- "--dim 2" "$out"; then
  passed=$((passed + 1))
else
  fail "reproduce --dry-run: $(cat "$err") $(head -c 300 "$out")"
fi
expect_error 2 "--scale" reproduce --out "$work/rq" --scale huge
expect_error 2 "--threads" reproduce --out "$work/rq" --threads 0
expect_error 2 "--out" reproduce --out "$work/plain_file"
expect_error 2 "--out" reproduce --out /nonexistent/dir/rq
expect_error 2 "--scripts" reproduce --out "$work/rq" --scripts "$work"
expect_error 2 "--python" reproduce --out "$work/rq" --python /bin/false
if [ -e "$work/rq" ]; then fail "reproduce created '$work/rq'"; else passed=$((passed + 1)); fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
