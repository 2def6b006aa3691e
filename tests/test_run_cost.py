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
    with pytest.raises(ValueError, match="fewer than two episodes end after env step 5000 in any attempt"):
        minutes_per_1000_steps(monitor, after=5000)
    main(["run-cost", str(tmp_path), "--after", "2000"])
    assert f"| {tmp_path} | 1.00 | 3000 |" in capsys.readouterr().out
    # a resumed run appends a second attempt whose clock starts again: its first episode ends 30 s after its restart,
    # its second 120 s later; the time from the first attempt's end to that first episode is left out
    monitor.write_text(monitor.read_text() + "1.0,1000,30.0\n1.0,1000,150.0\n")
    assert minutes_per_1000_steps(monitor, after=2000) == (pytest.approx((180 + 120) / 4000 * 1000 / 60), 4000)
    main(["run-cost", str(monitor), "--after", "2000"])
    assert f"| {monitor} | 1.25 | 4000 |" in capsys.readouterr().out
    # an attempt with one episode after the warm-up measures nothing; with no attempt measuring, the command says so
    monitor.write_text('#{"t_start": 0}\nr,l,t\n1.0,1000,10.0\n1.0,1000,70.0\n1.0,1000,5.0\n')
    with pytest.raises(SystemExit) as exit_info:
        main(["run-cost", str(monitor), "--after", "1500"])
    error = capsys.readouterr().err
    assert exit_info.value.code == 2 and "fewer than two episodes end after env step 1500 in any attempt" in error
