#!/bin/sh
# Wall time of one `hydroid diagnose` on a 10 s actuator record (200 Hz; estimation and validation
# records made by `hydroid generate` with a hidden Coulomb friction of 2200 N; baseline without
# effects; the system's whole candidate library, one round) run as one process on 1 and on 2
# threads and, where mpirun is found, on 2 MPI ranks of 1 thread each (the round's candidate
# refits split over the ranks, apps/mpi_task_runner.h). Checks that the ranks' diagnosis JSON is
# the single process's (but its timing fields) and prints the times. Not a test: timings depend
# on the machine and on what else it runs.
#
#   bench/diagnose_ranks.sh [HYDROID] [WORK_FOLDER]    (default build/apps/hydroid, a temporary folder)
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
hydroid=${1:-$here/build/apps/hydroid}
work=${2:-$(mktemp -d)}
record() {  # NAME SEED F1 F2: a 10 s record of two sines (frequencies F1, F2 Hz)
  cat > "$work/$1.spec.json" <<SPEC
{"name": "$1", "system": "actuator",
 "parameters": {"friction.coulomb_force": 2200.0}, "effects": {"coulomb_friction": true},
 "duration": 10.0, "sample_rate": 200, "seed": $2,
 "inputs": {"u": {"type": "sum", "terms": [{"type": "sine", "amplitude": 0.03, "frequency": $3},
                                           {"type": "sine", "amplitude": 0.015, "frequency": $4}]}},
 "sensors": {"y": {"noise": 5e-6}, "pA": {"noise": 3000.0}, "pB": {"noise": 3000.0}},
 "outputs": ["y", "pA", "pB"]}
SPEC
  "$hydroid" generate "$work/$1.spec.json" -o "$work" --force > /dev/null
}
record estimation 7 0.7 2.3
record validation 8 1.1 3.1
cat > "$work/diagnose.json" <<'CONFIG'
{"model": "system", "options": {"system": "actuator"},
 "experiments": ["estimation.csv"], "validation": ["validation.csv"],
 "free": {"valve.flow_coefficient": {"start": 4.0e-6, "lower": 2e-6, "upper": 8e-6},
          "cylinder.bulk_modulus": {"start": 1.4e9, "lower": 0.7e9, "upper": 2.5e9}},
 "signals": {"y": {}, "pA": {}, "pB": {}}}
CONFIG
timed() {  # LABEL RUN THREADS [LAUNCHER...]: one diagnosis into RUN.json, its wall time printed
  label=$1
  run=$2
  threads=$3
  shift 3
  start=$(date +%s.%N)
  "$@" "$hydroid" diagnose "$work/diagnose.json" --max-effects 1 --threads "$threads" --json "$work/$run.json" \
    -o "$work/$run.params.json" --force --quiet > "$work/$run.txt"
  end=$(date +%s.%N)
  awk -v s="$start" -v e="$end" -v l="$label" 'BEGIN { printf "%s: %.1f s\n", l, e - s }'
}
same_as_one_process() {  # RUN: its diagnosis JSON against one_thread's, without the timing fields
  if grep -v -e '"wall_seconds"' -e '"fit_seconds"' "$work/$1.json" |
    cmp -s - "$work/one_thread.without_timings"; then
    echo "  $1.json: the single-process diagnosis (but its timing fields)"
  else
    echo "  $1.json DIFFERS from the single-process diagnosis"
  fi
}
echo "hydroid diagnose, 10 s actuator record at 200 Hz, every candidate, one round ($(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg)):"
timed "1 process, 1 thread" one_thread 1
grep -v -e '"wall_seconds"' -e '"fit_seconds"' "$work/one_thread.json" > "$work/one_thread.without_timings"
timed "1 process, 2 threads" two_threads 2
same_as_one_process two_threads
if command -v mpirun > /dev/null; then
  root=""
  [ "$(id -u)" = 0 ] && root=--allow-run-as-root
  timed "mpirun -n 2, 1 thread each" two_ranks 1 mpirun --oversubscribe $root -n 2
  same_as_one_process two_ranks
fi
sed -n 's/^verdict: /verdict: /p' "$work/one_thread.txt"
