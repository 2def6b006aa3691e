"""What the repository ships for readers: no file under docs/ or benchmarks/results/ names a machine's absolute path."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: an absolute path under a folder that belongs to one machine (a home, a work or scratch folder, a temporary one)
MACHINE_PATH = re.compile(r"(?:^|[\s\"'`(\[=,:])(/(?:work|root|home|Users|tmp|mnt|scratch)/[^\s\"'`)\],]*)")
TEXT = {".md", ".json", ".txt", ".sh", ".yml", ".csv"}


def _shipped() -> list[Path]:
    return [p for folder in ("docs", "benchmarks/results") for p in sorted((ROOT / folder).rglob("*")) if p.suffix in TEXT]


def test_the_pattern_finds_machine_paths_and_nothing_else():
    assert MACHINE_PATH.findall('Runs: /work/runs/p4 (3 runs)\n  "/home/me/x.zip", `PYTHONPATH=/tmp/exp`') == [
        "/work/runs/p4",
        "/home/me/x.zip",
        "/tmp/exp",
    ]
    not_machine_paths = (
        "see https://github.com/home/x, runs/p4_plot, ../runs/p4, /proc/cpuinfo, GET /data/plugin/custom_scalars"
    )
    assert MACHINE_PATH.findall(not_machine_paths) == []


@pytest.mark.parametrize("path", _shipped(), ids=lambda p: str(p.relative_to(ROOT)))
def test_no_shipped_file_names_a_machines_absolute_path(path):
    found = MACHINE_PATH.findall(path.read_text(errors="replace"))
    assert not found, f"{path.relative_to(ROOT)} names {found[:3]}: write paths as given or relative to the output folder"
