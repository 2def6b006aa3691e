#!/bin/bash
# RESULTS section 10 (issue 39 part 4), after run.sh ... sac20: the reference code's SAC-20 and ours on Ant-v4 in one
# figure and table (sb3-omnet plot), and the cost of each (benchmarks.run_cost; the reference's training-only clock
# from its timing.csv).
#   bash experiments/redq_reference/after.sh RUNS SEED   (RUNS as given to run.sh) -> docs/results/redq_reference
set -eu
RUNS=$1; SEED=$2
OUT=docs/results/redq_reference
PLOT="$RUNS/plot_reference"
rm -rf "$PLOT"
for label in ref-sac20 sac20; do
  dest="$PLOT/$label/sac20/Ant-v4_$((SEED + 1))"
  mkdir -p "$dest/Ant-v4"
  cp "$RUNS/Ant-v4/$label-s$SEED/evaluations.npz" "$dest/"
  printf '!!python/object/apply:collections.OrderedDict\n- - - algo\n    - sac20\n  - - seed\n    - %s\n' "$SEED" \
    > "$dest/Ant-v4/args.yml"  # rl_zoo3's args.yml, the two keys plot reads
done
sb3-omnet plot "$PLOT" -o "$OUT" --last-steps 2500 --no-flops > /dev/null
rm -f "$OUT"/*.pdf
python -m benchmarks.run_cost "$RUNS/Ant-v4/ref-sac20-s$SEED" "$RUNS/Ant-v4/sac20-s$SEED" > "$OUT/cost.md"
cp "$RUNS/Ant-v4/ref-sac20-s$SEED/timing.csv" "$OUT/reference_timing.csv"
