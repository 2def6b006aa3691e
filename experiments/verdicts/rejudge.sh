#!/bin/bash
# RESULTS "How verdicts are decided" (issue 39 part 1): the statistics that re-judge the claims table's rows that were
# judged before the rule, computed from the committed per-seed tables (runs rebuilt with rebuild_runs.py, as
# across.sh does), each read in the rule's window. Writes docs/results/verdicts/<test>/summary.md and .json.
#   bash experiments/verdicts/rejudge.sh PLOT      (PLOT: a scratch folder for the rebuilt runs)
set -eu
PLOT=$1
OUT=docs/results/verdicts
R=docs/results
rebuild() {  # rebuild NAME SUMMARY...: the runs of those summaries in $PLOT/NAME
  local name=$1; shift
  rm -rf "${PLOT:?}/$name"
  for summary in "$@"; do python $R/rebuild_runs.py "$summary" "$PLOT/$name" > /dev/null; done
}
plot() {  # plot NAME ARGS...: sb3-omnet plot of $PLOT/NAME into $OUT/NAME
  local name=$1; shift
  sb3-omnet plot "$PLOT/$name" -o "$OUT/$name" --no-flops "$@" > /dev/null
  rm -f "$OUT/$name"/*.pdf "$OUT/$name"/*.png  # the numbers are what is judged; each section keeps its figures
}
# 1. high replay ratio vs SAC on Pendulum-v1 at 2.5K (a claim about a moment: the evaluation at 2.5K), each X vs SAC
rebuild pendulum $R/pendulum_sanity/summary.md
plot pendulum --last-steps 2500 -max 2500 --of sac
# 2. Hopper-v4 at 30K, section 6's runs (OMNet, SAC-20, REDQ, Sin-SAC, Sin-DroQ): returns and value bias
rebuild hopper $R/hopper_single_critic/summary.md
plot hopper --last-steps 7500 -max 30000
# 3. Humanoid-v4 at 20K, section 7's runs: returns (17.5K and 20K) and value bias
rebuild humanoid $R/humanoid_value_bias/summary.md
plot humanoid --last-steps 5000 -max 20000
# 4. value bias of OMNet against SAC-20 over the four tasks (Hopper, Walker2d, Ant to 30K; Humanoid to 20K)
rebuild bias_sac20 $R/hopper_decisive_30k/summary.md $R/mujoco_tasks/{Walker2d-v4,Ant-v4}/summary.md \
  $R/humanoid_value_bias/summary.md
plot bias_sac20 --last-steps 7500 -max 30000 --labels omnet sac20
# 5. value bias of OMNet against Sin-SAC over Hopper-v4 (30K) and Humanoid-v4 (20K)
rebuild bias_sinsac $R/hopper_single_critic/summary.md $R/humanoid_value_bias/summary.md
plot bias_sinsac --last-steps 7500 -max 30000 --labels omnet sinsac
# 6. the maze: P(the OMNet actor's run visits more cells than the dense actor's), per K, from section 2's visitation.json
python -c "from sb3_omnet.analysis.maze_maps import coverage_summary; print(coverage_summary('$R/maze/visitation.json', 'omnet'))" \
  > "$OUT/maze_coverage.md"
# 7. checks beside the verdicts (not verdicts themselves): OMNet against SAC-20 on each pair of the three 30K tasks,
#    and its value bias over those three tasks with all three seeds (Humanoid's two seeds cut the four-task test to two)
rebuild pair_hopper_walker2d $R/hopper_decisive_30k/summary.md $R/mujoco_tasks/Walker2d-v4/summary.md
plot pair_hopper_walker2d --last-steps 7500 -max 30000 --labels omnet sac20
rebuild pair_hopper_ant $R/hopper_decisive_30k/summary.md $R/mujoco_tasks/Ant-v4/summary.md
plot pair_hopper_ant --last-steps 7500 -max 30000 --labels omnet sac20
rebuild pair_walker2d_ant $R/mujoco_tasks/{Walker2d-v4,Ant-v4}/summary.md
plot pair_walker2d_ant --last-steps 7500 -max 30000 --labels omnet sac20
rebuild bias_sac20_30k $R/hopper_decisive_30k/summary.md $R/mujoco_tasks/{Walker2d-v4,Ant-v4}/summary.md
plot bias_sac20_30k --last-steps 7500 -max 30000 --labels omnet sac20
