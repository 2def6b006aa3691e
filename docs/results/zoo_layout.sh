#!/bin/bash
# Copy `sb3-omnet train --run-folder RUNS/<algo>-s<seed>` runs into rl_zoo3's layout, which `sb3-omnet plot` reads:
# PLOT/<algo>/<algo>/<ENV>_<seed + 1>/ with the evaluations, the value-bias measurements, the final model (for the
# FLOPs count) and rl_zoo3's args.yml (the seed).
#   bash docs/results/zoo_layout.sh PLOT ENV RUNS omnet-s0 sac20-s0 ...
set -eu
PLOT=$1; ENV=$2; RUNS=$3; shift 3
for run in "$@"; do
  algo=${run%-s*}; seed=${run##*-s}
  dest="$PLOT/$algo/$algo/${ENV}_$((seed + 1))"
  mkdir -p "$dest/$ENV"
  cp "$RUNS/$run/evaluations.npz" "$RUNS/$run/value_bias.npz" "$RUNS/$run/$ENV.zip" "$dest/"
  cp "$RUNS/$run/$ENV/args.yml" "$dest/$ENV/"
done
