#!/bin/bash
# RESULTS section 10 (issue 39 part 4), after run.sh ... sac20: the reference code's SAC-20 and ours on Ant-v4 in one
# figure and table (sb3-omnet plot), and the cost of each (sb3-omnet run-cost; the reference's training-only clock
# from its timing.csv).
#   bash experiments/redq_reference/after.sh RUNS SEED   (RUNS as given to run.sh) -> docs/results/redq_reference
set -eu
RUNS=$1; SEED=$2
OUT=docs/results/redq_reference
sb3-omnet plot "$RUNS/Ant-v4/ref-sac20-s$SEED" "$RUNS/Ant-v4/sac20-s$SEED" -o "$OUT" --last-steps 2500 --no-flops > /dev/null
rm -f "$OUT"/*.pdf
sb3-omnet run-cost "$RUNS/Ant-v4/ref-sac20-s$SEED" "$RUNS/Ant-v4/sac20-s$SEED" > "$OUT/cost.md"
cp "$RUNS/Ant-v4/ref-sac20-s$SEED/timing.csv" "$OUT/reference_timing.csv"
