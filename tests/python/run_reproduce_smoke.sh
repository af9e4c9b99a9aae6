#!/usr/bin/env bash
# granjam reproduce end to end on the smoke recipe (docs/reproduce.md): 6 tiny jamming packings
# (3D and 2D, one more N for the finite-size table), their analyses, the figures and report.md with the paper-against-measurement table;
# then a second run that must reuse every packing, and a killed run that must resume.
# Usage: run_reproduce_smoke.sh GRANJAM_BINARY. Exits 77 (skipped) when /usr/bin/python3 lacks
# numpy or matplotlib. About a minute on 2 cores.
set -u
granjam=$1
python=/usr/bin/python3
"$python" -c "import numpy, matplotlib" 2>/dev/null || { echo "numpy/matplotlib missing: skipped"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
fail() { echo "FAIL: $*"; status=1; }

"$granjam" reproduce --scale smoke --out "$work/r" --jobs 2 --quiet || fail "reproduce exited $?"
report="$work/r/report.md"
[ -s "$report" ] || fail "no report.md"
for needle in "| kappa_inf | 3 |" "| kappa_inf | 2 |" "### z_c(mu) and S(mu): d3_phi0.55" "### z_c(mu) and S(mu): d2_phi0.70" \
  "stretched exponent of P_0(f_n)" "- alpha: theory 0.667" "6 of 6 packings done" "### Finite size: z_c and phi_c against N" "| 150 | 0 | 1 |" "S measured for eps_s = 0.001 / 1e-06 / 0.01"; do
  grep -q -F -- "$needle" "$report" || fail "report lacks '$needle'"
done
# Every figure the report shows exists and is not empty.
grep -o '](figures/[^)]*)' "$report" | sed 's/](//; s/)$//' >"$work/figs"
[ "$(wc -l <"$work/figs")" -ge 4 ] || fail "report shows $(wc -l <"$work/figs") figures"
while read -r f; do [ -s "$work/r/$f" ] || fail "figure $f missing"; done <"$work/figs"
# Both mu = 0 rows (3D, 2D) carry a measured z_c, not "not determined".
[ "$(grep -c -E '^\| 0 \| 1 \| [0-9.]+ \|' "$report")" -eq 2 ] || fail "no z_c rows for mu = 0: $(grep '^| 0 |' "$report")"

# A second run reuses every packing.
before=$(stat -c %Y "$work/r/packings/"*.h5 | sort | md5sum)
"$granjam" reproduce --scale smoke --out "$work/r" --jobs 2 2>"$work/log2" || fail "second run exited $?"
grep -q "6 of 6 packings already done" "$work/log2" || fail "second run did not reuse: $(head -3 "$work/log2")"
[ "$(stat -c %Y "$work/r/packings/"*.h5 | sort | md5sum)" = "$before" ] || fail "second run rewrote packings"

# An analysis newer than its packings but made from fewer of them (a sweep unit marked done late
# keeps its old file time; so does a directory copied with rsync -a) is redone, not kept for its
# time alone: the report counted packings that its analysis never read.
summary=$(ls "$work/r/analysis/"*/summary.json | head -1)
"$python" - "$summary" <<'PY' || fail "could not edit $summary"
import json, sys
path = sys.argv[1]
s = json.load(open(path))
g = next(g for g in s["groups"] if len(g["packings"]) > 0)
g["packings"] = g["packings"][:-1]
json.dump(s, open(path, "w"))
PY
touch "$summary"
"$granjam" reproduce --scale smoke --out "$work/r" --jobs 2 --no-figures 2>"$work/log3" || fail "third run exited $?"
grep -q "analysing $(basename "$(dirname "$summary")")" "$work/log3" || fail "an analysis that missed a packing was kept: $(cat "$work/log3")"
"$python" -c '
import json, sys
s = json.load(open(sys.argv[1]))
assert all(len(g["packings"]) > 0 for g in s["groups"])
' "$summary" || fail "the redone analysis is incomplete"

# A run killed half-way leaves no packing that looks done, and the next run finishes the rest.
"$granjam" reproduce --scale smoke --out "$work/k" --jobs 1 --quiet --no-figures &
pid=$!
sleep 4
pkill -KILL -P "$pid" 2>/dev/null  # the python driver's children (granjam pack)
kill -KILL "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
for j in "$work/k/packings/"*.json; do
  [ -e "$j" ] || continue
  [ -s "${j%.json}.h5" ] || fail "$(basename "$j") done without its packing"
done
done_before=$(ls "$work/k/packings/"*.json 2>/dev/null | wc -l)
[ "$done_before" -lt 6 ] || fail "the kill came after every packing was done: nothing was interrupted"
"$granjam" reproduce --scale smoke --out "$work/k" --jobs 2 --quiet --no-figures || fail "resumed run exited $?"
[ "$(ls "$work/k/packings/"*.json | wc -l)" -eq 6 ] || fail "resumed run left $(ls "$work/k/packings/"*.json | wc -l) of 6"
[ -s "$work/k/report.md" ] || fail "resumed run wrote no report"
# The interrupted and resumed packings are the uninterrupted run's, bit for bit.
for f in "$work/r/packings/"*.h5; do
  cmp -s "$f" "$work/k/packings/$(basename "$f")" || fail "$(basename "$f") differs after kill and resume"
done

[ "$status" -eq 0 ] && echo "reproduce smoke: passed"
exit "$status"
