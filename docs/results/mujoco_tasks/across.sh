#!/bin/bash
# RESULTS section 8 (issue 30 part 3), the comparison across tasks: OMNet and SAC-20 on Hopper-v4 (section 5f's runs,
# whose folders are gone, rebuilt from its committed tables and read at 30K), Walker2d-v4 and Ant-v4 (run.sh's runs),
# scored over the last 7.5K env steps; rliable's stratified bootstrap over tasks x seeds, on the paper's scale and on
# the fixed one. REDQ ran on Hopper only, so it is left out of the aggregates (section 5f compares it on Hopper).
#   bash docs/results/mujoco_tasks/across.sh RUNS omnet-s0 omnet-s1 omnet-s2 sac20-s0 sac20-s1 sac20-s2
set -eu
RUNS=$1; shift
OUT=docs/results/mujoco_tasks/across
PLOT="$RUNS/plot_across"
rm -rf "$PLOT"
python docs/results/hopper_single_critic/rebuild_runs.py docs/results/hopper_decisive_30k/summary.md "$PLOT" > /dev/null
for ENV in Walker2d-v4 Ant-v4; do
  bash docs/results/zoo_layout.sh "$PLOT" "$ENV" "$RUNS/$ENV" "$@"
done
sb3-omnet plot "$PLOT" -o "$OUT" --last-steps 7500 -max 30000 --labels omnet sac20 --steps 5000 10000 15000 20000 25000 30000
rm -f "$OUT"/*.pdf  # the docs keep the PNGs
