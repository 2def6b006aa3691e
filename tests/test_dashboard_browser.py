"""
The TensorBoard dashboard as a user sees it: a real TensorBoard on a short run's logs, its CUSTOM SCALARS page opened
in headless Chromium. Skipped where no Chromium binary (or playwright, which drives it) is found.

    SB3_OMNET_DASHBOARD_SCREENSHOT=docs/images/dashboard.png python -m pytest tests/test_dashboard_browser.py

also writes the screenshot that docs/cli.md shows.
"""

import os
import shutil
import time
from pathlib import Path

import gymnasium as gym
import pytest
from stable_baselines3.common.callbacks import EvalCallback

from sb3_omnet import OMNetSAC
from sb3_omnet.callbacks.value_bias import ValueBiasCallback
from sb3_omnet.common.tensorboard import LAYOUT

sync_api = pytest.importorskip("playwright.sync_api", reason="playwright drives the browser: pip install playwright")
CHROMIUM = os.environ.get("SB3_OMNET_CHROMIUM") or next(
    (path for name in ("chromium", "chromium-browser", "google-chrome") if (path := shutil.which(name))), None
)
pytestmark = pytest.mark.skipif(
    CHROMIUM is None, reason="no Chromium binary (apt-get install chromium, or set SB3_OMNET_CHROMIUM)"
)
#: Chromium's flags for a closed network, as root, with no display
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", "--no-first-run"]  # fmt: skip


def test_the_custom_scalars_page_shows_every_group_and_chart_with_curves(tmp_path, monkeypatch):
    from tensorboard import program

    screenshot = Path(os.environ.get("SB3_OMNET_DASHBOARD_SCREENSHOT") or tmp_path / "dashboard.png").absolute()
    monkeypatch.chdir(tmp_path)  # the page names the log folder as given: "runs", not this machine's path to it
    model = OMNetSAC("OMNetSACPolicy", "Pendulum-v1", tensorboard_log="runs", learning_starts=100,
                     gradient_steps=1, policy_delay=1, batch_size=16, policy_kwargs=dict(net_arch=[8]), seed=0)  # fmt: skip
    callbacks = [
        EvalCallback(gym.make("Pendulum-v1"), eval_freq=200, n_eval_episodes=1, verbose=0),
        ValueBiasCallback(eval_freq=200, n_pairs=50, keep_first=100),
    ]
    model.learn(620, callback=callbacks, log_interval=1)
    board = program.TensorBoard()
    board.configure(argv=[None, "--logdir", "runs", "--port", "0", "--load_fast", "false"])
    url = board.launch()
    titles = [title for charts in LAYOUT.values() for title in charts]
    with sync_api.sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        page = browser.new_page(viewport={"width": 1600, "height": 3000})
        page.goto(url + "#custom_scalars", wait_until="networkidle")
        deadline = time.monotonic() + 90  # the page renders its groups, then fills the charts as TensorBoard reads the events
        while True:
            shown = {title: page.get_by_text(title, exact=True).count() for title in [*LAYOUT, *titles]}
            empty = page.get_by_text("Matches (0)").count()
            if (set(shown.values()) == {1} and empty == 0) or time.monotonic() > deadline:
                break
            time.sleep(1)
        runs = page.get_by_text("OMNetSAC_1", exact=True).count()
        screenshot.parent.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(screenshot))
        browser.close()
    assert {title for title, count in shown.items() if count != 1} == set(), shown  # each group and chart, once
    assert empty == 0, f"{empty} charts show no curve"
    assert runs >= 1, "the run is named after the algorithm"
    assert screenshot.stat().st_size > 10_000
