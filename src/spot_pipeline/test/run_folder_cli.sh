#!/usr/bin/env bash
# spot_pipeline's output folder is one unit (issue 15), through the CLI:
#  1. a run that fails at once (no plan) leaves out/ with its summary.json;
#  2. a second, long run on the same out/ is started; while it runs, a third run on out/ is
#     refused (exit 2, the lock named) and out/ is still the first run;
#  3. the long run is killed with SIGKILL mid-run: out/ is the first run, whole, with no file of
#     the killed run beside it;
#  4. the next run removes the killed run's staging folder and keeps the first as out.prev.
#   run_folder_cli.sh SPOT_PIPELINE UNREACHABLE_TERRAIN WORK_DIR
set -u
exe=$1 unreachable=$2 work=$3
fail() { echo "FAILED: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work" || fail "cannot create $work"
cd "$work" || fail "cd $work"

"$exe" --terrain "$unreachable" --out run --quiet > first.log 2>&1
rc=$?; [ "$rc" -eq 3 ] || { cat first.log; fail "the unreachable run: expected exit 3, got $rc"; }
[ -f run/summary.json ] || fail "no run/summary.json after a failed run"
sum_first=$(md5sum < run/summary.json)

# The long run (the default terrain: planning, gait and a simulation of several seconds).
"$exe" --out run --quiet > long.log 2>&1 &
pid=$!
staged=""
for _ in $(seq 1 600); do
  staged=$(ls -d .run.staging-*/plan.json 2>/dev/null | head -n 1)
  [ -n "$staged" ] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.1
done
[ -n "$staged" ] || { cat long.log; fail "the long run never wrote plan.json into its staging folder"; }
echo "long run $pid is writing $(dirname "$staged")"

"$exe" --terrain "$unreachable" --out run --quiet > third.log 2>&1
rc=$?
cat third.log
[ "$rc" -eq 2 ] || fail "a run on a locked folder: expected exit 2, got $rc"
grep -q "another run holds the lock" third.log || fail "the refusal does not name the lock"
[ "$(md5sum < run/summary.json)" = "$sum_first" ] || fail "out/summary.json changed while the long run ran"

kill -9 "$pid" 2>/dev/null || fail "the long run ended before it could be killed (it must run for seconds)"
wait "$pid" 2>/dev/null
[ "$(md5sum < run/summary.json)" = "$sum_first" ] || fail "out/summary.json changed by the killed run"
for f in plan.json plan.svg gait.json gait.svg sim.csv; do
  [ ! -e "run/$f" ] || fail "run/$f of the killed run sits beside the previous run's summary"
done
ls -d .run.staging-* > /dev/null 2>&1 || fail "the killed run's staging folder is not where it was"

"$exe" --terrain "$unreachable" --out run --quiet > fourth.log 2>&1
rc=$?; [ "$rc" -eq 3 ] || { cat fourth.log; fail "the run after the kill: expected exit 3, got $rc"; }
! ls -d .run.staging-* > /dev/null 2>&1 || fail "the killed run's staging folder was not removed"
[ "$(md5sum < run.prev/summary.json)" = "$sum_first" ] || fail "run.prev is not the first run"
[ -f run/summary.json ] || fail "no run/summary.json"
echo "PASSED"
