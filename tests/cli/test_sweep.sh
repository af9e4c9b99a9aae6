#!/usr/bin/env bash
# granjam sweep (docs/campaigns.md): bad campaign files exit 2 naming file, line and key, with
# nothing written; a serial campaign; the same campaign under mpirun -np 2 and 3 gives the same bits,
# every unit done exactly once; kill -9 at random moments (the whole job, and one MPI rank), and
# SIGTERM (to the serial sweep, and to every MPI rank), then rerun: the packings equal the uninterrupted
# campaign's bit for bit; failed units are recorded
# and --retry-failed reruns them; a directory made with other settings is refused without --force.
# Usage: test_sweep.sh PATH/TO/granjam
set -u
granjam=$1
source "$(dirname "$0")/cli_lib.sh"

# Every run here is bounded: a campaign that hangs, or a unit that never settles, fails this test
# with the phase it was in, well inside CTest's limit, instead of running into that limit with
# nothing said. The units settle in about 3e4 steps (1-2 s each); max_steps caps them at 2e6.
limit=${TEST_SWEEP_LIMIT:-150}  # seconds per run
phase_name=""
phase() { phase_name=$*; echo "test_sweep: $(date +%T) $*"; }
# bounded CMD...: CMD under the time limit. Past it, the processes of this test still running
# are listed (what hung, for the log), every one of them is killed, and CMD counts as a failure
# with exit 124.
bounded() {
  "$@" &
  local pid=$! tenths=0
  while kill -0 "$pid" 2>/dev/null; do
    if [ "$tenths" -ge $((limit * 10)) ]; then
      fail "'$*' ran past ${limit} s in phase '$phase_name'; still running:"
      : >"$work/hung"  # counted at the end, also when this ran in a background subshell
      ps -eo pid,ppid,stat,etime,args | grep -F -e "$work" -e mpirun | grep -v -e grep -e "ps -eo"
      pkill -KILL -f -- "$work/" 2>/dev/null
      kill -KILL "$pid" 2>/dev/null
      wait "$pid" 2>/dev/null
      return 124
    fi
    sleep 0.1
    tenths=$((tenths + 1))
  done
  wait "$pid"
}
gj() { bounded "$granjam" "$@"; }  # granjam ARGS, bounded

# campaign NAME OUTPUT [EXTRA TOML LINES for [pack]]: a 4-unit campaign file.
campaign() {
  cat >"$work/$1.toml" <<TOML
[campaign]
output = "$2"
checkpoint_every = 0.2

[grid]
mu = [0.3, "inf"]
seed = [1, 2]

[pack]
n = 150
pressure = 1e6
inertial_number = 1e-3
threads = 1
max_steps = 2000000
${3:-}
TOML
}

# --- bad campaign files
phase "bad campaign files"
bad() {  # bad NAME NEEDLE CONTENT
  printf '%s\n' "$3" >"$work/$1.toml"
  expect_error 2 "$2" sweep "$work/$1.toml"
}
bad syntax "syntax.toml:3" $'[campaign]\noutput = "x"\n[grid\nmu = [1]'
bad unknown_key "unknown_key.toml:5: unknown key 'friction'" $'[campaign]\noutput = "x"\n[grid]\nmu = [0.3]\nfriction = [1]'
bad unknown_table "unknown table or key 'grids'" $'[campaign]\noutput = "x"\n[grids]\nmu = [0.3]'
bad both "key 'mu': in both [grid] and [pack]" $'[campaign]\noutput = "x"\n[grid]\nmu = [0.3]\n[pack]\nmu = 0.5'
bad empty "key 'seed': a [grid] entry must be a non-empty list" $'[campaign]\noutput = "x"\n[grid]\nseed = []'
bad range "range.toml:4: key 'mu'" $'[campaign]\noutput = "x"\n[grid]\nmu = [0.3, -1]\n[pack]\npressure = 1e6\nn = 150'
bad phi "phi.toml:6: key 'phi_init'" $'[campaign]\noutput = "x"\n[grid]\nmu = [0.3]\n[pack]\nphi_init = 0.9\npressure = 1e6'
bad flag "flag.toml:6: key 'jamming': must be true or false" $'[campaign]\noutput = "x"\n[grid]\nmu = [0.3]\n[pack]\njamming = 1'
bad reserved "key 'output': set by granjam sweep itself" $'[campaign]\noutput = "x"\n[grid]\nmu = [0.3]\n[pack]\noutput = "y.h5"'
bad no_output "needs output" $'[campaign]\ncheckpoint_every = 5\n[grid]\nmu = [0.3]'
bad check "key 'check': set by granjam sweep itself" $'[campaign]\noutput = "x"\n[grid]\nmu = [0.3]\n[pack]\ncheck = true'
bad seed "--seed: must be a whole number" $'[campaign]\noutput = "x"\n[grid]\nseed = [-1]\n[pack]\npressure = 1e6\nn = 150'
bad unwritable "output: cannot write '/proc/granjam-sweep-test'" $'[campaign]\noutput = "/proc/granjam-sweep-test"\n[grid]\nmu = [0.3]\n[pack]\npressure = 1e6\nn = 150'
# A flag spelt with an underscore reaches pack as --keep-ladder (it was passed as --keep_ladder,
# which pack did not know); pack then refuses it without --jamming, naming it.
bad underscore_flag "key 'keep_ladder' (unit mu0.3): keeps the rungs" $'[campaign]\noutput = "x"\n[grid]\nmu = [0.3]\n[pack]\npressure = 1e6\nn = 150\nkeep_ladder = true'
# One value spelt two ways is one packing, not two units.
bad same_value "same_value.toml:4: key 'mu': value 0.10 is 0.1 again" $'[campaign]\noutput = "x"\n[grid]\nmu = [0.1, "0.10"]'
bad same_inf "key 'mu': value Infinity is inf again" $'[campaign]\noutput = "x"\n[grid]\nmu = ["inf", "Infinity"]'
# A bad ladder is reported at its own key (it was reported as key 'pressure', which the file lacks).
bad ladder "ladder.toml:7: key 'ladder' (unit mu0.3): the ladder of target pressures must increase" $'[campaign]\noutput = "x"\n[grid]\nmu = [0.3]\n[pack]\njamming = true\nladder = "2e5,1e5"\nn = 150'
expect_error 2 "missing.toml" sweep "$work/missing.toml"
expect_error 2 "--status" sweep --status "$work"
if ls "$work" | grep -q -v '\.toml$'; then fail "bad campaigns left $(ls "$work" | grep -v '\.toml$')"; else passed=$((passed + 1)); fi

# --- the reference: one process, uninterrupted
phase "the reference campaign"
campaign ref ref
if gj sweep "$work/ref.toml" --quiet && [ "$(ls "$work/ref/units/"*.h5 | wc -l)" -eq 4 ] &&
  gj sweep --status "$work/ref" --json >"$out" && $python -c '
import json, sys
j = json.load(open(sys.argv[1]))
assert j["done"] == 4 and j["total"] == 4 and j["failed"] == 0, j
assert all(u["completions"] == 1 and u["attempts"] == 1 and u["z"] > 3 for u in j["units"]), j["units"]
assert [u["name"] for u in j["units"]] == ["mu0.3_seed1", "mu0.3_seed2", "muinf_seed1", "muinf_seed2"]
' "$out"; then
  passed=$((passed + 1))
else
  fail "serial campaign: $(cat "$out" | head -c 300)"
fi
same_as_ref() {  # same_as_ref DIR WHAT
  local f ok=1
  for f in "$work/ref/units/"*.h5; do
    cmp -s "$f" "$1/units/$(basename "$f")" || { ok=0; fail "$2: $(basename "$f") differs from the uninterrupted run"; }
  done
  [ "$ok" -eq 1 ] && passed=$((passed + 1))
}
done_once() {  # done_once DIR WHAT: every unit done, exactly one completion each
  gj sweep --status "$1" --json >"$out" && $python -c '
import json, sys
j = json.load(open(sys.argv[1]))
assert j["done"] == 4 and all(u["completions"] == 1 for u in j["units"]), [(u["name"], u["status"], u["completions"]) for u in j["units"]]
' "$out" && passed=$((passed + 1)) || fail "$2: not every unit done exactly once: $(head -c 400 "$out")"
}

# --- a second coordinator on the same directory is refused
phase "a second coordinator"
campaign lock lockdir
gj sweep "$work/lock.toml" --quiet &
pid=$!
sleep 0.5
expect_error 2 "in use by another granjam sweep" sweep "$work/lock.toml"
wait "$pid"

# --- kill -9 the whole (serial) job at random moments, then finish: the same bits
phase "kill -9 and rerun"
campaign killed killed
# Each kill lands inside a unit: once some unit has a checkpoint (it is running; the file goes
# when it finishes), after a random further delay. A kill at a fixed random time could miss every
# unit on a fast machine, where the 4 units take about 3 s in all.
for k in 1 2 3; do
  "$granjam" sweep "$work/killed.toml" --quiet &
  pid=$!
  for _ in $(seq 100); do
    compgen -G "$work/killed/units/*.checkpoint" >/dev/null && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.05
  done
  sleep "$($python -c 'import random; print(round(random.uniform(0.0, 0.3), 2))')"
  kill -KILL "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
done
gj sweep "$work/killed.toml" --quiet || fail "the rerun after kills exited $?"
same_as_ref "$work/killed" "kill -9 and rerun"
done_once "$work/killed" "kill -9 and rerun"
# The kills did interrupt units (started more often than the 4 units).
$python -c '
import json, sys
j = json.load(open(sys.argv[1]))
assert sum(u["attempts"] for u in j["units"]) > 4, [(u["name"], u["attempts"]) for u in j["units"]]
' "$out" && passed=$((passed + 1)) || fail "no unit was interrupted by the kills"

# --- SIGTERM (a scheduler's time limit) inside a unit: the unit's pack checkpoints, the sweep exits
# 143 with the unit left running (not failed), and the rerun resumes it to the same bits.
phase "SIGTERM and rerun"
campaign termed termed
"$granjam" sweep "$work/termed.toml" --quiet 2>"$err" &
pid=$!
for _ in $(seq 100); do
  compgen -G "$work/termed/units/*.checkpoint" >/dev/null && break
  sleep 0.05
done
kill -TERM "$pid" 2>/dev/null
wait "$pid"
rc=$?
if [ "$rc" != 143 ] || ! grep -q "stopped by SIGTERM" "$err"; then
  fail "sweep on SIGTERM: exit $rc (expected 143): $(tail -2 "$err")"
elif ! gj sweep --status "$work/termed" --json >"$out" || ! $python -c '
import json, sys
j = json.load(open(sys.argv[1]))
assert j["failed"] == 0 and j["running"] == 1, [(u["name"], u["status"], u["message"]) for u in j["units"]]
' "$out"; then
  fail "sweep on SIGTERM: the stopped unit is not left running: $(head -c 400 "$out")"
else
  passed=$((passed + 1))
fi
gj sweep "$work/termed.toml" --quiet || fail "the rerun after SIGTERM exited $?"
same_as_ref "$work/termed" "SIGTERM and rerun"
done_once "$work/termed" "SIGTERM and rerun"

# --- MPI: the same campaign on 3 ranks, and one rank killed
if command -v mpirun >/dev/null && "$granjam" sweep --help | grep -q . && [ -n "$(ldd "$granjam" | grep -i libmpi)" ]; then
  root=()
  [ "$(id -u)" -eq 0 ] && root=(--allow-run-as-root)
  for np in 2 3; do  # one worker, then two sharing the units
    phase "mpirun -np $np"
    mpi=(bounded mpirun -np "$np" --oversubscribe "${root[@]}")
    campaign "mpi$np" "mpi$np"
    if "${mpi[@]}" "$granjam" sweep "$work/mpi$np.toml" --quiet >/dev/null 2>"$err"; then
      same_as_ref "$work/mpi$np" "mpirun -np $np"
      done_once "$work/mpi$np" "mpirun -np $np"
    else
      fail "mpirun -np $np sweep (exit $?; 124: ran past ${limit} s): $(tail -3 "$err")"
    fi
  done
  # campaign_ranks NAME: the PIDs, oldest first, of the processes running this granjam on campaign
  # NAME (its ranks; not mpirun, whose command line names the campaign too).
  campaign_ranks() {
    local p
    for p in $(pgrep -f -- "sweep $work/$1.toml"); do
      [ "$(readlink "/proc/$p/exe" 2>/dev/null)" = "$(readlink -f "$granjam")" ] && echo "$p"
    done
  }
  phase "one MPI rank killed"
  campaign mpikill mpikill
  kills=0
  for k in 1 2; do
    # Checkpoints written after this marker belong to a unit running in this job (an earlier
    # job's kill leaves its checkpoints behind).
    : >"$work/mpikill.start$k"
    "${mpi[@]}" "$granjam" sweep "$work/mpikill.toml" --quiet >/dev/null 2>&1 &
    pid=$!
    # Each kill lands inside a unit: once some unit of this job writes a checkpoint, after a
    # random further delay (as for the serial kills above).
    for _ in $(seq 600); do
      [ -n "$(find "$work/mpikill/units" -name '*.checkpoint' -newer "$work/mpikill.start$k" 2>/dev/null)" ] && break
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.05
    done
    sleep "$($python -c 'import random; print(round(random.uniform(0.0, 0.3), 2))')"
    # One rank killed: the newest process running this granjam on this campaign (not mpirun,
    # whose command line names it too). mpirun then ends the job.
    victim=$(campaign_ranks mpikill | tail -1)
    if [ -n "$victim" ] && kill -KILL "$victim" 2>/dev/null; then
      kills=$((kills + 1))
    else
      fail "one MPI rank killed (kill $k): no running rank of the campaign found to kill"
    fi
    wait "$pid" 2>/dev/null
  done
  [ "$kills" -eq 2 ] && passed=$((passed + 1))
  "${mpi[@]}" "$granjam" sweep "$work/mpikill.toml" --quiet >/dev/null 2>&1 ||
    fail "mpirun rerun after a killed rank exited $? (124: ran past ${limit} s)"
  same_as_ref "$work/mpikill" "one rank killed and rerun"
  done_once "$work/mpikill" "one rank killed and rerun"
  # The kills did interrupt units (started more often than the 4 units).
  $python -c '
import json, sys
j = json.load(open(sys.argv[1]))
assert sum(u["attempts"] for u in j["units"]) > 4, [(u["name"], u["attempts"]) for u in j["units"]]
' "$out" && passed=$((passed + 1)) || fail "one MPI rank killed: no unit was interrupted by the kills"
  # SIGTERM to every rank at once, as Slurm sends it at a time limit (Open MPI's mpirun passes its
  # own SIGTERM on the same way, but 1 s later, when these short units may have ended: measured by
  # hand in docs/campaigns.md): both workers' units stop at the end of their interval and write
  # their checkpoints, rank 0 hands out no more units and ends the sweep with 143, and the rerun
  # resumes both units to the reference bits, each done once.
  phase "SIGTERM to every MPI rank"
  campaign mpiterm mpiterm
  : >"$work/mpiterm.start"
  "${mpi[@]}" "$granjam" sweep "$work/mpiterm.toml" --quiet >/dev/null 2>"$err" &
  pid=$!
  for _ in $(seq 600); do  # until both workers run a unit (each has written a checkpoint)
    [ "$(find "$work/mpiterm/units" -name '*.checkpoint' -newer "$work/mpiterm.start" 2>/dev/null | wc -l)" -ge 2 ] && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.05
  done
  read -r -a ranks <<<"$(campaign_ranks mpiterm | tr '\n' ' ')"
  if [ "${#ranks[@]}" -ne 3 ]; then
    fail "SIGTERM to every MPI rank: ${#ranks[@]} ranks of the campaign found, not 3"
    wait "$pid"
  else
    kill -TERM "${ranks[@]}"
    wait "$pid"
    stops=$(grep -o "stopped by SIGTERM at step" "$err" | wc -l)  # the ranks' lines may share a line
    if [ "$stops" -ne 2 ] || ! grep -q "sweep stopped by SIGTERM: 2 unit(s) left running" "$err" ||
      ! gj sweep --status "$work/mpiterm" --json >"$out" || ! $python -c '
import json, sys
j = json.load(open(sys.argv[1]))
assert j["failed"] == 0 and j["running"] == 2, [(u["name"], u["status"], u["message"]) for u in j["units"]]
' "$out"; then
      fail "SIGTERM to every MPI rank: $stops units stopped (expected 2): $(grep -v -e '^---' -e '^$' "$err" | head -12)"
    elif compgen -G "$work/mpiterm/units/*.tmp*" >/dev/null; then
      fail "SIGTERM to every MPI rank: a checkpoint was cut while written: $(ls "$work/mpiterm/units")"
    else
      passed=$((passed + 1))
    fi
  fi
  "${mpi[@]}" "$granjam" sweep "$work/mpiterm.toml" --quiet >/dev/null 2>&1 ||
    fail "mpirun rerun after SIGTERM to every rank exited $? (124: ran past ${limit} s)"
  same_as_ref "$work/mpiterm" "SIGTERM to every MPI rank and rerun"
  done_once "$work/mpiterm" "SIGTERM to every MPI rank and rerun"
else
  echo "test_sweep: granjam was built without MPI: the mpirun checks are skipped"
fi

# --- granjam analyze and granjam reproduce read campaign directories
phase "analyze and reproduce a campaign directory"
if gj analyze "$work/ref" --out "$work/an" >/dev/null && grep -q '"z_c"' "$work/an/summary.json" &&
  gj reproduce --campaign "$work/ref" --out "$work/rc" --no-figures --quiet &&
  grep -q "| kappa_inf | 3 | d3_p1e+06 |" "$work/rc/report.md" && grep -q "| d3_p1e+06 | 4 |" "$work/rc/report.md"; then
  passed=$((passed + 1))
else
  fail "analyze/reproduce of a campaign directory: $(head -c 300 "$work/rc/report.md" 2>/dev/null)"
fi
expect_error 2 "--campaign" reproduce --campaign "$work" --out "$work/rc2"

# --- other settings in the same directory: refused, unless --force
campaign other ref "restitution = 0.7"
expect_error 2 "made with other settings" sweep "$work/other.toml"

# --- failed units are recorded, the campaign goes on, --retry-failed reruns them
phase "failed units and --retry-failed"
cat >"$work/fails.toml" <<TOML
[campaign]
output = "fails"
[grid]
max_steps = [20, 2000000]
[pack]
n = 150
pressure = 1e6
inertial_number = 1e-3
threads = 1
TOML
gj sweep "$work/fails.toml" --quiet 2>"$err"
rc=$?
if [ "$rc" -eq 4 ] && gj sweep --status "$work/fails" >"$out" && grep -q "failed: max_steps20" "$out" &&
  grep -q "1 done, 0 running, 0 pending, 1 failed" "$out"; then
  passed=$((passed + 1))
else
  fail "failing unit: exit $rc, $(cat "$out" "$err" | head -c 400)"
fi
gj sweep "$work/fails.toml" --retry-failed 2>"$err" >/dev/null
if grep -q "1 failed unit(s) will be retried" "$err"; then passed=$((passed + 1)); else fail "--retry-failed: $(cat "$err")"; fi

# --- a failed unit's wall time counts every leg. The unit fails at its step cap and keeps its
# last checkpoint (written every 0.05 s); --retry-failed resumes that checkpoint, which lies within
# one checkpoint interval of the cap, so the retry's own leg is short and the recorded time must
# still hold the first leg's seconds.
cat >"$work/failwall.toml" <<TOML
[campaign]
output = "failwall"
checkpoint_every = 0.05
[grid]
max_steps = [60000]
[pack]
n = 300
pressure = 1e6
inertial_number = 1e-4
threads = 1
TOML
phase "a failed unit's wall time"
gj sweep "$work/failwall.toml" --quiet 2>/dev/null
gj sweep --status "$work/failwall" --json >"$work/failwall1.json"
retry_start=$(date +%s.%N)
gj sweep "$work/failwall.toml" --retry-failed --quiet 2>/dev/null
retry_end=$(date +%s.%N)
gj sweep --status "$work/failwall" --json >"$out"
if $python -c '
import json, sys
first = json.load(open(sys.argv[1]))["units"][0]
second = json.load(open(sys.argv[2]))["units"][0]
retry = float(sys.argv[4]) - float(sys.argv[3])
assert first["status"] == "failed" and second["status"] == "failed" and second["attempts"] == 2, (first, second)
assert retry < 0.5 * first["wall_seconds"], ("the retry was not short, the test cannot tell", retry, first)
assert second["wall_seconds"] >= 0.8 * first["wall_seconds"], ("only the last leg counted", retry, first, second)
' "$work/failwall1.json" "$out" "$retry_start" "$retry_end"; then
  passed=$((passed + 1))
else
  fail "a failed unit resumed by --retry-failed: its wall_seconds does not count the first leg"
fi

[ -e "$work/hung" ] && [ "$failed" -eq 0 ] && failed=1
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
