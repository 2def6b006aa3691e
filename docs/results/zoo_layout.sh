#!/bin/bash
# Copy `sb3-omnet train --run-folder RUNS/<algo>-s<seed>` runs into rl_zoo3's layout, which `sb3-omnet plot` reads:
# PLOT/<algo>/<algo>/<ENV>_<seed + 1>/ with the evaluations, the value-bias measurements, the final model (for the
# FLOPs count) and rl_zoo3's args.yml (the seed).
#   bash docs/results/zoo_layout.sh PLOT ENV RUNS omnet-s0 sac20-s0 ...
# ALGO: the algorithm of every run given, where a run is named <label>-s<seed> (PLOT/<label>/<ALGO>/<ENV>_<seed + 1>)
set -eu
PLOT=$1; ENV=$2; RUNS=$3; shift 3
for run in "$@"; do
  label=${run%-s*}; algo=${ALGO:-$label}; seed=${run##*-s}
  dest="$PLOT/$label/$algo/${ENV}_$((seed + 1))"
  mkdir -p "$dest/$ENV"
  cp "$RUNS/$run/evaluations.npz" "$RUNS/$run/value_bias.npz" "$RUNS/$run/$ENV.zip" "$dest/"
  cp "$RUNS/$run/$ENV/args.yml" "$dest/$ENV/"
done
