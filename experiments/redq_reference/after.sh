#!/bin/bash
# RESULTS section 10 (issue 39 part 4), after run.sh: the reference code's SAC-20 and ours on Ant-v4 in one figure and
# table (sb3-omnet plot), and the cost of each (sb3-omnet run-cost; the reference's training-only clock from its
# timing.csv); after run.sh ... redq, the cost of the two REDQ runs only (they have no evaluations).
#   bash experiments/redq_reference/after.sh RUNS SEED [sac20|redq]   (RUNS as given to run.sh) -> docs/results/redq_reference
set -eu
RUNS=$1; SEED=$2; ALGO=${3:-sac20}
OUT=docs/results/redq_reference
case "$ALGO" in
  sac20)
    sb3-omnet plot "$RUNS/Ant-v4/ref-sac20-s$SEED" "$RUNS/Ant-v4/sac20-s$SEED" -o "$OUT" --last-steps 2500 --no-flops > /dev/null
    rm -f "$OUT"/*.pdf
    sb3-omnet run-cost "$RUNS/Ant-v4/ref-sac20-s$SEED" "$RUNS/Ant-v4/sac20-s$SEED" > "$OUT/cost.md"
    cp "$RUNS/Ant-v4/ref-sac20-s$SEED/timing.csv" "$OUT/reference_timing.csv" ;;
  redq)
    sb3-omnet run-cost "$RUNS/Ant-v4/cost_ref-redq-s$SEED" "$RUNS/Ant-v4/cost_redq-s$SEED" > "$OUT/cost_redq.md"
    cp "$RUNS/Ant-v4/cost_ref-redq-s$SEED/timing.csv" "$OUT/reference_timing_redq.csv" ;;
  *) echo "unknown ALGO $ALGO: use sac20 or redq" >&2; exit 2 ;;
esac
