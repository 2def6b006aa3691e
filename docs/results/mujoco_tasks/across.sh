#!/bin/bash
# RESULTS section 8 (issue 30 part 3), the comparison across tasks: OMNet and SAC-20 on Hopper-v4 (section 5f's runs,
# read at 30K), Walker2d-v4 and Ant-v4 (batch 1), every run rebuilt from its env's committed per-seed tables (the
# run folders do not outlive a session), scored over the last 7.5K env steps; rliable's stratified bootstrap over
# tasks x seeds, on the paper's scale and on the fixed one. REDQ ran on Hopper only, so it is left out of the
# aggregates (section 5f compares it on Hopper). The FLOPs ratios are in each env's summary (a rebuilt run has no model).
#   bash docs/results/mujoco_tasks/across.sh PLOT      (PLOT: a scratch folder for the rebuilt runs)
set -eu
PLOT=$1
OUT=docs/results/mujoco_tasks/across
rm -rf "$PLOT"
for summary in docs/results/hopper_decisive_30k/summary.md docs/results/mujoco_tasks/{Walker2d-v4,Ant-v4}/summary.md; do
  python docs/results/rebuild_runs.py "$summary" "$PLOT" > /dev/null
done
# the returns table every 5K (each env's own summary keeps every evaluation)
sb3-omnet plot "$PLOT" -o "$OUT" --last-steps 7500 -max 30000 --labels omnet sac20 --no-flops \
  --steps 5000 10000 15000 20000 25000 30000
rm -f "$OUT"/*.pdf  # the docs keep the PNGs
