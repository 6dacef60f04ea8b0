#!/bin/sh
# Batch throughput of the fleet example (fits/examples/fleet, docs/batch.md): 24 items, each a
# whole-system fit of a 1.2 s actuator record, run by `hydroid batch` with 1 and 2 jobs on fresh
# output folders. Prints items per minute for each. Not a test: timings depend on the machine.
#
#   bench/batch_throughput.sh [HYDROID] [WORK_FOLDER]    (default build/apps/hydroid, a temporary folder)
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
hydroid=${1:-$here/build/apps/hydroid}
work=${2:-$(mktemp -d)}
cp "$here/fits/examples/fleet/fleet.fit.json" "$here/fits/examples/fleet/fleet.batch.json" "$work/"
sh "$here/fits/examples/fleet/make_fleet.sh" "$hydroid" "$work" > /dev/null
for jobs in 1 2; do
  rm -rf "$work/results"
  start=$(date +%s.%N)
  "$hydroid" batch "$work/fleet.batch.json" --jobs "$jobs" --quiet > /dev/null
  end=$(date +%s.%N)
  awk -v s="$start" -v e="$end" -v j="$jobs" \
    'BEGIN { printf "jobs %d: 24 items in %.2f s, %.0f items/minute\n", j, e - s, 24 * 60 / (e - s) }'
done
