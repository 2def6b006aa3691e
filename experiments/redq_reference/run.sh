#!/bin/bash
# RESULTS section 10 (issue 39 part 4): REDQ's reference code and ours side by side on Ant-v4, one torch thread each.
#   bash experiments/redq_reference/run.sh REDQ RUNS sac20 SEED   # reference SAC-20 (num_Q=2) and our SAC-20, 12.5K env
#                                                                 # steps, evaluated every 2.5K (10 episodes)
#   bash experiments/redq_reference/run.sh REDQ RUNS redq SEED    # reference REDQ (num_Q=10) and ours, 6.5K env steps
#                                                                 # (1.5K of training), no evaluations: the cost
# REDQ: a checkout of github.com/watchernyu/REDQ; writes RUNS/Ant-v4/{ref-ALGO,ALGO}-s<SEED> (cost runs: cost_...).
set -eu
REDQ=$1; RUNS=$2; ALGO=$3; SEED=$4
here=$(dirname "$0")
export OMP_NUM_THREADS=1
case "$ALGO" in
  sac20) n=12500; eval_freq=2500; q=2; prefix="" ;;
  redq) n=6500; eval_freq=-1; q=10; prefix=cost_ ;;
  *) echo "unknown ALGO $ALGO: use sac20 or redq" >&2; exit 2 ;;
esac
python "$here/driver.py" --redq "$REDQ" --env Ant-v4 --num-q $q --seed "$SEED" --steps $n --eval-freq $eval_freq \
  --eval-episodes 10 --out "$RUNS/Ant-v4/${prefix}ref-$ALGO-s$SEED" > "$RUNS/${prefix}ref-$ALGO-s$SEED.log" 2>&1 &
LABEL="$prefix$ALGO" N=$n EVAL_FREQ=$eval_freq bash "$here/../mujoco_tasks/run.sh" "$RUNS" "$ALGO" Ant-v4 \
  "$SEED" > "$RUNS/$prefix$ALGO-s$SEED.log" 2>&1 &
wait
