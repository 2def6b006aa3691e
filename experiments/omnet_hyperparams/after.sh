#!/bin/bash
# RESULTS section 9 (issue 40), after a batch of run.sh: each run's value bias and policy diagnostics from its
# checkpoints, then the figures and tables of the runs given beside the earlier ones, which sb3-omnet plot rebuilds
# from the committed table (their folders are gone): EARLIER, by default this section's own summary.md, which holds
# section 8's Ant-v4 runs of OMNet (5 subnets, sparsity 0.5) and SAC-20 and every earlier batch (batch 1, the first,
# ran with EARLIER=docs/results/mujoco_tasks/Ant-v4/summary.md).
#   bash experiments/omnet_hyperparams/after.sh RUNS omnet-subnets2-s1 omnet-subnets2-s2 ...   (OUT: where to write)
set -eu
RUNS=$1; shift
# rliable's figures are written only where two labels have two runs or more on every env: drop an earlier batch's,
# which would be stale
rm -f "${OUT:-docs/results/omnet_hyperparams}"/{aggregate_metrics,performance_profiles}{,_fixed}.png \
  "${OUT:-docs/results/omnet_hyperparams}"/probability_of_improvement.png
OUT=${OUT:-docs/results/omnet_hyperparams} ALGO=omnet EARLIER=${EARLIER:-docs/results/omnet_hyperparams/summary.md} \
  exec bash "$(dirname "$0")/../mujoco_tasks/after.sh" "$RUNS" Ant-v4 "$@"
