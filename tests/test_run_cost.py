"""``sb3-omnet run-cost``: what a run cost per 1000 env steps, from its monitor.csv."""

import pytest

from sb3_omnet.analysis.run_cost import minutes_per_1000_steps
from sb3_omnet.cli import main


def test_run_cost_reads_minutes_per_1000_steps_after_the_warm_up(tmp_path, capsys):
    monitor = tmp_path / "0.monitor.csv"
    # episodes of 1000 steps; the warm-up's two end at 10 s and 12 s, then 60 s per episode
    rows = [(1000, 10.0), (1000, 12.0), (1000, 72.0), (1000, 132.0), (1000, 192.0)]
    monitor.write_text('#{"t_start": 0, "env_id": "Hopper-v4"}\nr,l,t\n' + "".join(f"1.0,{n},{t}\n" for n, t in rows))
    # from the episode ending at 2000 steps (12 s) to the last (5000 steps, 192 s): 180 s over 3000 steps
    assert minutes_per_1000_steps(monitor, after=2000) == (pytest.approx(1.0), 3000)
    with pytest.raises(ValueError, match="fewer than two episodes end after env step 5000"):
        minutes_per_1000_steps(monitor, after=5000)
    main(["run-cost", str(tmp_path), "--after", "2000"])
    assert f"| {tmp_path} | 1.00 | 3000 |" in capsys.readouterr().out
    monitor.write_text(monitor.read_text() + "1.0,1000,5.0\n")  # a second attempt's clock in the same file
    with pytest.raises(SystemExit) as exit_info:
        main(["run-cost", str(monitor)])
    assert exit_info.value.code == 2 and "its clock goes back" in capsys.readouterr().err
