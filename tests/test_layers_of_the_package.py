"""The package's modules import each other without a circle (function-level imports included)."""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "sb3_omnet"


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def import_graph() -> dict[str, set[str]]:
    """module -> the package's modules it imports anywhere in its source (``from x import y``: x, or x.y if a module)."""
    modules = {_module_name(path): path for path in PACKAGE.rglob("*.py")}
    graph: dict[str, set[str]] = {}
    for name, path in modules.items():
        imported = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                imported |= {alias.name for alias in node.names}
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                for alias in node.names:
                    full = f"{node.module}.{alias.name}"
                    imported.add(full if full in modules else node.module)
        graph[name] = {m for m in imported if m in modules and m != name}
    return graph


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """:return: one import circle (its modules, the first repeated at the end), or None"""
    state: dict[str, str] = {}
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = "open"
        path.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == "open":
                return [*path[path.index(nxt) :], nxt]
            if nxt not in state and (cycle := visit(nxt)):
                return cycle
        state[node] = "done"
        path.pop()
        return None

    for node in sorted(graph):
        if node not in state and (cycle := visit(node)):
            return cycle
    return None


def test_find_cycle_finds_a_known_circle():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set(), "c": {"a", "b"}}) is None


def test_no_import_circle_between_the_package_modules():
    graph = import_graph()
    assert "sb3_omnet.cli" in graph["sb3_omnet.__main__"]  # the graph sees the imports
    assert "sb3_omnet.zoo.scripts" in graph["sb3_omnet.sweeps.trials"]  # function-level ones too
    assert find_cycle(graph) is None


def test_the_core_stands_on_the_plumbing_and_neither_reaches_up():
    """``common`` (plumbing) imports nothing else of the package; ``core`` (the algorithm every sibling shares) imports
    only ``common``; neither imports an algorithm, the analysis, the envs or the sweeps."""
    graph = import_graph()
    for module, imported in graph.items():
        if module.startswith("sb3_omnet.common"):
            assert all(m.startswith("sb3_omnet.common") for m in imported), (module, imported)
        if module.startswith("sb3_omnet.core"):
            assert all(m.startswith(("sb3_omnet.core", "sb3_omnet.common")) for m in imported), (module, imported)
    assert any(m.startswith("sb3_omnet.core") for m in graph["sb3_omnet.omnet.omnet_sac"])
