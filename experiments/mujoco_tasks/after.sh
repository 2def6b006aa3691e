#!/bin/bash
# RESULTS section 8 (issue 30), after one env's runs (run.sh): the value bias and the policy diagnostics from the
# checkpoints, then that env's figures and tables in docs/results/mujoco_tasks/<ENV>.
#   bash experiments/mujoco_tasks/after.sh RUNS ENV omnet-s0 omnet-s1 omnet-s2 sac20-s0 sac20-s1 sac20-s2
# RUNS as given to run.sh; run from the repository. Each run is labelled by its name without -s<SEED>. OUT overrides
# the folder written (default docs/results/mujoco_tasks/<ENV>; another for a run extended past 30K), STEPS the
# checkpoints measured (default 10K to 30K), TABLE_STEPS the env steps of the returns table (default every evaluation:
# what a later rebuild from the summary needs). EARLIER: a committed summary.md whose runs' folders are gone (an earlier
# session's seeds): sb3-omnet plot rebuilds them from its per-seed tables beside the runs given; their diagnostics stay
# in <ENV>/diagnostics.json. ALGO: the algorithm of every run given, where the run's name is a label of its own
# (omnet-subnets2-s0 of issue 40), not <algo>-s<seed>.
set -eu
RUNS=$1; ENV=$2; shift 2
OUT=${OUT:-docs/results/mujoco_tasks/$ENV}
STEPS=${STEPS:-10000 15000 20000 25000 30000}
LAST=${STEPS##* }
folders=(); algos=()
for run in "$@"; do
  folder="$RUNS/$ENV/$run"
  algo=${ALGO:-${run%-s*}}
  [ -f "$folder/value_bias.npz" ] || sb3-omnet value-bias "$folder" --algo "$algo" --steps $STEPS -o "$RUNS/$ENV/vb_$run"
  folders+=("$folder"); algos+=("$algo")
done
sb3-omnet diagnose "${folders[@]}" --algo "${algos[@]}" --labels "$@" --steps $STEPS -o "$OUT" --append
sb3-omnet plot ${EARLIER:+"$EARLIER"} "${folders[@]}" -o "$OUT" --last-steps 7500 -max "$LAST" \
  ${TABLE_STEPS:+--steps $TABLE_STEPS}
rm -f "$OUT"/*.pdf  # the docs keep the PNGs
