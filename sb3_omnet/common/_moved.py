"""The old names of the modules that 0.2.0 moved out of ``sb3_omnet.common`` (CHANGELOG.md): each old module forwards
every attribute to its new home, with a ``DeprecationWarning``, so old imports and pickles that name it still work."""

import importlib
import warnings
from collections.abc import Callable
from typing import Any

#: the release that removes the old names (CHANGELOG.md)
REMOVAL = "0.3.0"


def forward(old: str, new: str) -> Callable[[str], Any]:
    """
    :param old: the old module's name
    :param new: the new module's name
    :return: the old module's ``__getattr__`` (PEP 562)
    """

    def __getattr__(name: str) -> Any:
        if name.startswith("__"):
            raise AttributeError(name)
        warnings.warn(f"{old} moved to {new} in sb3-omnet 0.2.0: import {name} from there ({old} goes in {REMOVAL})",
                      DeprecationWarning, stacklevel=2)  # fmt: skip
        return getattr(importlib.import_module(new), name)

    return __getattr__
