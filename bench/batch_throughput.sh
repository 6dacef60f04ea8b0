#!/bin/sh
# Batch throughput of the fleet example (fits/examples/fleet, docs/batch.md): 24 items, each a
# whole-system fit of a 1.2 s actuator record, run by `hydroid batch` with 1 and 2 jobs on fresh
# output folders, then (where mpirun is found) under `mpirun -n 2` and `-n 3` (rank 0 coordinates,
# so 1 and 2 ranks run items). Prints items per minute for each. Not a test: timings depend on the
# machine and on what else it runs.
#
#   bench/batch_throughput.sh [HYDROID] [WORK_FOLDER]    (default build/apps/hydroid, a temporary folder)
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
hydroid=${1:-$here/build/apps/hydroid}
work=${2:-$(mktemp -d)}
cp "$here/fits/examples/fleet/fleet.fit.json" "$here/fits/examples/fleet/fleet.batch.json" "$work/"
sh "$here/fits/examples/fleet/make_fleet.sh" "$hydroid" "$work" > /dev/null
timed() {  # LABEL COMMAND...: runs the batch on a fresh output folder and prints its throughput
  label=$1
  shift
  rm -rf "$work/results"
  start=$(date +%s.%N)
  "$@" > /dev/null
  end=$(date +%s.%N)
  awk -v s="$start" -v e="$end" -v l="$label" \
    'BEGIN { printf "%s: 24 items in %.2f s, %.0f items/minute\n", l, e - s, 24 * 60 / (e - s) }'
}
for jobs in 1 2; do
  timed "jobs $jobs" "$hydroid" batch "$work/fleet.batch.json" --jobs "$jobs" --quiet
done
if command -v mpirun > /dev/null; then
  root=""
  [ "$(id -u)" = 0 ] && root=--allow-run-as-root
  for ranks in 2 3; do
    timed "mpirun -n $ranks" mpirun --oversubscribe $root -n "$ranks" "$hydroid" batch "$work/fleet.batch.json" --quiet
  done
fi
