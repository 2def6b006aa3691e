"""What the repository ships for readers: no file under docs/ or benchmarks/results/ names a machine's absolute path, and
every link to a heading of a markdown file finds it."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: an absolute path under a folder that belongs to one machine (a home, a work or scratch folder, a temporary one)
MACHINE_PATH = re.compile(r"(?:^|[\s\"'`(\[=,:])(/(?:work|root|home|Users|tmp|mnt|scratch)/[^\s\"'`)\],]*)")
TEXT = {".md", ".json", ".txt", ".sh", ".yml", ".csv"}


def _shipped() -> list[Path]:
    folders = ("docs", "benchmarks/results", "experiments")
    # a stash (experiments/*/stash/) included: a run folder's files as rl_zoo3 wrote them, its paths made relative
    return [p for folder in folders for p in sorted((ROOT / folder).rglob("*")) if p.suffix in TEXT]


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


#: a markdown link's target: a file (optional) and an anchor
LINK = re.compile(r"\]\(([^)\s#]*)#([^)\s]+)\)")


def _anchors(markdown: str) -> set[str]:
    """GitHub's anchors of a markdown file's headings: lower case, punctuation dropped, spaces as hyphens, repeats numbered"""
    seen: dict[str, int] = {}
    anchors = set()
    in_code = False
    for line in markdown.splitlines():
        in_code ^= line.startswith("```")
        if in_code or not line.startswith("#"):
            continue
        slug = re.sub(r"[^\w\- ]", "", line.lstrip("#").strip().lower()).replace(" ", "-")
        anchors.add(slug if slug not in seen else f"{slug}-{seen[slug]}")
        seen[slug] = seen.get(slug, 0) + 1
    return anchors


def test_anchors_follow_githubs_headings():
    text = "# A\n## 5f. REDQ beside SAC-20 (2 seeds): the three\n```\n# not a heading\n```\n## A\n"
    assert _anchors(text) == {"a", "5f-redq-beside-sac-20-2-seeds-the-three", "a-1"}


@pytest.mark.parametrize(
    "path",
    [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")), *sorted((ROOT / "experiments").glob("*/README.md"))],
    ids=lambda p: str(p.relative_to(ROOT)),
)
def test_every_link_to_a_heading_finds_it(path):
    broken = []
    for target, anchor in LINK.findall(path.read_text()):
        linked = (path.parent / target) if target else path
        if linked.suffix == ".md" and anchor not in _anchors(linked.read_text()):
            broken.append(f"{target}#{anchor}")
    assert broken == []


#: a markdown link's target file (an anchor after it is checked above), not a web address
FILE_LINK = re.compile(r"\]\(([^)\s#]+)(?:#[^)\s]*)?\)")


@pytest.mark.parametrize(
    "path",
    [ROOT / "README.md", ROOT / "CHANGELOG.md", *sorted((ROOT / "docs").glob("*.md")),
     *sorted((ROOT / "experiments").glob("*/README.md"))],
    ids=lambda p: str(p.relative_to(ROOT)),
)  # fmt: skip
def test_every_linked_file_exists(path):
    targets = [t for t in FILE_LINK.findall(path.read_text()) if not re.match(r"^[a-z]+:", t)]
    missing = [t for t in targets if not (path.parent / t).exists()]
    assert missing == [], f"{path.relative_to(ROOT)} links to files that are not there: {missing[:5]}"
