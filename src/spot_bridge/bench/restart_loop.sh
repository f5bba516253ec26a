#!/bin/sh
# restart_loop.sh BIN_DIR RUNS OUT [TMIN TMAX]: kill -9 of the planner, RUNS times.
# Runs spot_launch with restart_loop.json (the pipeline's six nodes; the run ends when the
# trajectory node published its first reference, or after its 20 s wait for a plan: exit 4) on a
# random domain, the planner SIGKILLed at a random time in [TMIN, TMAX] s (default 0.8-2.2: after
# the nodes started, around discovery and the first plan on the loaded 2 cores) and restarted by
# spot_launch. One line per run (domain, kill time, exit code, seconds, load average), then
# "N of RUNS failed". Each run's launch log, planner report and summary stay in OUT.
set -u
BIN=$1 RUNS=$2 OUT=$3 TMIN=${4:-0.8} TMAX=${5:-2.2}
HERE=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$OUT"
fails=0
i=1
while [ "$i" -le "$RUNS" ]; do
  set -- $(python3 -c "import random; print(random.randint(1, 200), round(random.uniform($TMIN, $TMAX), 3))")
  domain=$1 kill_at=$2
  t0=$(date +%s.%N)
  nice "$BIN/spot_launch" "$HERE/restart_loop.json" --out "$OUT/run" --domain "$domain" --lockstep \
    --bin-dir "$BIN" --kill "planner:$kill_at" > "$OUT/launch_$i.log" 2>&1
  rc=$?
  cp "$OUT/run/nodes/planner.json" "$OUT/planner_$i.json" 2>/dev/null
  cp "$OUT/run/summary.json" "$OUT/summary_$i.json" 2>/dev/null
  [ "$rc" -ne 0 ] && fails=$((fails + 1))
  echo "run $i domain $domain kill $kill_at exit $rc $(python3 -c "print(round($(date +%s.%N) - $t0, 1))") s load $(cut -d' ' -f1 /proc/loadavg)"
  i=$((i + 1))
done
echo "$fails of $RUNS failed"
