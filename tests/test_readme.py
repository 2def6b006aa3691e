"""The README's usage example runs (with a smaller budget)."""

import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_example_runs(tmp_path, monkeypatch, capsys):
    code = re.search(r"```python\n(.*?)```", README.read_text(), re.S).group(1)
    assert "model.learn(5_000)" in code and "learning_starts=1000" in code
    code = code.replace("model.learn(5_000)", "model.learn(300)").replace("learning_starts=1000", "learning_starts=100")
    monkeypatch.chdir(tmp_path)
    exec(compile(code, str(README), "exec"), {})
    assert "torch.Size([5, 8, 1])" in capsys.readouterr().out
    assert (tmp_path / "omnet_pendulum.zip").exists() and any((tmp_path / "runs").iterdir())
