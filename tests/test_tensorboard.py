"""The TensorBoard dashboard of a Python user's run, as a real TensorBoard server serves it."""

import json
import time
from urllib.parse import quote
from urllib.request import urlopen

from sb3_omnet import OMNetSAC
from sb3_omnet.common.tensorboard import LAYOUT


def _get(url: str):
    with urlopen(url, timeout=10) as response:
        return json.loads(response.read())


def test_python_users_get_the_grouped_dashboard_with_their_curves(tmp_path):
    """The README's first example (OMNetSAC(...).learn with tensorboard_log): no command line, same dashboard."""
    from tensorboard import program

    model = OMNetSAC("OMNetSACPolicy", "Pendulum-v1", tensorboard_log=str(tmp_path), learning_starts=50, gradient_steps=1,
                     policy_delay=1, batch_size=16, policy_kwargs=dict(net_arch=[8]), seed=0)  # fmt: skip
    model.learn(420, log_interval=1)  # logs at the end of each 200-step episode
    board = program.TensorBoard()
    board.configure(argv=[None, "--logdir", str(tmp_path), "--port", "0", "--load_fast", "false", "--reload_interval", "1"])
    url = board.launch()
    deadline = time.monotonic() + 60
    while not _get(url + "data/runs") and time.monotonic() < deadline:
        time.sleep(0.5)
    (run,) = _get(url + "data/runs")
    assert run == "OMNetSAC_1"  # named after the algorithm, not SAC's "SAC_1"
    layout = _get(url + "data/plugin/custom_scalars/layout")
    assert [c["title"] for c in layout["category"]] == list(LAYOUT)
    charts = {chart["title"]: chart["multiline"]["tag"] for c in layout["category"] for chart in c["chart"]}
    # each grouped chart is filled from the run's curves: the chart's tag patterns as the plugin resolves them
    for title in ("critic loss", "policy entropy and its target", "critic subnet (or member) updates", "train episode return"):
        for pattern in charts[title]:
            data = _get(url + f"data/plugin/custom_scalars/scalars?run={quote(run)}&tag={quote(pattern)}")
            assert data["regex_valid"] and data["tag_to_events"], (title, pattern)
            assert all(len(events) >= 2 for events in data["tag_to_events"].values()), (title, pattern)
