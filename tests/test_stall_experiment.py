"""experiments/hopper_stall: the scripts that apply issue 71's committed rules. how_often.py reads a resumed run's
monitor from its last attempt only and places it by the run's length; from_110k_table.py's verdicts follow the rule
of the experiment's README (a change frees the stall only where the control stays stalled)."""

import sys
from pathlib import Path

import numpy as np
import pytest

from tests.conftest import load_script

FOLDER = Path(__file__).resolve().parents[1] / "experiments" / "hopper_stall"
SCRIPTS = ("how_often", "from_110k_table", "from_scratch_table")


@pytest.fixture(scope="module")
def scripts():
    sys.path.insert(0, str(FOLDER))  # the scripts import thresholds.py from their folder
    try:
        yield tuple(load_script(FOLDER / f"{name}.py", name) for name in SCRIPTS)
    finally:
        sys.path.remove(str(FOLDER))


def write_monitor(path: Path, attempts: list[list[int]]) -> None:
    """A monitor file of a run resumed between ``attempts`` (episode lengths): the clock starts again at each."""
    lines = ['#{"t_start": 0, "env_id": "Hopper-v4"}', "r,l,t"]
    for lengths in attempts:
        lines += [f"1.0,{length},{second + 1}.5" for second, length in enumerate(lengths)]
    path.write_text("\n".join(lines) + "\n")


def test_the_last_attempt_of_a_resumed_monitor_is_placed_where_it_ends_within_an_episode_of_the_end(scripts, tmp_path):
    how_often = scripts[0]
    monitor = tmp_path / "0.monitor.csv"
    # ran to 113,000 (episode ends), was resumed from 110K and ran 14,900 steps more: 124,900
    write_monitor(monitor, [[1000] * 113, [150] * 99 + [50]])
    start, ends, lengths = how_often.last_attempt(monitor)
    assert start == 110_000
    assert ends[0] == 110_150 and ends[-1] == 124_900
    assert list(lengths[-2:]) == [150, 50]
    write_monitor(monitor, [[1000] * 124 + [600]])  # one attempt, from 0
    assert how_often.last_attempt(monitor)[0] == 0


def test_a_last_attempt_that_ends_far_from_the_run_length_is_refused(scripts, tmp_path):
    how_often = scripts[0]
    monitor = tmp_path / "0.monitor.csv"
    write_monitor(monitor, [[1000] * 50, [1000] * 22])  # no checkpoint (a multiple of 5K) + 22,000 ends near 125K
    with pytest.raises(ValueError, match="fits 0 checkpoints"):
        how_often.last_attempt(monitor)
    write_monitor(monitor, [[1000] * 100])  # one attempt that stopped at 100K
    with pytest.raises(ValueError, match="end at env step 100000, not within one episode of 125000"):
        how_often.last_attempt(monitor)


def test_spans_name_consecutive_5k_points_as_one_range(scripts):
    how_often = scripts[0]
    assert how_often.spans([15_000, 20_000, 25_000, 40_000, 110_000, 115_000]) == "15K-25K, 40K, 110K-115K"
    assert how_often.spans([]) == "none"


def row(label: str, steps: int, length: float, spread: float, table) -> dict:
    out = {"run": f"{label}-s0", "steps": steps, "median_length": length, "train/q_action_spread": spread}
    out["stalled"] = table.stalled(out)
    return out


def test_a_change_frees_the_stall_only_beside_a_control_that_stays_stalled(scripts):
    table = scripts[1]
    control = [row("control", s, 150, 0.2, table) for s in (125_000, 130_000)]
    freed = [row("adam", 125_000, 400, 0.6, table), row("adam", 130_000, 1000, 0.7, table)]
    half = [row("ent0", 125_000, 400, 0.6, table), row("ent0", 130_000, 150, 0.2, table)]
    judged = table.verdicts(control + freed + half + [row("reset", 125_000, 150, 0.2, table)])
    assert judged["control"] == "stalled at 125K and 130K"
    assert judged["adam"] == "frees the stall; moves the critic (q_action_spread >= 0.5 at 130K)"
    assert judged["ent0"] == "does not free the stall; does not move the critic"
    assert judged["reset"].startswith("incomplete")
    unstalled = [row("control", s, 1000, 0.9, table) for s in (125_000, 130_000)]
    judged = table.verdicts(unstalled + freed)
    assert judged["control"].startswith("the control left the stall")
    assert judged["adam"].startswith("not stalled at 125K and 130K (the control is not stalled)")


def test_the_length_part_reads_the_episodes_that_ended_in_the_5k_steps_before_a_checkpoint(scripts):
    how_often = scripts[0]

    class Buffer:
        dones = np.zeros((20_000, 1))

    Buffer.dones[[*range(99, 15_000, 100), *range(15_299, 20_000, 300)]] = 1  # episodes of 100 steps, of 300 after 15K
    assert how_often.median_length(Buffer, 15_000) == 100
    assert how_often.median_length(Buffer, 20_000) == 300


def test_a_variant_avoids_the_stall_only_where_the_unchanged_run_stalls_at_20k_and_25k(scripts):
    table, scratch = scripts[1], scripts[2]
    unchanged = [row("unchanged", s, 150, 0.2, table) for s in (15_000, 20_000, 25_000)]
    hops = [row("dense", s, 400, 0.9, table) for s in (20_000, 25_000)]
    late = [row("ln-actor", 20_000, 150, 0.2, table), row("ln-actor", 25_000, 500, 0.9, table)]
    judged = scratch.verdicts(unchanged + hops + late + [row("ln-critic", 15_000, 400, 0.9, table)])
    assert judged == {"unchanged": "stalled at 20K and 25K", "dense": "avoids the stall",
                      "ln-actor": "does not avoid the stall", "ln-critic": "incomplete (no 20K and 25K checkpoints)"}
    hopping = [row("unchanged", s, 1000, 0.9, table) for s in (20_000, 25_000)]
    judged = scratch.verdicts(hopping + hops)
    assert judged["unchanged"].startswith("not stalled at both")
    assert judged["dense"].startswith("not judged")


def test_a_run_started_but_not_yet_at_its_first_buffer_checkpoint_gives_no_rows(scripts, tmp_path):
    _, from_110k, _ = scripts
    runs = tmp_path / "runs"
    (runs / "Hopper-v4" / "ln-actor-s0").mkdir(parents=True)
    (runs / "Hopper-v4" / "ln-actor-s0" / "rl_model_5000_steps.zip").write_bytes(b"")  # saved at learning_starts
    assert from_110k.read_run(runs / "Hopper-v4" / "ln-actor-s0") == []
    assert from_110k.read_runs(runs, ("unchanged", "ln-actor"), (15_000,)) == []
