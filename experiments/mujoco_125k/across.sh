#!/bin/bash
# Issue 73, step 5: the three-task test at 125K, OMNet against SAC-20 and against SAC over Hopper-v4 (issue 58's runs),
# Walker2d-v4 and Ant-v4, each run rebuilt by sb3-omnet plot from its env's committed per-seed tables (the run folders
# do not outlive a session): returns scored over 95K-125K, the value bias from 10K on (the verdict, as settled in the
# README) and, in with_5k/, with the measurement at 5K (a second reading); rliable's stratified bootstrap over
# tasks x seeds, each task left out in turn (the rule's "no single task decides").
#   bash experiments/mujoco_125k/across.sh      (run from the repository, once every run is evaluated at 125K)
set -eu
R=docs/results
OUT=$R/mujoco_125k/across
summaries=($R/hopper_125k/summary.md $R/mujoco_125k/Walker2d-v4/summary.md $R/mujoco_125k/Ant-v4/summary.md)
common=(--of omnet --last-steps 31250 -max 125000 --no-flops --verdicts --steps $(seq -s ' ' 5000 5000 125000))
sb3-omnet plot "${summaries[@]}" -o "$OUT" "${common[@]}" --bias-from 10000
sb3-omnet plot $R/hopper_125k/summary.md $R/mujoco_125k/Walker2d-v4/with_5k/summary.md \
  $R/mujoco_125k/Ant-v4/with_5k/summary.md -o "$OUT/with_5k" "${common[@]}"
rm -f "$OUT"/*.pdf "$OUT"/with_5k/*.pdf  # the docs keep the PNGs
