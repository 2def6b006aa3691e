"""
Writes the models of this folder with the code of 0.2.0.dev0 as it landed before issues 71-73 (the package of commit
ee39493, the last landed main of 2026-12-24), so that tests/test_release_models.py can check that later code loads them
and acts the same: the models, settings and fixed observations of release 0.1.0's make.py, written here. Run once, with
that commit's package first on the path; its output is committed:

    PYTHONPATH=<a checkout of ee39493> python tests/data/release_0.2.0.dev0/make.py
"""

import importlib.util
from pathlib import Path

HERE = Path(__file__).parent
_spec = importlib.util.spec_from_file_location("release_0_1_0_make", HERE.parent / "release_0.1.0" / "make.py")
assert _spec is not None and _spec.loader is not None
_first = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_first)
MODELS, observations, behaviour = _first.MODELS, _first.observations, _first.behaviour


def main() -> None:
    _first.HERE = HERE  # 0.1.0's writer, into this folder
    _first.main()


if __name__ == "__main__":
    main()
