#!/bin/bash
# Stable-Baselines3's own tests that exercise SAC, with each algorithm of sb3-omnet's core swapped in for SAC.
#   git clone https://github.com/DLR-RM/stable-baselines3 SB3 && git -C SB3 checkout e05d2db   # the tests we ran
#   bash tests/sb3_own_tests/run.sh SB3 OUT omnet redq droq sindroq sac20 srsac sinsac srsinsac
# SB3: a checkout of SB3's repository (its tests/ folder; the installed stable_baselines3 is what they test);
# OUT: where the logs go (OUT/swap_<algo>.log, one line per algorithm in OUT/summary.log). Expected differences from
# SAC: docs/core.md, "SB3's own tests with our algorithms".
set -u
python -c "import sb3_omnet, stable_baselines3" || { echo "run.sh: activate the environment where sb3-omnet is installed"; exit 1; }
SB3=$(realpath "$1"); OUT=$(realpath -m "$2"); shift 2
mkdir -p "$OUT"
cp "$(dirname "$0")/swap_sac.py" "$SB3/tests/conftest.py"  # SB3 has no tests/conftest.py; this one swaps SAC
cd "$SB3"
export OMP_NUM_THREADS=1 MKL_NUM_THREADS=1  # one torch thread: several would spin against each other on a busy CPU
FILES=$(grep -l "SAC" tests/test_*.py | tr '\n' ' ')
for algo in "$@"; do
  cls=$(python -c "import sb3_omnet; print(sb3_omnet.ALGORITHMS['$algo'].__name__)")
  start=$(date +%s)
  # SAC's tests: their ids name "SAC" or "sac", or the swapped class (REDQ, DroQ, SinDroQ name no SAC)
  SWAP_ALGO=$algo python -m pytest -p no:cacheprovider -q $FILES -k "SAC or sac or $cls" -rfE > "$OUT/swap_$algo.log" 2>&1
  echo "$algo ($cls) rc=$? $(( $(date +%s) - start ))s $(tail -n 1 "$OUT/swap_$algo.log")" >> "$OUT/summary.log"
done
