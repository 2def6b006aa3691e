"""The argument checks every constructor shares: one-line ``ValueError`` s that name the argument and what is allowed."""

from typing import Any

import numpy as np


def is_int(value: Any) -> bool:
    """:return: whether ``value`` is an integer (Python's or numpy's), and not a bool"""
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def check(condition: bool, name: str, value: Any, allowed: str) -> None:
    """Raise ``ValueError("<name>=<value> is not allowed: <allowed>")`` unless ``condition``."""
    if not condition:
        raise ValueError(f"{name}={value!r} is not allowed: {allowed}")


def check_int(name: str, value: Any, low: int = 1, why: str = "") -> None:
    """
    Raise ``ValueError`` unless ``value`` is an int (not a bool) ``>= low``.

    :param why: said after the rule, e.g. ``"(env steps between resets)"``
    """
    check(is_int(value) and value >= low, name, value, f"use an int >= {low}" + (f" {why}" if why else ""))
