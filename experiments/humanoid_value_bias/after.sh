#!/bin/bash
# RESULTS section 7 (issue 27 part 2), after the runs: the figures and tables of the runs' evaluations and value-bias
# measurements (the callback's, every 2.5K env steps).
#   bash experiments/humanoid_value_bias/after.sh RUNS omnet-s0 sac20-s0 sinsac-s0 ...
# RUNS: the folder holding the run folders (sb3-omnet train --run-folder RUNS/<algo>-s<seed>); run from the repository
set -eu
RUNS=$1; shift
OUT=docs/results/humanoid_value_bias
folders=(); for run in "$@"; do folders+=("$RUNS/$run"); done
sb3-omnet plot "${folders[@]}" -o $OUT --last-steps 7500 -max 20000
rm -f $OUT/*.pdf  # the docs keep the PNGs
