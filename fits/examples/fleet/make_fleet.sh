#!/bin/sh
# The fleet example of docs/batch.md: 3 shaking-table actuators ("rigs" A, B, C) each recording a
# short open-loop sine test on 8 days, made by `hydroid generate` with known parameters:
#   rig A  steady:                       leakage 2.0e-11 m^3/(s Pa), viscous friction 3000 N s/m
#   rig B  a seal wearing:               leakage 2.0e-11 + 2.0e-12 per day (+70 % over 7 days)
#   rig C  friction changing:            viscous friction 3000 + 200 N s/m per day (+47 %)
# Coulomb friction is 700 N everywhere. Every recording has its own noise seed.
#
#   make_fleet.sh [HYDROID] [FOLDER]     default: hydroid on PATH, this script's folder
# writes FOLDER/data/RIG/DATE_sine.csv (+ .json sidecar, .truth.json) and the generate specs FOLDER/specs/*.json.
# Then `hydroid batch FOLDER/fleet.batch.json` fits them all (fleet.fit.json is the template).
set -eu
hydroid=${1:-hydroid}
folder=${2:-$(dirname "$0")}
mkdir -p "$folder/specs"
day=0
for date in 2026-12-01 2026-12-02 2026-12-03 2026-12-04 2026-12-05 2026-12-06 2026-12-07 2026-12-08; do
  for rig in A B C; do
    leakage=2.0e-11
    viscous=3000
    case $rig in
      B) leakage=$(awk "BEGIN { printf \"%.4e\", 2.0e-11 + 2.0e-12 * $day }") ;;
      C) viscous=$((3000 + 200 * day)) ;;
    esac
    seed=$((1000 + 10 * day + $(printf '%d' "'$rig") - 64))
    mkdir -p "$folder/data/$rig"
    spec="$folder/specs/${rig}_${date}_sine.json"
    cat > "$spec" <<SPEC
{
  "name": "${date}_sine",
  "description": "fleet example (fits/examples/fleet/make_fleet.sh): rig $rig on $date, open-loop 1.7 Hz sine, 1.2 s",
  "system": "actuator",
  "parameters": {
    "friction.coulomb_force": 700.0,
    "friction.viscous_coefficient": $viscous,
    "cylinder.leakage_coefficient": $leakage
  },
  "effects": {"internal_leakage": true, "coulomb_friction": true, "viscous_friction": true},
  "duration": 1.2,
  "sample_rate": 500,
  "seed": $seed,
  "inputs": {"u": {"type": "sine", "amplitude": 0.1, "frequency": 1.7}},
  "sensors": {"y": {"noise": 5e-06}, "pA": {"noise": 3000.0}, "pB": {"noise": 3000.0}},
  "outputs": ["y", "pA", "pB"]
}
SPEC
    "$hydroid" generate "$spec" -o "$folder/data/$rig" --force > /dev/null
  done
  day=$((day + 1))
done
echo "wrote 24 recordings under $folder/data"
