#!/usr/bin/env bash
# The figure scripts (scripts/figures, docs/figures.md) end to end: packs tiny packings with
# granjam pack (3D, 250 grains, mu = 0, 0.3 and inf; 2D, 250 bidisperse disks, mu = 0.3), runs
# granjam analyze on each dimension, then make_figures.py into a temporary directory, and checks
#  - that all four figures (fig1_force_ratio, fig2_joint_contours, fig3_force_angle,
#    fig4_coordination) exist as non-empty PNG and PDF files with the right signatures, and that
#    nothing was left out that these inputs allow (no mu = 0 or mu = inf group missing);
#  - that an analysis without mu = 0 and mu = inf groups still gives the figures it allows and
#    says what it left out (fig3's P_0(f_n), fig2's mu = inf panel);
#  - that missing or malformed inputs print one line on stderr naming the argument and exit 2.
# Usage: run_figures.sh GRANJAM_BINARY [PYTHON]   (PYTHON defaults to /usr/bin/python3)
# Exits 77 (skipped) when PYTHON lacks numpy or matplotlib. About 60 s on one core.
set -euo pipefail
granjam=$1
python=${2:-/usr/bin/python3}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
script=$here/../../scripts/figures/make_figures.py
if ! "$python" -c 'import numpy, matplotlib' 2>/dev/null; then
  echo "numpy or matplotlib not available for $python: skipped"
  exit 77
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/granjam_figures.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
export OMP_NUM_THREADS=1 MPLBACKEND=Agg MPLCONFIGDIR=$tmp/mpl

pack() { "$granjam" pack --n 250 --inertial-number 1e-3 --threads 1 --quiet "$@"; }
for mu in 0 0.3 inf; do
  pack --dim 3 --mu $mu --seed 1 --pressure 1e6 -o "$tmp/p3_$mu.h5"
done
pack --dim 2 --mu 0.3 --seed 1 --size-ratio 1.4 --pressure 100 -o "$tmp/p2_0.3.h5"

status=0
fail() { echo "FAILED: $*"; status=1; }
"$granjam" analyze "$tmp"/p3_*.h5 --out "$tmp/a3" --bootstrap 20 > "$tmp/a3.txt" || { cat "$tmp/a3.txt"; echo "FAILED: granjam analyze (3D)"; exit 1; }
"$granjam" analyze "$tmp/p2_0.3.h5" --out "$tmp/a2" --bootstrap 20 > "$tmp/a2.txt" || { cat "$tmp/a2.txt"; echo "FAILED: granjam analyze (2D)"; exit 1; }

# Every figure, from every kind of input.
"$python" "$script" --analysis3d "$tmp/a3" --analysis2d "$tmp/a2" --phi-series "$tmp/a3:0.55" \
  --out "$tmp/figs" --granjam "$granjam" > "$tmp/make.txt" || { cat "$tmp/make.txt"; fail "make_figures.py exited non-zero"; }
cat "$tmp/make.txt"
for stem in fig1_force_ratio fig2_joint_contours fig3_force_angle fig4_coordination; do
  for ext in png pdf; do
    f=$tmp/figs/$stem.$ext
    if [[ ! -s $f ]]; then fail "$stem.$ext missing or empty"; continue; fi
    case $ext in
      png) [[ $(head -c 8 "$f" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || fail "$stem.png is not a PNG" ;;
      pdf) [[ $(head -c 5 "$f") == %PDF- ]] || fail "$stem.pdf is not a PDF" ;;
    esac
  done
done
leftover=$(find "$tmp/figs" -name '.*tmp*' | wc -l)
[[ $leftover -eq 0 ]] || fail "temporary files left in the figure directory"
# With mu = 0, 0.3 and inf present, nothing of Fig. 3 or of the 3D panels may be left out.
if grep -E '^skipped|^note: fig3_force_angle|3D: no mu|3D: group mu_(0\.3|inf) left out' "$tmp/make.txt"; then
  fail "a figure or a 3D part of one was left out"
fi

# Only the mu = 0.3 group: the figures it allows, and what was left out, said.
"$granjam" analyze "$tmp/p3_0.3.h5" --out "$tmp/a3_03" --bootstrap 20 > /dev/null
"$python" "$script" --analysis3d "$tmp/a3_03" --out "$tmp/figs_03" --granjam "$granjam" > "$tmp/make_03.txt" \
  || { cat "$tmp/make_03.txt"; fail "make_figures.py on the mu = 0.3 analysis exited non-zero"; }
grep -q 'skipped: fig3_force_angle (no 3D mu = inf or mu = 0 group)' "$tmp/make_03.txt" || fail "fig3 not reported as skipped"
grep -q 'note: fig2_joint_contours: 3D: no mu = inf group' "$tmp/make_03.txt" || fail "fig2's missing mu = inf panel not reported"
for stem in fig1_force_ratio fig2_joint_contours fig4_coordination; do
  [[ -s $tmp/figs_03/$stem.png && -s $tmp/figs_03/$stem.pdf ]] || fail "$stem not made from the mu = 0.3 analysis"
done
[[ ! -e $tmp/figs_03/fig3_force_angle.png ]] || fail "fig3 made without its inputs"

# Bad input: one line on stderr naming the argument, exit 2.
expect_exit_2() {
  local name=$1; shift
  local rc=0 err
  err=$("$python" "$script" "$@" 2>&1 >/dev/null) || rc=$?
  if [[ $rc -ne 2 || $(printf '%s\n' "$err" | wc -l) -ne 1 || $err != *"$name"* ]]; then
    fail "make_figures.py $* exited $rc (expected 2, one line naming $name) with: $err"
  fi
}
out=(--out "$tmp/bad" --granjam "$granjam")
expect_exit_2 --analysis3d --analysis3d "$tmp/missing" "${out[@]}"
mkdir -p "$tmp/empty"
expect_exit_2 --analysis3d --analysis3d "$tmp/empty" "${out[@]}"
expect_exit_2 --analysis3d --analysis3d "$tmp/a2" "${out[@]}"                 # a 2D analysis
expect_exit_2 --analysis2d --analysis3d "$tmp/a3" --analysis2d "$tmp/a3" "${out[@]}"
expect_exit_2 --phi-series --analysis3d "$tmp/a3" --phi-series "$tmp/a3" "${out[@]}"  # no :LABEL
expect_exit_2 --phi-series --analysis3d "$tmp/a3" --phi-series "$tmp/missing:0.6" "${out[@]}"
expect_exit_2 --granjam --analysis3d "$tmp/a3" --out "$tmp/bad" --granjam "$tmp/missing"
expect_exit_2 --granjam --analysis3d "$tmp/a3" --out "$tmp/bad" --granjam /bin/false
expect_exit_2 --only --analysis3d "$tmp/a3" --only fig9 "${out[@]}"
expect_exit_2 --analysis3d "${out[@]}"                                         # required argument
touch "$tmp/file"
expect_exit_2 --out --analysis3d "$tmp/a3" --out "$tmp/file" --granjam "$granjam"
cp -r "$tmp/a3" "$tmp/badjson"
echo '{"dim": 3, "groups": [' > "$tmp/badjson/summary.json"
expect_exit_2 --analysis3d --analysis3d "$tmp/badjson" "${out[@]}"
cp -r "$tmp/a3" "$tmp/badcsv"
sed -i '1s/density_error/density_err/' "$tmp/badcsv/mu_0.3/force_ratio.csv"
expect_exit_2 --analysis3d --analysis3d "$tmp/badcsv" "${out[@]}"
cp -r "$tmp/a3" "$tmp/nocsv"
rm "$tmp/nocsv/mu_inf/joint_force.csv"
expect_exit_2 --analysis3d --analysis3d "$tmp/nocsv" "${out[@]}"
cp -r "$tmp/a3" "$tmp/badnum"
sed -i '2s/,[^,]*,/,oops,/' "$tmp/badnum/mu_0/normal_force.csv"
expect_exit_2 --analysis3d --analysis3d "$tmp/badnum" "${out[@]}"
[[ ! -e $tmp/bad ]] || [[ -z $(ls -A "$tmp/bad") ]] || fail "figures written despite bad input"

[[ $status -eq 0 ]] && echo "figures: all checks passed"
exit $status
