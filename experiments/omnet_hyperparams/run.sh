#!/bin/bash
# RESULTS section 9 (issue 40): OMNet on Ant-v4 with one of its two hyperparameters changed, 30K env steps, the flags
# and presets of section 8's runs (experiments/mujoco_tasks/run.sh); only policy_kwargs differs from the Ant-v4 preset.
#   bash experiments/omnet_hyperparams/run.sh RUNS VARIANT SEED   (VARIANT: subnets2 subnets8 subnetsinf sparsity0.3
#   sparsity0.7; writes RUNS/Ant-v4/omnet-VARIANT-s<SEED>)
set -eu
RUNS=$1; VARIANT=$2; SEED=$3
case "$VARIANT" in
  subnets2) subnets=2; sparsity=0.5 ;;
  subnets8) subnets=8; sparsity=0.5 ;;
  subnetsinf) subnets=None; sparsity=0.5 ;;
  sparsity0.3) subnets=5; sparsity=0.3 ;;
  sparsity0.7) subnets=5; sparsity=0.7 ;;
  *) echo "unknown VARIANT $VARIANT: use subnets2, subnets8, subnetsinf, sparsity0.3 or sparsity0.7" >&2; exit 2 ;;
esac
here=$(dirname "$0")
LABEL="omnet-$VARIANT" exec bash "$here/../mujoco_tasks/run.sh" "$RUNS" omnet Ant-v4 "$SEED" \
  -params "policy_kwargs:dict(init='xavier', subnets=$subnets, sparsity=$sparsity, layer_norm=True, net_arch=[256, 256])"
